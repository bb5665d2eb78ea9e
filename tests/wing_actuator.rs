//! The WingActuator FMU through the `fmi` importer: the kinematic model's commanded wingbeat, and
//! the electromechanical model reaching it through drive voltages on the resonant thorax.

mod common;

use common::*;
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use fmi::traits::FmiInstance;

const STEP: f64 = 1e-4;

fn actuator(name: &str, model: i32, amplitude: f64, offset: f64) -> (Unit, InstanceCS) {
    let unit = Unit::load("WingActuator");
    let mut i = unit.instantiate(name);
    i.set_integer(&[unit.vr("model")], &[model]).unwrap();
    let commands = unit.vrs(&[
        "cmd.left.stroke_amplitude",
        "cmd.right.stroke_amplitude",
        "cmd.left.stroke_offset",
        "cmd.right.stroke_offset",
    ]);
    i.set_real(&commands, &[amplitude, amplitude, offset, offset])
        .unwrap();
    FmiInstance::enter_initialization_mode(&mut i, None, 0.0, None).unwrap();
    Common::exit_initialization_mode(&mut i).unwrap();
    (unit, i)
}

/// Samples `names` at every step for `beats` wingbeats of 150 Hz (1 wingbeat = 200/3 steps).
fn run(unit: &Unit, i: &mut InstanceCS, beats: usize, names: &[&str]) -> Vec<Vec<f64>> {
    let vrs = unit.vrs(names);
    (0..beats * 200 / 3)
        .map(|k| {
            let mut y = vec![0.0; names.len()];
            i.get_real(&vrs, &mut y).unwrap();
            i.do_step(k as f64 * STEP, STEP, true).unwrap();
            y
        })
        .collect()
}

fn range(rows: &[Vec<f64>], column: usize) -> (f64, f64, f64) {
    let values = rows.iter().map(|r| r[column]);
    let (min, max) = values
        .clone()
        .fold((f64::MAX, f64::MIN), |(a, b), x| (a.min(x), b.max(x)));
    (min, max, values.sum::<f64>() / rows.len() as f64)
}

#[test]
fn kinematic_model_flies_the_commanded_wingbeat() {
    let (unit, mut i) = actuator("kinematic", 1, 1.8, 0.2);
    let rows = run(
        &unit,
        &mut i,
        9,
        &["left.stroke", "right.stroke", "left.voltage", "power"],
    );
    let (min, max, mean) = range(&rows[rows.len() - 400..], 0);
    // sampled at 10 kHz: the extremes are within (pi f Phi/2 h)^2/2 of the true ones
    assert!(
        (max - min - 1.8).abs() < 2e-3 && (mean - 0.2).abs() < 1e-2,
        "{min} {max} {mean}"
    );
    assert!(
        rows.iter()
            .all(|r| r[0] == r[1] && r[2] == 0.0 && r[3] == 0.0)
    );
}

#[test]
fn electromechanical_model_reaches_the_commanded_stroke_through_its_drive() {
    let amplitude = 2.0 * std::f64::consts::PI / 3.0;
    let (unit, mut i) = actuator("electromechanical", 2, amplitude, 0.1);
    let names = [
        "left.stroke",
        "left.voltage",
        "power",
        "mechanical_power",
        "left.rotation",
        "left.stroke_rate",
    ];
    let rows = run(&unit, &mut i, 60, &names);
    let steady = &rows[rows.len() - 400..]; // the last 6 wingbeats
    let (min, max, mean) = range(steady, 0);
    println!(
        "electromechanical: stroke {:.1} deg peak to peak (commanded {:.1}), mean {:.2} deg",
        (max - min).to_degrees(),
        amplitude.to_degrees(),
        mean.to_degrees()
    );
    assert!(
        ((max - min) / amplitude - 1.0).abs() < 0.05,
        "peak to peak {}",
        max - min
    );
    assert!((mean - 0.1).abs() < 0.02, "mean {mean}");
    let (v_min, v_max, _) = range(steady, 1);
    assert!(
        v_max <= 150.0 && v_min >= -150.0 && v_max > 10.0,
        "{v_min} {v_max}"
    );
    // the transducer is lossless on average: mean electrical power = mean mechanical power
    let (_, _, electrical) = range(steady, 2);
    let (_, _, mechanical) = range(steady, 3);
    println!(
        "electromechanical: mean electrical power {:.2} mW, mechanical {:.2} mW",
        electrical * 1e3,
        mechanical * 1e3
    );
    assert!(mechanical > 0.0 && (electrical / mechanical - 1.0).abs() < 0.05);
    // the rotation servo follows the flip between 45 and 135 deg
    let (r_min, r_max, _) = range(steady, 4);
    assert!(
        r_min > 0.5 && r_min < 0.9 && r_max > 2.2 && r_max < 2.6,
        "{r_min} {r_max}"
    );
}

#[test]
fn the_electromechanical_state_serialises() {
    let (unit, mut a) = actuator("em-a", 2, 2.0, 0.0);
    run(&unit, &mut a, 3, &["left.stroke"]);
    let state = a.get_fmu_state().unwrap();
    let bytes = a.serialize_fmu_state(&state).unwrap();
    let names = ["left.stroke", "left.stroke_rate", "left.rotation", "power"];
    let vrs = unit.vrs(&names);
    let continue_run = |i: &mut InstanceCS| {
        (200..260)
            .map(|k| {
                let mut y = vec![0.0; 4];
                i.do_step(k as f64 * STEP, STEP, true).unwrap();
                i.get_real(&vrs, &mut y).unwrap();
                y
            })
            .collect::<Vec<_>>()
    };
    let first = continue_run(&mut a);
    let (_, mut b) = actuator("em-b", 2, 1.0, 0.3);
    let restored = b.deserialize_fmu_state(&bytes).unwrap();
    fmi::traits::FmiStatus::ok(b.set_fmu_state(&restored)).unwrap();
    assert_eq!(first, continue_run(&mut b));
}
