//! The same SSP package with the same step in four masters: the project's own (`vifs simulate`),
//! an fmpy loop over FMU2Slave instances (Gauss-Seidel in the same order), fmpy's own SSP runner
//! (`fmpy.ssp.simulation.simulate_ssp`) and libcosim (the last two exchange values between steps,
//! Jacobi-style). Every system runs in each.

mod common;

use common::*;

const COLUMNS: [&str; 4] = [
    "body.position.z",
    "body.velocity.x",
    "body.pitch",
    "aero.force.z",
];
const STOP: f64 = 0.05;

fn package(name: &str) -> std::path::PathBuf {
    let path = root().join("target/ssp").join(format!("{name}.ssp"));
    assert!(
        path.exists(),
        "run `cargo run -p vifs-cli -- package` first"
    );
    path
}

/// The CSV a test's run of the project's master writes (one per test, so they may run at once).
fn own_csv(name: &str, test: &str) -> std::path::PathBuf {
    root().join(format!("target/test-output/masters-{name}-{test}.csv"))
}

/// Rows of COLUMNS at t = 0, h, 2h, ... from the project's master; `hold_inputs` as fmpy's loop,
/// which sends no input derivatives.
fn own(name: &str, test: &str, hold_inputs: bool) -> Vec<Vec<f64>> {
    own_run(name, test, STOP, &COLUMNS, hold_inputs)
}

/// Rows of `columns` at t = 0, h, 2h, ... to `stop` from the project's master, every unit at the
/// base step (the other masters ignore the package's rates).
fn own_run(
    name: &str,
    test: &str,
    stop: f64,
    columns: &[&str],
    hold_inputs: bool,
) -> Vec<Vec<f64>> {
    let csv = own_csv(name, test);
    std::fs::create_dir_all(csv.parent().unwrap()).unwrap();
    let options = vifs_master::run::Options {
        stop_time: Some(stop),
        output: Some(csv.clone()),
        hold_inputs,
        rates: if name == "tunnel" {
            vec!["eyes=1".into()]
        } else {
            Vec::new()
        },
        ..Default::default()
    };
    vifs_master::run::simulate(&package(name), &options).unwrap();
    let text = std::fs::read_to_string(csv).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines
        .next()
        .unwrap()
        .split(',')
        .map(|h| h.trim_matches('"'))
        .collect();
    let index: Vec<usize> = columns
        .iter()
        .map(|c| header.iter().position(|h| h == c).unwrap())
        .collect();
    lines
        .map(|l| l.split(',').collect::<Vec<_>>())
        .map(|f| index.iter().map(|&i| f[i].parse().unwrap()).collect())
        .collect()
}

/// Runs `tests/masters/<script>` with the package, stop time and columns; parses its rows.
fn python(script: &str, args: &[&str]) -> Vec<Vec<f64>> {
    let path = root().join("tests/masters").join(script);
    rows(&run_python(&[&[path.to_str().unwrap()], args].concat()))
}

#[test]
fn own_master_and_an_fmpy_loop_give_the_same_trajectory() {
    // the loop sends no input derivatives, so the own master holds the inputs too
    let ours = own("free_flight", "fmpy-loop", true);
    let theirs = python(
        "fmpy_loop.py",
        &[
            package("free_flight").to_str().unwrap(),
            &STOP.to_string(),
            &COLUMNS.join(","),
        ],
    );
    assert_eq!(ours.len(), theirs.len());
    // the same FMUs, the same order, the same step: identical up to text formatting
    for (k, (a, b)) in ours.iter().zip(&theirs).enumerate() {
        for (x, y) in a.iter().zip(b) {
            assert!(
                (x - y).abs() <= 1e-12 * y.abs().max(1e-9),
                "step {k}: {x} vs {y}"
            );
        }
    }
    assert!(ours.last().unwrap()[0] > 1e-3, "the insect climbs");
}

