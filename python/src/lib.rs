//! `vifs._native`: the Rust master for Python. Only type conversion lives here (and in
//! vifs/__init__.py): runs, sweeps and their checks are the master's (crates/master).

use std::path::PathBuf;

mod batch;

use pyo3::exceptions::{PyKeyError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyBytes;
use vifs_master::error::Error;
use vifs_master::flight::{
    Controller, Flight as MasterFlight, FlightOptions, Snapshot as MasterSnapshot,
};
use vifs_master::record::Selection;
use vifs_master::run::{Ended, Observer, Options, simulate_observed};
use vifs_master::ssp::Value;
use vifs_master::sweep::{Settings, Spec, Sweep as MasterSweep};
use vifs_master::system::{Choice, System};

/// Keeps the chosen outputs of every communication point in memory, column by column.
struct Columns {
    selection: Option<Vec<String>>,
    /// Keeps every n-th communication point.
    every: usize,
    names: Vec<String>,
    indices: Vec<usize>,
    time: Vec<f64>,
    data: Vec<Vec<f64>>,
}

impl Observer for Columns {
    fn start(&mut self, columns: &[String]) -> Result<(), Error> {
        // each name or shell pattern's outputs (the command line's `--variables`), the patterns
        // in the caller's order and each one's outputs in the system's, each output once
        let Some(patterns) = &self.selection else {
            self.indices = (0..columns.len()).collect();
            self.names = columns.to_vec();
            self.data = vec![Vec::new(); columns.len()];
            return Ok(());
        };
        for pattern in patterns {
            let selection = Selection {
                variables: vec![pattern.clone()],
                interval: 1,
            };
            for i in selection.indices(columns)? {
                if !self.indices.contains(&i) {
                    self.indices.push(i);
                }
            }
        }
        self.names = self.indices.iter().map(|&i| columns[i].clone()).collect();
        self.data = vec![Vec::new(); self.indices.len()];
        Ok(())
    }

    fn every(&self) -> usize {
        self.every
    }

    fn reads(&self) -> Option<Vec<usize>> {
        Some(self.indices.clone())
    }

    fn observe(&mut self, time: f64, values: &[f64]) -> Result<(), Error> {
        self.time.push(time);
        for (column, &i) in self.data.iter_mut().zip(&self.indices) {
            column.push(values[i]);
        }
        Ok(())
    }
}

fn bytes<'py>(py: Python<'py>, values: &[f64]) -> Bound<'py, PyBytes> {
    let raw: Vec<u8> = values.iter().flat_map(|x| x.to_ne_bytes()).collect();
    PyBytes::new(py, &raw)
}

/// Runs a package; returns the column names (time first), each column's float64 bytes and,
/// where a unit ended the run before its stop time, (component, time, reason).
/// `output_interval`: every n-th communication point; `rates`: `component=n` texts.
#[pyfunction]
#[pyo3(signature = (package, assignments, stop_time=None, step=None, parameter_set=None, variables=None,
    output_interval=1, rates=Vec::new(), hold_inputs=false, max_steps=None, replacements=Vec::new()))]
#[allow(clippy::too_many_arguments)] // the keyword arguments of vifs.simulate, one to one
fn simulate<'py>(
    py: Python<'py>,
    package: PathBuf,
    assignments: Vec<String>,
    stop_time: Option<f64>,
    step: Option<f64>,
    parameter_set: Option<String>,
    variables: Option<Vec<String>>,
    output_interval: usize,
    rates: Vec<String>,
    hold_inputs: bool,
    max_steps: Option<u64>,
    replacements: Vec<String>,
) -> PyResult<Simulated<'py>> {
    let options = Options {
        replacements: parsed(&replacements)?,
        stop_time,
        step,
        parameter_set,
        assignments,
        rates,
        hold_inputs,
        max_steps,
        ..Options::default()
    };
    let mut columns = Columns {
        selection: variables,
        every: output_interval.max(1),
        names: Vec::new(),
        indices: Vec::new(),
        time: Vec::new(),
        data: Vec::new(),
    };
    let summary = py
        .detach(|| simulate_observed(&package, &options, &mut [&mut columns]))
        .map_err(|f| python_error(&f.error))?;
    let mut names = vec!["time".to_owned()];
    names.extend(columns.names.iter().cloned());
    let mut data = vec![bytes(py, &columns.time)];
    data.extend(columns.data.iter().map(|c| bytes(py, c)));
    let ended = summary.ended.map(|e| (e.component, e.time, e.reason));
    Ok((names, data, ended))
}

