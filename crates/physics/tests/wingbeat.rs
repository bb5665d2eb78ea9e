//! The kinematic wingbeat generator: commanded shape, and no jumps when commands change.

use std::f64::consts::PI;

use vifs_physics::StateVisitor;
use vifs_physics::wing::WingKinematics;
use vifs_physics::wingbeat::{WingCommand, WingbeatCommand, WingbeatGenerator};

fn command(
    amplitude: f64,
    offset: f64,
    split: f64,
    alpha: f64,
    timing: f64,
    frequency: f64,
) -> WingbeatCommand {
    let w = WingCommand {
        stroke_amplitude: amplitude,
        stroke_offset: offset,
        split_cycle: split,
        angle_of_attack: alpha,
        rotation_timing: timing,
    };
    WingbeatCommand {
        frequency,
        wings: [w, w],
    }
}

/// Samples the left wing every `dt` from `t0` for `n` samples, changing the command at `switch`.
fn samples(
    first: WingbeatCommand,
    second: WingbeatCommand,
    switch: f64,
    dt: f64,
    n: usize,
) -> Vec<(f64, WingKinematics)> {
    let mut g = WingbeatGenerator::new(0.0, first, 0.2).unwrap();
    (0..n)
        .map(|k| {
            let t = k as f64 * dt;
            g.advance(t, if t < switch { &first } else { &second })
                .unwrap();
            (t, g.kinematics(t)[0])
        })
        .collect()
}

#[test]
fn strokes_have_the_commanded_amplitude_mean_and_forward_fraction() {
    for (amplitude, offset, split) in [(2.0, 0.0, 0.0), (1.5, 0.2, 0.2), (1.0, -0.3, -0.3)] {
        let f = 150.0;
        let c = command(amplitude, offset, split, 0.7, 0.0, f);
        let n = 20_000; // per wingbeat
        let dt = 1.0 / (f * n as f64);
        // the second wingbeat: steady
        let s: Vec<_> = samples(c, c, 1.0, dt, 2 * n).split_off(n);
        let phi: Vec<f64> = s.iter().map(|(_, k)| k.stroke).collect();
        let (max, min) = phi
            .iter()
            .fold((f64::MIN, f64::MAX), |(a, b), &x| (a.max(x), b.min(x)));
        let mean = phi.iter().sum::<f64>() / phi.len() as f64;
        let forward = s.iter().filter(|(_, k)| k.stroke_rate > 0.0).count() as f64 / s.len() as f64;
        assert!(
            (max - min - amplitude).abs() < 1e-6,
            "peak to peak {}",
            max - min
        );
        assert!((mean - offset).abs() < 1e-3, "mean {mean}");
        assert!(
            (forward - (1.0 - split) / 2.0).abs() < 1e-3,
            "forward fraction {forward}"
        );
        // mid-stroke angle of attack: psi = alpha forward, pi - alpha backward
        let d = (1.0 - split) / 2.0;
        let at = |phase: f64| s[(phase * n as f64) as usize].1;
        assert!((at(d / 2.0).rotation - 0.7).abs() < 1e-12);
        assert!((at(d + (1.0 - d) / 2.0).rotation - (PI - 0.7)).abs() < 1e-12);
    }
}

#[test]
fn rotation_is_centred_on_reversal_shifted_by_the_timing() {
    let f = 100.0;
    for timing in [0.0, 0.05, -0.05] {
        let c = command(2.0, 0.0, 0.0, PI / 4.0, timing, f);
        let dt = 1e-6;
        let s = samples(c, c, 1.0, dt, 20_000);
        // psi crosses pi/2 (mid-flip) at the supination centre: phase 0.5 - timing
        let crossing = s
            .windows(2)
            .find(|w| w[0].1.rotation < PI / 2.0 && w[1].1.rotation >= PI / 2.0)
            .unwrap()[1]
            .0;
        assert!(
            (crossing * f - (0.5 - timing)).abs() < 1e-3,
            "timing {timing}: crossing at phase {}",
            crossing * f
        );
    }
}