#[test]
fn fmpy_reads_our_csv() {
    let ours = own("free_flight", "fmpy-csv", false);
    let csv = own_csv("free_flight", "fmpy-csv");
    let script = r#"
import sys
from fmpy.util import read_csv
ours = read_csv(sys.argv[1])
print(len(ours), ours['aero.force.z'].mean())
"#;
    let v: Vec<f64> = run_python(&["-c", script, csv.to_str().unwrap()])
        .split_whitespace()
        .map(|x| x.parse().unwrap())
        .collect();
    assert_eq!(v[0] as usize, ours.len(), "fmpy reads every row of our CSV");
    let mean: f64 = ours.iter().map(|r| r[3]).sum::<f64>() / ours.len() as f64;
    assert!(
        (v[1] / mean - 1.0).abs() < 1e-12,
        "fmpy reads the values we wrote"
    );
}

/// What each system is compared on: the outputs, and the run's length (its DefaultExperiment).
fn compared(name: &str) -> (f64, &'static [&'static str]) {
    const FLIGHT: &[&str] = &[
        "body.position.x",
        "body.position.y",
        "body.position.z",
        "aero.force.z",
    ];
    match name {
        "grating" => (
            1.0,
            &[
                "eyes.left_eye.response",
                "eyes.right_eye.response",
                "body.position.z",
            ],
        ),
        "tethered" => (0.02, &COLUMNS),
        "free_flight" => (0.1, &COLUMNS),
        "hover" => (1.0, FLIGHT),
        "tunnel" => (1.5, FLIGHT),
        "solar_hover" => (
            0.5,
            &[
                "body.position.x",
                "body.position.y",
                "body.position.z",
                "power.store.energy",
            ],
        ),
        _ => panic!("no system {name}"),
    }
}

const SYSTEMS: [&str; 6] = [
    "grating",
    "tethered",
    "free_flight",
    "hover",
    "tunnel",
    "solar_hover",
];

