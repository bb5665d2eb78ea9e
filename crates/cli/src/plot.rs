//! `vifs plot`: SVG plots of a run (plotters, SVG backend: no fonts or system libraries needed):
//! forces over the wingbeats, the wind, the trajectory from above and from the side (to scale,
//! with the tunnel's walls and floor and the stretch flown in the gust), attitude, sensor outputs
//! and wing commands, each with units on its axes and its legend beside the data. Columns are
//! found by their names (`<component>.force.z` and so on), so any system's CSV works; absent
//! quantities are skipped.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use vifs_master::format::significant;
use vifs_physics::environment::Environment;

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
    extent(values.into_iter().flatten().copied())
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

/// The width of every figure, and of the column beside each panel that holds its legend, so
/// that no legend covers the data.
const WIDTH: u32 = 900;
const LEGEND_WIDTH: u32 = 230;
/// The chart's margin and the room for the axes' tick labels and descriptions.
const MARGIN: u32 = 10;
const X_LABELS: u32 = 38;
const Y_LABELS: u32 = 72;

const GREY: RGBColor = RGBColor(90, 90, 90);

/// A time interval in which the wind blows a gust, as the recorded wind shows it.
#[derive(Clone, Debug, PartialEq)]
pub struct Gust {
    pub start: f64,
    pub end: f64,
    /// The change of the wind at the gust's strongest, world frame [m/s].
    pub peak: [f64; 3],
}

impl Gust {
    /// The gust in the recorded wind (world frame): the samples at which the wind differs from
    /// its first sample, from the last sample before to the first sample after them.
    pub fn of(t: &[f64], wind: [&[f64]; 3]) -> Option<Gust> {
        let change = |i: usize| wind.map(|w| w[i] - w[0]);
        let size = |d: [f64; 3]| d.iter().map(|x| x * x).sum::<f64>().sqrt();
        let n = t.len().min(wind.iter().map(|w| w.len()).min().unwrap_or(0));
        let strongest = (0..n).max_by(|&a, &b| size(change(a)).total_cmp(&size(change(b))))?;
        let peak = size(change(strongest));
        // one-minus-cosine returns to the steady wind up to a rounding of the peak
        let blowing = |i: &usize| size(change(*i)) > 1e-9 * peak;
        if !(peak > 0.0 && peak.is_finite()) {
            return None;
        }
        let first = (0..n).find(blowing)?;
        let last = (0..n).rev().find(blowing)?;
        Some(Gust {
            start: t[first - 1],
            end: t[(last + 1).min(n - 1)],
            peak: change(strongest),
        })
    }

    /// "gust 0.3 s to 0.5 s" and "peak 1 m/s along +y" (or its world components).
    fn keys(&self) -> [String; 2] {
        let size = self.peak.iter().map(|x| x * x).sum::<f64>().sqrt();
        let axis = (0..3)
            .max_by(|&a, &b| self.peak[a].abs().total_cmp(&self.peak[b].abs()))
            .unwrap_or(0);
        let along = if (size - self.peak[axis].abs()) < 1e-3 * size {
            let sign = if self.peak[axis] > 0.0 { '+' } else { '-' };
            format!("along {sign}{}", ["x", "y", "z"][axis])
        } else {
            let [x, y, z] = self.peak.map(|v| significant(v / size, 2));
            format!("along ({x}, {y}, {z})")
        };
        [
            format!(
                "gust {} s to {} s",
                significant(self.start, 3),
                significant(self.end, 3)
            ),
            format!("peak {} m/s {along}", significant(size, 3)),
        ]
    }
}

/// The surroundings the run's package gives its eyes (the optic-flow unit's tunnel, the same
/// geometry the body touches), world frame; none for a system without eyes.
pub fn surroundings(system: &vifs_master::system::System) -> Result<Environment, String> {
    let Some(eyes) = system.unit("OpticFlow") else {
        return Ok(Environment::default());
    };
    let enabled = |flag: &str, height: &str| {
        (eyes.number(flag).ok() == Some(1.0))
            .then(|| eyes.number(height).ok())
            .flatten()
    };
    Environment::new(
        eyes.number("tunnel.width").ok(),
        enabled("floor.enabled", "floor.height"),
        enabled("ceiling.enabled", "ceiling.height"),
    )
}

/// An entry of a legend.
enum Key {
    Line(RGBColor, String),
    Band(RGBColor, String),
    Gust(String),
    Marker(RGBColor, String),
    Text(String),
}

