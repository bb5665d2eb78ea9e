//! The Reichardt eyes against docs/physics.md, Sensors: the mean response formula, tuning,
//! direction, contrast, aliasing, the onset transient, ripple, and the balance in a tunnel.

use std::f64::consts::{FRAC_PI_2, PI, TAU};

use nalgebra::{UnitQuaternion, Vector3};
use vifs_physics::environment::Environment;
use vifs_physics::vision::{Eye, EyeGeometry, Filters, Grating, Row, Tunnel, Waveform};

const SPACING: f64 = 1.5 * PI / 180.0;
const DT: f64 = 2e-4;
const TAU_DELAY: f64 = 0.035;

fn grating(period: f64, contrast: f64, waveform: Waveform, drift: f64) -> Grating {
    Grating {
        period,
        contrast,
        mean_luminance: 1.0,
        waveform,
        drift_speed: drift,
    }
}

/// A tunnel whose walls are `distance` from an insect on the x axis.
fn tunnel(distance: f64, left: Grating, right: Grating) -> Tunnel {
    Tunnel {
        geometry: Environment {
            tunnel_width: Some(2.0 * distance),
            ..Environment::default()
        },
        left_wall: left,
        right_wall: right,
        floor: left,
        ceiling: left,
        floor_plaid: false,
        background: 1.0,
    }
}

fn eye(azimuth: f64, detectors: usize) -> Eye {
    Eye::new(EyeGeometry {
        azimuth,
        elevation: 0.0,
        row: Row::Azimuth,
        detectors,
        spacing: SPACING,
        acceptance: 0.0,
    })
}

const BAND_PASS: Filters = Filters {
    photoreceptor: Some((1.0 / (TAU * 1.0), 1.0 / (TAU * 40.0))),
    delay: TAU_DELAY,
};
const NO_RECEPTOR_FILTER: Filters = Filters {
    photoreceptor: None,
    delay: TAU_DELAY,
};

/// Summed response every DT for `duration` seconds, the insect at `position(t)`.
fn respond(
    eye: &mut Eye,
    scene: &Tunnel,
    filters: &Filters,
    duration: f64,
    position: impl Fn(f64) -> Vector3<f64>,
) -> Vec<f64> {
    let q = UnitQuaternion::identity();
    (0..(duration / DT).round() as usize)
        .map(|k| {
            let t = k as f64 * DT;
            eye.update(scene, &position(t), &q, t, DT, filters)
        })
        .collect()
}

fn mean(x: &[f64]) -> f64 {
    x.iter().sum::<f64>() / x.len() as f64
}

/// Mean over the last `seconds` (a whole number of stimulus periods).
fn steady_mean(r: &[f64], seconds: f64) -> f64 {
    mean(&r[r.len() - (seconds / DT).round() as usize..])
}

/// The analytic mean of one detector (docs/physics.md, Sensors): dI^2 |H|^2 (w tau)/(1 + (w tau)^2)
/// sin(theta), positive for motion from A (smaller azimuth) to B.
fn analytic(d_i: f64, omega: f64, filters: &Filters, theta: f64) -> f64 {
    d_i * d_i * filters.photoreceptor_gain_squared(omega) * (omega * filters.delay)
        / (1.0 + (omega * filters.delay).powi(2))
        * theta.sin()
}

/// Phase lag theta of receptor B behind A for a pattern on the left wall at `distance` moving
/// backward (-x): 2 pi (x_A - x_B) / P, with x = D cot(azimuth).
fn wall_theta(eye: &Eye, k: usize, distance: f64, period: f64) -> f64 {
    let a = eye.receptor_angles();
    TAU * distance * (1.0 / a[k].tan() - 1.0 / a[k + 1].tan()) / period
}

