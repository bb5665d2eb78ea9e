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
