//! `vifs_master::flight::Flight` on the packaged tunnel: a reset flies the same flight again bit
//! for bit (with the same seed, also after another), a restored state replays the flight from
//! there bit for bit, the external controller given the unit's own commands flies the unit's
//! flight, the FlightController left out leaves the sensors' readings bit for bit as they are, a
//! contact ends the flight as termination, and bad input is refused with its fix.
//! Run `cargo run --release -p vifs-cli -- package` first.

mod common;

use common::root;
use vifs_master::error::Kind;
use vifs_master::flight::{Controller, Flight, FlightOptions};
use vifs_master::ssp::Value;
use vifs_master::system::{Choice, System};

fn tunnel(assignments: &[&str]) -> System {
    let path = root().join("target/ssp/tunnel.ssp");
    let choice = Choice {
        parameter_set: None,
        assignments: assignments.iter().map(|s| s.to_string()).collect(),
        ..Choice::default()
    };
    System::open(&path, &choice).unwrap()
}

fn open(controller: Controller, true_state: bool) -> Flight {
    let options = FlightOptions {
        controller,
        true_state,
        ..FlightOptions::default()
    };
    Flight::open(tunnel(&[]), options).unwrap()
}

/// The observations of `wingbeats` wingbeats from where the flight is.
fn fly(flight: &mut Flight, wingbeats: usize) -> Vec<Vec<f64>> {
    let n = flight.wingbeat_steps();
    (0..wingbeats)
        .map(|_| flight.step(None, n).unwrap().observation)
        .collect()
}

/// The index of the left wing's stroke amplitude among the flight's commands.
fn amplitude(flight: &Flight) -> usize {
    let names = flight.command_names();
    names
        .iter()
        .position(|n| n.ends_with("cmd.left.stroke_amplitude"))
        .unwrap_or_else(|| panic!("{names:?}"))
}

fn bits(rows: &[Vec<f64>]) -> Vec<Vec<u64>> {
    rows.iter()
        .map(|r| r.iter().map(|x| x.to_bits()).collect())
        .collect()
}

#[test]
fn a_reset_flies_the_same_flight_again_bit_for_bit() {
    let mut flight = open(Controller::Unit, true);
    let names = flight.observation_names().to_vec();
    for sensor in [
        "sensors.gyro.x",
        "sensors.accelerometer.z",
        "eyes.left_eye.response",
    ] {
        assert!(names.iter().any(|n| n == sensor), "{names:?}");
    }
    assert!(names.iter().any(|n| n == "body.position.z"), "{names:?}");
    assert!(flight.wingbeat_steps() > 10, "{}", flight.wingbeat_steps());
    let first = fly(&mut flight, 20);
    let t = flight.time();
    assert!(t > 0.05, "{t}");
    let start = flight.reset(None, &[]).unwrap();
    assert_eq!(flight.time(), 0.0);
    let again = fly(&mut flight, 20);
    assert_eq!(bits(&first), bits(&again));
    // the sensors move: the rows are a flight, not a constant
    assert_ne!(bits(&first[..1]), bits(&first[19..]));
    // a seed gives other noise, and the same seed the same flight, after another seed too
    let seeded = flight.reset(Some(7), &[]).unwrap();
    assert_eq!(seeded.len(), start.len());
    let seven = fly(&mut flight, 20);
    assert_ne!(bits(&seven), bits(&first));
    flight.reset(Some(8), &[]).unwrap();
    let eight = fly(&mut flight, 20);
    assert_ne!(bits(&eight), bits(&seven));
    flight.reset(Some(7), &[]).unwrap();
    assert_eq!(bits(&fly(&mut flight, 20)), bits(&seven));
    // a reset without arguments keeps the last seed's start
    flight.reset(None, &[]).unwrap();
    assert_eq!(bits(&fly(&mut flight, 20)), bits(&seven));
}