#[test]
fn mean_response_matches_the_analytic_formula_within_two_percent() {
    let (distance, period, contrast) = (0.05, 0.01, 0.8);
    for speed in [0.02, 0.05, 0.1] {
        for filters in [BAND_PASS, NO_RECEPTOR_FILTER] {
            let scene = tunnel(
                distance,
                grating(period, contrast, Waveform::Sine, -speed),
                grating(period, contrast, Waveform::Sine, 0.0),
            );
            let mut e = eye(FRAC_PI_2, 1);
            let f = speed / period;
            let r = respond(&mut e, &scene, &filters, 3.0 + 2.0 / f, |_| {
                Vector3::zeros()
            });
            let got = steady_mean(&r, 2.0 / f);
            let expected = analytic(
                contrast,
                TAU * f,
                &filters,
                wall_theta(&e, 0, distance, period),
            );
            assert!(
                (got / expected - 1.0).abs() < 0.02,
                "v {speed}: {got} vs {expected}"
            );
        }
    }
}

#[test]
fn tuning_peaks_at_omega_tau_one_without_the_receptor_filter() {
    let (distance, period) = (0.05, 0.01);
    let mut best = (0.0, f64::MIN);
    for i in 4..=40 {
        let f = 0.25 * i as f64; // 1 to 10 Hz
        let scene = tunnel(
            distance,
            grating(period, 1.0, Waveform::Sine, -f * period),
            grating(period, 1.0, Waveform::Sine, 0.0),
        );
        let mut e = eye(FRAC_PI_2, 1);
        let r = respond(&mut e, &scene, &NO_RECEPTOR_FILTER, 0.5 + 4.0 / f, |_| {
            Vector3::zeros()
        });
        let m = steady_mean(&r, 4.0 / f);
        if m > best.1 {
            best = (f, m);
        }
    }
    let peak = 1.0 / (TAU * TAU_DELAY);
    assert!(
        (best.0 - peak).abs() <= 0.25,
        "peak at {} Hz, expected {peak:.2} Hz",
        best.0
    );
}

#[test]
fn response_reverses_with_direction_scales_with_contrast_squared_and_aliases() {
    let (distance, period, speed) = (0.05, 0.01, 0.05);
    let run = |contrast: f64, drift: f64, period: f64| {
        let scene = tunnel(
            distance,
            grating(period, contrast, Waveform::Sine, drift),
            grating(period, contrast, Waveform::Sine, 0.0),
        );
        let mut e = eye(FRAC_PI_2, 1);
        let f = drift.abs() / period;
        steady_mean(
            &respond(&mut e, &scene, &BAND_PASS, 3.0 + 2.0 / f, |_| {
                Vector3::zeros()
            }),
            2.0 / f,
        )
    };
    let leftward = run(0.5, -speed, period);
    let rightward = run(0.5, speed, period);
    assert!(
        leftward > 0.0 && (rightward / leftward + 1.0).abs() < 0.01,
        "{leftward} {rightward}"
    );
    assert!((run(1.0, -speed, period) / leftward - 4.0).abs() < 0.04);
    // an angular period of 1.5 receptor spacings (below the Nyquist limit of 2) reverses the sign
    let aliased_period = 1.5 * SPACING * distance;
    assert!(run(0.5, -speed * aliased_period / period, aliased_period) < 0.0);
}

#[test]
fn onset_transient_oscillates_at_the_stimulus_temporal_frequency() {
    // the seed's Fig. 13: a grating starts drifting; the response rings at its temporal frequency
    let (distance, period, f) = (0.05, 0.01, 8.0);
    let scene = tunnel(
        distance,
        grating(period, 1.0, Waveform::Sine, -f * period),
        grating(period, 1.0, Waveform::Sine, 0.0),
    );
    let mut e = eye(FRAC_PI_2, 20);
    let r = respond(&mut e, &scene, &BAND_PASS, 3.0, |_| Vector3::zeros());
    let settled = steady_mean(&r, 1.0);
    assert!(settled > 0.0);
    let window = &r[..(0.5 / DT) as usize];
    let crossings = window
        .windows(2)
        .filter(|w| (w[0] - settled).signum() != (w[1] - settled).signum())
        .count();
    let measured = crossings as f64 / (2.0 * 0.5);
    assert!(
        (measured - f).abs() <= 0.25 * f,
        "transient at {measured} Hz, stimulus {f} Hz"
    );
}

