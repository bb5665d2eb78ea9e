//! `vifs sweep` as a user runs it: the table's values against the scaling laws of quasi-steady
//! lift, a failed run recorded without stopping the sweep, resuming, and one-line refusals.
//! Needs the packages (`vifs package`).

use std::path::PathBuf;

mod common;

use common::{root, vifs};

/// The package as a command-line argument.
fn package(name: &str) -> String {
    common::package(name).to_str().unwrap().to_owned()
}

/// A fresh folder for one test.
fn out(name: &str) -> PathBuf {
    let dir = root().join("target/test-output/sweep").join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn sweep(args: &[&str]) -> String {
    let (ok, stdout, stderr) = vifs(&[&["sweep"], args].concat());
    assert!(ok, "{args:?}: {stderr}");
    stdout
}

/// The CSV table: its header and rows as text fields (the errors here hold no commas).
fn table(path: &PathBuf) -> (Vec<String>, Vec<Vec<String>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text
        .lines()
        .map(|l| l.split(',').map(String::from).collect::<Vec<_>>());
    (lines.next().unwrap(), lines.collect())
}

#[test]
fn lift_scales_with_the_square_of_the_frequency_and_the_table_resumes() {
    let dir = out("lift");
    let stem = dir.join("lift");
    let args = [
        package("tethered"),
        "--vary".into(),
        "aero.wing.length=0.010,0.012".into(),
        "--vary".into(),
        "wings.cmd.frequency=100:200:2".into(),
        "--stop-time".into(),
        "0.05".into(),
        "--output".into(),
        stem.to_str().unwrap().into(),
    ];
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let printed = sweep(&args);
    assert!(
        printed.contains("4 runs (4 new, 0 from the table before, 0 failed)"),
        "{printed}"
    );
    let csv = stem.with_extension("csv");
    let (header, rows) = table(&csv);
    assert_eq!(
        header,
        [
            "run",
            "aero.wing.length",
            "wings.cmd.frequency",
            "lift_weight",
            "power",
            "status",
            "crash_time",
            "crash_surface",
            "error",
            "wall_time"
        ]
    );
    let lift: Vec<f64> = rows.iter().map(|r| r[3].parse().unwrap()).collect();
    assert!(rows.iter().all(|r| r[5] == "ok"));
    // rows: (R, f) = (10, 100), (10, 200), (12, 100), (12, 200). The quasi-steady forces of the
    // kinematic wingbeat go with f^2 (velocities with f, accelerations with f^2; sample by sample
    // at equal phases to 1e-9). The wingbeat mean is a trapezoidal average between interpolated
    // stroke reversals, second order in the step: 3.9883, 3.9971, 3.9993 at 0.1, 0.05 and
    // 0.025 ms (100 and 50 samples per wingbeat here), so 0.4% here and 0.05% at a quarter step
    let f_ratios = |lift: &[f64]| [lift[1] / lift[0], lift[3] / lift[2]];
    for ratio in f_ratios(&lift) {
        assert!(
            (ratio - 4.0).abs() < 0.016,
            "lift at 200 Hz over 100 Hz: {ratio}"
        );
    }
    let fine = dir.join("fine");
    let mut fine_args = args.to_vec();
    fine_args.extend(["--step", "2.5e-5"]);
    *fine_args
        .iter_mut()
        .find(|a| **a == stem.to_str().unwrap())
        .unwrap() = fine.to_str().unwrap();
    sweep(&fine_args);
    let (_, fine_rows) = table(&fine.with_extension("csv"));
    let fine_lift: Vec<f64> = fine_rows.iter().map(|r| r[3].parse().unwrap()).collect();
    for ratio in f_ratios(&fine_lift) {
        assert!(
            (ratio - 4.0).abs() < 0.002,
            "at a quarter of the step: {ratio}"
        );
    }
    // the mean lift goes with R^3 at a fixed chord: the translational force does, the
    // added-mass force is the time derivative of a periodic momentum (its wingbeat mean zero),
    // and the rotational forces of pronation and supination, centred on the reversals, cancel;
    // measured 1.0003 R^3 at this step, 1.00002 R^3 at a quarter of it
    for (rows, tolerance) in [(&lift, 1e-3), (&fine_lift, 1e-4)] {
        let ratio = rows[2] / rows[0] / 1.2f64.powi(3);
        assert!((ratio - 1.0).abs() < tolerance, "lift over R^3: {ratio}");
    }

    let parquet = std::fs::read(stem.with_extension("parquet")).unwrap();
    assert!(parquet.starts_with(b"PAR1") && parquet.ends_with(b"PAR1"));

    // vifs plot of the table, Parquet or CSV: a heat map per metric over the two parameters,
    // each of the four cells labelled with its run's value
    for (table, plots) in [("parquet", "plots"), ("csv", "plots-csv")] {
        let plots = dir.join(plots);
        let (ok, printed, err) = vifs(&[
            "plot",
            stem.with_extension(table).to_str().unwrap(),
            "--output-dir",
            plots.to_str().unwrap(),
        ]);
        assert!(ok, "{err}");
        assert!(
            printed.contains("lift_weight.svg") && printed.contains("power.svg"),
            "{printed}"
        );
        let svg = std::fs::read_to_string(plots.join("lift_weight.svg")).unwrap();
        assert!(svg.contains("lift_weight over aero.wing.length and wings.cmd.frequency"));
        for value in &lift {
            let label = format!(">\n{}\n<", vifs_master::format::significant(*value, 3));
            assert!(svg.contains(&label), "{label}");
        }
        // units on both axes and on the colour bar (lift over weight is a ratio: N over kg
        // times m/s2), and the ticks on the levels themselves
        for text in [
            "aero.wing.length [m]",
            "wings.cmd.frequency [Hz]",
            "lift_weight [1]",
            ">\n0.01\n<",
            ">\n0.012\n<",
            ">\n100\n<",
            ">\n200\n<",
        ] {
            assert!(svg.contains(text), "{text}");
        }
    }

    // the same command again runs nothing; with a row lost (a sweep killed), only that row
    let again = sweep(&args);
    assert!(again.contains("(0 new, 4 from the table before"), "{again}");
    let text = std::fs::read_to_string(&csv).unwrap();
    let cut = text.trim_end().rsplit_once('\n').unwrap().0;
    std::fs::write(&csv, format!("{cut}\n3,0.012,200.0,1.2")).unwrap(); // and half a row
    let resumed = sweep(&args);
    assert!(
        resumed.contains("(1 new, 3 from the table before"),
        "{resumed}"
    );
    let (_, rows_again) = table(&csv);
    let columns = |rows: &[Vec<String>]| -> Vec<Vec<String>> {
        rows.iter().map(|r| r[..5].to_vec()).collect()
    };
    assert_eq!(
        columns(&rows_again),
        columns(&rows),
        "the same values, bit for bit"
    );
    // another stop time makes other rows: resuming onto this table is refused, naming it
    let mut longer: Vec<&str> = args.clone();
    longer[6] = "0.06";
    let (ok, _, stderr) = vifs(&[&["sweep"], longer.as_slice()].concat());
    assert!(!ok, "a table of another sweep resumed");
    assert!(
        stderr.contains("holds a sweep of another specification")
            && stderr.contains("stop_time 0.06 (the table's: 0.05)"),
        "{stderr}"
    );
    assert_eq!(table(&csv).1.len(), 4, "the table is left as it was");
}

#[test]
fn a_failed_run_is_recorded_with_its_reason_and_the_sweep_goes_on() {
    let dir = out("failed");
    let stem = dir.join("t");
    let printed = sweep(&[
        &package("free_flight"),
        "--vary",
        "aero.wing.length=0.011,-0.011",
        "--stop-time",
        "0.01",
        "--metric",
        "z=final:body.position.z",
        "--output",
        stem.to_str().unwrap(),
        "--trajectories",
        dir.join("runs").to_str().unwrap(),
    ]);
    assert!(printed.contains("1 failed"), "{printed}");
    let text = std::fs::read_to_string(stem.with_extension("csv")).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 3, "{text}");
    assert!(
        lines[1].starts_with("0,0.011,") && lines[1].contains(",ok,"),
        "{text}"
    );
    assert!(
        lines[2].starts_with("1,-0.011,NaN,failed,") && lines[2].contains("outside its range"),
        "{text}"
    );
    // the trajectory of the run that ran, ending at the row's final value
    let run = std::fs::read_to_string(dir.join("runs/run-00000.csv")).unwrap();
    assert_eq!(run.lines().count(), 102);
    let final_z: f64 = lines[1].split(',').nth(2).unwrap().parse().unwrap();
    assert!(final_z > 0.0);
    // the same command again keeps the failed row (the same point fails the same way);
    // --retry-failed runs it again, and only it
    let args = [
        package("free_flight"),
        "--vary".into(),
        "aero.wing.length=0.011,-0.011".into(),
        "--stop-time".into(),
        "0.01".into(),
        "--metric".into(),
        "z=final:body.position.z".into(),
        "--output".into(),
        stem.to_str().unwrap().into(),
    ];
    let mut args: Vec<&str> = args.iter().map(String::as_str).collect();
    let again = sweep(&args);
    assert!(
        again.contains("2 runs (0 new, 2 from the table before, 1 failed)"),
        "{again}"
    );
    args.push("--retry-failed");
    let retried = sweep(&args);
    assert!(
        retried.contains("2 runs (1 new, 1 from the table before, 1 failed)"),
        "{retried}"
    );
    let after = std::fs::read_to_string(stem.with_extension("csv")).unwrap();
    let without_times = |t: &str| -> Vec<String> {
        t.lines()
            .map(|l| l.rsplit_once(',').unwrap().0.to_owned())
            .collect()
    };
    assert_eq!(without_times(&after), without_times(&text));
    // one parameter: the metric against it, a line through the runs that ran
    let (ok, printed, err) = vifs(&["plot", stem.with_extension("csv").to_str().unwrap()]);
    assert!(ok && printed.contains("z.svg"), "{err}");
    let svg = std::fs::read_to_string(dir.join("z.svg")).unwrap();
    assert!(svg.contains("z against aero.wing.length") && svg.contains("<polyline"));
}