type Simulated<'py> = (
    Vec<String>,
    Vec<Bound<'py, PyBytes>>,
    Option<(String, f64, String)>,
);

/// A checked sweep from its JSON spec (the fields of vifs_master::sweep::Spec).
#[pyclass(frozen)]
struct Sweep(MasterSweep);

type Row = (
    usize,
    Vec<String>,
    Vec<f64>,
    Vec<f64>,
    String,
    f64,
    String,
    String,
    f64,
);

#[pymethods]
impl Sweep {
    #[new]
    fn new(spec: &str) -> PyResult<Sweep> {
        let spec: Spec = serde_json::from_str(spec)
            .map_err(|e| PyValueError::new_err(format!("sweep spec: {e}")))?;
        MasterSweep::new(spec)
            .map(Sweep)
            .map_err(|e| python_error(&e))
    }

    fn __len__(&self) -> usize {
        self.0.len()
    }

    /// The table's columns, as `vifs sweep` writes them.
    fn columns(&self) -> Vec<String> {
        self.0.columns()
    }

    /// Each column's unit, "" where it has none (a label, a count, a text).
    fn units(&self) -> Vec<String> {
        let units = self.0.units().iter();
        units.map(|u| u.clone().unwrap_or_default()).collect()
    }

    /// What checking the FMUs of the components varied among FMUs noted.
    fn notes(&self) -> Vec<String> {
        self.0.notes().to_vec()
    }

    /// Runs every design point not yet in the table `<stem>.csv` on `jobs` threads (default:
    /// every core), as `vifs sweep` does, so the same call again resumes; returns the CSV's path.
    #[pyo3(signature = (stem, jobs=None, retry_failed=false))]
    fn run(
        &self,
        py: Python<'_>,
        stem: PathBuf,
        jobs: Option<usize>,
        retry_failed: bool,
    ) -> PyResult<PathBuf> {
        let settings = Settings {
            jobs,
            retry_failed,
            ..Settings::default()
        };
        py.detach(|| vifs_master::sweep::run(&self.0, &stem, &settings))
            .map(|report| report.csv)
            .map_err(|e| python_error(&e))
    }

    /// Runs design point `index` (a failure is the row's status and error).
    fn run_point(&self, py: Python<'_>, index: usize) -> PyResult<Row> {
        if index >= self.0.len() {
            return Err(PyValueError::new_err(format!(
                "the sweep has no run {index} (it has {})",
                self.0.len()
            )));
        }
        let r = py.detach(|| self.0.run_point(index, None, None));
        Ok((
            r.run,
            r.fmus,
            r.parameters,
            r.metrics,
            r.status.to_string(),
            r.crash_time,
            r.crash_surface,
            r.error,
            r.wall_seconds,
        ))
    }
}

/// A flight held open (`vifs_master::flight::Flight`): vifs.Flight converts its types.
#[pyclass]
struct Flight(std::sync::Mutex<MasterFlight>);

/// A flight's state (`vifs_master::flight::Snapshot`), for `Flight.restore`.
#[pyclass(frozen)]
struct Snapshot(MasterSnapshot);

/// Who ended a flight, when and why: (component, time, reason).
type Termination = Option<(String, f64, String)>;

