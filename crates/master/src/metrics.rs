//! Figures of a run computed while it steps, without keeping the trajectory: an [`Observer`]
//! that folds each communication point into a few numbers.
//!
//! A metric is written `kind:signal`, with a bound for the settling kinds and divisors by
//! parameters: `max:body.position.y`, `settle:body.position.y<0.005`,
//! `wingbeat_mean:aero.force.z/body.mass/body.gravity`. Kinds:
//! - `final`, `min`, `max`, `absmax` (largest |x|);
//! - `mean`, `rms`: over the run's time, by the trapezoidal rule;
//! - `wingbeat_mean`: the mean over the whole wingbeats in the run, a wingbeat being the time
//!   between two stroke reversals of the left wing (`wings.left.stroke_rate` falling through
//!   zero), so the partial wingbeat at either end does not bias it: the time average, by the
//!   trapezoidal rule, from the first reversal to the last, each placed between its samples by
//!   linear interpolation of the rate (a reversal on a sample, its rate 0 or a rounding either
//!   side of it, otherwise moves a wingbeat's end by a whole sample);
//! - `settle:x<b`: the time from which |x| stays below b to the end (NaN if it ends above b);
//! - `recovery:x<b`: that time less the time of the largest |x| (the time to recover);
//! - `excursion:prefix`: the largest distance of (prefix.x, prefix.y, prefix.z) from its start.
//!
//! A time window at the end, `@from` or `@from:to` (seconds of the simulation's clock, both
//! ends included), restricts any kind to the communication points within it:
//! `absmax:body.position.z@0.2` is the largest |z| after the launch's first 0.2 s,
//! `mean:body.velocity.x@1:2` the mean speed over the second second, `settle:x<0.005@0.5` the
//! time from which |x| stays below the bound, counted from the points after 0.5 s (an
//! excursion's start is then its position at `from`). A window that holds no point gives NaN.
//!
//! The scenarios have ready-made sets ([`preset`]).

use crate::error::Error;
use crate::run::Observer;

/// A signal's figure, as parsed from its text; `name` is the table's column.
#[derive(Clone, Debug, PartialEq)]
pub struct Metric {
    pub name: String,
    kind: Kind,
    signal: String,
    bound: f64,
    /// Parameters the figure is divided by (`/body.mass`).
    divisors: Vec<String>,
    /// The time window `[from, to]` [s] of the points it folds (`@from:to`; all by default).
    window: (f64, f64),
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Kind {
    Final,
    Min,
    Max,
    AbsMax,
    Mean,
    Rms,
    WingbeatMean,
    Settle,
    Recovery,
    Excursion,
}

const KINDS: &[(&str, Kind)] = &[
    ("final", Kind::Final),
    ("min", Kind::Min),
    ("max", Kind::Max),
    ("absmax", Kind::AbsMax),
    ("mean", Kind::Mean),
    ("rms", Kind::Rms),
    ("wingbeat_mean", Kind::WingbeatMean),
    ("settle", Kind::Settle),
    ("recovery", Kind::Recovery),
    ("excursion", Kind::Excursion),
];

/// The signal whose falling zero crossings separate wingbeats (a stroke reversal).
pub const WINGBEAT_CLOCK: &str = "wings.left.stroke_rate";

/// The ready-made metrics of a scenario, (column, metric), or None for a name that is none.
/// Tunnel: the largest offset from the midline, the time from it back to within 1 mm of the
/// midline (2% of the 0.1 m tunnel's half-width; the gusts take the flights 1.6-5 mm off it, so
/// 10%, 5 mm, would leave most of them there and time nothing), the mean forward speed. Hover
/// and tethered: lift over weight (whole wingbeats), the mean electrical power of the drive (0
/// with the kinematic wings); hover also the largest distance from the start.
pub fn preset(name: &str) -> Option<&'static [(&'static str, &'static str)]> {
    const LIFT: (&str, &str) = (
        "lift_weight",
        "wingbeat_mean:aero.force.z/body.mass/body.gravity",
    );
    const POWER: (&str, &str) = ("power", "mean:wings.power");
    Some(match name {
        "tunnel" => &[
            ("peak_offset", "absmax:body.position.y"),
            ("recovery_time", "recovery:body.position.y<0.001"),
            ("mean_speed", "mean:body.velocity.x"),
        ],
        "hover" => &[("excursion", "excursion:body.position"), LIFT, POWER],
        "tethered" => &[LIFT, POWER],
        _ => return None,
    })
}

