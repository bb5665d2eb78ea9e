//! The project's master: runs an SSP package's FMUs with a fixed step.
//!
//! At each communication point the connections are applied in the order of the direct-feedthrough
//! graph (each unit's ModelStructure/Outputs dependencies): a connection is applied only after
//! every connection feeding the inputs its source output depends on, so each unit sees values of
//! the same instant (the wind reaches the body's air velocity before Aerodynamics reads it; the
//! aerodynamic force reaches the body's specific force before the accelerometer reads it). A
//! cycle in that graph is an algebraic loop, which the master refuses with its connections named.
//! Where the graph leaves the order open, a unit is read after its last input is set, so it
//! computes its outputs as few times as possible (see [`schedule`]).
//! Then every component steps from t to t + h. Inputs of a unit that declares
//! `canInterpolateInputs` also get their first derivative, extrapolated from the last two
//! communication points, so the unit follows them as a ramp over the step instead of holding
//! them (the aerodynamic wrench in BodyDynamics: a first-order coupling error becomes second
//! order; validation/coupling_error.py).
//! A unit may end the run within its step (fmi2Discard, then fmi2Terminated true: the body
//! touched a surface): the run stops there, every observer sees that instant last, and the
//! summary says who ended it, when and why ([`Ended`]).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::Instant;

use fmi::fmi2::import::Fmi2Import;
use fmi::traits::FmiImport;
use vifs_modeldescription::{Causality, ModelDescription, VarType, Variability};

use crate::cache::Cache;
use crate::error::Error;
use crate::files::RunFolder;
use crate::format::number;
use crate::link::Transfer;
use crate::names::{no_component, no_variable};
use crate::record::{Recorder, Selection};
use crate::slave::Slave;
use crate::ssp::{Package, Ssd, Value};
use crate::system::{Choice, System};

#[derive(Clone, Debug, Default)]
pub struct Options {
    pub stop_time: Option<f64>,
    pub step: Option<f64>,
    /// A set the package carries (`resources/<set>/`), or a `.ssv` file of facts and
    /// component.variable names, over the bound set, giving every fact of the system.
    pub parameter_set: Option<String>,
    /// `component.variable=value` or `fact=value` assignments (a fact sets each of its
    /// targets), applied after the parameter set, in order.
    pub assignments: Vec<String>,
    /// Results: Parquet for a `.parquet` name, otherwise CSV.
    pub output: Option<PathBuf>,
    /// Record every n-th communication point (0 and 1: every one).
    pub output_interval: usize,
    /// The outputs to record, `component.variable` patterns with `*`, `?`, `[...]` (empty: all).
    pub variables: Vec<String>,
    pub progress: bool,
    /// Send no input derivatives: every input held over each step (zero-order hold), as fmpy,
    /// libcosim and OMSimulator run the units.
    pub hold_inputs: bool,
    /// The folder the FMUs are unpacked in, each into its own temporary folder removed when the
    /// run ends (default: the system's temporary folder).
    pub unpack_dir: Option<PathBuf>,
    /// The most steps a run may take (default [`DEFAULT_MAX_STEPS`]).
    pub max_steps: Option<u64>,
    /// `component=n`: the component steps every n-th communication point, by n steps (over
    /// the package's rates, see [`crate::ssp::Ssd::rates`]).
    pub rates: Vec<String>,
    /// Time each component's calls (for [`Summary::unit_seconds`]; costs two clock reads a call).
    pub time_units: bool,
    /// Components replaced by FMUs of one's own ([`crate::replace`]).
    pub replacements: Vec<crate::replace::Replacement>,
    /// The package's FMUs unpacked once for many runs (a sweep's), instead of per run.
    pub unpacked: Option<std::sync::Arc<Unpacked>>,
    /// Unpack every FMU afresh for this run, not from the cache of unpacked FMUs
    /// ([`crate::cache`]).
    pub no_cache: bool,
    /// Set by the front end (the command line on SIGINT or SIGTERM) to stop the run at the
    /// next communication point: it then ends as a failed run does, every observer finished
    /// (a recording complete with the rows so far). The library installs no signal handler.
    pub cancel: Option<Cancel>,
}

/// A flag a front end sets to stop runs ([`Options::cancel`], [`crate::sweep::Settings::cancel`]).
pub type Cancel = std::sync::Arc<std::sync::atomic::AtomicBool>;

/// Why a cancelled run stopped, the message beginning with [`INTERRUPTED`].
pub const INTERRUPTED: &str = "interrupted";

/// Refuses to go on once `cancel` is set, saying where the run stopped.
pub fn check_cancel(cancel: Option<&Cancel>, time: f64) -> Result<(), Error> {
    match cancel {
        Some(c) if c.load(std::sync::atomic::Ordering::Relaxed) => Err(Error::Cancelled { time }),
        _ => Ok(()),
    }
}

/// A package's FMUs unpacked once and loaded, shared read-only by many runs (a sweep's threads):
/// the runs instantiate their instances from them. The folders go when the last run holding
/// them ends. FMI 2.0 lets a library hold many instances at once (section 2.1.1), each with its
/// own state; the units keep none of their own outside an instance. A source that several
/// components share is unpacked once.
pub struct Unpacked {
    package: PathBuf,
    /// By the component's source in the package (`resources/Aerodynamics.fmu`).
    fmus: BTreeMap<String, (std::sync::Arc<Fmi2Import>, ModelDescription)>,
    /// The cache entries the FMUs were loaded from, held in use; dropped after the FMUs.
    _entries: Vec<crate::cache::Entry>,
    /// The replaced components' interface checks, by component: made by the first run, which
    /// shows their notes, and reused by the later ones (a sweep checks each FMU once).
    fits: std::sync::Mutex<BTreeMap<String, crate::replace::Fit>>,
    /// Holds the FMUs' folders; dropped after them (fields drop in order).
    folder: RunFolder,
}

impl std::fmt::Debug for Unpacked {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "Unpacked({}, {} FMUs)",
            self.package.display(),
            self.fmus.len()
        )
    }
}

impl Unpacked {
    /// Unpacks every FMU of the package at `path` into a run folder ([`RunFolder`]) under
    /// `dir`, at most [`crate::unpack::MAX_UNPACKED_BYTES`] for all of them.
    pub fn new(path: &Path, dir: &Path) -> Result<Unpacked, Error> {
        Self::within(path, dir, crate::unpack::MAX_UNPACKED_BYTES)
    }

    /// [`Unpacked::new`] with another limit for all the package's FMUs together.
    pub fn within(path: &Path, dir: &Path, limit: u64) -> Result<Unpacked, Error> {
        Self::of(&mut Package::open(path)?, path, dir, limit, None)
    }

    /// The package's FMUs, the components of `replacements` replaced, from `cache` (unpacked
    /// into it where it has them not), loaded through a run folder under `dir`; without a cache
    /// as [`Unpacked::new`].
    pub fn cached(
        path: &Path,
        replacements: &[crate::replace::Replacement],
        dir: &Path,
        cache: Option<&Cache>,
    ) -> Result<Unpacked, Error> {
        let mut package = Package::open_replaced(path, replacements)?;
        let limit = crate::unpack::MAX_UNPACKED_BYTES;
        Self::of(&mut package, path, dir, limit, cache)
    }

