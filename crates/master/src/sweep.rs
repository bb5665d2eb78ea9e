//! Designs of experiments over an SSP package: many runs, each with some `component.variable`
//! parameters or facts (`insect.mass`, every unit that states it: [`crate::facts`]) changed,
//! each folded into a row of metrics while it steps ([`crate::metrics`]).
//!
//! A factor is `component.variable=` or `fact=` followed by
//! - `start:stop:n`: a grid of n values from start to stop, both included;
//! - `v1,v2,...`: those values (one value fixes the variable);
//! - `low:high`: a range, sampled `samples` times (Latin hypercube or Monte Carlo, from `seed`);
//!   an Integer variable (a noise or gust seed) takes whole values from low to high.
//!
//! A factor `component=a.fmu,b.fmu` flies the component as each FMU in turn (a label before a
//! path, `ours=a.fmu`, names it in the table's column `component`; else the file's stem), each
//! FMU checked against the component's connections once, before any run. These factors vary
//! slowest, crossed with the others: one row per combination.
//!
//! Grids and lists are crossed (the first factor varies slowest); the samples of the ranges are
//! drawn once and crossed with the grid, so every grid point sees the same samples. The package's
//! parameter set and the `--set` assignments lie underneath.
//!
//! [`Sweep::run_point`] runs one design point and returns its row; the parallel sweep
//! ([`run`]), the Python module's Dask workers and the tests all call it.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};
use std::time::Instant;

use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use vifs_modeldescription::{Causality, ModelDescription, VarType};

use crate::cache::Cache;
use crate::column_units::ColumnUnits;
use crate::error::{Error, Kind};
use crate::facts::Mapping;
use crate::files::Claim;
use crate::metrics::{Accumulator, Metric, preset};
use crate::names::{no_component_nor_fact, no_variable};
use crate::record::{Recorder, Selection};
use crate::replace::Replacement;
use crate::run::{Cancel, Ended, Experiment, Observer, Options, Running, Unpacked, fly, prepare};
use crate::ssp::Value;
use crate::system::{Choice, System};
use crate::table::{Column, Table};
use vifs_physics::environment::Surface;

#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Sampling {
    /// Latin hypercube: each range cut into `samples` equal strata, one sample in each.
    #[default]
    Lhs,
    /// Independent uniform samples.
    Mc,
}

/// A sweep as given on the command line (or by the Python module, as JSON).
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Spec {
    pub package: PathBuf,
    #[serde(default)]
    pub vary: Vec<String>,
    /// Metric texts or scenario names; none: the package's scenario's ready-made metrics.
    #[serde(default)]
    pub metrics: Vec<String>,
    #[serde(default)]
    pub samples: Option<usize>,
    #[serde(default)]
    pub seed: u64,
    #[serde(default)]
    pub sampling: Sampling,
    #[serde(default)]
    pub stop_time: Option<f64>,
    #[serde(default)]
    pub step: Option<f64>,
    #[serde(default)]
    pub parameter_set: Option<String>,
    /// `component.variable=value`, under every design point.
    #[serde(default)]
    pub assignments: Vec<String>,
    #[serde(default)]
    pub hold_inputs: bool,
    #[serde(default)]
    pub max_steps: Option<u64>,
    /// The most runs a design may have (default [`DEFAULT_MAX_RUNS`]).
    #[serde(default)]
    pub max_runs: Option<u64>,
    /// `component=path.fmu`: components replaced under every design point ([`crate::replace`]).
    #[serde(default)]
    pub replace: Vec<String>,
}

impl Spec {
    /// The components replaced, parsed.
    pub fn replacements(&self) -> Result<Vec<crate::replace::Replacement>, Error> {
        self.replace
            .iter()
            .map(|r| crate::replace::Replacement::parse(r))
            .collect()
    }
}

/// A million runs: days of the tunnel on a workstation, and a table of some 100 MB; a design
/// beyond is more likely a count typed wrong than meant.
pub const DEFAULT_MAX_RUNS: u64 = 1_000_000;

#[derive(Clone, Debug, PartialEq)]
enum Levels {
    Values(Vec<f64>),
    /// `n` values from `start` to `stop`, both included, computed when asked for (a grid of a
    /// billion values is a count, not 8 GB); rounded for an Integer or Boolean.
    Grid {
        start: f64,
        stop: f64,
        n: usize,
        round: bool,
    },
    Range(f64, f64),
}

impl Levels {
    /// How many values a grid or list factor has; None for a range.
    fn count(&self) -> Option<usize> {
        match self {
            Levels::Values(v) => Some(v.len()),
            Levels::Grid { n, .. } => Some(*n),
            Levels::Range(..) => None,
        }
    }

    /// Value `i` of a grid or list.
    fn value(&self, i: usize) -> f64 {
        match *self {
            Levels::Values(ref v) => v[i],
            Levels::Grid {
                start,
                stop,
                n,
                round,
            } => {
                let x = if n == 1 {
                    start
                } else {
                    start + (stop - start) * i as f64 / (n - 1) as f64
                };
                if round { x.round() } else { x }
            }
            Levels::Range(..) => f64::NAN,
        }
    }
}

#[derive(Clone, Debug)]
struct Factor {
    name: String,
    ty: VarType,
    levels: Levels,
}

impl Factor {
    /// A factor over `component.variable` or a fact (`insect.mass`: all its targets, which
    /// must share their type).
    fn parse(
        text: &str,
        variables: &BTreeMap<String, ModelDescription>,
        mapping: &Mapping,
    ) -> Result<Factor, Error> {
        let bad = |why: String| Error::Parameter(format!("--vary {text}: {why}"));
        let (name, levels) = text.split_once('=').ok_or_else(|| {
            bad("expected component.variable=start:stop:n, =v1,v2,... or =low:high".into())
        })?;
        let name = name.trim();
        let ty = Self::type_of(name, variables, mapping)
            .map_err(|e| e.context(format!("--vary {text}")))?;
        let number = |t: &str| -> Result<f64, Error> {
            match Value::parse(ty, t).map_err(bad)? {
                Value::Real(x) => Ok(x),
                Value::Integer(x) => Ok(f64::from(x)),
                Value::Boolean(x) => Ok(f64::from(u8::from(x))),
                Value::String(_) => Err(bad(format!("{name} is a String; only numbers vary"))),
            }
        };
        let parts: Vec<&str> = levels.split(':').map(str::trim).collect();
        let levels = match parts.as_slice() {
            [start, stop, n] => {
                let n: usize = n
                    .parse()
                    .ok()
                    .filter(|&n| n >= 1)
                    .ok_or_else(|| bad(format!("{n} is not a count of values (1 or more)")))?;
                Levels::Grid {
                    start: number(start)?,
                    stop: number(stop)?,
                    n,
                    round: ty != VarType::Real,
                }
            }
            [low, high] => {
                let (low, high) = (number(low)?, number(high)?);
                if low.is_nan() || high.is_nan() || low >= high || ty == VarType::Boolean {
                    return Err(bad("a range needs low < high, of a Real or Integer".into()));
                }
                Levels::Range(low, high)
            }
            [list] => Levels::Values(list.split(',').map(number).collect::<Result<_, _>>()?),
            _ => return Err(bad("too many ':'".into())),
        };
        Ok(Factor {
            name: name.to_owned(),
            ty,
            levels,
        })
    }