fn termination(ended: Option<&Ended>) -> Termination {
    ended.map(|e| (e.component.clone(), e.time, e.reason.clone()))
}

impl Flight {
    fn flight(&self) -> std::sync::MutexGuard<'_, MasterFlight> {
        // a panic inside leaves the flight as the master left it: the next call still reports
        self.0.lock().unwrap_or_else(|e| e.into_inner())
    }
}

#[pymethods]
impl Flight {
    /// Opens `package` resolved under `parameter_set` and `assignments` (`name=value`), its
    /// wings commanded by its FlightController unit, or by the caller where `external` (the
    /// unit left out altogether where `leave_out_controller`).
    #[new]
    #[pyo3(signature = (package, parameter_set, assignments, external, true_state, step=None,
        stop_time=None, start_commands=None, leave_out_controller=false))]
    #[allow(clippy::too_many_arguments)] // the keyword arguments of vifs.Flight, one to one
    fn new(
        py: Python<'_>,
        package: PathBuf,
        parameter_set: Option<String>,
        assignments: Vec<String>,
        external: bool,
        true_state: bool,
        step: Option<f64>,
        stop_time: Option<f64>,
        start_commands: Option<Vec<f64>>,
        leave_out_controller: bool,
    ) -> PyResult<Flight> {
        let choice = Choice {
            parameter_set,
            assignments,
            replacements: Vec::new(),
        };
        let options = FlightOptions {
            controller: if external {
                Controller::External
            } else {
                Controller::Unit
            },
            true_state,
            step,
            stop_time,
            start_commands,
            leave_out_controller,
            ..FlightOptions::default()
        };
        let flight = py
            .detach(|| System::open(&package, &choice).and_then(|s| MasterFlight::open(s, options)))
            .map_err(|e| python_error(&e))?;
        Ok(Flight(std::sync::Mutex::new(flight)))
    }

    /// Back to the start (a seed on every noise seed, `parameters` as (name, text)); the
    /// observation there.
    #[pyo3(signature = (seed=None, parameters=Vec::new()))]
    fn reset(
        &self,
        py: Python<'_>,
        seed: Option<i64>,
        parameters: Vec<(String, String)>,
    ) -> PyResult<Vec<f64>> {
        let parameters: Vec<(String, Value)> = parameters
            .into_iter()
            .map(|(name, text)| (name, Value::String(text)))
            .collect();
        let flight: &mut MasterFlight = &mut self.flight();
        py.detach(|| flight.reset(seed, &parameters))
            .map_err(|e| python_error(&e))
    }

    /// `base_steps` base steps, `commands` given first; the observation reached and who ended
    /// the flight, if a unit did.
    #[pyo3(signature = (commands, base_steps))]
    fn step(
        &self,
        py: Python<'_>,
        commands: Option<Vec<f64>>,
        base_steps: usize,
    ) -> PyResult<(Vec<f64>, Termination)> {
        let flight: &mut MasterFlight = &mut self.flight();
        let step = py
            .detach(|| flight.step(commands.as_deref(), base_steps))
            .map_err(|e| python_error(&e))?;
        Ok((step.observation, termination(step.terminated.as_ref())))
    }

    fn observation(&self) -> Vec<f64> {
        self.flight().observation()
    }

    fn commands(&self) -> PyResult<Vec<f64>> {
        self.flight().commands().map_err(|e| python_error(&e))
    }

    fn observation_names(&self) -> Vec<String> {
        self.flight().observation_names().to_vec()
    }

    fn observation_units(&self) -> Vec<String> {
        self.flight().observation_units().to_vec()
    }

    fn command_names(&self) -> Vec<String> {
        self.flight().command_names().to_vec()
    }

    fn command_units(&self) -> Vec<String> {
        self.flight().command_units().to_vec()
    }

    fn command_ranges(&self) -> Vec<(f64, f64)> {
        self.flight().command_ranges()
    }

    fn wingbeat_steps(&self) -> usize {
        self.flight().wingbeat_steps()
    }

    fn time(&self) -> f64 {
        self.flight().time()
    }

    fn step_size(&self) -> f64 {
        self.flight().step_size()
    }

    fn stop_time(&self) -> f64 {
        self.flight().stop_time()
    }

    fn termination(&self) -> Termination {
        termination(self.flight().terminated())
    }

    fn state(&self) -> PyResult<Snapshot> {
        self.flight()
            .state()
            .map(Snapshot)
            .map_err(|e| python_error(&e))
    }

    fn restore(&self, py: Python<'_>, snapshot: &Snapshot) -> PyResult<()> {
        let flight: &mut MasterFlight = &mut self.flight();
        py.detach(|| flight.restore(&snapshot.0))
            .map_err(|e| python_error(&e))
    }
}