/// The legend in its column beside the panel, one entry a line.
fn legend(area: &Area, path: &Path, keys: &[Key]) -> Result<(), String> {
    let error = failed(path);
    let font = ("sans-serif", 12).into_font();
    for (i, key) in keys.iter().enumerate() {
        let y = MARGIN as i32 + 14 + 18 * i as i32;
        let line = |c: &RGBColor| PathElement::new(vec![(6, y), (28, y)], c.stroke_width(2));
        let swatch =
            |c: RGBColor, alpha| Rectangle::new([(6, y - 6), (28, y + 6)], c.mix(alpha).filled());
        let text = match key {
            Key::Line(c, text) => {
                area.draw(&line(c)).map_err(&error)?;
                text
            }
            Key::Band(c, text) => {
                area.draw(&swatch(*c, 0.25)).map_err(&error)?;
                area.draw(&line(c)).map_err(&error)?;
                text
            }
            Key::Gust(text) => {
                area.draw(&swatch(GREY, 0.18)).map_err(&error)?;
                text
            }
            Key::Marker(c, text) => {
                area.draw(&Circle::new((17, y), 4, c.filled()))
                    .map_err(&error)?;
                text
            }
            Key::Text(text) => text,
        };
        area.draw(&Text::new(text.clone(), (34, y - 6), font.clone()))
            .map_err(&error)?;
    }
    Ok(())
}

/// A curve of a panel: its colour, its legend's text, its points and, for a run of many
/// wingbeats, its band of the within-wingbeat range.
pub(crate) struct Curve<'a> {
    pub color: RGBColor,
    pub label: String,
    pub points: Vec<(f64, f64)>,
    pub band: Option<&'a Envelope>,
}

/// The labels of the ticks of an axis over `range`: as many significant digits as tell ticks a
/// tenth of the span apart (plotters' own writes at most 5 decimals, so 6.4e-5 and 6.6e-5 kg
/// both read 0.00007), and 0 for a key point within a billionth of the span of it (plotters'
/// key points are sums that miss 0).
pub(crate) fn tick_labels(range: &std::ops::Range<f64>) -> impl Fn(&f64) -> String + use<> {
    let span = (range.end - range.start).abs();
    let largest = range.start.abs().max(range.end.abs());
    // and at least the integer digits, so that 150 is not written 1.5e2
    let digits = if span > 0.0 && largest > 0.0 {
        let apart = (largest / (0.1 * span)).log10().ceil().max(0.0) as usize + 1;
        let whole = largest.log10().floor().max(0.0) as usize + 1;
        apart.max(whole).clamp(2, 15)
    } else {
        3
    };
    move |value| {
        if value.abs() <= 1e-9 * span {
            "0".into()
        } else {
            significant(*value, digits)
        }
    }
}

/// The least and greatest finite values.
fn extent(values: impl IntoIterator<Item = f64>) -> (f64, f64) {
    values
        .into_iter()
        .filter(|x| x.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
            (a.min(x), b.max(x))
        })
}

/// One chart in `area`: the curves over their bands, the gust's interval shaded behind them,
/// axes with their descriptions, and (for more than one curve, a band or a gust) a legend in a
/// column of its own at the right.
pub(crate) fn panel(
    area: &Area,
    path: &Path,
    caption: Option<&str>,
    (x_label, y_label): (&str, &str),
    curves: &[Curve],
    gust: Option<&Gust>,
) -> Result<(), String> {
    let error = failed(path);
    let (x0, x1) = extent(curves.iter().flat_map(|c| c.points.iter().map(|p| p.0)));
    let y = extent(curves.iter().flat_map(|c| {
        let band = c.band.into_iter().flat_map(|e| e.min.iter().chain(&e.max));
        c.points.iter().map(|p| p.1).chain(band.copied())
    }));
    let gust = gust.filter(|g| g.start < x1 && g.end > x0);
    let banded = curves.iter().any(|c| c.band.is_some());
    let (plot, key) = if curves.len() > 1 || banded || gust.is_some() {
        let (left, right) = area.split_horizontally(area.dim_in_pixel().0 - LEGEND_WIDTH);
        (left, Some(right))
    } else {
        (area.clone(), None)
    };
    let mut builder = ChartBuilder::on(&plot);
    if let Some(caption) = caption {
        builder.caption(caption, ("sans-serif", 15));
    }
    let y = padded(y);
    let mut c = builder
        .margin(MARGIN)
        .x_label_area_size(X_LABELS)
        .y_label_area_size(Y_LABELS)
        .build_cartesian_2d(x0..x1.max(x0 + 1e-12), y.clone())
        .map_err(&error)?;
    c.configure_mesh()
        .x_desc(x_label)
        .y_desc(y_label)
        .x_label_formatter(&tick_labels(&(x0..x1.max(x0 + 1e-12))))
        .y_label_formatter(&tick_labels(&y))
        .draw()
        .map_err(&error)?;
    if let Some(g) = gust {
        let corners = [(g.start.max(x0), y.start), (g.end.min(x1), y.end)];
        c.draw_series(std::iter::once(Rectangle::new(
            corners,
            GREY.mix(0.18).filled(),
        )))
        .map_err(&error)?;
    }
    draw_curves(&mut c, curves).map_err(&error)?;
    let keys = keys(curves, gust);
    match key {
        Some(area) => legend(&area, path, &keys),
        None => Ok(()),
    }
}