    fn of(
        package: &mut Package,
        path: &Path,
        dir: &Path,
        limit: u64,
        cache: Option<&Cache>,
    ) -> Result<Unpacked, Error> {
        let folder = RunFolder::new(dir)?;
        let mut budget = crate::unpack::Budget::new(limit);
        // each archive once (components may share one), in the package's order
        // (source, the first component's name, the origin errors name)
        let mut sources: Vec<(String, String, String)> = Vec::new();
        for c in &package.ssd.components {
            if !sources.iter().any(|(source, ..)| *source == c.source) {
                let origin = package.origin(c);
                sources.push((c.source.clone(), c.name.clone(), origin));
            }
        }
        let mut fmus = BTreeMap::new();
        let mut entries = Vec::new();
        match cache {
            None => {
                for (source, name, origin) in sources {
                    let fmu = std::io::Cursor::new(package.read(&source)?);
                    let (import, md) = import_fmu(fmu, &name, folder.path(), &origin, &mut budget)?;
                    fmus.insert(source, (std::sync::Arc::new(import), md));
                }
            }
            Some(cache) => {
                let archives = sources
                    .iter()
                    .map(|(source, ..)| package.read(source))
                    .collect::<Result<Vec<_>, _>>()?;
                // the entries found intact looked up (each file hashed again) and imported on
                // every core; then, in the package's order, the others unpacked and imported
                // and the budget spent (what is left of it named in a refusal)
                let jobs: Vec<_> = sources.iter().zip(&archives).collect();
                let found = on_every_core(&jobs, |((_, name, origin), archive)| {
                    let Some(entry) = cache.intact(archive)? else {
                        return Ok(None);
                    };
                    let loaded = import_cached(&entry, name, folder.path(), origin)?;
                    Ok::<_, Error>(Some((entry, loaded)))
                });
                for (((source, name, origin), archive), found) in jobs.into_iter().zip(found) {
                    let (entry, (import, md)) = match found? {
                        Some((entry, loaded)) => {
                            budget.spend(entry.bytes(), origin)?;
                            (entry, loaded)
                        }
                        None => {
                            let entry = cache.fmu(archive, origin, &mut budget)?;
                            let loaded = import_cached(&entry, name, folder.path(), origin)?;
                            (entry, loaded)
                        }
                    };
                    entries.push(entry);
                    fmus.insert(source.clone(), (std::sync::Arc::new(import), md));
                }
            }
        }
        Ok(Unpacked {
            package: path.to_owned(),
            fmus,
            _entries: entries,
            fits: std::sync::Mutex::default(),
            folder,
        })
    }

    /// The folder the FMUs are unpacked in.
    pub fn folder(&self) -> &Path {
        self.folder.path()
    }
}

/// `work` on each of `items`, on as many threads as cores (the caller's one of them); the
/// results in the items' order.
fn on_every_core<T: Sync, R: Send>(items: &[T], work: impl Fn(&T) -> R + Sync) -> Vec<R> {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let threads = cores.min(items.len()).max(1);
    let next = std::sync::atomic::AtomicUsize::new(0);
    let take = || {
        let mut done = Vec::new();
        loop {
            let i = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
            let Some(item) = items.get(i) else {
                return done;
            };
            done.push((i, work(item)));
        }
    };
    let mut done: Vec<(usize, R)> = std::thread::scope(|scope| {
        // a thread the system refuses leaves its share to the others, the caller's at least
        let others: Vec<_> = (1..threads)
            .filter_map(|_| std::thread::Builder::new().spawn_scoped(scope, take).ok())
            .collect();
        let mut done = take();
        for other in others {
            // a panic in a thread is the caller's, as it would be without threads
            done.extend(
                other
                    .join()
                    .unwrap_or_else(|p| std::panic::resume_unwind(p)),
            );
        }
        done
    });
    done.sort_by_key(|(i, _)| *i);
    done.into_iter().map(|(_, r)| r).collect()
}

/// 1e8 steps: hours of wall time for the tunnel system; a run beyond is more likely a step typed
/// wrong (1e-12 for 1e-4) than meant.
pub const DEFAULT_MAX_STEPS: u64 = 100_000_000;

/// What a finished run reports.
#[derive(Debug)]
pub struct Summary {
    pub system: String,
    pub steps: usize,
    pub stop_time: f64,
    pub wall_seconds: f64,
    /// (name, value, unit) of the quantities a summary shows.
    pub final_values: Vec<(String, f64, String)>,
    /// Per component, the seconds spent in its calls while stepping (zero unless
    /// [`Options::time_units`]): its steps, its outputs read (where a unit with direct
    /// feedthrough computes) and its inputs set.
    pub unit_seconds: Vec<(String, f64)>,
    /// Where a unit ended the run before the stop time (then `stop_time` is that instant).
    pub ended: Option<Ended>,
}

/// A run a unit ended before its stop time, the FMI way: its step returned fmi2Discard with
/// fmi2Terminated true (the body touched a surface). The observers' last point is that
/// instant: the ending unit's outputs there, every other unit's as at the communication point
/// before (as last read), so nothing of the run is lost.
#[derive(Clone, Debug, PartialEq)]
pub struct Ended {
    pub component: String,
    /// fmi2LastSuccessfulTime: the instant the unit ended the run at [s].
    pub time: f64,
    /// What the unit logged with its fmi2Discard.
    pub reason: String,
    /// The ending unit's Real outputs at that instant, as (`component.variable`, value).
    pub outputs: Vec<(String, f64)>,
}

impl std::fmt::Display for Ended {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.reason.as_str() {
            "" => write!(
                f,
                "{} ended the run at t = {} s",
                self.component,
                number(self.time)
            ),
            reason => write!(f, "{} ended the run: {reason}", self.component),
        }
    }
}

pub(crate) struct Component {
    pub(crate) name: String,
    pub(crate) md: ModelDescription,
    pub(crate) instance: Slave,
    /// Keeps the unpacked FMU (and its library) alive as long as the instance.
    _import: std::sync::Arc<Fmi2Import>,
    pub(crate) outputs: Vec<u32>,
    /// Steps every `rate` base steps, by `rate` base steps; its outputs are held in between.
    pub(crate) rate: usize,
    /// Seconds spent in its calls (with [`Options::time_units`]).
    seconds: f64,
}

/// Values flowing from one component's outputs to another's inputs.
pub(crate) struct Link {
    from: usize,
    to: usize,
    from_vrs: Vec<u32>,
    to_vrs: Vec<u32>,
    /// Each input's `(a, b)` of `a * x + b`, where a connection converts units.
    scales: Option<Vec<(f64, f64)>>,
    /// What it has read, sent, may skip and must send again.
    pub(crate) transfer: Transfer,
}

pub(crate) fn set_value(c: &mut Component, variable: &str, value: &Value) -> Result<(), String> {
    let v =
        c.md.variable(variable)
            .ok_or_else(|| no_variable(&c.name, variable, &c.md))?;
    let vr = v.value_reference;
    let slave = &mut c.instance;
    let result = match value {
        Value::Real(x) => slave.set_real(&[vr], &[*x]),
        Value::Integer(x) => slave.set_integer(&[vr], &[*x]),
        Value::Boolean(x) => slave.set_boolean(&[vr], &[*x]),
        Value::String(x) => slave.set_string(
            &[vr],
            &[std::ffi::CString::new(x.as_str()).map_err(|e| e.to_string())?],
        ),
    };
    slave
        .check(result, &format!("setting {}.{variable}", c.name))
        .map(|_| ())
}

fn not_loadable(origin: &str, e: impl std::fmt::Display) -> Error {
    Error::Package(format!("{origin} is not a loadable FMU ({e})"))
}

/// Imports an FMU through its own temporary folder under `dir`, named after `name`, which
/// `fill` fills with the FMU's files, returning its model description's text; `origin` names
/// it in errors. The importer removes the folder when done with it.
fn import_in(
    name: &str,
    dir: &Path,
    origin: &str,
    fill: impl FnOnce(&Path) -> Result<String, Error>,
) -> Result<(Fmi2Import, ModelDescription), Error> {
    let folder = tempfile::Builder::new()
        .prefix(&format!("{name}-"))
        .tempdir_in(dir)
        .map_err(|e| crate::unpack::cannot_unpack(origin, dir, e))?;
    let xml = fill(folder.path())?;
    let md =
        vifs_modeldescription::parse(&xml).map_err(|e| Error::Package(format!("{origin}: {e}")))?;
    let import =
        <Fmi2Import as FmiImport>::new(folder, &xml).map_err(|e| not_loadable(origin, e))?;
    Ok((import, md))
}

