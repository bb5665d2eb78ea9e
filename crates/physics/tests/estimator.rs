//! The estimator's corrections: the complementary filter from a position measurement, and the
//! start from the mean of the first attitude readings.

use nalgebra::{UnitQuaternion, Vector3};
use vifs_physics::control::{Estimator, Readings};

const G: f64 = 9.81;

fn at_rest() -> Estimator {
    Estimator::at_rest(0.2, 0.0)
}

#[test]
fn the_complementary_filter_removes_an_accelerometer_bias_with_no_steady_error() {
    // at rest on the midline, an accelerometer that reads 0.02 m/s^2 sideways: dead reckoning
    // alone is 0.02 t^2 / 2 off; corrected toward y = 0 once per 1/150 s wingbeat at 0.5 Hz it
    // converges, with the bias estimated
    let (dt, period, bias): (f64, f64, f64) = (1e-4, 1.0 / 150.0, 0.02);
    let r = Readings {
        accelerometer: Vector3::new(0.0, bias, G),
        ..Default::default()
    };
    let (mut corrected, mut dead_reckoned) = (at_rest(), at_rest());
    let crossover = std::f64::consts::TAU * 0.5;
    for wingbeat in 0..(20.0 / period) as usize {
        for _ in 0..(period / dt).round() as usize {
            corrected.step(&r, G, dt);
            dead_reckoned.step(&r, G, dt);
        }
        if wingbeat > 0 {
            corrected.correct_position(1, 0.0, crossover, period);
        }
    }
    assert!(
        dead_reckoned.position_world.y > 3.9,
        "{}",
        dead_reckoned.position_world.y
    );
    assert!(
        corrected.position_world.y.abs() < 1e-6,
        "{}",
        corrected.position_world.y
    );
    assert!(corrected.velocity_world.y.abs() < 1e-6);
    assert!((corrected.acceleration_bias_world.y - bias).abs() < 1e-6 * bias);
}

#[test]
fn the_attitude_starts_from_the_mean_of_the_first_readings() {
    // readings alternating +-1 deg of roll about 0.5 deg: after an even number of them (within
    // the correction time) the roll is their mean, not the first
    let mut e = at_rest();
    let roll = |k: usize| f64::to_radians(0.5 + if k.is_multiple_of(2) { 1.0 } else { -1.0 });
    for k in 0..100 {
        let r = Readings {
            accelerometer: Vector3::new(0.0, 0.0, G),
            ocelli_roll: roll(k),
            ..Default::default()
        };
        e.step(&r, G, 1e-4);
    }
    let (estimated, _, _) = e.attitude.euler_angles();
    assert!(
        (estimated - f64::to_radians(0.5)).abs() < 1e-12,
        "{}",
        estimated.to_degrees()
    );
}

#[test]
fn the_wingbeats_ripple_gives_the_dead_reckoned_climb_no_bias() {
    // A body at hover trim whose wingbeat shakes it along x (the drag's ripple, 16 mm/s as the
    // MFI's) and in pitch (0.01 rad) at 125 Hz, in quadrature so that the pitch rate follows the
    // horizontal force: its vertical acceleration is zero at every instant. The sensors as the
    // InertialSensors unit makes them: the specific force of the instant, the gyro's 100 Hz filter
    // advanced over each step with the rate at its start. An attitude half a step late (the
    // left-rectangle sum of that rate) rotates the force ripple into a mean vertical
    // acceleration of theta0 X Omega^3 h / 4 (2.5e-3 m/s^2 here); the estimator must stay
    // within a twentieth of it.
    let (h, frequency) = (1e-4, 125.0);
    let omega = std::f64::consts::TAU * frequency;
    let (x0, theta0) = (0.016 / omega, 0.01);
    let pitch = |t: f64| theta0 * (omega * t).cos();
    let pitch_rate = |t: f64| -theta0 * omega * (omega * t).sin();
    let specific_force_world =
        |t: f64| Vector3::new(-x0 * omega * omega * (omega * t).sin(), 0.0, G);
    let bandwidth = 100.0;
    let tau = 1.0 / (std::f64::consts::TAU * bandwidth);
    let mut gyro = vifs_physics::sensors::RateGyro {
        bandwidth,
        errors: vifs_physics::sensors::Errors {
            bias: Vector3::zeros(),
            noise: 0.0,
        },
        filtered: Vector3::zeros(),
    };
    let mut noise = vifs_physics::sensors::Noise::new(1, 0);
    let mut e = Estimator {
        attitude: UnitQuaternion::from_euler_angles(0.0, pitch(0.0), 0.0),
        velocity_world: Vector3::new(x0 * omega, 0.0, 0.0),
        gyro_time_constant: tau,
        ..at_rest()
    };
    let steps = 200 * (1.0 / (frequency * h)).round() as usize;
    for k in 0..steps {
        let t = k as f64 * h;
        if k > 0 {
            gyro.step(&Vector3::new(0.0, pitch_rate(t - h), 0.0), h);
        }
        let attitude = UnitQuaternion::from_euler_angles(0.0, pitch(t), 0.0);
        let r = Readings {
            gyro: gyro.read(&mut noise),
            accelerometer: attitude.inverse() * specific_force_world(t),
            ocelli_pitch: pitch(t),
            ..Default::default()
        };
        e.step(&r, G, h);
    }
    let rectified = theta0 * x0 * omega.powi(3) * h / 4.0;
    let mean_vertical = e.velocity_world.z / (steps as f64 * h);
    println!(
        "mean vertical acceleration {mean_vertical:.2e} m/s^2, half a step late {rectified:.2e}"
    );
    assert!(rectified > 2e-3);
    assert!(mean_vertical.abs() < rectified / 20.0, "{mean_vertical}");
}