#[test]
fn twenty_detectors_cut_the_ripple_of_square_stripes() {
    let (distance, period, speed) = (0.05, 0.02, 0.1);
    let ripple = |detectors: usize| {
        let scene = tunnel(
            distance,
            grating(period, 1.0, Waveform::Square, -speed),
            grating(period, 1.0, Waveform::Square, 0.0),
        );
        let mut e = eye(FRAC_PI_2, detectors);
        let r = respond(&mut e, &scene, &BAND_PASS, 4.0, |_| Vector3::zeros());
        let tail = &r[r.len() - (1.0 / DT) as usize..];
        let m = mean(tail);
        (tail.iter().map(|x| (x - m).powi(2)).sum::<f64>() / tail.len() as f64).sqrt() / m.abs()
    };
    let (one, twenty) = (ripple(1), ripple(20));
    println!("square stripes: ripple/mean {one:.2} with one detector, {twenty:.3} with twenty");
    assert!(
        one > 0.5,
        "a single detector ripples about as strongly as its mean: {one}"
    );
    assert!(
        twenty < 0.15 * one,
        "twenty detectors: {twenty} vs one: {one}"
    );
}

#[test]
fn in_a_tunnel_the_eyes_balance_on_the_midline_and_weigh_wall_distance() {
    // forward flight at V between static walls: every receptor sees V/P; the nearer wall has the
    // smaller angular period, so (for small distances) the smaller response
    let (half_width, period, speed) = (0.03, 0.02, 0.2);
    let walls = grating(period, 1.0, Waveform::Sine, 0.0);
    let scene = Tunnel {
        geometry: Environment {
            tunnel_width: Some(2.0 * half_width),
            ..Environment::default()
        },
        left_wall: walls,
        right_wall: walls,
        floor: walls,
        ceiling: walls,
        floor_plaid: false,
        background: 1.0,
    };
    let fly = |offset: f64| {
        let mut left = eye(FRAC_PI_2, 20);
        let mut right = eye(-FRAC_PI_2, 20);
        let l = respond(&mut left, &scene, &BAND_PASS, 3.0, |t| {
            Vector3::new(speed * t, offset, 0.0)
        });
        let r = respond(&mut right, &scene, &BAND_PASS, 3.0, |t| {
            Vector3::new(speed * t, offset, 0.0)
        });
        (steady_mean(&l, 1.0), steady_mean(&r, 1.0), left)
    };
    let (l, r, _) = fly(0.0);
    assert!(
        l > 0.0 && r < 0.0,
        "image motion is backward on both sides: {l} {r}"
    );
    assert!((l + r).abs() < 0.01 * l, "balanced on the midline: {l} {r}");
    let offset = 0.01; // toward the left wall
    let (l, r, left_eye) = fly(offset);
    assert!(
        l.abs() < r.abs(),
        "the nearer (left) wall gives the smaller response: {l} {r}"
    );
    // as the geometry says: sum over detectors of sin(2 pi dx_k / P) with dx_k = D (cot a_k - cot a_k+1)
    let omega = TAU * speed / period;
    let expected = |distance: f64| {
        (0..20)
            .map(|k| {
                analytic(
                    1.0,
                    omega,
                    &BAND_PASS,
                    wall_theta(&left_eye, k, distance, period),
                )
            })
            .sum::<f64>()
    };
    let ratio = l.abs() / r.abs();
    let expected_ratio = expected(half_width - offset) / expected(half_width + offset);
    assert!(
        (ratio / expected_ratio - 1.0).abs() < 0.03,
        "left/right {ratio} vs {expected_ratio}"
    );
}

/// `grating.blurred_luminance(x, sigma)` by brute force: a fine quadrature of the Gaussian.
fn blurred_by_quadrature(g: &Grating, x: f64, sigma: f64) -> f64 {
    let n = 20_001;
    let (mut sum, mut weights) = (0.0, 0.0);
    for i in 0..n {
        let z = -8.0 + 16.0 * i as f64 / (n - 1) as f64;
        let w = (-0.5 * z * z).exp();
        sum += w * g.luminance(x + sigma * z, 0.0);
        weights += w;
    }
    sum / weights
}

