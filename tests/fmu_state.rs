//! FMU state: a restored or deserialised state repeats the run bit for bit; a foreign blob is
//! refused; instances share nothing, even stepped in parallel threads.

mod common;

use common::*;
use fmi::fmi2::Fmi2Error;
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use fmi::traits::{FmiImport, FmiStatus};

const OUTPUTS: [&str; 9] = [
    "force.x",
    "force.y",
    "force.z",
    "torque.x",
    "torque.y",
    "torque.z",
    "left.lift",
    "left.drag",
    "right.angle_of_attack",
];

/// Steps from `start` for `n` steps of 1e-4 s with the wingbeat inputs; returns the outputs.
fn run(unit: &Unit, i: &mut InstanceCS, start: usize, n: usize, air_velocity: f64) -> Vec<f64> {
    let inputs = unit.vrs(&WING_INPUTS);
    let outputs = unit.vrs(&OUTPUTS);
    let air = unit.vr("air_velocity.x");
    let mut trace = Vec::new();
    for k in start..start + n {
        let t = k as f64 * 1e-4;
        i.set_real(&inputs, &both_wings(t)).unwrap();
        i.set_real(&[air], &[air_velocity * (k as f64 * 0.01).sin()])
            .unwrap();
        let mut y = vec![0.0; OUTPUTS.len()];
        i.get_real(&outputs, &mut y).unwrap();
        trace.extend(y);
        i.do_step(t, 1e-4, true).unwrap();
    }
    trace
}

#[test]
fn a_restored_state_repeats_the_run_bit_for_bit() {
    let unit = Unit::load("Aerodynamics");
    let mut i = unit.ready("restore", None);
    run(&unit, &mut i, 0, 30, 0.5);
    let saved = i.get_fmu_state().unwrap();
    let first = run(&unit, &mut i, 30, 50, 0.5);
    i.set_fmu_state(&saved).ok().unwrap();
    let again = run(&unit, &mut i, 30, 50, 0.5);
    assert_eq!(
        first.iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
        again.iter().map(|x| x.to_bits()).collect::<Vec<_>>()
    );
    // restoring takes the time back too: the old communication point is accepted again
    i.set_fmu_state(&saved).ok().unwrap();
    i.do_step(30.0 * 1e-4, 1e-4, true).unwrap();
}

#[test]
fn a_serialised_state_restores_in_a_new_instance() {
    let unit = Unit::load("Aerodynamics");
    // a non-default parameter must travel with the state
    let mut a = unit.instantiate("serialise-a");
    a.set_real(&[unit.vr("air_density")], &[880.0]).unwrap();
    fmi::traits::FmiInstance::enter_initialization_mode(&mut a, None, 0.0, None).unwrap();
    Common::exit_initialization_mode(&mut a).unwrap();
    run(&unit, &mut a, 0, 20, 0.3);
    let state = a.get_fmu_state().unwrap();
    let bytes = a.serialize_fmu_state(&state).unwrap();
    let first = run(&unit, &mut a, 20, 40, 0.3);

    let mut b = unit.ready("serialise-b", None);
    let restored = b.deserialize_fmu_state(&bytes).unwrap();
    b.set_fmu_state(&restored).ok().unwrap();
    let again = run(&unit, &mut b, 20, 40, 0.3);
    assert_eq!(
        first.iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
        again.iter().map(|x| x.to_bits()).collect::<Vec<_>>()
    );
    let mut density = [0.0];
    b.get_real(&[unit.vr("air_density")], &mut density).unwrap();
    assert_eq!(density[0], 880.0);
}

#[test]
fn a_foreign_or_damaged_blob_is_refused() {
    let unit = Unit::load("Aerodynamics");
    let mut i = unit.ready("blobs", None);
    let state = i.get_fmu_state().unwrap();
    let bytes = i.serialize_fmu_state(&state).unwrap();
    let guid = unit.import.model_description().guid.clone();
    let mut other_guid = bytes.clone();
    let at = other_guid
        .windows(guid.len())
        .position(|w| w == guid.as_bytes())
        .unwrap();
    other_guid[at + 1] = b'f';
    let mut newer = bytes.clone();
    newer[8] = 99;
    let cases: [(&str, Vec<u8>, &str); 5] = [
        (
            "garbage",
            b"not a state at all".to_vec(),
            "not a serialised VIFS FMU state",
        ),
        ("truncated", bytes[..bytes.len() - 3].to_vec(), "truncated"),
        ("trailing", [bytes.clone(), vec![0]].concat(), "trailing"),
        ("other GUID", other_guid, "GUID"),
        ("newer format", newer, "format version 99"),
    ];
    for (what, blob, needle) in cases {
        assert!(
            matches!(i.deserialize_fmu_state(&blob), Err(Fmi2Error::Error)),
            "{what}"
        );
        assert!(
            last_message("blobs").contains(needle),
            "{what}: {}",
            last_message("blobs")
        );
    }
    // the instance is unharmed
    run(&unit, &mut i, 0, 5, 0.0);
}

#[test]
fn instances_in_parallel_threads_match_one_alone() {
    let unit = Unit::load("Aerodynamics");
    let mut alone = unit.ready("alone", None);
    let reference = run(&unit, &mut alone, 0, 200, 0.7);
    let traces: Vec<Vec<f64>> = std::thread::scope(|s| {
        let handles: Vec<_> = (0..4)
            .map(|k| {
                let unit = &unit;
                s.spawn(move || {
                    let mut i = unit.ready(&format!("thread-{k}"), None);
                    // different inputs per thread would show up as cross-talk
                    let speed = if k % 2 == 0 { 0.7 } else { -2.0 };
                    run(unit, &mut i, 0, 200, speed)
                })
            })
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    assert_eq!(traces[0], reference);
    assert_eq!(traces[2], reference);
    assert_eq!(traces[1], traces[3]);
    assert_ne!(traces[1], reference);
}
