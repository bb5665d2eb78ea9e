//! The `vifs` command as a user runs it: one clear line and a non-zero exit for each mistake,
//! never a panic; a run that fails keeps its CSV. Needs the packages (`vifs package`).

use std::io::Write;
use std::path::PathBuf;
use std::process::Command;

mod common;

use common::{package, root, vifs};

fn out_dir() -> PathBuf {
    let dir = root().join("target/test-output/cli");
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn fails_with(args: &[&str], needle: &str) {
    let (ok, _, err) = vifs(args);
    assert!(!ok, "{args:?} should fail");
    assert!(!err.contains("panicked"), "{err}");
    let lines: Vec<&str> = err.lines().collect();
    assert_eq!(lines.len(), 1, "one line: {err}");
    assert!(
        lines[0].starts_with("vifs: ") && lines[0].contains(needle),
        "{args:?}: {err} should mention {needle}"
    );
}

/// A copy of `free_flight.ssp` with `edit` applied to the named entry.
fn edited(name: &str, entry: &str, edit: impl Fn(Vec<u8>) -> Vec<u8>) -> PathBuf {
    let path = out_dir().join(format!("{name}.ssp"));
    common::copy_editing(&package("free_flight"), &path, entry, |zip, data| {
        zip.start_file(entry, zip::write::SimpleFileOptions::default())
            .unwrap();
        zip.write_all(&edit(data)).unwrap();
    });
    path
}

#[test]
fn a_run_writes_a_csv_fmpy_reads_and_a_summary() {
    let csv = out_dir().join("tethered.csv");
    let (ok, out, err) = vifs(&[
        "simulate",
        package("tethered").to_str().unwrap(),
        "--output",
        csv.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    assert!(
        out.contains("tethered: 200 steps to 20 ms") && out.contains("body.position.z = 0 m"),
        "{out}"
    );
    // the summary: where the system ended, the outputs that are continuous states of their
    // unit (the held body's; its attitude as Euler angles), with their unit at three
    // significant digits
    let summary: Vec<(&str, &str)> = out
        .lines()
        .filter_map(|l| l.strip_prefix("  ")?.split_once(" = "))
        .collect();
    let names: Vec<&str> = summary.iter().map(|(n, _)| *n).collect();
    assert_eq!(
        names,
        [
            "body.position.x",
            "body.position.y",
            "body.position.z",
            "body.roll",
            "body.pitch",
            "body.yaw",
            "body.angular_velocity.x",
            "body.angular_velocity.y",
            "body.angular_velocity.z"
        ],
        "{out}"
    );
    assert!(summary.iter().all(|(_, v)| v.len() <= 12), "{out}");
    let text = std::fs::read_to_string(&csv).unwrap();
    let header = text.lines().next().unwrap();
    assert!(
        header.starts_with("\"time\",\"wings.left.stroke\""),
        "{header}"
    );
    assert_eq!(text.lines().count(), 1 + 201);
}

#[test]
fn user_mistakes_get_one_clear_line() {
    let ff = package("free_flight");
    let ff = ff.to_str().unwrap();
    fails_with(&["simulate", "/nonexistent/x.ssp"], "No such file");
    fails_with(
        &["simulate", ff, "--set", "thorax.mass=1"],
        "no component thorax (components: wings, aero, body)",
    );
    fails_with(
        &["simulate", ff, "--set", "body.weight=1"],
        "body has no variable weight",
    );
    fails_with(
        &["simulate", ff, "--set", "body.mass=heavy"],
        "\"heavy\" is not a Real",
    );
    fails_with(
        &["simulate", ff, "--set", "body.mass=-1"],
        "outside its range",
    );
    refused_with(
        &["simulate", ff, "--set", "body.mass"],
        "expected component.variable=value",
    );
    fails_with(&["simulate", ff, "--step", "3e-4"], "does not divide");
    fails_with(
        &["simulate", ff, "--parameter-set", "Bumblebee"],
        "no parameter set Bumblebee (it has: Drosophila, MFI, RoboBee)",
    );
    fails_with(
        &["simulate", ff, "--rate", "eyes=10"],
        "--rate eyes=10: no component eyes (components: wings, aero, body)",
    );
    fails_with(&["simulate", ff, "--rate", "body=0"], "1 or more");
    fails_with(&["simulate", ff, "--rate", "body"], "expected component=n");
    // a negative number is the option's value, refused by the option's own check (the step's
    // a usage error, in clap's words)
    let (ok, _, err) = vifs(&["simulate", ff, "--step", "-1e-4"]);
    assert!(
        !ok && err.contains("'-1e-4' for '--step <STEP>': not a positive number"),
        "{err}"
    );
    fails_with(&["simulate", ff, "--stop-time", "-1"], "stop -1 s");
    // a start in the floor: the unit's refusal of its values, at initialisation
    fails_with(
        &[
            "simulate",
            ff,
            "--set",
            "body.initial.position.z=-0.06",
            "--set",
            "body.environment.floor.enabled=true",
        ],
        "body: initialization (fmi2GetReal) failed (Error): the body starts touching the floor \
         (z = -50.0 mm), its centre of mass at z = -60.0 mm and its outline reaching 12.0 mm \
         beyond it",
    );
    // an output is the unit's to compute: the message names the parameter that starts it
    fails_with(
        &["simulate", ff, "--set", "body.position.y=0.01"],
        "body computes position.y (an output), which no value can set; give body.initial.position.y",
    );
    let csv = out_dir().join("mistakes.csv");
    fails_with(
        &[
            "simulate",
            ff,
            "--output",
            csv.to_str().unwrap(),
            "--variables",
            "body.nothing*",
        ],
        "--variables body.nothing* matches no output",
    );
    fails_with(&["info", "/nonexistent/y.fmu"], "No such file");
}

#[test]
fn broken_packages_are_named() {
    let corrupt = edited("corrupt-fmu", "resources/Aerodynamics.fmu", |_| {
        b"not a zip".to_vec()
    });
    fails_with(
        &["simulate", corrupt.to_str().unwrap()],
        "aero: resources/Aerodynamics.fmu is not a loadable FMU",
    );
    let units = edited("mismatched-units", "SystemStructure.ssd", |ssd| {
        String::from_utf8(ssd)
            .unwrap()
            .replace(
                "startElement=\"body\" startConnector=\"air_velocity.x\"",
                "startElement=\"body\" startConnector=\"position.x\"",
            )
            .into_bytes()
    });
    fails_with(
        &["simulate", units.to_str().unwrap()],
        "body.position.x -> aero.air_velocity.x: m and m/s are of different dimensions (m against m s^-1)",
    );
    let types = edited("mismatched-types", "SystemStructure.ssd", |ssd| {
        String::from_utf8(ssd).unwrap().replace("startElement=\"body\" startConnector=\"air_velocity.x\" endElement=\"aero\" endConnector=\"air_velocity.x\"", "startElement=\"body\" startConnector=\"air_velocity.x\" endElement=\"aero\" endConnector=\"strips\"").into_bytes()
    });
    fails_with(
        &["simulate", types.to_str().unwrap()],
        "only Real connections",
    );
    let missing = edited("unknown-variable", "SystemStructure.ssd", |ssd| {
        String::from_utf8(ssd)
            .unwrap()
            .replace("endConnector=\"force.z\"", "endConnector=\"lift\"")
            .into_bytes()
    });
    fails_with(
        &["simulate", missing.to_str().unwrap()],
        "body has no variable lift",
    );
}

#[test]
fn an_fmu_failing_in_a_step_is_named_and_the_csv_kept() {
    let csv = out_dir().join("failing.csv");
    let _ = std::fs::remove_file(&csv);
    let ff = package("free_flight");
    // a body spinning at 1000 rad/s needs ten Runge-Kutta steps in each 0.1 ms (10 mrad each),
    // beyond a budget of one
    let args = [
        "simulate",
        ff.to_str().unwrap(),
        "--set",
        "body.initial.angular_velocity.x=1000",
        "--set",
        "body.integration.max_steps=1",
        "--output",
        csv.to_str().unwrap(),
    ];
    fails_with(&args, "body failed in the step from t = ");
    let (_, _, err) = vifs(&args);
    assert!(
        err.contains("beyond the budget") && err.contains("failing.csv"),
        "{err}"
    );
    let rows = std::fs::read_to_string(&csv).unwrap().lines().count();
    assert!(
        rows >= 2,
        "the header and the rows before the failure are kept"
    );
}

#[test]
fn info_describes_packages_and_units() {
    let (ok, out, _) = vifs(&["info", package("free_flight").to_str().unwrap()]);
    assert!(
        ok && out.contains("wings (resources/WingActuator.fmu)")
            && out.contains("aero.force.z -> body.force.z"),
        "{out}"
    );
    let (ok, out, _) = vifs(&[
        "info",
        root().join("target/fmu/BodyDynamics.fmu").to_str().unwrap(),
    ]);
    assert!(ok && out.contains("mass [kg] = 0.0001"), "{out}");
}

#[test]
fn plot_writes_labelled_svgs_of_a_run() {
    // 0.6 s: the gust (0.3 s to 0.5 s) and some time after it
    let csv = out_dir().join("plot-tunnel.csv");
    let (ok, _, err) = vifs(&[
        "simulate",
        package("tunnel").to_str().unwrap(),
        "--stop-time",
        "0.6",
        "--output",
        csv.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    let dir = out_dir().join("plots");
    let (ok, out, err) = vifs(&[
        "plot",
        csv.to_str().unwrap(),
        "--package",
        package("tunnel").to_str().unwrap(),
        "--output-dir",
        dir.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    let read = |file: &str| std::fs::read_to_string(dir.join(file)).unwrap();
    for (file, axis) in [
        ("forces.svg", "force [mN]"),
        ("wind.svg", "wind [m/s]"),
        ("trajectory_top.svg", "y [mm]"),
        ("trajectory_side.svg", "z [mm]"),
        ("attitude.svg", "angle [deg]"),
        ("gyro.svg", "angular rate [rad/s]"),
        ("eyes.svg", "response"),
        ("commands.svg", "stroke amplitude [deg]"),
    ] {
        assert!(out.contains(file), "{out}");
        let svg = read(file);
        assert!(
            svg.starts_with("<svg") && svg.contains(axis) && svg.contains("<polyline"),
            "{file}"
        );
    }
    // 89 wingbeats: each time plot is the wingbeat mean over a band of the within-wingbeat
    // range, and a zoom on three wingbeats; the trajectory is drawn as it is
    for file in ["forces.svg", "gyro.svg", "eyes.svg"] {
        let svg = read(file);
        assert!(
            svg.contains("<polygon") && svg.contains("wingbeat mean"),
            "{file}"
        );
        assert!(svg.contains("zoom: wingbeats 44 to 46 of 89"), "{file}");
    }
    // the four forces' bands overlap one another: four panels of one band each (one legend
    // each), and one zoom with the four lines; the gust shaded and named in each legend (the
    // zoom's too: its wingbeats, about 0.29 s to 0.31 s, see the gust begin)
    let forces = read("forces.svg");
    assert_eq!(forces.matches("line: wingbeat mean").count(), 4);
    assert_eq!(forces.matches("<polygon").count(), 4);
    assert_eq!(forces.matches("gust 0.3 s to 0.5 s").count(), 5);
    // amplitude and offset each on an axis of its own
    assert!(read("commands.svg").contains("stroke offset [deg]"));
    // the trajectories to scale, the walls and floor of the package's tunnel, the gust's stretch
    let top = read("trajectory_top.svg");
    assert!(!top.contains("<polygon") && !top.contains("zoom"));
    for text in [
        "to scale: 1 mm is",
        "left wall at y = 50 mm",
        "right wall at y = -50 mm",
        "in the gust, 0.3 s to 0.5 s",
        "y stretched",
    ] {
        assert!(top.contains(text), "{text}");
    }
    assert!(read("trajectory_side.svg").contains("floor at z = -50 mm"));
    // without the package: no walls, the gust still (it is in the recorded wind)
    let bare = out_dir().join("plots-bare");
    let (ok, _, err) = vifs(&[
        "plot",
        csv.to_str().unwrap(),
        "--output-dir",
        bare.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    let top = std::fs::read_to_string(bare.join("trajectory_top.svg")).unwrap();
    assert!(!top.contains("wall") && top.contains("in the gust"));
    fails_with(&["plot", "/nonexistent.csv"], "No such file");
}

/// Runs vifs with a folder of its own as TMPDIR (emptied first), so tests see only their files.
/// `vifs` with a temporary folder and a cache of its own under `tmp`; returns the command and
/// the folders where runs make their run folders: the cache's `runs/` (see `Cache::runs`), and
/// the temporary folder (where `--no-cache` runs make them). Both empty until a run.
fn vifs_in(tmp: &str) -> (Command, [PathBuf; 2]) {
    let dir = out_dir().join(tmp);
    let _ = std::fs::remove_dir_all(&dir);
    let (temporary, cache) = (dir.join("tmp"), dir.join("cache"));
    std::fs::create_dir_all(&temporary).unwrap();
    std::fs::create_dir_all(cache.join("runs")).unwrap();
    let mut command = Command::new(env!("CARGO_BIN_EXE_vifs"));
    command.env("TMPDIR", &temporary).env("VIFS_CACHE", &cache);
    (command, [cache.join("runs"), temporary])
}

fn entries(dir: &std::path::Path) -> Vec<String> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect()
}

/// Fails a usage error (clap's, several lines) naming `needle`.
fn refused_with(args: &[&str], needle: &str) {
    let (ok, _, err) = vifs(args);
    assert!(!ok, "{args:?} should fail");
    assert!(!err.contains("panicked"), "{err}");
    assert!(
        err.contains(needle),
        "{args:?}: {err} should mention {needle}"
    );
}

#[test]
fn a_closed_stdout_ends_the_command_quietly() {
    let (fmu, tethered) = (
        root().join("target/fmu/Aerodynamics.fmu"),
        package("tethered"),
    );
    for args in [
        ["info", fmu.to_str().unwrap()],
        ["simulate", tethered.to_str().unwrap()],
    ] {
        let mut child = Command::new(env!("CARGO_BIN_EXE_vifs"))
            .args(args)
            .stdout(std::process::Stdio::piped())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap();
        drop(child.stdout.take()); // the reader is gone before vifs writes: EPIPE
        let out = child.wait_with_output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(out.status.success(), "{args:?}: {:?} {err}", out.status);
        assert!(err.is_empty(), "{args:?}: {err}");
    }
}

#[test]
fn runs_leave_no_unpacked_fmus_behind_even_when_killed() {
    use std::os::unix::process::ExitStatusExt;
    // a finished and a failed run clean up
    for (name, extra) in [("tmp-done", None), ("tmp-failed", Some("body.mass=-1"))] {
        for no_cache in [false, true] {
            let (mut command, folders) = vifs_in(name);
            command.args(["simulate", package("tethered").to_str().unwrap()]);
            if let Some(set) = extra {
                command.args(["--set", set]);
            }
            if no_cache {
                command.arg("--no-cache");
            }
            let status = command.output().unwrap().status;
            assert_eq!(status.success(), extra.is_none());
            for tmp in &folders {
                assert!(entries(tmp).is_empty(), "{name}: {:?}", entries(tmp));
            }
        }
    }
    for (signal, number) in [("TERM", 15), ("INT", 2)] {
        let (mut command, [tmp, _]) = vifs_in(&format!("tmp-sig{signal}"));
        // minutes of flight: it is still running when the signal comes
        let mut child = command
            .args([
                "simulate",
                package("tunnel").to_str().unwrap(),
                "--stop-time",
                "100",
            ])
            .stdout(std::process::Stdio::null())
            .spawn()
            .unwrap();
        // wait until all seven FMUs are unpacked in the run's folder
        let unpacked = |tmp: &std::path::Path| -> usize {
            let Some(run) = entries(tmp)
                .into_iter()
                .find(|e| e.starts_with("vifs-run-"))
            else {
                return 0;
            };
            let run = tmp.join(run);
            std::fs::read_dir(&run)
                .map(|d| {
                    d.filter(|e| e.as_ref().is_ok_and(|e| e.path().join("binaries").exists()))
                        .count()
                })
                .unwrap_or(0)
        };
        let started = std::time::Instant::now();
        while unpacked(&tmp) < 7 {
            assert!(started.elapsed().as_secs() < 60, "the run did not start");
            assert!(child.try_wait().unwrap().is_none(), "the run ended early");
            std::thread::sleep(std::time::Duration::from_millis(20));
        }
        let kill = Command::new("kill")
            .args([format!("-{signal}"), child.id().to_string()])
            .status()
            .unwrap();
        assert!(kill.success());
        let status = child.wait().unwrap();
        assert_eq!(
            status.signal(),
            Some(number),
            "ends as the signal would: {status:?}"
        );
        assert!(entries(&tmp).is_empty(), "SIG{signal}: {:?}", entries(&tmp));
    }
}

/// Sets the uncompressed size an archive declares for `entry` (in its local header and in the
/// central directory; no zip64 here) to `size`.
fn declare_size(archive: &mut [u8], entry: &str, size: u32) {
    let name = entry.as_bytes();
    let mut patched = 0;
    for i in 0..archive.len().saturating_sub(46) {
        // (field of the uncompressed size, field of the name's length, start of the name)
        let (size_at, length_at, name_at) = match &archive[i..i + 4] {
            b"PK\x03\x04" => (22, 26, 30),
            b"PK\x01\x02" => (24, 28, 46),
            _ => continue,
        };
        let length = u16::from_le_bytes([archive[i + length_at], archive[i + length_at + 1]]);
        if usize::from(length) == name.len() && archive[i + name_at..].starts_with(name) {
            archive[i + size_at..i + size_at + 4].copy_from_slice(&size.to_le_bytes());
            patched += 1;
        }
    }
    assert_eq!(patched, 2, "{entry} is in both headers");
}

#[test]
fn archives_that_unpack_too_large_are_refused() {
    // the package declares a 2 GiB FMU
    let big = edited("declares-2GiB", "resources/Body.none", |d| d);
    let mut bytes = std::fs::read(&big).unwrap();
    declare_size(&mut bytes, "resources/Aerodynamics.fmu", 1 << 31);
    std::fs::write(&big, bytes).unwrap();
    fails_with(
        &["simulate", big.to_str().unwrap()],
        "the archive unpacks to more than 1024 MB; refused",
    );
    // an FMU in the package declares a 2 GiB library
    let fmu = edited("fmu-declares-2GiB", "resources/Aerodynamics.fmu", |fmu| {
        let mut fmu = fmu;
        declare_size(&mut fmu, "binaries/linux64/Aerodynamics.so", 1 << 31);
        fmu
    });
    fails_with(
        &["simulate", fmu.to_str().unwrap()],
        // the wings' FMU unpacked first: what is left of the package's budget
        "aero: resources/Aerodynamics.fmu: the archive unpacks to more than the 1023 MB left of the 1024 MB all of the package's FMUs may unpack to; refused",
    );
}

#[test]
fn an_entry_that_inflates_beyond_its_declared_size_is_stopped() {
    // 4 MB of zeros that claim to be 100 bytes, unpacked with a 1 MB limit
    let mut zip = zip::ZipWriter::new(std::io::Cursor::new(Vec::new()));
    let options = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated);
    zip.start_file("binaries/linux64/bomb.so", options).unwrap();
    zip.write_all(&vec![0u8; 4 << 20]).unwrap();
    let mut bytes = zip.finish().unwrap().into_inner();
    declare_size(&mut bytes, "binaries/linux64/bomb.so", 100);
    let dir = out_dir().join("inflates");
    let _ = std::fs::remove_dir_all(&dir);
    let mut archive = zip::ZipArchive::new(std::io::Cursor::new(bytes)).unwrap();
    let mut budget = vifs_master::unpack::Budget::new(1 << 20);
    let error =
        vifs_master::unpack::extract(&mut archive, &dir, "bomb.fmu", &mut budget).unwrap_err();
    assert_eq!(error.kind(), vifs_master::error::Kind::Package, "{error}");
    let error = error.chain();
    // the zip crate checks sizes against the declared ones itself, the copy counts again
    assert!(
        error.starts_with("bomb.fmu: ") && error.contains("larger than its declared"),
        "{error}"
    );
    let written = std::fs::metadata(dir.join("binaries/linux64/bomb.so")).map_or(0, |m| m.len());
    assert!(
        written <= 1 << 20,
        "stopped at the limit: {written} bytes written"
    );
}

#[test]
fn steps_beyond_the_bound_and_non_finite_numbers_are_refused() {
    let ff = package("free_flight");
    let ff = ff.to_str().unwrap();
    for (args, needle) in [
        (
            ["--step", "1e-12"],
            "1e11 steps of 1e-12 s from 0 s to 0.1 s are more than the 100000000 allowed",
        ),
        (["--max-steps", "10"], "1000 steps of 0.0001 s"),
        (["--set", "body.mass=nan"], "\"nan\" is not a finite Real"),
    ] {
        fails_with(&[&["simulate", ff], &args[..]].concat(), needle);
    }
    for (args, needle) in [
        (
            vec!["simulate", ff, "--step", "nan"],
            "invalid value 'nan' for '--step",
        ),
        (
            vec!["simulate", ff, "--step=-1e-4"],
            "not a positive number",
        ),
        (
            vec!["simulate", ff, "--stop-time", "inf"],
            "invalid value 'inf' for '--stop-time",
        ),
        (
            vec!["animate", "x.csv", "--arrow-scale", "nan"],
            "invalid value 'nan' for '--arrow-scale",
        ),
        (
            vec!["animate", "x.csv", "--arrow-scale", "0"],
            "not a positive number",
        ),
        (
            vec!["animate", "x.csv", "--arrow-scale", "1e300"],
            "more than 10000 m/N",
        ),
    ] {
        refused_with(&args, needle);
    }
}

#[test]
fn no_parameter_starts_with_its_components_name() {
    // OMSimulator reads `body.radius` in component `body` as `radius` (see ssp.rs)
    let md =
        vifs_master::unpack::read_model_description(&root().join("target/fmu/BodyDynamics.fmu"))
            .unwrap();
    assert!(vifs_master::ssp::unambiguous_for_omsimulator(&[("body", &md)]).is_ok());
    let error = vifs_master::ssp::unambiguous_for_omsimulator(&[("shape", &md)])
        .unwrap_err()
        .to_string();
    assert!(error.contains("shape.length of shape"), "{error}");
}
