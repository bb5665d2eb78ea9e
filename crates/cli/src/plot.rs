//! `vifs plot`: SVG plots of a run (plotters, SVG backend: no fonts or system libraries needed):
//! forces over the wingbeats, the trajectory from above and from the side, attitude, sensor
//! outputs and wing commands, each with units on its axes. Columns are found by their names
//! (`<component>.force.z` and so on), so any system's CSV works; absent quantities are skipped.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use plotters::prelude::*;

type Columns = BTreeMap<String, Vec<f64>>;

/// The component prefix whose columns include all of `suffixes`.
fn component<'a>(csv: &'a Columns, suffixes: &[&str]) -> Option<&'a str> {
    csv.keys()
        .filter_map(|k| k.strip_suffix(suffixes[0]))
        .find(|prefix| {
            suffixes
                .iter()
                .all(|s| csv.contains_key(&format!("{prefix}{s}")))
        })
}

pub(crate) struct Series<'a> {
    pub label: String,
    pub x: &'a [f64],
    pub y: Vec<f64>,
}

pub(crate) const COLORS: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
];

/// Below this many whole wingbeats a time plot draws the samples themselves.
const MIN_WINGBEATS: usize = 8;
/// Wingbeats shown sample by sample in the zoom panel.
const ZOOM_WINGBEATS: usize = 3;

/// The times at which wingbeats begin: the stroke reversals of a wingbeat clock (a stroke rate
/// falling through zero, as the sweep's `wingbeat_mean` metric counts them), placed between
/// samples by linear interpolation.
pub fn wingbeat_edges(t: &[f64], clock: &[f64]) -> Vec<f64> {
    (1..t.len().min(clock.len()))
        .filter(|&i| clock[i - 1] > 0.0 && clock[i] <= 0.0)
        .map(|i| t[i - 1] + (t[i] - t[i - 1]) * clock[i - 1] / (clock[i - 1] - clock[i]))
        .collect()
}

/// The period of a signal's strongest oscillation: the lag of the first peak of the
/// autocorrelation of its differences after the first zero crossing (refined by a parabola through the peak), for
/// evenly sampled `t`; None if it has no such peak within half the record.
pub fn detected_period(t: &[f64], y: &[f64]) -> Option<f64> {
    let n = t.len().min(y.len());
    if n < 8 || y[..n].iter().any(|v| !v.is_finite()) {
        return None;
    }
    let h = (t[n - 1] - t[0]) / (n - 1) as f64;
    // the differences: a drift under the oscillation becomes a constant, removed with the mean
    let dy: Vec<f64> = y[..n].windows(2).map(|w| w[1] - w[0]).collect();
    let n = dy.len();
    let mean = dy.iter().sum::<f64>() / n as f64;
    let d: Vec<f64> = dy.iter().map(|v| v - mean).collect();
    let r = |lag: usize| -> f64 {
        d[..n - lag]
            .iter()
            .zip(&d[lag..])
            .map(|(a, b)| a * b)
            .sum::<f64>()
            / (n - lag) as f64
    };
    let mut crossed = false;
    let mut best: Option<(usize, f64)> = None;
    for lag in 1..n / 2 {
        let value = r(lag);
        if !crossed {
            crossed = value < 0.0;
            continue;
        }
        match best {
            Some((k, peak)) if value < peak => {
                // the vertex of the parabola through the peak and its neighbours
                let before = r(k - 1);
                let curvature = before - 2.0 * peak + value;
                let shift = if curvature < 0.0 {
                    0.5 * (before - value) / curvature
                } else {
                    0.0
                };
                return Some((k as f64 + shift) * h);
            }
            _ if value > 0.0 => best = Some((lag, value)),
            _ => {}
        }
    }
    None
}

/// Per whole wingbeat (between consecutive `edges`): its middle time, the time average of the
/// piecewise-linear signal (exact over the interpolant), and the least and greatest value.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Envelope {
    pub time: Vec<f64>,
    pub mean: Vec<f64>,
    pub min: Vec<f64>,
    pub max: Vec<f64>,
}