/// The curves on the chart: the bands first, so that no band hides a mean line.
fn draw_curves<DB: DrawingBackend>(
    c: &mut ChartContext<DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
    curves: &[Curve],
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    for e in curves.iter().filter_map(|c| c.band.map(|e| (c.color, e))) {
        let (color, e) = e;
        let outline: Vec<(f64, f64)> = e
            .time
            .iter()
            .copied()
            .zip(e.max.iter().copied())
            .chain(e.time.iter().copied().zip(e.min.iter().copied()).rev())
            .collect();
        c.draw_series(std::iter::once(Polygon::new(
            outline,
            color.mix(0.25).filled(),
        )))?;
    }
    for curve in curves {
        c.draw_series(LineSeries::new(
            curve.points.iter().copied(),
            curve.color.stroke_width(2),
        ))?;
    }
    Ok(())
}

/// The legend of a panel's curves, what its bands mean, and the gust.
fn keys(curves: &[Curve], gust: Option<&Gust>) -> Vec<Key> {
    let mut keys: Vec<Key> = curves
        .iter()
        .map(|curve| match curve.band {
            Some(_) => Key::Band(curve.color, curve.label.clone()),
            None => Key::Line(curve.color, curve.label.clone()),
        })
        .collect();
    if curves.iter().any(|c| c.band.is_some()) {
        keys.push(Key::Text("line: wingbeat mean".into()));
        keys.push(Key::Text("band: min..max in each wingbeat".into()));
    }
    if let Some(g) = gust {
        let [when, peak] = g.keys();
        keys.push(Key::Gust(when));
        keys.push(Key::Text(peak));
    }
    keys
}

/// Signals drawn against one y axis (one unit, one scale).
struct Group<'a> {
    y_label: &'a str,
    series: Vec<Series<'a>>,
}

/// Two bands would blend into one wash where they overlap: the share of the panel that both
/// cover, over the run.
fn overlap(a: &Envelope, b: &Envelope) -> f64 {
    let (low, high) = extent(
        a.min
            .iter()
            .chain(&b.min)
            .chain(&a.max)
            .chain(&b.max)
            .copied(),
    );
    let shared: f64 = (0..a.min.len().min(b.min.len()))
        .map(|k| (a.max[k].min(b.max[k]) - a.min[k].max(b.min[k])).max(0.0))
        .sum();
    if high > low {
        shared / (a.min.len() as f64 * (high - low))
    } else {
        1.0
    }
}

/// Bands that share more than this much of their panel go to panels of their own.
const MOST_OVERLAP: f64 = 0.02;

/// The group's series (their indices) split into panels in which no two bands overlap.
fn without_overlap(bands: &[&Envelope]) -> Vec<Vec<usize>> {
    let mut panels: Vec<Vec<usize>> = Vec::new();
    for (k, band) in bands.iter().enumerate() {
        match panels
            .iter_mut()
            .find(|p| p.iter().all(|&j| overlap(bands[j], band) <= MOST_OVERLAP))
        {
            Some(p) => p.push(k),
            None => panels.push(vec![k]),
        }
    }
    panels
}