#[test]
fn bad_sweeps_are_refused_in_one_line() {
    let dir = out("refused");
    let stem = dir.join("t");
    let ff = package("free_flight");
    let cases: &[(&[&str], &str)] = &[
        (
            &["--vary", "aero.wing.length", "--metric", "final:body.pitch"],
            "expected component.variable=",
        ),
        (
            &["--vary", "aero.nope=1,2", "--metric", "final:body.pitch"],
            "aero has no variable nope",
        ),
        (
            &[
                "--vary",
                "aero.wing.length=0.01:0.02",
                "--metric",
                "final:body.pitch",
            ],
            "give --samples",
        ),
        (
            &[
                "--vary",
                "aero.wing.length=0.01,0.02",
                "--samples",
                "3",
                "--metric",
                "final:body.pitch",
            ],
            "needs a range",
        ),
        (
            &[
                "--vary",
                "aero.wing.length=0.01:0.02:0",
                "--metric",
                "final:body.pitch",
            ],
            "count of values",
        ),
        (&["--metric", "max:aero.nope"], "no output aero.nope"),
        (&["--metric", "median:aero.force.z"], "no kind median"),
        (&[], "no ready-made metrics"),
    ];
    for (args, needle) in cases {
        let all = [&[ff.as_str(), "--output", stem.to_str().unwrap()], *args].concat();
        let (ok, _, err) = vifs(&[&["sweep"], all.as_slice()].concat());
        assert!(
            !ok && err.lines().count() == 1 && err.contains(needle),
            "{args:?}: {err}"
        );
    }
    // a table of another design is not overwritten
    sweep(&[
        &ff,
        "--metric",
        "final:body.pitch",
        "--stop-time",
        "0.001",
        "--output",
        stem.to_str().unwrap(),
    ]);
    let (ok, _, err) = vifs(&[
        "sweep",
        &ff,
        "--metric",
        "final:body.roll",
        "--output",
        stem.to_str().unwrap(),
    ]);
    assert!(!ok && err.contains("holds another sweep"), "{err}");
}