/// y at x, linearly between the samples (x within t).
fn at(t: &[f64], y: &[f64], x: f64) -> f64 {
    let i = t.partition_point(|&s| s <= x).clamp(1, t.len() - 1);
    let w = (x - t[i - 1]) / (t[i] - t[i - 1]);
    y[i - 1] + w * (y[i] - y[i - 1])
}

pub fn envelope(t: &[f64], y: &[f64], edges: &[f64]) -> Envelope {
    let mut e = Envelope::default();
    for w in edges.windows(2) {
        let (a, b) = (w[0], w[1]);
        let inside = t.partition_point(|&s| s <= a)..t.partition_point(|&s| s < b);
        let points: Vec<(f64, f64)> = std::iter::once((a, at(t, y, a)))
            .chain(inside.map(|i| (t[i], y[i])))
            .chain(std::iter::once((b, at(t, y, b))))
            .collect();
        let area: f64 = points
            .windows(2)
            .map(|p| 0.5 * (p[0].1 + p[1].1) * (p[1].0 - p[0].0))
            .sum();
        e.time.push(0.5 * (a + b));
        e.mean.push(area / (b - a));
        e.min
            .push(points.iter().map(|p| p.1).fold(f64::INFINITY, f64::min));
        e.max
            .push(points.iter().map(|p| p.1).fold(f64::NEG_INFINITY, f64::max));
    }
    e
}

pub(crate) fn failed<E: std::fmt::Display>(path: &Path) -> impl Fn(E) -> String + '_ {
    move |e| format!("{}: {e}", path.display())
}

/// The least and greatest finite values of all the slices.
pub(crate) fn bounds<'a>(values: impl IntoIterator<Item = &'a [f64]>) -> (f64, f64) {
    values
        .into_iter()
        .flatten()
        .copied()
        .filter(|x| x.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
            (a.min(x), b.max(x))
        })
}

/// A y range with a margin, never empty.
pub(crate) fn padded((y0, y1): (f64, f64)) -> std::ops::Range<f64> {
    let (y0, y1) = if y1 > y0 {
        (y0, y1)
    } else {
        (y0 - 1.0, y0 + 1.0)
    };
    let pad = 0.05 * (y1 - y0);
    (y0 - pad)..(y1 + pad)
}

type Area<'a> = DrawingArea<SVGBackend<'a>, plotters::coord::Shift>;

/// Axes with labels in `area`, the series drawn as lines; with `bands`, each series as its
/// wingbeat mean (a line) over its within-wingbeat range (a band) instead.
pub(crate) fn lines(
    area: &Area,
    path: &Path,
    (title, x_label, y_label): (&str, &str, &str),
    series: &[Series],
    bands: Option<&[Envelope]>,
) -> Result<(), String> {
    let error = failed(path);
    let (x0, x1) = bounds(series.iter().map(|s| s.x));
    let y = match bands {
        Some(b) => bounds(b.iter().flat_map(|e| [e.min.as_slice(), e.max.as_slice()])),
        None => bounds(series.iter().map(|s| s.y.as_slice())),
    };
    let mut c = ChartBuilder::on(area)
        .caption(title, ("sans-serif", 18))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(x0..x1.max(x0 + 1e-12), padded(y))
        .map_err(&error)?;
    c.configure_mesh()
        .x_desc(x_label)
        .y_desc(y_label)
        .draw()
        .map_err(&error)?;
    // the bands first, so that no band hides a mean line
    for (k, e) in bands.into_iter().flatten().enumerate() {
        let outline: Vec<(f64, f64)> = e
            .time
            .iter()
            .copied()
            .zip(e.max.iter().copied())
            .chain(e.time.iter().copied().zip(e.min.iter().copied()).rev())
            .collect();
        let fill = COLORS[k % COLORS.len()].mix(0.2).filled();
        c.draw_series(std::iter::once(Polygon::new(outline, fill)))
            .map_err(&error)?;
    }
    for (k, s) in series.iter().enumerate() {
        let color = COLORS[k % COLORS.len()];
        let (points, label): (Vec<(f64, f64)>, String) = match bands.and_then(|b| b.get(k)) {
            Some(e) => (
                e.time.iter().copied().zip(e.mean.iter().copied()).collect(),
                format!("{} (wingbeat mean; band: min..max)", s.label),
            ),
            None => (
                s.x.iter().copied().zip(s.y.iter().copied()).collect(),
                s.label.clone(),
            ),
        };
        c.draw_series(LineSeries::new(points, color.stroke_width(2)))
            .map_err(&error)?
            .label(label)
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 16, y)], color.stroke_width(2))
            });
    }
    c.configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()
        .map_err(&error)?;
    Ok(())
}

