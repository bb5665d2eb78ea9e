//! A component replaced by an FMU of one's own (`--replace`, `vifs replace`): the interface
//! checked against every connection before anything runs, units converted, parameters the new
//! unit lacks skipped with a warning, and the package written with the replacement running in
//! fmpy. The misfitting units are the project's own FMUs with their model descriptions edited.

mod common;

use std::io::{Read, Write};
use std::path::{Path, PathBuf};

use common::*;
use vifs_master::replace::{Replacement, write_replaced};
use vifs_master::run::{Options, simulate};
use vifs_master::system::{Choice, System};

fn package(name: &str) -> PathBuf {
    root().join("target/ssp").join(format!("{name}.ssp"))
}

/// The written package's archive, and its SSD.
fn opened(path: &Path) -> (zip::ZipArchive<std::fs::File>, String) {
    let mut archive = zip::ZipArchive::new(std::fs::File::open(path).unwrap()).unwrap();
    let mut ssd = String::new();
    archive
        .by_name("SystemStructure.ssd")
        .unwrap()
        .read_to_string(&mut ssd)
        .unwrap();
    (archive, ssd)
}

/// This test's own folder.
fn folder(test: &str) -> PathBuf {
    let dir = root().join("target/test-output/replace").join(test);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The unit's FMU with `edit` applied to its model description, as `<dir>/<name>.fmu`.
fn edited(unit: &str, dir: &Path, name: &str, edit: impl Fn(String) -> String) -> PathBuf {
    let mut archive = zip::ZipArchive::new(std::fs::File::open(fmu(unit)).unwrap()).unwrap();
    let path = dir.join(format!("{name}.fmu"));
    let mut out = zip::ZipWriter::new(std::fs::File::create(&path).unwrap());
    for i in 0..archive.len() {
        let mut entry = archive.by_index(i).unwrap();
        let entry_name = entry.name().unwrap().into_owned();
        let mut bytes = Vec::new();
        entry.read_to_end(&mut bytes).unwrap();
        if entry_name == "modelDescription.xml" {
            let xml = String::from_utf8(bytes).unwrap();
            let changed = edit(xml.clone());
            assert_ne!(changed, xml, "the edit of {unit} changed nothing");
            bytes = changed.into_bytes();
        }
        out.start_file(entry_name, zip::write::SimpleFileOptions::default())
            .unwrap();
        out.write_all(&bytes).unwrap();
    }
    out.finish().unwrap();
    path
}

fn replaced(component: &str, fmu: &Path) -> Choice {
    Choice {
        replacements: vec![Replacement {
            component: component.into(),
            fmu: fmu.to_owned(),
        }],
        ..Choice::default()
    }
}

/// The check's note (or warning) that contains `part`.
fn note<'a>(system: &'a System, part: &str) -> &'a str {
    let found = system.notes.iter().find(|n| n.contains(part));
    found.unwrap_or_else(|| panic!("no note with {part}: {:?}", system.notes))
}

/// The FlightController without its parameter `model.mass` (named `model.weight`).
fn massless(dir: &Path) -> PathBuf {
    edited("FlightController", dir, "massless", |xml| {
        xml.replace("name=\"model.mass\"", "name=\"model.weight\"")
    })
}

/// Why the hover refuses `component` replaced by `fmu`.
fn refused(component: &str, fmu: &Path) -> String {
    let e = System::open(&package("hover"), &replaced(component, fmu)).unwrap_err();
    e.to_string()
}