    /// The FMI type of `component.variable`, or of a fact's targets, which must share it.
    fn type_of(
        name: &str,
        variables: &BTreeMap<String, ModelDescription>,
        mapping: &Mapping,
    ) -> Result<VarType, Error> {
        let targets: Vec<&str> = match mapping.targets(name).collect::<Vec<_>>() {
            t if t.is_empty() => vec![name],
            t => t,
        };
        let mut types = Vec::new();
        for target in targets {
            let (component, variable) = target.split_once('.').ok_or_else(|| {
                Error::UnknownName(format!(
                    "expected component.variable or a fact ({})",
                    mapping.sources().join(", ")
                ))
            })?;
            let md = variables.get(component).ok_or_else(|| {
                let names: Vec<&str> = variables.keys().map(String::as_str).collect();
                let missing = no_component_nor_fact(target, &names, &mapping.sources(), "");
                Error::UnknownName(format!("the system has {missing}"))
            })?;
            let v = md
                .variable(variable)
                .ok_or_else(|| Error::UnknownName(no_variable(component, variable, md)))?;
            types.push(v.ty);
        }
        if types.iter().any(|t| *t != types[0]) {
            let names: Vec<&str> = types.iter().map(|t| t.as_str()).collect();
            return Err(Error::Parameter(format!(
                "its targets differ in type ({})",
                names.join(", ")
            )));
        }
        Ok(types[0])
    }

    /// The value as an assignment's text: the shortest exact form of a Real.
    fn text(&self, x: f64) -> String {
        match self.ty {
            VarType::Real => format!("{x:?}"),
            VarType::Boolean => (x != 0.0).to_string(),
            _ => format!("{}", x as i64),
        }
    }
}

/// A component flown as each of several FMUs in turn.
#[derive(Clone, Debug)]
struct Variants {
    component: String,
    /// Each FMU with its label in the table.
    units: Vec<(String, PathBuf)>,
}

impl Variants {
    /// `component=[label=]a.fmu,[label=]b.fmu,...`; labels (default: the files' stems) must differ.
    fn parse(component: &str, levels: &str) -> Result<Variants, Error> {
        let bad = |why: String| Error::Parameter(format!("--vary {component}={levels}: {why}"));
        let mut units: Vec<(String, PathBuf)> = Vec::new();
        for level in levels.split(',').map(str::trim) {
            let (label, path) = match level.split_once('=') {
                Some((label, path)) => (label.trim().to_owned(), PathBuf::from(path.trim())),
                None => {
                    let path = PathBuf::from(level);
                    let stem = path.file_stem().unwrap_or_default().to_string_lossy();
                    (stem.into_owned(), path)
                }
            };
            if label.is_empty() || path.as_os_str().is_empty() {
                return Err(bad(format!("{level:?} is not [label=]path.fmu")));
            }
            if units.iter().any(|(l, _)| *l == label) {
                return Err(bad(format!(
                    "two FMUs are labelled {label}: give each its own label (label=path.fmu)"
                )));
            }
            units.push((label, path));
        }
        Ok(Variants {
            component: component.to_owned(),
            units,
        })
    }

    fn replacement(&self, level: usize) -> crate::replace::Replacement {
        crate::replace::Replacement {
            component: self.component.clone(),
            fmu: self.units[level].1.clone(),
        }
    }
}

/// SplitMix64 (Steele, Lea and Flood 2014): a small generator whose stream is fixed here, so a
/// design drawn from a seed is the same on every machine (a table records its design's points,
/// and a resume of it with another design's is refused).
struct SplitMix64(u64);

/// Where the stream of a Latin hypercube's whole values starts: the seed xor this.
const WHOLE_VALUES: u64 = 0x5eed_0fc0_ded0_0d5e;

impl SplitMix64 {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1), 53 bits.
    fn uniform(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }

    fn below(&mut self, n: usize) -> usize {
        ((self.uniform() * n as f64) as usize).min(n - 1)
    }
}

/// `samples` points in the unit cube of `dims` dimensions.
fn unit_samples(sampling: Sampling, samples: usize, dims: usize, seed: u64) -> Vec<Vec<f64>> {
    let mut rng = SplitMix64(seed);
    let mut points = vec![vec![0.0; dims]; samples];
    for d in 0..dims {
        let strata: Vec<usize> = match sampling {
            Sampling::Lhs => {
                // Fisher-Yates: a random stratum per sample
                let mut order: Vec<usize> = (0..samples).collect();
                for i in (1..samples).rev() {
                    order.swap(i, rng.below(i + 1));
                }
                order
            }
            Sampling::Mc => vec![0; samples],
        };
        let width = match sampling {
            Sampling::Lhs => 1.0 / samples as f64,
            Sampling::Mc => 1.0,
        };
        for (point, stratum) in points.iter_mut().zip(strata) {
            point[d] = (stratum as f64 + rng.uniform()) * width;
        }
    }
    points
}

fn scale(u: f64, low: f64, high: f64, ty: VarType) -> f64 {
    if ty == VarType::Real {
        low + (high - low) * u
    } else {
        (low + ((high - low + 1.0) * u).floor()).min(high)
    }
}

/// `n` distinct whole values of `low..=high` (which holds at least `n`), each as likely
/// (Floyd's algorithm), ascending.
fn distinct_values(n: usize, low: f64, high: f64, rng: &mut SplitMix64) -> Vec<f64> {
    let m = (high - low) as usize + 1;
    let mut chosen = std::collections::BTreeSet::new();
    for j in m - n..m {
        let t = rng.below(j + 1);
        chosen.insert(if chosen.contains(&t) { j } else { t });
    }
    chosen.into_iter().map(|v| low + v as f64).collect()
}

/// The whole-valued range `low..=high` over the Latin hypercube's unit samples `u` (one per
/// stratum): where it holds as many values as samples, `u.len()` distinct values each as likely,
/// the i-th smallest to the sample in the i-th stratum, so no two samples fly the same value (the
/// same seed twice is the same flight twice); otherwise each sample scaled alone.
fn whole_values(u: &[f64], low: f64, high: f64, rng: &mut SplitMix64) -> Vec<f64> {
    let n = u.len();
    if (n as f64) > high - low + 1.0 {
        return u
            .iter()
            .map(|&u| scale(u, low, high, VarType::Integer))
            .collect();
    }
    let values = distinct_values(n, low, high, rng);
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&a, &b| u[a].total_cmp(&u[b]));
    let mut out = vec![0.0; n];
    for (value, &sample) in values.into_iter().zip(&order) {
        out[sample] = value;
    }
    out
}

/// The result of one design point.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    pub run: usize,
    /// The label of the FMU each component varied among FMUs flew as.
    pub fmus: Vec<String>,
    pub parameters: Vec<f64>,
    /// Over the run as far as it went (to a crash too).
    pub metrics: Vec<f64>,
    pub status: Status,
    /// Where a crashed run ended [s]; NaN otherwise.
    pub crash_time: f64,
    /// The surface a crashed run's body touched ("left wall", "right wall", "floor",
    /// "ceiling"; from the ending unit's output `contact.surface`); empty otherwise.
    pub crash_surface: String,
    /// Why the run failed or crashed, on one line; empty if it did neither.
    pub error: String,
    /// The kind of a failed run's error (None for a run that did not fail, and for a row read
    /// back from a table, which records the message alone).
    pub kind: Option<Kind>,
    pub wall_seconds: f64,
}

/// How a design point's run ended, written to the table's `status` column as its
/// [`Status::as_str`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Status {
    /// The run reached its stop time.
    Ok,
    /// A unit ended the run before its stop time: the body touched a surface.
    Crashed,
    /// The run failed (the row's error says why).
    Failed,
}

impl Status {
    pub const ALL: [Status; 3] = [Status::Ok, Status::Crashed, Status::Failed];