/// How a chart's x axis relates to the wingbeat.
enum Axis<'a> {
    /// Not time (a trajectory): the samples drawn as they are.
    Plain,
    /// Time, with the wingbeats beginning at these times (none known: detected from the first
    /// series).
    Time(Option<&'a [f64]>),
}

/// The edges from the clock, or from the period detected in `series`'s first signal.
fn edges_of(known: Option<&[f64]>, series: &[Series]) -> Vec<f64> {
    if let Some(edges) = known {
        return edges.to_vec();
    }
    let Some(s) = series.first() else {
        return Vec::new();
    };
    let Some(period) = detected_period(s.x, &s.y) else {
        return Vec::new();
    };
    let (t0, t1) = (s.x[0], s.x[s.x.len() - 1]);
    (0..)
        .map(|k| t0 + k as f64 * period)
        .take_while(|&t| t <= t1)
        .collect()
}

fn chart(
    path: &Path,
    labels: (&str, &str, &str),
    series: &[Series],
    axis: &Axis,
) -> Result<(), String> {
    let edges = match axis {
        Axis::Plain => Vec::new(),
        Axis::Time(known) => edges_of(*known, series),
    };
    let error = failed(path);
    if edges.len() <= MIN_WINGBEATS {
        let root = SVGBackend::new(path, (900, 450)).into_drawing_area();
        root.fill(&WHITE).map_err(&error)?;
        lines(&root, path, labels, series, None)?;
        return root.present().map_err(&error);
    }
    let root = SVGBackend::new(path, (900, 760)).into_drawing_area();
    root.fill(&WHITE).map_err(&error)?;
    let (whole, zoom) = root.split_vertically(430);
    let bands: Vec<Envelope> = series.iter().map(|s| envelope(s.x, &s.y, &edges)).collect();
    let title = format!("{} ({} wingbeats)", labels.0, edges.len() - 1);
    lines(
        &whole,
        path,
        (&title, labels.1, labels.2),
        series,
        Some(&bands),
    )?;
    // a few wingbeats from the middle of the run, sample by sample
    let first = (edges.len() - 1 - ZOOM_WINGBEATS) / 2;
    let (a, b) = (edges[first], edges[first + ZOOM_WINGBEATS]);
    let window: Vec<Series> = series
        .iter()
        .map(|s| {
            let range = s.x.partition_point(|&x| x < a)..s.x.partition_point(|&x| x <= b);
            Series {
                label: s.label.clone(),
                x: &s.x[range.clone()],
                y: s.y[range].to_vec(),
            }
        })
        .collect();
    let zoom_title = format!(
        "zoom: wingbeats {} to {} of {}",
        first + 1,
        first + ZOOM_WINGBEATS,
        edges.len() - 1
    );
    lines(
        &zoom,
        path,
        (&zoom_title, labels.1, labels.2),
        &window,
        None,
    )?;
    root.present().map_err(&error)
}

