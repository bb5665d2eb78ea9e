//! Cost of one Aerodynamics communication step (set the 12 wing inputs, fmi2DoStep, get force and
//! torque) through the `fmi` importer, beside the same physics called directly, beside the plain
//! equations the library was first written as (crates/physics/tests/reference, one strip at a
//! time in 3-vectors), and beside one directional derivative (the sum in dual numbers), for 1 to
//! 200 strips per wing, in a flight with body motion (every strip at its own angle of attack).
//! Run with `cargo bench --bench aerodynamics` after `cargo run --release -p vifs-cli --
//! package`. Prints figures; asserts nothing (the machines are shared and noisy: read the
//! ratios, measured side by side in one run).

mod common;

use std::hint::black_box;

use common::time_per_call;
use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common};
use fmi::traits::FmiInstance;
use vifs_physics::aero::BladeElementModel;
use vifs_physics::mfi;
use vifs_physics::wing::{Side, WingKinematics};
use vifs_physics::{Dual64, Vector3};
use vifs_units::fmi2::RealSlot;
use vifs_units::interfaces::aerodynamics::{INTERFACE, integer, real};

#[path = "../crates/physics/tests/reference/blade_element.rs"]
mod reference;

const STEP: f64 = 1e-4;

fn wing(t: f64) -> [f64; 6] {
    let w = 2.0 * std::f64::consts::PI * 150.0;
    let (s, c) = (w * t).sin_cos();
    let q = std::f64::consts::FRAC_PI_4;
    [
        c,
        -w * s,
        -w * w * c,
        2.0 * q + q * s,
        q * w * c,
        -q * w * w * s,
    ]
}

/// Air velocity and angular velocity of a body flying forward while it turns.
fn body_motion() -> [Vector3<f64>; 2] {
    [Vector3::new(0.3, 0.05, -0.1), Vector3::new(2.0, -3.0, 1.0)]
}

/// The unit's value references: the 12 wing inputs, the 6 outputs (force, torque) and the 6
/// body-motion inputs (air velocity, angular velocity), from the tables build.rs generates.
struct References {
    inputs: Vec<u32>,
    outputs: Vec<u32>,
    motion: Vec<u32>,
}

impl References {
    fn new() -> References {
        let vr = |slot: RealSlot| INTERFACE.value_reference(slot);
        References {
            inputs: (0..2)
                .flat_map(|w| real::sides::KINEMATICS.map(|sides| vr(sides[w])))
                .collect(),
            outputs: real::FORCE
                .into_iter()
                .chain(real::TORQUE)
                .map(vr)
                .collect(),
            motion: real::AIR_VELOCITY
                .into_iter()
                .chain(real::ANGULAR_VELOCITY)
                .map(vr)
                .collect(),
        }
    }
}

/// One communication step through the importer, per call [ns], with `strips` per wing.
fn fmu_step(import: &Fmi2Import, vrs: &References, strips: i32, n: usize, repeats: usize) -> f64 {
    let mut instance = import.instantiate_cs("bench", false, false).unwrap();
    instance
        .set_integer(&[INTERFACE.value_reference(integer::STRIPS)], &[strips])
        .unwrap();
    FmiInstance::enter_initialization_mode(&mut instance, None, 0.0, None).unwrap();
    Common::exit_initialization_mode(&mut instance).unwrap();
    let [air_velocity, angular_velocity] = body_motion();
    let motion: Vec<f64> = air_velocity
        .iter()
        .chain(&angular_velocity)
        .copied()
        .collect();
    instance.set_real(&vrs.motion, &motion).unwrap();
    let mut time = 0.0;
    let mut y = [0.0; 6];
    let mut u = [0.0; 12];
    time_per_call(n, repeats, |k| {
        let w = wing(k as f64 * STEP);
        u[..6].copy_from_slice(&w);
        u[6..].copy_from_slice(&w);
        instance.set_real(&vrs.inputs, &u).unwrap();
        instance.do_step(time, STEP, true).unwrap();
        time += STEP;
        instance.get_real(&vrs.outputs, &mut y).unwrap();
        black_box(&y);
    })
}