    /// The text of the table's `status` column: "ok", "crashed" or "failed".
    pub fn as_str(self) -> &'static str {
        match self {
            Status::Ok => "ok",
            Status::Crashed => "crashed",
            Status::Failed => "failed",
        }
    }

    /// The status a table's `status` column names.
    pub fn parse(text: &str) -> Option<Status> {
        Status::ALL.into_iter().find(|s| s.as_str() == text)
    }
}

impl std::fmt::Display for Status {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// The table's last columns, after the metrics, with their units.
const LAST_COLUMNS: [(&str, Option<&str>); 5] = [
    ("status", None),
    ("crash_time", Some("s")),
    ("crash_surface", None),
    ("error", None),
    ("wall_time", Some("s")),
];

/// Where on a sweep's CSV row, after the parameters and the metrics, each of the last columns is.
const STATUS: usize = 1;
const CRASH_TIME: usize = 2;
const CRASH_SURFACE: usize = 3;
const ERROR: usize = 4;
const WALL_TIME: usize = 5;

/// The surface a unit that ended a run names in its output `contact.surface`.
fn surface(ended: &Ended) -> String {
    ended
        .outputs
        .iter()
        .find(|(name, _)| name.ends_with(".contact.surface"))
        .and_then(|&(_, code)| Surface::from_code(code))
        .map_or_else(String::new, |s| s.name().to_owned())
}

/// A checked sweep: its factors, metrics and its design (each point computed when asked for).
pub struct Sweep {
    pub spec: Spec,
    variants: Vec<Variants>,
    factors: Vec<Factor>,
    metrics: Vec<Metric>,
    design: Design,
    /// What checking the FMUs of the varied components noted (conversions, ports and
    /// parameters they lack), each line naming the component and label.
    notes: Vec<String>,
    /// Each column's unit ([`Sweep::units`]).
    units: Vec<Option<String>>,
    /// The package's FMUs, by the combination of the varied components' FMUs: unpacked by its
    /// first run and shared by every later one (in this process: each Dask worker process
    /// unpacks once).
    unpacked: Mutex<BTreeMap<Vec<usize>, Arc<Unpacked>>>,
    /// The systems loaded for the runs so far, each kept for a later run of its combination
    /// ([`Prepared`]): as many as ran at once, at most [`Sweep::kept_at_most`].
    prepared: Mutex<Vec<Prepared>>,
    /// Twice the threads runs may take at once: the rayon pool's and the cores.
    kept_at_most: usize,
    /// Where the FMUs are unpacked once for every process ([`crate::cache`]); `None`: afresh.
    cache: Option<Cache>,
    /// Set by the front end to stop the sweep ([`Sweep::cancel_on`]).
    cancel: Option<Cancel>,
}

/// The components' model descriptions, read from the package's FMUs, the system's name and its
/// facts: the package resolved under the spec's set and assignments, which are so checked once
/// before any run.
fn model_descriptions(spec: &Spec, also: Option<Replacement>) -> Result<Resolved, Error> {
    let mut replacements = spec.replacements()?;
    replacements.extend(also);
    let choice = Choice {
        parameter_set: spec.parameter_set.clone(),
        assignments: spec.assignments.clone(),
        replacements,
    };
    let system = System::open(&spec.package, &choice)
        .map_err(|e| e.context(spec.package.display().to_string()))?;
    let name = system.ssd().name.clone();
    let mds = system.components.into_iter().map(|c| (c.name, c.md));
    Ok(Resolved {
        name,
        mds: mds.collect(),
        mapping: system.mapping,
        notes: system.notes,
    })
}

/// A system resolved for a sweep: its name, its components' model descriptions, its facts and
/// the notes of its replacements' checks.
struct Resolved {
    name: String,
    mds: BTreeMap<String, ModelDescription>,
    mapping: Mapping,
    notes: Vec<String>,
}

impl Resolved {
    /// The Real outputs, which metrics may read.
    fn columns(&self) -> Vec<String> {
        self.mds
            .iter()
            .flat_map(|(c, md)| {
                md.variables
                    .iter()
                    .filter(|v| v.causality == Causality::Output && v.ty == VarType::Real)
                    .map(move |v| format!("{c}.{}", v.name))
            })
            .collect()
    }
}

/// The spec's `--vary` texts split: the components varied among FMUs (a name that is a
/// component of `system`), and the texts of the other factors. A component both varied and
/// replaced, or varied twice, is refused.
fn variants(spec: &Spec, system: &Resolved) -> Result<(Vec<Variants>, Vec<String>), Error> {
    let replaced = spec.replacements()?;
    let mut variants: Vec<Variants> = Vec::new();
    let mut others = Vec::new();
    for text in &spec.vary {
        match text.split_once('=') {
            Some((name, levels)) if system.mds.contains_key(name.trim()) => {
                let v = Variants::parse(name.trim(), levels)?;
                if variants.iter().any(|w| w.component == v.component) {
                    return Err(Error::Parameter(format!("{} is varied twice", v.component)));
                }
                if replaced.iter().any(|r| r.component == v.component) {
                    return Err(Error::Parameter(format!(
                        "{0} is both varied (--vary {0}=...) and replaced (--replace {0}=...): give one",
                        v.component
                    )));
                }
                variants.push(v);
            }
            _ => others.push(text.clone()),
        }
    }
    Ok((variants, others))
}

fn metrics(spec: &Spec, system: &str, columns: &[String]) -> Result<Vec<Metric>, Error> {
    let texts: Vec<String> = if spec.metrics.is_empty() {
        vec![system.to_owned()]
    } else {
        spec.metrics.clone()
    };
    let mut metrics = Vec::new();
    for text in &texts {
        match preset(text) {
            Some(set) => {
                for (name, body) in set {
                    metrics.push(Metric::parse(&format!("{name}={body}"))?);
                }
            }
            None if spec.metrics.is_empty() => {
                return Err(Error::Experiment(format!(
                    "the system {system} has no ready-made metrics: give --metric (e.g. max:body.position.z)"
                )));
            }
            None => metrics.push(Metric::parse(text)?),
        }
    }
    for (i, m) in metrics.iter().enumerate() {
        m.check(columns)?;
        if metrics[..i].iter().any(|n| n.name == m.name) {
            return Err(Error::Experiment(format!(
                "two metrics are named {}",
                m.name
            )));
        }
    }
    Ok(metrics)
}

impl Sweep {
    /// The sweep `spec` asks for, checked whole before any run: a package that cannot be used
    /// is an [`Error::Package`], a factor or metric naming what the system lacks an
    /// [`Error::UnknownName`], a level or set refused an [`Error::Parameter`], a design or
    /// metric refused an [`Error::Experiment`].
    pub fn new(spec: Spec) -> Result<Sweep, Error> {
        let base = model_descriptions(&spec, None)?;
        let (variants, texts) = variants(&spec, &base)?;
        let column_units = ColumnUnits::new(base.mds.clone(), base.mapping.clone());
        // each FMU of a varied component checked once, here: its interface, and the factors and
        // metrics against its variables
        let mut systems = Vec::new();
        let mut notes = Vec::new();
        for v in &variants {
            for (level, (label, _)) in v.units.iter().enumerate() {
                let system = model_descriptions(&spec, Some(v.replacement(level)))
                    .map_err(|e| e.context(format!("--vary {}: {label}", v.component)))?;
                let own = |n: &String| format!("{} as {label}: {n}", v.component);
                notes.extend(system.notes.iter().map(own));
                systems.push(system);
            }
        }
        if systems.is_empty() {
            systems.push(base);
        }
        let mut factors: Vec<Factor> = Vec::new();
        let mut metric_list = Vec::new();
        for system in &systems {
            metric_list = metrics(&spec, &system.name, &system.columns())?;
            check_divisors(&metric_list, &system.mds)?;
            factors = texts
                .iter()
                .map(|t| Factor::parse(t, &system.mds, &system.mapping))
                .collect::<Result<_, _>>()?;
        }
        for (i, f) in factors.iter().enumerate() {
            if factors[..i].iter().any(|g| g.name == f.name) {
                return Err(Error::Parameter(format!("{} is varied twice", f.name)));
            }
        }
        let combinations = variants.iter().map(|v| v.units.len()).collect();
        let design = Design::new(&factors, &spec, combinations)?;
        let units = std::iter::once(None) // run
            .chain(variants.iter().map(|_| None))
            .chain(factors.iter().map(|f| column_units.variable(&f.name)))
            .chain(metric_list.iter().map(|m| column_units.metric(m)))
            .chain(LAST_COLUMNS.map(|(_, unit)| unit.map(str::to_owned)))
            .collect();
        Ok(Sweep {
            spec,
            variants,
            factors,
            metrics: metric_list,
            design,
            notes,
            units,
            unpacked: Mutex::new(BTreeMap::new()),
            prepared: Mutex::new(Vec::new()),
            kept_at_most: 2 * rayon::current_num_threads()
                .max(std::thread::available_parallelism().map_or(1, usize::from)),
            cache: Cache::unless(false),
            cancel: None,
        })
    }

