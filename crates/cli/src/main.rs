//! The `vifs` command.

use std::io::Write;
use std::path::{Path, PathBuf};

use clap::{Parser, Subcommand};
use vifs_cli::{animate, docs, info, linearize, package, plot, reference, sweep_plot};
use vifs_master::format::{quantity, significant};
use vifs_master::{run, ssp, sweep};

#[derive(Parser)]
#[command(
    name = "vifs",
    version,
    about = "Virtual Insect Flight Simulator as FMI 2.0 units"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Build every unit and write target/fmu/<Unit>.fmu and the systems as target/ssp/<system>.ssp.
    Package {
        /// Output folder (default: <workspace>/target); FMUs go to fmu/, packages to ssp/.
        #[arg(long)]
        out: Option<PathBuf>,
        /// Build with plain cargo for this machine instead of for glibc 2.17 with cargo-zigbuild.
        #[arg(long)]
        native: bool,
        /// Prebuilt libraries of other platforms to add, e.g. win64=DIR,darwin64=DIR; DIR holds
        /// <modelIdentifier>.dll (or cargo's lib<modelIdentifier>.dylib) for every unit.
        #[arg(long, value_name = "PLATFORM=DIR", value_delimiter = ',', value_parser = package::Binaries::parse)]
        add_binaries: Vec<package::Binaries>,
    },
    /// Run an SSP package with the project's master (fixed step, connections in data-flow order) and write a CSV.
    ///
    /// Exit status: 0 when the run reached its stop time; 3 when a unit ended it earlier (the
    /// body touched a wall, the floor or the ceiling: the message says which, where and when,
    /// and the results go up to that instant); 1 on an error; 2 on a usage error.
    Simulate(SimulateArgs),
    /// Run a design of experiments over a package on every core: one row per run (parameters,
    /// metrics, status, wall time) in <output>.csv and <output>.parquet; run again, it resumes.
    Sweep(SweepArgs),
    /// Write a glTF 2.0 animation (.glb) of a run: the insect, its flapping wings, force arrows, walls.
    Animate {
        /// Results of `vifs simulate` (CSV).
        csv: PathBuf,
        /// The package that made them, for the insect's geometry and the tunnel (default: the
        /// MFI with the units' defaults, no walls).
        #[arg(long)]
        package: Option<PathBuf>,
        /// The parameter set the run used (default: the package's).
        #[arg(long)]
        parameter_set: Option<String>,
        /// Force arrow length per newton [m/N] (default 10: 1 mN is 10 mm), at most 1e4.
        #[arg(long, default_value_t = 10.0, value_parser = arrow_scale)]
        arrow_scale: f64,
        #[arg(long, default_value = "flight.glb")]
        output: PathBuf,
        /// Also write one offline HTML page that plays the flight (the viewer with the .glb
        /// inside it: open it in a browser, nothing is fetched).
        #[arg(long, value_name = "PAGE")]
        html: Option<PathBuf>,
        /// The viewer page to put the flight in (default: target/viewer/viewer.html of this
        /// workspace, from `node viewer/build.mjs`).
        #[arg(long, requires = "html")]
        viewer: Option<PathBuf>,
    },
    /// Plot a run (SVG): forces, trajectory, attitude, sensors and wing commands, with units;
    /// or a sweep's table: heat maps over two varied parameters, lines against one.
    Plot {
        /// Results of `vifs simulate` (CSV), or a table of `vifs sweep` (CSV or Parquet).
        csv: PathBuf,
        /// Folder for the plots (default: beside the CSV).
        #[arg(long)]
        output_dir: Option<PathBuf>,
        /// The package that made the run, for the tunnel's walls, floor and ceiling on the
        /// trajectories, or the units of a sweep's parameters (default: no walls; units from
        /// the units' own descriptions).
        #[arg(long)]
        package: Option<PathBuf>,
        /// The parameter set the run used (default: the package's).
        #[arg(long, requires = "package")]
        parameter_set: Option<String>,
    },
    /// The hover trim of the wingbeat-averaged insect of a flight package and its linear model
    /// (A, B over body state and wingbeat parameters), eigenvalues and modes; writes A.csv,
    /// B.csv and linear_model.json.
    Linearize {
        /// A flight system with aero, body and wings components, e.g. target/ssp/hover.ssp.
        package: PathBuf,
        /// A parameter set the package carries (MFI, Drosophila, RoboBee); default: the bound one.
        #[arg(long)]
        parameter_set: Option<String>,
        /// Folder for A.csv, B.csv, linear_model.json (default: out/linearize/<set>).
        #[arg(long)]
        output_dir: Option<PathBuf>,
        /// Also linearise full flapping flight by central differences and show its eigenvalues
        /// beside A's (a few seconds).
        #[arg(long)]
        check: bool,
    },
    /// Show a unit's variables, units and defaults, or a package's components and connections.
    Info {
        /// An .fmu or .ssp file.
        file: PathBuf,
    },
    /// Write the documentation book's generated pages: one per unit and this command's reference.
    Docs {
        /// The book's source folder (default: <workspace>/docs).
        #[arg(long)]
        out: Option<PathBuf>,
    },
}

