//! Start-up and the sweep's cost per flight, side by side in one run, with the cache of unpacked
//! FMUs and without (`--no-cache`): `vifs simulate` from opening the package to its first step
//! (in-process, each run on a new thread as a new process would start it, and a second run on
//! the same thread, which finds the units' models built by the first; a sweep's next run starts
//! on the units kept from its last, in well under a millisecond), what the cache's hashing costs of it (the key
//! of each FMU archive, the check of each entry's files), one-step `vifs simulate` processes
//! end to end, and a tunnel study of `SWEEP_RUNS` flights (default 1000; 0 skips it) on every
//! core, as `vifs sweep target/ssp/tunnel.ssp --vary wind.gust.peak=0.5:1.5 --samples N`.
//! `STARTUP_SYSTEM=<name>` times another system's start-up (default tunnel).
//! `BASELINE_VIFS=<another build's vifs>` and `BASELINE_SSP=<its target/ssp>` time that build's
//! processes and sweep in the same run, for a ratio. The cache is a fresh folder of its own
//! (filled by the first run, which is not counted). Prints the load average before and after:
//! the machine may be shared. Run `cargo run --release -p vifs-cli -- package` first. Asserts
//! nothing.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

use vifs_master::run::{Observer, Options, simulate_observed};

/// Timings each figure is the best and the median of.
const REPEATS: usize = 15;

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// Notes when the run reaches its first step, and stops it there.
struct FirstStep(Option<Instant>);

impl Observer for FirstStep {
    fn start(&mut self, _: &[String]) -> Result<(), vifs_master::error::Error> {
        self.0 = Some(Instant::now());
        Err(vifs_master::error::Error::Observer(
            "stopped at the first step".into(),
        ))
    }
    fn observe(&mut self, _: f64, _: &[f64]) -> Result<(), vifs_master::error::Error> {
        Ok(())
    }
}

/// Milliseconds from opening `package` to its first step.
fn start_up(package: &Path, no_cache: bool) -> f64 {
    let options = Options {
        no_cache,
        ..Options::default()
    };
    let mut first = FirstStep(None);
    let start = Instant::now();
    let _ = simulate_observed(package, &options, &mut [&mut first]);
    let reached = first.0.expect("the run reached its first step");
    (reached - start).as_secs_f64() * 1e3
}

/// (best, median) of `times`.
fn best_median(mut times: Vec<f64>) -> (f64, f64) {
    times.sort_by(f64::total_cmp);
    (times[0], times[times.len() / 2])
}

fn row(what: &str, cached: (f64, f64), fresh: (f64, f64)) {
    println!(
        "| {what} | {:.1} | {:.1} | {:.1} | {:.1} | {:.2} |",
        cached.0,
        cached.1,
        fresh.0,
        fresh.1,
        cached.1 / fresh.1
    );
}

fn load() -> String {
    std::fs::read_to_string("/proc/loadavg")
        .map(|l| l.split_whitespace().take(3).collect::<Vec<_>>().join(" "))
        .unwrap_or_else(|_| "?".into())
}

/// Wall seconds of `vifs <args>` with the cache at `cache`, in `dir`.
fn process(vifs: &Path, cache: &Path, dir: &Path, args: &[&str]) -> f64 {
    let start = Instant::now();
    let out = Command::new(vifs)
        .args(args)
        .env("VIFS_CACHE", cache)
        .current_dir(dir)
        .output()
        .unwrap();
    let seconds = start.elapsed().as_secs_f64();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    seconds
}

/// Of the start-up, what the cache's hashing costs: the BLAKE3 hash of each FMU archive of
/// `package` (the entry's key), and the whole look-up of the entries in `cache`, whose check
/// hashes every unpacked file again.
fn check_cost(package: &Path, cache: &Path) {
    let mut opened = vifs_master::ssp::Package::open(package).unwrap();
    let mut sources: Vec<String> = opened
        .ssd
        .components
        .iter()
        .map(|c| c.source.clone())
        .collect();
    sources.sort();
    sources.dedup();
    let archives: Vec<Vec<u8>> = sources.iter().map(|s| opened.read(s).unwrap()).collect();
    let time = |f: &dyn Fn()| {
        best_median(
            (0..REPEATS)
                .map(|_| {
                    let start = Instant::now();
                    f();
                    start.elapsed().as_secs_f64() * 1e3
                })
                .collect(),
        )
    };
    let keys = time(&|| {
        for a in &archives {
            std::hint::black_box(vifs_master::cache::digest(a));
        }
    });
    let cache = vifs_master::cache::Cache::new(cache);
    let looked_up = time(&|| {
        let mut budget = vifs_master::unpack::Budget::new(vifs_master::unpack::MAX_UNPACKED_BYTES);
        for a in &archives {
            std::hint::black_box(cache.fmu(a, "bench", &mut budget).unwrap());
        }
    });
    let bytes = |sizes: &mut dyn Iterator<Item = u64>| sizes.sum::<u64>() as f64 / 1e6;
    let mut budget = vifs_master::unpack::Budget::new(vifs_master::unpack::MAX_UNPACKED_BYTES);
    let unpacked = bytes(
        &mut archives
            .iter()
            .map(|a| cache.fmu(a, "bench", &mut budget).unwrap().bytes()),
    );
    println!(
        "\nThe cache's hashing, of the start-up [ms], best and median of {REPEATS}: the key, the BLAKE3 hash of the {} archives ({:.1} MB): {:.2}, {:.2}; the whole look-up, each entry checked by the BLAKE3 hashes of its files ({unpacked:.1} MB): {:.2}, {:.2}",
        archives.len(),
        bytes(&mut archives.iter().map(|a| a.len() as u64)),
        keys.0,
        keys.1,
        looked_up.0,
        looked_up.1
    );
}