    /// Stops the sweep once `flag` is set ([`crate::run::Options::cancel`]): the runs under way
    /// stop, no other starts, and [`run`]'s table holds the rows finished (run again, it resumes).
    pub fn cancel_on(mut self, flag: Cancel) -> Sweep {
        self.cancel = Some(flag);
        self
    }

    /// Unpacks the FMUs afresh for this sweep, not from the cache of unpacked FMUs.
    pub fn without_cache(mut self) -> Sweep {
        self.cache = None;
        self
    }

    fn cancelled(&self) -> bool {
        crate::run::check_cancel(self.cancel.as_ref(), 0.0).is_err()
    }

    pub fn len(&self) -> usize {
        self.design.runs
    }

    pub fn is_empty(&self) -> bool {
        self.design.runs == 0
    }

    /// The components varied among FMUs, each a column of the table holding the FMU's label.
    pub fn variant_names(&self) -> Vec<String> {
        self.variants.iter().map(|v| v.component.clone()).collect()
    }

    /// What checking the varied components' FMUs noted ([`crate::system::System::notes`]), each
    /// line beginning `component as label:`.
    pub fn notes(&self) -> &[String] {
        &self.notes
    }

    /// The FMU each varied component flies as in run `index`, by its level.
    fn combination(&self, index: usize) -> Vec<usize> {
        let mut combination = index / self.design.per_combination();
        let mut levels = vec![0; self.variants.len()];
        // the last varies fastest
        for (level, v) in levels.iter_mut().zip(&self.variants).rev() {
            *level = combination % v.units.len();
            combination /= v.units.len();
        }
        levels
    }

    /// The labels of the FMUs the varied components fly as in run `index`.
    pub fn labels(&self, index: usize) -> Vec<String> {
        let levels = self.combination(index);
        let label = |(v, &l): (&Variants, &usize)| v.units[l].0.clone();
        self.variants.iter().zip(&levels).map(label).collect()
    }

    /// The components replaced in run `index`: the spec's, and each varied one by its FMU.
    fn replacements(&self, levels: &[usize]) -> Result<Vec<Replacement>, Error> {
        let mut replacements = self.spec.replacements()?;
        let chosen = self.variants.iter().zip(levels);
        replacements.extend(chosen.map(|(v, &l)| v.replacement(l)));
        Ok(replacements)
    }

    pub fn parameter_names(&self) -> Vec<String> {
        self.factors.iter().map(|f| f.name.clone()).collect()
    }

    pub fn metric_names(&self) -> Vec<String> {
        self.metrics.iter().map(|m| m.name.clone()).collect()
    }

    /// The table's columns: run, the components varied among FMUs, the parameters, the
    /// metrics, status, crash_time, crash_surface, error, wall_time.
    pub fn columns(&self) -> Vec<String> {
        let mut names = vec!["run".to_owned()];
        names.extend(self.variant_names());
        names.extend(self.parameter_names());
        names.extend(self.metric_names());
        names.extend(LAST_COLUMNS.map(|(name, _)| name.to_owned()));
        names
    }

    /// The unit of each of [`Sweep::columns`] (`None`: a label, a count or a text): the
    /// parameters' and the metrics' from the system's components ([`ColumnUnits`]), the
    /// times in seconds.
    pub fn units(&self) -> &[Option<String>] {
        &self.units
    }

    /// The parameters of design point `index` (< [`Sweep::len`]).
    pub fn point(&self, index: usize) -> Vec<f64> {
        self.design.point(&self.factors, index)
    }

