//! Sensors and wind: at rest, in steady rotation and under acceleration each reads what geometry
//! says; noise has the configured statistics and repeats from its seed; gusts follow their profiles.

use std::f64::consts::PI;

use nalgebra::{UnitQuaternion, Vector3};
use vifs_physics::body::from_euler_zyx;
use vifs_physics::sensors::{Compass, Errors, Noise, Ocelli, RateGyro};
use vifs_physics::wind::{GustShape, Wind};

const QUIET: Errors = Errors {
    bias: Vector3::new(0.0, 0.0, 0.0),
    noise: 0.0,
};

#[test]
fn the_gyro_reads_steady_rotation_after_its_bandwidth() {
    let mut gyro = RateGyro {
        bandwidth: 50.0,
        errors: QUIET,
        filtered: Vector3::zeros(),
    };
    let mut noise = Noise::new(1, 0);
    assert_eq!(
        gyro.read(&mut noise),
        Vector3::zeros(),
        "at rest it reads zero"
    );
    let rate = Vector3::new(1.0, -2.0, 3.0);
    let tau = 1.0 / (2.0 * PI * 50.0);
    gyro.step(&rate, tau);
    // first order: 1 - 1/e of the step after one time constant, whatever the step size
    assert!((gyro.read(&mut noise) - rate * (1.0 - (-1.0f64).exp())).norm() < 1e-12);
    for _ in 0..100 {
        gyro.step(&rate, 1e-3);
    }
    assert!((gyro.read(&mut noise) - rate).norm() < 1e-9);
    let biased = RateGyro {
        errors: Errors {
            bias: Vector3::new(0.1, 0.0, 0.0),
            noise: 0.0,
        },
        ..gyro
    };
    assert!((biased.read(&mut noise).x - 1.1).abs() < 1e-9);
}

#[test]
fn noise_has_the_configured_statistics_and_repeats_from_its_seed() {
    let mut noise = Noise::new(42, 3);
    let samples: Vec<f64> = (0..200_000).map(|_| 0.5 * noise.gaussian()).collect();
    let mean = samples.iter().sum::<f64>() / samples.len() as f64;
    let sd =
        (samples.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / samples.len() as f64).sqrt();
    assert!(
        mean.abs() < 5e-3 && (sd / 0.5 - 1.0).abs() < 1e-2,
        "mean {mean}, sd {sd}"
    );
    // the normal's mass within 1, 2 and 3 sigma and its kurtosis, to a few standard errors of
    // 200,000 samples (the ziggurat's tail starts at 3.44 sigma)
    let within =
        |k: f64| samples.iter().filter(|x| x.abs() < k * 0.5).count() as f64 / samples.len() as f64;
    for (k, mass, tolerance) in [
        (1.0, 0.6827, 5e-3),
        (2.0, 0.9545, 2e-3),
        (3.0, 0.9973, 5e-4),
    ] {
        assert!(
            (within(k) - mass).abs() < tolerance,
            "Gaussian: {} within {k} sigma",
            within(k)
        );
    }
    let kurtosis =
        samples.iter().map(|x| (x - mean).powi(4)).sum::<f64>() / samples.len() as f64 / sd.powi(4);
    assert!((kurtosis - 3.0).abs() < 0.06, "kurtosis {kurtosis}");
    let again: Vec<f64> = {
        let mut n = Noise::new(42, 3);
        (0..1000).map(|_| 0.5 * n.gaussian()).collect()
    };
    assert_eq!(&samples[..1000], &again[..]);
    let mut other = Noise::new(43, 3);
    assert_ne!(other.gaussian() * 0.5, samples[0]);
}

#[test]
fn ocelli_read_roll_and_pitch_from_the_sky() {
    let ocelli = Ocelli::new(PI / 4.0, 1.0, 0.1, 0.0);
    let mut noise = Noise::new(0, 0);
    let (roll, pitch) = ocelli.read(&UnitQuaternion::identity(), &mut noise);
    assert!(roll.abs() < 1e-12 && pitch.abs() < 1e-12);
    for angle in [-0.6, -0.1, 0.2, 0.7] {
        let (roll, _) = ocelli.read(&from_euler_zyx(angle, 0.0, 0.0), &mut noise);
        assert!((roll - angle).abs() < 1e-12, "roll {angle}: {roll}");
        let (_, pitch) = ocelli.read(&from_euler_zyx(0.0, angle, 0.0), &mut noise);
        assert!((pitch - angle).abs() < 1e-12, "pitch {angle}: {pitch}");
        // yaw changes nothing in a world lit from above
        let (r, p) = ocelli.read(&from_euler_zyx(0.0, 0.0, angle), &mut noise);
        assert!(r.abs() < 1e-12 && p.abs() < 1e-12);
    }
    // roll and pitch together, upside down included: each read exactly (asin(cos pitch sin roll)
    // would read 25.66 deg for roll 30 at pitch 30)
    for (roll, pitch) in [
        (30.0, 30.0),
        (-50.0, 20.0),
        (10.0, -70.0),
        (150.0, 10.0),
        (-120.0, -40.0),
    ] {
        let q = from_euler_zyx(f64::to_radians(roll), f64::to_radians(pitch), 0.4);
        let (r, p) = ocelli.read(&q, &mut noise);
        assert!(
            (r.to_degrees() - roll).abs() < 1e-9,
            "roll {roll} at pitch {pitch}: {}",
            r.to_degrees()
        );
        assert!(
            (p.to_degrees() - pitch).abs() < 1e-9,
            "pitch {pitch} at roll {roll}: {}",
            p.to_degrees()
        );
    }
}

#[test]
fn the_compass_reads_the_field_and_the_heading_tilt_compensated() {
    let compass = Compass::earth(50e-6, 60f64.to_radians(), 0.0, 0.0);
    let mut noise = Noise::new(0, 0);
    for (roll, pitch, yaw) in [
        (0.0, 0.0, 0.0),
        (0.0, 0.0, 1.0),
        (0.3, -0.2, -2.5),
        (-0.5, 0.4, 2.0),
    ] {
        let q = from_euler_zyx(roll, pitch, yaw);
        let (field, heading) = compass.read(&q, roll, pitch, &mut noise);
        assert!((field - q.inverse() * compass.field_world.normalize()).norm() < 1e-12);
        assert!(
            (heading - yaw).abs() < 1e-9,
            "{roll} {pitch} {yaw}: heading {heading}"
        );
    }
}

#[test]
fn gusts_follow_their_profiles() {
    let base = Wind {
        steady_world: Vector3::new(0.5, 0.0, 0.0),
        shape: GustShape::OneMinusCosine,
        start: 1.0,
        duration: 0.4,
        peak: 2.0,
        direction_world: Vector3::y(),
    };
    assert_eq!(base.velocity_world(0.5), Vector3::new(0.5, 0.0, 0.0));
    assert!(
        (base.velocity_world(1.2) - Vector3::new(0.5, 2.0, 0.0)).norm() < 1e-12,
        "peak at mid-gust"
    );
    assert!(
        (base.gust_speed(1.1) - 1.0).abs() < 1e-12,
        "half way up at a quarter"
    );
    assert_eq!(base.gust_speed(1.4), 0.0);
    let step = Wind {
        shape: GustShape::Step,
        ..base
    };
    assert_eq!(
        (
            step.gust_speed(0.99),
            step.gust_speed(1.0),
            step.gust_speed(1.39),
            step.gust_speed(1.4)
        ),
        (0.0, 2.0, 2.0, 0.0)
    );
    assert_eq!(
        Wind {
            shape: GustShape::None,
            ..base
        }
        .gust_speed(1.2),
        0.0
    );
}