/// Imports the FMU unpacked in the cache entry `entry` through a folder of links to the
/// entry's files ([`import_in`]: the links go, the entry stays).
fn import_cached(
    entry: &crate::cache::Entry,
    name: &str,
    dir: &Path,
    origin: &str,
) -> Result<(Fmi2Import, ModelDescription), Error> {
    import_in(name, dir, origin, |folder| {
        crate::cache::link_files(entry, folder)?;
        crate::cache::model_description(entry, origin)
    })
}

/// Unpacks the FMU archive `fmu` (within `budget`, which it spends) into its own temporary
/// folder under `dir`, named after `name`, and imports it; `origin` names it in errors.
pub fn import_fmu<R: std::io::Read + std::io::Seek>(
    fmu: R,
    name: &str,
    dir: &Path,
    origin: &str,
    budget: &mut crate::unpack::Budget,
) -> Result<(Fmi2Import, ModelDescription), Error> {
    let mut archive = zip::ZipArchive::new(fmu).map_err(|e| not_loadable(origin, e))?;
    import_in(name, dir, origin, |folder| {
        crate::unpack::extract(&mut archive, folder, origin, budget)?;
        crate::unpack::zip_text(&mut archive, "modelDescription.xml", origin)
    })
}

/// Instantiates every component from `unpacked`.
fn load(unpacked: &Unpacked, package: &Package) -> Result<Vec<Component>, String> {
    let mut components = Vec::new();
    for c in &package.ssd.components {
        let (import, md) = unpacked
            .fmus
            .get(&c.source)
            .cloned()
            .ok_or_else(|| format!("{}: {} was not unpacked", c.name, c.source))?;
        let instance = Slave::instantiate(&import, &c.name)
            .map_err(|e| format!("{}: cannot instantiate {} ({e})", c.name, c.source))?;
        let outputs = md
            .variables
            .iter()
            .filter(|v| v.causality == Causality::Output && v.ty == VarType::Real)
            .map(|v| v.value_reference)
            .collect();
        components.push(Component {
            name: c.name.clone(),
            md,
            instance,
            _import: import,
            outputs,
            rate: 1,
            seconds: 0.0,
        });
    }
    Ok(components)
}

/// Each component's rate: the package's, then `--rate component=n`. A text that is none is an
/// [`Error::Experiment`], a component the system lacks an [`Error::UnknownName`].
fn rates(ssd: &crate::ssp::Ssd, options: &Options) -> Result<Vec<usize>, Error> {
    let names: Vec<&str> = ssd.components.iter().map(|c| c.name.as_str()).collect();
    let mut rates = vec![1; names.len()];
    let given = ssd
        .rates
        .iter()
        .map(|(c, n)| (c.clone(), *n, "the package's rate"));
    let mut parsed = Vec::new();
    for text in &options.rates {
        let (c, n) = text
            .split_once('=')
            .ok_or_else(|| Error::Experiment(format!("--rate {text}: expected component=n")))?;
        let n = n.parse::<usize>().ok().filter(|&n| n >= 1).ok_or_else(|| {
            Error::Experiment(format!(
                "--rate {text}: n must be a whole number of steps, 1 or more"
            ))
        })?;
        parsed.push((c.to_owned(), n, "--rate"));
    }
    for (component, n, origin) in given.chain(parsed) {
        let i = names.iter().position(|&c| c == component).ok_or_else(|| {
            Error::UnknownName(format!(
                "{origin} {component}={n}: {}",
                no_component(&component, names.iter().copied())
            ))
        })?;
        rates[i] = n;
    }
    Ok(rates)
}

/// Refuses a rate beyond the run's steps: the component's first step (n base steps from the
/// start) would go past the stop time.
fn rates_within(components: &[Component], rates: &[usize], steps: usize) -> Result<(), Error> {
    match components.iter().zip(rates).find(|(_, n)| **n > steps) {
        Some((c, n)) => Err(Error::Experiment(format!(
            "the rate {0}={n} (the package's or --rate's) is more than the run's {steps} steps: \
             {0} steps {n} base steps at a time, past the stop time; give --rate {0}={steps} or \
             less, or a longer run",
            c.name
        ))),
        None => Ok(()),
    }
}

/// One connection, resolved to value references.
struct Connection {
    from: usize,
    to: usize,
    source: u32,
    target: u32,
    name: String,
    /// `(a, b)`: the target gets `a * x + b` of the source's x (their units differ by a factor
    /// or an offset, [`crate::replace::conversion`]).
    scale: Option<(f64, f64)>,
}

fn connections(ssd: &Ssd, components: &[Component]) -> Result<Vec<Connection>, String> {
    let index = |name: &str| {
        components
            .iter()
            .position(|c| c.name == name)
            .ok_or_else(|| format!("a connection names an unknown component {name}"))
    };
    let mut connections = Vec::new();
    for k in &ssd.connections {
        let (from, to) = (index(&k.start_element)?, index(&k.end_element)?);
        let (a, b) = (&components[from].md, &components[to].md);
        let source = a
            .variable(&k.start_connector)
            .ok_or_else(|| format!("{} has no variable {}", k.start_element, k.start_connector))?;
        let target = b
            .variable(&k.end_connector)
            .ok_or_else(|| format!("{} has no variable {}", k.end_element, k.end_connector))?;
        let name = format!(
            "{}.{} -> {}.{}",
            k.start_element, k.start_connector, k.end_element, k.end_connector
        );
        if source.ty != VarType::Real || target.ty != VarType::Real {
            return Err(format!(
                "connection {name}: only Real connections are supported, got {} -> {}",
                source.ty, target.ty
            ));
        }
        let scale = crate::replace::conversion(a, source, b, target)
            .map_err(|e| format!("connection {name}: {e}"))?;
        if target.causality != Causality::Input {
            return Err(format!(
                "connection {name} ends at {}, not an input",
                crate::format::a(target.causality)
            ));
        }
        connections.push(Connection {
            from,
            to,
            source: source.value_reference,
            target: target.value_reference,
            name,
            scale,
        });
    }
    Ok(connections)
}

/// Whether output `output` of a unit depends directly on its input `input`, by the unit's
/// ModelStructure/Outputs; an output without a `dependencies` attribute depends on every input
/// (FMI 2.0, section 2.2.8).
fn feeds_through(md: &ModelDescription, input: u32, output: u32) -> bool {
    // ModelStructure indices count ModelVariables from 1
    let index = |vr| {
        md.variables
            .iter()
            .position(|v| v.value_reference == vr)
            .map(|i| i + 1)
    };
    let unknown = md.outputs.iter().find(|u| Some(u.index) == index(output));
    match unknown.and_then(|u| u.dependencies.as_ref()) {
        Some(dependencies) => index(input).is_some_and(|i| dependencies.contains(&i)),
        None => true,
    }
}

/// Each connection's depth in the direct-feedthrough graph, where `feeds(a, b)` says connection
/// `b` carries an output that depends directly on the input `a` sets: 0 for one that depends on
/// none, else one more than the deepest it depends on. Kahn's algorithm; what is left when no
/// connection is free is an algebraic loop.
fn depths(
    connections: &[Connection],
    feeds: impl Fn(&Connection, &Connection) -> bool,
) -> Result<Vec<usize>, String> {
    let n = connections.len();
    let mut after: Vec<Vec<usize>> = vec![Vec::new(); n];
    let mut waiting = vec![0usize; n];
    for (i, a) in connections.iter().enumerate() {
        for (j, b) in connections.iter().enumerate() {
            if feeds(a, b) {
                after[i].push(j);
                waiting[j] += 1;
            }
        }
    }
    let mut depth = vec![0; n];
    let mut free: Vec<usize> = (0..n).filter(|&i| waiting[i] == 0).collect();
    let mut done = 0;
    while let Some(i) = free.pop() {
        done += 1;
        for &j in &after[i] {
            depth[j] = depth[j].max(depth[i] + 1);
            waiting[j] -= 1;
            if waiting[j] == 0 {
                free.push(j);
            }
        }
    }
    if done < n {
        let looped: Vec<&str> = (0..n)
            .filter(|&i| waiting[i] > 0)
            .map(|i| connections[i].name.as_str())
            .collect();
        return Err(format!(
            "algebraic loop: these connections feed each other through direct feedthrough \
             (ModelStructure dependencies), and the master does not iterate: {}",
            looped.join(", ")
        ));
    }
    Ok(depth)
}

