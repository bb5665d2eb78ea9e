//! Cost of one OpticFlow communication step at the tunnel's 1e-4 s (set position and attitude,
//! fmi2DoStep, get the responses) through the `fmi` importer, for 5 to 80 detectors per eye with
//! the Gaussian acceptance, sine and square stripes, flying down the tunnel with a wingbeat's pitch
//! oscillation; beside it the two eyes' physics called directly. Run with
//! `cargo bench --bench optic_flow` after `cargo run --release -p vifs-cli -- package`; set
//! `BASELINE_FMU=path/to/OpticFlow.fmu` to time another build of the unit in the same run (the
//! ratio is the figure to read: the machines are shared and noisy). Prints figures; asserts nothing.

mod common;

use std::hint::black_box;

use common::time_per_call;
use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common};
use fmi::traits::{FmiImport, FmiInstance};
use std::f64::consts::{FRAC_PI_2, TAU};
use std::path::{Path, PathBuf};
use vifs_physics::Vector3;
use vifs_physics::environment::Environment;
use vifs_physics::nalgebra::{Quaternion, UnitQuaternion};
use vifs_physics::vision::{Eye, EyeGeometry, Filters, Grating, Row, Tunnel, Waveform};

const STEP: f64 = 1e-4;

/// The insect's pose at time t: flying at 0.2 m/s 3 mm off the midline, pitching 0.05 rad peak to
/// peak at the 150 Hz wingbeat.
fn pose(t: f64) -> [f64; 7] {
    let half = 0.025 * (std::f64::consts::TAU * 150.0 * t).sin();
    [0.2 * t, 0.003, 0.0, half.cos(), 0.0, half.sin(), 0.0]
}

/// Microseconds per communication step of the OpticFlow FMU at `path`.
fn fmu_cost(path: &Path, detectors: i32, waveform: i32) -> f64 {
    let import: Fmi2Import = fmi::import::from_path(path).unwrap_or_else(|e| {
        panic!(
            "{}: {e} (run `cargo run --release -p vifs-cli -- package`)",
            path.display()
        )
    });
    let find = |name: &str| {
        import
            .model_description()
            .model_variables
            .variables
            .iter()
            .find(|v| v.name == name)
            .map(|v| v.value_reference)
    };
    let vr = |name: &str| find(name).unwrap_or_else(|| panic!("no variable {name}"));
    let inputs: Vec<u32> = [
        "position.x",
        "position.y",
        "position.z",
        "quaternion.w",
        "quaternion.x",
        "quaternion.y",
        "quaternion.z",
    ]
    .iter()
    .map(|n| vr(n))
    .collect();
    let outputs = [vr("left_eye.response"), vr("right_eye.response")];
    let mut instance = import.instantiate_cs("bench", false, false).unwrap();
    instance
        .set_integer(
            &[vr("eye.detectors"), vr("grating.waveform")],
            &[detectors, waveform],
        )
        .unwrap();
    // the two lateral eyes only (a build without the ventral eye has no such switch)
    if let Some(ventral) = find("ventral_eye.enabled") {
        instance.set_boolean(&[ventral], &[0]).unwrap();
    }
    FmiInstance::enter_initialization_mode(&mut instance, None, 0.0, None).unwrap();
    Common::exit_initialization_mode(&mut instance).unwrap();
    let (mut y, mut t) = ([0.0; 2], 0.0);
    time_per_call(N, 3, |_| {
        instance.set_real(&inputs, &pose(t)).unwrap();
        instance.do_step(t, STEP, true).unwrap();
        t += STEP;
        instance.get_real(&outputs, &mut y).unwrap();
        black_box(&y);
    })
}

/// Microseconds per step of the two eyes' physics called directly (the FMU's defaults).
fn direct_cost(detectors: usize, waveform: Waveform) -> f64 {
    let walls = Grating {
        period: 0.02,
        contrast: 1.0,
        mean_luminance: 1.0,
        waveform,
        drift_speed: 0.0,
    };
    let scene = Tunnel {
        geometry: Environment {
            tunnel_width: Some(0.1),
            ..Environment::default()
        },
        left_wall: walls,
        right_wall: walls,
        floor: walls,
        ceiling: walls,
        floor_plaid: false,
        background: 1.0,
    };
    let filters = Filters {
        photoreceptor: Some((1.0 / TAU, 1.0 / (TAU * 40.0))),
        delay: 0.035,
    };
    let mut eyes = [FRAC_PI_2, -FRAC_PI_2].map(|azimuth| {
        Eye::new(EyeGeometry {
            azimuth,
            elevation: 0.0,
            row: Row::Azimuth,
            detectors,
            spacing: 1.5f64.to_radians(),
            acceptance: 1.5f64.to_radians(),
        })
    });
    let mut t = 0.0;
    time_per_call(N, 3, |_| {
        t += STEP;
        let p = pose(t);
        let position = Vector3::new(p[0], p[1], p[2]);
        let attitude = UnitQuaternion::from_quaternion(Quaternion::new(p[3], p[4], p[5], p[6]));
        for eye in &mut eyes {
            black_box(eye.update(&scene, &position, &attitude, t, STEP, &filters));
        }
    })
}

const N: usize = 20_000;

fn main() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("target/fmu/OpticFlow.fmu");
    let baseline = std::env::var_os("BASELINE_FMU").map(PathBuf::from);
    println!(
        "OpticFlow, one communication step of {STEP} s (set 7 inputs, fmi2DoStep, get 2 outputs), two eyes, Gaussian acceptance 1.5 deg [us]"
    );
    for (name, waveform) in [("sine", Waveform::Sine), ("square", Waveform::Square)] {
        println!("{name} stripes");
        print!(
            "{:>10} {:>10} {:>10} {:>14}",
            "detectors", "FMU", "direct", "FMU/detector"
        );
        if baseline.is_some() {
            print!(" {:>10} {:>14}", "baseline", "baseline/FMU");
        }
        println!();
        for detectors in [5, 10, 20, 40, 80] {
            let index = if waveform == Waveform::Square { 2 } else { 1 };
            let fmu = fmu_cost(&path, detectors, index);
            let direct = direct_cost(detectors as usize, waveform);
            print!(
                "{detectors:>10} {fmu:>10.3} {direct:>10.3} {:>14.4}",
                fmu / detectors as f64
            );
            if let Some(baseline) = &baseline {
                let old = fmu_cost(baseline, detectors, index);
                print!(" {old:>10.3} {:>14.1}", old / fmu);
            }
            println!();
        }
    }
}
