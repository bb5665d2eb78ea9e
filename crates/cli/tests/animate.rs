//! `vifs animate`: the .glb passes the Khronos glTF validator, and its keyframes are the CSV's.

use std::path::PathBuf;
use std::process::Command;

use serde_json::Value;

fn root() -> PathBuf {
    vifs_cli::package::workspace_root().unwrap()
}

/// The JSON chunk and the binary chunk of a .glb.
fn chunks(glb: &[u8]) -> (Value, Vec<u8>) {
    assert_eq!(&glb[..4], b"glTF");
    let u32_at = |i: usize| u32::from_le_bytes(glb[i..i + 4].try_into().unwrap()) as usize;
    assert_eq!(u32_at(8), glb.len());
    let json_length = u32_at(12);
    let json: Value = serde_json::from_slice(&glb[20..20 + json_length]).unwrap();
    let bin_start = 20 + json_length + 8;
    (
        json,
        glb[bin_start..bin_start + u32_at(20 + json_length)].to_vec(),
    )
}

fn accessor(json: &Value, bin: &[u8], index: usize) -> Vec<f32> {
    let a = &json["accessors"][index];
    let view = &json["bufferViews"][a["bufferView"].as_u64().unwrap() as usize];
    let width = match a["type"].as_str().unwrap() {
        "SCALAR" => 1,
        "VEC3" => 3,
        _ => 4,
    };
    let offset = view["byteOffset"].as_u64().unwrap() as usize;
    (0..a["count"].as_u64().unwrap() as usize * width)
        .map(|i| f32::from_le_bytes(bin[offset + 4 * i..offset + 4 * i + 4].try_into().unwrap()))
        .collect()
}

/// Simulates the tunnel for `stop` seconds and animates it; returns the CSV and the .glb.
fn simulate_and_animate(name: &str, stop: &str) -> (PathBuf, PathBuf) {
    let out = root().join("target/test-output/animate");
    std::fs::create_dir_all(&out).unwrap();
    let (csv, glb) = (
        out.join(format!("{name}.csv")),
        out.join(format!("{name}.glb")),
    );
    let vifs = env!("CARGO_BIN_EXE_vifs");
    let package = root().join("target/ssp/tunnel.ssp");
    assert!(package.exists(), "run `vifs package` first");
    let ok = |c: &mut Command| assert!(c.status().unwrap().success());
    ok(Command::new(vifs).args([
        "simulate",
        package.to_str().unwrap(),
        "--stop-time",
        stop,
        "--output",
        csv.to_str().unwrap(),
    ]));
    ok(Command::new(vifs).args([
        "animate",
        csv.to_str().unwrap(),
        "--package",
        package.to_str().unwrap(),
        "--output",
        glb.to_str().unwrap(),
    ]));
    (csv, glb)
}

