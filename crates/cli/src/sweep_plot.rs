//! `vifs plot` of a `vifs sweep` table: for two varied parameters on a grid, a heat map of each
//! metric over them (each cell labelled with its value where the labels fit, a failed run's cell
//! grey, the ticks on the levels); for two sampled, each run a point over them coloured by the
//! metric; for one, each metric against it as a line; and unless on a grid or one parameter,
//! each metric against each varied parameter as points. Every axis and colour bar carries its unit: a parameter's from
//! its unit's description, a metric's from its signal's over its divisors'.

use std::path::{Path, PathBuf};

use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use vifs_master::column_units::{ColumnUnits, is_parameter};
use vifs_master::format::significant;
use vifs_master::table::{Column, Table};

use crate::plot::{COLORS, Curve, bounds, failed, padded, panel, tick_labels};

/// "name [unit]", or the name alone when its unit is unknown.
fn with_unit(name: &str, unit: Option<String>) -> String {
    match unit {
        Some(unit) => format!("{name} [{unit}]"),
        None => name.to_owned(),
    }
}

/// A sweep's table: `run`, the parameters, the metrics, `status`, `crash_time`,
/// `crash_surface`, `error`, `wall_time`.
pub fn is_sweep_table(table: &Table) -> bool {
    let has = |name: &str| table.names.iter().any(|n| n == name);
    table.names.first().is_some_and(|n| n == "run") && has("status") && has("wall_time")
}

/// The distinct values, ascending.
fn levels(values: &[f64]) -> Vec<f64> {
    let mut v: Vec<f64> = values.iter().copied().filter(|x| x.is_finite()).collect();
    v.sort_by(f64::total_cmp);
    v.dedup();
    v
}

/// A file name for a metric: its name with anything but letters, digits, `_`, `-` as `_`.
fn file_name(metric: &str, suffix: &str) -> String {
    let stem: String = metric
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' {
                c
            } else {
                '_'
            }
        })
        .collect();
    format!("{stem}{suffix}.svg")
}

struct Named {
    name: String,
    /// The name with its unit, for the axes.
    label: String,
    values: Vec<f64>,
}

/// Writes the plots of a sweep table into `dir`; returns the files written. The units come from
/// `package` (the sweep's) or the project's units. A table whose components were varied among
/// FMUs (text columns after `run`: the FMUs' labels) is plotted per combination of FMUs, each in
/// its own folder `dir/<label>[-<label>...]`.
pub fn plot_table(
    table: &Table,
    package: Option<&Path>,
    dir: &Path,
) -> Result<Vec<PathBuf>, String> {
    let labels: Vec<usize> = (1..table.names.len())
        .take_while(|&i| matches!(table.columns[i], Column::Text(_)))
        .collect();
    if labels.is_empty() {
        return plot_numbers(table, package, dir);
    }
    let label_of = |row: usize| -> String {
        let texts = labels.iter().map(|&i| match &table.columns[i] {
            Column::Text(t) => t[row].clone(),
            _ => unreachable!("a label column"),
        });
        texts.collect::<Vec<_>>().join("-")
    };
    let rows = table.columns.first().map_or(0, Column::len);
    let mut combinations: Vec<String> = (0..rows).map(label_of).collect();
    combinations.dedup();
    let mut written = Vec::new();
    for combination in combinations {
        let keep: Vec<usize> = (0..rows).filter(|&r| label_of(r) == combination).collect();
        let columns = (0..table.names.len()).filter(|i| !labels.contains(i));
        let part = Table {
            names: columns.clone().map(|i| table.names[i].clone()).collect(),
            columns: columns.map(|i| table.columns[i].select(&keep)).collect(),
        };
        written.extend(plot_numbers(&part, package, &dir.join(&combination))?);
    }
    Ok(written)
}