/// The order to apply groups of connections in, each group `(source, destination)` after every
/// group in `before[group]` (those setting an input its outputs depend on). A unit recomputes all
/// its outputs when one is read after an input was set, so of the groups free to go, the first
/// (in their given order) whose read costs no extra computation goes next: its source is settled
/// (no group still to set one of its inputs), up to date (no input set since it last computed)
/// or read for the last time; failing that, one that another group waits for, so that a read no
/// other waits for waits till it is cheap. Reading Aerodynamics' added inertia for the wings
/// before the body set its air velocity cost a second sum over the blade elements each step; the
/// sensors' gyro read for the controller before the body set the sensors' inputs, a second
/// reading of every sensor (the same noise drawn again).
fn schedule(ends: &[(usize, usize)], before: &[Vec<usize>], components: usize) -> Vec<usize> {
    let (mut to_set, mut to_read) = (vec![0usize; components], vec![0usize; components]);
    for &(from, to) in ends {
        to_read[from] += 1;
        to_set[to] += 1;
    }
    let mut stale = vec![true; components];
    let mut done = vec![false; ends.len()];
    let mut order = Vec::with_capacity(ends.len());
    while order.len() < ends.len() {
        let free = |g: &usize| !done[*g] && before[*g].iter().all(|&b| done[b]);
        let cheap = |g: &usize| {
            let from = ends[*g].0;
            to_set[from] == 0 || !stale[from] || to_read[from] == 1
        };
        let awaited = |g: &usize| (0..ends.len()).any(|h| !done[h] && before[h].contains(g));
        let next = (0..ends.len())
            .filter(|g| free(g) && cheap(g))
            .chain((0..ends.len()).filter(|g| free(g) && awaited(g)))
            .chain((0..ends.len()).filter(free))
            .next()
            .expect("the groups are ordered by depth, so one is always free");
        let (from, to) = ends[next];
        stale[from] = false;
        stale[to] = true;
        to_set[to] -= 1;
        to_read[from] -= 1;
        done[next] = true;
        order.push(next);
    }
    order
}

/// Per component, the value references of the inputs it does not read with its resolved
/// parameters ([`ModelDescription::unread_inputs`]).
fn unread(resolved: &System) -> Vec<Vec<u32>> {
    resolved
        .components
        .iter()
        .map(|c| {
            let value = |parameter: &str| match c.value(parameter) {
                Some(Value::Boolean(b)) => Some(b),
                _ => None,
            };
            c.md.unread_inputs(value)
                .iter()
                .map(|v| v.value_reference)
                .collect()
        })
        .collect()
}

/// The connections grouped per (depth, destination, source) into links, in the order of
/// [`schedule`].
/// A link interpolates (sends derivatives) only from a source that steps every base step: a slower
/// one's outputs are held, so a ramp between its points would be made up.
/// A connection into an input its unit does not read with the parameters it is given
/// ([`ModelDescription::unread_inputs`]: the controller's true state while it flies on its
/// sensors) is left out: it would cost a get and a set every step for nothing. Its parameter is
/// fixed, so what is unread at the start stays so.
fn links(
    resolved: &System,
    components: &[Component],
    unread: &[Vec<u32>],
) -> Result<Vec<Link>, String> {
    let mut connections = connections(resolved.ssd(), components)?;
    connections.retain(|k| !unread[k.to].contains(&k.target));
    let feeds = |a: &Connection, b: &Connection| {
        a.to == b.from && feeds_through(&components[a.to].md, a.target, b.source)
    };
    let depths = depths(&connections, feeds)?;
    let mut grouped: BTreeMap<(usize, usize, usize), Vec<usize>> = BTreeMap::new();
    for (i, depth) in depths.into_iter().enumerate() {
        let k = &connections[i];
        grouped.entry((depth, k.to, k.from)).or_default().push(i);
    }
    let groups: Vec<((usize, usize), Vec<usize>)> = grouped
        .into_iter()
        .map(|((_, to, from), members)| ((from, to), members))
        .collect();
    let before: Vec<Vec<usize>> = groups
        .iter()
        .map(|(_, members)| {
            (0..groups.len())
                .filter(|&a| {
                    groups[a].1.iter().any(|&i| {
                        members
                            .iter()
                            .any(|&j| feeds(&connections[i], &connections[j]))
                    })
                })
                .collect()
        })
        .collect();
    let ends: Vec<(usize, usize)> = groups.iter().map(|(ends, _)| *ends).collect();
    Ok(schedule(&ends, &before, components.len())
        .into_iter()
        .map(|g| {
            let ((from, to), members) = &groups[g];
            let (from, to) = (*from, *to);
            let from_vrs: Vec<u32> = members.iter().map(|&i| connections[i].source).collect();
            let to_vrs: Vec<u32> = members.iter().map(|&i| connections[i].target).collect();
            let scales: Vec<(f64, f64)> = members
                .iter()
                .map(|&i| connections[i].scale.unwrap_or((1.0, 0.0)))
                .collect();
            let scales = members
                .iter()
                .any(|&i| connections[i].scale.is_some())
                .then_some(scales);
            let md = &components[to].md;
            let interpolated = components[from].rate == 1
                && md.can_interpolate_inputs()
                && to_vrs.iter().all(|&vr| {
                    md.variables.iter().any(|v| {
                        v.value_reference == vr && v.variability == Variability::Continuous
                    })
                });
            Link {
                from,
                to,
                transfer: Transfer::new(from_vrs.len(), interpolated),
                from_vrs,
                to_vrs,
                scales,
            }
        })
        .collect())
}

/// Whether a multiple of `period` lies in `[k, k + window)`: whether a component whose point k
/// is and whose next point is `window` base steps later is needed before then by one that looks
/// every `period` base steps.
fn due(k: usize, period: usize, window: usize) -> bool {
    // most components look every base step: no division on the hot path
    period == 1 || k.div_ceil(period) * period < k + window
}

/// Whether base step `k` is a point of a component stepping every `rate` base steps.
fn at_point(k: usize, rate: usize) -> bool {
    rate == 1 || k.is_multiple_of(rate)
}

/// Where a run is: the base step k and the base step size h; `None` in initialization, where
/// every value flows.
#[derive(Clone, Copy)]
struct Point {
    k: usize,
    h: f64,
    /// Send input derivatives (not with `--hold-inputs`).
    derivatives: bool,
}

/// Times `call` into `seconds` if asked to.
fn timed<T>(seconds: Option<&mut f64>, call: impl FnOnce() -> T) -> T {
    match seconds {
        Some(s) => {
            let start = Instant::now();
            let result = call();
            *s += start.elapsed().as_secs_f64();
            result
        }
        None => call(),
    }
}