#[test]
fn command_changes_never_make_a_jump() {
    let f = 150.0;
    let first = command(2.0, 0.0, 0.0, PI / 4.0, 0.0, f);
    let second = WingbeatCommand {
        frequency: 180.0,
        ..command(1.2, 0.3, 0.25, PI / 3.0, 0.05, f)
    };
    let dt = 2e-7;
    // change the command in the middle of the first wingbeat; it takes effect at the next one
    let s = samples(first, second, 0.4 / f, dt, (3.0 / f / dt) as usize);
    let largest =
        |g: fn(&WingKinematics) -> f64| s.iter().map(|(_, k)| g(k).abs()).fold(0.0, f64::max);
    let max_rate = largest(|k| k.stroke_rate);
    let max_acc = largest(|k| k.stroke_acceleration);
    let max_rot_rate = largest(|k| k.rotation_rate);
    let max_rot_acc = largest(|k| k.rotation_acceleration);
    for w in s.windows(2) {
        let (a, b) = (w[0].1, w[1].1);
        assert!(
            (b.stroke - a.stroke).abs() <= 1.01 * max_rate * dt,
            "stroke jumps at {}",
            w[1].0
        );
        assert!(
            (b.stroke_rate - a.stroke_rate).abs() <= 1.01 * max_acc * dt,
            "stroke rate jumps at {}",
            w[1].0
        );
        assert!(
            (b.rotation - a.rotation).abs() <= 1.01 * max_rot_rate * dt,
            "rotation jumps at {}",
            w[1].0
        );
        assert!(
            (b.rotation_rate - a.rotation_rate).abs() <= 1.01 * max_rot_acc * dt,
            "rotation rate jumps at {}",
            w[1].0
        );
    }
    // The new wingbeat is the commanded one. Its forward stroke keeps the angle of attack of the
    // pronation that straddled the boundary; the new one shows from its backward stroke on.
    let boundary = 1.0 / f;
    let (forward, period) = (0.375, 1.0 / 180.0);
    let at = |t: f64| s.iter().find(|(ts, _)| *ts >= t).unwrap().1;
    assert!((at(boundary + 0.5 * forward * period).rotation - PI / 4.0).abs() < 1e-9);
    assert!(
        (at(boundary + (forward + 0.5 * (1.0 - forward)) * period).rotation - (PI - PI / 3.0))
            .abs()
            < 1e-9
    );
    assert!((at(boundary + (1.0 + 0.5 * forward) * period).rotation - PI / 3.0).abs() < 1e-9);
    let phi = at(boundary + forward * period).stroke;
    assert!((phi - (0.3 + 0.6)).abs() < 1e-6, "new peak {phi}");
}

/// The largest change of the stroke acceleration between neighbouring samples, over its peak.
fn largest_acceleration_step(s: &[(f64, WingKinematics)]) -> f64 {
    let peak = s
        .iter()
        .map(|(_, k)| k.stroke_acceleration.abs())
        .fold(0.0, f64::max);
    s.windows(2)
        .map(|w| (w[1].1.stroke_acceleration - w[0].1.stroke_acceleration).abs())
        .fold(0.0, f64::max)
        / peak
}

#[test]
fn stroke_acceleration_is_continuous_across_reschedules_and_split_cycle_reversals() {
    // sampled every 0.2 us: a smooth acceleration changes by at most jerk * dt, about 2e-4 of
    // its peak here; the half-cosines alone jumped by 17% (120 -> 80 deg) and 56% (split 0.2)
    let f = 150.0;
    let dt = 2e-7;
    let n = (4.0 / f / dt) as usize;
    let wide = command(120f64.to_radians(), 0.0, 0.0, PI / 4.0, 0.0, f);
    let narrow = command(80f64.to_radians(), 0.0, 0.0, PI / 4.0, 0.0, f);
    let split = command(120f64.to_radians(), 0.0, 0.2, PI / 4.0, 0.0, f);
    for (what, first, second) in [
        ("120 -> 80 deg", wide, narrow),
        ("80 -> 120 deg", narrow, wide),
        ("split cycle 0.2", split, split),
        (
            "split cycle 0 -> 0.2 at 190 Hz",
            wide,
            WingbeatCommand {
                frequency: 190.0,
                ..split
            },
        ),
    ] {
        let s = samples(first, second, 1.5 / f, dt, n);
        let step = largest_acceleration_step(&s);
        println!("{what}: largest acceleration step {:.2e} of the peak", step);
        assert!(step < 1e-3, "{what}: {step}");
    }
    // the split cycle keeps its timing: the stroke reverses at the forward fraction 0.4
    let s = samples(split, split, 1.0, dt, n);
    let reversal = s
        .windows(2)
        .find(|w| w[0].0 > 2.0 / f && w[0].1.stroke_rate > 0.0 && w[1].1.stroke_rate <= 0.0)
        .unwrap()[1]
        .0;
    assert!(
        (reversal * f - 2.4).abs() < 1e-4,
        "reversal at {}",
        reversal * f
    );
}

#[test]
fn a_steady_symmetric_wingbeat_is_a_cosine() {
    let (f, amplitude) = (150.0, 2.0);
    let c = command(amplitude, 0.1, 0.0, PI / 4.0, 0.0, f);
    let s = samples(c, c, 1.0, 1e-5, 2000);
    let w = 2.0 * PI * f;
    for (t, k) in &s {
        let phi = 0.1 - 0.5 * amplitude * (w * t).cos();
        assert!((k.stroke - phi).abs() < 1e-12, "at {t}: {} {phi}", k.stroke);
        let acc = 0.5 * amplitude * w * w * (w * t).cos();
        assert!((k.stroke_acceleration - acc).abs() < 1e-9 * w * w, "at {t}");
    }
}

/// A visitor that saves into, or restores from, a list of numbers.
enum Saved<'a> {
    Save(Vec<f64>),
    Restore(std::slice::Iter<'a, f64>),
}