/// [`plot_table`] of a table whose columns before `status` are all numbers.
fn plot_numbers(table: &Table, package: Option<&Path>, dir: &Path) -> Result<Vec<PathBuf>, String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let units = ColumnUnits::of_package(package)?;
    let end = table
        .names
        .iter()
        .position(|n| n == "status")
        .unwrap_or(table.names.len());
    let split = (1..end)
        .find(|&i| !is_parameter(&table.names[i]))
        .unwrap_or(end);
    let column = |i: usize| -> Result<Named, String> {
        let name = &table.names[i];
        let values = table.columns[i]
            .numbers()
            .ok_or_else(|| format!("the column {name} holds no numbers"))?;
        let unit = if i < split {
            units.variable(name)
        } else {
            units.column(name)
        };
        Ok(Named {
            name: name.clone(),
            label: with_unit(name, unit),
            values,
        })
    };
    let varied: Vec<Named> = (1..split)
        .map(column)
        .collect::<Result<Vec<_>, _>>()?
        .into_iter()
        .filter(|p| levels(&p.values).len() > 1)
        .collect();
    let metrics: Vec<Named> = (split..end).map(column).collect::<Result<_, _>>()?;
    if metrics.is_empty() || varied.is_empty() {
        return Err("the sweep table has no metric, or no parameter that takes two values".into());
    }
    let mut written = Vec::new();
    for m in &metrics {
        match varied.as_slice() {
            [x, y] if on_grid(x, y) => {
                let path = dir.join(file_name(&m.name, ""));
                heat_map(&path, x, y, m)?;
                written.push(path);
            }
            [x] => {
                let path = dir.join(file_name(&m.name, ""));
                line(&path, x, m)?;
                written.push(path);
            }
            others => {
                if let [x, y] = others {
                    let path = dir.join(file_name(&m.name, ""));
                    points(&path, x, y, m)?;
                    written.push(path);
                }
                for x in &varied {
                    let path = dir.join(file_name(&m.name, &format!("_vs_{}", x.name)));
                    scatter(&path, x, m)?;
                    written.push(path);
                }
            }
        }
    }
    Ok(written)
}

/// Every cell of the grid of x's and y's levels has one row (a sample of ranges is no grid).
fn on_grid(x: &Named, y: &Named) -> bool {
    let mut cells: Vec<(u64, u64)> = x
        .values
        .iter()
        .zip(&y.values)
        .map(|(a, b)| (a.to_bits(), b.to_bits()))
        .collect();
    cells.sort();
    cells.dedup();
    cells.len() == x.values.len()
        && cells.len() == levels(&x.values).len() * levels(&y.values).len()
}

/// The edges of the cells around ascending levels: halfway between neighbours, the outer ones
/// as far out as the inner.
fn cell_edges(levels: &[f64]) -> Vec<f64> {
    let n = levels.len();
    let mut edges = vec![1.5 * levels[0] - 0.5 * levels[1]];
    edges.extend(levels.windows(2).map(|w| 0.5 * (w[0] + w[1])));
    edges.push(1.5 * levels[n - 1] - 0.5 * levels[n - 2]);
    edges
}

/// A tick label's width in pixels at 12 px (sans-serif digits are about 7 px wide).
fn text_width(text: &str) -> u32 {
    7 * text.chars().count() as u32 + 4
}

/// Every k-th of the levels, k the least for which their labels fit `pixels` without touching:
/// side by side along x, one above the other (12 px tall) along y.
fn ticks(levels: &[f64], pixels: u32, along_x: bool) -> Vec<f64> {
    let widest = if along_x {
        levels
            .iter()
            .map(|v| text_width(&significant(*v, 6)))
            .max()
            .unwrap_or(1)
            + 8
    } else {
        20
    };
    let fit = (pixels / widest).max(1) as usize;
    let every = levels.len().div_ceil(fit).max(1);
    levels.iter().step_by(every).copied().collect()
}

/// A linear axis whose ticks are the given values (a sweep's levels), not round numbers.
struct Ticked {
    range: std::ops::Range<f64>,
    ticks: Vec<f64>,
}

impl Ranged for Ticked {
    type FormatOption = DefaultFormatting;
    type ValueType = f64;

    fn map(&self, value: &f64, (from, to): (i32, i32)) -> i32 {
        let share = (value - self.range.start) / (self.range.end - self.range.start);
        from + (share * (to - from) as f64).round() as i32
    }

    fn key_points<Hint: KeyPointHint>(&self, _: Hint) -> Vec<f64> {
        self.ticks.clone()
    }

    fn range(&self) -> std::ops::Range<f64> {
        self.range.clone()
    }
}

/// The heat map's width in its figure of 900 px; the colour bar takes the rest.
const MAP_WIDTH: u32 = 740;