/// The master's error as Python's: a name the system lacks a `KeyError` (its message gives the
/// nearest names), anything else a `ValueError`; in Python's words ([`in_python_terms`]).
fn python_error(error: &Error) -> PyErr {
    let message = in_python_terms(&error.chain());
    match error.kind() {
        vifs_master::error::Kind::UnknownName => unknown_name(message),
        _ => PyValueError::new_err(message),
    }
}

/// The command line's options that the master's messages name (`give --stop-time`), each with
/// the keyword argument of this package's functions that takes the same setting.
const KEYWORDS: [(&str, &str); 13] = [
    ("--stop-time", "stop_time"),
    ("--step", "step"),
    ("--max-steps", "max_steps"),
    ("--rate", "rate"),
    ("--variables", "variables"),
    ("--set", "parameters"),
    ("--parameter-set", "parameter_set"),
    ("--vary", "vary"),
    ("--samples", "samples"),
    ("--max-runs", "max_runs"),
    ("--metric", "metrics"),
    ("--replace", "replace"),
    ("--output", "output"),
];

/// A message of the master in Python's words ([`in_python_terms`]): a sweep's rows' errors.
#[pyfunction]
fn python_terms(message: &str) -> String {
    in_python_terms(message)
}

/// `message` with each command-line option of [`KEYWORDS`] named by its keyword argument, so
/// that a Python user reads the fix in the words of the call (`give stop_time`); an option
/// with no keyword in Python (`--no-cache`) is left as it is.
fn in_python_terms(message: &str) -> String {
    let mut text = String::with_capacity(message.len());
    let mut rest = message;
    while let Some(at) = rest.find("--") {
        text.push_str(&rest[..at]);
        let option = &rest[at..];
        let end = option[2..]
            .find(|c: char| !(c.is_ascii_lowercase() || c == '-'))
            .map_or(option.len(), |n| n + 2);
        let (option, after) = option.split_at(end);
        match KEYWORDS.iter().find(|(flag, _)| *flag == option) {
            Some((_, keyword)) => text.push_str(keyword),
            None => text.push_str(option),
        }
        rest = after;
    }
    text + rest
}

/// `vifs.UnknownName(message)`, the package's `KeyError` that prints its message unquoted (a
/// plain `KeyError` where the package is not importable).
fn unknown_name(message: String) -> PyErr {
    Python::attach(|py| {
        let class = py.import("vifs").and_then(|m| m.getattr("UnknownName"));
        match class.map(|c| c.cast_into::<pyo3::types::PyType>()) {
            Ok(Ok(class)) => PyErr::from_type(class, message),
            _ => PyKeyError::new_err(message),
        }
    })
}

/// One variable as `describe` gives it: (component.variable, type, causality, variability, unit,
/// description).
type Description = (String, String, String, String, String, String);

/// `component=path.fmu` texts as replacements.
fn parsed(replacements: &[String]) -> PyResult<Vec<vifs_master::replace::Replacement>> {
    replacements
        .iter()
        .map(|r| vifs_master::replace::Replacement::parse(r).map_err(|e| python_error(&e)))
        .collect()
}