// `vifs simulate`: a run and how to record it.
#[derive(clap::Args)]
struct SimulateArgs {
    #[command(flatten)]
    run: RunArgs,
    /// Results: Apache Parquet for a .parquet name, otherwise CSV (time first, quoted
    /// headers: fmpy's layout).
    #[arg(long)]
    output: Option<PathBuf>,
    /// Record every N-th communication point (from the first).
    #[arg(long, value_name = "N", default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..))]
    output_interval: u32,
    /// The outputs to record: component.variable names or patterns (`*`, `?`, `[...]`),
    /// comma-separated (default: all).
    #[arg(
        long,
        value_name = "PATTERN",
        value_delimiter = ',',
        requires = "output"
    )]
    variables: Vec<String>,
    /// Step a component every N-th communication point, by N steps, its outputs held in
    /// between (over the package's own rates); repeatable or comma-separated.
    #[arg(long = "rate", value_name = "COMPONENT=N", value_delimiter = ',')]
    rates: Vec<String>,
}

// `vifs sweep`: a run and the design over it.
#[derive(clap::Args)]
struct SweepArgs {
    #[command(flatten)]
    run: RunArgs,
    /// component.variable=start:stop:n (a grid), =v1,v2,... (values) or =low:high (a range,
    /// sampled --samples times); repeatable, grids crossed.
    #[arg(long, value_name = "COMPONENT.VARIABLE=LEVELS")]
    vary: Vec<String>,
    /// [name=]kind:signal[<bound][/parameter...] (kinds: final, min, max, absmax, mean, rms,
    /// wingbeat_mean, settle, recovery, excursion) or a scenario's set (tunnel, hover,
    /// tethered); repeatable; default: the package's scenario's.
    #[arg(long = "metric", value_name = "METRIC")]
    metrics: Vec<String>,
    /// Samples of the ranges.
    #[arg(long)]
    samples: Option<usize>,
    /// Seed of the samples.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Latin hypercube (lhs) or Monte Carlo (mc) sampling of the ranges.
    #[arg(long, default_value = "lhs", value_parser = sampling)]
    sampling: sweep::Sampling,
    /// The table, without extension (default: <package>-sweep).
    #[arg(long)]
    output: Option<PathBuf>,
    /// Worker threads (default: every core); no more than the cores and the runs.
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..))]
    jobs: Option<u64>,
    /// Write each run's trajectory to this folder (run-<n>.csv).
    #[arg(long)]
    trajectories: Option<PathBuf>,
    /// Run again the rows the table records as failed (kept otherwise: the same point fails
    /// the same way until the units or the package change).
    #[arg(long)]
    retry_failed: bool,
    /// The most runs the design may have; more is refused as a likely typo in a count.
    #[arg(long, default_value_t = sweep::DEFAULT_MAX_RUNS)]
    max_runs: u64,
}