#[test]
fn the_closed_form_blur_equals_a_quadrature_of_the_gaussian() {
    // both square-wave regimes (edges as error functions up to k sigma = 1, Fourier beyond)
    for waveform in [Waveform::Sine, Waveform::Square] {
        let g = grating(0.02, 0.7, waveform, 0.0);
        for sigma_over_period in [0.0, 1e-3, 0.02, 0.1, 0.159, 0.16, 0.3, 1.0] {
            let sigma = sigma_over_period * g.period;
            for i in 0..=40 {
                let x = -0.013 + 0.001 * i as f64;
                let got = g.blurred_luminance(x, sigma, 0.0);
                let expected = if sigma == 0.0 {
                    g.luminance(x, 0.0)
                } else {
                    blurred_by_quadrature(&g, x, sigma)
                };
                // the quadrature's own error at a square edge: one of its 20,001 points on the step
                assert!(
                    (got - expected).abs() < 5e-4,
                    "{waveform:?} sigma/P {sigma_over_period} x {x}: {got} vs {expected}"
                );
            }
        }
    }
}

/// A square wave of unit amplitude blurred by a Gaussian of standard deviation `s` (both in
/// phase), summed over its harmonics with a sine and an exponential each, to harmonic `10 / s`.
fn blurred_square_by_harmonics(phase: f64, s: f64) -> f64 {
    let phase = phase % TAU; // exact: keeps the arguments j phase small
    let terms = (10.0 / s / 2.0).ceil() as usize;
    4.0 / PI
        * (0..terms)
            .map(|i| (2 * i + 1) as f64)
            .map(|j| (j * phase).sin() * (-0.5 * (j * s).powi(2)).exp() / j)
            .sum::<f64>()
}

#[test]
fn the_square_blur_from_its_nearest_edges_equals_the_fourier_series_to_1e_13() {
    // a period of 2 pi m: the phase is x and the blur in phase is sigma; blurs in both regimes
    // (edges up to s = 0.35, harmonics beyond) and at the switch, phases over two periods either
    // side of 0, on and near the edges and the quarter periods between them
    let g = grating(TAU, 1.0, Waveform::Square, 0.0);
    let mut worst: f64 = 0.0;
    for s in [
        0.02, 0.05, 0.1, 0.18, 0.2, 0.25, 0.3, 0.3499, 0.35, 0.3501, 0.37, 0.5, 1.0, 2.0, 5.0,
    ] {
        let edges = (-4..=4).map(|n| n as f64 * FRAC_PI_2);
        let near = edges.flat_map(|e| [-1e-3, -1e-9, 0.0, 1e-9, 1e-3, 0.3 * s].map(|d| e + d));
        let grid = (0..=1000).map(|i| -4.0 * PI + 8.0 * PI * i as f64 / 1000.0);
        for phase in grid.chain(near) {
            let got = g.blurred_luminance(phase, s, 0.0) - 1.0;
            let error = (got - blurred_square_by_harmonics(phase, s)).abs();
            assert!(error < 1e-13, "s {s} phase {phase}: {got} off by {error:e}");
            worst = worst.max(error);
        }
    }
    println!("blurred square wave: at most {worst:.1e} from its Fourier series");
}