#[test]
fn a_sweep_unpacks_its_fmus_once_and_removes_them_with_it() {
    use vifs_master::sweep::{Settings, Spec, Sweep, run};
    let dir = out("unpack-once");
    let unpack = dir.join("unpacked");
    std::fs::create_dir_all(&unpack).unwrap();
    let spec = Spec {
        package: root().join("target/ssp/tethered.ssp"),
        vary: vec!["wings.cmd.frequency=100:200:6".into()],
        stop_time: Some(0.002),
        ..Spec::default()
    };
    let design = Sweep::new(spec).unwrap();
    let settings = Settings {
        jobs: Some(2),
        unpack_dir: Some(unpack.clone()),
        ..Settings::default()
    };
    let report = run(&design, &dir.join("t"), &settings).unwrap();
    assert_eq!((report.runs, report.failed), (6, 0));
    // six runs on two threads, one run folder holding one folder per FMU of the package (and
    // its owner's lock), held by the sweep
    let entries = |dir: &std::path::Path| std::fs::read_dir(dir).unwrap().count();
    let runs: Vec<_> = std::fs::read_dir(&unpack).unwrap().collect();
    assert_eq!(runs.len(), 1);
    let components = vifs_master::ssp::Package::open(&design.spec.package)
        .unwrap()
        .ssd
        .components
        .len();
    assert_eq!(entries(&runs[0].as_ref().unwrap().path()), components + 1);
    drop(design);
    assert_eq!(entries(&unpack), 0);
}