/// A run as `simulate` and `sweep` take it: the package, its experiment and its parameters.
#[derive(clap::Args)]
struct RunArgs {
    /// The .ssp package, e.g. target/ssp/tunnel.ssp.
    package: PathBuf,
    /// Stop time [s] (default: the package's DefaultExperiment).
    #[arg(long, value_parser = finite)]
    stop_time: Option<f64>,
    /// Communication step [s] (default: the package's).
    #[arg(long, value_parser = positive)]
    step: Option<f64>,
    /// The most steps a run may take; more is refused as a likely typo in --step.
    #[arg(long, default_value_t = run::DEFAULT_MAX_STEPS)]
    max_steps: u64,
    /// A parameter set the package carries (MFI, Drosophila, RoboBee) or a .ssv file.
    #[arg(long)]
    parameter_set: Option<String>,
    /// component.variable=value, applied after the parameter set (in a sweep, under every
    /// run); repeatable.
    #[arg(long = "set", value_name = "COMPONENT.VARIABLE=VALUE")]
    assignments: Vec<String>,
    /// Send no input derivatives: hold every input over each step, as fmpy and libcosim do.
    #[arg(long)]
    hold_inputs: bool,
}

fn finite(text: &str) -> Result<f64, String> {
    text.parse::<f64>()
        .ok()
        .filter(|x| x.is_finite())
        .ok_or_else(|| "not a finite number".to_owned())
}

fn positive(text: &str) -> Result<f64, String> {
    let x = finite(text)?;
    if x > 0.0 {
        Ok(x)
    } else {
        Err("not a positive number".to_owned())
    }
}

fn sampling(text: &str) -> Result<sweep::Sampling, String> {
    match text {
        "lhs" => Ok(sweep::Sampling::Lhs),
        "mc" => Ok(sweep::Sampling::Mc),
        _ => Err("lhs (Latin hypercube) or mc (Monte Carlo)".to_owned()),
    }
}

fn arrow_scale(text: &str) -> Result<f64, String> {
    let x = positive(text)?;
    if x > animate::MAX_ARROW_SCALE {
        return Err(format!("more than {} m/N", animate::MAX_ARROW_SCALE));
    }
    Ok(x)
}

/// Why the command stopped: a message for the user, a run a unit ended before its stop time
/// (exit status [`ENDED`]), or stdout closed (`vifs ... | head`).
enum Failure {
    Message(String),
    Ended(String),
    Output(std::io::Error),
}

/// The exit status of `vifs simulate` when a unit ended the run before its stop time (a
/// contact); 1 is an error, 2 clap's usage error.
const ENDED: i32 = 3;

impl From<String> for Failure {
    fn from(message: String) -> Failure {
        Failure::Message(message)
    }
}

impl From<std::io::Error> for Failure {
    fn from(e: std::io::Error) -> Failure {
        Failure::Output(e)
    }
}

/// Held by the signal handler as it ends the process, and by `main` as it exits: the process
/// never ends half-way through `main`'s last message.
static EXITING: std::sync::Mutex<()> = std::sync::Mutex::new(());

fn exiting() -> std::sync::MutexGuard<'static, ()> {
    EXITING.lock().unwrap_or_else(|e| e.into_inner())
}

/// The signal that interrupted the command (0: none).
static SIGNAL: std::sync::atomic::AtomicI32 = std::sync::atomic::AtomicI32::new(0);

/// A cancel flag for the library, set on the first SIGINT, SIGTERM or SIGHUP: the run (or the
/// sweep) stops at its next communication point, finishes its files (a recording complete with
/// the rows so far, the FMUs' folder removed), and `main` ends the process as the signal would,
/// saying so. A second signal ends it at once; the FMUs' folder is then left to the next run to
/// remove (see `vifs_master::files::RunFolder`). Here and not in the library, which installs no
/// process-wide state.
fn on_signals() -> Result<run::Cancel, String> {
    use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM};
    let cancel = run::Cancel::default();
    let flag = cancel.clone();
    let mut signals = signal_hook::iterator::Signals::new([SIGINT, SIGTERM, SIGHUP])
        .map_err(|e| format!("cannot handle signals: {e}"))?;
    std::thread::spawn(move || {
        use std::sync::atomic::Ordering::SeqCst;
        for signal in signals.forever() {
            if SIGNAL.swap(signal, SeqCst) != 0 {
                let _exiting = exiting();
                die_of(signal);
            }
            flag.store(true, SeqCst);
        }
    });
    Ok(cancel)
}

