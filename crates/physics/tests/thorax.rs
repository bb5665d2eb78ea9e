//! The electromechanical wing drive: resonance, quality factor and linearity as designed.

use std::f64::consts::PI;

use vifs_physics::thorax::{MFI_THORAX, StrokeState, Thorax};

/// Steady stroke half-amplitude under `V(t) = volts sin(2 pi f t)`, after the transient.
fn steady_amplitude(thorax: &Thorax, volts: f64, frequency: f64) -> f64 {
    let h = 1.0 / (frequency * 400.0);
    let mut s = StrokeState::default();
    let settle = (3.0 * thorax.quality_factor / PI).ceil() as usize + 40; // ~ 3 time constants
    let mut peak: f64 = 0.0;
    for k in 0..(settle + 5) * 400 {
        let t = k as f64 * h;
        let v = |t: f64| volts * (2.0 * PI * frequency * t).sin();
        s = thorax.rk4(&s, h, [v(t), v(t + 0.5 * h), v(t + h)]);
        if k >= settle * 400 {
            peak = peak.max(s.angle.abs());
        }
    }
    peak
}

#[test]
fn amplitude_peaks_at_the_designed_resonance_with_the_designed_quality_factor() {
    let thorax = Thorax {
        aero_damping: 0.0,
        ..MFI_THORAX
    };
    let volts = 10.0;
    let sweep: Vec<(f64, f64)> = (120..=180)
        .map(|f| (f as f64, steady_amplitude(&thorax, volts, f as f64)))
        .collect();
    let (f_peak, a_peak) = sweep
        .iter()
        .copied()
        .fold((0.0, 0.0), |b, x| if x.1 > b.1 { x } else { b });
    assert!((f_peak - 150.0).abs() <= 1.0, "peak at {f_peak} Hz");
    // at resonance the stroke is Q times the static stroke
    let q = a_peak / (thorax.static_gain() * volts);
    assert!((q / 20.0 - 1.0).abs() < 0.02, "Q = {q}");
    // half-power bandwidth f_r / Q
    let half = a_peak / 2f64.sqrt();
    let above: Vec<f64> = sweep
        .iter()
        .filter(|(_, a)| *a >= half)
        .map(|(f, _)| *f)
        .collect();
    let bandwidth = above.last().unwrap() - above.first().unwrap();
    assert!(
        (bandwidth - 150.0 / 20.0).abs() <= 2.0,
        "bandwidth {bandwidth} Hz"
    );
}

#[test]
fn steady_amplitude_scales_with_voltage() {
    let linear = Thorax {
        aero_damping: 0.0,
        ..MFI_THORAX
    };
    let (a1, a2) = (
        steady_amplitude(&linear, 5.0, 150.0),
        steady_amplitude(&linear, 10.0, 150.0),
    );
    assert!((a2 / a1 - 2.0).abs() < 1e-3, "{a1} {a2}");
    // the air's quadratic damping makes it sublinear; the describing-function voltage still gets
    // the commanded amplitude within a few percent
    let (b1, b2) = (
        steady_amplitude(&MFI_THORAX, 5.0, 150.0),
        steady_amplitude(&MFI_THORAX, 10.0, 150.0),
    );
    assert!(b2 > b1 && b2 / b1 < 1.9, "{b1} {b2}");
    let target = 60f64.to_radians();
    let volts = MFI_THORAX.voltage_for(target, 150.0);
    assert!(volts < MFI_THORAX.max_voltage, "{volts} V");
    let got = steady_amplitude(&MFI_THORAX, volts, 150.0);
    assert!(
        (got / target - 1.0).abs() < 0.05,
        "{} deg for {} V",
        got.to_degrees(),
        volts
    );
}
