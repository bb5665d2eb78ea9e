//! BodyDynamics as Model Exchange, integrated by fmpy's CVode, against its co-simulation run;
//! and the directional derivatives of the FMUs that provide them, against central differences
//! (tests/masters/fmpy_jacobian.py), on random states and inputs.

mod common;

use common::*;

const CVODE_AGAINST_CO_SIMULATION: &str = r#"
import sys, numpy as np, fmpy
path = sys.argv[1]
# a body thrown sideways and spun, under a lift short of its weight, a torque and a side wind:
# every state moves
start = {'force.z': 8e-4, 'force.x': 1e-4, 'torque.x': 2e-8, 'torque.y': -1e-8, 'torque.z': 5e-9,
         'wind.y': 0.3, 'initial.angular_velocity.x': 1.0, 'initial.velocity.x': 0.1}
names = ['position.x', 'position.y', 'position.z', 'velocity.x', 'velocity.y', 'velocity.z',
         'roll', 'pitch', 'yaw', 'angular_velocity.x', 'angular_velocity.y', 'angular_velocity.z',
         'specific_force.z']
run = dict(stop_time=0.2, output_interval=1e-3, start_values=start, output=names)
cs = fmpy.simulate_fmu(path, fmi_type='CoSimulation', **run)
me = fmpy.simulate_fmu(path, fmi_type='ModelExchange', solver='CVode', relative_tolerance=1e-9, **run)
assert len(cs) == len(me) == 201, (len(cs), len(me))
for n in names:
    span = np.max(np.abs(cs[n]))
    print(n, np.max(np.abs(cs[n] - me[n])) / span, span)
"#;

#[test]
fn cvode_integrates_the_model_exchange_body_as_the_co_simulation_does() {
    let path = fmu("BodyDynamics");
    let rows = run_python(&["-c", CVODE_AGAINST_CO_SIMULATION, path.to_str().unwrap()]);
    for line in rows.lines() {
        let [name, error, span] = line.split_whitespace().collect::<Vec<_>>()[..] else {
            panic!("{line}")
        };
        let (error, span): (f64, f64) = (error.parse().unwrap(), span.parse().unwrap());
        assert!(span > 0.0, "{name} does not move");
        // the classical Runge-Kutta at 0.1 ms steps (ten in each 1 ms communication step) and
        // CVode (BDF) at rtol 1e-9, over 0.2 s: measured 1e-8 to 1e-7 of each variable's range
        assert!(error < 1e-6, "{name}: {error:e} of its range");
    }
    assert_eq!(rows.lines().count(), 13);
}

/// The worst `|AD - FD|` of each unknown against the AD value there and the row's scale;
/// `rows` unknowns depend on the knowns (the others must come out exactly zero).
fn check_jacobian(unit: &str, fmi_type: &str, scales: &str, start: &str, seed: u32, rows: usize) {
    let out = run_python(&[
        root()
            .join("tests/masters/fmpy_jacobian.py")
            .to_str()
            .unwrap(),
        fmu(unit).to_str().unwrap(),
        fmi_type,
        scales,
        start,
        &seed.to_string(),
    ]);
    let report: serde_json::Value = serde_json::from_str(&out).unwrap();
    let report = report.as_object().unwrap();
    let mut moved = 0;
    for (name, r) in report {
        let [error, scale, at] = ["error", "scale", "at"].map(|k| r[k].as_f64().unwrap());
        // 1e-6 relative to the derivative, or to a thousandth of the row's largest entry where
        // the entry itself is (near) zero: central differences at 1e-5 of the scale are good
        // to about 1e-10
        assert!(
            error <= 1e-6 * at.max(1e-3 * scale),
            "{unit} {fmi_type} seed {seed}: d {name}: error {error:e}, derivative {at:e}, row {scale:e}"
        );
        moved += (scale > 0.0) as usize;
    }
    assert_eq!(moved, rows, "{unit} {fmi_type}: rows that move: {report:?}");
}

const BODY_SCALES: &str = r#"{"force.": 2e-3, "torque.": 1e-7, "wind.": 0.5}"#;
const BODY_START: &str = r#"{"initial.velocity.x": 0.3, "initial.velocity.y": -0.2,
  "initial.velocity.z": 0.1, "initial.roll": 0.4, "initial.pitch": -0.3, "initial.yaw": 1.0,
  "initial.angular_velocity.x": 5.0, "initial.angular_velocity.y": -3.0,
  "initial.angular_velocity.z": 2.0}"#;

#[test]
fn body_directional_derivatives_match_central_differences() {
    for seed in 1..=3 {
        // co-simulation: the outputs with feedthrough (air velocity, specific force, angular
        // acceleration); Model Exchange: every output and derivative depends on the states
        check_jacobian(
            "BodyDynamics",
            "CoSimulation",
            BODY_SCALES,
            BODY_START,
            seed,
            9,
        );
        check_jacobian(
            "BodyDynamics",
            "ModelExchange",
            BODY_SCALES,
            BODY_START,
            seed,
            38,
        );
    }
}

/// Stroke within +-1 rad, rotation within +-1.5 rad (the trailing edge leads on both sides of
/// zero), rates and accelerations of a 150 Hz wingbeat, body motion of a manoeuvre.
const AERO_SCALES: &str = r#"{"left.stroke_rate": 1000.0, "right.stroke_rate": 1000.0,
  "left.stroke_acceleration": 1e6, "right.stroke_acceleration": 1e6,
  "left.rotation_rate": 3000.0, "right.rotation_rate": 3000.0,
  "left.rotation_acceleration": 5e6, "right.rotation_acceleration": 5e6,
  "left.stroke": 1.0, "right.stroke": 1.0, "left.rotation": 1.5, "right.rotation": 1.5,
  "air_velocity.": 1.0, "angular_velocity.": 20.0}"#;

#[test]
fn aerodynamics_directional_derivatives_match_central_differences() {
    // every output moves with some input; an unlisted dependency would come out nonzero in
    // tests/coupling.rs. A tilted stroke plane and an off-axis hinge make every entry general.
    let start = r#"{"stroke_plane_angle": 0.3, "hinge.x": 0.0005, "wing.rotation_axis": 0.3}"#;
    for seed in 1..=3 {
        check_jacobian("Aerodynamics", "CoSimulation", AERO_SCALES, start, seed, 30);
    }
}
