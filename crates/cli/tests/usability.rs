//! The command line for a user: the nearest names for a mistyped one, the shipped systems by
//! name, only the formats it writes, the attitude as Euler angles with a warning for a flight
//! that turns over, linearize's folder named by its set, and the exit statuses `--help` lists.
//! Needs the packages (`vifs package`).

use std::path::{Path, PathBuf};
use std::process::Command;

mod common;

use common::{package, root};
use vifs_master::table::{Column, Table};
use vifs_physics::linearize::{INPUT_NAMES, STATE_NAMES};

/// A folder of this test's own.
fn out_dir(name: &str) -> PathBuf {
    let dir = root().join("target/test-output/usability").join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Runs vifs in `cwd`; returns (exit status, stdout, stderr).
fn vifs_in<S: AsRef<std::ffi::OsStr>>(cwd: &Path, args: &[S]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_vifs"))
        .current_dir(cwd)
        .args(args)
        .output()
        .unwrap();
    (
        out.status.code().expect("vifs exits, not killed"),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// The one line vifs refuses `args` with (status 1), which should say `needle`.
fn refused<S: AsRef<std::ffi::OsStr> + std::fmt::Debug>(args: &[S], needle: &str) -> String {
    let (status, _, err) = vifs_in(&root(), args);
    assert_eq!(status, 1, "{args:?}: {err}");
    assert_eq!(err.lines().count(), 1, "one line: {err}");
    assert!(err.contains(needle), "{args:?}: {err} should say {needle}");
    err
}

#[test]
fn a_mistyped_name_gets_the_nearest() {
    let tethered = package("tethered");
    let t = tethered.to_str().unwrap();
    let mistakes: [(&[&str], &str); 7] = [
        (
            &["simulate", t, "--set", "aero.wing.lenght=0.01"],
            "aero.wing.lenght=0.01: aero has no variable wing.lenght (did you mean aero.wing.length?)",
        ),
        (
            &["simulate", t, "--set", "aeroo.wing.length=0.01"],
            "no component aeroo (did you mean aero?)",
        ),
        (
            &["simulate", t, "--set", "insect.mas=1e-4"],
            "nor a fact insect.mas (did you mean insect.mass?)",
        ),
        (
            &["simulate", t, "--parameter-set", "drosophila"],
            "no parameter set drosophila (did you mean Drosophila?)",
        ),
        (
            &["simulate", t, "--rate", "bdy=2"],
            "no component bdy (did you mean body?)",
        ),
        (
            &["linearize", "hover", "--parameter-set", "Robobee"],
            "(did you mean RoboBee?)",
        ),
        (
            &["sweep", t, "--vary", "aero.air.density=1.1:1.3:2"],
            "(did you mean aero.air_density?)",
        ),
    ];
    for (args, needle) in mistakes {
        refused(args, needle);
    }
    // a system by a name vifs does not ship is a usage error, with the nearest
    let (status, _, err) = vifs_in(&root(), &["simulate", "tunel"]);
    assert_eq!(status, 2, "{err}");
    assert!(
        err.contains("no such system (did you mean tunnel?)"),
        "{err}"
    );
}

#[test]
fn a_mistyped_recording_name_gets_the_nearest_not_every_output() {
    let dir = out_dir("variables");
    let csv = dir.join("run.csv");
    let (t, out) = (package("tethered"), csv.to_str().unwrap());
    let args = |pattern| {
        [
            "simulate",
            t.to_str().unwrap(),
            "--output",
            out,
            "--variables",
            pattern,
        ]
    };
    let err = refused(
        &args("body.positon.x"),
        "--variables body.positon.x matches no output (did you mean body.position.x?)",
    );
    assert!(
        !err.contains("angular_velocity"),
        "no list of outputs: {err}"
    );
    let err = refused(&args("zzz*"), "--variables zzz* matches no output");
    assert!(err.len() < 120, "no list of outputs: {err}");
    assert!(!csv.exists(), "nothing recorded");
}

#[test]
fn a_shipped_system_by_name_is_its_package() {
    let dir = out_dir("by-name");
    let (by_name, by_path) = (dir.join("by-name.csv"), dir.join("by-path.csv"));
    for (system, csv) in [
        ("tethered".to_owned(), &by_name),
        (package("tethered").display().to_string(), &by_path),
    ] {
        let args = ["simulate", &system, "--output", csv.to_str().unwrap()];
        let (status, _, err) = vifs_in(&dir, &args);
        assert_eq!(status, 0, "{err}");
    }
    let read = |p: &Path| std::fs::read(p).unwrap();
    assert_eq!(read(&by_name), read(&by_path));
    let (status, out, err) = vifs_in(&dir, &["info", "tunnel"]);
    assert_eq!(status, 0, "{err}");
    assert!(
        out.contains("parameter sets: Drosophila, MFI, RoboBee"),
        "{out}"
    );
    let (status, out, err) = vifs_in(&dir, &["info", "Aerodynamics"]);
    assert_eq!(status, 0, "{err}");
    assert!(out.starts_with("Aerodynamics (FMI 2.0"), "{out}");
}

#[test]
fn only_the_formats_vifs_writes_are_accepted() {
    let dir = out_dir("formats");
    let t = package("tethered");
    let to = |output: &Path| {
        let args = ["simulate", t.to_str().unwrap(), "--output"];
        args.map(str::to_owned)
            .into_iter()
            .chain([output.display().to_string()])
            .collect::<Vec<String>>()
    };
    for name in ["run.xlsx", "run.json", "run.csv.gz"] {
        let output = dir.join(name);
        let args = to(&output);
        let extension = name.rsplit('.').next().unwrap();
        refused(
            &args,
            &format!(
                "results are written as .csv (CSV) or .parquet (Apache Parquet), not .{extension}"
            ),
        );
        assert!(!output.exists() && !dir.join(format!("{name}.partial")).exists());
    }
    for name in ["run.CSV", "run.parquet"] {
        let output = dir.join(name);
        let args = to(&output);
        let (status, _, err) = vifs_in(&dir, &args);
        assert_eq!(status, 0, "{name}: {err}");
        assert_eq!(Table::load(&output).unwrap().rows(), 201, "{name}");
    }
}

/// The summary's `component.angle = value deg` lines, in degrees.
fn angles(summary: &str) -> Vec<(String, f64)> {
    summary
        .lines()
        .filter_map(|l| {
            let (name, value) = l.strip_prefix("  ")?.split_once(" = ")?;
            let degrees = value.strip_suffix(" deg")?.parse().unwrap();
            Some((name.to_owned(), degrees))
        })
        .collect()
}

/// The recorded column `name`.
fn column<'t>(table: &'t Table, name: &str) -> &'t [f64] {
    match table
        .names
        .iter()
        .zip(&table.columns)
        .find(|(n, _)| *n == name)
    {
        Some((_, Column::Float(values))) => values,
        _ => panic!("no column {name}"),
    }
}

/// Flies `system` with `args` to `stop` seconds; returns the summary, stderr and the results.
fn flight(name: &str, system: &str, args: &[&str], stop: &str) -> (String, String, Table) {
    let dir = out_dir(name);
    let csv = dir.join("run.csv");
    let mut all = vec!["simulate", system, "--stop-time", stop];
    all.extend(args);
    all.extend(["--output", csv.to_str().unwrap()]);
    let (status, out, err) = vifs_in(&dir, &all);
    assert_eq!(status, 0, "{err}");
    (out, err, Table::load(&csv).unwrap())
}

#[test]
fn the_summary_gives_the_attitude_as_euler_angles_and_a_tumble_a_warning() {
    // Drosophila's free flight pitches over backwards within 50 ms (its wingbeat is not trimmed)
    let (out, err, table) = flight(
        "tumble",
        "free_flight",
        &["--parameter-set", "Drosophila"],
        "0.05",
    );
    assert!(!out.contains("quaternion"), "{out}");
    let summary = angles(&out);
    let names: Vec<&str> = summary.iter().map(|(n, _)| n.as_str()).collect();
    assert_eq!(names, ["body.roll", "body.pitch", "body.yaw"], "{out}");
    // as the body's own roll, pitch and yaw outputs (ZYX) end, at three significant digits
    for (name, degrees) in &summary {
        let unit = column(&table, name).last().unwrap().to_degrees();
        let apart = (degrees - unit + 180.0).rem_euclid(360.0) - 180.0;
        assert!(
            apart.abs() <= 5e-3 * unit.abs().max(1.0),
            "{name}: {degrees} vs {unit}"
        );
    }
    // the warning: upside down (the dorsal axis below the horizon) first where the recording
    // shows it, within the watch's 10 points
    let time = column(&table, "time");
    let (roll, pitch) = (column(&table, "body.roll"), column(&table, "body.pitch"));
    let first = (0..time.len())
        .find(|&k| roll[k].cos() * pitch[k].cos() < 0.0)
        .expect("the flight turns over");
    let warning = err
        .lines()
        .find_map(|l| l.strip_prefix("vifs: warning: the body turned over: upside down at t = "))
        .unwrap_or_else(|| panic!("a warning: {err}"));
    let ms: f64 = warning.split(" ms").next().unwrap().parse().unwrap();
    assert!(
        ms * 1e-3 >= time[first] - 1e-9 && ms * 1e-3 <= time[(first + 10).min(time.len() - 1)],
        "{warning} vs first at {} s",
        time[first]
    );
    // upright flights get none
    for system in ["tethered", "tunnel"] {
        let (out, err, _) = flight(&format!("upright-{system}"), system, &[], "0.3");
        assert!(!err.contains("warning"), "{system}: {err}");
        assert_eq!(angles(&out).len(), 3, "{out}");
    }
}

#[test]
fn linearize_names_its_folder_by_the_set_and_writes_whole_headers() {
    let dir = out_dir("linearize");
    for (args, set) in [
        (vec!["linearize", "hover"], "MFI"),
        (
            vec!["linearize", "hover", "--parameter-set", "RoboBee"],
            "RoboBee",
        ),
    ] {
        let (status, out, err) = vifs_in(&dir, &args);
        assert_eq!(status, 0, "{err}");
        let folder = dir.join("out/linearize").join(set);
        let json = std::fs::read_to_string(folder.join("linear_model.json")).unwrap();
        assert!(
            json.contains(&format!("\"parameter_set\": \"{set}\"")),
            "{json}"
        );
        assert!(
            out.contains(&format!("written: out/linearize/{set}/")),
            "{out}"
        );
        // the report's matrices head their columns with the whole names
        let header = |matrix: &str| -> Vec<&str> {
            let mut lines = out.lines().skip_while(|l| !l.starts_with(matrix));
            lines.nth(1).unwrap().split_whitespace().collect()
        };
        assert_eq!(header("A (rows"), STATE_NAMES, "{out}");
        assert_eq!(header("B (rows"), INPUT_NAMES, "{out}");
    }
    assert!(!dir.join("out/linearize/bound").exists());
}

#[test]
fn the_help_lists_the_exit_statuses_the_commands_end_with() {
    let (status, help, _) = vifs_in(&root(), &["--help"]);
    assert_eq!(status, 0);
    let statuses: Vec<&str> = help
        .lines()
        .skip_while(|l| *l != "Exit status:")
        .filter_map(|l| l.strip_prefix("  ")?.split("  ").next())
        .filter(|s| !s.is_empty())
        .collect();
    assert_eq!(statuses, ["0", "1", "2", "3", "128 + n"], "{help}");
    assert_eq!(vifs_cli::exit::ENDED, 3);
    // 2: not understood; 1: refused
    assert_eq!(
        vifs_in(&root(), &["simulate", "tethered", "--step", "x"]).0,
        2
    );
    assert_eq!(vifs_in(&root(), &["simulate", "/nonexistent/x.ssp"]).0, 1);
}