#[test]
fn a_missing_output_is_refused_and_a_missing_input_dropped_with_the_nearest_names() {
    let dir = folder("missing");
    // the left wing's amplitude command misspelt: the wings would lose their input
    let fmu = edited("FlightController", &dir, "renamed", |xml| {
        xml.replace(
            "name=\"cmd.left.stroke_amplitude\"",
            "name=\"cmd.left.stroke_amplitud\"",
        )
        .replace("name=\"gyro.x\"", "name=\"gyr.x\"")
    });
    let e = refused("controller", &fmu);
    assert!(
        e.contains("does not fit controller: no output cmd.left.stroke_amplitude (did you mean cmd.left.stroke_amplitud?) for controller.cmd.left.stroke_amplitude -> wings.cmd.left.stroke_amplitude"),
        "{e}"
    );
    // an input it lacks is no misfit: the sensor's value goes nowhere, said with a warning
    let fmu = edited("FlightController", &dir, "no-gyro-x", |xml| {
        xml.replace("name=\"gyro.x\"", "name=\"gyr.x\"")
    });
    let system = System::open(&package("hover"), &replaced("controller", &fmu)).unwrap();
    let warning = note(&system, "no input gyro.x");
    assert!(warning.starts_with("warning: controller"), "{warning}");
    assert!(warning.contains("(did you mean gyr.x"), "{warning}");
    assert!(
        !system
            .ssd()
            .connections
            .iter()
            .any(|k| k.end_connector == "gyro.x" && k.end_element == "controller"),
        "the connection to the missing input is dropped"
    );
    // and the port the unit replaced lacks is named
    assert!(
        system
            .notes
            .iter()
            .any(|n| n.contains("that the unit it replaces lacks") && n.ends_with(": gyr.x")),
        "{:?}",
        system.notes
    );
}

#[test]
fn a_type_mismatch_is_refused() {
    let dir = folder("type");
    // the gyro's x reading declared an Integer
    let fmu = edited("FlightController", &dir, "integer", |xml| {
        let at = xml.find("name=\"gyro.x\"").unwrap();
        let end = at + xml[at..].find("</ScalarVariable>").unwrap();
        let variable = &xml[at..end];
        let start = variable.find("<Real").unwrap();
        let stop = start + variable[start..].find("/>").unwrap() + 2;
        let changed = format!("{}<Integer/>{}", &variable[..start], &variable[stop..]);
        format!("{}{changed}{}", &xml[..at], &xml[end..])
    });
    let e = refused("controller", &fmu);
    assert!(
        e.contains("gyro.x is an Integer, and sensors.gyro.x a Real"),
        "{e}"
    );
}

/// `unit`'s variable `name` declared in `new_unit`, defined by `definition` (a `<Unit>`).
fn declared(xml: String, name: &str, new_unit: &str, definition: &str) -> String {
    let at = xml.find(&format!("name=\"{name}\"")).unwrap();
    let end = at + xml[at..].find("</ScalarVariable>").unwrap();
    let variable = xml[at..end].replacen("unit=\"m/s\"", &format!("unit=\"{new_unit}\""), 1);
    assert_ne!(variable, xml[at..end], "{name} is in m/s");
    let xml = format!("{}{variable}{}", &xml[..at], &xml[end..]);
    xml.replacen(
        "<UnitDefinitions>",
        &format!("<UnitDefinitions>{definition}"),
        1,
    )
}

/// The Wind with its output wind.y declared in kg.
fn kilograms(dir: &Path) -> PathBuf {
    edited("Wind", dir, "kilograms", |xml| {
        declared(
            xml,
            "wind.y",
            "kg",
            "<Unit name=\"kg\"><BaseUnit kg=\"1\"/></Unit>",
        )
    })
}

#[test]
fn a_unit_of_another_dimension_is_refused() {
    let dir = folder("dimension");
    let fmu = kilograms(&dir);
    let e = refused("wind", &fmu);
    assert!(
        e.contains(
            "wind.wind.y -> body.wind.y: kg and m/s are of different dimensions (kg against m s^-1)"
        ),
        "{e}"
    );
}