#[test]
fn a_restored_state_replays_the_flight_from_there_bit_for_bit() {
    let mut flight = open(Controller::Unit, true);
    fly(&mut flight, 5);
    // mid-wingbeat, where the units' inputs ramp over the step to come
    flight.step(None, 7).unwrap();
    let snapshot = flight.state().unwrap();
    let at = flight.time();
    let on = fly(&mut flight, 10);
    flight.restore(&snapshot).unwrap();
    assert_eq!(flight.time(), at);
    let once = fly(&mut flight, 10);
    assert_eq!(bits(&on), bits(&once));
    // after a reset in between too, and the observation at the restored point is the one there
    flight.reset(Some(3), &[]).unwrap();
    fly(&mut flight, 3);
    flight.restore(&snapshot).unwrap();
    let there = flight.observation();
    flight.restore(&snapshot).unwrap();
    assert_eq!(bits(&[there]), bits(&[flight.observation()]));
    assert_eq!(bits(&fly(&mut flight, 10)), bits(&on));
    // the sensors move: the rows are a flight, not a constant
    assert_ne!(bits(&on[..1]), bits(&on[9..]));
}

#[test]
fn an_external_flight_restored_replays_its_commands_bit_for_bit() {
    let mut unit = open(Controller::Unit, false);
    let trim = unit.commands().unwrap();
    let options = FlightOptions {
        controller: Controller::External,
        start_commands: Some(trim.clone()),
        ..FlightOptions::default()
    };
    let mut flight = Flight::open(tunnel(&[]), options).unwrap();
    let n = flight.wingbeat_steps();
    let left = amplitude(&flight);
    let mut commands = trim.clone();
    let mut wingbeats = |flight: &mut Flight, k: usize| -> Vec<Vec<f64>> {
        (0..k)
            .map(|i| {
                commands[left] = trim[left] * (1.0 + 0.01 * i as f64);
                flight.step(Some(&commands), n).unwrap().observation
            })
            .collect()
    };
    wingbeats(&mut flight, 3);
    let snapshot = flight.state().unwrap();
    let on = wingbeats(&mut flight, 8);
    flight.restore(&snapshot).unwrap();
    assert_eq!(bits(&wingbeats(&mut flight, 8)), bits(&on));
}

#[test]
fn the_controller_left_out_leaves_the_sensors_readings_as_they_are() {
    let trim = open(Controller::Unit, false).commands().unwrap();
    let external = |leave_out_controller| {
        let options = FlightOptions {
            controller: Controller::External,
            true_state: true,
            start_commands: Some(trim.clone()),
            leave_out_controller,
            ..FlightOptions::default()
        };
        Flight::open(tunnel(&[]), options).unwrap()
    };
    let (mut with, mut without) = (external(false), external(true));
    let names = without.observation_names().to_vec();
    assert!(
        with.observation_names()
            .iter()
            .any(|n| n.contains(".policy.observation.")),
        "{:?}",
        with.observation_names()
    );
    assert!(
        !names.iter().any(|n| n.contains(".policy.observation.")),
        "{names:?}"
    );
    assert!(names.iter().any(|n| n == "sensors.gyro.x"), "{names:?}");
    let columns: Vec<usize> = names
        .iter()
        .map(|n| {
            with.observation_names()
                .iter()
                .position(|m| m == n)
                .unwrap()
        })
        .collect();
    let n = with.wingbeat_steps();
    let left = amplitude(&with);
    let mut commands = trim.clone();
    for i in 0..30 {
        commands[left] = trim[left] * (1.0 + 0.002 * i as f64);
        let a = with.step(Some(&commands), n).unwrap().observation;
        let b = without.step(Some(&commands), n).unwrap().observation;
        let a: Vec<f64> = columns.iter().map(|&c| a[c]).collect();
        assert_eq!(bits(&[a]), bits(&[b]), "wingbeat {i}");
    }
    // the unit commanding the wings cannot be left out
    let options = FlightOptions {
        leave_out_controller: true,
        ..FlightOptions::default()
    };
    let Err(refused) = Flight::open(tunnel(&[]), options) else {
        panic!("the FlightController commanding the wings was left out");
    };
    assert!(refused.to_string().contains("external"), "{refused}");
}