#[test]
fn a_receptors_blur_equals_its_gaussian_acceptance_traced_ray_by_ray() {
    // a tilted, rolled eye 3 mm off the midline: the closed form (the acceptance mapped onto the
    // wall through the hit point's derivative) against a 2-D quadrature of rays over the cone
    let walls = grating(0.02, 1.0, Waveform::Square, 0.0);
    let scene = tunnel(0.03, walls, walls);
    let acceptance = 3f64.to_radians();
    let geometry = EyeGeometry {
        azimuth: FRAC_PI_2,
        elevation: 0.2,
        row: Row::Azimuth,
        detectors: 20,
        spacing: SPACING,
        acceptance,
    };
    let eye = Eye::new(geometry);
    let attitude = UnitQuaternion::from_euler_angles(0.1, -0.15, 0.05);
    let position = Vector3::new(0.0031, 0.003, 0.0);
    let mut got = vec![0.0; 21];
    eye.sample(&scene, &position, &attitude, 0.0, &mut got);
    let sigma = acceptance / (8.0 * 2f64.ln()).sqrt();
    for (k, azimuth) in eye.receptor_angles().into_iter().enumerate() {
        let (mut sum, mut weights) = (0.0, 0.0);
        for i in -40..=40 {
            for j in -40..=40 {
                let (u, v) = (0.1 * i as f64, 0.1 * j as f64);
                let w = (-0.5 * (u * u + v * v)).exp();
                // a turn by sigma (u, v) about the receptor's axis, across its two tangents
                let (a, e) = (azimuth, geometry.elevation);
                let d = Vector3::new(e.cos() * a.cos(), e.cos() * a.sin(), e.sin());
                let ta = Vector3::new(-a.sin(), a.cos(), 0.0);
                let te = Vector3::new(-e.sin() * a.cos(), -e.sin() * a.sin(), e.cos());
                let offset = sigma * (u * ta + v * te);
                let ray = (d * offset.norm().cos() + offset.normalize() * offset.norm().sin())
                    .normalize();
                let ray = if offset.norm() == 0.0 { d } else { ray };
                sum += w * scene.trace(&position, &(attitude * ray), 0.0);
                weights += w;
            }
        }
        let expected = sum / weights;
        assert!(
            (got[k] - expected).abs() < 0.01,
            "receptor {k}: {} vs {expected}",
            got[k]
        );
    }
}

#[test]
fn the_floor_over_the_walls_reads_the_clearance_over_the_half_width() {
    // forward flight at V over a floor and between walls striped alike: every receptor sees V/P,
    // so the ventral eye's mean response over the lateral eye's is the ratio of the spatial
    // phases, in the small-angle regime h / d, with the eyes pitched by theta
    // h / (d cos^3 theta), yawed by psi h cos^3 psi / d, pitched and yawed
    // h cos^3 psi / (d cos^3 theta) (the controller's `ventral_clearance` inverts it). Short arrays
    // (4 detectors) and a long period keep 2 pi dphi D / P near 0.05.
    let (half_width, period, speed) = (0.03, 0.1, 0.2);
    let stripes = grating(period, 1.0, Waveform::Sine, 0.0);
    for (clearance, pitch, yaw) in [
        (0.03, 0.0, 0.0),
        (0.015, 0.0, 0.0),
        (0.03, 0.3, 0.0),
        (0.02, -0.2, 0.0),
        (0.03, 0.0, 0.3),
        (0.02, 0.2, -0.4),
    ] {
        let scene = Tunnel {
            geometry: Environment {
                tunnel_width: Some(2.0 * half_width),
                floor: Some(-clearance),
                ceiling: None,
            },
            left_wall: stripes,
            right_wall: stripes,
            floor: stripes,
            ceiling: stripes,
            floor_plaid: false,
            background: 1.0,
        };
        let geometry = |azimuth, elevation, row| EyeGeometry {
            azimuth,
            elevation,
            row,
            detectors: 4,
            spacing: SPACING,
            acceptance: 0.0,
        };
        let mut lateral = Eye::new(geometry(FRAC_PI_2, 0.0, Row::Azimuth));
        let mut ventral = Eye::new(geometry(PI, -FRAC_PI_2, Row::Elevation));
        let q = UnitQuaternion::from_euler_angles(0.0, pitch, yaw);
        let mut means = [&mut lateral, &mut ventral].map(|eye| {
            let r: Vec<f64> = (0..(2.0 / DT) as usize)
                .map(|k| {
                    let t = k as f64 * DT;
                    let p = Vector3::new(speed * t, 0.0, 0.0);
                    eye.update(&scene, &p, &q, t, DT, &NO_RECEPTOR_FILTER)
                })
                .collect();
            steady_mean(&r, 1.0)
        });
        means[0] = means[0].abs();
        let read =
            vifs_physics::control::ventral_clearance(means[1], means[0], half_width, &q).unwrap();
        assert!(
            (read / clearance - 1.0).abs() < 0.01,
            "clearance {clearance} m at pitch {pitch}, yaw {yaw}: read {read} m"
        );
    }
}