#[test]
fn a_unit_differing_by_a_factor_is_converted() {
    let dir = folder("factor");
    // the same Wind, its outputs declared in km/h: the master divides each by 3.6 on its way
    let fmu = edited("Wind", &dir, "kmh", |xml| {
        let unit =
            "<Unit name=\"km/h\"><BaseUnit m=\"1\" s=\"-1\" factor=\"0.2777777777777778\"/></Unit>";
        let xml = declared(xml, "wind.x", "km/h", unit);
        let xml = declared(xml, "wind.y", "km/h", "");
        declared(xml, "wind.z", "km/h", "")
    });
    let system = System::open(&package("hover"), &replaced("wind", &fmu)).unwrap();
    let note = note(&system, "wind.wind.y -> body.wind.y");
    assert!(
        note.contains("converted from km/h to m/s (x 0.2777"),
        "{note}"
    );

    // the body's air velocity (body frame) is its velocity less the wind it got (world frame):
    // the wind's output / 3.6
    let csv = dir.join("flight.csv");
    let options = Options {
        stop_time: Some(0.4),
        output: Some(csv.clone()),
        replacements: system.package.replaced.clone(),
        ..Options::default()
    };
    simulate(&package("hover"), &options).unwrap();
    let (names, rows) = read_csv(&csv);
    let column = |n: &str| names.iter().position(|c| c == n).unwrap();
    let xyz = |prefix: &str| ["x", "y", "z"].map(|a| column(&format!("{prefix}.{a}")));
    let (wind, velocity, air) = (
        xyz("wind.wind"),
        xyz("body.velocity"),
        xyz("body.air_velocity"),
    );
    let q = ["w", "x", "y", "z"].map(|a| column(&format!("body.quaternion.{a}")));
    let gust = rows.iter().map(|r| r[wind[1]].abs()).fold(0.0, f64::max);
    assert!(gust > 0.1, "the gust blows: {gust} (as written)");
    for r in &rows {
        let [w, x, y, z] = q.map(|i| r[i]);
        // body to world (the attitude quaternion's rotation matrix)
        let m = [
            [
                1.0 - 2.0 * (y * y + z * z),
                2.0 * (x * y - w * z),
                2.0 * (x * z + w * y),
            ],
            [
                2.0 * (x * y + w * z),
                1.0 - 2.0 * (x * x + z * z),
                2.0 * (y * z - w * x),
            ],
            [
                2.0 * (x * z - w * y),
                2.0 * (y * z + w * x),
                1.0 - 2.0 * (x * x + y * y),
            ],
        ];
        for i in 0..3 {
            let air_world: f64 = (0..3).map(|j| m[i][j] * r[air[j]]).sum();
            let residual = air_world - (r[velocity[i]] - r[wind[i]] / 3.6);
            // unconverted, the residual would be the wind's 2.6/3.6, up to 0.2 m/s
            assert!(residual.abs() < 1e-9, "{residual} at t = {}", r[0]);
        }
    }

    // a package written with it carries the factor on the connection, and says which master
    // ignores it
    let written = dir.join("kmh.ssp");
    let r = Replacement {
        component: "wind".into(),
        fmu,
    };
    let notes = write_replaced(&package("hover"), &[r], &written).unwrap();
    let warning = notes
        .iter()
        .find(|n| n.contains("OMSimulator ignores"))
        .unwrap_or_else(|| panic!("{notes:?}"));
    assert!(warning.contains("wind.wind.y -> body.wind.y"), "{warning}");
    let (_, ssd) = opened(&written);
    assert!(
        ssd.contains("<ssc:LinearTransformation factor=\"0.2777"),
        "{ssd}"
    );
}

#[test]
fn a_component_replaced_twice_is_refused() {
    let mut choice = replaced("controller", &fmu("FlightController"));
    choice.replacements.push(choice.replacements[0].clone());
    let e = System::open(&package("hover"), &choice).expect_err("refused");
    assert!(
        e.to_string().contains("controller is replaced twice"),
        "{e}"
    );
}