    /// Runs design point `index`: FMUs unpacked under `unpack_dir` (default: the system's
    /// temporary folder), the trajectory written to `trajectory` (CSV) if given. A failure (or a
    /// panic) is the row's status and error, never the caller's.
    pub fn run_point(
        &self,
        index: usize,
        unpack_dir: Option<&Path>,
        trajectory: Option<&Path>,
    ) -> Row {
        let wall = Instant::now();
        let outcome = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            self.simulate_point(index, unpack_dir, trajectory)
        }))
        .unwrap_or_else(|panic| {
            let what = panic
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| panic.downcast_ref::<&str>().map(|s| (*s).to_owned()))
                .unwrap_or_default();
            Err(Error::Panicked(what))
        });
        let one_line = |text: &str| text.split_whitespace().collect::<Vec<_>>().join(" ");
        let kind = outcome.as_ref().err().map(Error::kind);
        let (status, error, metrics, crash_time, crash_surface) = match outcome {
            Ok((values, None)) => (Status::Ok, String::new(), values, f64::NAN, String::new()),
            Ok((values, Some(ended))) => (
                Status::Crashed,
                one_line(&ended.to_string()),
                values,
                ended.time,
                surface(&ended),
            ),
            Err(e) => (
                Status::Failed,
                one_line(&e.chain()),
                vec![f64::NAN; self.metrics.len()],
                f64::NAN,
                String::new(),
            ),
        };
        Row {
            run: index,
            fmus: self.labels(index),
            parameters: self.point(index),
            metrics,
            status,
            crash_time,
            crash_surface,
            error,
            kind,
            wall_seconds: wall.elapsed().as_secs_f64(),
        }
    }

    /// The unpacked FMUs, unpacked under `dir` (default: the system's temporary folder) by the
    /// first call; the other threads wait for them. A failure is not kept: the next run tries
    /// again.
    fn unpacked(&self, dir: Option<&Path>, levels: &[usize]) -> Result<Arc<Unpacked>, Error> {
        let mut shared = self.unpacked.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(u) = shared.get(levels) {
            return Ok(u.clone());
        }
        let dir = dir.map_or_else(
            || crate::run::run_folders(self.cache.as_ref()),
            Path::to_owned,
        );
        let u = Arc::new(Unpacked::cached(
            &self.spec.package,
            &self.replacements(levels)?,
            &dir,
            self.cache.as_ref(),
        )?);
        shared.insert(levels.to_vec(), u.clone());
        Ok(u)
    }

    fn simulate_point(
        &self,
        index: usize,
        unpack_dir: Option<&Path>,
        trajectory: Option<&Path>,
    ) -> Result<(Vec<f64>, Option<Ended>), Error> {
        if index >= self.len() {
            return Err(Error::Experiment(format!(
                "the sweep has no run {index} (it has {})",
                self.len()
            )));
        }
        let point = self.point(index);
        let levels = self.combination(index);
        let unpacked = self.unpacked(unpack_dir, &levels)?;
        let options = Options {
            stop_time: self.spec.stop_time,
            step: self.spec.step,
            parameter_set: self.spec.parameter_set.clone(),
            assignments: self.spec.assignments.clone(),
            hold_inputs: self.spec.hold_inputs,
            unpack_dir: unpack_dir.map(Path::to_owned),
            unpacked: Some(unpacked.clone()),
            replacements: self.replacements(&levels)?,
            max_steps: self.spec.max_steps,
            cancel: self.cancel.clone(),
            ..Options::default()
        };
        let assignments: Vec<String> = (self.factors.iter().zip(&point))
            .map(|(f, x)| format!("{}={}", f.name, f.text(*x)))
            .collect();
        let mut prepared = self.take_prepared(&levels, &options)?;
        let wired = prepared.ready(&assignments, unpacked, &options)?;
        let mut accumulator = Accumulator::new(self.metrics.clone());
        let mut recorder = trajectory.map(|path| Recorder::new(path, Selection::default()));
        let mut observers: Vec<&mut dyn Observer> = vec![&mut accumulator];
        if let Some(r) = recorder.as_mut() {
            observers.push(r);
        }
        let Prepared {
            system,
            wirings,
            experiment,
            ..
        } = &mut prepared;
        // a failed run's units are dropped, not kept for the next
        let running = &mut wirings[wired].running;
        let summary =
            fly(system, running, experiment, &options, &mut observers).map_err(|f| f.error)?;
        drop(observers);
        // units of one's own are not kept: their fmi2Reset is theirs to get right
        if options.replacements.is_empty() {
            self.put_back(prepared);
        }
        Ok((accumulator.values(), summary.ended))
    }

    /// A system of the combination `levels` kept from an earlier run, else one loaded now.
    fn take_prepared(&self, levels: &[usize], options: &Options) -> Result<Prepared, Error> {
        let kept = {
            let mut kept = self.prepared.lock().unwrap_or_else(|e| e.into_inner());
            let i = kept.iter().position(|p| p.levels == levels);
            i.map(|i| kept.remove(i))
        };
        if let Some(p) = kept {
            return Ok(p);
        }
        let (system, running, experiment) = prepare(&self.spec.package, options)?;
        Ok(Prepared {
            levels: levels.to_vec(),
            base: system.given(),
            wirings: vec![Wiring {
                running,
                needs_reset: false,
            }],
            system,
            experiment,
        })
    }

    /// Keeps `prepared` for a later run. A sweep over many FMUs runs their combinations one
    /// after the other: the oldest kept go once there are more than the runs that go on at once
    /// need ([`Sweep::kept_at_most`]).
    fn put_back(&self, prepared: Prepared) {
        let evicted = {
            let mut kept = self.prepared.lock().unwrap_or_else(|e| e.into_inner());
            let evicted = (kept.len() >= self.kept_at_most).then(|| kept.remove(0));
            kept.push(prepared);
            evicted
        };
        // its units freed with the pool unlocked
        drop(evicted);
    }
}

/// A system of one combination of FMUs resolved under the spec's set and assignments, its units
/// loaded, instantiated and wired: kept from run to run of that combination, so that a run costs
/// its initialisation and steps, not the package's opening, resolving and loading. Before each
/// run but its first, every unit is reset (`fmi2Reset`, which FMI 2.0 defines as the state after
/// instantiation) and given the system's values with the run's factors: the rows are those of
/// runs loaded each anew (tests/sweep.rs).
struct Prepared {
    levels: Vec<usize>,
    system: System,
    /// Each component's values under the spec alone: a run's factors go over these.
    base: Vec<Vec<(String, Value)>>,
    /// The units instantiated so far, one set for each set of inputs left unread.
    wirings: Vec<Wiring>,
    experiment: Experiment,
}

/// The units of a [`Prepared`] system wired for the inputs its values leave unread (the links
/// leave them out: [`Running::wired_for`]), as a Boolean factor (the controller flying on the
/// true state) may change them from run to run.
struct Wiring {
    running: Running,
    /// A run has used the units since they were instantiated or reset.
    needs_reset: bool,
}

impl Prepared {
    /// The system's values with the run's `assignments` over them (checked as the spec's are),
    /// and units wired for them ready to be initialised with them (reset after an earlier run,
    /// or instantiated now): their index in [`Prepared::wirings`]. Units whose reset fails are
    /// instantiated anew.
    fn ready(
        &mut self,
        assignments: &[String],
        unpacked: Arc<Unpacked>,
        options: &Options,
    ) -> Result<usize, Error> {
        self.system.give_back(&self.base);
        for assignment in assignments {
            self.system.assign(assignment)?;
        }
        let found = (self.wirings.iter()).position(|w| w.running.wired_for(&self.system));
        let reset = |w: &mut Wiring| !w.needs_reset || w.running.reset().is_ok();
        let i = match found {
            Some(i) if reset(&mut self.wirings[i]) => i,
            _ => {
                let wiring = Wiring {
                    running: Running::new(&self.system, unpacked, options, &self.experiment)?,
                    needs_reset: false,
                };
                match found {
                    Some(i) => {
                        self.wirings[i] = wiring;
                        i
                    }
                    None => {
                        self.wirings.push(wiring);
                        self.wirings.len() - 1
                    }
                }
            }
        };
        self.wirings[i].needs_reset = true;
        Ok(i)
    }
}

/// The design: the combinations of the varied components' FMUs crossed with the grid of the
/// value factors crossed with the samples of the ranges, point `(c * grid + g) * samples + s`
/// being combination c with grid point g (the first factor varying slowest) and sample s. Only
/// the samples are kept (as many as `--samples`); the points are computed from their index.
struct Design {
    /// Per sample, the values of the range factors (in the factors' order).
    samples: Vec<Vec<f64>>,
    /// How many FMUs each varied component has.
    combinations: Vec<usize>,
    runs: usize,
}