/// Sets inputs from their sources' outputs, in the order of [`links`]. A source is read at its own
/// communication points, when a destination steps before its next one; a destination is set at
/// its own points (so a slower unit's outputs are held between its steps, and its inputs wait
/// for its next step). An interpolating destination also gets each input's first derivative,
/// the difference from its last point over its step (set after the value, which clears it).
fn exchange(
    components: &mut [Component],
    links: &mut [Link],
    point: Option<Point>,
    time_units: bool,
) -> Result<(), String> {
    // a failure before the first point is the unit's refusal of its values (a body that starts
    // in a wall), which the unit reports when it builds its model from them
    let (get, set) = match point {
        None => (
            "initialization (fmi2GetReal)",
            "initialization (fmi2SetReal)",
        ),
        Some(_) => ("fmi2GetReal", "fmi2SetReal"),
    };
    for link in links.iter_mut() {
        let (rate_from, rate_to) = (components[link.from].rate, components[link.to].rate);
        let at = |rate: usize| point.is_none_or(|p| at_point(p.k, rate));
        if point.is_none() {
            link.transfer.forget();
        }
        if at(rate_from) && point.is_none_or(|p| due(p.k, rate_to, rate_from)) {
            // the fields are borrowed apart so the hot path clones no names
            let Component {
                instance, seconds, ..
            } = &mut components[link.from];
            let (from_vrs, scales) = (&link.from_vrs, &link.scales);
            link.transfer.read(|buffer| {
                let result = timed(time_units.then_some(seconds), || {
                    instance.get_real(from_vrs, buffer)
                });
                instance.check(result, get)?;
                for (x, (a, b)) in buffer.iter_mut().zip(scales.iter().flatten()) {
                    *x = a * *x + b;
                }
                Ok::<(), String>(())
            })?;
        }
        if !(at(rate_to) && link.transfer.due()) {
            continue;
        }
        let Component {
            instance, seconds, ..
        } = &mut components[link.to];
        let mut seconds = time_units.then_some(seconds);
        let result = timed(seconds.as_deref_mut(), || {
            instance.set_real(&link.to_vrs, link.transfer.values())
        });
        instance.check(result, set)?;
        link.transfer.set();
        let Some(p) = point.filter(|p| p.derivatives) else {
            continue;
        };
        if let Some(derivatives) = link.transfer.derivatives(p.h * rate_to as f64) {
            let result = timed(seconds, || {
                instance.set_real_input_derivatives(&link.to_vrs, 1, derivatives)
            });
            instance.check(result, "fmi2SetRealInputDerivatives")?;
        }
    }
    Ok(())
}

/// Steps the components whose point k is, each by its rate (the last step of a slow one ends at
/// the stop time). A component that ends the run within its step stops the stepping: its
/// index and the time it reached.
fn step_all(
    components: &mut [Component],
    experiment: &Experiment,
    k: usize,
    time_units: bool,
) -> Result<Option<(usize, f64)>, Error> {
    let time = experiment.start + k as f64 * experiment.step;
    for (i, c) in components.iter_mut().enumerate() {
        if !at_point(k, c.rate) {
            continue;
        }
        let steps = c.rate.min(experiment.steps - k);
        let step = steps as f64 * experiment.step;
        let Component {
            instance, seconds, ..
        } = c;
        let result = timed(time_units.then_some(seconds), || {
            instance.do_step(time, step)
        });
        match result {
            Ok(_) => {}
            Err(fmi::fmi2::Fmi2Error::Discard) if let Some(reached) = c.instance.ended() => {
                return Ok(Some((i, reached)));
            }
            Err(e) => {
                return Err(Error::Step {
                    component: c.name.clone(),
                    time,
                    status: format!("{e:?}"),
                    reason: c.instance.reason(),
                });
            }
        }
    }
    Ok(None)
}

/// What watches a run as it steps: the recorder writing the results, a sweep's metrics. Each
/// gets every communication point's outputs when they are computed; nothing is kept unless an
/// observer keeps it. An observer's error stops the run and is its failure, of the kind the
/// observer gives it (a file it cannot write an [`Error::Io`], a name the system lacks an
/// [`Error::UnknownName`], [`Error::Observer`] for what is the observer's own).
pub trait Observer {
    /// Once the system is initialised, before [`Observer::start`]: reads what the observer needs
    /// of it, a Real variable by `component.variable` (a parameter such as body.mass).
    fn initial(&mut self, _read: &mut dyn FnMut(&str) -> Result<f64, Error>) -> Result<(), Error> {
        Ok(())
    }
    /// Before the first point: the names (`component.variable`) of the values of each point.
    fn start(&mut self, columns: &[String]) -> Result<(), Error>;
    /// How often it looks: at every n-th communication point (from the first). The master reads
    /// the outputs only at points some observer looks at.
    fn every(&self) -> usize {
        1
    }
    /// After [`Observer::start`]: the columns it reads, by index (`None`: all of them). The
    /// master reads the outputs only of the units some observer reads (and every unit's at the
    /// last point); the other values of a row are those last read.
    fn reads(&self) -> Option<Vec<usize>> {
        None
    }
    /// At each communication point it looks at: the time and the outputs, in the order of the
    /// columns.
    fn observe(&mut self, time: f64, values: &[f64]) -> Result<(), Error>;
    /// After the last point, or after a failure (a recorder keeps what it has).
    fn finish(&mut self) -> Result<(), Error> {
        Ok(())
    }
}

/// The fixed-step grid of a run.
#[derive(Clone, Copy, Debug)]
pub struct Experiment {
    pub start: f64,
    pub stop: f64,
    pub step: f64,
    pub steps: usize,
}

impl Experiment {
    /// The package's default experiment under the options' stop time and step, checked.
    pub fn of(ssd: &crate::ssp::Ssd, options: &Options) -> Result<Experiment, Error> {
        let start = ssd.start_time;
        let stop = options
            .stop_time
            .or(ssd.stop_time)
            .ok_or_else(|| Error::Experiment("no stop time: give --stop-time".into()))?;
        let step = options
            .step
            .or(ssd.step)
            .ok_or_else(|| Error::Experiment("no step size: give --step".into()))?;
        let (start_s, stop_s, step_s) = (number(start), number(stop), number(step));
        if !(step > 0.0 && step.is_finite() && stop > start && stop.is_finite()) {
            return Err(Error::Experiment(format!(
                "need a positive step and a finite stop time after the start ({start_s} s), got step {step_s} s, stop {stop_s} s"
            )));
        }
        let max_steps = options.max_steps.unwrap_or(DEFAULT_MAX_STEPS);
        let exact_steps = ((stop - start) / step).round();
        if exact_steps > max_steps as f64 {
            return Err(Error::Experiment(format!(
                "{} steps of {step_s} s from {start_s} s to {stop_s} s are more than the {} allowed: give a larger step, or --max-steps",
                number(exact_steps),
                max_steps
            )));
        }
        let steps = exact_steps as usize;
        if ((start + steps as f64 * step) - stop).abs() > 1e-9 * stop.abs().max(step) || steps == 0
        {
            return Err(Error::Experiment(format!(
                "the step {step_s} s does not divide the run from {start_s} s to {stop_s} s"
            )));
        }
        Ok(Experiment {
            start,
            stop,
            step,
            steps,
        })
    }
}

/// A package's FMUs, instantiated, parameterised and initialised, wired by their connections.
pub(crate) struct Running {
    pub(crate) components: Vec<Component>,
    pub(crate) links: Vec<Link>,
    /// `component.variable` of every Real output, in the order the observers get them.
    pub(crate) columns: Vec<String>,
    /// Per component, its outputs as last read (a slower one's held between its points).
    pub(crate) buffers: Vec<Vec<f64>>,
    /// Every output at the last point reached where they were read, in the order of the columns.
    pub(crate) last: Vec<f64>,
    /// Per component, whether an observer reads its outputs ([`Observer::reads`]).
    pub(crate) observed: Vec<bool>,
    /// Per component, the inputs it does not read with the values it was wired for, which the
    /// links leave out ([`unread`]).
    unread: Vec<Vec<u32>>,
    /// The FMUs the components are instances of; dropped after them.
    _unpacked: std::sync::Arc<Unpacked>,
}

/// Where runs make their folders unless told: the cache's own folder for them
/// ([`Cache::runs`]) where there is a cache, else the system's temporary folder.
pub(crate) fn run_folders(cache: Option<&Cache>) -> PathBuf {
    cache
        .and_then(Cache::runs)
        .unwrap_or_else(std::env::temp_dir)
}

