//! The closed-loop systems through the project's master, side by side in one run: each unit's
//! cost per step, each system's real-time factor under vifs (single-rate, and with the package's
//! rates), libcosim (pinned to one core, docs/hosts.md) and an fmpy loop over FMU2Slave on the
//! same SSP and step, recording's cost, and the per-step cost over 10 s of flight. Run
//! `cargo run --release -p vifs-cli -- package` first. `BASELINE_SSP=dir` (packages of another
//! build, e.g. a copy of target/ssp made before a change) times those too in the same run, each
//! unit's cost and the vifs real-time factors, beside this build's. Asserts nothing.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

use vifs_master::run::{Observer, Options, Summary, simulate, simulate_observed};

fn package(name: &str) -> PathBuf {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("target/ssp/{name}.ssp"));
    assert!(
        path.exists(),
        "run `cargo run --release -p vifs-cli -- package` first"
    );
    path
}

/// The package `name` of the baseline build, if `BASELINE_SSP` names its directory.
fn baseline(name: &str) -> Option<PathBuf> {
    let path = PathBuf::from(std::env::var_os("BASELINE_SSP")?).join(format!("{name}.ssp"));
    assert!(path.exists(), "no baseline package {}", path.display());
    Some(path)
}

/// Every component at the base step, whatever rates the package declares.
fn single_rate(package: &Path) -> Vec<String> {
    let ssd = vifs_master::ssp::Package::open(package).unwrap().ssd;
    ssd.rates.iter().map(|(c, _)| format!("{c}=1")).collect()
}

/// Runs each vifs figure is the best of: on this shared machine the same run's wall time moves
/// by 20-30% from one run to the next, and the best is the least disturbed.
const RUNS: usize = 7;

/// The best of [`RUNS`] runs (wall time of the stepping only).
fn best(package: &Path, options: &Options) -> Summary {
    (0..RUNS)
        .map(|_| simulate(package, options).unwrap())
        .min_by(|a, b| a.wall_seconds.total_cmp(&b.wall_seconds))
        .unwrap()
}

fn python_seconds(script: &str, package: &Path, stop: f64, pin: bool) -> Option<f64> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let python = root.join(".venv/bin/python");
    let mut command = Command::new(if pin { Path::new("taskset") } else { &python });
    if pin {
        command.args(["-c", "0"]).arg(&python);
    }
    let out = command
        .arg(root.join("tests/masters").join(script))
        .arg(package)
        .arg(stop.to_string())
        .arg("--time")
        .output()
        .ok()?;
    String::from_utf8(out.stdout).ok()?.trim().parse().ok()
}

/// The wall time at every `every`-th point: the cost of each stretch of the run.
struct Clock {
    every: usize,
    marks: Vec<Instant>,
}

impl Observer for Clock {
    fn start(&mut self, _: &[String]) -> Result<(), vifs_master::error::Error> {
        Ok(())
    }
    fn every(&self) -> usize {
        self.every
    }
    fn observe(&mut self, _: f64, _: &[f64]) -> Result<(), vifs_master::error::Error> {
        self.marks.push(Instant::now());
        Ok(())
    }
}

fn per_unit(tunnel: &Path, title: &str) {
    let options = |rates: Vec<String>| Options {
        rates,
        time_units: true,
        ..Default::default()
    };
    let single = best(tunnel, &options(single_rate(tunnel)));
    let multi = best(tunnel, &options(Vec::new()));
    let per_step = |s: &Summary, i: usize| s.unit_seconds[i].1 / s.steps as f64 * 1e6;
    println!(
        "\n{title}tunnel.ssp, 1.5 s at 0.1 ms: each unit's calls per base step (timed; best of {RUNS})"
    );
    println!(
        "{:<12} {:>14} {:>18}",
        "unit", "single-rate us", "package rates us"
    );
    for (i, (name, _)) in single.unit_seconds.iter().enumerate() {
        println!(
            "{name:<12} {:>14.2} {:>18.2}",
            per_step(&single, i),
            per_step(&multi, i)
        );
    }
    let total = |s: &Summary| s.wall_seconds / s.steps as f64 * 1e6;
    println!(
        "{:<12} {:>14.2} {:>18.2}",
        "whole step",
        total(&single),
        total(&multi)
    );
}

/// The real-time factor of `package` run to `stop` (best of [`RUNS`]).
fn factor(package: &Path, stop: f64, options: Options) -> f64 {
    let s = best(
        package,
        &Options {
            stop_time: Some(stop),
            ..options
        },
    );
    s.stop_time / s.wall_seconds
}

/// The real-time factors single-rate and at the package's rates.
fn single_and_rated(package: &Path, stop: f64) -> (f64, f64) {
    let single = factor(
        package,
        stop,
        Options {
            rates: single_rate(package),
            ..Default::default()
        },
    );
    (single, factor(package, stop, Options::default()))
}

fn real_time_factors() {
    println!(
        "\nreal-time factors (simulated over wall seconds of the stepping; vifs best of {RUNS})"
    );
    println!(
        "{:<16} {:>9} {:>11} {:>11} {:>11} {:>10} {:>8}",
        "system", "vifs", "vifs rates", "+CSV 1 kHz", "+Parquet", "libcosim", "fmpy"
    );
    let dir = std::env::temp_dir().join(format!("vifs-bench-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for (name, stop) in [("tunnel", 1.5), ("hover", 1.0), ("free_flight", 1.0)] {
        let path = package(name);
        let factor = |options: Options| factor(&path, stop, options);
        let (single, rated) = single_and_rated(&path, stop);
        let recorded = |file: &str| {
            factor(Options {
                output: Some(dir.join(file)),
                output_interval: 10,
                ..Default::default()
            })
        };
        let (csv, parquet) = (recorded("run.csv"), recorded("run.parquet"));
        let libcosim = python_seconds("libcosim_run.py", &path, stop, true).map(|s| stop / s);
        let fmpy = python_seconds("fmpy_loop.py", &path, stop, false).map(|s| stop / s);
        let show = |x: Option<f64>| x.map_or("-".to_owned(), |x| format!("{x:.2}"));
        println!(
            "{name:<16} {single:>9.2} {rated:>11.2} {csv:>11.2} {parquet:>11.2} {:>10} {:>8}",
            show(libcosim),
            show(fmpy)
        );
        if let Some(path) = baseline(name) {
            let (single, rated) = single_and_rated(&path, stop);
            println!("{:<16} {single:>9.2} {rated:>11.2}", "  baseline");
        }
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

fn stable_with_length(tunnel: &Path) {
    let mut clock = Clock {
        every: 10_000,
        marks: Vec::new(),
    };
    let options = Options {
        stop_time: Some(10.0),
        ..Default::default()
    };
    simulate_observed(tunnel, &options, &mut [&mut clock]).unwrap();
    let costs: Vec<String> = clock
        .marks
        .windows(2)
        .map(|w| format!("{:.2}", (w[1] - w[0]).as_secs_f64() / 10_000.0 * 1e6))
        .collect();
    println!(
        "\ntunnel.ssp for 10 s, us per step in each simulated second: {}",
        costs.join(" ")
    );
}

fn main() {
    let tunnel = package("tunnel");
    if let Some(old) = baseline("tunnel") {
        per_unit(&old, "baseline: ");
    }
    per_unit(&tunnel, "");
    real_time_factors();
    stable_with_length(&tunnel);
}
