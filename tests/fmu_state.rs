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
    // a GUID that differs in its first digit, whatever that digit is
    other_guid[at + 1] = if other_guid[at + 1] == b'f' {
        b'e'
    } else {
        b'f'
    };
    let mut newer = bytes.clone();
    newer[8] = 99;
    let blob = Blob(bytes.clone());
    let other_layout = blob.sealed_with(blob.state_layout_at(), &7u32.to_le_bytes());
    let wind = Unit::load("Wind");
    let mut w = wind.ready("blobs-wind", None);
    let wind_state = w.get_fmu_state().unwrap();
    let of_wind = w.serialize_fmu_state(&wind_state).unwrap();
    let not_wind = format!(
        "is of the unit Wind (GUID {}), this FMU is Aerodynamics (GUID {guid})",
        wind.import.model_description().guid
    );
    let cases: [(&str, Vec<u8>, &str); 8] = [
        (
            "garbage",
            b"not a state at all".to_vec(),
            "not a serialised VIFS FMU state",
        ),
        ("header only", bytes[..14].to_vec(), "truncated"),
        ("truncated", bytes[..bytes.len() - 3].to_vec(), "checksum"),
        ("trailing", [bytes.clone(), vec![0]].concat(), "checksum"),
        (
            "other GUID",
            Blob(other_guid).sealed(),
            "another interface of Aerodynamics than this FMU's, GUID",
        ),
        ("other unit", of_wind, &not_wind),
        (
            "other state layout",
            other_layout,
            "lays out Aerodynamics's internal state in version 7, this FMU in version 1",
        ),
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
    // every single-bit flip is refused (FNV-1a changes with any one byte)
    assert_eq!(
        Blob(bytes.clone()).sealed(),
        bytes,
        "the checksum is FNV-1a 64"
    );
    for bit in 0..8 * bytes.len() {
        let mut flipped = bytes.clone();
        flipped[bit / 8] ^= 1 << (bit % 8);
        assert!(i.deserialize_fmu_state(&flipped).is_err(), "bit {bit}");
    }
    // the instance is unharmed
    run(&unit, &mut i, 0, 5, 0.0);
}

/// Deserialises `blob` in an instance of `unit`: refused with a message containing `needle`,
/// and the instance goes on.
fn assert_refused(unit: &Unit, blob: &[u8], needle: &str) {
    let name = format!("crafted-{}", unit.import.model_description().model_name);
    let mut i = unit.ready(&name, None);
    assert!(
        matches!(i.deserialize_fmu_state(blob), Err(Fmi2Error::Error)),
        "{needle}"
    );
    let message = last_message(&name);
    assert!(message.contains(needle), "{needle}: {message}");
    i.do_step(0.0, 1e-4, true).unwrap();
}

/// A serialised state of `unit` after initialization, to craft.
fn blob(unit: &Unit) -> Blob {
    let mut i = unit.ready("to-craft", None);
    let state = i.get_fmu_state().unwrap();
    Blob(i.serialize_fmu_state(&state).unwrap())
}