/// The package's FMUs: those of the options, else unpacked for this run.
pub(crate) fn unpacked(
    path: &Path,
    package: &mut Package,
    options: &Options,
) -> Result<std::sync::Arc<Unpacked>, Error> {
    match &options.unpacked {
        Some(u) => Ok(u.clone()),
        None => {
            let limit = crate::unpack::MAX_UNPACKED_BYTES;
            let cache = Cache::unless(options.no_cache);
            let dir = (options.unpack_dir.clone()).unwrap_or_else(|| run_folders(cache.as_ref()));
            Ok(std::sync::Arc::new(Unpacked::of(
                package,
                path,
                &dir,
                limit,
                cache.as_ref(),
            )?))
        }
    }
}

/// The package resolved under the options ([`crate::system`]), its model descriptions those of
/// the unpacked FMUs.
fn resolve(package: Package, unpacked: &Unpacked, options: &Options) -> Result<System, Error> {
    let mds = package
        .ssd
        .components
        .iter()
        .map(|c| {
            unpacked
                .fmus
                .get(&c.source)
                .map(|(_, md)| md.clone())
                .ok_or_else(|| format!("{}: {} was not unpacked", c.name, c.source))
        })
        .collect::<Result<_, _>>()
        .map_err(Error::Package)?;
    let choice = Choice {
        parameter_set: options.parameter_set.clone(),
        assignments: options.assignments.clone(),
        replacements: options.replacements.clone(),
    };
    let mut fits = unpacked.fits.lock().unwrap_or_else(|e| e.into_inner());
    System::resolve_fitted(package, mds, &choice, &mut fits)
}

impl Running {
    /// The system's components instantiated from `unpacked` at their rates, and their links;
    /// not yet initialised ([`Running::initialise`]).
    pub(crate) fn new(
        resolved: &System,
        unpacked: std::sync::Arc<Unpacked>,
        options: &Options,
        experiment: &Experiment,
    ) -> Result<Running, Error> {
        let mut components = load(&unpacked, &resolved.package).map_err(Error::Unit)?;
        let rates = rates(resolved.ssd(), options)?;
        rates_within(&components, &rates, experiment.steps)?;
        for (c, rate) in components.iter_mut().zip(rates) {
            c.rate = rate;
        }
        let unread = unread(resolved);
        let links = links(resolved, &components, &unread).map_err(Error::Package)?;
        let columns: Vec<String> = components
            .iter()
            .flat_map(|c| {
                c.md.variables
                    .iter()
                    .filter(|v| v.causality == Causality::Output && v.ty == VarType::Real)
                    .map(move |v| format!("{}.{}", c.name, v.name))
            })
            .collect();
        let buffers = components
            .iter()
            .map(|c| vec![0.0; c.outputs.len()])
            .collect();
        Ok(Running {
            observed: vec![true; components.len()],
            components,
            links,
            last: Vec::with_capacity(columns.len()),
            columns,
            buffers,
            unread,
            _unpacked: unpacked,
        })
    }

    /// Whether the links were made for the inputs `resolved`'s values leave unread (a Boolean
    /// such as `controller.use_ground_truth` changes them): else the system must be wired anew.
    pub(crate) fn wired_for(&self, resolved: &System) -> bool {
        unread(resolved) == self.unread
    }

    /// Gives each component its values of `resolved` (instantiated, or reset) and initialises
    /// them for `experiment`, the initial values flowing along the connections.
    pub(crate) fn initialise(
        &mut self,
        resolved: &System,
        experiment: &Experiment,
    ) -> Result<(), Error> {
        let (start, stop) = (experiment.start, experiment.stop);
        for (c, given) in self.components.iter_mut().zip(&resolved.components) {
            for (variable, value) in given.given() {
                set_value(c, variable, value).map_err(Error::Parameter)?;
            }
            let result = c.instance.enter_initialization_mode(start, stop);
            c.instance
                .check(result, "initialization")
                .map_err(Error::Unit)?;
        }
        // Initial values flow along the connections before the run starts (in initialization
        // mode inputs may be set and outputs read); twice, so values pass loops that run against
        // the order.
        for _ in 0..2 {
            exchange(&mut self.components, &mut self.links, None, false).map_err(Error::Unit)?;
        }
        for c in self.components.iter_mut() {
            let result = c.instance.exit_initialization_mode();
            c.instance
                .check(result, "initialization")
                .map_err(Error::Unit)?;
        }
        Ok(())
    }

    /// Every unit back to its instantiated state (`fmi2Reset`), and the master's buffers as a
    /// new instantiation has them: ready for [`Running::initialise`] with other values, the
    /// units loaded and instantiated once.
    pub(crate) fn reset(&mut self) -> Result<(), Error> {
        for c in self.components.iter_mut() {
            let result = c.instance.reset();
            c.instance.check(result, "fmi2Reset").map_err(Error::Unit)?;
            c.seconds = 0.0;
        }
        for buffer in &mut self.buffers {
            buffer.fill(0.0);
        }
        for link in &mut self.links {
            link.transfer.forget();
        }
        self.last.clear();
        Ok(())
    }

    /// The present value of a Real variable, by `component.variable`: a name the system lacks
    /// is an [`Error::UnknownName`], a unit failing to give it an [`Error::Unit`].
    fn real(&mut self, name: &str) -> Result<f64, Error> {
        let unknown = |what: String| Error::UnknownName(format!("{name}: {what}"));
        let (component, variable) = name
            .split_once('.')
            .ok_or_else(|| unknown("expected component.variable".into()))?;
        let c = self
            .components
            .iter_mut()
            .find(|c| c.name == component)
            .ok_or_else(|| unknown(format!("the system has no component {component}")))?;
        let v =
            c.md.variable(variable)
                .filter(|v| v.ty == VarType::Real)
                .ok_or_else(|| unknown(format!("{component} has no Real variable {variable}")))?;
        let mut value = [0.0];
        let result = c.instance.get_real(&[v.value_reference], &mut value);
        c.instance
            .check(result, "fmi2GetReal")
            .map_err(Error::Unit)?;
        Ok(value[0])
    }

    /// Reads the outputs of the components whose point k is and that `needed` says are needed
    /// before their next point into their buffers, then every buffer into `row` (in the order of
    /// the columns): a slower component's outputs are those of its last point.
    fn read_outputs(
        &mut self,
        k: usize,
        needed: impl Fn(usize, bool) -> bool,
        time_units: bool,
    ) -> Result<(), String> {
        let row = &mut self.last;
        row.clear();
        let components = self.components.iter_mut().zip(&self.observed);
        for ((c, &observed), out) in components.zip(self.buffers.iter_mut()) {
            if at_point(k, c.rate) && needed(c.rate, observed) {
                let Component {
                    instance, seconds, ..
                } = c;
                let result = timed(time_units.then_some(seconds), || {
                    instance.get_real(&c.outputs, out)
                });
                c.instance.check(result, "fmi2GetReal")?;
            }
            row.extend_from_slice(out);
        }
        Ok(())
    }

    /// Which components' outputs the observers read ([`Observer::reads`]).
    fn read_by(&mut self, observers: &[&mut dyn Observer]) {
        let mut read = vec![false; self.columns.len()];
        for o in observers {
            match o.reads() {
                Some(columns) => {
                    for i in columns {
                        if let Some(r) = read.get_mut(i) {
                            *r = true;
                        }
                    }
                }
                None => read.fill(true),
            }
        }
        let mut at = 0;
        for (observed, out) in self.observed.iter_mut().zip(&self.buffers) {
            *observed = read[at..at + out.len()].contains(&true);
            at += out.len();
        }
    }

