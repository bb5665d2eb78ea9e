//! A controller from another exporter: tests/pythonfmu/PyFlightController.py, a PD hover law of
//! its own written in Python, packed by pythonfmu, replaces the project's FlightController in
//! hover.ssp and hovers the MFI for 1 s through the side gust, in the project's master and, from
//! the package `vifs replace` writes, in libcosim.
//!
//! A pythonfmu FMU's library calls the Python C API of the process that loads it (it links no
//! libpython): fmpy's and libcosimpy's Python has it; the `vifs` binary and this test's process,
//! which are not Python, load the library of `VIFS_PYTHON`'s Python when the loader names the
//! API's symbols as missing (vifs_master::python_host), with no preload.

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

use common::*;

/// Measured: the law holds the MFI within 9.4 mm of its start over the second (the project's
/// controller 2.8 mm), tilted at most 2.0 deg; libcosim's flight ends within 0.5 mm of ours.
const HELD: f64 = 0.015;
const TILT_DEG: f64 = 5.0;
const MASTERS_APART: f64 = 1e-3;

/// This test's own folder.
fn folder(test: &str) -> PathBuf {
    let dir = root()
        .join("target/test-output/python_controller")
        .join(test);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The Python law packed by pythonfmu into `dir`.
fn build(dir: &Path) -> PathBuf {
    let script = root().join("tests/pythonfmu/PyFlightController.py");
    run_python(&[
        "-m".as_ref(),
        "pythonfmu".as_ref(),
        "build".as_ref(),
        "-f".as_ref(),
        script.as_os_str(),
        "-d".as_ref(),
        dir.as_os_str(),
    ]);
    dir.join("PyFlightController.fmu")
}

fn vifs(args: &[&str]) -> (String, String) {
    let out = Command::new(root().join("target/release/vifs"))
        .args(args)
        .env("VIFS_PYTHON", python())
        .env_remove("LD_PRELOAD")
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(out.status.success(), "vifs {args:?}: {stderr}");
    (String::from_utf8_lossy(&out.stdout).into_owned(), stderr)
}

#[test]
fn a_python_controller_hovers_the_mfi_in_our_master_and_in_libcosim() {
    let dir = folder("hover");
    let fmu = build(&dir);
    let hover = root().join("target/ssp/hover.ssp");
    let replace = format!("controller={}", fmu.display());
    let csv = dir.join("hover.csv");
    let (_, stderr) = vifs(&[
        "simulate",
        hover.to_str().unwrap(),
        "--replace",
        &replace,
        "--output",
        csv.to_str().unwrap(),
    ]);
    // it reads the sensors, not the eyes nor the ground truth, and has none of our parameters
    assert!(stderr.contains("no input ventral_eye.response"), "{stderr}");
    assert!(
        stderr.contains("skipped: estimator.gyro_bandwidth"),
        "{stderr}"
    );
    let (names, flight) = read_csv(&csv);
    let column = |n: &str| names.iter().position(|c| c == n).unwrap();
    let position = ["x", "y", "z"].map(|a| column(&format!("body.position.{a}")));
    let (roll, pitch) = (column("body.roll"), column("body.pitch"));
    assert!(
        (flight.last().unwrap()[0] - 1.0).abs() < 1e-9,
        "a whole second"
    );
    let distance = |r: &Vec<f64>| position.map(|i| r[i] * r[i]).iter().sum::<f64>().sqrt();
    let held = flight.iter().map(distance).fold(0.0, f64::max);
    let tilt = flight
        .iter()
        .map(|r| r[roll].abs().max(r[pitch].abs()))
        .fold(0.0, f64::max)
        .to_degrees();
    println!(
        "the Python law over 1 s: within {:.2} mm, tilted at most {tilt:.2} deg",
        held * 1e3
    );
    assert!(held < HELD, "{held} m from the start");
    assert!(tilt < TILT_DEG, "{tilt} deg");
    // the gust moved it: the law held against something
    assert!(held > 1e-3, "{held}");

    // the package written with it, in libcosim (its Python gives the FMU the C API)
    let written = dir.join("hover-python.ssp");
    vifs(&[
        "replace",
        hover.to_str().unwrap(),
        &replace,
        "--output",
        written.to_str().unwrap(),
    ]);
    let script = root().join("tests/masters/libcosim_run.py");
    let theirs = rows(&run_python(&[
        script.to_str().unwrap(),
        written.to_str().unwrap(),
        "1.0",
        "body.position.x,body.position.y,body.position.z",
    ]));
    let last = theirs.last().unwrap();
    let ours = flight.last().unwrap();
    for (k, &i) in position.iter().enumerate() {
        println!(
            "position {k}: ours {:.3} mm, libcosim {:.3} mm",
            ours[i] * 1e3,
            last[k] * 1e3
        );
        assert!(
            (ours[i] - last[k]).abs() < MASTERS_APART,
            "{} vs {}",
            ours[i],
            last[k]
        );
    }
}

/// The final value of `column` in the trajectory `csv`.
fn last(csv: &Path, column: &str) -> f64 {
    let (names, rows) = read_csv(csv);
    let i = names.iter().position(|c| c == column).unwrap();
    rows.last().unwrap()[i]
}

#[test]
fn a_sweep_flies_the_controller_as_each_fmu_crossed_with_the_gust() {
    use vifs_master::sweep::{Settings, Spec, Sweep, run};
    let dir = folder("sweep");
    let python_fmu = build(&dir);
    let hover = root().join("target/ssp/hover.ssp");
    let ours = fmu("FlightController");
    let controllers = [("ours", ours.as_path()), ("python", python_fmu.as_path())];
    let peaks = ["0.0", "0.3"];
    let levels: Vec<String> = controllers
        .iter()
        .map(|(label, path)| format!("{label}={}", path.display()))
        .collect();
    let spec = Spec {
        package: hover.clone(),
        vary: vec![
            format!("controller={}", levels.join(",")),
            format!("wind.gust.peak={}", peaks.join(",")),
        ],
        metrics: vec![
            "y=final:body.position.y".into(),
            "z=final:body.position.z".into(),
        ],
        stop_time: Some(0.5),
        ..Spec::default()
    };
    // in this process, which is not Python (the libpython of $VIFS_PYTHON, which scripts/test
    // sets, else of python3), the Python law's FMU gets its C API all the same
    let sweep = Sweep::new(spec).unwrap();
    assert_eq!(sweep.len(), 4, "one run per combination");
    // each FMU checked once, before any run, its notes naming the label
    assert!(
        sweep
            .notes()
            .iter()
            .any(|n| n.starts_with("controller as python: warning:")
                && n.contains("no input ventral_eye.response")),
        "{:?}",
        sweep.notes()
    );
    let stem = dir.join("table");
    let _ = std::fs::remove_file(stem.with_extension("csv"));
    let settings = Settings {
        jobs: Some(2),
        ..Settings::default()
    };
    let report = run(&sweep, &stem, &settings).unwrap();
    assert_eq!((report.runs, report.failed), (4, 0));
    let (names, rows) = read_table(&stem.with_extension("csv"));
    assert_eq!(names[..3], ["run", "controller", "wind.gust.peak"]);
    let mut finals = Vec::new();
    for (i, row) in rows.iter().enumerate() {
        // the FMUs vary slowest; each row as `vifs simulate --replace` flies it alone
        let (label, path) = controllers[i / 2];
        let peak = peaks[i % 2];
        assert_eq!((row[1].as_str(), row[5].as_str()), (label, "ok"), "{row:?}");
        assert_eq!(row[2].parse::<f64>().unwrap(), peak.parse::<f64>().unwrap());
        let csv = dir.join(format!("alone-{i}.csv"));
        vifs(&[
            "simulate",
            hover.to_str().unwrap(),
            "--replace",
            &format!("controller={}", path.display()),
            "--set",
            &format!("wind.gust.peak={peak}"),
            "--stop-time",
            "0.5",
            "--output",
            csv.to_str().unwrap(),
        ]);
        let swept = [
            row[3].parse::<f64>().unwrap(),
            row[4].parse::<f64>().unwrap(),
        ];
        let alone = [last(&csv, "body.position.y"), last(&csv, "body.position.z")];
        println!(
            "{label}, gust {peak} m/s: y {:.4} mm, z {:.4} mm",
            swept[0] * 1e3,
            swept[1] * 1e3
        );
        assert_eq!(
            swept, alone,
            "run {i}: the sweep's row and the flight alone"
        );
        finals.push(swept);
    }
    // four different flights: the gust moves each controller, the two laws differ
    for i in 0..4 {
        for j in 0..i {
            let apart = (finals[i][0] - finals[j][0]).abs() + (finals[i][1] - finals[j][1]).abs();
            assert!(apart > 1e-6, "runs {j} and {i}: {apart} m apart");
        }
    }
    // plotted per controller, each in its own folder
    let plots = dir.join("plots");
    let table = stem.with_extension("csv");
    let _ = std::fs::remove_dir_all(&plots);
    vifs(&[
        "plot",
        table.to_str().unwrap(),
        "--output-dir",
        plots.to_str().unwrap(),
    ]);
    for label in ["ours", "python"] {
        assert!(plots.join(label).join("y.svg").is_file(), "{label}");
    }
    // run again, it resumes: every row from the table
    let again = run(&Sweep::new(sweep.spec.clone()).unwrap(), &stem, &settings).unwrap();
    assert_eq!((again.runs, again.kept), (0, 4));
}

/// A sweep table's header and rows as texts (no field of these rows holds a comma).
fn read_table(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text
        .lines()
        .map(|l| l.split(',').map(String::from).collect());
    (lines.next().unwrap(), lines.collect())
}