/// The edges from the clock, or from the period detected in `series`'s first signal.
fn edges_of(known: Option<&[f64]>, series: Option<&Series>) -> Vec<f64> {
    if let Some(edges) = known {
        return edges.to_vec();
    }
    let Some(s) = series else {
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

/// A figure of panels stacked under one title, each `heights[k]` pixels tall.
fn stacked(
    path: &Path,
    title: &str,
    heights: &[u32],
    draw: impl FnOnce(Vec<Area>) -> Result<(), String>,
) -> Result<(), String> {
    let error = failed(path);
    const TITLE: u32 = 36;
    let root =
        SVGBackend::new(path, (WIDTH, TITLE + heights.iter().sum::<u32>())).into_drawing_area();
    root.fill(&WHITE).map_err(&error)?;
    let (top, body) = root.split_vertically(TITLE);
    let centred =
        TextStyle::from(("sans-serif", 18).into_font()).pos(Pos::new(HPos::Center, VPos::Center));
    top.draw(&Text::new(
        title,
        (WIDTH as i32 / 2, TITLE as i32 / 2),
        centred,
    ))
    .map_err(&error)?;
    let breaks: Vec<i32> = heights[..heights.len() - 1]
        .iter()
        .scan(0, |y, h| {
            *y += *h as i32;
            Some(*y)
        })
        .collect();
    draw(body.split_by_breakpoints(Vec::<i32>::new(), breaks))?;
    root.present().map_err(&error)
}

/// Signals over time, each group against its own axis. A run of more than a few wingbeats
/// shows each signal as its wingbeat mean over its within-wingbeat range, a signal in a panel of
/// its own where bands would overlap, and then each group sample by sample over a few
/// wingbeats from the middle of the run; the gust's interval is shaded.
fn over_time(
    path: &Path,
    title: &str,
    groups: &[Group],
    known_edges: Option<&[f64]>,
    gust: Option<&Gust>,
) -> Result<(), String> {
    let edges = edges_of(known_edges, groups.iter().find_map(|g| g.series.first()));
    let mut colors = (0..).map(|k| COLORS[k % COLORS.len()]);
    let colored: Vec<Vec<(RGBColor, &Series)>> = groups
        .iter()
        .map(|g| {
            g.series
                .iter()
                .map(|s| (colors.next().unwrap_or(BLACK), s))
                .collect()
        })
        .collect();
    if edges.len() <= MIN_WINGBEATS {
        return sample_by_sample(path, title, groups, &colored, gust);
    }
    let bands: Vec<Vec<Envelope>> = groups
        .iter()
        .map(|g| {
            g.series
                .iter()
                .map(|s| envelope(s.x, &s.y, &edges))
                .collect()
        })
        .collect();
    let whole = over_the_run(groups, &colored, &bands);
    let wingbeats = edges.len() - 1;
    let first = (wingbeats - ZOOM_WINGBEATS) / 2;
    let (a, b) = (edges[first], edges[first + ZOOM_WINGBEATS]);
    let zoom_caption = format!(
        "zoom: wingbeats {} to {} of {wingbeats}",
        first + 1,
        first + ZOOM_WINGBEATS
    );
    let window = |(color, s): &(RGBColor, &Series)| {
        let range = s.x.partition_point(|&x| x < a)..s.x.partition_point(|&x| x <= b);
        Curve {
            color: *color,
            label: s.label.clone(),
            points: s.x[range.clone()]
                .iter()
                .copied()
                .zip(s.y[range].iter().copied())
                .collect(),
            band: None,
        }
    };
    let mut heights = vec![200; whole.len()];
    heights.extend(vec![240; groups.len()]);
    let title = format!("{title} ({wingbeats} wingbeats)");
    stacked(path, &title, &heights, |areas| {
        let (upper, lower) = areas.split_at(whole.len());
        for (area, (y_label, curves)) in upper.iter().zip(&whole) {
            panel(area, path, None, ("time [s]", y_label), curves, gust)?;
        }
        for ((area, g), curves) in lower.iter().zip(groups).zip(&colored) {
            let curves: Vec<Curve> = curves.iter().map(window).collect();
            let caption = Some(zoom_caption.as_str());
            panel(area, path, caption, ("time [s]", g.y_label), &curves, gust)?;
        }
        Ok(())
    })
}

/// A short run: each group sample by sample in a panel of its own.
fn sample_by_sample(
    path: &Path,
    title: &str,
    groups: &[Group],
    colored: &[Vec<(RGBColor, &Series)>],
    gust: Option<&Gust>,
) -> Result<(), String> {
    let line = |(color, s): &(RGBColor, &Series)| Curve {
        color: *color,
        label: s.label.clone(),
        points: s.x.iter().copied().zip(s.y.iter().copied()).collect(),
        band: None,
    };
    let height = if groups.len() == 1 { 420 } else { 260 };
    stacked(path, title, &vec![height; groups.len()], |areas| {
        for ((area, g), curves) in areas.iter().zip(groups).zip(colored) {
            let curves: Vec<Curve> = curves.iter().map(line).collect();
            panel(area, path, None, ("time [s]", g.y_label), &curves, gust)?;
        }
        Ok(())
    })
}

/// The panels over the whole run, (y label, curves): each group's wingbeat means over their
/// bands, split where bands would overlap.
fn over_the_run<'a>(
    groups: &[Group<'a>],
    colored: &[Vec<(RGBColor, &Series)>],
    bands: &'a [Vec<Envelope>],
) -> Vec<(&'a str, Vec<Curve<'a>>)> {
    let mut whole = Vec::new();
    for ((g, curves), bands) in groups.iter().zip(colored).zip(bands) {
        for members in without_overlap(&bands.iter().collect::<Vec<_>>()) {
            let panel = members
                .iter()
                .map(|&k| Curve {
                    color: curves[k].0,
                    label: curves[k].1.label.clone(),
                    points: bands[k]
                        .time
                        .iter()
                        .copied()
                        .zip(bands[k].mean.iter().copied())
                        .collect(),
                    band: Some(&bands[k]),
                })
                .collect();
            whole.push((g.y_label, panel));
        }
    }
    whole
}

/// The ranges `x` and `y` widened about their middles until a unit of each is as many pixels
/// long on a plot of `pixels` (width, height): equal aspect.
pub fn equal_aspect(
    x: std::ops::Range<f64>,
    y: std::ops::Range<f64>,
    (width, height): (u32, u32),
) -> (std::ops::Range<f64>, std::ops::Range<f64>) {
    let per_pixel = ((x.end - x.start) / width as f64).max((y.end - y.start) / height as f64);
    let widened = |r: std::ops::Range<f64>, pixels: u32| {
        let (middle, half) = (0.5 * (r.start + r.end), 0.5 * per_pixel * pixels as f64);
        (middle - half)..(middle + half)
    };
    (widened(x, width), widened(y, height))
}

/// Below this many pixels of the flight's extent across a view drawn to scale, the view is
/// drawn a second time stretched across.
const FLAT: f64 = 40.0;

/// The height of a view's caption.
const CAPTION: u32 = 26;

/// A view of the trajectory (mm): to scale, with the surroundings' `levels` across it (walls, a
/// floor), the part flown in the gust in its own colour; and, where the flight is flat at that
/// scale, again with the second axis stretched (its stretch in the caption).
fn trajectory(
    path: &Path,
    title: &str,
    labels: (&str, &str),
    (t, x, y): (&[f64], &[f64], &[f64]),
    levels: &[(f64, String)],
    gust: Option<&Gust>,
) -> Result<(), String> {
    let flown = padded(extent(x.iter().copied()));
    let across = padded(extent(y.iter().copied().chain(levels.iter().map(|l| l.0))));
    // the plot's pixels: the figure's width less the legend's column, margins and tick labels
    let width = WIDTH - LEGEND_WIDTH - 2 * MARGIN - Y_LABELS;
    let span = |r: &std::ops::Range<f64>| r.end - r.start;
    let height = (width as f64 * span(&across) / span(&flown)).clamp(140.0, 480.0) as u32;
    let frame = CAPTION + 2 * MARGIN + X_LABELS;
    let (x_range, y_range) = equal_aspect(flown.clone(), across, (width, height));
    let data = extent(y.iter().copied());
    let stretched = 240;
    let stretch = padded(data);
    let factor = stretched as f64 / span(&stretch) / (width as f64 / span(&flown));
    // a flight that keeps still (a tethered insect) is no flatter stretched
    let flat = (data.1 - data.0) / span(&y_range) * (height as f64) < FLAT
        && data.1 > data.0
        && factor > 1.5;
    let mut heights = vec![height + frame];
    if flat {
        heights.push(stretched + frame);
    }
    let curves = || {
        let mut curves = vec![(COLORS[0], "flight path".to_owned(), 0..t.len())];
        if let Some(g) = gust {
            let during = t.partition_point(|&s| s < g.start)..t.partition_point(|&s| s <= g.end);
            curves.push((
                COLORS[1],
                g.keys()[0].replace("gust", "in the gust,"),
                during,
            ));
        }
        curves
    };
    stacked(path, title, &heights, |areas| {
        let scale = width as f64 / span(&x_range);
        let caption = format!(
            "to scale: 1 mm is {} px on both axes",
            significant(scale, 3)
        );
        let view_of = |ranges| View {
            labels,
            ranges,
            x,
            y,
            curves: curves(),
            levels,
        };
        view(&areas[0], path, &caption, &view_of((x_range, y_range)))?;
        if flat {
            let name = labels.1.split(' ').next().unwrap_or("");
            let caption = format!("{name} stretched {}-fold", significant(factor, 2));
            view(
                &areas[1],
                path,
                &caption,
                &view_of((flown.clone(), stretch)),
            )?;
        }
        Ok(())
    })
}

/// One view of a trajectory: its axes and their ranges, the path's points, its curves (colour,
/// label, the samples they draw) and the surroundings' levels.
struct View<'a> {
    labels: (&'a str, &'a str),
    ranges: (std::ops::Range<f64>, std::ops::Range<f64>),
    x: &'a [f64],
    y: &'a [f64],
    curves: Vec<(RGBColor, String, std::ops::Range<usize>)>,
    levels: &'a [(f64, String)],
}

/// Draws a view under its caption: the surroundings within its range as grey lines, the path,
/// its start marked, the legend beside it.
fn view(area: &Area, path: &Path, caption: &str, v: &View) -> Result<(), String> {
    let error = failed(path);
    let (plot, key) = area.split_horizontally(area.dim_in_pixel().0 - LEGEND_WIDTH);
    let (top, body) = plot.split_vertically(CAPTION);
    let centred =
        TextStyle::from(("sans-serif", 14).into_font()).pos(Pos::new(HPos::Center, VPos::Center));
    let middle = (top.dim_in_pixel().0 as i32 + Y_LABELS as i32) / 2;
    top.draw(&Text::new(
        caption,
        (middle, CAPTION as i32 / 2 + 4),
        centred,
    ))
    .map_err(&error)?;
    let (x_range, y_range) = v.ranges.clone();
    let mut c = ChartBuilder::on(&body)
        .margin(MARGIN)
        .x_label_area_size(X_LABELS)
        .y_label_area_size(Y_LABELS)
        .build_cartesian_2d(x_range.clone(), y_range.clone())
        .map_err(&error)?;
    c.configure_mesh()
        .x_desc(v.labels.0)
        .y_desc(v.labels.1)
        .x_label_formatter(&tick_labels(&x_range))
        .y_label_formatter(&tick_labels(&y_range))
        .draw()
        .map_err(&error)?;
    let mut keys = Vec::new();
    for (level, label) in v.levels.iter().filter(|l| y_range.contains(&l.0)) {
        let line = vec![(x_range.start, *level), (x_range.end, *level)];
        c.draw_series(std::iter::once(PathElement::new(
            line,
            GREY.stroke_width(4),
        )))
        .map_err(&error)?;
        keys.push(Key::Line(GREY, label.clone()));
    }
    for (k, (color, label, samples)) in v.curves.iter().enumerate() {
        let points = v.x[samples.clone()]
            .iter()
            .copied()
            .zip(v.y[samples.clone()].iter().copied());
        c.draw_series(LineSeries::new(
            points,
            color.stroke_width(if k == 0 { 2 } else { 3 }),
        ))
        .map_err(&error)?;
        keys.push(Key::Line(*color, label.clone()));
    }
    if let (Some(&x), Some(&y)) = (v.x.first(), v.y.first()) {
        c.draw_series(std::iter::once(Circle::new((x, y), 4, BLACK.filled())))
            .map_err(&error)?;
        keys.push(Key::Marker(BLACK, "start".into()));
    }
    legend(&key, path, &keys)
}

/// Writes the plots of `csv` into `dir`; returns the files written. Time plots of a run of more
/// than a few wingbeats show each signal's wingbeat mean and within-wingbeat range over the run,
/// and a zoom on a few wingbeats; the wingbeats are those of the wing drive's stroke rate
/// (`<wings>.left.stroke_rate`), or detected in each plot's first signal. The gust is read from
/// the recorded wind (`<wind>.wind.x` ...); the tunnel's walls, floor and ceiling are those of
/// `surroundings` (from the run's package).
pub fn plot(csv: &Columns, surroundings: &Environment, dir: &Path) -> Result<Vec<PathBuf>, String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let time = csv.get("time").ok_or("the results have no time column")?;
    let t = time.as_slice();
    let wind = component(csv, &[".wind.x", ".wind.y", ".wind.z"]);
    let run = Run {
        csv,
        t,
        clock: component(csv, &[".left.stroke_rate"])
            .map(|w| wingbeat_edges(t, &csv[&format!("{w}.left.stroke_rate")])),
        gust: wind.and_then(|w| {
            let axis = |a: &str| csv[&format!("{w}.wind.{a}")].as_slice();
            Gust::of(t, [axis("x"), axis("y"), axis("z")])
        }),
        dir,
    };
    let mut written = Vec::new();
    if let Some(a) = component(csv, &[".force.z", ".force.x", ".left.lift"]) {
        let names = ["force.z", "force.x", "left.lift", "left.drag"];
        let groups = vec![group(
            "force [mN] (body frame)",
            run.signals(a, &names, 1e3),
        )];
        written.extend(run.emit("forces.svg", "Aerodynamic forces", groups)?);
    }
    if let Some(w) = wind {
        let names = ["wind.x", "wind.y", "wind.z"];
        let groups = vec![group("wind [m/s] (world)", run.signals(w, &names, 1.0))];
        written.extend(run.emit("wind.svg", "Wind", groups)?);
    }
    let body = [".position.x", ".position.y", ".position.z", ".quaternion.w"];
    if let Some(b) = component(csv, &body) {
        written.extend(run.trajectories(b, surroundings)?);
        let groups = vec![group(
            "angle [deg]",
            run.signals(b, &["roll", "pitch", "yaw"], DEG),
        )];
        written.extend(run.emit(
            "attitude.svg",
            "Attitude (ZYX; + pitch is nose down, + roll right wing down)",
            groups,
        )?);
    }
    if let Some(s) = component(csv, &[".gyro.x", ".gyro.y", ".gyro.z"]) {
        written.extend(run.sensors(s)?);
    }
    if let Some(e) = component(csv, &[".left_eye.response", ".right_eye.response"]) {
        let names = ["left_eye.response", "right_eye.response"];
        let groups = vec![group(
            "response [mean luminance^2]",
            run.signals(e, &names, 1.0),
        )];
        written.extend(run.emit("eyes.svg", "Summed EMD responses of the eyes", groups)?);
    }
    let commands = [".cmd.left.stroke_amplitude", ".cmd.left.stroke_offset"];
    if let Some(c) = component(csv, &commands) {
        written.extend(run.commands(c)?);
    }
    if written.is_empty() {
        return Err("the results hold none of the quantities vifs plot draws".into());
    }
    Ok(written)
}

