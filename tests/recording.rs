//! Recording: the same run written as Parquet and as CSV reads back in pandas (pyarrow) with
//! equal values; `--variables` patterns and `--output-interval` choose columns and rows.

mod common;

use std::path::PathBuf;

use common::{root, run_python};
use vifs_master::run::{Options, simulate};

fn out_dir() -> PathBuf {
    let dir = root().join("target/test-output/recording");
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn record(name: &str, options: Options) -> PathBuf {
    let path = out_dir().join(name);
    let options = Options {
        stop_time: Some(0.01),
        output: Some(path.clone()),
        ..options
    };
    simulate(&root().join("target/ssp/tunnel.ssp"), &options).unwrap();
    path
}

#[test]
fn parquet_reads_back_in_pandas_with_the_values_of_the_csv() {
    let parquet = record("tunnel.parquet", Options::default());
    let csv = record("tunnel.csv", Options::default());
    let script = r#"
import sys, pandas
p = pandas.read_parquet(sys.argv[1], engine='pyarrow')
c = pandas.read_csv(sys.argv[2], float_precision='round_trip')
assert list(p.columns) == list(c.columns), (list(p.columns)[:5], list(c.columns)[:5])
assert all(str(t) == 'float64' for t in p.dtypes)
assert p.equals(c), (p - c).abs().max().max()
print(p.shape[0], p.shape[1], p['body.position.y'].iloc[-1])
"#;
    let out = run_python(&[
        "-c",
        script,
        parquet.to_str().unwrap(),
        csv.to_str().unwrap(),
    ]);
    let fields: Vec<&str> = out.split_whitespace().collect();
    // 100 steps: 101 points; time and every output of the seven units
    assert_eq!(fields[0], "101", "{out}");
    assert!(fields[1].parse::<usize>().unwrap() > 50, "{out}");
}

#[test]
fn variables_and_interval_choose_the_columns_and_rows() {
    let options = Options {
        variables: vec!["body.position.?".into(), "eyes.*".into()],
        output_interval: 10,
        ..Default::default()
    };
    let csv = record("selected.csv", options);
    let text = std::fs::read_to_string(&csv).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(
        lines[0],
        "\"time\",\"body.position.x\",\"body.position.y\",\"body.position.z\",\
         \"eyes.left_eye.response\",\"eyes.right_eye.response\",\"eyes.ventral_eye.response\",\
         \"eyes.ventral_eye.across.response\",\"eyes.ventral_eye.contraction\""
    );
    let times: Vec<f64> = lines[1..]
        .iter()
        .map(|l| l.split(',').next().unwrap().parse().unwrap())
        .collect();
    let expected: Vec<f64> = (0..=10).map(|k| k as f64 * 1e-3).collect();
    assert_eq!(times.len(), expected.len());
    for (t, e) in times.iter().zip(&expected) {
        assert!((t - e).abs() < 1e-12, "{times:?}");
    }
    let unknown = Options {
        stop_time: Some(0.01),
        output: Some(out_dir().join("unknown.csv")),
        variables: vec!["body.nothing*".into()],
        ..Default::default()
    };
    let e = simulate(&root().join("target/ssp/tunnel.ssp"), &unknown)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("body.nothing*") && e.contains("matches no output"),
        "{e}"
    );
}

/// Keeps the values of the columns it was asked for at every point; reads those alone, or
/// every column (`reads: None`).
struct Kept {
    names: Vec<&'static str>,
    declare: bool,
    indices: Vec<usize>,
    rows: Vec<Vec<f64>>,
}

impl vifs_master::run::Observer for Kept {
    fn start(&mut self, columns: &[String]) -> Result<(), vifs_master::error::Error> {
        let index = |n: &&str| columns.iter().position(|c| c == n).unwrap();
        self.indices = self.names.iter().map(index).collect();
        Ok(())
    }
    fn reads(&self) -> Option<Vec<usize>> {
        self.declare.then(|| self.indices[..1].to_vec())
    }
    fn observe(&mut self, _: f64, values: &[f64]) -> Result<(), vifs_master::error::Error> {
        self.rows
            .push(self.indices.iter().map(|&i| values[i]).collect());
        Ok(())
    }
}

#[test]
fn an_observer_that_names_its_columns_gets_them_at_every_point_and_the_rest_goes_unread() {
    // the body's height, declared, and the wings' stroke angle, not declared by the first
    let names = vec!["body.position.z", "wings.left.stroke"];
    let run = |declare: bool| {
        let mut kept = Kept {
            names: names.clone(),
            declare,
            indices: vec![],
            rows: vec![],
        };
        let options = Options {
            stop_time: Some(0.01),
            ..Options::default()
        };
        let package = root().join("target/ssp/tunnel.ssp");
        vifs_master::run::simulate_observed(&package, &options, &mut [&mut kept]).unwrap();
        kept.rows
    };
    let (declared, all) = (run(true), run(false));
    assert_eq!(declared.len(), all.len());
    let column =
        |rows: &[Vec<f64>], c: usize| rows.iter().map(|r| r[c].to_bits()).collect::<Vec<_>>();
    assert_eq!(
        column(&declared, 0),
        column(&all, 0),
        "the declared column, bit for bit"
    );
    // the stroke swings through the 10 ms (1.5 wingbeats) where it is read; where it is not,
    // the row holds what was last read of it (nothing) until the last point
    let stroke = column(&all, 1);
    assert!(stroke.windows(2).filter(|w| w[0] != w[1]).count() > 50);
    let unread = column(&declared, 1);
    assert!(unread[..unread.len() - 1].windows(2).all(|w| w[0] == w[1]));
    assert_eq!(
        unread.last(),
        stroke.last(),
        "every output is read at the last point"
    );
}