impl Design {
    /// Refuses a design of more than the spec's `max_runs` before anything of it is made.
    fn new(factors: &[Factor], spec: &Spec, combinations: Vec<usize>) -> Result<Design, Error> {
        let refused = |why: String| Err(Error::Experiment(why));
        let ranges: Vec<usize> = (0..factors.len())
            .filter(|&i| matches!(factors[i].levels, Levels::Range(..)))
            .collect();
        let samples = match (spec.samples, ranges.is_empty()) {
            (Some(0), _) => return refused("--samples must be 1 or more".into()),
            (Some(n), false) => n,
            (None, false) => {
                return refused(format!(
                    "{} is a range (low:high): give --samples N to sample it, or start:stop:n for a grid",
                    factors[ranges[0]].name
                ));
            }
            (Some(_), true) => {
                return refused(
                    "--samples needs a range to sample (--vary component.variable=low:high)".into(),
                );
            }
            (None, true) => 1,
        };
        let max = spec.max_runs.unwrap_or(DEFAULT_MAX_RUNS);
        let counts: Vec<usize> = combinations
            .iter()
            .copied()
            .chain(factors.iter().filter_map(|f| f.levels.count()))
            .chain((!ranges.is_empty()).then_some(samples))
            .collect();
        let runs = counts
            .iter()
            .try_fold(1u128, |n, &c| n.checked_mul(c as u128));
        let runs = match runs {
            Some(n) if n <= u128::from(max) => n as usize,
            _ => {
                let total = runs.map_or_else(|| "over 2^128".to_owned(), |n| n.to_string());
                let factors = match counts.as_slice() {
                    [_] => String::new(),
                    _ => {
                        let counts: Vec<String> = counts.iter().map(usize::to_string).collect();
                        format!(" ({})", counts.join(" x "))
                    }
                };
                return refused(format!(
                    "the design has {total} runs{factors}, more than --max-runs {max}; refused (give a larger --max-runs if it is meant)"
                ));
            }
        };
        let samples = if ranges.is_empty() {
            vec![Vec::new()]
        } else {
            let units = unit_samples(spec.sampling, samples, ranges.len(), spec.seed);
            // the whole values' draws from a stream of their own: the unit samples stay as before
            let mut rng = SplitMix64(spec.seed ^ WHOLE_VALUES);
            let mut points = vec![vec![0.0; ranges.len()]; samples];
            for (d, &i) in ranges.iter().enumerate() {
                let Levels::Range(low, high) = factors[i].levels else {
                    unreachable!("a range factor")
                };
                let u: Vec<f64> = units.iter().map(|p| p[d]).collect();
                let values = match (factors[i].ty, spec.sampling) {
                    (VarType::Real, _) | (_, Sampling::Mc) => u
                        .iter()
                        .map(|&u| scale(u, low, high, factors[i].ty))
                        .collect(),
                    (_, Sampling::Lhs) => whole_values(&u, low, high, &mut rng),
                };
                for (point, v) in points.iter_mut().zip(values) {
                    point[d] = v;
                }
            }
            points
        };
        Ok(Design {
            samples,
            combinations,
            runs,
        })
    }

    /// The runs of each combination of the varied components' FMUs.
    fn per_combination(&self) -> usize {
        self.runs / self.combinations.iter().product::<usize>()
    }

    fn point(&self, factors: &[Factor], index: usize) -> Vec<f64> {
        let index = index % self.per_combination();
        let mut grid = index / self.samples.len();
        let mut sample = self.samples[index % self.samples.len()].iter();
        let mut point = vec![f64::NAN; factors.len()];
        // the last factor varies fastest
        for (x, f) in point.iter_mut().zip(factors).rev() {
            if let Some(n) = f.levels.count() {
                *x = f.levels.value(grid % n);
                grid /= n;
            }
        }
        for (x, f) in point.iter_mut().zip(factors) {
            if matches!(f.levels, Levels::Range(..)) {
                *x = *sample.next().expect("a sample value per range");
            }
        }
        point
    }
}

/// Refuses a metric divided by something that is not a Real variable of the system: found now,
/// not as the failure of every run.
fn check_divisors(
    metrics: &[Metric],
    mds: &BTreeMap<String, ModelDescription>,
) -> Result<(), Error> {
    for m in metrics {
        for d in m.divisors() {
            let real = d.split_once('.').is_some_and(|(c, v)| {
                mds.get(c)
                    .and_then(|md| md.variable(v))
                    .is_some_and(|v| v.ty == VarType::Real)
            });
            if !real {
                return Err(Error::UnknownName(format!(
                    "metric {}: the divisor {d} is not a Real variable of the system (component.variable)",
                    m.name
                )));
            }
        }
    }
    Ok(())
}

/// How [`run`] runs a sweep.
#[derive(Clone, Debug, Default)]
pub struct Settings {
    /// Worker threads (default: every core).
    pub jobs: Option<usize>,
    pub progress: bool,
    /// A folder for each run's trajectory (`run-<n>.csv`).
    pub trajectories: Option<PathBuf>,
    pub unpack_dir: Option<PathBuf>,
    /// Run the rows the table records as failed again. Without it they are kept: a run is
    /// deterministic, so the same point fails the same way until the units or the package change.
    pub retry_failed: bool,
}

/// What a sweep did.
#[derive(Debug)]
pub struct Report {
    /// Runs made now (an interrupted sweep: those finished).
    pub runs: usize,
    /// Worker threads: `jobs`, but no more than the runs to make and the cores.
    pub threads: usize,
    /// Runs not made since the sweep was cancelled.
    pub interrupted: usize,
    /// Rows already in the table, not run again.
    pub kept: usize,
    pub failed: usize,
    /// Runs a unit ended before their stop time ([`Status::Crashed`]).
    pub crashed: usize,
    pub wall_seconds: f64,
    pub csv: PathBuf,
    pub parquet: PathBuf,
}

/// The rows of the table `rows` as a [`Table`], in the sweep's columns.
pub fn table(sweep: &Sweep, rows: &[Row]) -> Table {
    let mut columns = vec![Column::Int(rows.iter().map(|r| r.run as i64).collect())];
    for i in 0..sweep.variants.len() {
        columns.push(Column::Text(
            rows.iter().map(|r| r.fmus[i].clone()).collect(),
        ));
    }
    for i in 0..sweep.factors.len() {
        columns.push(Column::Float(
            rows.iter().map(|r| r.parameters[i]).collect(),
        ));
    }
    for i in 0..sweep.metrics.len() {
        columns.push(Column::Float(rows.iter().map(|r| r.metrics[i]).collect()));
    }
    columns.push(Column::Text(
        rows.iter().map(|r| r.status.as_str().to_owned()).collect(),
    ));
    columns.push(Column::Float(rows.iter().map(|r| r.crash_time).collect()));
    columns.push(Column::Text(
        rows.iter().map(|r| r.crash_surface.clone()).collect(),
    ));
    columns.push(Column::Text(rows.iter().map(|r| r.error.clone()).collect()));
    columns.push(Column::Float(rows.iter().map(|r| r.wall_seconds).collect()));
    Table {
        names: sweep.columns(),
        columns,
    }
}

fn record(row: &Row) -> Vec<String> {
    let mut out = vec![row.run.to_string()];
    out.extend(row.fmus.iter().cloned());
    out.extend(
        row.parameters
            .iter()
            .chain(&row.metrics)
            .map(|x| format!("{x:?}")),
    );
    out.extend([
        row.status.as_str().to_owned(),
        format!("{:?}", row.crash_time),
        row.crash_surface.clone(),
        row.error.clone(),
        format!("{:?}", row.wall_seconds),
    ]);
    out
}