    /// Steps from the start to the stop time, or to where a unit ends the run (then that,
    /// with the steps begun); each observer sees the points it looks at (and the instant a unit
    /// ended the run at), and [`Running::last`] holds the outputs at the last point reached.
    fn run(
        &mut self,
        experiment: &Experiment,
        options: &Options,
        observers: &mut [&mut dyn Observer],
        bar: Option<&indicatif::ProgressBar>,
    ) -> Result<Option<(Ended, usize)>, Error> {
        let every: Vec<usize> = observers.iter().map(|o| o.every().max(1)).collect();
        self.read_by(observers);
        let steps = experiment.steps;
        self.point(0, steps, experiment, options, observers, &every)?;
        self.advance(0..steps, experiment, options, observers, &every, bar)
    }

    /// At point `k`: the inputs set from the outputs ([`exchange`]), the outputs read where an
    /// observer looks (each observer looking every `every` points) and at the last point before
    /// `until` (for [`Running::last`]), and shown to the observers looking at it.
    pub(crate) fn point(
        &mut self,
        k: usize,
        until: usize,
        experiment: &Experiment,
        options: &Options,
        observers: &mut [&mut dyn Observer],
        every: &[usize],
    ) -> Result<(), Error> {
        let time = experiment.start + k as f64 * experiment.step;
        check_cancel(options.cancel.as_ref(), time)?;
        let point = Point {
            k,
            h: experiment.step,
            derivatives: !options.hold_inputs,
        };
        let time_units = options.time_units;
        exchange(
            &mut self.components,
            &mut self.links,
            Some(point),
            time_units,
        )
        .map_err(Error::Unit)?;
        // outputs are read only where an observer looks, of the units it reads, and all of them
        // for the last point (the summary)
        let needed =
            |rate, observed| k + rate > until || observed && every.iter().any(|&e| due(k, e, rate));
        if needed(1, true)
            || self
                .components
                .iter()
                .zip(&self.observed)
                .any(|(c, &observed)| at_point(k, c.rate) && needed(c.rate, observed))
        {
            self.read_outputs(k, needed, time_units)
                .map_err(Error::Unit)?;
        }
        for (o, &e) in observers.iter_mut().zip(every) {
            if at_point(k, e) {
                o.observe(time, &self.last)?;
            }
        }
        Ok(())
    }

    /// After every unit's FMU state was restored at point `k` (its inputs set there, and the
    /// links' transfers as they were then): the input derivatives set at `k` set again, which
    /// an FMU state does not hold, so the step from `k` ramps its inputs as it did the first
    /// time.
    pub(crate) fn ramp_again(&mut self, k: usize, options: &Options) -> Result<(), Error> {
        if options.hold_inputs {
            return Ok(());
        }
        for link in &self.links {
            let instance = &mut self.components[link.to];
            if !at_point(k, instance.rate) {
                continue;
            }
            if let Some(derivatives) = link.transfer.ramped() {
                let slave = &mut instance.instance;
                let result = slave.set_real_input_derivatives(&link.to_vrs, 1, derivatives);
                slave
                    .check(result, "fmi2SetRealInputDerivatives")
                    .map_err(Error::Unit)?;
            }
        }
        Ok(())
    }

    /// From point `steps.start`, where the inputs are set, each step to the next point and that
    /// point ([`Running::point`]), up to `steps.end`; or to where a unit ends the run (then that,
    /// with the steps begun, and the observers see that instant).
    pub(crate) fn advance(
        &mut self,
        steps: std::ops::Range<usize>,
        experiment: &Experiment,
        options: &Options,
        observers: &mut [&mut dyn Observer],
        every: &[usize],
        bar: Option<&indicatif::ProgressBar>,
    ) -> Result<Option<(Ended, usize)>, Error> {
        let until = steps.end;
        for k in steps {
            let stepped = step_all(&mut self.components, experiment, k, options.time_units)?;
            if let Some((c, time)) = stepped {
                let ended = self.ended(c, time).map_err(Error::Unit)?;
                for o in observers.iter_mut() {
                    o.observe(time, &self.last)?;
                }
                return Ok(Some((ended, k + 1)));
            }
            if let Some(bar) = bar
                && k % 1000 == 0
            {
                let time = experiment.start + k as f64 * experiment.step;
                bar.set_position(k as u64);
                bar.set_message(format!("t = {time:.3} s"));
            }
            self.point(k + 1, until, experiment, options, observers, every)?;
        }
        Ok(None)
    }

    /// Component `c` ended the run at `time`: its outputs there, also into `last` over those
    /// it held from the point before (where no observer read that point, or a unit's outputs,
    /// those are read first as they are).
    fn ended(&mut self, c: usize, time: f64) -> Result<Ended, String> {
        let last = &mut self.last;
        let unread = last.len() != self.columns.len();
        last.resize(self.columns.len(), 0.0);
        let mut at = 0;
        for (component, &observed) in self.components.iter_mut().zip(&self.observed) {
            let n = component.outputs.len();
            if unread || !observed {
                let values = &mut last[at..at + n];
                let result = component.instance.get_real(&component.outputs, values);
                component.instance.check(result, "fmi2GetReal")?;
            }
            at += n;
        }
        let start: usize = self.components[..c].iter().map(|c| c.outputs.len()).sum();
        let component = &mut self.components[c];
        let reason = component.instance.reason();
        let values = &mut last[start..start + component.outputs.len()];
        let result = component.instance.get_real(&component.outputs, values);
        component.instance.check(result, "fmi2GetReal")?;
        Ok(Ended {
            component: component.name.clone(),
            time,
            reason: reason.trim_start_matches(": ").to_owned(),
            outputs: self.columns[start..]
                .iter()
                .cloned()
                .zip(values.iter().copied())
                .collect(),
        })
    }

    fn terminate(&mut self) -> Result<(), Error> {
        for c in self.components.iter_mut() {
            let result = c.instance.terminate();
            c.instance
                .check(result, "fmi2Terminate")
                .map_err(Error::Unit)?;
        }
        Ok(())
    }

    /// The quantities a summary shows, (name, value, unit): at the last point, every output that
    /// is a continuous state of its unit (its ModelStructure/Derivatives): where the system ended.
    fn final_values(&self) -> Vec<(String, f64, String)> {
        let last = &self.last;
        self.components
            .iter()
            .flat_map(|c| {
                c.md.continuous_states()
                    .into_iter()
                    .filter_map(|(state, _)| c.md.variables.get(state - 1))
                    .filter(|v| v.causality == Causality::Output)
                    .map(|v| (format!("{}.{}", c.name, v.name), v.unit.clone()))
            })
            .filter_map(|(name, unit)| {
                let value = *last.get(self.columns.iter().position(|c| *c == name)?)?;
                Some((name, value, unit.unwrap_or_default()))
            })
            .collect()
    }
}

/// Runs the package. Results go to `options.output` (see [`Recorder`]).
pub fn simulate(path: &Path, options: &Options) -> Result<Summary, Error> {
    simulate_with(path, options, &mut [])
}

/// Runs the package as [`simulate`] does, with `observers` of the front end's beside the
/// recorder (the command line's watch over the attitude).
pub fn simulate_with(
    path: &Path,
    options: &Options,
    others: &mut [&mut dyn Observer],
) -> Result<Summary, Error> {
    if let Some(output) = &options.output {
        crate::record::check_output(output)?;
    }
    let selection = Selection {
        variables: options.variables.clone(),
        interval: options.output_interval,
    };
    let mut recorder = options.output.as_ref().map(|p| Recorder::new(p, selection));
    let mut observers: Vec<&mut dyn Observer> = others.iter_mut().map(|o| &mut **o as _).collect();
    if let Some(r) = recorder.as_mut() {
        observers.push(r);
    }
    let result = simulate_observed(path, options, &mut observers);
    result.map_err(|f| match (&options.output, &recorder) {
        (Some(path), Some(r)) if r.written() => Error::Recorded {
            path: path.clone(),
            source: Box::new(f.error),
        },
        _ => f.error,
    })
}

