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

struct Series<'a> {
    label: String,
    x: &'a [f64],
    y: Vec<f64>,
}

const COLORS: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
];

fn chart(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
) -> Result<(), String> {
    let finite = |v: &[f64]| {
        v.iter()
            .copied()
            .filter(|x| x.is_finite())
            .fold((f64::MAX, f64::MIN), |(a, b), x| (a.min(x), b.max(x)))
    };
    let (x0, x1) = series
        .iter()
        .map(|s| finite(s.x))
        .fold((f64::MAX, f64::MIN), |(a, b), (c, d)| (a.min(c), b.max(d)));
    let (mut y0, mut y1) = series
        .iter()
        .map(|s| finite(&s.y))
        .fold((f64::MAX, f64::MIN), |(a, b), (c, d)| (a.min(c), b.max(d)));
    if y1.is_nan() || y0.is_nan() || y1 <= y0 {
        (y0, y1) = (y0 - 1.0, y0 + 1.0);
    }
    let pad = 0.05 * (y1 - y0);
    let root = SVGBackend::new(path, (900, 450)).into_drawing_area();
    let error = |e: &dyn std::fmt::Display| format!("{}: {e}", path.display());
    root.fill(&WHITE).map_err(|e| error(&e))?;
    let mut c = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 20))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(x0..x1.max(x0 + 1e-12), (y0 - pad)..(y1 + pad))
        .map_err(|e| error(&e))?;
    c.configure_mesh()
        .x_desc(x_label)
        .y_desc(y_label)
        .draw()
        .map_err(|e| error(&e))?;
    for (k, s) in series.iter().enumerate() {
        let color = COLORS[k % COLORS.len()];
        c.draw_series(LineSeries::new(
            s.x.iter().zip(&s.y).map(|(&x, &y)| (x, y)),
            color.stroke_width(2),
        ))
        .map_err(|e| error(&e))?
        .label(s.label.clone())
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], color.stroke_width(2)));
    }
    c.configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()
        .map_err(|e| error(&e))?;
    root.present().map_err(|e| error(&e))
}

/// Writes the plots of `csv` into `dir`; returns the files written.
pub fn plot(csv: &Columns, dir: &Path) -> Result<Vec<PathBuf>, String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let time = csv.get("time").ok_or("the results have no time column")?;
    let t = time.as_slice();
    let col = |name: String| csv.get(&name).cloned().unwrap_or_default();
    let scaled = |name: String, k: f64| col(name).into_iter().map(|x| x * k).collect::<Vec<f64>>();
    let mut written = Vec::new();
    let mut emit = |name: &str,
                    title: &str,
                    x_label: &str,
                    y_label: &str,
                    series: Vec<Series>|
     -> Result<(), String> {
        if series.is_empty() {
            return Ok(());
        }
        let path = dir.join(name);
        chart(&path, title, x_label, y_label, &series)?;
        written.push(path);
        Ok(())
    };

    if let Some(a) = component(csv, &[".force.z", ".force.x", ".left.lift"]) {
        let f = |s: &str| Series {
            label: s.to_owned(),
            x: t,
            y: scaled(format!("{a}.{s}"), 1e3),
        };
        emit(
            "forces.svg",
            "Aerodynamic forces",
            "time [s]",
            "force [mN] (body frame)",
            vec![f("force.z"), f("force.x"), f("left.lift"), f("left.drag")],
        )?;
    }
    if let Some(b) = component(
        csv,
        &[".position.x", ".position.y", ".position.z", ".quaternion.w"],
    ) {
        let x = col(format!("{b}.position.x"))
            .into_iter()
            .map(|v| v * 1e3)
            .collect::<Vec<_>>();
        let top = Series {
            label: "y against x (from above)".into(),
            x: &x,
            y: scaled(format!("{b}.position.y"), 1e3),
        };
        emit(
            "trajectory_top.svg",
            "Trajectory from above",
            "x [mm] (world)",
            "y [mm] (world, left)",
            vec![top],
        )?;
        let side = Series {
            label: "z against x (from the side)".into(),
            x: &x,
            y: scaled(format!("{b}.position.z"), 1e3),
        };
        emit(
            "trajectory_side.svg",
            "Trajectory from the side",
            "x [mm] (world)",
            "z [mm] (world, up)",
            vec![side],
        )?;
        let angle = |s: &str| Series {
            label: s.to_owned(),
            x: t,
            y: scaled(format!("{b}.{s}"), 180.0 / std::f64::consts::PI),
        };
        emit(
            "attitude.svg",
            "Attitude (ZYX; + pitch is nose down, + roll right wing down)",
            "time [s]",
            "angle [deg]",
            vec![angle("roll"), angle("pitch"), angle("yaw")],
        )?;
    }
    if let Some(s) = component(csv, &[".gyro.x", ".gyro.y", ".gyro.z"]) {
        let g = |a: &str| Series {
            label: format!("gyro.{a}"),
            x: t,
            y: col(format!("{s}.gyro.{a}")),
        };
        emit(
            "gyro.svg",
            "Haltere (rate gyro) readings",
            "time [s]",
            "angular rate [rad/s] (body frame)",
            vec![g("x"), g("y"), g("z")],
        )?;
        let o = |a: &str| Series {
            label: format!("ocelli.{a}"),
            x: t,
            y: scaled(format!("{s}.ocelli.{a}"), 180.0 / std::f64::consts::PI),
        };
        emit(
            "ocelli.svg",
            "Ocelli",
            "time [s]",
            "angle [deg]",
            vec![o("roll"), o("pitch")],
        )?;
    }
    if let Some(e) = component(csv, &[".left_eye.response", ".right_eye.response"]) {
        let r = |side: &str| Series {
            label: format!("{side}_eye.response"),
            x: t,
            y: col(format!("{e}.{side}_eye.response")),
        };
        emit(
            "eyes.svg",
            "Summed EMD responses of the eyes",
            "time [s]",
            "response [mean luminance^2]",
            vec![r("left"), r("right")],
        )?;
    }
    if let Some(c) = component(
        csv,
        &[
            ".cmd.left.stroke_amplitude",
            ".cmd.right.stroke_amplitude",
            ".cmd.left.stroke_offset",
        ],
    ) {
        let deg = |s: &str| Series {
            label: s.to_owned(),
            x: t,
            y: scaled(format!("{c}.{s}"), 180.0 / std::f64::consts::PI),
        };
        emit(
            "commands.svg",
            "Wing commands",
            "time [s]",
            "angle [deg]",
            vec![
                deg("cmd.left.stroke_amplitude"),
                deg("cmd.right.stroke_amplitude"),
                deg("cmd.left.stroke_offset"),
            ],
        )?;
        let s = Series {
            label: "cmd.left.split_cycle".into(),
            x: t,
            y: col(format!("{c}.cmd.left.split_cycle")),
        };
        emit(
            "split_cycle.svg",
            "Split cycle command",
            "time [s]",
            "split cycle [1]",
            vec![s],
        )?;
    }
    if written.is_empty() {
        return Err("the results hold none of the quantities vifs plot draws".into());
    }
    Ok(written)
}