#[test]
fn the_animation_is_valid_gltf_and_follows_the_results() {
    let (csv, glb) = simulate_and_animate("tunnel", "0.05");

    let report = Command::new("node")
        .arg(root().join("tests/gltf/validate.js"))
        .arg(&glb)
        .output()
        .expect("node (scripts/setup installs the validator)");
    let report: Value = serde_json::from_slice(&report.stdout)
        .unwrap_or_else(|_| panic!("{}", String::from_utf8_lossy(&report.stderr)));
    assert_eq!(report["errors"], 0, "{report}");
    assert_eq!(report["warnings"], 0, "{report}");

    let results = vifs_master::table::read_results(&csv).unwrap();
    let (json, bin) = chunks(&std::fs::read(&glb).unwrap());
    let node = |name: &str| {
        json["nodes"]
            .as_array()
            .unwrap()
            .iter()
            .position(|n| n["name"] == name)
            .unwrap()
    };
    let animation = &json["animations"][0];
    let channel = |node: usize, path: &str| {
        let c = animation["channels"]
            .as_array()
            .unwrap()
            .iter()
            .find(|c| c["target"]["node"] == node && c["target"]["path"] == path)
            .unwrap();
        let sampler = &animation["samplers"][c["sampler"].as_u64().unwrap() as usize];
        (
            accessor(&json, &bin, sampler["input"].as_u64().unwrap() as usize),
            accessor(&json, &bin, sampler["output"].as_u64().unwrap() as usize),
        )
    };
    // one keyframe per row, at the row's time
    let (times, translation) = channel(node("insect"), "translation");
    assert_eq!(times.len(), results["time"].len());
    for (k, t) in times.iter().enumerate() {
        assert_eq!(*t, results["time"][k] as f32);
        for (i, axis) in ["x", "y", "z"].iter().enumerate() {
            assert_eq!(
                translation[3 * k + i],
                results[&format!("body.position.{axis}")][k] as f32
            );
        }
    }
    // the left wing turns with stroke and rotation as WingFrame says
    let (_, rotation) = channel(node("left wing"), "rotation");
    let k = times.len() / 2;
    let frame = vifs_physics::wing::WingFrame::new(
        vifs_physics::wing::Side::Left,
        results["wings.left.stroke"][k],
        results["wings.left.rotation"][k],
        0.0,
    );
    let q = vifs_physics::nalgebra::UnitQuaternion::from_quaternion(
        vifs_physics::nalgebra::Quaternion::new(
            rotation[4 * k + 3] as f64,
            rotation[4 * k] as f64,
            rotation[4 * k + 1] as f64,
            rotation[4 * k + 2] as f64,
        ),
    );
    assert!(
        (q * vifs_physics::Vector3::y() - frame.span).norm() < 1e-5,
        "span"
    );
    assert!(
        (q * vifs_physics::Vector3::x() - frame.chord).norm() < 1e-5,
        "chord"
    );
    // the force arrow: 10 m/N long, along the force
    let (_, scale) = channel(node("left force"), "scale");
    let f = vifs_physics::Vector3::new(
        results["aero.left.force.x"][k],
        results["aero.left.force.y"][k],
        results["aero.left.force.z"][k],
    );
    assert!((scale[3 * k + 1] as f64 - 10.0 * f.norm()).abs() < 1e-6 + 1e-5 * f.norm() * 10.0);
    // the arrows' scale, for the viewer's legend
    assert_eq!(json["asset"]["extras"]["arrow_scale"], 10.0);
    // the tunnel walls are there
    assert!(
        json["nodes"]
            .as_array()
            .unwrap()
            .iter()
            .any(|n| n["name"].as_str().unwrap().starts_with("wall"))
    );
}