/// The scenarios that have a set in [`preset`].
const SCENARIOS: [&str; 3] = ["tunnel", "hover", "tethered"];

/// The metric of a scenario's set whose column is `name` (`lift_weight`), if one is.
pub fn preset_column(name: &str) -> Option<Metric> {
    let (_, text) = SCENARIOS
        .iter()
        .filter_map(|s| preset(s))
        .flatten()
        .find(|(column, _)| *column == name)?;
    Metric::parse(&format!("{name}={text}")).ok()
}

impl Metric {
    /// What the figure's unit is made of: the output whose unit it has (none for the times of
    /// settle and recovery, in seconds; an excursion's prefix.x), and the parameters it is
    /// divided by.
    pub fn unit_terms(&self) -> (Option<String>, &[String]) {
        let signal = match self.kind {
            Kind::Settle | Kind::Recovery => None,
            Kind::Excursion => Some(format!("{}.x", self.signal)),
            _ => Some(self.signal.clone()),
        };
        (signal, &self.divisors)
    }

    /// `[name=]kind:signal[<bound][/parameter...][@from[:to]]`; the name defaults to the text.
    /// A text that is no metric is an [`Error::Experiment`].
    pub fn parse(text: &str) -> Result<Metric, Error> {
        let bad = |why: &str| Error::Experiment(format!("metric {text}: {why}"));
        let (name, body) = match text.split_once('=') {
            Some((name, body)) => (name.trim(), body.trim()),
            None => (text.trim(), text.trim()),
        };
        let (body, window) = match body.split_once('@') {
            Some((body, window)) => (
                body.trim(),
                Self::window(window).ok_or_else(|| {
                    bad("the window after @ is from or from:to, in seconds, from <= to")
                })?,
            ),
            None => (body, (f64::NEG_INFINITY, f64::INFINITY)),
        };
        let (kind_text, rest) = body
            .split_once(':')
            .ok_or_else(|| bad("expected kind:signal, e.g. max:body.position.y"))?;
        let kind = KINDS
            .iter()
            .find(|(k, _)| *k == kind_text)
            .map(|(_, k)| *k)
            .ok_or_else(|| {
                let kinds: Vec<&str> = KINDS.iter().map(|(k, _)| *k).collect();
                bad(&format!(
                    "no kind {kind_text} (kinds: {})",
                    kinds.join(", ")
                ))
            })?;
        let mut parts = rest.split('/');
        let head = parts.next().unwrap_or_default();
        let divisors: Vec<String> = parts.map(|p| p.trim().to_owned()).collect();
        let (signal, bound) = match head.split_once('<') {
            Some((signal, bound)) => {
                let bound: f64 = bound
                    .trim()
                    .parse()
                    .ok()
                    .filter(|b: &f64| b.is_finite() && *b > 0.0)
                    .ok_or_else(|| bad("the bound after < must be a positive number"))?;
                (signal.trim(), bound)
            }
            None => (head.trim(), f64::NAN),
        };
        let needs_bound = matches!(kind, Kind::Settle | Kind::Recovery);
        if needs_bound == bound.is_nan() {
            return Err(bad(if needs_bound {
                "settle and recovery need a bound: kind:signal<bound"
            } else {
                "only settle and recovery take a bound"
            }));
        }
        if signal.is_empty() || divisors.iter().any(String::is_empty) {
            return Err(bad("empty signal or divisor"));
        }
        Ok(Metric {
            name: name.to_owned(),
            kind,
            signal: signal.to_owned(),
            bound,
            divisors,
            window,
        })
    }

    /// `from` or `from:to` [s] as `(from, to)`, None unless `from <= to`, both finite.
    fn window(text: &str) -> Option<(f64, f64)> {
        let time = |t: &str| t.trim().parse::<f64>().ok().filter(|t| t.is_finite());
        let (from, to) = match text.split_once(':') {
            Some((from, to)) => (time(from)?, time(to)?),
            None => (time(text)?, f64::INFINITY),
        };
        (from <= to).then_some((from, to))
    }