/// Ends the process as `signal` would have (its exit status says so).
fn die_of(signal: i32) -> ! {
    let _ = signal_hook::low_level::emulate_default_handler(signal);
    std::process::exit(128 + signal)
}

/// A CSV whose header begins with the `run` column of a sweep's table.
fn is_sweep_csv(path: &Path) -> bool {
    use std::io::BufRead;
    let Ok(file) = std::fs::File::open(path) else {
        return false;
    };
    let mut first = String::new();
    std::io::BufReader::new(file).read_line(&mut first).is_ok()
        && first.trim_start_matches('"').starts_with("run")
}

/// `vifs simulate`: one run, its summary, its results recorded.
fn simulate(args: SimulateArgs, out: &mut impl Write) -> Result<(), Failure> {
    let run = &args.run;
    let options = run::Options {
        stop_time: run.stop_time,
        step: run.step,
        parameter_set: run.parameter_set.clone(),
        assignments: run.assignments.clone(),
        output: args.output.clone(),
        output_interval: args.output_interval as usize,
        variables: args.variables,
        rates: args.rates,
        progress: std::io::IsTerminal::is_terminal(&std::io::stderr()),
        hold_inputs: run.hold_inputs,
        max_steps: Some(run.max_steps),
        cancel: Some(on_signals()?),
        ..run::Options::default()
    };
    let summary = run::simulate(&run.package, &options)?;
    write_summary(out, &summary, args.output.as_deref())?;
    match summary.ended {
        Some(ended) => Err(Failure::Ended(match &args.output {
            Some(p) => format!("{ended}; the results up to then are in {}", p.display()),
            None => ended.to_string(),
        })),
        None => Ok(()),
    }
}

/// `vifs sweep`: the design run on every core into its table.
fn sweep(args: SweepArgs, out: &mut impl Write) -> Result<(), Failure> {
    let run = args.run;
    let stem = args.output.unwrap_or_else(|| {
        let name = run
            .package
            .file_stem()
            .unwrap_or_default()
            .to_string_lossy();
        PathBuf::from(format!("{name}-sweep"))
    });
    let spec = sweep::Spec {
        package: run.package,
        vary: args.vary,
        metrics: args.metrics,
        samples: args.samples,
        seed: args.seed,
        sampling: args.sampling,
        stop_time: run.stop_time,
        step: run.step,
        parameter_set: run.parameter_set,
        assignments: run.assignments,
        hold_inputs: run.hold_inputs,
        max_steps: Some(run.max_steps),
        max_runs: Some(args.max_runs),
    };
    let design = sweep::Sweep::new(spec)?.cancel_on(on_signals()?);
    let settings = sweep::Settings {
        jobs: args.jobs.map(|j| usize::try_from(j).unwrap_or(usize::MAX)),
        progress: std::io::IsTerminal::is_terminal(&std::io::stderr()),
        trajectories: args.trajectories,
        retry_failed: args.retry_failed,
        ..sweep::Settings::default()
    };
    let r = sweep::run(&design, &stem, &settings)?;
    if let Some(jobs) = args.jobs.filter(|&j| j > r.threads as u64) {
        eprintln_quietly(&format!(
            "--jobs {jobs}: {} threads, for {} runs on {} cores",
            r.threads,
            r.runs + r.interrupted,
            std::thread::available_parallelism().map_or(1, |n| n.get())
        ));
    }
    writeln!(
        out,
        "{} runs ({} new, {} from the table before, {} failed{}) in {} wall time: {} and {}",
        design.len(),
        r.runs,
        r.kept,
        r.failed,
        match r.crashed {
            0 => String::new(),
            n => format!(", {n} crashed"),
        },
        quantity(r.wall_seconds, "s"),
        r.csv.display(),
        r.parquet.display()
    )?;
    if r.interrupted > 0 {
        return Err(format!(
            "{} of {} runs not made; the same command again makes them",
            r.interrupted,
            design.len()
        )
        .into());
    }
    Ok(())
}