#[test]
fn the_external_controller_given_the_units_commands_flies_the_units_flight() {
    let mut unit = open(Controller::Unit, true);
    // the drive starts on the unit's trim, as it does when the unit feeds it
    let options = FlightOptions {
        controller: Controller::External,
        true_state: true,
        start_commands: Some(unit.commands().unwrap()),
        ..FlightOptions::default()
    };
    let mut external = Flight::open(tunnel(&[]), options).unwrap();
    assert_eq!(unit.command_names(), external.command_names());
    assert!(
        external
            .command_names()
            .iter()
            .any(|n| n == "wings.cmd.left.stroke_amplitude"),
        "{:?}",
        external.command_names()
    );
    assert_eq!(unit.observation_names(), external.observation_names());
    let z = unit
        .observation_names()
        .iter()
        .position(|n| n == "body.position.y")
        .unwrap();
    let mut worst: f64 = 0.0;
    for _ in 0..3000 {
        let commands = unit.commands().unwrap();
        let a = unit.step(None, 1).unwrap().observation;
        let b = external.step(Some(&commands), 1).unwrap().observation;
        worst = worst.max((a[z] - b[z]).abs());
    }
    assert!(unit.time() > 0.29, "{}", unit.time());
    // the same commands at the same points: the drive flies the same wingbeats
    assert!(worst < 1e-9, "lateral position apart by {worst} m");
    // the unit's commands cannot be given
    let refused = unit.step(Some(&[0.0]), 1).unwrap_err();
    assert!(refused.to_string().contains("external"), "{refused}");
}

#[test]
fn a_contact_with_the_wall_is_the_flights_termination() {
    let options = FlightOptions::default();
    let mut flight = Flight::open(tunnel(&["controller.tunnel.width=1.0"]), options).unwrap();
    let n = flight.wingbeat_steps();
    let mut ended = None;
    while flight.time() < 2.0 {
        let step = flight.step(None, n).unwrap();
        if let Some(e) = step.terminated {
            ended = Some(e);
            break;
        }
    }
    let ended = ended.expect("a contact with a wall of the narrow tunnel");
    assert_eq!(ended.component, "body");
    assert!(ended.reason.contains("touched"), "{}", ended.reason);
    assert_eq!(flight.time(), ended.time);
    let refused = flight.step(None, n).unwrap_err();
    assert!(refused.to_string().contains("reset"), "{refused}");
    // a reset flies again
    flight.reset(None, &[]).unwrap();
    assert!(flight.step(None, n).unwrap().terminated.is_none());
}

#[test]
fn bad_input_is_refused_with_its_fix() {
    let mut flight = open(Controller::External, false);
    let n = flight.command_names().len();
    let short = flight.step(Some(&[1.0]), 1).unwrap_err();
    assert!(short.to_string().contains(&format!("takes {n}")), "{short}");
    let mut commands = flight.commands().unwrap();
    commands[1] = f64::NAN;
    let nan = flight.step(Some(&commands), 1).unwrap_err();
    assert!(nan.to_string().contains("finite"), "{nan}");
    let unknown = flight
        .reset(None, &[("body.mas".into(), Value::Real(1e-6))])
        .unwrap_err();
    assert_eq!(unknown.kind(), Kind::UnknownName);
    assert!(unknown.to_string().contains("body.mass"), "{unknown}");
    // the links were made for the inputs the controller reads on its sensors
    let truth = [(
        "controller.use_ground_truth".to_owned(),
        Value::Boolean(true),
    )];
    let rewired = flight.reset(None, &truth).unwrap_err();
    assert_eq!(rewired.kind(), Kind::Parameter);
    assert!(
        rewired.to_string().contains("open a flight with them"),
        "{rewired}"
    );
    // refused before any unit was touched: the flight flies on
    flight.step(None, 1).unwrap();
    let other = open(Controller::External, false).state().unwrap();
    let foreign = flight.restore(&other).unwrap_err();
    assert!(foreign.to_string().contains("another flight"), "{foreign}");
    let past = flight.step(None, 1_000_000).unwrap_err();
    assert!(past.to_string().contains("stop time"), "{past}");
    // a parameter changes the flight, a fact too
    flight.reset(None, &[]).unwrap();
    let plain = fly(&mut flight, 5);
    let mass = tunnel(&[])
        .component("body")
        .unwrap()
        .number("mass")
        .unwrap();
    let heavier = [("insect.mass".to_owned(), Value::Real(1.3 * mass))];
    flight.reset(None, &heavier).unwrap();
    let heavy = fly(&mut flight, 5);
    assert_ne!(bits(&plain), bits(&heavy));
}
