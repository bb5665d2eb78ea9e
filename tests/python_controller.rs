//! A controller from another exporter: tests/pythonfmu/PyFlightController.py, a PD hover law of
//! its own written in Python, packed by pythonfmu, replaces the project's FlightController in
//! hover.ssp and hovers the MFI for 1 s through the side gust, in the project's master and, from
//! the package `vifs replace` writes, in libcosim.
//!
//! A pythonfmu FMU's library calls the Python C API of the process that loads it (it links no
//! libpython): fmpy's and libcosimpy's Python has it, the `vifs` binary gets it preloaded
//! (`LD_PRELOAD`, the library of the venv's Python, as docs/replace.md shows).

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

use common::*;

/// Measured: the law holds the MFI within 9.4 mm of its start over the second (the project's
/// controller 3.3 mm), tilted at most 2.0 deg; libcosim's flight ends within 0.5 mm of ours.
const HELD: f64 = 0.015;
const TILT_DEG: f64 = 5.0;
const MASTERS_APART: f64 = 1e-3;

fn folder() -> PathBuf {
    let dir = root().join("target/test-output/python_controller");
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

/// The venv's libpython, which a pythonfmu FMU needs from its host.
fn libpython() -> String {
    run_python(&[
        "-c",
        "import os, sysconfig; print(os.path.join(sysconfig.get_config_var('LIBDIR'), sysconfig.get_config_var('INSTSONAME')))",
    ])
    .trim()
    .to_owned()
}

fn vifs(args: &[&str]) -> (String, String) {
    let out = Command::new(root().join("target/release/vifs"))
        .args(args)
        .env("LD_PRELOAD", libpython())
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(out.status.success(), "vifs {args:?}: {stderr}");
    (String::from_utf8_lossy(&out.stdout).into_owned(), stderr)
}

#[test]
fn a_python_controller_hovers_the_mfi_in_our_master_and_in_libcosim() {
    let dir = folder();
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