/// Checks another master's rows (at t = h, 2h, ...) of `compared(name)` against ours (at t = 0,
/// h, ...). fmpy's SSP runner and libcosim both hand each output to the next step (Jacobi: a
/// delay of one 0.1 ms step on every link, a sixty-seventh of a wingbeat), and fmpy's sets every
/// input to 0 for its first step; the tolerances are for that, per system:
/// - grating: the body held still, so the eyes see the same drift: within 2% of the response's
///   range (libcosim 1.0%, fmpy 1e-14);
/// - tethered: the tether holds (z = 0) and the mean lift agrees within 1% (0.3%);
/// - free_flight: mean lift within 1% (0.2%), climb within 2% (0.5%); pitch within 30% (both
///   21%, on either side: its drift is the small mean of a large torque swinging with the
///   wingbeat, and the delay shifts that torque's phase against the body's pitching);
/// - hover: every position within 2 mm of ours at every point (sensor noise and a gust on a
///   hover held within 1.2 mm; fmpy 0.8 mm, libcosim 1.6 mm), mean lift within 1%;
/// - tunnel: the gust's peak offset within 6% (fmpy 1.1%, libcosim 3.8%), the distance flown
///   within 1.5% (0.4%, 0.8%), height within 2 mm (0.8, 1.0 mm), back on the midline;
/// - solar_hover: every position within 2 mm of ours (fmpy 0.8 mm), the energy the store gave
///   over 0.5 s within 3% (fmpy 2.1%: its first step gives the drive a bus of 0 V, so its first
///   wingbeat starts short and the controller makes up for it).
fn agree(master: &str, name: &str, ours: &[Vec<f64>], theirs: &[Vec<f64>]) {
    let n = theirs.len().min(ours.len() - 1);
    assert!(n + 2 >= ours.len(), "{master} {name}: {n} rows");
    let ours = &ours[1..=n];
    let theirs = &theirs[..n];
    let mean = |rows: &[Vec<f64>], k: usize| rows.iter().map(|r| r[k]).sum::<f64>() / n as f64;
    let relative = |a: f64, b: f64| (b / a - 1.0).abs();
    let (last_ours, last_theirs) = (&ours[n - 1], &theirs[n - 1]);
    let largest = |k: usize| {
        ours.iter()
            .zip(theirs)
            .map(|(a, b)| (a[k] - b[k]).abs())
            .fold(0.0, f64::max)
    };
    println!(
        "{master} {name}: {n} rows, final {last_theirs:?} against ours {last_ours:?}, largest differences {:?}",
        (0..ours[0].len()).map(largest).collect::<Vec<_>>()
    );
    match name {
        "grating" => {
            let range = ours.iter().map(|r| r[0]).fold(0.0, f64::max)
                - ours.iter().map(|r| r[0]).fold(0.0, f64::min);
            assert!(range > 1.0, "the drifting wall is seen: {range}");
            assert!(largest(0) <= 0.02 * range, "{master}: left eye");
            assert!(largest(1) <= 0.02 * range, "{master}: right eye");
            assert_eq!(largest(2), 0.0, "{master}: the body is held");
        }
        "tethered" => {
            assert!(
                ours.iter().chain(theirs).all(|r| r[0] == 0.0),
                "{master}: the tether holds"
            );
            assert!(
                relative(mean(ours, 3), mean(theirs, 3)) < 0.01,
                "{master}: lift"
            );
        }
        "free_flight" => {
            assert!(
                relative(mean(ours, 3), mean(theirs, 3)) < 0.01,
                "{master}: lift"
            );
            assert!(
                relative(last_ours[0], last_theirs[0]) < 0.02,
                "{master}: climb"
            );
            assert!(
                relative(last_ours[2], last_theirs[2]) < 0.3,
                "{master}: pitch"
            );
        }
        "hover" => {
            for k in 0..3 {
                assert!(largest(k) < 2e-3, "{master}: position {k}");
            }
            assert!(
                relative(mean(ours, 3), mean(theirs, 3)) < 0.01,
                "{master}: lift"
            );
        }
        "tunnel" => {
            let peak = |rows: &[Vec<f64>]| rows.iter().map(|r| r[1]).fold(0.0, f64::min);
            assert!(
                relative(peak(ours), peak(theirs)) < 0.06,
                "{master}: peak offset"
            );
            assert!(
                relative(last_ours[0], last_theirs[0]) < 0.015,
                "{master}: distance"
            );
            // the height is the estimator's, pulled toward the ventral eye through a 0.1 Hz
            // crossover, the eye's scale learned against dead reckoning over the first second
            // of its reading: the masters' exchange order (inputs held, the eyes every step)
            // biases the dead reckoning differently, and the scale keeps that bias (libcosim
            // 4.06 mm below ours at most, -2.85 mm against our +1.21 mm at 1.5 s: each within
            // the tunnel's 3 mm of its start)
            assert!(largest(2) < 4.5e-3, "{master}: height {}", largest(2));
            assert!(
                last_theirs[2].abs() < 3e-3,
                "{master}: its height {}",
                last_theirs[2]
            );
            assert!(last_theirs[1].abs() < 5e-3, "{master}: back on the midline");
        }
        "solar_hover" => {
            for k in 0..3 {
                assert!(largest(k) < 2e-3, "{master}: position {k}");
            }
            let given = |rows: &[Vec<f64>], last: &[f64]| rows[0][3] - last[3];
            assert!(
                relative(given(ours, last_ours), given(theirs, last_theirs)) < 0.03,
                "{master}: energy from the store"
            );
        }
        _ => unreachable!(),
    }
}

#[test]
fn fmpy_ssp_runner_runs_every_system_with_the_package_parameters() {
    // simulate_ssp ignores the SSD's bindings; the package's sets go in by its parameter_set=
    // argument (tests/masters/fmpy_ssp.py --bound, as the README shows)
    for name in SYSTEMS {
        let (stop, columns) = compared(name);
        let ours = own_run(name, "fmpy-ssp", stop, columns, true);
        let theirs: Vec<Vec<f64>> = python(
            "fmpy_ssp.py",
            &[
                package(name).to_str().unwrap(),
                &stop.to_string(),
                &columns.join(","),
                "--bound",
            ],
        )
        .into_iter()
        .map(|row| row[1..].to_vec())
        .collect();
        agree("fmpy", name, &ours, &theirs);
    }
}