/// The rows of an earlier run of the same sweep from its CSV; a row cut short (the sweep was
/// killed while writing it) ends the reading. A table of another sweep is refused (an
/// [`Error::Experiment`]).
fn journal(sweep: &Sweep, path: &Path) -> Result<BTreeMap<usize, Row>, Error> {
    let mut rows = BTreeMap::new();
    let Ok(mut reader) = csv::Reader::from_path(path) else {
        return Ok(rows);
    };
    let other = |why: String| {
        Error::Experiment(format!(
            "{} holds another sweep ({why}): remove it, or write this one elsewhere",
            path.display()
        ))
    };
    let header: Vec<String> = reader
        .headers()
        .map_err(|e| Error::io(path, e))?
        .iter()
        .map(String::from)
        .collect();
    // a file with no header (0 bytes: killed as it was made) holds no rows
    if header.iter().all(String::is_empty) {
        return Ok(rows);
    }
    if header != sweep.columns() {
        return Err(other(format!("columns {}", header.join(","))));
    }
    let (nv, np, nm) = (
        sweep.variants.len(),
        sweep.factors.len(),
        sweep.metrics.len(),
    );
    // the last columns follow the labels, the parameters and the metrics
    let last = nv + np + nm;
    for record in reader.records() {
        let Ok(record) = record else { break };
        let number = |i: usize| record.get(i).and_then(|t| t.parse::<f64>().ok());
        let Some(run) = record.get(0).and_then(|t| t.parse::<usize>().ok()) else {
            break;
        };
        let labels: Option<Vec<String>> = (1..1 + nv)
            .map(|i| record.get(i).map(String::from))
            .collect();
        let values: Option<Vec<f64>> = (1 + nv..1 + last).map(number).collect();
        let (Some(labels), Some(values), Some(status), Some(crash_time), Some(wall)) = (
            labels,
            values,
            record.get(last + STATUS).and_then(Status::parse),
            number(last + CRASH_TIME),
            number(last + WALL_TIME),
        ) else {
            break;
        };
        let same = (run < sweep.len()) && labels == sweep.labels(run) && {
            let p = sweep.point(run);
            p.iter()
                .zip(&values)
                .all(|(a, b)| a.to_bits() == b.to_bits())
        };
        if !same {
            return Err(other(format!("its run {run} has other parameters")));
        }
        rows.insert(
            run,
            Row {
                run,
                fmus: labels,
                parameters: values[..np].to_vec(),
                metrics: values[np..].to_vec(),
                status,
                crash_time,
                crash_surface: record[last + CRASH_SURFACE].to_owned(),
                error: record[last + ERROR].to_owned(),
                kind: None,
                wall_seconds: wall,
            },
        );
    }
    Ok(rows)
}

/// Claims the table `<stem>` for this process (`<stem>.lock`, holding its PID): two sweeps
/// appending to one table would mix their rows.
fn claim_table(stem: &Path) -> Result<Claim, Error> {
    let lock = stem.with_extension("lock");
    match Claim::try_take(&lock)? {
        Some(claim) => {
            let _ = claim.file().set_len(0);
            let _ = std::io::Write::write_all(
                &mut claim.file(),
                format!("{}\n", std::process::id()).as_bytes(),
            );
            Ok(claim)
        }
        None => {
            let owner = std::fs::read_to_string(&lock).unwrap_or_default();
            Err(Error::io(
                &stem.with_extension("csv"),
                format!(
                    "another sweep is writing this table (process {}, holding {}); refused: wait for it or choose another --output",
                    owner.trim(),
                    lock.display()
                ),
            ))
        }
    }
}

/// The SHA-256 of the file at `path`, in hex.
fn sha256(path: &Path) -> Result<String, Error> {
    let bytes = std::fs::read(path).map_err(|source| Error::Io {
        path: path.to_owned(),
        source,
    })?;
    let digest = <sha2::Sha256 as sha2::Digest>::digest(&bytes);
    Ok(digest.iter().map(|b| format!("{b:02x}")).collect())
}

/// What decides a sweep's rows besides its design points: the specification with the package
/// and the FMUs replacing components by their content (a table moved with its package resumes;
/// a package or FMU rebuilt differently does not), without the limits that only refuse.
fn specification(sweep: &Sweep) -> Result<serde_json::Map<String, serde_json::Value>, Error> {
    let spec = &sweep.spec;
    let digest = sha256(&spec.package)?;
    let mut fmus = serde_json::Map::new();
    let varied = sweep.variants.iter().flat_map(|v| &v.units);
    let paths = spec.replacements()?.into_iter().map(|r| r.fmu);
    for path in paths.chain(varied.map(|(_, path)| path.clone())) {
        fmus.insert(path.display().to_string(), sha256(&path)?.into());
    }
    let serde_json::Value::Object(mut fields) = serde_json::to_value(spec).expect("a Spec is JSON")
    else {
        unreachable!("a Spec is a struct")
    };
    fields.remove("package");
    fields.remove("max_runs");
    fields.insert("package_sha256".into(), digest.into());
    if !fmus.is_empty() {
        fields.insert("fmu_sha256".into(), fmus.into());
    }
    Ok(fields)
}

/// Refuses to resume a table made by another specification (another stop time, set, package...:
/// its rows would be kept as if they were this sweep's), naming what differs; records this
/// sweep's specification beside the table (`<stem>.sweep.json`) for the next resume. A table
/// that cannot be resumed is an [`Error::Experiment`].
fn same_specification(sweep: &Sweep, stem: &Path, resuming: bool) -> Result<(), Error> {
    let record = stem.with_extension("sweep.json");
    let ours = specification(sweep)?;
    if resuming {
        let theirs: serde_json::Map<String, serde_json::Value> = std::fs::read(&record)
            .ok()
            .and_then(|bytes| serde_json::from_slice(&bytes).ok())
            .ok_or_else(|| {
                Error::Experiment(format!(
                    "{} holds rows but {} (the record of the sweep that made them) is missing or unreadable: remove the table, or write this sweep elsewhere",
                    stem.with_extension("csv").display(),
                    record.display()
                ))
            })?;
        let differ: Vec<String> = ours
            .iter()
            .filter(|(k, v)| theirs.get(*k) != Some(*v))
            .map(|(k, v)| {
                let was = theirs.get(k).map_or("nothing".into(), |t| t.to_string());
                format!("{k} {v} (the table's: {was})")
            })
            .collect();
        if !differ.is_empty() {
            return Err(Error::Experiment(format!(
                "{} holds a sweep of another specification: {}; remove it, or write this sweep elsewhere",
                stem.with_extension("csv").display(),
                differ.join(", ")
            )));
        }
    }
    let text = serde_json::to_string_pretty(&ours).expect("a map is JSON");
    let partial = crate::files::Partial::create(&record)?;
    std::io::Write::write_all(&mut partial.file(), text.as_bytes()).map_err(|source| {
        Error::Io {
            path: record.clone(),
            source,
        }
    })?;
    partial.persist()
}

/// The worker threads for `runs` runs: `jobs` (default: every core), but no more than the runs
/// and the cores (more threads than cores only share them; thousands of them never finish).
pub fn threads(jobs: Option<usize>, runs: usize) -> usize {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    jobs.unwrap_or(cores).min(cores).min(runs).max(1)
}

/// Runs every design point not yet in the table `<stem>.csv` on all cores (or `jobs`), each row
/// appended to the CSV as it finishes, so the same command again resumes; then writes the table
/// in run order as `<stem>.csv` and `<stem>.parquet`. A sweep cancelled ([`Sweep::cancel_on`])
/// writes the table of the rows finished; the runs it stopped are not rows. A table that cannot
/// be written is an [`Error::Io`] on it, one that cannot be resumed an [`Error::Experiment`] (a
/// failed run is a row, not an error).
pub fn run(sweep: &Sweep, stem: &Path, settings: &Settings) -> Result<Report, Error> {
    let csv_path = stem.with_extension("csv");
    let parquet_path = stem.with_extension("parquet");
    let _claim = claim_table(stem)?;
    let (kept_rows, missing) = resume(sweep, stem, &csv_path, settings.retry_failed)?;
    let kept = kept_rows.len();
    if let Some(dir) = &settings.trajectories {
        std::fs::create_dir_all(dir).map_err(|source| Error::Io {
            path: dir.clone(),
            source,
        })?;
    }
    let threads = threads(settings.jobs, missing.len());
    let wall = Instant::now();
    let new_rows = run_missing(sweep, &missing, settings, threads, &csv_path)?;
    let (runs, interrupted) = (new_rows.len(), missing.len() - new_rows.len());
    let mut rows = kept_rows;
    rows.extend(new_rows);
    rows.sort_by_key(|r| r.run);
    let t = table(sweep, &rows);
    t.write_csv(&csv_path)?;
    t.write_parquet(&parquet_path)?;
    Ok(Report {
        runs,
        threads,
        interrupted,
        kept,
        failed: rows.iter().filter(|r| r.status == Status::Failed).count(),
        crashed: rows.iter().filter(|r| r.status == Status::Crashed).count(),
        wall_seconds: wall.elapsed().as_secs_f64(),
        csv: csv_path,
        parquet: parquet_path,
    })
}