/// Why a run stopped; `stepping` once the run had started (so observers saw part of it).
#[derive(Debug)]
pub struct Failure {
    pub error: Error,
    pub stepping: bool,
}

impl std::fmt::Display for Failure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        self.error.fmt(f)
    }
}

impl Failure {
    fn before(error: Error) -> Failure {
        Failure {
            error,
            stepping: false,
        }
    }

    fn during(error: Error) -> Failure {
        Failure {
            error,
            stepping: true,
        }
    }
}

impl std::error::Error for Failure {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        self.error.source()
    }
}

/// Runs the package with the given observers (the stepping loop every run goes through).
pub fn simulate_observed(
    path: &Path,
    options: &Options,
    observers: &mut [&mut dyn Observer],
) -> Result<Summary, Failure> {
    if let Some(u) = &options.unpacked
        && u.package != path
    {
        return Err(Failure::before(Error::Package(format!(
            "the unpacked FMUs are of {}, not of {}",
            u.package.display(),
            path.display()
        ))));
    }
    let (resolved, mut system, experiment) = prepare(path, options).map_err(Failure::before)?;
    fly(&resolved, &mut system, &experiment, options, observers)
}

/// The package at `path` opened and resolved under the options, its units loaded and
/// instantiated at their rates and wired ([`Running::new`]), not yet initialised; and the
/// experiment's grid.
pub(crate) fn prepare(
    path: &Path,
    options: &Options,
) -> Result<(System, Running, Experiment), Error> {
    let mut package = Package::open_replaced(path, &options.replacements)?;
    let experiment = Experiment::of(&package.ssd, options)?;
    check_cancel(options.cancel.as_ref(), experiment.start)?;
    let unpacked = unpacked(path, &mut package, options)?;
    let resolved = resolve(package, &unpacked, options)?;
    let running = Running::new(&resolved, unpacked, options, &experiment)?;
    Ok((resolved, running, experiment))
}

/// Initialises the units of `system`, instantiated or reset ([`Running::reset`]), with the
/// values of `resolved`, and runs them over the experiment with the observers: what every run
/// goes through, whether its units were loaded for it or kept from the run before (a sweep's).
pub(crate) fn fly(
    resolved: &System,
    system: &mut Running,
    experiment: &Experiment,
    options: &Options,
    observers: &mut [&mut dyn Observer],
) -> Result<Summary, Failure> {
    system
        .initialise(resolved, experiment)
        .map_err(Failure::before)?;
    for o in observers.iter_mut() {
        let observed = o.initial(&mut |name| system.real(name));
        observed
            .and_then(|()| o.start(&system.columns))
            .map_err(Failure::before)?;
    }
    let bar = options.progress.then(|| {
        let bar = indicatif::ProgressBar::new(experiment.steps as u64);
        bar.set_style(
            indicatif::ProgressStyle::with_template("{bar:40} {percent:>3}% {msg} eta {eta}")
                .expect("valid template"),
        );
        bar
    });
    let wall = Instant::now();
    let stepped = system.run(experiment, options, observers, bar.as_ref());
    if let Some(bar) = bar {
        bar.finish_and_clear();
    }
    // every observer finishes, the run failed or not, so a recorder keeps what it has
    let finished: Result<Vec<()>, Error> = observers.iter_mut().map(|o| o.finish()).collect();
    let ended = stepped.map_err(Failure::during)?;
    finished.map_err(Failure::during)?;
    system.terminate().map_err(Failure::during)?;
    let (steps, stop_time) = match &ended {
        Some((ended, steps)) => (*steps, ended.time),
        None => (experiment.steps, experiment.stop),
    };
    Ok(Summary {
        system: resolved.ssd().name.clone(),
        steps,
        stop_time,
        wall_seconds: wall.elapsed().as_secs_f64(),
        final_values: system.final_values(),
        unit_seconds: system
            .components
            .iter()
            .map(|c| (c.name.clone(), c.seconds))
            .collect(),
        ended: ended.map(|(ended, _)| ended),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn connection(from: usize, to: usize, name: &str) -> Connection {
        Connection {
            from,
            to,
            source: 0,
            target: 0,
            name: name.to_owned(),
            scale: None,
        }
    }

    #[test]
    fn a_source_is_read_when_a_destination_steps_before_its_next_point() {
        // a source at every step feeding one that steps every 10th: read at 0, 10, 20 only
        let fast_to_slow: Vec<usize> = (0..25).filter(|&k| due(k, 10, 1)).collect();
        assert_eq!(fast_to_slow, [0, 10, 20]);
        // a source every 10th feeding one at every step: read at each of its points
        assert!((0..25).step_by(10).all(|k| due(k, 1, 10)));
        // every 4th feeding every 6th: read at 0, 4 (for 6), 12, 16 (for 18); not at 8, since it
        // is read again at 12 before the destination's next step
        let mixed: Vec<usize> = (0..20).step_by(4).filter(|&k| due(k, 6, 4)).collect();
        assert_eq!(mixed, [0, 4, 12, 16]);
    }

    #[test]
    fn a_unit_is_read_once_its_inputs_are_set() {
        // components 0 wings, 1 aero, 2 body; groups in the order of their depth: the wings'
        // kinematics to aero (0), aero's added inertia to the wings (1, depending on the
        // kinematics only), the body's air velocity to aero (2), aero's force to the body (3,
        // depending on both of aero's inputs)
        let ends = [(0, 1), (1, 0), (2, 1), (1, 2)];
        let before = [vec![], vec![0], vec![], vec![0, 2]];
        let order = schedule(&ends, &before, 3);
        // every group after those it needs
        let at = |g: usize| order.iter().position(|&o| o == g).unwrap();
        assert!((0..4).all(|g| before[g].iter().all(|&b| at(b) < at(g))));
        // aero is read after both its inputs are set, so it computes once
        assert!(at(1) > at(0).max(at(2)), "{order:?}");
    }

    #[test]
    fn a_read_no_other_waits_for_waits_till_its_source_is_settled() {
        // components 0 wind, 1 body, 2 sensors, 3 controller, 4 aero; groups: the sensors' gyro
        // to the controller (0, depending on no input of the sensors), the wind to the body (1),
        // the body's attitude to the sensors (2), the body's air velocity to aero (3, after the
        // wind), aero's force to the body (4), the body's specific force to the sensors (5,
        // after the force), the sensors' accelerometer to the controller (6)
        let ends = [(2, 3), (0, 1), (1, 2), (1, 4), (4, 1), (1, 2), (2, 3)];
        let before = [vec![], vec![], vec![], vec![1], vec![3], vec![4], vec![5]];
        let order = schedule(&ends, &before, 5);
        let at = |g: usize| order.iter().position(|&o| o == g).unwrap();
        assert!((0..7).all(|g| before[g].iter().all(|&b| at(b) < at(g))));
        // the gyro is read once every input of the sensors is set, so they compute once
        assert!(at(0) > at(2).max(at(5)), "{order:?}");
    }

    #[test]
    fn connections_are_ordered_along_feedthrough_and_a_loop_is_named() {
        // components 0 wind, 1 body, 2 aero
        let system = [
            connection(2, 1, "aero.force -> body.force"),
            connection(1, 2, "body.air_velocity -> aero.air_velocity"),
            connection(0, 1, "wind.wind -> body.wind"),
        ];
        // the body's air velocity depends on its wind, not on the force
        let body = |a: &Connection, b: &Connection| {
            a.to == b.from && !(a.name.ends_with("body.force") && b.name.starts_with("body.air"))
        };
        assert_eq!(depths(&system, body).unwrap(), vec![2, 1, 0]);
        // were it to depend on the force too, the force would need itself
        let everything = |a: &Connection, b: &Connection| a.to == b.from;
        let looped = depths(&system, everything).unwrap_err();
        assert!(looped.contains("algebraic loop"), "{looped}");
        assert!(
            looped.contains("aero.force -> body.force") && !looped.contains("wind.wind"),
            "{looped}"
        );
    }
}