#[test]
fn fmpy_ssp_runner_without_parameters_runs_the_units_start_values() {
    // tethered.ssp's tether and air coupling are the system's own values, bound in its SSVs: fmpy
    // without parameter_set= flies the free body of the start values, as ours does when told so
    let columns = ["body.position.z", "aero.force.z"];
    let theirs = python(
        "fmpy_ssp.py",
        &[
            package("tethered").to_str().unwrap(),
            "0.02",
            &columns.join(","),
        ],
    );
    let csv = own_csv("tethered", "fmpy-unbound");
    let options = vifs_master::run::Options {
        stop_time: Some(0.02),
        output: Some(csv.clone()),
        hold_inputs: true,
        assignments: vec![
            "body.tethered=false".into(),
            "wings.air_coupling=false".into(),
        ],
        ..Default::default()
    };
    std::fs::create_dir_all(csv.parent().unwrap()).unwrap();
    vifs_master::run::simulate(&package("tethered"), &options).unwrap();
    let table = vifs_master::table::Table::load(&csv).unwrap();
    let column =
        |name: &str| match &table.columns[table.names.iter().position(|n| n == name).unwrap()] {
            vifs_master::table::Column::Float(v) => v.clone(),
            _ => panic!("{name} is not a number column"),
        };
    let z = column("body.position.z");
    let end = theirs.len().min(z.len() - 1);
    let (z_ours, z_theirs) = (z[end], theirs[end - 1][1]);
    println!("unbound tethered: the body rises {z_theirs:.3e} m in fmpy, {z_ours:.3e} m in ours");
    assert!(z_theirs > 1e-4, "the body is free in fmpy: {z_theirs}");
    // the climb from rest starts a step late in fmpy (its first step has no force, each link
    // one step's delay): 4.6% lower after 0.02 s
    assert!(
        (z_theirs / z_ours - 1.0).abs() < 0.1,
        "{z_ours} vs {z_theirs}"
    );
}

#[test]
fn libcosim_runs_every_system() {
    // libcosim applies the package's bindings itself
    for name in SYSTEMS {
        let (stop, columns) = compared(name);
        let ours = own_run(name, "libcosim-all", stop, columns, true);
        let theirs = python(
            "libcosim_run.py",
            &[
                package(name).to_str().unwrap(),
                &stop.to_string(),
                &columns.join(","),
            ],
        );
        agree("libcosim", name, &ours, &theirs);
    }
}

#[test]
fn libcosim_stops_where_the_body_touches_a_surface() {
    // the controller told a 0.4 m tunnel flies into a surface of the 0.1 m one (its floor, 50 mm
    // below, with the present controller): BodyDynamics' fmi2Discard ends libcosim's run there,
    // the last point within a step of the body touching it (a radius, 2 mm, off it)
    let rows = python(
        "libcosim_run.py",
        &[
            package("tunnel").to_str().unwrap(),
            "3",
            "body.position.y,body.position.z",
            "controller.tunnel.width=1.0",
        ],
    );
    let steps = rows.len() as f64;
    assert!(steps > 3000.0 && steps < 29_000.0, "{steps} steps");
    let gaps = |r: &Vec<f64>| [0.05 - r[0], 0.05 + r[0], r[1] + 0.05];
    let nearest = gaps(rows.last().unwrap())
        .into_iter()
        .fold(f64::INFINITY, f64::min);
    assert!((nearest - 0.002).abs() < 1e-3, "{nearest} m off at the end");
    assert!(rows.iter().all(|r| gaps(r).iter().all(|&g| g > 0.001)));
}
