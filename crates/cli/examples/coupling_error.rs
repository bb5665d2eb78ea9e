//! Coupling error of the free_flight system through the project's master, against the monolithic
//! model of the same physics (`vifs_physics::flight`, one ODE, rtol 1e-9), at communication steps
//! 1e-4, 5e-5, 2e-5 and 1e-5 s, with the wrench held over each step (zero-order hold, what fmpy,
//! libcosim and OMSimulator give BodyDynamics) and as a ramp from the master's extrapolated input
//! derivatives (first order). Prints CSV: method, step, position error over the displacement,
//! attitude error [deg] after 0.1 s, and wall time per simulated second (stepping only, no CSV).
//! `validation/coupling_error.py` plots it. Run `target/release/vifs package` first.
//!
//!     cargo run --release -p vifs-cli --example coupling_error

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::time::Instant;

use vifs_master::run::{Options, simulate};
use vifs_physics::Vector3;
use vifs_physics::mfi;
use vifs_physics::nalgebra::{Quaternion, UnitQuaternion};
use vifs_physics::ode::Tolerance;

const DURATION: f64 = 0.1;
const STEPS: [f64; 4] = [1e-4, 5e-5, 2e-5, 1e-5];

/// The last row of a CSV of the master, by column.
fn last_row(csv: &Path) -> HashMap<String, f64> {
    let text = std::fs::read_to_string(csv).expect("the run's CSV");
    let mut lines = text.lines();
    let header = lines.next().expect("a header").split(',');
    let last = lines.last().expect("rows").split(',');
    header
        .map(|h| h.trim_matches('"').to_owned())
        .zip(last.map(|x| x.parse().expect("a number")))
        .collect()
}

fn main() {
    let package = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../target/ssp/free_flight.ssp");
    assert!(package.exists(), "run `target/release/vifs package` first");
    let flight = mfi::free_flight();
    let tolerance = |relative| Tolerance {
        relative,
        absolute: 1e-5 * relative,
    };
    let wall = Instant::now();
    let reference = flight
        .monolithic(mfi::at_rest(), DURATION, tolerance(1e-9))
        .unwrap();
    let reference_cost = wall.elapsed().as_secs_f64() / DURATION;
    let tighter = flight
        .monolithic(mfi::at_rest(), DURATION, tolerance(1e-11))
        .unwrap();
    let displacement = reference.position_world.norm();
    println!(
        "# reference: displacement {displacement:.6e} m after {DURATION} s; rtol 1e-9 and 1e-11 differ by {:.1e} of it",
        (reference.position_world - tighter.position_world).norm() / displacement
    );
    println!("method,step,position_error,attitude_error_deg,wall_per_simulated_second");
    println!("monolithic,0,0,0,{reference_cost:.4}");
    let dir: PathBuf = std::env::temp_dir().join(format!("vifs-coupling-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for step in STEPS {
        for (method, hold_inputs) in [("hold", true), ("ramp", false)] {
            let options = Options {
                step: Some(step),
                hold_inputs,
                ..Default::default()
            };
            let csv = dir.join(format!("{method}-{step}.csv"));
            simulate(
                &package,
                &Options {
                    output: Some(csv.clone()),
                    ..options.clone()
                },
            )
            .unwrap();
            let cost = simulate(&package, &options).unwrap().wall_seconds / DURATION;
            let r = last_row(&csv);
            let position = Vector3::new(
                r["body.position.x"],
                r["body.position.y"],
                r["body.position.z"],
            );
            let attitude = UnitQuaternion::from_quaternion(Quaternion::new(
                r["body.quaternion.w"],
                r["body.quaternion.x"],
                r["body.quaternion.y"],
                r["body.quaternion.z"],
            ));
            println!(
                "{method},{step:e},{:.6e},{:.6e},{cost:.4}",
                (position - reference.position_world).norm() / displacement,
                attitude.angle_to(&reference.attitude).to_degrees(),
            );
        }
    }
    std::fs::remove_dir_all(&dir).ok();
}