#[test]
fn a_written_package_is_refused_over_its_source_or_without_the_ssp_extension() {
    let dir = folder("written-name");
    let source = dir.join("hover.ssp");
    std::fs::copy(package("hover"), &source).unwrap();
    let before = std::fs::read(&source).unwrap();
    let r = Replacement {
        component: "controller".into(),
        fmu: fmu("FlightController"),
    };
    let over = write_replaced(&source, std::slice::from_ref(&r), &source).unwrap_err();
    assert!(
        over.to_string()
            .contains("the package the new one is made from"),
        "{over}"
    );
    assert_eq!(
        std::fs::read(&source).unwrap(),
        before,
        "the source is as it was"
    );
    let fmu_name = write_replaced(&source, &[r], &dir.join("new.fmu")).unwrap_err();
    assert!(
        fmu_name.to_string().contains("must end in .ssp"),
        "{fmu_name}"
    );
    assert!(!dir.join("new.fmu").exists());
}

#[test]
fn a_parameter_the_new_unit_lacks_is_skipped_with_a_warning() {
    let dir = folder("parameter");
    let fmu = massless(&dir);
    let system = System::open(&package("hover"), &replaced("controller", &fmu)).unwrap();
    let warning = note(&system, "warning: controller");
    assert!(
        warning.contains("lacks 1 parameter(s) the system gives it, skipped: model.mass"),
        "{warning}"
    );
    // the body still gets the fact's value
    let mass = system.component("body").unwrap().number("mass").unwrap();
    assert!(mass > 0.0);
}

#[test]
fn the_same_unit_replacing_itself_flies_bit_for_bit_the_same() {
    let dir = folder("same");
    let run = |name: &str, replacements: Vec<Replacement>| {
        let csv = dir.join(format!("{name}.csv"));
        let options = Options {
            stop_time: Some(0.2),
            output: Some(csv.clone()),
            replacements,
            ..Options::default()
        };
        simulate(&package("hover"), &options).unwrap();
        std::fs::read(csv).unwrap()
    };
    let own = run("own", Vec::new());
    let replaced = run(
        "replaced",
        vec![Replacement {
            component: "controller".into(),
            fmu: fmu("FlightController"),
        }],
    );
    assert!(own == replaced, "the replaced flight differs");

    // and so does the package written with it
    let written = dir.join("written.ssp");
    let r = Replacement::parse(&format!("controller={}", fmu("FlightController").display()));
    write_replaced(&package("hover"), &[r.unwrap()], &written).unwrap();
    let csv = dir.join("written.csv");
    let options = Options {
        stop_time: Some(0.2),
        output: Some(csv.clone()),
        ..Options::default()
    };
    simulate(&written, &options).unwrap();
    assert!(
        std::fs::read(csv).unwrap() == own,
        "the written package's flight differs"
    );
}

#[test]
fn the_written_package_runs_in_fmpy() {
    let dir = folder("fmpy");
    // a controller lacking a parameter: the written sets leave it out, which fmpy needs
    let fmu = massless(&dir);
    let written = dir.join("hover-replaced.ssp");
    let r = Replacement {
        component: "controller".into(),
        fmu: fmu.clone(),
    };
    let notes = write_replaced(&package("hover"), &[r], &written).unwrap();
    assert!(
        notes.iter().any(|n| n.contains("skipped: model.mass")),
        "{notes:?}"
    );
    let (mut archive, ssd) = opened(&written);
    assert!(ssd.contains("source=\"resources/replaced/controller.fmu\""));
    assert!(archive.by_name("resources/FlightController.fmu").is_err());

    let stop = 0.05;
    let script = root().join("tests/masters/fmpy_ssp.py");
    let columns = "body.position.z,body.pitch";
    let theirs = rows(&run_python(&[
        script.to_str().unwrap(),
        written.to_str().unwrap(),
        &stop.to_string(),
        columns,
        "--bound",
    ]));
    let csv = dir.join("ours.csv");
    let options = Options {
        stop_time: Some(stop),
        output: Some(csv.clone()),
        hold_inputs: true,
        ..Options::default()
    };
    simulate(&written, &options).unwrap();
    let (names, ours) = read_csv(&csv);
    let z = names.iter().position(|c| c == "body.position.z").unwrap();
    let (a, b) = (ours.last().unwrap()[z], theirs.last().unwrap()[1]);
    println!("hover with the replaced controller, z at {stop} s: ours {a:e} m, fmpy {b:e} m");
    // fmpy hands each output on a step late (Jacobi): within 1.2 mm as tests/masters.rs's hover
    assert!((a - b).abs() < 1.2e-3, "ours {a}, fmpy {b}");
    assert_eq!(
        theirs.len(),
        ours.len() - 1,
        "fmpy's rows from the first step's end"
    );
}