/// Checks the package with the components of `replacements` replaced, before a run: the notes
/// and warnings of the check ([`vifs_master::system::System::notes`]).
#[pyfunction]
fn check(
    package: PathBuf,
    parameter_set: Option<String>,
    assignments: Vec<String>,
    replacements: Vec<String>,
) -> PyResult<Vec<String>> {
    if replacements.is_empty() {
        return Ok(Vec::new());
    }
    let choice = vifs_master::system::Choice {
        parameter_set,
        assignments,
        replacements: parsed(&replacements)?,
    };
    let system =
        vifs_master::system::System::open(&package, &choice).map_err(|e| python_error(&e))?;
    Ok(system.notes)
}

/// Every variable of a package's components (with `replacements`' units in place of the
/// components they replace), for the units and types of the DataFrames.
#[pyfunction]
fn describe(package: PathBuf, replacements: Vec<String>) -> PyResult<Vec<Description>> {
    let choice = vifs_master::system::Choice {
        replacements: parsed(&replacements)?,
        ..Default::default()
    };
    let system =
        vifs_master::system::System::open(&package, &choice).map_err(|e| python_error(&e))?;
    Ok(system
        .components
        .into_iter()
        .flat_map(|c| {
            let component = c.name;
            c.md.variables.into_iter().map(move |v| {
                (
                    format!("{component}.{}", v.name),
                    v.ty.to_string(),
                    v.causality.to_string(),
                    v.variability.to_string(),
                    v.unit.unwrap_or_default(),
                    v.description,
                )
            })
        })
        .collect())
}

/// A table as the master writes it (a run's results, a sweep's table; CSV or Parquet by the
/// name), read by the reader `vifs plot` and `vifs animate` use: per column its name, its dtype
/// ("float64" and "int64" with the values' bytes, "str" with a list of texts) and its data.
#[pyfunction]
fn read_table(py: Python<'_>, path: PathBuf) -> PyResult<Vec<(String, &'static str, Py<PyAny>)>> {
    use vifs_master::table::{Column, Table};
    let table = py
        .detach(|| Table::load(&path))
        .map_err(|e| python_error(&e))?;
    table
        .names
        .into_iter()
        .zip(table.columns)
        .map(|(name, column)| {
            let (dtype, data) = match column {
                Column::Float(v) => ("float64", bytes(py, &v).into_any().unbind()),
                Column::Int(v) => {
                    let raw: Vec<u8> = v.iter().flat_map(|x| x.to_ne_bytes()).collect();
                    ("int64", PyBytes::new(py, &raw).into_any().unbind())
                }
                Column::Text(v) => ("str", v.into_pyobject(py)?.into_any().unbind()),
            };
            Ok((name, dtype, data))
        })
        .collect()
}

/// ` (did you mean a or b?)` with the names among `names` nearest `name`, or "": the rule the
/// command line's messages follow (`vifs_master::names`).
#[pyfunction]
fn did_you_mean(name: &str, names: Vec<String>) -> String {
    vifs_master::names::did_you_mean(name, names.iter().map(String::as_str))
}

#[pymodule]
mod _native {
    #[pymodule_export]
    use super::batch::FlightBatch;
    #[pymodule_export]
    use super::{
        Flight, Snapshot, Sweep, check, describe, did_you_mean, python_terms, read_table, simulate,
    };

    /// The version of the vifs package (the workspace's).
    #[pymodule_export]
    const VERSION: &str = env!("CARGO_PKG_VERSION");

    /// The master's warnings into Python's `logging`, logger `vifs_master` (each record takes
    /// the GIL; the master logs only from a thread that holds it or holds no lock a thread
    /// holding it waits on). An import after the first keeps the logger installed.
    #[pymodule_init]
    fn init(_module: &pyo3::Bound<'_, pyo3::types::PyModule>) -> pyo3::PyResult<()> {
        let _ = pyo3_log::try_init();
        Ok(())
    }
}