#[test]
fn the_browser_viewer_plays_the_animation() {
    let (_, glb) = simulate_and_animate("viewer", "0.1");
    assert!(
        Command::new("node")
            .arg(root().join("viewer/build.mjs"))
            .status()
            .unwrap()
            .success()
    );
    let run = Command::new("node")
        .arg(root().join("viewer/test.mjs"))
        .arg(&glb)
        .output()
        .expect("node");
    let report: Value = serde_json::from_slice(&run.stdout)
        .unwrap_or_else(|_| panic!("{}", String::from_utf8_lossy(&run.stderr)));
    assert_eq!(
        report["errors"],
        serde_json::json!([]),
        "no console errors: {report}"
    );
    assert!((report["duration"].as_f64().unwrap() - 0.1).abs() < 1e-6);
    for fraction in report["insect"].as_array().unwrap() {
        assert!(
            fraction.as_f64().unwrap() > 0.005,
            "the insect is in the picture: {report}"
        );
    }
    assert_eq!(
        report["changed"], true,
        "the picture changes as time advances"
    );
    // the overlays: the time of the frame, what the arrows and axes are (10 m/N draws 1 mN as
    // 1 cm), a scale bar of a round length at most 120 px long
    let ms = 1e3 * report["time"].as_f64().unwrap();
    assert_eq!(report["readout"], format!("t = {ms:.2} ms"), "{report}");
    let legend = report["legend"].as_str().unwrap();
    for entry in [
        "aerodynamic force of each wing at its centre of pressure, 1 mN = 1 cm",
        "world x (forward)",
        "world y (left)",
        "world z (up)",
        "wings (outlined)",
    ] {
        assert!(legend.contains(entry), "{entry}: {report}");
    }
    let scale = report["scale"].as_str().unwrap();
    let length = scale.split(' ').next().unwrap();
    assert!(
        ["1", "2", "5", "10", "20", "50"].contains(&length) && scale.ends_with("mm at the insect"),
        "{report}"
    );
    let bar = report["scale_bar"].as_f64().unwrap();
    assert!((40.0..=121.0).contains(&bar), "{report}");
    // the wings from every side: seen edge-on (along the chord) and tip-on (along the span) a
    // bare membrane is a line a pixel or so wide (346 and 12 pixels measured without the
    // outline, 1004 and 162 with it at this frame); face-on it covers tens of thousands
    let wing = |along: &str| report["wing_pixels"][along].as_u64().unwrap();
    assert!(wing("chord") > 600, "edge-on: {report}");
    assert!(wing("span") > 60, "tip-on: {report}");
    assert!(wing("normal") > 5000, "face-on: {report}");

    // `--html`: the same flight in one page, opened as a file with every request refused
    let (csv, glb) = simulate_and_animate("viewer-page", "0.1");
    let page = glb.with_extension("html");
    let animated = Command::new(env!("CARGO_BIN_EXE_vifs"))
        .args(["animate", csv.to_str().unwrap(), "--package"])
        .arg(root().join("target/ssp/tunnel.ssp"))
        .args([
            "--output",
            glb.to_str().unwrap(),
            "--html",
            page.to_str().unwrap(),
        ])
        .status()
        .unwrap();
    assert!(animated.success());
    let html = std::fs::read_to_string(&page).unwrap();
    let start = html
        .find(r#"id="vifs-flight">"#)
        .expect("the flight is in the page")
        + 17;
    let end = start + html[start..].find("</script>").unwrap();
    use base64::Engine;
    let embedded = base64::engine::general_purpose::STANDARD
        .decode(&html[start..end])
        .unwrap();
    assert_eq!(
        embedded,
        std::fs::read(&glb).unwrap(),
        "the page holds the .glb"
    );
    let (json, _) = chunks(&embedded);
    assert!(json["animations"][0]["channels"].as_array().unwrap().len() > 4);
    assert!(!html.contains("src=\"http") && !html.contains("href=\"http"));
    let run = Command::new("node")
        .arg(root().join("viewer/test.mjs"))
        .arg("--page")
        .arg(&page)
        .output()
        .expect("node");
    let report: Value = serde_json::from_slice(&run.stdout)
        .unwrap_or_else(|_| panic!("{}", String::from_utf8_lossy(&run.stderr)));
    assert_eq!(report["errors"], serde_json::json!([]), "{report}");
    assert_eq!(
        report["requests"],
        serde_json::json!([]),
        "nothing fetched: {report}"
    );
    assert!((report["duration"].as_f64().unwrap() - 0.1).abs() < 1e-6);
    for fraction in report["insect"].as_array().unwrap() {
        assert!(fraction.as_f64().unwrap() > 0.005, "{report}");
    }
    assert_eq!(report["changed"], true, "{report}");
}

#[test]
fn without_its_package_a_run_is_animated_with_the_mfi_defaults() {
    let out = root().join("target/test-output/animate");
    std::fs::create_dir_all(&out).unwrap();
    let (csv, glb) = (out.join("free.csv"), out.join("free.glb"));
    let vifs = env!("CARGO_BIN_EXE_vifs");
    let package = root().join("target/ssp/free_flight.ssp");
    assert!(
        Command::new(vifs)
            .args([
                "simulate",
                package.to_str().unwrap(),
                "--stop-time",
                "0.02",
                "--output",
                csv.to_str().unwrap()
            ])
            .status()
            .unwrap()
            .success()
    );
    assert!(
        Command::new(vifs)
            .args([
                "animate",
                csv.to_str().unwrap(),
                "--output",
                glb.to_str().unwrap()
            ])
            .status()
            .unwrap()
            .success()
    );
    let report = Command::new("node")
        .arg(root().join("tests/gltf/validate.js"))
        .arg(&glb)
        .output()
        .unwrap();
    let report: Value = serde_json::from_slice(&report.stdout).unwrap();
    assert_eq!(
        (report["errors"].as_u64(), report["warnings"].as_u64()),
        (Some(0), Some(0)),
        "{report}"
    );
    let (json, _) = chunks(&std::fs::read(&glb).unwrap());
    assert!(
        !json["nodes"]
            .as_array()
            .unwrap()
            .iter()
            .any(|n| n["name"].as_str().unwrap().starts_with("wall"))
    );
    // results with no body in them are refused in one line
    let empty = out.join("empty.csv");
    std::fs::write(&empty, "\"time\",\"x.y\"\n0,1\n").unwrap();
    let refused = Command::new(vifs)
        .args(["animate", empty.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(!refused.status.success());
    assert!(
        String::from_utf8_lossy(&refused.stderr)
            .starts_with("vifs: the results have no column ending in .quaternion.w")
    );
    // and so are results with every column but no rows
    let header = std::fs::read_to_string(&csv).unwrap();
    let no_rows = out.join("no_rows.csv");
    std::fs::write(&no_rows, header.lines().next().unwrap()).unwrap();
    let refused = Command::new(vifs)
        .args(["animate", no_rows.to_str().unwrap()])
        .output()
        .unwrap();
    assert_eq!(
        String::from_utf8_lossy(&refused.stderr),
        "vifs: the results have no rows: nothing to animate\n"
    );
}

#[test]
fn without_its_package_the_insect_is_the_one_the_mfi_set_describes() {
    let package = root().join("target/ssp/free_flight.ssp");
    let system = vifs_master::system::System::open(&package, &Default::default()).unwrap();
    let packaged = vifs_cli::animate::geometry(&system).unwrap();
    let columns = [
        "body.quaternion.w",
        "wings.left.rotation_acceleration",
        "aero.left.center_of_pressure.x",
    ];
    let results = columns.map(|c| (c.to_owned(), vec![0.0])).into();
    let built_in = vifs_cli::animate::default_geometry(&results).unwrap();
    assert_eq!(format!("{built_in:?}"), format!("{packaged:?}"));
}

#[test]
fn a_run_drawn_as_another_insect_is_warned_of() {
    let out = root().join("target/test-output/animate/another_insect");
    std::fs::create_dir_all(&out).unwrap();
    let (csv, glb) = (out.join("robobee.csv"), out.join("robobee.glb"));
    let vifs = env!("CARGO_BIN_EXE_vifs");
    let package = root().join("target/ssp/hover.ssp");
    let package = package.to_str().unwrap();
    let simulated = Command::new(vifs)
        .args(["simulate", package, "--parameter-set", "RoboBee"])
        .args(["--stop-time", "0.02", "--output", csv.to_str().unwrap()])
        .status()
        .unwrap();
    assert!(simulated.success());
    let animate = |set: Option<&str>| {
        let mut command = Command::new(vifs);
        command.args(["animate", csv.to_str().unwrap(), "--package", package]);
        command.args(["--output", glb.to_str().unwrap()]);
        if let Some(set) = set {
            command.args(["--parameter-set", set]);
        }
        let run = command.output().unwrap();
        assert!(run.status.success(), "{run:?}");
        String::from_utf8(run.stderr).unwrap()
    };
    // the RoboBee flaps at 120 Hz, the package's default (the MFI) at 150, Drosophila at 218
    let default = animate(None);
    assert!(
        default
            .contains("flapped at 120 Hz, the insect drawn (the package's default set) at 150 Hz")
            && default.contains("--parameter-set"),
        "{default}"
    );
    assert!(animate(Some("Drosophila")).contains("(the set Drosophila) at 218 Hz"));
    assert_eq!(animate(Some("RoboBee")), "");
}
