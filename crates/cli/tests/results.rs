//! One reader of a run's results (`vifs_master::table::read_results`): what `vifs simulate`
//! writes as CSV or Parquet, `vifs plot` and `vifs animate` read alike.

mod common;

use common::{package, vifs};

#[test]
fn a_run_in_parquet_reads_as_its_csv_and_plots_and_animates() {
    let dir = std::env::temp_dir().join(format!("vifs-results-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let tunnel = package("tunnel");
    let mut results = Vec::new();
    for name in ["run.csv", "run.parquet"] {
        let path = dir.join(name);
        let (ok, _, err) = vifs(&[
            "simulate",
            tunnel.to_str().unwrap(),
            "--stop-time",
            "0.02",
            "--output",
            path.to_str().unwrap(),
        ]);
        assert!(ok, "{err}");
        results.push(vifs_master::table::read_results(&path).unwrap());
    }
    // the same columns and the same bits from either file
    assert_eq!(
        results[0].keys().collect::<Vec<_>>(),
        results[1].keys().collect::<Vec<_>>()
    );
    for (name, csv) in &results[0] {
        let parquet = &results[1][name];
        assert_eq!(csv.len(), parquet.len(), "{name}");
        assert!(
            csv.iter()
                .zip(parquet)
                .all(|(a, b)| a.to_bits() == b.to_bits()),
            "{name}"
        );
    }
    assert_eq!(results[0]["time"].len(), 201);
    let run = dir.join("run.parquet");
    let plots = dir.join("plots");
    let (ok, out, err) = vifs(&[
        "plot",
        run.to_str().unwrap(),
        "--package",
        tunnel.to_str().unwrap(),
        "--output-dir",
        plots.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    assert!(out.lines().count() > 3, "{out}");
    for svg in out.lines() {
        let text = std::fs::read_to_string(svg).unwrap();
        assert!(text.starts_with("<svg"), "{svg}");
    }
    let glb = dir.join("run.glb");
    let (ok, out, err) = vifs(&[
        "animate",
        run.to_str().unwrap(),
        "--package",
        tunnel.to_str().unwrap(),
        "--output",
        glb.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    assert!(out.contains("201 frames"), "{out}");
    assert_eq!(&std::fs::read(&glb).unwrap()[..4], b"glTF");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_table_of_text_is_refused_as_results() {
    let dir = std::env::temp_dir().join(format!("vifs-results-text-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("words.csv");
    std::fs::write(&path, "\"time\",\"body.x\"\n0.0,one\n").unwrap();
    let error = vifs_master::table::read_results(&path).unwrap_err();
    assert_eq!(error.kind(), vifs_master::error::Kind::Io);
    assert!(
        error.chain().contains("column body.x holds text"),
        "{error}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