#[test]
fn crafted_blobs_are_checked_like_input() {
    use vifs_units::fmi2::{IntegerSlot, RealSlot};
    use vifs_units::interfaces::{aerodynamics, body_dynamics, optic_flow};
    let aero = Unit::load("Aerodynamics");
    let b = blob(&aero);
    let int = |slot: IntegerSlot, x: i32| b.sealed_with(b.integer_at(slot), &x.to_le_bytes());
    // values that would allocate 17 GB, abort, or reach no coefficient model
    assert_refused(
        &aero,
        &int(aerodynamics::integer::STRIPS, i32::MAX),
        "strips",
    );
    assert_refused(
        &aero,
        &int(aerodynamics::integer::COEFFICIENT_MODEL, 7),
        "coefficient_model",
    );
    let real = |slot: RealSlot, x: f64| b.sealed_with(b.real_at(slot), &x.to_le_bytes());
    assert_refused(
        &aero,
        &real(aerodynamics::real::AIR_DENSITY, -1.0),
        "air_density",
    );
    assert_refused(
        &aero,
        &real(aerodynamics::real::FORCE_Z, f64::NAN),
        "force.z is not finite",
    );
    assert_refused(
        &aero,
        &b.sealed_with(b.boolean_at(aerodynamics::boolean::ADDED_MASS), &[2]),
        "not 0 or 1",
    );
    assert_refused(
        &aero,
        &b.sealed_with(b.time_at(), &f64::NAN.to_le_bytes()),
        "times",
    );
    // machine states no run goes on from: StepInProgress, Fatal; StepComplete, no model
    for state in [1u32 << 4, 1 << 8] {
        let blob = b.sealed_with(b.machine_state_at(), &state.to_le_bytes());
        assert_refused(&aero, &blob, "no run goes on");
    }
    // a Model Exchange machine state in a co-simulation blob: refused as fmi2SetFMUstate does
    let event_mode = b.sealed_with(b.machine_state_at(), &(1u32 << 9).to_le_bytes());
    assert_refused(
        &aero,
        &event_mode,
        "which a co-simulation instance cannot be in",
    );
    let mut no_model = b.0.clone();
    no_model.drain(b.model_at()..b.model_at() + 5); // the flag and an empty state's count
    no_model.insert(b.model_at(), 0);
    assert_refused(&aero, &Blob(no_model).sealed(), "without a model");

    let eyes = Unit::load("OpticFlow");
    let b = blob(&eyes);
    let detectors = b.integer_at(optic_flow::integer::EYE_DETECTORS);
    assert_refused(
        &eyes,
        &b.sealed_with(detectors, &((1i32 << 30) + 20).to_le_bytes()),
        "eye.detectors",
    );

    let body = Unit::load("BodyDynamics");
    let b = blob(&body);
    let mut longer = b.0.clone();
    let count = b.model_at() + 1;
    longer[count..count + 4].copy_from_slice(&16u32.to_le_bytes());
    longer.splice(
        b.model_value_at(15)..b.model_value_at(15),
        0f64.to_le_bytes(),
    );
    assert_refused(
        &body,
        &Blob(longer).sealed(),
        "model state has 16 values, this unit's has 15",
    );
    // the last value is the surface whose contact ended the run, by its code
    assert_refused(
        &body,
        &b.sealed_with(b.model_value_at(14), &7f64.to_le_bytes()),
        "7 names no surface",
    );
    assert_refused(
        &body,
        &b.sealed_with(b.model_value_at(7), &2f64.to_le_bytes()),
        "norm",
    );
    let mass = b.real_at(body_dynamics::real::MASS);
    assert_refused(&body, &b.sealed_with(mass, &0f64.to_le_bytes()), "mass");

    let wings = Unit::load("WingActuator");
    let b = blob(&wings);
    assert_refused(
        &wings,
        &b.sealed_with(b.model_value_at(1), &f64::NAN.to_le_bytes()),
        "holds NaN",
    );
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

/// The model state after `steps` steps of 1e-4 s, every Real input `k` at its start value plus
/// `1e-7 (k + 1) (1.5 + sin(100 (k + 2) t))`: small enough for every unit's ranges and work budgets,
/// and a different signal per input, so the saved numbers differ from each other.
fn drive(unit: &Unit, i: &mut InstanceCS, from: usize, steps: usize) -> Vec<f64> {
    let md = unit.import.model_description();
    let inputs: Vec<(u32, f64)> = md
        .model_variables
        .variables
        .iter()
        .filter(|v| v.causality == fmi::schema::fmi2::Causality::Input)
        .filter_map(|v| match &v.elem {
            fmi::schema::fmi2::ScalarVariableElement::Real(r) => {
                Some((v.value_reference, r.start.unwrap_or(0.0)))
            }
            _ => None,
        })
        .collect();
    let outputs = unit.outputs();
    let mut trace = Vec::new();
    for n in from..from + steps {
        let t = n as f64 * 1e-4;
        let (vrs, values): (Vec<u32>, Vec<f64>) = inputs
            .iter()
            .enumerate()
            .map(|(k, &(vr, start))| {
                let k = k as f64;
                (
                    vr,
                    start + 1e-7 * (k + 1.0) * (1.5 + (100.0 * (k + 2.0) * t).sin()),
                )
            })
            .unzip();
        let name = fmi::traits::FmiInstance::name(i).to_owned();
        i.set_real(&vrs, &values)
            .unwrap_or_else(|e| panic!("{e:?}: {}", last_message(&name)));
        i.do_step(t, 1e-4, true)
            .unwrap_or_else(|e| panic!("{e:?}: {}", last_message(&name)));
        let mut y = vec![0.0; outputs.len()];
        i.get_real(&outputs, &mut y).unwrap();
        trace.extend(y.iter().map(|x| x.to_bits()));
    }
    trace.into_iter().map(f64::from_bits).collect()
}

fn blob_of(i: &mut InstanceCS) -> Blob {
    let state = i.get_fmu_state().unwrap();
    Blob(i.serialize_fmu_state(&state).unwrap())
}

/// The model's own numbers in a serialised state.
fn model_state(blob: &Blob) -> Vec<f64> {
    let count_at = blob.model_at() + 1;
    let n = u32::from_le_bytes(blob.0[count_at..count_at + 4].try_into().unwrap()) as usize;
    (0..n)
        .map(|k| {
            let at = blob.model_value_at(k);
            f64::from_le_bytes(blob.0[at..at + 8].try_into().unwrap())
        })
        .collect()
}

#[test]
fn every_unit_state_round_trips_from_distinct_values() {
    let cases: [(&str, Option<(&str, i32)>); 9] = [
        ("BodyDynamics", None),
        ("FlightController", None),
        ("FlightController", Some(("mode", 2))),
        ("InertialSensors", None),
        ("OpticFlow", None),
        ("PowerSupply", None),
        ("Wind", None),
        ("WingActuator", None),
        ("WingActuator", Some(("model", 2))),
    ];
    for (name, integer) in cases {
        let unit = Unit::load(name);
        let instance = |which: &str| {
            let mut i = unit.instantiate(&format!("distinct-{name}-{integer:?}-{which}"));
            if let Some((variable, value)) = integer {
                i.set_integer(&[unit.vr(variable)], &[value]).unwrap();
            }
            fmi::traits::FmiInstance::enter_initialization_mode(&mut i, None, 0.0, None).unwrap();
            Common::exit_initialization_mode(&mut i).unwrap();
            i
        };
        let mut a = instance("a");
        drive(&unit, &mut a, 0, 150);
        let bytes = blob_of(&mut a).0;
        let saved = model_state(&Blob(bytes.clone()));
        // Every number differs from every other (whole numbers aside: flags, counts, a
        // wingbeat's samples), so a field restored into another's place changes the run. One
        // number repeats by construction: each flip a wingbeat schedules lasts the rotation
        // duration times its period, and it stands once for each flip.
        let flip_duration = match name {
            "WingActuator" => {
                let mut d = [0.0];
                a.get_real(&[unit.vr("rotation_duration")], &mut d).unwrap();
                saved.iter().map(|f| d[0] * (1.0 / f)).collect()
            }
            _ => vec![],
        };
        let numbers: Vec<u64> = saved
            .iter()
            .filter(|x| x.fract() != 0.0 && !flip_duration.contains(x))
            .map(|x| x.to_bits())
            .collect();
        assert!(numbers.len() * 3 > saved.len(), "{name}: {saved:?}");
        let mut distinct = numbers.clone();
        distinct.sort();
        distinct.dedup();
        assert_eq!(
            distinct.len(),
            numbers.len(),
            "{name} {integer:?}: {saved:?}"
        );

        let mut b = instance("b");
        let restored = b.deserialize_fmu_state(&bytes).unwrap();
        b.set_fmu_state(&restored).ok().unwrap();
        let again = b.get_fmu_state().unwrap();
        assert_eq!(
            b.serialize_fmu_state(&again).unwrap(),
            bytes,
            "{name} {integer:?}: the restored state saves as it was"
        );
        let first = drive(&unit, &mut a, 150, 100);
        let second = drive(&unit, &mut b, 150, 100);
        assert!(
            first
                .iter()
                .zip(&second)
                .all(|(x, y)| x.to_bits() == y.to_bits()),
            "{name} {integer:?}: the restored run differs"
        );
    }
}

#[test]
fn the_controller_state_holds_the_wingbeat_means_and_checks_the_estimate_angles() {
    let unit = Unit::load("FlightController");
    let mut i = unit.ready("controller-layout", None);
    drive(&unit, &mut i, 0, 20);
    let b = blob_of(&mut i);
    let saved = model_state(&b);
    // commands (4), next update, imbalance, two integrals; the wingbeat's time integrals: gyro,
    // eyes (3 each), position, velocity (3 each), attitude (4), duration; the estimator: its
    // flag, attitude (4), angles, velocity, position (3 each), previous gyro (flag, 3), bias (3),
    // corrections; the ventral eye's calibration (its two time integrals, the corrections'
    // share of the height, velocity and bias: 3); the head's gaze in the tunnel (its flag:
    // unset in hover); the ventral eye's time integrals over the wingbeat (3), their duration,
    // the eyes' rotation rate (3), the image motion the estimate predicts (3) and its
    // rotational part (2); the last wingbeat's observation (12)
    assert_eq!(saved.len(), 77, "{saved:?}");
    const DURATION: usize = 24;
    assert!((saved[DURATION] - 20e-4).abs() < 1e-15, "{saved:?}");
    // the gyro's integral over the 20 steps (its mean times the duration) is nonzero, in place
    assert!(
        saved[8..11].iter().all(|&x| x != 0.0 && x.abs() < 1.0),
        "{saved:?}"
    );
    let put = |k: usize, x: f64| b.sealed_with(b.model_value_at(k), &x.to_le_bytes());
    assert_refused(&unit, &put(DURATION, -1e-4), "wingbeat of -0.0001 s");
    const ROLL: usize = 30;
    assert_refused(
        &unit,
        &put(ROLL, saved[ROLL] + 0.1),
        "away from its attitude",
    );
}
