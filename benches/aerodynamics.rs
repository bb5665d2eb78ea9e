//! Cost of one Aerodynamics communication step (set the 12 wing inputs, fmi2DoStep, get force and
//! torque) through the `fmi` importer, beside the same physics called directly, for several strip
//! counts. Run with `cargo bench` after `cargo run --release -p vifs-cli -- package`. Prints
//! figures; asserts nothing (the machines are shared and noisy: read the ratios, measured side by
//! side in one run).

mod common;

use std::hint::black_box;

use common::time_per_call;
use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common};
use fmi::traits::{FmiImport, FmiInstance};
use vifs_physics::Vector3;
use vifs_physics::mfi;
use vifs_physics::wing::{Side, WingKinematics};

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

fn main() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("target/fmu/Aerodynamics.fmu");
    let import: Fmi2Import = fmi::import::from_path(&path)
        .expect("run `cargo run --release -p vifs-cli -- package` first");
    let vr = |name: &str| {
        import
            .model_description()
            .model_variables
            .variables
            .iter()
            .find(|v| v.name == name)
            .unwrap()
            .value_reference
    };
    let names = [
        "stroke",
        "stroke_rate",
        "stroke_acceleration",
        "rotation",
        "rotation_rate",
        "rotation_acceleration",
    ];
    let inputs: Vec<u32> = ["left", "right"]
        .iter()
        .flat_map(|s| names.iter().map(move |n| format!("{s}.{n}")))
        .map(|n| vr(&n))
        .collect();
    let outputs: Vec<u32> = [
        "force.x", "force.y", "force.z", "torque.x", "torque.y", "torque.z",
    ]
    .iter()
    .map(|n| vr(n))
    .collect();

    println!(
        "Aerodynamics, one communication step (set 12 inputs, fmi2DoStep, get 6 outputs) vs the physics called directly"
    );
    println!(
        "{:>7} {:>14} {:>14} {:>10} {:>12}",
        "strips", "FMU [us]", "direct [us]", "FMU/direct", "overhead[us]"
    );
    let n = 20_000;
    for strips in [1, 5, 10, 20, 50, 100, 200] {
        let mut instance = import.instantiate_cs("bench", false, false).unwrap();
        instance.set_integer(&[vr("strips")], &[strips]).unwrap();
        FmiInstance::enter_initialization_mode(&mut instance, None, 0.0, None).unwrap();
        Common::exit_initialization_mode(&mut instance).unwrap();
        let mut time = 0.0;
        let mut y = [0.0; 6];
        let fmu = time_per_call(n, 5, |k| {
            let w = wing(k as f64 * STEP);
            let u: Vec<f64> = w.iter().chain(w.iter()).copied().collect();
            instance.set_real(&inputs, &u).unwrap();
            instance.do_step(time, STEP, true).unwrap();
            time += STEP;
            instance.get_real(&outputs, &mut y).unwrap();
            black_box(&y);
        });

        let model = mfi::wings(strips as usize);
        let zero = Vector3::zeros();
        let direct = time_per_call(n, 5, |k| {
            let kinematics = WingKinematics::from_array(wing(k as f64 * STEP));
            let l = model.wing_force(Side::Left, &kinematics, &zero, &zero);
            let r = model.wing_force(Side::Right, &kinematics, &zero, &zero);
            black_box((l.force_body + r.force_body, l.torque_body + r.torque_body));
        });
        println!(
            "{strips:>7} {fmu:>14.3} {direct:>14.3} {:>10.2} {:>12.3}",
            fmu / direct,
            fmu - direct
        );
    }
}
