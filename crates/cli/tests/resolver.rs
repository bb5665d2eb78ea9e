//! One resolved system for every front end: a package's values are those of
//! `vifs_master::system`'s merge rule, whether the package is simulated, animated or plotted.

mod common;

use std::io::{Read, Write};
use std::path::{Path, PathBuf};

use common::{package, root, vifs};
use vifs_master::error::Error;
use vifs_master::run::{Observer, Options, simulate_observed};
use vifs_master::ssp::Value;
use vifs_master::system::{Choice, System};

/// A fresh folder of this test binary's for `name`.
fn out(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("vifs-resolver-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The inline values that make the free-flight insect another: longer, broader wings on a
/// longer body.
const INLINE: [(&str, &str, f64); 3] = [
    ("aero", "wing.length", 0.014),
    ("aero", "wing.mean_chord", 0.004),
    ("body", "shape.length", 0.013),
];

/// free_flight.ssp as a hand-written SSD would give it: no system-level set (no facts), each
/// component's bound file, and the [`INLINE`] values after them.
fn hand_written(path: &Path) {
    let mut archive =
        zip::ZipArchive::new(std::fs::File::open(package("free_flight")).unwrap()).unwrap();
    let mut zip = zip::ZipWriter::new(std::fs::File::create(path).unwrap());
    let options = zip::write::SimpleFileOptions::default();
    for i in 0..archive.len() {
        let mut entry = archive.by_index(i).unwrap();
        let mut data = Vec::new();
        entry.read_to_end(&mut data).unwrap();
        let name = entry.name().unwrap().to_string();
        if name == "SystemStructure.ssd" {
            data = edited(&String::from_utf8(data).unwrap()).into_bytes();
        }
        zip.start_file(name, options).unwrap();
        zip.write_all(&data).unwrap();
    }
    zip.finish().unwrap();
}

fn edited(ssd: &str) -> String {
    let system = ssd.find("<ssd:System ").unwrap();
    let facts = system + ssd[system..].find("<ssd:ParameterBindings>").unwrap();
    let elements = facts + ssd[facts..].find("<ssd:Elements>").unwrap();
    let mut text = format!("{}{}", &ssd[..facts], &ssd[elements..]);
    for component in ["aero", "body"] {
        let values: String = INLINE
            .iter()
            .filter(|(c, _, _)| *c == component)
            .map(|(_, name, x)| {
                format!("<ssv:Parameter name=\"{name}\"><ssv:Real value=\"{x}\"/></ssv:Parameter>")
            })
            .collect();
        let inline = format!(
            "<ssd:ParameterBinding><ssd:ParameterValues><ssv:ParameterSet version=\"1.0\" \
             name=\"inline\"><ssv:Parameters>{values}</ssv:Parameters></ssv:ParameterSet>\
             </ssd:ParameterValues></ssd:ParameterBinding>"
        );
        let bound = format!("<ssd:ParameterBinding source=\"resources/MFI/{component}.ssv\"/>");
        assert!(text.contains(&bound), "{bound}");
        text = text.replace(&bound, &format!("{bound}{inline}"));
    }
    text
}

/// Reads the values the FMU instances hold once initialised.
struct Held(Vec<(String, f64)>);

impl Observer for Held {
    fn initial(&mut self, read: &mut dyn FnMut(&str) -> Result<f64, Error>) -> Result<(), Error> {
        for (component, variable, _) in INLINE {
            let name = format!("{component}.{variable}");
            let value = read(&name)?;
            self.0.push((name, value));
        }
        Ok(())
    }
    fn start(&mut self, _: &[String]) -> Result<(), Error> {
        Ok(())
    }
    fn observe(&mut self, _: f64, _: &[f64]) -> Result<(), Error> {
        Ok(())
    }
}

#[test]
fn inline_ssd_values_make_the_insect_simulated_animated_and_resolved_alike() {
    let dir = out("inline");
    let path = dir.join("inline.ssp");
    hand_written(&path);
    let system = System::open(&path, &Choice::default()).unwrap();
    for (component, variable, x) in INLINE {
        let c = system.component(component).unwrap();
        assert_eq!(
            c.value(variable),
            Some(Value::Real(x)),
            "{component}.{variable}"
        );
    }
    // what the simulated FMUs hold
    let options = Options {
        stop_time: Some(0.001),
        unpack_dir: Some(dir.clone()),
        ..Options::default()
    };
    let mut held = Held(Vec::new());
    simulate_observed(&path, &options, &mut [&mut held]).unwrap();
    let expected: Vec<(String, f64)> = INLINE
        .iter()
        .map(|(c, v, x)| (format!("{c}.{v}"), *x))
        .collect();
    assert_eq!(held.0, expected);
    // what the animation draws: the same insect, not the bound set's
    let geometry = vifs_cli::animate::geometry(&system).unwrap();
    assert_eq!(
        [
            geometry.wing_length,
            geometry.mean_chord,
            geometry.body_length
        ],
        INLINE.map(|(_, _, x)| x)
    );
    let bound = System::open(&package("free_flight"), &Choice::default()).unwrap();
    let mfi = vifs_cli::animate::geometry(&bound).unwrap();
    assert_ne!(mfi.wing_length, geometry.wing_length);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn an_override_goes_over_a_fact_and_the_fact_over_the_bound_set() {
    let choice = Choice {
        parameter_set: None,
        assignments: vec![
            "insect.wing.length=0.012".into(),
            "aero.wing.length=0.015".into(),
        ],
        ..Choice::default()
    };
    let system = System::open(&package("hover"), &choice).unwrap();
    let value = |c: &str, v: &str| system.component(c).unwrap().value(v);
    // the fact sets each target, the component's own name after it only its own
    assert_eq!(value("aero", "wing.length"), Some(Value::Real(0.015)));
    assert_eq!(
        value("controller", "model.wing.length"),
        Some(Value::Real(0.012))
    );
    // a carried set replaces the bound one
    let robobee = System::open(&package("hover"), &Choice::set(Some("RoboBee".into()))).unwrap();
    let mfi = System::open(&package("hover"), &Choice::default()).unwrap();
    let mass = |s: &System| s.component("body").unwrap().value("mass");
    assert_ne!(mass(&robobee), mass(&mfi));
    let refused = System::open(&package("hover"), &Choice::set(Some("Bee".into()))).unwrap_err();
    assert_eq!(refused.kind(), vifs_master::error::Kind::Parameter);
    assert!(
        refused.to_string().contains("no parameter set Bee"),
        "{refused}"
    );
}

#[test]
fn a_failed_run_says_its_kind_and_a_sweep_row_keeps_it() {
    use vifs_master::error::Kind;
    use vifs_master::sweep::{Spec, Status, Sweep};
    let spec = Spec {
        package: package("free_flight"),
        vary: vec!["aero.wing.length=0.011,-0.011".into()],
        metrics: vec!["z=final:body.position.z".into()],
        stop_time: Some(0.002),
        ..Spec::default()
    };
    let design = Sweep::new(spec).unwrap();
    let dir = out("kinds");
    let ok = design.run_point(0, Some(&dir), None);
    assert_eq!((ok.status, ok.kind), (Status::Ok, None));
    let refused = design.run_point(1, Some(&dir), None);
    assert_eq!(refused.status, Status::Failed);
    assert_eq!(refused.kind, Some(Kind::Parameter), "{}", refused.error);
    assert!(
        refused.error.contains("outside its range"),
        "{}",
        refused.error
    );
    // the same through the run's own error
    let options = Options {
        stop_time: Some(-1.0),
        ..Options::default()
    };
    let failure = simulate_observed(&package("free_flight"), &options, &mut []).unwrap_err();
    assert_eq!(
        (failure.error.kind(), failure.stepping),
        (Kind::Experiment, false)
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_single_fmu_is_a_system_of_one_component_with_its_own_experiment() {
    let fmu = root().join("target/fmu/Wind.fmu");
    let system = System::open(&fmu, &Choice::default()).unwrap();
    assert_eq!(system.names(), ["Wind"]);
    assert_eq!(system.ssd().stop_time, Some(1.0));
    let wind = system.component("Wind").unwrap();
    assert_eq!(wind.value("gust.peak"), Some(Value::Real(0.5)));
    assert!(wind.given().is_empty(), "{:?}", wind.given());
    let dir = out("single");
    let csv = dir.join("wind.csv");
    let (ok, _, err) = vifs(&[
        "simulate",
        fmu.to_str().unwrap(),
        "--set",
        "Wind.gust.peak=2",
        "--output",
        csv.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    let results = vifs_master::table::read_results(&csv).unwrap();
    // the one-minus-cosine gust at its middle (0.5 s + 0.1 s) is its peak, along y
    let middle = results["time"].iter().position(|&t| t == 0.6).unwrap();
    assert_eq!(results["Wind.wind.y"][middle], 2.0);
    assert_eq!(results["time"].last(), Some(&1.0));
    let refused = System::open(&fmu, &Choice::set(Some("MFI".into()))).unwrap_err();
    assert!(
        refused.to_string().contains("no parameter set MFI"),
        "{refused}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_refused_sweep_says_its_kind() {
    use vifs_master::error::Kind;
    use vifs_master::sweep::{Spec, Sweep};
    let spec = |vary: &str, max_runs: Option<u64>| Spec {
        package: package("free_flight"),
        vary: vec![vary.into()],
        metrics: vec!["z=final:body.position.z".into()],
        max_runs,
        ..Spec::default()
    };
    for (vary, max_runs, kind, said) in [
        (
            "aero.wing.lenght=0.01,0.02",
            None,
            Kind::UnknownName,
            "did you mean",
        ),
        (
            "aero.wing.length=0.01,x",
            None,
            Kind::Parameter,
            "--vary aero.wing.length",
        ),
        (
            "aero.wing.length=0.01:0.02:5",
            Some(2),
            Kind::Experiment,
            "--max-runs 2",
        ),
    ] {
        let Err(e) = Sweep::new(spec(vary, max_runs)) else {
            panic!("{vary} is refused")
        };
        assert_eq!(e.kind(), kind, "{vary}: {}", e.chain());
        assert!(e.chain().contains(said), "{vary}: {}", e.chain());
    }
}
