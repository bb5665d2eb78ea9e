//! Closed-loop hover of the physics alone (no FMI): wings, aerodynamics, body, ideal sensors,
//! the estimator and the per-wingbeat controller.

use nalgebra::Vector3;
use vifs_physics::body::{BodyState, Wrench};
use vifs_physics::control::{Controller, Estimator, Readings, Reference};
use vifs_physics::mfi;
use vifs_physics::ode::Tolerance;
use vifs_physics::wing::Side;
use vifs_physics::wingbeat::{WingCommand, WingbeatCommand, WingbeatGenerator};

const STEP: f64 = 1e-4;

/// Flies `seconds`; returns the largest |position| and the final state.
fn hover(
    seconds: f64,
    start_offset: Vector3<f64>,
    gust: impl Fn(f64) -> Vector3<f64>,
) -> (f64, BodyState) {
    let model = mfi::insect_model();
    let mut controller = Controller::new(model);
    let mut previous = vifs_physics::control::Commands {
        amplitude: model.trim_amplitude(),
        differential_amplitude: 0.0,
        offset: 0.0,
        split_cycle: 0.0,
    };
    let wing = |a: f64, offset: f64, split: f64| WingCommand {
        stroke_amplitude: a,
        stroke_offset: offset,
        split_cycle: split,
        angle_of_attack: model.angle_of_attack,
        rotation_timing: 0.0,
    };
    let a0 = model.trim_amplitude();
    let mut command = WingbeatCommand {
        frequency: model.frequency,
        wings: [wing(a0, 0.0, 0.0), wing(a0, 0.0, 0.0)],
    };
    let mut wings = WingbeatGenerator::new(0.0, command, 0.2).unwrap();
    let aero = mfi::wings(20);
    let body = mfi::body();
    let mut state = BodyState {
        position_world: start_offset,
        ..mfi::at_rest()
    };
    let mut estimate = Estimator {
        position_world: start_offset,
        ..Estimator::at_rest(0.2, 0.0)
    };
    let reference = Reference {
        position_world: Vector3::zeros(),
        yaw: 0.0,
        speed: None,
    };
    let tolerance = Tolerance {
        relative: 1e-8,
        absolute: 1e-12,
    };
    let mut h = 1e-5_f64;
    let period = 1.0 / model.frequency;
    let mut next_update = period;
    let (mut gyro_sum, mut n) = (Vector3::zeros(), 0.0);
    let mut worst: f64 = 0.0;
    for k in 0..(seconds / STEP).round() as usize {
        let t = k as f64 * STEP;
        let wind = gust(t);
        let kinematics = wings.kinematics(t);
        let air = state.air_velocity_body(&wind);
        let mut wrench = Wrench::default();
        for (side, kin) in [Side::Left, Side::Right].into_iter().zip(&kinematics) {
            let f = aero.wing_force(side, kin, &air, &state.angular_velocity_body);
            wrench.force_body += f.force_body;
            wrench.torque_body += f.torque_body;
        }
        let accelerations = body.accelerations(&state, &wrench, &wind);
        let (roll, pitch, yaw) = state.attitude.euler_angles();
        let readings = Readings {
            gyro: state.angular_velocity_body,
            accelerometer: accelerations.specific_force_body,
            ocelli_roll: roll,
            ocelli_pitch: pitch,
            heading: yaw,
        };
        estimate.step(&readings, 9.81, STEP);
        gyro_sum += readings.gyro;
        n += 1.0;
        if t + STEP >= next_update - 1e-12 {
            let c = controller.update(&estimate, &(gyro_sum / n), &reference, &previous, period);
            previous = c;
            command.wings = [
                wing(
                    c.amplitude + 0.5 * c.differential_amplitude,
                    c.offset,
                    c.split_cycle,
                ),
                wing(
                    c.amplitude - 0.5 * c.differential_amplitude,
                    c.offset,
                    -c.split_cycle,
                ),
            ];
            (gyro_sum, n) = (Vector3::zeros(), 0.0);
            next_update += period;
        }
        wings.advance(t + STEP, &command).unwrap();
        (state, h) = body
            .advance(&state, &wrench, &wind, STEP, h.min(STEP), tolerance)
            .unwrap();
        worst = worst.max(state.position_world.norm());
        if std::env::var("HOVER_TRACE").is_ok() && k % 250 == 0 {
            let (r, p, y) = state.attitude.euler_angles();
            let (er, ep, ey) = estimate.attitude.euler_angles();
            eprintln!(
                "t {t:.3} pos {:?} est {:?} rpy {:.3} {:.3} {:.3} est {:.3} {:.3} {:.3} A {:.3}/{:.3}",
                (state.position_world * 1e3).as_slice(),
                (estimate.position_world * 1e3).as_slice(),
                r,
                p,
                y,
                er,
                ep,
                ey,
                command.wings[0].stroke_amplitude,
                command.wings[1].stroke_amplitude
            );
        }
    }
    (worst, state)
}

#[test]
fn the_mfi_hovers_in_place_for_a_second() {
    let (worst, end) = hover(1.0, Vector3::zeros(), |_| Vector3::zeros());
    let (roll, pitch, _) = end.attitude.euler_angles();
    println!(
        "hover 1 s: largest excursion {:.2} mm, end at {:?} mm, roll {:.1} pitch {:.1} deg",
        worst * 1e3,
        end.position_world * 1e3,
        roll.to_degrees(),
        pitch.to_degrees()
    );
    assert!(worst < 5e-3, "stays within 5 mm: {worst}");
}

#[test]
fn the_mfi_returns_after_a_side_gust() {
    let (worst, end) = hover(1.5, Vector3::zeros(), |t| {
        if (0.2..0.4).contains(&t) {
            Vector3::new(0.0, 0.5, 0.0)
        } else {
            Vector3::zeros()
        }
    });
    println!(
        "gust: largest excursion {:.2} mm, end at {:?} mm",
        worst * 1e3,
        end.position_world * 1e3
    );
    assert!(
        end.position_world.norm() < 5e-3,
        "back within 5 mm: {:?}",
        end.position_world
    );
}