/// The rows an earlier run of the same sweep left in the table (all but the failed ones with
/// `retry_failed`), the table rewritten with only them, and the design points still to run.
fn resume(
    sweep: &Sweep,
    stem: &Path,
    csv_path: &Path,
    retry_failed: bool,
) -> Result<(Vec<Row>, Vec<usize>), Error> {
    let mut done = journal(sweep, csv_path)?;
    same_specification(sweep, stem, !done.is_empty())?;
    if retry_failed {
        done.retain(|_, row| row.status != Status::Failed);
    }
    let kept_rows: Vec<Row> = done.values().cloned().collect();
    // rewritten whole first: a row cut short by a kill must not precede the new ones
    table(sweep, &kept_rows).write_csv(csv_path)?;
    let missing = (0..sweep.len()).filter(|i| !done.contains_key(i)).collect();
    Ok((kept_rows, missing))
}

/// A progress bar (rate, ETA) over `runs` runs, where the settings ask for one.
fn progress(settings: &Settings, runs: usize) -> Option<indicatif::ProgressBar> {
    settings.progress.then(|| {
        let bar = indicatif::ProgressBar::new(runs as u64);
        bar.set_style(
            indicatif::ProgressStyle::with_template(
                "{bar:40} {pos}/{len} runs, {per_sec}, eta {eta} {msg}",
            )
            .expect("valid template"),
        );
        bar
    })
}

/// Runs the design points `missing` on `threads` workers, each row appended to the CSV as its
/// run ends; the rows made (a run the cancel stopped makes none).
fn run_missing(
    sweep: &Sweep,
    missing: &[usize],
    settings: &Settings,
    threads: usize,
    csv_path: &Path,
) -> Result<Vec<Row>, Error> {
    let file = std::fs::OpenOptions::new()
        .append(true)
        .open(csv_path)
        .map_err(|source| Error::Io {
            path: csv_path.to_owned(),
            source,
        })?;
    let writer = Mutex::new(
        csv::WriterBuilder::new()
            .has_headers(false)
            .from_writer(file),
    );
    let new_rows = Mutex::new(Vec::with_capacity(missing.len()));
    let failure = Mutex::new(None::<Error>);
    let bar = progress(settings, missing.len());
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| {
            Error::Experiment(format!("cannot start {threads} threads for the sweep: {e}"))
        })?;
    let failed = std::sync::atomic::AtomicUsize::new(0);
    pool.install(|| {
        missing.par_iter().for_each(|&i| {
            if sweep.cancelled() {
                return;
            }
            let trajectory = settings
                .trajectories
                .as_ref()
                .map(|d| d.join(format!("run-{i:05}.csv")));
            let row = sweep.run_point(i, settings.unpack_dir.as_deref(), trajectory.as_deref());
            // a run stopped by the cancel did not fail: it is no row (a resume runs it)
            if row.status != Status::Ok && sweep.cancelled() {
                return;
            }
            if row.status == Status::Failed {
                let n = failed.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
                if let Some(bar) = &bar {
                    bar.set_message(format!("({n} failed)"));
                }
            }
            let mut w = writer.lock().unwrap_or_else(|e| e.into_inner());
            if let Err(e) = w.write_record(record(&row)).and_then(|()| Ok(w.flush()?)) {
                failure
                    .lock()
                    .unwrap_or_else(|e| e.into_inner())
                    .get_or_insert(Error::io(csv_path, e));
            }
            drop(w);
            new_rows.lock().unwrap_or_else(|e| e.into_inner()).push(row);
            if let Some(bar) = &bar {
                bar.inc(1);
            }
        });
    });
    if let Some(bar) = bar {
        bar.finish_and_clear();
    }
    if let Some(e) = failure.into_inner().unwrap_or_else(|e| e.into_inner()) {
        return Err(e);
    }
    Ok(new_rows.into_inner().unwrap_or_else(|e| e.into_inner()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn latin_hypercube_puts_one_sample_in_each_stratum() {
        let n = 50;
        let points = unit_samples(Sampling::Lhs, n, 3, 7);
        for d in 0..3 {
            let mut strata: Vec<usize> =
                points.iter().map(|p| (p[d] * n as f64) as usize).collect();
            strata.sort();
            assert_eq!(strata, (0..n).collect::<Vec<_>>());
        }
        // the same seed, the same design; another seed, another
        assert_eq!(points, unit_samples(Sampling::Lhs, n, 3, 7));
        assert_ne!(points, unit_samples(Sampling::Lhs, n, 3, 8));
        let mc = unit_samples(Sampling::Mc, 2000, 1, 1);
        let mean = mc.iter().map(|p| p[0]).sum::<f64>() / 2000.0;
        assert!(
            (mean - 0.5).abs() < 3.0 * (1.0f64 / 12.0 / 2000.0).sqrt(),
            "{mean}"
        );
    }

    #[test]
    fn integer_ranges_take_every_whole_value() {
        let mut seen = [0; 4];
        for u in 0..1000 {
            seen[(scale(u as f64 / 1000.0, 1.0, 4.0, VarType::Integer) - 1.0) as usize] += 1;
        }
        assert_eq!(seen, [250; 4]);
    }

    #[test]
    fn a_latin_hypercube_of_whole_values_takes_each_at_most_once_each_as_likely() {
        for (samples, high) in [(3usize, 5.0), (64, 1000.0), (7, 7.0), (7, 10.0)] {
            let m = high as usize;
            let mut picked = vec![0usize; m];
            let designs = 4000;
            for seed in 0..designs {
                let u: Vec<f64> = unit_samples(Sampling::Lhs, samples, 1, seed)
                    .iter()
                    .map(|p| p[0])
                    .collect();
                let values = whole_values(&u, 1.0, high, &mut SplitMix64(seed));
                // the samples' order kept: the larger the unit sample, the larger the value
                let mut by_u: Vec<(f64, f64)> = u.iter().copied().zip(values.clone()).collect();
                by_u.sort_by(|a, b| a.0.total_cmp(&b.0));
                assert!(by_u.windows(2).all(|w| w[0].1 < w[1].1), "{by_u:?}");
                for v in values {
                    picked[v as usize - 1] += 1;
                }
            }
            // each value in n/m of the designs, within 5 standard deviations
            let p = samples as f64 / m as f64;
            let sd = (designs as f64 * p * (1.0 - p)).sqrt();
            for (v, &count) in picked.iter().enumerate() {
                let expected = designs as f64 * p;
                assert!(
                    (count as f64 - expected).abs() <= 5.0 * sd + 1e-9,
                    "{samples} of 1..={high}: value {} in {count} designs, {expected} expected",
                    v + 1
                );
            }
        }
        // more samples than values: every value, each twice (8 samples of 4 values)
        let u: Vec<f64> = unit_samples(Sampling::Lhs, 8, 1, 3)
            .iter()
            .map(|p| p[0])
            .collect();
        let mut values = whole_values(&u, 1.0, 4.0, &mut SplitMix64(3));
        values.sort_by(f64::total_cmp);
        assert_eq!(values, [1.0, 1.0, 2.0, 2.0, 3.0, 3.0, 4.0, 4.0]);
    }
}