    /// Whether a point at `time` falls in the window (to a nanosecond: a communication point
    /// on either end, its time a rounding off, is in).
    fn covers(&self, time: f64) -> bool {
        const SLACK: f64 = 1e-9;
        time >= self.window.0 - SLACK && time <= self.window.1 + SLACK
    }

    /// The output columns the metric reads.
    fn signals(&self) -> Vec<String> {
        match self.kind {
            Kind::Excursion => ["x", "y", "z"]
                .iter()
                .map(|c| format!("{}.{c}", self.signal))
                .collect(),
            Kind::WingbeatMean => vec![self.signal.clone(), WINGBEAT_CLOCK.to_owned()],
            _ => vec![self.signal.clone()],
        }
    }

    /// The `component.variable` names the figure is divided by.
    pub fn divisors(&self) -> &[String] {
        &self.divisors
    }

    /// Refuses a metric whose signals are not among `columns` (the system's outputs): an
    /// [`Error::UnknownName`] with the nearest names.
    pub fn check(&self, columns: &[String]) -> Result<(), Error> {
        for s in self.signals() {
            if !columns.contains(&s) {
                return Err(Error::UnknownName(format!(
                    "metric {}: the system has no output {s}{}",
                    self.name,
                    crate::names::did_you_mean(&s, columns.iter().map(String::as_str))
                )));
            }
        }
        Ok(())
    }
}

/// The running state of one metric.
#[derive(Clone, Debug, Default)]
struct State {
    columns: Vec<usize>,
    scale: f64,
    first: Vec<f64>,
    last: f64,
    extreme: f64,
    /// ∫x dt (or ∫x² dt for rms) so far.
    integral: f64,
    /// (∫x dt up to it, its time) at the first stroke reversal and at the last so far.
    first_reversal: Option<(f64, f64)>,
    last_reversal: Option<(f64, f64)>,
    /// Settling: the time the present stretch below the bound began (None while above).
    inside_since: Option<f64>,
    peak_time: f64,
    /// The times of the first and the last point folded (None before the window).
    first_time: Option<f64>,
    last_time: Option<f64>,
}

/// Folds every point of a run into its metrics.
pub struct Accumulator {
    metrics: Vec<Metric>,
    states: Vec<State>,
    clock: Option<usize>,
    previous_rate: f64,
}

impl Accumulator {
    pub fn new(metrics: Vec<Metric>) -> Accumulator {
        let states = vec![State::default(); metrics.len()];
        Accumulator {
            metrics,
            states,
            clock: None,
            previous_rate: f64::NAN,
        }
    }

    /// The figures, in the order of the metrics (NaN where the run gave none: no whole wingbeat,
    /// not settled, no point in the window).
    pub fn values(&self) -> Vec<f64> {
        self.metrics
            .iter()
            .zip(&self.states)
            .map(|(m, s)| {
                let duration = match (s.first_time, s.last_time) {
                    (Some(t0), Some(t1)) => t1 - t0,
                    _ => return f64::NAN,
                };
                let value = match m.kind {
                    Kind::Final => s.last,
                    Kind::Min | Kind::Max | Kind::AbsMax | Kind::Excursion => s.extreme,
                    Kind::Mean if duration > 0.0 => s.integral / duration,
                    Kind::Rms if duration > 0.0 => (s.integral / duration).sqrt(),
                    Kind::Mean => s.last,
                    Kind::Rms => s.last.abs(),
                    Kind::WingbeatMean => match (s.first_reversal, s.last_reversal) {
                        (Some((a, t0)), Some((b, t1))) => (b - a) / (t1 - t0),
                        _ => f64::NAN,
                    },
                    Kind::Settle => s.inside_since.unwrap_or(f64::NAN),
                    Kind::Recovery => s
                        .inside_since
                        .map_or(f64::NAN, |t| (t - s.peak_time).max(0.0)),
                };
                value * s.scale
            })
            .collect()
    }
}