/// Both wings' wrench from the physics called directly, per call [ns].
fn direct(model: &BladeElementModel, n: usize, repeats: usize) -> f64 {
    time_per_call(n, repeats, |k| {
        let kinematics = WingKinematics::from_array(wing(k as f64 * STEP));
        let [a, o] = body_motion();
        let l = model.wing_force(Side::Left, &kinematics, &a, &o);
        let r = model.wing_force(Side::Right, &kinematics, &a, &o);
        black_box((l.force_body + r.force_body, l.torque_body + r.torque_body));
    })
}

/// Both wings' wrench from the plain equations, per call [ns].
fn plain(model: &BladeElementModel, n: usize, repeats: usize) -> f64 {
    let (geometry, options) = (model.geometry(), model.options());
    let table = vifs_physics::aero::strips(
        &geometry.planform,
        geometry.length,
        geometry.mean_chord,
        options.strips,
    );
    time_per_call(n, repeats, |k| {
        let kinematics = WingKinematics::from_array(wing(k as f64 * STEP));
        let [a, o] = body_motion();
        let force = |side| {
            reference::wing_force(
                mfi::AIR_DENSITY,
                geometry,
                options,
                &table,
                side,
                &kinematics,
                &a,
                &o,
            )
        };
        let (l, r) = (force(Side::Left), force(Side::Right));
        black_box((l.force_body + r.force_body, l.torque_body + r.torque_body));
    })
}

/// d/d(stroke rate) of both wings' wrench, in dual numbers, per call [ns].
fn dual(model: &BladeElementModel, n: usize, repeats: usize) -> f64 {
    time_per_call(n, repeats, |k| {
        let w = wing(k as f64 * STEP).map(Dual64::from);
        let kinematics = WingKinematics {
            stroke_rate: Dual64::new(w[1].re, 1.0),
            ..WingKinematics::from_array(w)
        };
        let [a, o] = body_motion().map(|v| v.map(Dual64::from));
        let l = model.wing_force(Side::Left, &kinematics, &a, &o);
        let r = model.wing_force(Side::Right, &kinematics, &a, &o);
        black_box((l.force_body + r.force_body, l.torque_body + r.torque_body));
    })
}

fn main() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("target/fmu/Aerodynamics.fmu");
    let import: Fmi2Import = fmi::import::from_path(&path)
        .expect("run `cargo run --release -p vifs-cli -- package` first");
    let vrs = References::new();
    println!(
        "Aerodynamics, one communication step (set 12 inputs, fmi2DoStep, get 6 outputs), per strip \
         (both wings' strips counted), beside the physics called directly, the plain equations, \
         and one directional derivative of the direct call"
    );
    println!(
        "{:>7} {:>11} {:>11} {:>11} {:>11} {:>10} {:>11}",
        "strips", "FMU[ns]", "direct[ns]", "plain[ns]", "dual[ns]", "plain/dir", "FMU/direct"
    );
    for strips in [1, 2, 5, 10, 20, 50, 100, 200] {
        let per_strip = 1e3 / (2 * strips) as f64;
        // about a millisecond per timing, the best of many: on a shared machine some of them
        // run without being preempted
        let (n, repeats) = (2000 / strips as usize + 100, 200);
        let model = mfi::wings(strips as usize);
        let fmu = fmu_step(&import, &vrs, strips, n, repeats) * per_strip;
        let direct = direct(&model, n, repeats) * per_strip;
        let plain = plain(&model, n, repeats) * per_strip;
        let dual = dual(&model, n, repeats) * per_strip;
        println!(
            "{strips:>7} {fmu:>11.1} {direct:>11.1} {plain:>11.1} {dual:>11.1} {:>10.2} {:>11.2}",
            plain / direct,
            fmu / direct
        );
    }
}