/// A line on stderr that cannot panic (stderr may be closed).
fn eprintln_quietly(message: &str) {
    let _ = writeln!(std::io::stderr(), "vifs: {message}");
}

/// A run's one-screen summary: steps, wall time, and where the system ended.
fn write_summary(
    out: &mut impl Write,
    s: &run::Summary,
    output: Option<&Path>,
) -> Result<(), Failure> {
    writeln!(
        out,
        "{}: {} steps to {} in {} wall time (real-time factor {}){}",
        s.system,
        s.steps,
        quantity(s.stop_time, "s"),
        quantity(s.wall_seconds, "s"),
        significant(s.stop_time / s.wall_seconds, 3),
        output
            .map(|p| format!(", results in {}", p.display()))
            .unwrap_or_default()
    )?;
    for (name, value, unit) in &s.final_values {
        writeln!(out, "  {name} = {}", quantity(*value, unit))?;
    }
    Ok(())
}

fn run(cli: Cli, out: &mut impl Write) -> Result<(), Failure> {
    match cli.command {
        Command::Package {
            out: folder,
            native,
            mut add_binaries,
        } => {
            let root = package::workspace_root();
            let folder = folder.unwrap_or_else(|| root.join("target"));
            let units = package::units(&root)?;
            let build = if native {
                package::Build::Native
            } else {
                package::Build::Portable
            };
            add_binaries.push(package::build_libraries(&root, &units, build)?);
            let fmus = folder.join("fmu");
            for unit in &units {
                let path = package::write_fmu(unit, &add_binaries, &fmus)?;
                writeln!(out, "{}", path.display())?;
            }
            let systems = folder.join("ssp");
            let write_systems = || -> Result<Vec<PathBuf>, String> {
                ssp::SYSTEMS
                    .iter()
                    .map(|system| {
                        ssp::write_ssp(
                            system,
                            &fmus,
                            &root.join("ssp"),
                            ssp::DEFAULT_PARAMETER_SET,
                            &systems,
                        )
                    })
                    .collect()
            };
            // the references run the systems, and then go into the FMUs the systems carry
            write_systems()?;
            let work = tempfile::tempdir().map_err(|e| format!("a temporary folder: {e}"))?;
            for unit in &units {
                let fmu = fmus.join(format!("{}.fmu", unit.name));
                let reference = reference::reference(&fmu, &systems, work.path())?;
                package::write_fmu_with(unit, &add_binaries, &fmus, Some(&reference))?;
                let dir = reference::write_layout(&folder.join("cross-check"), &fmu, &reference)?;
                writeln!(out, "{}", dir.display())?;
            }
            for path in write_systems()? {
                writeln!(out, "{}", path.display())?;
            }
            Ok(())
        }
        Command::Simulate(args) => simulate(args, out),
        Command::Sweep(args) => sweep(args, out),
        Command::Animate {
            csv,
            package,
            parameter_set,
            arrow_scale,
            output,
            html,
            viewer,
        } => {
            let results = animate::read_csv(&csv)?;
            let geometry = match package {
                Some(package) => {
                    animate::geometry(&mut ssp::Package::open(&package)?, parameter_set.as_deref())?
                }
                None => animate::default_geometry(&results)?,
            };
            let a = animate::write_glb(&results, &geometry, arrow_scale, &output)?;
            writeln!(
                out,
                "{}: {} frames over {}, {} kB",
                output.display(),
                a.frames,
                quantity(a.duration, "s"),
                a.bytes / 1000
            )?;
            if let Some(page) = html {
                let glb =
                    std::fs::read(&output).map_err(|e| format!("{}: {e}", output.display()))?;
                let viewer = viewer.unwrap_or_else(animate::default_viewer);
                let bytes = animate::write_html(&viewer, &glb, &page)?;
                writeln!(
                    out,
                    "{}: the flight in one offline page, {} kB",
                    page.display(),
                    bytes / 1000
                )?;
            }
            Ok(())
        }
        Command::Plot {
            csv,
            output_dir,
            package,
            parameter_set,
        } => {
            let dir =
                output_dir.unwrap_or_else(|| csv.parent().map(PathBuf::from).unwrap_or_default());
            let written = if csv.extension().is_some_and(|e| e == "parquet") || is_sweep_csv(&csv) {
                let table = vifs_master::table::Table::read(&csv)?;
                if !sweep_plot::is_sweep_table(&table) {
                    return Err(format!("{}: not a table of vifs sweep", csv.display()).into());
                }
                sweep_plot::plot_table(&table, package.as_deref(), &dir)?
            } else {
                let surroundings = match &package {
                    Some(p) => {
                        plot::surroundings(&mut ssp::Package::open(p)?, parameter_set.as_deref())?
                    }
                    None => Default::default(),
                };
                plot::plot(&animate::read_csv(&csv)?, &surroundings, &dir)?
            };
            for path in written {
                writeln!(out, "{}", path.display())?;
            }
            Ok(())
        }
        Command::Linearize {
            package,
            parameter_set,
            output_dir,
            check,
        } => {
            let set = parameter_set.as_deref();
            let (insect, model) = linearize::linearize(&package, set)?;
            let flapping = check
                .then(|| linearize::check(&insect, &model))
                .transpose()?;
            let name = set.unwrap_or("bound");
            let folder = output_dir.unwrap_or_else(|| PathBuf::from("out/linearize").join(name));
            linearize::write(&model, name, &folder)?;
            write!(out, "{}", linearize::report(&model, flapping.as_deref()))?;
            writeln!(
                out,
                "\nwritten: {}/{{A.csv, B.csv, linear_model.json}}",
                folder.display()
            )?;
            Ok(())
        }
        Command::Info { file } => {
            let text = if file.extension().is_some_and(|e| e == "ssp") {
                info::describe_package(&mut ssp::Package::open(&file)?)?
            } else {
                let md = vifs_master::unpack::read_model_description(&file)?;
                info::describe(&md, &info::platforms(&file, &md)?)
            };
            write!(out, "{text}")?;
            Ok(())
        }
        Command::Docs { out: folder } => {
            let pages = docs::write(folder, <Cli as clap::CommandFactory>::command())?;
            Ok(pages
                .iter()
                .try_for_each(|p| writeln!(out, "{}", p.display()))?)
        }
    }
}

fn main() {
    let cli = Cli::parse();
    let mut stdout = std::io::stdout().lock();
    let result = run(cli, &mut stdout).and_then(|()| Ok(stdout.flush()?));
    let (message, status) = match result {
        Ok(()) => (None, 0),
        // the reader stopped listening (`vifs info x.fmu | head`): nothing is wrong
        Err(Failure::Output(e)) if e.kind() == std::io::ErrorKind::BrokenPipe => (None, 0),
        Err(Failure::Output(e)) => (Some(format!("cannot write the output: {e}")), 1),
        Err(Failure::Message(message)) => (Some(message), 1),
        Err(Failure::Ended(message)) => (Some(message), ENDED),
    };
    let signal = SIGNAL.load(std::sync::atomic::Ordering::SeqCst);
    let _exiting = exiting();
    if signal != 0 {
        let name = signal_hook::low_level::signal_name(signal).unwrap_or("a signal");
        eprintln_quietly(&match message {
            Some(message) => format!("stopped by {name}: {message}"),
            None => format!("{name} came as the command finished: its output is complete"),
        });
        die_of(signal);
    }
    if let Some(message) = &message {
        eprintln_quietly(message);
    }
    std::process::exit(status);
}