impl Observer for Accumulator {
    fn initial(&mut self, read: &mut dyn FnMut(&str) -> Result<f64, Error>) -> Result<(), Error> {
        for (m, s) in self.metrics.iter().zip(self.states.iter_mut()) {
            s.scale = 1.0;
            for d in &m.divisors {
                let value = read(d).map_err(|e| e.context(format!("metric {}", m.name)))?;
                if value == 0.0 || !value.is_finite() {
                    return Err(Error::Parameter(format!(
                        "metric {}: {d} is {value}",
                        m.name
                    )));
                }
                s.scale /= value;
            }
        }
        Ok(())
    }

    fn start(&mut self, columns: &[String]) -> Result<(), Error> {
        let index = |name: &str| columns.iter().position(|c| c == name);
        for (m, s) in self.metrics.iter().zip(self.states.iter_mut()) {
            m.check(columns)?;
            s.columns = m.signals().iter().filter_map(|c| index(c)).collect();
            if s.scale == 0.0 {
                s.scale = 1.0; // no `initial` call (no divisors were read)
            }
        }
        self.clock = index(WINGBEAT_CLOCK);
        Ok(())
    }

    fn reads(&self) -> Option<Vec<usize>> {
        let signals = self.states.iter().flat_map(|s| s.columns.iter().copied());
        Some(signals.chain(self.clock).collect())
    }