impl StateVisitor for Saved<'_> {
    fn field(&mut self, x: &mut f64) -> Result<(), String> {
        match self {
            Saved::Save(saved) => saved.push(*x),
            Saved::Restore(from) => match from.next() {
                Some(y) if y.is_finite() => *x = *y,
                y => return Err(format!("state holds {y:?}")),
            },
        }
        Ok(())
    }

    fn restoring(&self) -> bool {
        matches!(self, Saved::Restore(_))
    }
}

fn saved(g: &WingbeatGenerator) -> Vec<f64> {
    let mut v = Saved::Save(Vec::new());
    g.clone().state(&mut v).unwrap();
    match v {
        Saved::Save(x) => x,
        Saved::Restore(_) => unreachable!(),
    }
}

/// `x` restored onto a fresh generator, every value used.
fn restored(c: WingbeatCommand, x: &[f64]) -> Result<WingbeatGenerator, String> {
    let mut g = WingbeatGenerator::new(0.0, c, 0.2).unwrap();
    let mut v = Saved::Restore(x.iter());
    g.state(&mut v)?;
    match v {
        Saved::Restore(rest) if rest.len() > 0 => Err("values left over".into()),
        _ => Ok(g),
    }
}

#[test]
fn the_state_round_trips_mid_rotation() {
    let c = command(2.0, 0.1, 0.1, 0.6, 0.03, 150.0);
    let mut g = WingbeatGenerator::new(0.0, c, 0.2).unwrap();
    g.advance(0.0031, &c).unwrap(); // inside the supination
    // restored onto a generator of another command, still in its first cycle
    let other = command(1.0, 0.0, 0.0, 0.5, 0.0, 200.0);
    let copy = restored(other, &saved(&g)).unwrap();
    assert_eq!(copy, g);
    assert!(restored(other, &saved(&g)[..10]).is_err());
}

#[test]
fn a_wingbeat_late_in_time_flies_as_one_at_zero() {
    // At 2^46 s the ulp of the time (1/64 s) exceeds the 6.7 ms period: a clock kept in
    // absolute time stops advancing there. The phase is kept apart, so the wings fly the same.
    let c = command(2.0, 0.1, 0.1, 0.6, -0.03, 150.0);
    let flown = |start: f64| {
        let mut g = WingbeatGenerator::new(start, c, 0.2).unwrap();
        (1..=12)
            .map(|k| {
                let t = start + 0.25 * k as f64;
                g.advance(t, &c).unwrap();
                g.kinematics(t)[0]
            })
            .collect::<Vec<_>>()
    };
    let reference = flown(0.0);
    assert!(reference.iter().any(|k| k.stroke_rate != 0.0));
    for start in [2f64.powi(46), 2f64.powi(50)] {
        assert_eq!(flown(start), reference, "start {start}");
    }
}

#[test]
fn a_span_of_too_many_wingbeats_is_refused_and_changes_nothing() {
    let c = command(2.0, 0.0, 0.0, 0.6, 0.0, 150.0);
    let mut g = WingbeatGenerator::new(0.0, c, 0.2).unwrap();
    g.advance(0.01, &c).unwrap();
    let before = g.clone();
    for span in [1e6, 1e300, f64::INFINITY] {
        let message = g.advance(0.01 + span, &c).unwrap_err();
        assert!(message.contains("wingbeats"), "{message}");
        assert_eq!(g, before);
    }
    g.advance(100.0, &c).unwrap(); // 15,000 wingbeats are within the budget
}

#[test]
fn a_damaged_state_is_refused() {
    let c = command(2.0, 0.1, 0.1, 0.6, 0.03, 150.0);
    let mut g = WingbeatGenerator::new(0.0, c, 0.2).unwrap();
    g.advance(0.0031, &c).unwrap();
    let state = saved(&g);
    let changed = |at: usize, x: f64| {
        let mut s = state.clone();
        s[at] = x;
        s
    };
    // time, phase, frequency; per wing its command (5), stroke and rotation (8), a flip flag
    // and, flipping, the flip (4), then the pending count
    let flag_at = 3 + 5 + 8;
    assert_eq!(state[flag_at], 1.0, "mid-rotation: {state:?}");
    let count_at = flag_at + 1 + 4;
    for (what, bad, needle) in [
        ("NaN time", changed(0, f64::NAN), "NaN"),
        ("phase past the cycle", changed(1, 0.5), "phase"),
        ("zero frequency", changed(2, 0.0), "frequency"),
        ("split cycle past 0.5", changed(5, 0.9), "split"),
        ("forward fraction 0", changed(11, 0.0), "forward fraction"),
        ("flag 2", changed(flag_at, 2.0), "flag 2"),
        (
            "negative flip",
            changed(flag_at + 2, -1e-3),
            "negative duration",
        ),
        // a pending count of 2^31 is refused at once, not read value by value
        (
            "2^31 pending",
            changed(count_at, 2f64.powi(31)),
            "at most 4",
        ),
        (
            "one value too many",
            [state.clone(), vec![0.0]].concat(),
            "left over",
        ),
    ] {
        let message = restored(c, &bad).unwrap_err();
        assert!(message.contains(needle), "{what}: {message}");
    }
}