#[test]
fn a_sweep_flies_the_replaced_unit_under_every_run() {
    use vifs_master::sweep::{Settings, Spec, Sweep, run};
    use vifs_master::table::{Column, Table};
    let dir = folder("sweep");
    let sweep = |name: &str, replace: Vec<String>| {
        let spec = Spec {
            package: package("hover"),
            vary: vec!["wind.gust.peak=0.1,0.3".into()],
            metrics: vec!["z=final:body.position.z".into()],
            stop_time: Some(0.05),
            replace,
            ..Spec::default()
        };
        let stem = dir.join(name);
        let _ = std::fs::remove_file(stem.with_extension("csv"));
        let _ = std::fs::remove_file(stem.with_extension("parquet"));
        let report = run(&Sweep::new(spec).unwrap(), &stem, &Settings::default()).unwrap();
        assert_eq!((report.runs, report.failed), (2, 0));
        let table = Table::load(&stem.with_extension("csv")).unwrap();
        let z = table.names.iter().position(|n| n == "z").unwrap();
        match &table.columns[z] {
            Column::Float(z) => z.clone(),
            other => panic!("{other:?}"),
        }
    };
    let own = sweep("own", Vec::new());
    let same = format!("controller={}", fmu("FlightController").display());
    assert_eq!(own, sweep("replaced", vec![same]));
    // a unit that does not fit is refused before any run
    let misfit = kilograms(&dir);
    let spec = Spec {
        package: package("hover"),
        vary: vec!["wind.gust.peak=0.1,0.3".into()],
        replace: vec![format!("wind={}", misfit.display())],
        ..Spec::default()
    };
    let e = Sweep::new(spec).err().expect("refused");
    assert!(e.chain().contains("different dimensions"), "{}", e.chain());
}

#[test]
fn a_sweep_among_fmus_checks_each_before_any_run() {
    use vifs_master::sweep::{Spec, Sweep};
    let dir = folder("among");
    let misfit = kilograms(&dir);
    let among = |vary: String, replace: Vec<String>| Spec {
        package: package("hover"),
        vary: vec![vary, "wind.gust.peak=0.1,0.3".into()],
        replace,
        ..Spec::default()
    };
    let refused = |vary, replace| {
        Sweep::new(among(vary, replace))
            .err()
            .expect("refused")
            .chain()
    };
    let wind = fmu("Wind");
    // the misfit is named by its label, before any run
    let vary = format!("wind=ours={},kg={}", wind.display(), misfit.display());
    let e = refused(vary, Vec::new());
    assert!(
        e.contains("--vary wind: kg") && e.contains("different dimensions"),
        "{e}"
    );
    // a component varied and replaced at once, and two FMUs under one label
    let vary = format!("wind={},{}", wind.display(), wind.display());
    let e = refused(vary, Vec::new());
    assert!(e.contains("two FMUs are labelled Wind"), "{e}");
    let vary = format!("wind={}", wind.display());
    let replace = vec![format!("wind={}", wind.display())];
    let e = refused(vary, replace);
    assert!(
        e.contains("both varied") && e.contains("and replaced"),
        "{e}"
    );
    // the FMUs cross the other factors, varying slowest
    let vary = format!("wind=a={},b={}", wind.display(), wind.display());
    let sweep = Sweep::new(among(vary, Vec::new())).unwrap();
    assert_eq!(sweep.len(), 4);
    let labels: Vec<Vec<String>> = (0..4).map(|i| sweep.labels(i)).collect();
    assert_eq!(labels, [["a"], ["a"], ["b"], ["b"]]);
    assert_eq!(sweep.point(1), sweep.point(3));
    assert_eq!(sweep.columns()[..3], ["run", "wind", "wind.gust.peak"]);
}
