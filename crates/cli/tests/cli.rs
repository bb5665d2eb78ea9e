//! The `vifs` command as a user runs it: one clear line and a non-zero exit for each mistake,
//! never a panic; a run that fails keeps its CSV. Needs the packages (`vifs package`).

use std::io::{Read, Write};
use std::path::PathBuf;
use std::process::Command;

fn root() -> PathBuf {
    vifs_cli::package::workspace_root()
}

fn package(name: &str) -> PathBuf {
    let path = root().join("target/ssp").join(format!("{name}.ssp"));
    assert!(
        path.exists(),
        "{} is missing: run `cargo run -p vifs-cli -- package` first",
        path.display()
    );
    path
}

fn out_dir() -> PathBuf {
    let dir = root().join("target/test-output/cli");
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Runs vifs; returns (success, stdout, stderr).
fn vifs(args: &[&str]) -> (bool, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_vifs"))
        .args(args)
        .output()
        .unwrap();
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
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
    let mut source =
        zip::ZipArchive::new(std::fs::File::open(package("free_flight")).unwrap()).unwrap();
    let path = out_dir().join(format!("{name}.ssp"));
    let mut zip = zip::ZipWriter::new(std::fs::File::create(&path).unwrap());
    for i in 0..source.len() {
        let mut file = source.by_index(i).unwrap();
        let file_name = file.name().unwrap().into_owned();
        let mut data = Vec::new();
        file.read_to_end(&mut data).unwrap();
        let data = if file_name == entry { edit(data) } else { data };
        zip.start_file(file_name.as_str(), zip::write::SimpleFileOptions::default())
            .unwrap();
        zip.write_all(&data).unwrap();
    }
    zip.finish().unwrap();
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
        out.contains("tethered: 200 steps to 0.02 s") && out.contains("body.position.z = 0.000000"),
        "{out}"
    );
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
    fails_with(
        &["simulate", ff, "--set", "body.mass"],
        "expected component.variable=value",
    );
    fails_with(&["simulate", ff, "--step", "3e-4"], "does not divide");
    fails_with(
        &["simulate", ff, "--parameter-set", "Bumblebee"],
        "no parameter set Bumblebee (it has: Drosophila, MFI, RoboBee)",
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
        "joins different units: Some(\"m\") -> Some(\"m/s\")",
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
    // a metre-long wing in dense fluid on a 10 ug body: the state overflows in the first steps
    let args = [
        "simulate",
        ff.to_str().unwrap(),
        "--set",
        "aero.air_density=2000",
        "--set",
        "aero.wing.length=1",
        "--set",
        "aero.wing.mean_chord=1",
        "--set",
        "body.mass=1e-8",
        "--output",
        csv.to_str().unwrap(),
    ];
    fails_with(&args, "body failed in the step from t = ");
    let (_, _, err) = vifs(&args);
    assert!(
        err.contains("no longer finite") && err.contains("failing.csv"),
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
    let csv = out_dir().join("plot-tunnel.csv");
    let (ok, _, err) = vifs(&[
        "simulate",
        package("tunnel").to_str().unwrap(),
        "--stop-time",
        "0.05",
        "--output",
        csv.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    let dir = out_dir().join("plots");
    let (ok, out, err) = vifs(&[
        "plot",
        csv.to_str().unwrap(),
        "--output-dir",
        dir.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    for (file, axis) in [
        ("forces.svg", "force [mN]"),
        ("trajectory_top.svg", "y [mm]"),
        ("trajectory_side.svg", "z [mm]"),
        ("attitude.svg", "angle [deg]"),
        ("gyro.svg", "angular rate [rad/s]"),
        ("eyes.svg", "response"),
        ("commands.svg", "angle [deg]"),
    ] {
        assert!(out.contains(file), "{out}");
        let svg = std::fs::read_to_string(dir.join(file)).unwrap();
        assert!(
            svg.starts_with("<svg") && svg.contains(axis) && svg.contains("<polyline"),
            "{file}"
        );
    }
    fails_with(&["plot", "/nonexistent.csv"], "No such file");
}