/// The in-process rows: open to first step on new threads and on one thread.
fn in_process(package: &Path) {
    let on_new_threads = |no_cache: bool| {
        let times = (0..REPEATS)
            .map(|_| {
                let package = package.to_owned();
                std::thread::spawn(move || start_up(&package, no_cache))
                    .join()
                    .unwrap()
            })
            .collect();
        best_median(times)
    };
    row(
        "open to first step, first run of a thread (as a new process)",
        on_new_threads(false),
        on_new_threads(true),
    );
    let on_one_thread = |no_cache: bool| {
        start_up(package, no_cache);
        best_median((0..REPEATS).map(|_| start_up(package, no_cache)).collect())
    };
    row(
        "open to first step, next run on the same thread (the models built by the run before)",
        on_one_thread(false),
        on_one_thread(true),
    );
}

/// The whole-process rows: `vifs simulate` of one step, this build and the `baseline`'s.
fn whole_process(package: &Path, cache: &Path, work: &Path, baseline: Option<&(PathBuf, PathBuf)>) {
    let vifs = root().join("target/release/vifs");
    let one_step = |vifs: &Path, package: &Path, no_cache: bool| {
        let mut args = vec!["simulate", package.to_str().unwrap(), "--stop-time", "1e-3"];
        if no_cache {
            args.push("--no-cache");
        }
        process(vifs, cache, work, &args) * 1e3
    };
    // this build's runs and the baseline's alternate, so that a change of the machine's speed
    // (a shared one) moves both alike; the baseline's first run, which fills the cache with its
    // FMUs, is not counted
    if let Some((vifs, package)) = baseline {
        one_step(vifs, package, false);
    }
    let (mut ours, mut theirs) = (Vec::new(), Vec::new());
    for _ in 0..REPEATS {
        ours.push(one_step(&vifs, package, false));
        if let Some((vifs, package)) = baseline {
            theirs.push(one_step(vifs, package, false));
        }
    }
    let fresh = (0..REPEATS)
        .map(|_| one_step(&vifs, package, true))
        .collect();
    row(
        "`vifs simulate <system>.ssp --stop-time 1e-3`, the whole process",
        best_median(ours),
        best_median(fresh),
    );
    if baseline.is_some() {
        let (best, median) = best_median(theirs);
        println!(
            "| the same, the baseline build (its runs alternating with this build's) | {best:.1} | {median:.1} | | | |"
        );
    }
}

/// A tunnel study of `runs` flights on every core, this build (cached, fresh) and the
/// `baseline`'s.
fn study(runs: usize, cache: &Path, work: &Path, baseline: Option<&(PathBuf, PathBuf)>) {
    let vifs = root().join("target/release/vifs");
    let package = root().join("target/ssp/tunnel.ssp");
    let samples = runs.to_string();
    let sweep = |vifs: &Path, package: &Path, extra: &[&str], name: &str| {
        let mut args = vec![
            "sweep",
            package.to_str().unwrap(),
            "--vary",
            "wind.gust.peak=0.5:1.5",
            "--samples",
            &samples,
            "--output",
            name,
        ];
        args.extend(extra);
        process(vifs, cache, work, &args)
    };
    println!(
        "\nA tunnel study of {runs} flights on every core (`vifs sweep ... --samples {runs}`):\n"
    );
    println!("| build | wall time [s] | ms of a core per flight |");
    println!("| --- | ---: | ---: |");
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get()) as f64;
    let print =
        |what: &str, s: f64| println!("| {what} | {s:.2} | {:.1} |", s * cores * 1e3 / runs as f64);
    print("this build", sweep(&vifs, &package, &[], "cached"));
    print(
        "this build, --no-cache",
        sweep(&vifs, &package, &["--no-cache"], "fresh"),
    );
    if let Some((vifs, package)) = baseline {
        let package = package.with_file_name("tunnel.ssp");
        print("the baseline build", sweep(vifs, &package, &[], "baseline"));
    }
}

fn main() {
    let system = std::env::var("STARTUP_SYSTEM").unwrap_or_else(|_| "tunnel".into());
    let package = root().join(format!("target/ssp/{system}.ssp"));
    assert!(
        package.exists(),
        "run `cargo run --release -p vifs-cli -- package` first"
    );
    let work = tempfile::tempdir().unwrap();
    let cache = work.path().join("cache");
    // SAFETY: set before any thread of this process starts
    unsafe { std::env::set_var("VIFS_CACHE", &cache) };
    println!("load average before: {}", load());
    start_up(&package, false);
    println!("\nStart-up of {system}.ssp [ms], best and median of {REPEATS}:\n");
    println!(
        "| | cache best | cache median | --no-cache best | --no-cache median | cache / no-cache |"
    );
    println!("| --- | ---: | ---: | ---: | ---: | ---: |");
    in_process(&package);
    check_cost(&package, &cache);
    // the build to compare with, and its packages' folder
    let baseline = std::env::var_os("BASELINE_VIFS").map(|vifs| {
        let ssp = std::env::var_os("BASELINE_SSP").expect("BASELINE_SSP with BASELINE_VIFS");
        (
            PathBuf::from(vifs),
            PathBuf::from(ssp).join(format!("{system}.ssp")),
        )
    });
    whole_process(&package, &cache, work.path(), baseline.as_ref());
    let runs: usize = std::env::var("SWEEP_RUNS")
        .map(|n| n.parse().expect("SWEEP_RUNS: a count"))
        .unwrap_or(1000);
    if runs > 0 {
        study(runs, &cache, work.path(), baseline.as_ref());
    }
    println!("\nload average after: {}", load());
}