    fn observe(&mut self, time: f64, values: &[f64]) -> Result<(), Error> {
        // a stroke reversal (the rate falling through zero) since the last sample: the fraction
        // of the step at which it falls
        let reversal = self.clock.and_then(|c| {
            let (before, rate) = (self.previous_rate, values[c]);
            self.previous_rate = rate;
            (before > 0.0 && rate <= 0.0).then(|| before / (before - rate))
        });
        for (m, s) in self.metrics.iter().zip(self.states.iter_mut()) {
            if !m.covers(time) {
                continue;
            }
            let first = s.last_time.is_none();
            if first {
                s.first_time = Some(time);
            }
            let x = values[s.columns[0]];
            let (previous, dt) = match s.last_time {
                Some(t) => (s.last, time - t),
                None => (x, 0.0),
            };
            match m.kind {
                Kind::Final => {}
                Kind::Min => s.extreme = if first { x } else { s.extreme.min(x) },
                Kind::Max => s.extreme = if first { x } else { s.extreme.max(x) },
                Kind::AbsMax | Kind::Settle | Kind::Recovery => {
                    if first || x.abs() > s.extreme {
                        s.extreme = x.abs();
                        s.peak_time = time;
                    }
                    if x.abs() >= m.bound {
                        s.inside_since = None;
                    } else if first || s.inside_since.is_none() {
                        s.inside_since = Some(time);
                    }
                }
                Kind::Mean => s.integral += 0.5 * (previous + x) * dt,
                Kind::Rms => s.integral += 0.5 * (previous * previous + x * x) * dt,
                Kind::WingbeatMean => {
                    if let Some(w) = reversal.filter(|_| !first) {
                        let at = previous + w * (x - previous);
                        let mark = (
                            s.integral + 0.5 * (previous + at) * w * dt,
                            time - (1.0 - w) * dt,
                        );
                        if s.first_reversal.is_none() {
                            s.first_reversal = Some(mark);
                        } else {
                            s.last_reversal = Some(mark);
                        }
                    }
                    s.integral += 0.5 * (previous + x) * dt;
                }
                Kind::Excursion => {
                    let point: Vec<f64> = s.columns.iter().map(|&c| values[c]).collect();
                    if first {
                        s.first = point.clone();
                        s.extreme = 0.0;
                    }
                    let distance = point
                        .iter()
                        .zip(&s.first)
                        .map(|(a, b)| (a - b) * (a - b))
                        .sum::<f64>()
                        .sqrt();
                    s.extreme = s.extreme.max(distance);
                }
            }
            s.last = x;
            s.last_time = Some(time);
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Feeds x(t) (and a wingbeat clock cos(2 pi f t)'s derivative) sampled every h up to T.
    fn run(metric: &str, x: impl Fn(f64) -> f64, frequency: f64, h: f64, stop: f64) -> f64 {
        let mut a = Accumulator::new(vec![Metric::parse(metric).unwrap()]);
        let columns = ["s.x".to_owned(), WINGBEAT_CLOCK.to_owned()];
        a.initial(&mut |_| Ok(2.0)).unwrap();
        a.start(&columns).unwrap();
        let steps = (stop / h).round() as usize;
        for k in 0..=steps {
            let t = k as f64 * h;
            let rate = -(2.0 * std::f64::consts::PI * frequency * t).sin();
            a.observe(t, &[x(t), rate]).unwrap();
        }
        a.values()[0]
    }

    #[test]
    fn the_figures_match_their_closed_forms() {
        let ramp = |t: f64| 3.0 * t - 1.0;
        let close = |a: f64, b: f64, tol: f64| assert!((a - b).abs() < tol, "{a} vs {b}");
        close(run("final:s.x", ramp, 1.0, 1e-3, 2.0), 5.0, 1e-12);
        close(run("min:s.x", ramp, 1.0, 1e-3, 2.0), -1.0, 1e-12);
        close(run("max:s.x", ramp, 1.0, 1e-3, 2.0), 5.0, 1e-12);
        close(run("absmax:s.x", |t| -ramp(t), 1.0, 1e-3, 2.0), 5.0, 1e-12);
        // the trapezoidal rule is exact on a ramp: mean of 3t - 1 over [0, 2] is 2
        close(run("mean:s.x", ramp, 1.0, 1e-3, 2.0), 2.0, 1e-12);
        // rms of sin over whole periods is 1/sqrt 2
        let sine = |t: f64| (2.0 * std::f64::consts::PI * 5.0 * t).sin();
        close(run("rms:s.x", sine, 1.0, 1e-4, 2.0), 0.5f64.sqrt(), 1e-6);
        // divisors are read from the system (2 here)
        close(
            run("final:s.x/p.a/p.b", ramp, 1.0, 1e-3, 2.0),
            5.0 / 4.0,
            1e-12,
        );
    }

    #[test]
    fn a_window_folds_only_its_points() {
        let ramp = |t: f64| 3.0 * t - 1.0;
        let close = |a: f64, b: f64, tol: f64| assert!((a - b).abs() < tol, "{a} vs {b}");
        // a launch spike before 0.2 s is left out; the ends are in (0.2 and 1.0 are points)
        let spiked = |t: f64| if t < 0.2 - 1e-12 { 10.0 } else { -t };
        close(run("absmax:s.x@0.2", spiked, 1.0, 1e-3, 2.0), 2.0, 1e-12);
        close(run("absmax:s.x", spiked, 1.0, 1e-3, 2.0), 10.0, 1e-12);
        close(run("max:s.x@0.2:1", spiked, 1.0, 1e-3, 2.0), -0.2, 1e-12);
        close(run("min:s.x@0.2:1", spiked, 1.0, 1e-3, 2.0), -1.0, 1e-12);
        // the mean of 3t - 1 over [1, 2] is 3.5, its final value in [0, 0.5] is 0.5
        close(run("mean:s.x@1:2", ramp, 1.0, 1e-3, 2.0), 3.5, 1e-12);
        close(run("final:s.x@0:0.5", ramp, 1.0, 1e-3, 2.0), 0.5, 1e-12);
        // settling counted within the window: e^-t from 3 s is below 0.1 throughout
        let decay = |t: f64| (-t).exp();
        close(run("settle:s.x<0.1@3", decay, 1.0, 1e-4, 5.0), 3.0, 1e-9);
        // whole wingbeats within the window: mean 1 of 1 + sin over [0.05, 0.1]
        let f = 150.0;
        let signal = |t: f64| 1.0 + (2.0 * std::f64::consts::PI * f * t + 1.0).sin();
        let whole = run("wingbeat_mean:s.x@0.05:0.1", signal, f, 1e-5, 0.2);
        assert!((whole - 1.0).abs() < 1e-3, "{whole}");
        // a window past the run has no point
        assert!(run("max:s.x@5", ramp, 1.0, 1e-3, 2.0).is_nan());
        let m = Metric::parse("altitude=absmax:body.position.z@0.2").unwrap();
        assert_eq!(
            (m.name.as_str(), m.signal.as_str()),
            ("altitude", "body.position.z")
        );
        assert_eq!(m.window, (0.2, f64::INFINITY));
        let m = Metric::parse("wingbeat_mean:aero.force.z/body.mass@0.5:1.5").unwrap();
        assert_eq!(
            (m.divisors(), m.window),
            (&["body.mass".to_owned()][..], (0.5, 1.5))
        );
    }

    #[test]
    fn the_wingbeat_mean_ignores_the_partial_wingbeats() {
        // 150 Hz wingbeats: the mean of 1 + sin(2 pi f t + 1) over whole periods is 1; the run
        // ends 0.3 of a wingbeat after its 15th, which biases the plain mean
        let f = 150.0;
        let signal = |t: f64| 1.0 + (2.0 * std::f64::consts::PI * f * t + 1.0).sin();
        let h = 1e-5;
        let whole = run("wingbeat_mean:s.x", signal, f, h, 0.1 + 0.3 / f);
        assert!((whole - 1.0).abs() < 1e-3, "{whole}");
        let plain = run("mean:s.x", signal, f, h, 0.1 + 0.3 / f);
        assert!(
            (plain - 1.0).abs() > 1e-3,
            "the plain mean is biased: {plain}"
        );
        // no whole wingbeat: no figure
        assert!(run("wingbeat_mean:s.x", signal, f, h, 0.5 / f).is_nan());
        // 100 Hz at 0.1 ms: each reversal falls on a sample, its rate a rounding either side of
        // zero; the mean is still over whole periods, to the trapezoidal rule's error
        // (2 pi f h)^2 / 12 of the amplitude (a wingbeat's end a sample late would be 1/400)
        let (f, h) = (100.0, 1e-4);
        let signal = |t: f64| 1.0 + (2.0 * std::f64::consts::PI * f * t + 1.0).sin();
        let bound = (2.0 * std::f64::consts::PI * f * h).powi(2) / 12.0;
        for stop in [0.05, 0.0503, 0.0897] {
            let whole = run("wingbeat_mean:s.x", signal, f, h, stop);
            assert!((whole - 1.0).abs() < bound, "{stop} s: {whole}");
        }
    }

    #[test]
    fn settling_is_the_start_of_the_last_stretch_below_the_bound() {
        // a decaying offset e^-t from 1: below 0.1 from t = ln 10 on
        let decay = |t: f64| (-t).exp();
        let h = 1e-4;
        let settled = run("settle:s.x<0.1", decay, 1.0, h, 5.0);
        assert!((settled - 10f64.ln()).abs() <= h, "{settled}");
        let recovered = run("recovery:s.x<0.1", |t| t * decay(t), 1.0, h, 8.0);
        // t e^-t peaks at t = 1 and falls below 0.1 at t = 3.5772
        assert!(
            (recovered - (3.577_152 - 1.0)).abs() <= 2.0 * h,
            "{recovered}"
        );
        assert!(run("settle:s.x<0.1", |t| t, 1.0, h, 1.0).is_nan());
        assert_eq!(run("settle:s.x<10", |t| t, 1.0, h, 1.0), 0.0);
    }

    #[test]
    fn bad_metrics_are_refused_with_the_reason() {
        for (text, why) in [
            ("max", "expected kind:signal"),
            ("median:s.x", "no kind median"),
            ("settle:s.x", "need a bound"),
            ("max:s.x<1", "only settle"),
            ("settle:s.x<-1", "positive"),
            ("mean:s.x/", "empty"),
            ("max:s.x@", "window"),
            ("max:s.x@2:1", "window"),
            ("max:s.x@0.2:", "window"),
            ("max:s.x@soon", "window"),
            ("max:s.x@inf", "window"),
        ] {
            let e = Metric::parse(text).unwrap_err();
            assert_eq!(e.kind(), crate::error::Kind::Experiment, "{text}");
            assert!(e.to_string().contains(why), "{text}: {e}");
        }
        let m = Metric::parse("offset=absmax:body.position.y").unwrap();
        assert_eq!(m.name, "offset");
        let e = m.check(&["body.position.x".to_owned()]).unwrap_err();
        assert_eq!(e.kind(), crate::error::Kind::UnknownName);
        assert!(e.to_string().contains("no output body.position.y"), "{e}");
    }
}