#[test]
fn a_sample_of_two_ranges_is_plotted_as_points_not_as_a_grid() {
    let dir = out("sampled");
    let stem = dir.join("t");
    sweep(&[
        &package("free_flight"),
        "--vary",
        "aero.wing.length=0.010:0.012",
        "--vary",
        "body.mass=9e-5:1.1e-4",
        "--samples",
        "6",
        "--stop-time",
        "0.01",
        "--metric",
        "z=final:body.position.z",
        "--metric",
        "settle:body.position.z<0.001",
        "--output",
        stem.to_str().unwrap(),
    ]);
    let plots = dir.join("plots");
    let (ok, printed, err) = vifs(&[
        "plot",
        stem.with_extension("csv").to_str().unwrap(),
        "--output-dir",
        plots.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    // six distinct values of each parameter fill 6 of the 36 cells of their grid: no heat map,
    // each run a point over both parameters and against each
    let svg = std::fs::read_to_string(plots.join("z.svg")).unwrap();
    assert!(svg.contains("z over aero.wing.length and body.mass (every run)"));
    assert_eq!(svg.matches("<circle").count(), 6);
    for text in ["aero.wing.length [m]", "body.mass [kg]"] {
        assert!(svg.contains(text), "{text}");
    }
    // a metric named by the user: the table keeps its name, not its text, so not its unit
    assert!(svg.contains(">\nz\n<"));
    assert!(printed.contains("z_vs_body.mass.svg"), "{printed}");
    // a metric named by its text: a settling time, in seconds
    let settle = plots.join("settle_body_position_z_0_001.svg");
    let settle = std::fs::read_to_string(settle).unwrap();
    assert!(
        settle.contains("settle:body.position.z&lt;0.001 [s]"),
        "{settle}"
    );
}
