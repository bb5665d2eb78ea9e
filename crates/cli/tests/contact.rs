//! A contact ends the flight: the tunnel flown by a controller told the wrong width (1 m for
//! the 0.1 m tunnel the eyes see and the body touches: its centring, which scales the eyes'
//! imbalance by the half-width, ten times too strong) ends on a surface (with the present
//! controller the right wall; told 0.4 m it learns its ventral scale and centres on), in the
//! master, through `vifs simulate` (exit status 3, the message, results to the instant) and as
//! a sweep's crashed row; the right width flies on to the stop time.

mod common;

use std::process::Command;

use common::*;
use vifs_master::run::{Options, simulate};
use vifs_master::sweep::{Settings, Spec, Status, Sweep};

const WRONG_WIDTH: &str = "controller.tunnel.width=1.0";
/// The tunnel's half-width [m] and the MFI body's radius (shape.radius, its reach across).
const HALF_WIDTH: f64 = 0.05;
const RADIUS: f64 = 0.002;
/// How far below the start the tunnel's floor is [m].
const FLOOR_DEPTH: f64 = 0.05;

fn out(name: &str) -> std::path::PathBuf {
    let dir = root().join("target/test-output/contact");
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

/// The results end at the contact: every row on the grid of 0.1 ms but the last, which is at
/// `time`, the body there touching a wall or the floor 50 mm below (its centre of mass about a
/// radius off it, wherever its attitude turns the cylinder) and never beyond it before;
/// `contact.surface` names the surface there only. Returns the surface's name.
fn check_ends_on_a_surface(csv: &std::path::Path, time: f64) -> &'static str {
    let columns = vifs_master::table::read_results(csv).unwrap();
    let (t, y, z, surface) = (
        &columns["time"],
        &columns["body.position.y"],
        &columns["body.position.z"],
        &columns["body.contact.surface"],
    );
    let n = t.len();
    assert_eq!(t[n - 1], time);
    assert!(time > t[n - 2] && time - t[n - 2] <= 1e-4 * (1.0 + 1e-9));
    // the distance to each surface, never less than about a radius
    let gaps = |k: usize| [HALF_WIDTH - y[k], HALF_WIDTH + y[k], z[k] + FLOOR_DEPTH];
    assert!((0..n).all(|k| gaps(k).iter().all(|&gap| gap > RADIUS - 1e-3)));
    let (names, code) = (["left wall", "right wall", "floor"], surface[n - 1]);
    assert!([1.0, 2.0, 3.0].contains(&code), "surface {code}");
    let gap = gaps(n - 1)[code as usize - 1];
    assert!(
        (gap - RADIUS).abs() < 1e-3,
        "{gap} m off the surface at the contact"
    );
    assert!(surface[..n - 1].iter().all(|&s| s == 0.0));
    names[code as usize - 1]
}

#[test]
fn a_controller_told_the_wrong_width_ends_the_flight_on_a_surface() {
    let csv = out("master-wrong-width.csv");
    let options = Options {
        stop_time: Some(3.0),
        assignments: vec![WRONG_WIDTH.into()],
        output: Some(csv.clone()),
        ..Options::default()
    };
    let summary = simulate(&package("tunnel"), &options).unwrap();
    let ended = summary.ended.expect("a contact");
    assert_eq!(ended.component, "body");
    assert!(ended.time > 0.3 && ended.time < 3.0, "{}", ended.time);
    assert_eq!(summary.stop_time, ended.time);
    let surface = check_ends_on_a_surface(&csv, ended.time);
    assert!(
        ended
            .reason
            .starts_with(&format!("the body touched the {surface} at t = ")),
        "{}",
        ended.reason
    );
    // the right width: the MFI's flight stays inside to the stop time
    let options = Options {
        stop_time: Some(1.5),
        ..Options::default()
    };
    assert_eq!(simulate(&package("tunnel"), &options).unwrap().ended, None);
}

#[test]
fn vifs_simulate_stops_at_the_contact_with_its_message_and_status_3() {
    let csv = out("cli-wrong-width.csv");
    let result = Command::new(env!("CARGO_BIN_EXE_vifs"))
        .args(["simulate", package("tunnel").to_str().unwrap()])
        .args(["--stop-time", "3", "--set", WRONG_WIDTH, "--output"])
        .arg(&csv)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&result.stderr);
    assert_eq!(result.status.code(), Some(3), "{stderr}");
    assert!(
        stderr.contains("vifs: body ended the run: the body touched the ")
            && stderr.contains(&format!("the results up to then are in {}", csv.display())),
        "{stderr}"
    );
    let stdout = String::from_utf8_lossy(&result.stdout);
    assert!(stdout.starts_with("tunnel: "), "{stdout}");
    let time = *vifs_master::table::read_results(&csv).unwrap()["time"]
        .last()
        .unwrap();
    check_ends_on_a_surface(&csv, time);
    // the right width: status 0
    let tunnel = package("tunnel");
    let (ok, _, stderr) = vifs(&["simulate", tunnel.to_str().unwrap(), "--stop-time", "0.5"]);
    assert!(ok, "{stderr}");
}

#[test]
fn a_sweep_records_the_crash_with_its_time_and_surface() {
    let spec = Spec {
        package: package("tunnel"),
        vary: vec!["controller.tunnel.width=0.1,1.0".into()],
        stop_time: Some(3.0),
        ..Spec::default()
    };
    let sweep = Sweep::new(spec).unwrap();
    let columns = sweep.columns();
    let tail = [
        "status",
        "crash_time",
        "crash_surface",
        "error",
        "wall_time",
    ];
    assert_eq!(&columns[columns.len() - 5..], tail);
    let right = sweep.run_point(0, None, None);
    assert_eq!(right.status, Status::Ok, "{}", right.error);
    assert!(right.crash_time.is_nan() && right.crash_surface.is_empty());
    let wrong = sweep.run_point(1, None, None);
    assert_eq!(wrong.status, Status::Crashed, "{}", wrong.error);
    assert!(wrong.crash_time > 0.3 && wrong.crash_time < 3.0);
    assert!(
        ["left wall", "right wall", "floor"].contains(&wrong.crash_surface.as_str()),
        "{}",
        wrong.crash_surface
    );
    assert!(
        wrong.error.contains(&wrong.crash_surface),
        "{}",
        wrong.error
    );
    // the metrics cover the flight up to the crash: the largest offset at most the walls'
    let peak = wrong.metrics[0];
    assert!(peak > 0.0 && peak < HALF_WIDTH - RADIUS + 1e-3, "{peak}");
    // the table keeps the row: a second run of the sweep reads it back, not running it again
    let stem = out("sweep-wrong-width");
    let _ = std::fs::remove_file(stem.with_extension("csv"));
    let settings = Settings {
        jobs: Some(1),
        ..Settings::default()
    };
    let first = vifs_master::sweep::run(&sweep, &stem, &settings).unwrap();
    assert_eq!((first.crashed, first.failed), (1, 0));
    let again = vifs_master::sweep::run(&sweep, &stem, &settings).unwrap();
    assert_eq!((again.runs, again.kept, again.crashed), (0, 2, 1));
}