fn heat_map(path: &Path, x: &Named, y: &Named, m: &Named) -> Result<(), String> {
    let error = failed(path);
    let (xs, ys) = (levels(&x.values), levels(&y.values));
    let (ex, ey) = (cell_edges(&xs), cell_edges(&ys));
    let (low, high) = bounds([m.values.as_slice()]);
    let root = SVGBackend::new(path, (900, 600)).into_drawing_area();
    root.fill(&WHITE).map_err(&error)?;
    let (map, bar) = root.split_horizontally(MAP_WIDTH);
    // the plot's pixels: the map's less its margins and label areas
    let (margin, x_area, y_area) = (12, 44, 80);
    let (width, height) = (770 - 2 * margin - y_area, 600 - 2 * margin - x_area - 30);
    let mut c = ChartBuilder::on(&map)
        .caption(
            format!("{} over {} and {}", m.name, x.name, y.name),
            ("sans-serif", 18),
        )
        .margin(margin)
        .x_label_area_size(x_area)
        .y_label_area_size(y_area)
        .build_cartesian_2d(
            Ticked {
                range: ex[0]..ex[xs.len()],
                ticks: ticks(&xs, width, true),
            },
            Ticked {
                range: ey[0]..ey[ys.len()],
                ticks: ticks(&ys, height, false),
            },
        )
        .map_err(&error)?;
    let format = |v: &f64| significant(*v, 6);
    c.configure_mesh()
        .disable_mesh()
        .x_desc(&x.label)
        .y_desc(&y.label)
        .x_label_formatter(&format)
        .y_label_formatter(&format)
        .draw()
        .map_err(&error)?;
    let span = if high > low { high - low } else { 1.0 };
    let grid = Grid {
        x,
        y,
        m,
        levels: (&xs, &ys),
        edges: (&ex, &ey),
        low,
        span,
    };
    c.draw_series((0..m.values.len()).map(|k| grid.rectangle(k)))
        .map_err(&error)?;
    // each cell's value where every cell has room for its label
    let (cell_width, cell_height) = (width / xs.len() as u32, height / ys.len() as u32);
    let widest = (0..m.values.len())
        .map(|k| text_width(&grid.text(k)))
        .max()
        .unwrap_or(0);
    if widest <= cell_width && cell_height >= 16 {
        c.draw_series((0..m.values.len()).map(|k| grid.label(k)))
            .map_err(&error)?;
    }
    colour_bar(&bar, path, &m.label, low, low + span)?;
    root.present().map_err(&error)
}

/// The cells of a heat map: one per run, at its levels of `x` and `y`, coloured by `m` over
/// `low..low + span`.
struct Grid<'a> {
    x: &'a Named,
    y: &'a Named,
    m: &'a Named,
    /// The levels of x and y, and the edges of their cells.
    levels: (&'a [f64], &'a [f64]),
    edges: (&'a [f64], &'a [f64]),
    low: f64,
    span: f64,
}

impl Grid<'_> {
    /// Run k's corners.
    fn cell(&self, k: usize) -> ((f64, f64), (f64, f64)) {
        let ((xs, ys), (ex, ey)) = (self.levels, self.edges);
        let (i, j) = (
            xs.partition_point(|&v| v < self.x.values[k]),
            ys.partition_point(|&v| v < self.y.values[k]),
        );
        ((ex[i], ey[j]), (ex[i + 1], ey[j + 1]))
    }

    fn rectangle(&self, k: usize) -> Rectangle<(f64, f64)> {
        let value = self.m.values[k];
        let fill = if value.is_finite() {
            ViridisRGB.get_color_normalized(value, self.low, self.low + self.span)
        } else {
            RGBColor(200, 200, 200)
        };
        let (a, b) = self.cell(k);
        Rectangle::new([a, b], fill.filled())
    }

    fn text(&self, k: usize) -> String {
        let value = self.m.values[k];
        if value.is_finite() {
            significant(value, 3)
        } else {
            "failed".into()
        }
    }

    /// Run k's value in the middle of its cell, white on the dark colours.
    fn label(&self, k: usize) -> Text<'static, (f64, f64), String> {
        let ((x0, y0), (x1, y1)) = self.cell(k);
        let value = self.m.values[k];
        let dark = value.is_finite() && (value - self.low) / self.span < 0.6;
        let style = TextStyle::from(("sans-serif", 12).into_font())
            .color(if dark { &WHITE } else { &BLACK })
            .pos(Pos::new(HPos::Center, VPos::Center));
        Text::new(self.text(k), (0.5 * (x0 + x1), 0.5 * (y0 + y1)), style)
    }
}

/// A vertical scale of the colours from `low` to `high`, described by `label`.
fn colour_bar(
    area: &DrawingArea<SVGBackend, plotters::coord::Shift>,
    path: &Path,
    label: &str,
    low: f64,
    high: f64,
) -> Result<(), String> {
    let error = failed(path);
    let mut c = ChartBuilder::on(area)
        .margin_top(42)
        .margin_bottom(56)
        .margin_right(8)
        .y_label_area_size(90)
        .build_cartesian_2d(0.0..1.0, low..high)
        .map_err(&error)?;
    c.configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .y_desc(label)
        .axis_desc_style(("sans-serif", 13))
        .y_labels(8)
        .y_label_formatter(&tick_labels(&(low..high)))
        .y_label_style(("sans-serif", 12))
        .draw()
        .map_err(&error)?;
    let n = 64;
    c.draw_series((0..n).map(|i| {
        let (a, b) = (
            low + (high - low) * i as f64 / n as f64,
            low + (high - low) * (i + 1) as f64 / n as f64,
        );
        Rectangle::new(
            [(0.0, a), (1.0, b)],
            ViridisRGB
                .get_color_normalized(0.5 * (a + b), low, high)
                .filled(),
        )
    }))
    .map_err(&error)?;
    Ok(())
}

