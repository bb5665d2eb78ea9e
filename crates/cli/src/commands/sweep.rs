//! `vifs sweep`: a design of experiments run on every core into its table.

use std::io::Write;
use std::path::PathBuf;

use vifs_master::format::quantity;
use vifs_master::sweep::{self, Sampling};

use super::{RunArgs, eprintln_quietly};
use crate::exit::Failure;
use crate::signals::on_signals;

/// Run a design of experiments over a package on every core: one row per run (parameters,
/// metrics, status, wall time) in <output>.csv and <output>.parquet; run again, it resumes.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    run: RunArgs,
    /// component.variable=start:stop:n (a grid), =v1,v2,... (values) or =low:high (a range,
    /// sampled --samples times); component=a.fmu,b.fmu flies the component as each FMU in turn
    /// (label=path.fmu names it in the table's column, default the file's stem); repeatable,
    /// all crossed.
    #[arg(long, value_name = "COMPONENT.VARIABLE=LEVELS")]
    vary: Vec<String>,
    /// [name=]kind:signal[<bound][/parameter...][@from[:to]] (kinds: final, min, max, absmax,
    /// mean, rms, wingbeat_mean, settle, recovery, excursion; @ a time window in seconds, e.g.
    /// absmax:body.position.z@0.2) or a scenario's set (tunnel, hover, tethered); repeatable;
    /// default: the package's scenario's.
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
    sampling: Sampling,
    /// The table, without extension (default: <package>-sweep).
    #[arg(long)]
    output: Option<PathBuf>,
    /// Worker threads (default: every core); no more than the cores and the runs.
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..))]
    jobs: Option<u64>,
    /// Write each run's trajectory to this folder (run-00000.csv, run-00001.csv, ...: the run's
    /// index).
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

fn sampling(text: &str) -> Result<Sampling, String> {
    match text {
        "lhs" => Ok(Sampling::Lhs),
        "mc" => Ok(Sampling::Mc),
        _ => Err("lhs (Latin hypercube) or mc (Monte Carlo)".to_owned()),
    }
}

pub fn run(args: Args, out: &mut impl Write) -> Result<(), Failure> {
    let run = args.run;
    run.check_replacements()?;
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
        replace: run
            .replacements
            .iter()
            .map(|r| format!("{}={}", r.component, r.fmu.display()))
            .collect(),
    };
    let mut design = sweep::Sweep::new(spec)?.cancel_on(on_signals()?);
    for note in design.notes() {
        eprintln_quietly(note);
    }
    if run.no_cache {
        design = design.without_cache();
    }
    let settings = sweep::Settings {
        jobs: args.jobs.map(|j| usize::try_from(j).unwrap_or(usize::MAX)),
        progress: super::progress(),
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