/// Degrees per radian.
const DEG: f64 = 180.0 / std::f64::consts::PI;

fn group<'a>(y_label: &'a str, series: Vec<Series<'a>>) -> Group<'a> {
    Group { y_label, series }
}

/// What the plots of one run share: its columns and time, its wingbeats and gust, and the
/// folder they go to.
struct Run<'a> {
    csv: &'a Columns,
    t: &'a [f64],
    /// The wingbeats' edges by the wing drive's clock, if the run has one.
    clock: Option<Vec<f64>>,
    gust: Option<Gust>,
    dir: &'a Path,
}

impl<'a> Run<'a> {
    /// The column `name` times `k` (empty if the results have none).
    fn scaled(&self, name: &str, k: f64) -> Vec<f64> {
        let column = self.csv.get(name).map(Vec::as_slice).unwrap_or_default();
        column.iter().map(|x| x * k).collect()
    }

    /// The series `prefix.name` that the results have, times `k`.
    fn signals(&self, prefix: &str, names: &[&str], k: f64) -> Vec<Series<'a>> {
        names
            .iter()
            .filter(|s| self.csv.contains_key(&format!("{prefix}.{s}")))
            .map(|s| Series {
                label: (*s).to_owned(),
                x: self.t,
                y: self.scaled(&format!("{prefix}.{s}"), k),
            })
            .collect()
    }

    /// The plot `name` of the groups over time (those with a signal), none if no group has one.
    fn emit(&self, name: &str, title: &str, groups: Vec<Group>) -> Result<Option<PathBuf>, String> {
        let groups: Vec<Group> = groups
            .into_iter()
            .filter(|g| !g.series.is_empty())
            .collect();
        if groups.is_empty() {
            return Ok(None);
        }
        let path = self.dir.join(name);
        over_time(
            &path,
            title,
            &groups,
            self.clock.as_deref(),
            self.gust.as_ref(),
        )?;
        Ok(Some(path))
    }

    /// The trajectory of the body `b` from above, with the tunnel's walls, and from the side,
    /// with its floor and ceiling.
    fn trajectories(&self, b: &str, s: &Environment) -> Result<Vec<PathBuf>, String> {
        let at = |axis: &str| self.scaled(&format!("{b}.position.{axis}"), 1e3);
        let (x, y, z) = (at("x"), at("y"), at("z"));
        let mm = |label: &str, value: f64| {
            (
                1e3 * value,
                format!("{label} {} mm", significant(1e3 * value, 3)),
            )
        };
        let walls: Vec<(f64, String)> = s
            .tunnel_width
            .map(|w| 0.5 * w)
            .into_iter()
            .flat_map(|h| [mm("left wall at y =", h), mm("right wall at y =", -h)])
            .collect();
        let floors: Vec<(f64, String)> = [
            s.floor.map(|f| mm("floor at z =", f)),
            s.ceiling.map(|c| mm("ceiling at z =", c)),
        ]
        .into_iter()
        .flatten()
        .collect();
        let views = [
            (
                "trajectory_top.svg",
                "Trajectory from above",
                "y [mm] (world, left)",
                &y,
                &walls,
            ),
            (
                "trajectory_side.svg",
                "Trajectory from the side",
                "z [mm] (world, up)",
                &z,
                &floors,
            ),
        ];
        let mut written = Vec::new();
        for (name, title, across, values, levels) in views {
            let path = self.dir.join(name);
            let labels = ("x [mm] (world)", across);
            trajectory(
                &path,
                title,
                labels,
                (self.t, &x, values),
                levels,
                self.gust.as_ref(),
            )?;
            written.push(path);
        }
        Ok(written)
    }

    /// The readings of the inertial sensors `s`: the halteres' rates and the ocelli's angles.
    fn sensors(&self, s: &str) -> Result<Vec<PathBuf>, String> {
        let groups = vec![group(
            "angular rate [rad/s] (body frame)",
            self.signals(s, &["gyro.x", "gyro.y", "gyro.z"], 1.0),
        )];
        let gyro = self.emit("gyro.svg", "Haltere (rate gyro) readings", groups)?;
        let groups = vec![group(
            "angle [deg]",
            self.signals(s, &["ocelli.roll", "ocelli.pitch"], DEG),
        )];
        let ocelli = self.emit("ocelli.svg", "Ocelli", groups)?;
        Ok(gyro.into_iter().chain(ocelli).collect())
    }

    /// The controller `c`'s wing commands, left and right: amplitude and offset each against
    /// its own axis, and the split cycle.
    fn commands(&self, c: &str) -> Result<Vec<PathBuf>, String> {
        let pair = |quantity: &str, k: f64| {
            let names = [
                format!("cmd.left.{quantity}"),
                format!("cmd.right.{quantity}"),
            ];
            self.signals(c, &[names[0].as_str(), names[1].as_str()], k)
        };
        let groups = vec![
            group("stroke amplitude [deg]", pair("stroke_amplitude", DEG)),
            group("stroke offset [deg]", pair("stroke_offset", DEG)),
        ];
        let commands = self.emit("commands.svg", "Wing commands", groups)?;
        let groups = vec![group("split cycle [1]", pair("split_cycle", 1.0))];
        let split = self.emit("split_cycle.svg", "Split cycle command", groups)?;
        Ok(commands.into_iter().chain(split).collect())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn tick_labels_tell_the_ticks_apart_in_plain_digits_where_they_fit() {
        let labels = |range: std::ops::Range<f64>, ticks: &[f64]| -> Vec<String> {
            let f = tick_labels(&range);
            ticks.iter().map(f).collect()
        };
        assert_eq!(labels(0.0..150.0, &[0.0, 20.0, 140.0]), ["0", "20", "140"]);
        assert_eq!(labels(-50.0..1050.0, &[200.0, 1000.0]), ["200", "1000"]);
        assert_eq!(
            labels(100.0..100.1, &[100.02, 100.04]),
            ["100.02", "100.04"]
        );
        assert_eq!(labels(6.4e-5..9.6e-5, &[6.5e-5, 7e-5]), ["6.5e-5", "7e-5"]);
        assert_eq!(labels(0.0..1.5, &[0.2, 1.4]), ["0.2", "1.4"]);
        // a key point that misses 0 by a rounding
        assert_eq!(labels(-3e-3..2e-3, &[1e-19, -1e-3]), ["0", "-0.001"]);
        assert_eq!(labels(100.5..100.5 + 1e-12, &[100.5]), ["100.5"]);
    }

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
        let edges = edges_of(None, series.first());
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

    #[test]
    fn the_gust_is_where_the_wind_leaves_its_steady_value() {
        // a one-minus-cosine gust of 1 m/s along -y from 0.3 s for 0.2 s over a steady 0.5 m/s
        // along x, sampled every 1 ms
        let t: Vec<f64> = (0..=1000).map(|i| i as f64 * 1e-3).collect();
        let gust = |t: f64| {
            if (0.3..=0.5).contains(&t) {
                0.5 * (1.0 - (2.0 * PI * (t - 0.3) / 0.2).cos())
            } else {
                0.0
            }
        };
        let x = vec![0.5; t.len()];
        let y: Vec<f64> = t.iter().map(|&t| -gust(t)).collect();
        let z = vec![0.0; t.len()];
        let g = Gust::of(&t, [&x, &y, &z]).expect("a gust");
        assert!(
            (g.start - 0.3).abs() < 1.5e-3 && (g.end - 0.5).abs() < 1.5e-3,
            "{g:?}"
        );
        assert!((g.peak[1] + 1.0).abs() < 1e-9 && g.peak[0] == 0.0, "{g:?}");
        assert_eq!(g.keys()[1], "peak 1 m/s along -y");
        // a steady wind has none
        assert_eq!(Gust::of(&t, [&x, &z, &z]), None);
    }

    #[test]
    fn bands_that_would_overlap_go_to_panels_of_their_own() {
        let band = |low: f64, high: f64| Envelope {
            time: vec![0.0, 1.0],
            mean: vec![0.5 * (low + high); 2],
            min: vec![low; 2],
            max: vec![high; 2],
        };
        let (a, b, c, d) = (
            band(0.0, 1.0),
            band(0.5, 1.5),
            band(2.0, 3.0),
            band(0.99, 1.01),
        );
        // b overlaps a (half of its panel's span); c is clear of both; d overlaps a by 1% of
        // their span, below the share that blends
        assert_eq!(
            without_overlap(&[&a, &b, &c, &d]),
            vec![vec![0, 2, 3], vec![1]]
        );
    }

    #[test]
    fn equal_aspect_widens_the_narrow_range() {
        let (x, y) = equal_aspect(0.0..100.0, -1.0..1.0, (500, 200));
        assert_eq!(x, 0.0..100.0);
        assert!((y.end - y.start - 40.0).abs() < 1e-12 && y.start + y.end == 0.0);
        let (x, y) = equal_aspect(0.0..10.0, 0.0..100.0, (500, 200));
        assert_eq!(y, 0.0..100.0);
        assert!(((x.end - x.start) / 500.0 - 100.0 / 200.0).abs() < 1e-12);
    }
}