/// Axes over the points' extent, each point a dot of its colour.
fn points_chart(
    area: &DrawingArea<SVGBackend, plotters::coord::Shift>,
    path: &Path,
    caption: &str,
    (x_label, y_label): (&str, &str),
    dots: &[((f64, f64), RGBColor)],
    radius: u32,
) -> Result<(), String> {
    let error = failed(path);
    let (xs, ys): (Vec<f64>, Vec<f64>) = dots.iter().map(|d| d.0).unzip();
    let (x_range, y_range) = (
        padded(bounds([xs.as_slice()])),
        padded(bounds([ys.as_slice()])),
    );
    let mut c = ChartBuilder::on(area)
        .caption(caption, ("sans-serif", 18))
        .margin(12)
        .x_label_area_size(44)
        .y_label_area_size(80)
        .build_cartesian_2d(x_range.clone(), y_range.clone())
        .map_err(&error)?;
    c.configure_mesh()
        .x_desc(x_label)
        .y_desc(y_label)
        .x_labels(8)
        .y_labels(8)
        .x_label_formatter(&tick_labels(&x_range))
        .y_label_formatter(&tick_labels(&y_range))
        .draw()
        .map_err(&error)?;
    c.draw_series(
        dots.iter()
            .map(|&(p, color)| Circle::new(p, radius, color.filled())),
    )
    .map_err(&error)?;
    Ok(())
}

/// Two parameters sampled: each run a point at its (x, y), coloured by the metric on the scale
/// of the colour bar (a failed run's point grey).
fn points(path: &Path, x: &Named, y: &Named, m: &Named) -> Result<(), String> {
    let error = failed(path);
    let (low, high) = bounds([m.values.as_slice()]);
    let high = if high > low { high } else { low + 1.0 };
    let root = SVGBackend::new(path, (900, 600)).into_drawing_area();
    root.fill(&WHITE).map_err(&error)?;
    let (map, bar) = root.split_horizontally(MAP_WIDTH);
    let caption = format!("{} over {} and {} (every run)", m.name, x.name, y.name);
    let dots: Vec<((f64, f64), RGBColor)> = (0..m.values.len())
        .map(|k| {
            let v = m.values[k];
            let fill = if v.is_finite() {
                ViridisRGB.get_color_normalized(v, low, high)
            } else {
                RGBColor(200, 200, 200)
            };
            ((x.values[k], y.values[k]), fill)
        })
        .collect();
    points_chart(&map, path, &caption, (&x.label, &y.label), &dots, 5)?;
    colour_bar(&bar, path, &m.label, low, high)?;
    root.present().map_err(&error)
}

/// The finite (x, metric) pairs, by ascending x.
fn pairs(x: &Named, m: &Named) -> Vec<(f64, f64)> {
    let mut p: Vec<(f64, f64)> = x
        .values
        .iter()
        .copied()
        .zip(m.values.iter().copied())
        .filter(|(a, b)| a.is_finite() && b.is_finite())
        .collect();
    p.sort_by(|a, b| a.0.total_cmp(&b.0));
    p
}

fn line(path: &Path, x: &Named, m: &Named) -> Result<(), String> {
    let root = SVGBackend::new(path, (900, 450)).into_drawing_area();
    let error = failed(path);
    root.fill(&WHITE).map_err(&error)?;
    let curve = Curve {
        color: COLORS[0],
        label: m.name.clone(),
        points: pairs(x, m),
        band: None,
    };
    let title = format!("{} against {}", m.name, x.name);
    panel(
        &root,
        path,
        Some(&title),
        (&x.label, &m.label),
        &[curve],
        None,
    )?;
    root.present().map_err(&error)
}

fn scatter(path: &Path, x: &Named, m: &Named) -> Result<(), String> {
    let points = pairs(x, m);
    let error = failed(path);
    let root = SVGBackend::new(path, (900, 450)).into_drawing_area();
    root.fill(&WHITE).map_err(&error)?;
    let caption = format!("{} against {} (every run)", m.name, x.name);
    let dots: Vec<((f64, f64), RGBColor)> = points.into_iter().map(|p| (p, COLORS[0])).collect();
    points_chart(&root, path, &caption, (&x.label, &m.label), &dots, 3)?;
    root.present().map_err(&error)
}
