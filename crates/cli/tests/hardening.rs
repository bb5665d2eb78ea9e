//! The master and the command line under abuse: one disk budget for a package, results that
//! appear whole or not at all (two runs on one output, signals, SIGKILL), the folders a killed
//! run leaves removed by the next, SSP files that are not their schema refused, sweeps without
//! bounds refused or capped. Needs the packages (`vifs package`). Each test writes its own
//! folder; none times anything (a wait for a child to get going has a generous bound only so a
//! broken build cannot hang the suite).

use std::io::{Read, Write};
use std::os::unix::process::ExitStatusExt;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};

mod common;

use common::{package, root, vifs};

/// A fresh folder for one test.
fn out(name: &str) -> PathBuf {
    let dir = root().join("target/test-output/hardening").join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// `vifs` with `tmp` as TMPDIR and a cache of unpacked FMUs of its own beside it (so the test
/// sees only its own run folders: [`runs`]), in `dir`.
fn vifs_in(dir: &Path, tmp: &Path) -> Command {
    std::fs::create_dir_all(tmp).unwrap();
    let mut command = Command::new(env!("CARGO_BIN_EXE_vifs"));
    command
        .env("TMPDIR", tmp)
        .env("VIFS_CACHE", tmp.with_file_name("cache"))
        .current_dir(dir);
    command
}

/// Where the runs of [`vifs_in`] make their run folders: the cache's `runs/` (`--no-cache` runs
/// make theirs in `tmp`).
fn runs(tmp: &Path) -> PathBuf {
    tmp.with_file_name("cache").join("runs")
}

/// No run folder is left in either place.
fn no_run_folders(tmp: &Path) -> bool {
    [tmp.to_owned(), runs(tmp)]
        .iter()
        .all(|d| !d.exists() || entries(d).is_empty())
}

/// Runs `command`; (success, stdout, stderr).
fn output(command: &mut Command) -> (bool, String, String) {
    let out = command.output().unwrap();
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn entries(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

fn refused(command: &mut Command, needle: &str) {
    let (ok, _, err) = output(command);
    assert!(!ok, "should fail: {command:?}");
    assert!(!err.contains("panicked"), "{err}");
    assert!(
        err.starts_with("vifs: ") && err.contains(needle),
        "{err} should say {needle}"
    );
}

/// Waits (polling) until `ready` holds, the child still running.
fn wait_for(child: &mut Child, what: &str, ready: impl Fn() -> bool) {
    let started = std::time::Instant::now();
    while !ready() {
        assert!(child.try_wait().unwrap().is_none(), "ended before {what}");
        assert!(started.elapsed().as_secs() < 120, "never {what}");
        std::thread::sleep(std::time::Duration::from_millis(10));
    }
}

/// Waits until the run writing `partial` has written rows to it (a megabyte: the buffered
/// lines of a CSV, a row group of a Parquet file).
fn recording(child: &mut Child, partial: &Path) {
    wait_for(child, "rows were written", || {
        std::fs::metadata(partial).is_ok_and(|m| m.len() > 1 << 20)
    });
}

/// A long tunnel flight recording to `output`, started in `dir` with TMPDIR `tmp`.
fn long_run(dir: &Path, tmp: &Path, output: &str) -> Child {
    vifs_in(dir, tmp)
        .args([
            "simulate",
            package("tunnel").to_str().unwrap(),
            "--stop-time",
            "1000",
            "--output",
            output,
        ])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap()
}

fn signal(child: &Child, name: &str) {
    let kill = Command::new("kill")
        .args([format!("-{name}"), child.id().to_string()])
        .status()
        .unwrap();
    assert!(kill.success());
}

fn stderr_of(child: &mut Child) -> String {
    let mut err = String::new();
    child
        .stderr
        .take()
        .unwrap()
        .read_to_string(&mut err)
        .unwrap();
    err
}

/// A package of `components` BodyDynamics instances (with no connections), their sources
/// `resources/<source>.fmu` as `source(i)` names them, each source the BodyDynamics FMU with
/// `padding` bytes of zeros added.
fn body_package(path: &Path, components: usize, source: impl Fn(usize) -> String, padding: usize) {
    let fmu = std::fs::read(root().join("target/fmu/BodyDynamics.fmu")).unwrap();
    let mut archive = zip::ZipArchive::new(std::io::Cursor::new(fmu)).unwrap();
    let mut padded = zip::ZipWriter::new(std::io::Cursor::new(Vec::new()));
    let deflated = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated);
    for i in 0..archive.len() {
        let mut entry = archive.by_index(i).unwrap();
        let name = entry.name().unwrap().into_owned();
        let mut data = Vec::new();
        entry.read_to_end(&mut data).unwrap();
        padded
            .start_file(name.as_str(), deflated.unix_permissions(0o755))
            .unwrap();
        padded.write_all(&data).unwrap();
    }
    padded.start_file("resources/padding", deflated).unwrap();
    padded.write_all(&vec![0; padding]).unwrap();
    let fmu = padded.finish().unwrap().into_inner();
    let mut ssd = String::from(
        r#"<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription" version="1.0" name="bodies">
  <ssd:System name="bodies">
    <ssd:Elements>
"#,
    );
    let mut sources = Vec::new();
    for i in 0..components {
        let s = source(i);
        ssd += &format!("      <ssd:Component name=\"b{i}\" source=\"resources/{s}.fmu\"/>\n");
        if !sources.contains(&s) {
            sources.push(s);
        }
    }
    ssd += "    </ssd:Elements>\n  </ssd:System>\n  <ssd:DefaultExperiment startTime=\"0\" stopTime=\"0.001\"/>\n</ssd:SystemStructureDescription>\n";
    let mut zip = zip::ZipWriter::new(std::fs::File::create(path).unwrap());
    let options = zip::write::SimpleFileOptions::default();
    zip.start_file("SystemStructure.ssd", options).unwrap();
    zip.write_all(ssd.as_bytes()).unwrap();
    for s in sources {
        zip.start_file(format!("resources/{s}.fmu"), options)
            .unwrap();
        zip.write_all(&fmu).unwrap();
    }
    zip.finish().unwrap();
}

/// The bytes the BodyDynamics FMU unpacks to.
fn unpacked_size() -> u64 {
    let fmu = std::fs::File::open(root().join("target/fmu/BodyDynamics.fmu")).unwrap();
    let archive = zip::ZipArchive::new(fmu).unwrap();
    archive.decompressed_size().unwrap() as u64
}

#[test]
fn a_shared_fmu_is_unpacked_once_and_one_budget_holds_for_the_package() {
    use vifs_master::run::Unpacked;
    let dir = out("budget");
    let padding = 4 << 20;
    let one = unpacked_size() + padding as u64;
    // three components of one source: unpacked once, within a budget of one and a half FMUs
    let shared = dir.join("shared.ssp");
    body_package(&shared, 3, |_| "Body".into(), padding);
    let unpacked = Unpacked::within(&shared, &dir, one * 3 / 2).unwrap();
    let folders: Vec<String> = entries(unpacked.folder())
        .into_iter()
        .filter(|e| e != "owner")
        .collect();
    assert_eq!(folders.len(), 1, "{folders:?}");
    let run_folder = unpacked.folder().to_owned();
    drop(unpacked);
    assert!(!run_folder.exists());
    // three sources of the same bytes: the second overdraws the package's budget
    let distinct = dir.join("distinct.ssp");
    body_package(&distinct, 3, |i| format!("Body{i}"), padding);
    let e = Unpacked::within(&distinct, &dir, one * 3 / 2).unwrap_err();
    assert_eq!(e.kind(), vifs_master::error::Kind::Package, "{e}");
    let e = e.chain();
    assert!(
        e.starts_with("b1: resources/Body1.fmu: the archive unpacks to more than the")
            && e.contains("MB all of the package's FMUs may unpack to; refused"),
        "{e}"
    );
    assert_eq!(
        entries(&dir),
        ["distinct.ssp", "shared.ssp"],
        "nothing left"
    );
    // and the shared package runs, its three instances from the one library
    let tmp = dir.join("tmp");
    let (ok, stdout, err) =
        output(vifs_in(&dir, &tmp).args(["simulate", shared.to_str().unwrap(), "--step", "1e-4"]));
    assert!(ok, "{err}");
    assert!(stdout.starts_with("bodies: 10 steps"), "{stdout}");
    assert!(no_run_folders(&tmp), "{:?}", entries(&runs(&tmp)));
}

#[test]
fn a_second_run_on_one_output_is_refused_and_the_first_ends_whole_on_sigterm() {
    let dir = out("one-output");
    let tmp = dir.join("tmp");
    let mut first = long_run(&dir, &tmp, "t.csv");
    recording(&mut first, &dir.join("t.csv.partial"));
    refused(
        vifs_in(&dir, &tmp).args([
            "simulate",
            package("tunnel").to_str().unwrap(),
            "--stop-time",
            "3",
            "--set",
            "wind.gust.peak=0.5",
            "--output",
            "t.csv",
        ]),
        "t.csv: another run is writing it (t.csv.partial is locked); refused",
    );
    assert!(
        !dir.join("t.csv").exists(),
        "nothing under the name while written"
    );
    signal(&first, "TERM");
    let status = first.wait().unwrap();
    assert_eq!(status.signal(), Some(15), "{status:?}");
    let err = stderr_of(&mut first);
    assert!(
        err.starts_with("vifs: stopped by SIGTERM: interrupted at t = ")
            && err
                .trim_end()
                .ends_with("; the results up to then are in t.csv"),
        "{err}"
    );
    // every line whole, the times those of the steps
    let text = std::fs::read_to_string(dir.join("t.csv")).unwrap();
    let mut lines = text.lines();
    let width = lines.next().unwrap().split(',').count();
    let times: Vec<f64> = lines
        .map(|l| {
            let fields: Vec<&str> = l.split(',').collect();
            assert_eq!(fields.len(), width, "{l}");
            fields[0].parse().unwrap()
        })
        .collect();
    assert!(times.len() > 1);
    assert!(times.windows(2).all(|t| t[1] > t[0]));
    assert_eq!(entries(&dir), ["cache", "t.csv", "tmp"]);
    assert!(no_run_folders(&tmp), "{:?}", entries(&runs(&tmp)));
}

#[test]
fn an_interrupted_parquet_run_is_readable_and_a_killed_one_leaves_nothing_under_its_name() {
    let dir = out("parquet");
    let tmp = dir.join("tmp");
    let mut run = long_run(&dir, &tmp, "x.parquet");
    recording(&mut run, &dir.join("x.parquet.partial"));
    signal(&run, "INT");
    assert_eq!(run.wait().unwrap().signal(), Some(2));
    let err = stderr_of(&mut run);
    assert!(
        err.contains("the results up to then are in x.parquet"),
        "{err}"
    );
    let table = vifs_master::table::Table::load(&dir.join("x.parquet")).unwrap();
    assert!(table.rows() > 0 && table.names[0] == "time");
    let before = std::fs::read(dir.join("x.parquet")).unwrap();
    // SIGKILL: the last complete file stays as it was, the partial one and the run folder are
    // left, and the next run takes over both
    let mut killed = long_run(&dir, &tmp, "x.parquet");
    recording(&mut killed, &dir.join("x.parquet.partial"));
    killed.kill().unwrap();
    killed.wait().unwrap();
    assert_eq!(std::fs::read(dir.join("x.parquet")).unwrap(), before);
    assert_eq!(entries(&runs(&tmp)).len(), 1, "the killed run's folder");
    let (ok, _, err) = output(vifs_in(&dir, &tmp).args([
        "simulate",
        package("tethered").to_str().unwrap(),
        "--output",
        "x.parquet",
    ]));
    assert!(ok, "{err}");
    assert_eq!(
        vifs_master::table::Table::load(&dir.join("x.parquet"))
            .unwrap()
            .rows(),
        201
    );
    assert_eq!(entries(&dir), ["cache", "tmp", "x.parquet"]);
    assert!(no_run_folders(&tmp), "{:?}", entries(&runs(&tmp)));
}

#[test]
fn a_run_folder_in_use_is_left_to_its_run() {
    let dir = out("live-folder");
    let tmp = dir.join("tmp");
    let mut run = long_run(&dir, &tmp, "live.csv");
    recording(&mut run, &dir.join("live.csv.partial"));
    let folder = entries(&runs(&tmp));
    assert_eq!(folder.len(), 1);
    let (ok, _, err) =
        output(vifs_in(&dir, &tmp).args(["simulate", package("tethered").to_str().unwrap()]));
    assert!(ok, "{err}");
    assert_eq!(entries(&runs(&tmp)), folder, "the live run's folder stays");
    signal(&run, "TERM");
    run.wait().unwrap();
    assert!(no_run_folders(&tmp));
}

/// A copy of `tethered.ssp` in `dir` whose `entry` `edit` writes.
fn edited(
    dir: &Path,
    name: &str,
    entry: &str,
    edit: impl Fn(&mut zip::ZipWriter<std::fs::File>, Vec<u8>),
) -> PathBuf {
    let path = dir.join(format!("{name}.ssp"));
    common::copy_editing(&package("tethered"), &path, entry, edit);
    path
}

#[test]
fn ssp_files_that_are_not_their_schema_are_refused_by_name() {
    let dir = out("schema");
    let body = "resources/MFI/body.ssv";
    let replaced = |name: &str, text: &'static [u8]| {
        edited(&dir, name, body, move |zip, _| {
            zip.start_file(body, zip::write::SimpleFileOptions::default())
                .unwrap();
            zip.write_all(text).unwrap();
        })
    };
    let truncated = edited(&dir, "truncated", body, |zip, data| {
        zip.start_file(body, zip::write::SimpleFileOptions::default())
            .unwrap();
        let cut = String::from_utf8(data).unwrap();
        zip.write_all(&cut.as_bytes()[..cut.rfind("</ssv:Parameters>").unwrap()])
            .unwrap();
    });
    let link = edited(&dir, "link", body, |zip, _| {
        zip.add_symlink(
            body,
            "resources/MFI/aero.ssv",
            zip::write::SimpleFileOptions::default(),
        )
        .unwrap();
    });
    let nul = edited(&dir, "nul", "SystemStructure.ssd", |zip, data| {
        zip.start_file(
            "SystemStructure.ssd",
            zip::write::SimpleFileOptions::default(),
        )
        .unwrap();
        let text = String::from_utf8(data).unwrap();
        zip.write_all(
            text.replacen("name=\"body\"", "name=\"bo\0dy\"", 1)
                .as_bytes(),
        )
        .unwrap();
    });
    let cases = [
        (replaced("garbage", b"garbage"), "no XML element in it"),
        (replaced("empty", b""), "empty, not an XML document"),
        (
            replaced("other-root", b"<ssd:SystemStructureDescription/>"),
            "its root element is SystemStructureDescription, not ParameterSet",
        ),
        (truncated, "ends before its elements are closed"),
        (link, "the entry resources/MFI/body.ssv is a link; refused"),
    ];
    for (path, needle) in cases {
        let named = format!("{}: {body}: ", path.display());
        let (ok, _, err) =
            output(vifs_in(&dir, &dir.join("tmp")).args(["simulate", path.to_str().unwrap()]));
        assert!(!ok, "{}", path.display());
        assert!(
            err.contains(&named) || err.contains(&format!("{}: the entry", path.display())),
            "{err} should name {named}"
        );
        assert!(err.contains(needle), "{err} should say {needle}");
    }
    refused(
        vifs_in(&dir, &dir.join("tmp")).args(["simulate", nul.to_str().unwrap()]),
        "SystemStructure.ssd: a NUL character at byte",
    );
    std::fs::write(dir.join("garbage.ssv"), "garbage").unwrap();
    refused(
        vifs_in(&dir, &dir.join("tmp")).args([
            "simulate",
            package("tethered").to_str().unwrap(),
            "--parameter-set",
            "garbage.ssv",
        ]),
        "garbage.ssv: no XML element in it",
    );
}

fn sweep_in(dir: &Path) -> Command {
    let mut command = vifs_in(dir, &dir.join("tmp"));
    command.args([
        "sweep",
        package("tethered").to_str().unwrap(),
        "--stop-time",
        "0.002",
        "--metric",
        "final:body.roll",
    ]);
    command
}

#[test]
fn results_and_tables_go_into_folders_made_for_them() {
    let dir = out("missing-folders");
    let (ok, _, err) = output(sweep_in(&dir).args([
        "--vary",
        "wings.cmd.frequency=100:200:2",
        "--output",
        "a/b/lift",
    ]));
    assert!(ok, "{err}");
    assert!(dir.join("a/b/lift.csv").exists() && dir.join("a/b/lift.parquet").exists());
    let (ok, _, err) = output(vifs_in(&dir, &dir.join("tmp")).args([
        "simulate",
        package("tethered").to_str().unwrap(),
        "--stop-time",
        "0.001",
        "--output",
        "c/run.csv",
    ]));
    assert!(ok, "{err}");
    assert!(dir.join("c/run.csv").exists());
}

#[test]
fn sweeps_without_bounds_are_refused_or_capped() {
    let dir = out("sweep-bounds");
    refused(
        sweep_in(&dir).args(["--vary", "wings.cmd.frequency=100:200:1000000000"]),
        "the design has 1000000000 runs, more than --max-runs 1000000; refused",
    );
    refused(
        sweep_in(&dir).args([
            "--vary",
            "wings.cmd.frequency=100:200:1000",
            "--vary",
            "aero.wing.length=0.01:0.02:1000",
            "--max-runs",
            "10000",
        ]),
        "the design has 1000000 runs (1000 x 1000), more than --max-runs 10000",
    );
    refused(
        sweep_in(&dir).args([
            "--vary",
            "wings.cmd.frequency=100:200:2",
            "--metric",
            "x=absmax:body.position.y/body.nosuch",
        ]),
        "metric x: the divisor body.nosuch is not a Real variable of the system",
    );
    let (ok, stdout, err) = output(sweep_in(&dir).args([
        "--vary",
        "wings.cmd.frequency=100:200:3",
        "--jobs",
        "100000",
        "--output",
        "capped",
    ]));
    assert!(ok, "{err}");
    assert!(stdout.starts_with("3 runs (3 new"), "{stdout}");
    assert!(
        err.starts_with("vifs: --jobs 100000: ") && err.contains("threads, for 3 runs on"),
        "{err}"
    );
    // a 0-byte table (a sweep killed as it made it) is an empty one
    std::fs::write(dir.join("empty.csv"), "").unwrap();
    let (ok, stdout, err) = output(sweep_in(&dir).args([
        "--vary",
        "wings.cmd.frequency=100:200:2",
        "--output",
        "empty",
    ]));
    assert!(
        ok && stdout.starts_with("2 runs (2 new, 0 from the table before"),
        "{err}"
    );
    assert!(no_run_folders(&dir.join("tmp")));
}

#[test]
fn a_table_another_sweep_writes_is_refused() {
    let dir = out("sweep-claimed");
    let held = vifs_master::files::Claim::try_take(&dir.join("t.lock"))
        .unwrap()
        .unwrap();
    refused(
        sweep_in(&dir).args(["--vary", "wings.cmd.frequency=100:200:2", "--output", "t"]),
        "t.csv: another sweep is writing this table",
    );
    assert!(!dir.join("t.csv").exists());
    drop(held);
    let (ok, _, err) =
        output(sweep_in(&dir).args(["--vary", "wings.cmd.frequency=100:200:2", "--output", "t"]));
    assert!(ok, "{err}");
    assert_eq!(
        entries(&dir),
        ["cache", "t.csv", "t.parquet", "t.sweep.json", "tmp"]
    );
}

#[test]
fn a_cancelled_sweep_keeps_its_finished_rows_and_resumes() {
    use vifs_master::sweep::{Settings, Spec, Sweep, run};
    let dir = out("sweep-cancelled");
    let spec = Spec {
        package: package("tethered"),
        vary: vec!["wings.cmd.frequency=100:200:4".into()],
        metrics: vec!["final:body.roll".into()],
        stop_time: Some(0.002),
        ..Spec::default()
    };
    let cancel = vifs_master::run::Cancel::default();
    cancel.store(true, std::sync::atomic::Ordering::SeqCst);
    let stopped = Sweep::new(spec.clone()).unwrap().cancel_on(cancel);
    let settings = Settings {
        unpack_dir: Some(dir.join("tmp")),
        ..Settings::default()
    };
    std::fs::create_dir_all(dir.join("tmp")).unwrap();
    let report = run(&stopped, &dir.join("t"), &settings).unwrap();
    assert_eq!((report.runs, report.interrupted, report.failed), (0, 4, 0));
    let resumed = run(&Sweep::new(spec).unwrap(), &dir.join("t"), &settings).unwrap();
    assert_eq!((resumed.runs, resumed.kept, resumed.failed), (4, 0, 0));
}

#[test]
fn a_rate_beyond_the_run_is_refused() {
    let (ok, _, err) = vifs(&[
        "simulate",
        package("tunnel").to_str().unwrap(),
        "--stop-time",
        "0.01",
        "--rate",
        "eyes=4294967296",
    ]);
    assert!(
        !ok && err.starts_with(
            "vifs: the rate eyes=4294967296 (the package's or --rate's) is more than the run's 100 \
             steps: eyes steps 4294967296 base steps at a time, past the stop time; give --rate \
             eyes=100 or less"
        ),
        "{err}"
    );
}