/// Writes the plots of `csv` into `dir`; returns the files written. Time plots of a run of more
/// than a few wingbeats show each signal's wingbeat mean and within-wingbeat range over the run,
/// and a zoom on a few wingbeats; the wingbeats are those of the wing drive's stroke rate
/// (`<wings>.left.stroke_rate`), or detected in each plot's first signal.
pub fn plot(csv: &Columns, dir: &Path) -> Result<Vec<PathBuf>, String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let time = csv.get("time").ok_or("the results have no time column")?;
    let t = time.as_slice();
    let clock = component(csv, &[".left.stroke_rate"])
        .map(|w| wingbeat_edges(t, &csv[&format!("{w}.left.stroke_rate")]));
    let timed = Axis::Time(clock.as_deref());
    let col = |name: String| csv.get(&name).cloned().unwrap_or_default();
    let scaled = |name: String, k: f64| col(name).into_iter().map(|x| x * k).collect::<Vec<f64>>();
    let deg = 180.0 / std::f64::consts::PI;
    let mut written = Vec::new();
    let mut emit = |name: &str, labels: (&str, &str, &str), series: Vec<Series>, axis: &Axis| {
        if series.is_empty() {
            return Ok::<(), String>(());
        }
        let path = dir.join(name);
        chart(&path, labels, &series, axis)?;
        written.push(path);
        Ok(())
    };
    let over_time = |prefix: &str, names: &[&str], k: f64| -> Vec<Series> {
        names
            .iter()
            .map(|s| Series {
                label: (*s).to_owned(),
                x: t,
                y: scaled(format!("{prefix}.{s}"), k),
            })
            .collect()
    };

    if let Some(a) = component(csv, &[".force.z", ".force.x", ".left.lift"]) {
        let labels = ("Aerodynamic forces", "time [s]", "force [mN] (body frame)");
        let names = ["force.z", "force.x", "left.lift", "left.drag"];
        emit("forces.svg", labels, over_time(a, &names, 1e3), &timed)?;
    }
    if let Some(b) = component(
        csv,
        &[".position.x", ".position.y", ".position.z", ".quaternion.w"],
    ) {
        let x = scaled(format!("{b}.position.x"), 1e3);
        let against_x = |label: &str, axis: &str| Series {
            label: label.to_owned(),
            x: &x,
            y: scaled(format!("{b}.position.{axis}"), 1e3),
        };
        let top = (
            "Trajectory from above",
            "x [mm] (world)",
            "y [mm] (world, left)",
        );
        emit(
            "trajectory_top.svg",
            top,
            vec![against_x("y against x (from above)", "y")],
            &Axis::Plain,
        )?;
        let side = (
            "Trajectory from the side",
            "x [mm] (world)",
            "z [mm] (world, up)",
        );
        emit(
            "trajectory_side.svg",
            side,
            vec![against_x("z against x (from the side)", "z")],
            &Axis::Plain,
        )?;
        let labels = (
            "Attitude (ZYX; + pitch is nose down, + roll right wing down)",
            "time [s]",
            "angle [deg]",
        );
        emit(
            "attitude.svg",
            labels,
            over_time(b, &["roll", "pitch", "yaw"], deg),
            &timed,
        )?;
    }
    if let Some(s) = component(csv, &[".gyro.x", ".gyro.y", ".gyro.z"]) {
        let labels = (
            "Haltere (rate gyro) readings",
            "time [s]",
            "angular rate [rad/s] (body frame)",
        );
        emit(
            "gyro.svg",
            labels,
            over_time(s, &["gyro.x", "gyro.y", "gyro.z"], 1.0),
            &timed,
        )?;
        let labels = ("Ocelli", "time [s]", "angle [deg]");
        emit(
            "ocelli.svg",
            labels,
            over_time(s, &["ocelli.roll", "ocelli.pitch"], deg),
            &timed,
        )?;
    }
    if let Some(e) = component(csv, &[".left_eye.response", ".right_eye.response"]) {
        let labels = (
            "Summed EMD responses of the eyes",
            "time [s]",
            "response [mean luminance^2]",
        );
        let names = ["left_eye.response", "right_eye.response"];
        emit("eyes.svg", labels, over_time(e, &names, 1.0), &timed)?;
    }
    if let Some(c) = component(
        csv,
        &[
            ".cmd.left.stroke_amplitude",
            ".cmd.right.stroke_amplitude",
            ".cmd.left.stroke_offset",
        ],
    ) {
        let names = [
            "cmd.left.stroke_amplitude",
            "cmd.right.stroke_amplitude",
            "cmd.left.stroke_offset",
        ];
        emit(
            "commands.svg",
            ("Wing commands", "time [s]", "angle [deg]"),
            over_time(c, &names, deg),
            &timed,
        )?;
        let labels = ("Split cycle command", "time [s]", "split cycle [1]");
        emit(
            "split_cycle.svg",
            labels,
            over_time(c, &["cmd.left.split_cycle"], 1.0),
            &timed,
        )?;
    }
    if written.is_empty() {
        return Err("the results hold none of the quantities vifs plot draws".into());
    }
    Ok(written)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    /// offset + amplitude sin(2 pi f t), and its wingbeat clock cos(2 pi f t) (falling through
    /// zero a quarter period in), sampled every h for `wingbeats` periods.
    fn sine(
        f: f64,
        h: f64,
        wingbeats: f64,
        offset: f64,
        amplitude: f64,
    ) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
        let n = (wingbeats / f / h).round() as usize;
        let t: Vec<f64> = (0..=n).map(|i| i as f64 * h).collect();
        let y = t
            .iter()
            .map(|t| offset + amplitude * (2.0 * PI * f * t).sin())
            .collect();
        let clock = t.iter().map(|t| (2.0 * PI * f * t).cos()).collect();
        (t, y, clock)
    }

    #[test]
    fn the_wingbeat_mean_of_a_sine_is_its_offset_and_the_band_its_amplitude() {
        // 150 Hz at 0.1 ms: 66.7 samples per wingbeat, the edges between samples
        let (f, h, offset, amplitude) = (150.0, 1e-4, 2.0, 3.0);
        let (t, y, clock) = sine(f, h, 20.3, offset, amplitude);
        let edges = wingbeat_edges(&t, &clock);
        assert_eq!(edges.len(), 21);
        for (k, e) in edges.iter().enumerate() {
            // the reversals of cos: t = (k + 1/4) / f, found to the interpolation's error
            assert!((e - (k as f64 + 0.25) / f).abs() < 1e-3 * h, "{e}");
        }
        let env = envelope(&t, &y, &edges);
        assert_eq!(env.mean.len(), 20);
        for k in 0..20 {
            // the trapezoid rule of the interpolant over a period: error below A (2 pi f h)^2 / 12
            let bound = amplitude * (2.0 * PI * f * h).powi(2) / 12.0;
            assert!((env.mean[k] - offset).abs() < bound, "mean {}", env.mean[k]);
            // a sample falls within (pi f h) of phase of each crest: 1 - cos of that, relative
            let crest = amplitude * (1.0 - (PI * f * h).cos());
            assert!(
                (env.max[k] - (offset + amplitude)).abs() <= crest + 1e-12,
                "max {}",
                env.max[k]
            );
            assert!(
                (env.min[k] - (offset - amplitude)).abs() <= crest + 1e-12,
                "min {}",
                env.min[k]
            );
            assert!((env.time[k] - (k as f64 + 0.75) / f).abs() < 1e-3 * h);
        }
    }

    #[test]
    fn without_a_clock_the_wingbeat_is_detected() {
        let (f, h) = (150.0, 1e-4);
        let (t, y, _) = sine(f, h, 30.0, -0.5, 1.0);
        // a drift under the wingbeat, as the forces of a gust have
        let drifting: Vec<f64> = y.iter().zip(&t).map(|(y, t)| y + 20.0 * t).collect();
        let period = detected_period(&t, &drifting).expect("a period");
        assert!((period * f - 1.0).abs() < 2e-3, "{period}");
        // no oscillation, no period
        assert_eq!(
            detected_period(&t, &t.iter().map(|t| t * t).collect::<Vec<_>>()),
            None
        );
        let series = [Series {
            label: "y".into(),
            x: &t,
            y: y.clone(),
        }];
        let edges = edges_of(None, &series);
        let env = envelope(&t, &y, &edges);
        assert!((29..=30).contains(&env.mean.len()), "{}", env.mean.len());
        assert!(
            env.mean.iter().all(|m| (m + 0.5).abs() < 5e-3),
            "{:?}",
            env.mean
        );
        assert!(
            env.max
                .iter()
                .zip(&env.min)
                .all(|(a, b)| (a - b - 2.0).abs() < 1e-2)
        );
    }
}
