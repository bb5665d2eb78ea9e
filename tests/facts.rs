//! One value for one fact across units: a fact such as `insect.mass` reaches every unit that
//! states it (the body and the controller's model) in the own master (parameter sets, `--set`,
//! sweeps), in libcosim and, through its `parameter_set` argument, in fmpy.

mod common;

use std::path::{Path, PathBuf};

use common::*;
use vifs_master::run::{Observer, Options, simulate_observed};
use vifs_master::ssp::{Package, SYSTEMS, Value, parse_ssv, write_ssp};
use vifs_master::sweep::{Spec, Status, Sweep};

const SETS: [&str; 3] = ["MFI", "Drosophila", "RoboBee"];

fn package(name: &str) -> PathBuf {
    let path = root().join("target/ssp").join(format!("{name}.ssp"));
    assert!(
        path.exists(),
        "run `cargo run -p vifs-cli -- package` first"
    );
    path
}

fn output(test: &str) -> PathBuf {
    let dir = root().join("target/test-output/facts").join(test);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The value of the fact `name` in the package's set `set` (its system-level SSV).
fn fact(package: &Path, set: &str, name: &str) -> f64 {
    let mut p = Package::open(package).unwrap();
    let text = String::from_utf8(p.read(&format!("resources/{set}/facts.ssv")).unwrap()).unwrap();
    match parse_ssv(&text)
        .unwrap()
        .into_iter()
        .find(|(n, _)| n == name)
    {
        Some((_, Value::Real(x))) => x,
        other => panic!("{set}: {name} is {other:?}"),
    }
}

/// Reads parameters once the system is initialised (through the FMUs' fmi2GetReal).
struct ReadBack {
    names: Vec<&'static str>,
    values: Vec<f64>,
}

impl Observer for ReadBack {
    fn initial(
        &mut self,
        read: &mut dyn FnMut(&str) -> Result<f64, vifs_master::error::Error>,
    ) -> Result<(), vifs_master::error::Error> {
        self.values = self
            .names
            .iter()
            .map(|n| read(n))
            .collect::<Result<_, _>>()?;
        Ok(())
    }
    fn start(&mut self, _: &[String]) -> Result<(), vifs_master::error::Error> {
        Ok(())
    }
    fn observe(&mut self, _: f64, _: &[f64]) -> Result<(), vifs_master::error::Error> {
        Ok(())
    }
}

/// The parameters `names` of the tunnel system, read back from its FMUs under `options`.
fn read_back(options: Options, names: &[&'static str]) -> Result<Vec<f64>, String> {
    let mut observer = ReadBack {
        names: names.to_vec(),
        values: Vec::new(),
    };
    let options = Options {
        stop_time: Some(1e-3),
        ..options
    };
    simulate_observed(&package("tunnel"), &options, &mut [&mut observer])
        .map_err(|f| f.error.chain())?;
    Ok(observer.values)
}

#[test]
fn a_sweep_of_mass_and_wing_length_gives_the_body_and_the_controller_the_same_insect() {
    // ±20% mass, ±10% wing length about each set, 50 Latin-hypercube designs: each design's
    // values read back from the body, the aerodynamics and the controller's model. The flight
    // is cut to 20 ms: the values are set at initialisation, and one wingbeat shows they fly.
    let tunnel = package("tunnel");
    for set in SETS {
        let (m, r) = (
            fact(&tunnel, set, "insect.mass"),
            fact(&tunnel, set, "insect.wing.length"),
        );
        let metric = |name: &str, divisor: &str| format!("{name}=final:body.position.x/{divisor}");
        let sweep = Sweep::new(Spec {
            package: tunnel.clone(),
            vary: vec![
                format!("insect.mass={:?}:{:?}", 0.8 * m, 1.2 * m),
                format!("insect.wing.length={:?}:{:?}", 0.9 * r, 1.1 * r),
            ],
            metrics: vec![
                "x=final:body.position.x".into(),
                metric("body", "body.mass"),
                metric("model", "controller.model.mass"),
                metric("aero", "aero.wing.length"),
                metric("model_wing", "controller.model.wing.length"),
            ],
            samples: Some(50),
            seed: 24,
            parameter_set: Some(set.into()),
            stop_time: Some(0.02),
            ..Spec::default()
        })
        .unwrap();
        assert_eq!(sweep.len(), 50);
        // the table's units: a fact's from its targets, a metric's its signal's over its divisor's
        let unit = |u: &str| Some(u.to_owned());
        #[rustfmt::skip]
        let units = [None, unit("kg"), unit("m"), unit("m"), unit("m/kg"), unit("m/kg"),
            unit("1"), unit("1"), None, unit("s"), None, None, unit("s")];
        assert_eq!(sweep.units(), units, "{:?}", sweep.columns());
        let (mut low, mut high) = ([f64::INFINITY; 2], [0.0f64; 2]);
        let mut refused = 0;
        for i in 0..sweep.len() {
            let row = sweep.run_point(i, None, None);
            // a design whose trim needs more stroke than its wings fly is refused by the
            // controller at initialisation (Drosophila's heaviest short-winged design)
            if row.status == Status::Failed && row.error.contains("cannot hover") {
                refused += 1;
                assert!(
                    refused <= 1,
                    "{set}: more than one design refused: {}",
                    row.error
                );
                continue;
            }
            assert_eq!(row.status, Status::Ok, "{set} run {i}: {}", row.error);
            let [x, by_body, by_model, by_aero, by_model_wing] = row.metrics[..] else {
                panic!("{:?}", row.metrics)
            };
            let (mass, length) = (row.parameters[0], row.parameters[1]);
            assert!(x > 0.0, "{set} run {i}: the insect flies down the tunnel");
            // the same x over the same mass: the two units hold the same bits
            assert_eq!(
                by_body, by_model,
                "{set} run {i}: body.mass against the model's"
            );
            assert_eq!(by_aero, by_model_wing, "{set} run {i}: wing length");
            assert!(
                (x / by_body / mass - 1.0).abs() < 1e-12,
                "{set} run {i}: the design's mass"
            );
            assert!(
                (x / by_aero / length - 1.0).abs() < 1e-12,
                "{set} run {i}: its wing"
            );
            for (k, rel) in [mass / m, length / r].into_iter().enumerate() {
                low[k] = low[k].min(rel);
                high[k] = high[k].max(rel);
            }
        }
        // the designs span the ranges (a Latin hypercube puts one in each fiftieth)
        assert!(
            low[0] < 0.81 && high[0] > 1.19,
            "{set}: mass {low:?} {high:?}"
        );
        assert!(
            low[1] < 0.905 && high[1] > 1.095,
            "{set}: wing {low:?} {high:?}"
        );
    }
}

#[test]
fn a_fact_sets_every_target_and_a_component_name_after_it_one() {
    let names = [
        "eyes.tunnel.width",
        "controller.tunnel.width",
        "body.mass",
        "controller.model.mass",
    ];
    let with = |assignments: &[&str]| {
        read_back(
            Options {
                parameter_set: Some("RoboBee".into()),
                assignments: assignments.iter().map(|a| a.to_string()).collect(),
                ..Options::default()
            },
            &names,
        )
        .unwrap()
    };
    let robobee = fact(&package("tunnel"), "RoboBee", "insect.mass");
    assert_eq!(with(&[]), [0.1, 0.1, robobee, robobee]);
    // a controller told the wrong width: the eyes keep the tunnel's
    assert_eq!(
        with(&[
            "tunnel.width=0.12",
            "insect.mass=9e-5",
            "controller.tunnel.width=0.4"
        ]),
        [0.12, 0.4, 9e-5, 9e-5]
    );
    // in order: the fact after the component's name sets both again
    assert_eq!(
        with(&["controller.tunnel.width=0.4", "tunnel.width=0.12"])[..2],
        [0.12, 0.12]
    );
    let e = read_back(
        Options {
            assignments: vec!["insect.mas=1e-4".into()],
            ..Options::default()
        },
        &names,
    )
    .unwrap_err();
    assert!(
        e.contains("no component insect") && e.contains("insect.mass"),
        "{e}"
    );
}

/// The shipped sets in `dir`, each passed through `edit` (by set name).
fn sets_edited(dir: &Path, edit: impl Fn(&str, String) -> String) -> PathBuf {
    let sets = dir.join("sets");
    std::fs::create_dir_all(&sets).unwrap();
    for set in SETS {
        let text = std::fs::read_to_string(root().join(format!("ssp/{set}.ssv"))).unwrap();
        std::fs::write(sets.join(format!("{set}.ssv")), edit(set, text)).unwrap();
    }
    sets
}

/// A change to a set's text.
type Edit<'a> = &'a dyn Fn(String) -> String;

fn tunnel_spec() -> &'static vifs_master::ssp::SystemSpec {
    SYSTEMS.iter().find(|s| s.name == "tunnel").unwrap()
}

#[test]
fn a_set_that_lacks_a_fact_or_states_a_target_is_refused_with_the_names() {
    let dir = output("refused");
    let drop_lines = |text: String, names: &[&str]| {
        text.lines()
            .filter(|l| !names.iter().any(|n| l.contains(&format!("name=\"{n}\""))))
            .map(|l| format!("{l}\n"))
            .collect::<String>()
    };
    let restated = |text: String| {
        text.replace(
            "<ssv:Parameters>",
            "<ssv:Parameters>\n    <ssv:Parameter name=\"controller.model.mass\"><ssv:Real value=\"1e-4\"/></ssv:Parameter>",
        )
    };
    let typo = |text: String| text.replace("\"insect.wing.r1\"", "\"insect.wing.r_1\"");
    let cases: [(&str, Edit, &str); 3] = [
        (
            "Drosophila",
            &|text| drop_lines(text, &["tunnel.width", "insect.mass"]),
            "lacks insect.mass, tunnel.width, which the tunnel system needs",
        ),
        // the model's mass stated by its own name beside the fact: two values for one fact
        ("RoboBee", &restated, "give insect.mass instead"),
        ("MFI", &typo, "insect.wing.r_1 is neither a fact"),
    ];
    for (edited, edit, why) in cases {
        let sets = sets_edited(
            &dir,
            |set, text| if set == edited { edit(text) } else { text },
        );
        let e = write_ssp(tunnel_spec(), &fmu_dir(), &sets, "MFI", &dir)
            .unwrap_err()
            .chain();
        assert!(
            e.contains(&format!("{edited}.ssv")) && e.contains(why),
            "{e}"
        );
    }
    // the same at load: a set file of one's own
    let file = dir.join("no-tunnel.ssv");
    let text = std::fs::read_to_string(root().join("ssp/MFI.ssv")).unwrap();
    std::fs::write(&file, drop_lines(text, &["tunnel.speed", "gust.peak"])).unwrap();
    let e = read_back(
        Options {
            parameter_set: Some(file.to_str().unwrap().into()),
            ..Options::default()
        },
        &["body.mass"],
    )
    .unwrap_err();
    assert!(
        e.contains("lacks tunnel.speed, gust.peak, which the tunnel system needs"),
        "{e}"
    );
}

#[test]
fn a_set_file_of_facts_goes_over_the_bound_set() {
    // Drosophila's file on the MFI-bound package: its facts reach every target, and the tunnel
    // system's own values (the bound files') stay
    let values = read_back(
        Options {
            parameter_set: Some(root().join("ssp/Drosophila.ssv").to_str().unwrap().into()),
            ..Options::default()
        },
        &[
            "body.mass",
            "controller.model.mass",
            "wind.gust.peak",
            "eyes.grating.period",
        ],
    )
    .unwrap();
    assert_eq!(values, [1.1e-6, 1.1e-6, 0.41, 0.05]);
}

/// The tunnel and free-flight packages bound to RoboBee (the shipped ones are bound to the MFI,
/// whose values are the FMUs' defaults, so a master that dropped them would go unnoticed).
fn bound_to_robobee(test: &str) -> (PathBuf, PathBuf) {
    let dir = output(test);
    let write = |name: &str| {
        let spec = SYSTEMS.iter().find(|s| s.name == name).unwrap();
        write_ssp(spec, &fmu_dir(), &root().join("ssp"), "RoboBee", &dir).unwrap()
    };
    (write("tunnel"), write("free_flight"))
}

#[test]
fn libcosim_reads_the_expanded_values() {
    let (tunnel, _) = bound_to_robobee("libcosim");
    let script = r#"
import sys
from libcosimpy.CosimLogging import log_output_level, CosimLogLevel
log_output_level(CosimLogLevel.WARNING)
from libcosimpy.CosimExecution import CosimExecution
from libcosimpy.CosimObserver import CosimObserver
execution = CosimExecution.from_ssp_file(ssp_path=sys.argv[1], step_size=100_000)
observer = CosimObserver.create_last_value()
execution.add_observer(observer)
execution.step(1)
index = {i.name.decode(): i.index for i in execution.slave_infos()}
for name in sys.argv[2].split(','):
    c, v = name.split('.', 1)
    ref = {x.name.decode(): x.reference for x in execution.slave_variables(index[c])}[v]
    print(observer.last_real_values(index[c], [ref])[0])
"#;
    let names = [
        "body.mass",
        "controller.model.mass",
        "aero.wing.length",
        "controller.model.wing.length",
        "eyes.tunnel.width",
        "controller.tunnel.width",
        "wind.gust.peak",
    ];
    let got: Vec<f64> = run_python(&["-c", script, tunnel.to_str().unwrap(), &names.join(",")])
        .lines()
        .map(|l| l.parse().unwrap())
        .collect();
    let facts = [
        "insect.mass",
        "insect.mass",
        "insect.wing.length",
        "insect.wing.length",
    ];
    let mut expected: Vec<f64> = facts.iter().map(|f| fact(&tunnel, "RoboBee", f)).collect();
    expected.extend([
        fact(&tunnel, "RoboBee", "tunnel.width"),
        fact(&tunnel, "RoboBee", "tunnel.width"),
        fact(&tunnel, "RoboBee", "gust.peak"),
    ]);
    assert_eq!(got, expected, "libcosim: {names:?}");
    assert_eq!(got[0], 8.0e-5, "RoboBee's mass, not the FMU's default");
}

#[test]
fn fmpy_reads_the_packages_and_flies_the_expanded_values_given_as_its_parameter_set() {
    // fmpy validates the SSD, every SSV and the SSM against the SSP schemas and parses the
    // bindings, but its simulate_ssp applies none of them (it gets the FMUs' defaults, the
    // MFI's); given the components' values as its parameter_set (hierarchical names) it flies
    // RoboBee as the own master does
    let (tunnel, free_flight) = bound_to_robobee("fmpy");
    let script = r#"
import sys
from fmpy.ssp.ssd import read_ssd
from fmpy.ssp.simulation import simulate_ssp
def bound(path):
    ssd = read_ssd(path)
    values = {}
    for c in ssd.system.elements:
        for p in c.parameterBindings[0].parameterValues[0].parameters:
            values[c.name + '.' + p.name] = (p.type, p.value)
    facts = {p.name: p.value for p in ssd.system.parameterBindings[0].parameterValues[0].parameters}
    mapping = ssd.system.parameterBindings[0].parameterMapping[0].mappingEntries
    for m in mapping:
        number = lambda v: {'true': 1.0, 'false': 0.0}[v] if v in ('true', 'false') else float(v)
        assert number(values[m.target][1]) == number(facts[m.source]), (m.source, m.target)
    return values, len(mapping)
values, entries = bound(sys.argv[1])
print(entries, values['body.mass'][1], values['controller.model.mass'][1])
values, _ = bound(sys.argv[2])
class Set:
    def __init__(self, values):
        class P:
            def __init__(self, name, value):
                self.name, self.value = name, value
        # fmpy sets a Boolean from value != 0.0: give it a number
        self.parameters = [P(n, {'true': 1.0, 'false': 0.0}.get(v, v)) for n, (t, v) in values.items()]
stop = float(sys.argv[3])
for parameter_set in [None, Set(values)]:
    result = simulate_ssp(sys.argv[2], stop_time=stop, step_size=1e-4, parameter_set=parameter_set)
    print(result['aero.force.z'].mean())
"#;
    let out = run_python(&[
        "-c",
        script,
        tunnel.to_str().unwrap(),
        free_flight.to_str().unwrap(),
        "0.05",
    ]);
    let lines: Vec<&str> = out.lines().collect();
    let first: Vec<f64> = lines[0]
        .split_whitespace()
        .map(|x| x.parse().unwrap())
        .collect();
    assert!(
        first[0] >= 40.0,
        "the tunnel's mapping entries: {}",
        first[0]
    );
    assert_eq!(
        (first[1], first[2]),
        (8.0e-5, 8.0e-5),
        "RoboBee's mass in both bindings"
    );
    let (defaults, given): (f64, f64) = (lines[1].parse().unwrap(), lines[2].parse().unwrap());
    let ours = {
        struct MeanLift(Vec<f64>, usize);
        impl Observer for MeanLift {
            fn start(&mut self, columns: &[String]) -> Result<(), vifs_master::error::Error> {
                self.1 = columns.iter().position(|c| c == "aero.force.z").unwrap();
                Ok(())
            }
            fn observe(&mut self, _: f64, values: &[f64]) -> Result<(), vifs_master::error::Error> {
                self.0.push(values[self.1]);
                Ok(())
            }
        }
        let mut lift = MeanLift(Vec::new(), 0);
        let options = Options {
            stop_time: Some(0.05),
            hold_inputs: true,
            ..Options::default()
        };
        simulate_observed(&free_flight, &options, &mut [&mut lift]).unwrap();
        // fmpy records the outputs after each step, not those at the start
        lift.0.remove(0);
        lift.0.iter().sum::<f64>() / lift.0.len() as f64
    };
    println!(
        "mean lift over 50 ms: own {ours:.4e} N, fmpy given the set {given:.4e} N, fmpy alone {defaults:.4e} N"
    );
    assert!(
        (given / ours - 1.0).abs() < 0.02,
        "fmpy {given} against {ours}"
    );
    assert!(
        (defaults / ours - 1.0).abs() > 0.1,
        "fmpy alone flies the MFI: {defaults}"
    );
}

#[test]
fn the_wing_model_chooses_the_controllers_model_of_the_drive() {
    // `wings.model` is one fact with two targets, the WingActuator's model and the controller's
    // model of the drive. Seen through a set with no actuator: under model 2 the controller,
    // set up before the wings, refuses the drive it is told to model; told the kinematic
    // wings' bounds instead (its own name after the fact), the wings refuse it
    let refusal = |assignments: &[&str]| {
        read_back(
            Options {
                parameter_set: Some("RoboBee".into()),
                assignments: assignments.iter().map(|a| a.to_string()).collect(),
                ..Options::default()
            },
            &["body.mass"],
        )
        .unwrap_err()
    };
    let unavailable = "insect.actuator.available=false";
    let e = refusal(&["wings.model=2", unavailable]);
    assert!(
        e.contains("model.drive = 2") && e.contains("available"),
        "{e}"
    );
    let e = refusal(&["wings.model=2", unavailable, "controller.model.drive=1"]);
    assert!(
        !e.contains("model.drive = 2") && e.contains("available"),
        "{e}"
    );
    // a sweep over the fact: the same, design by design
    let sweep = Sweep::new(Spec {
        package: package("tunnel"),
        vary: vec!["wings.model=1,2".into()],
        metrics: vec!["x=final:body.position.x".into()],
        parameter_set: Some("RoboBee".into()),
        assignments: vec![unavailable.into()],
        stop_time: Some(0.01),
        ..Spec::default()
    })
    .unwrap();
    let rows: Vec<_> = (0..2).map(|i| sweep.run_point(i, None, None)).collect();
    assert_eq!(rows[0].status, Status::Ok, "{}", rows[0].error);
    assert!(
        rows[1].status == Status::Failed && rows[1].error.contains("model.drive = 2"),
        "{:?}",
        rows[1]
    );
    // a set that states it: both targets in the package's component files, which libcosim
    // applies and fmpy is given (the tests above)
    let dir = output("wing-model");
    let sets = sets_edited(&dir, |set, text| {
        if set == "RoboBee" {
            text.replace(
                "<ssv:Parameters>",
                "<ssv:Parameters>\n    <ssv:Parameter name=\"wings.model\"><ssv:Integer value=\"2\"/></ssv:Parameter>",
            )
        } else {
            text
        }
    });
    let tunnel = write_ssp(tunnel_spec(), &fmu_dir(), &sets, "RoboBee", &dir).unwrap();
    let mut p = Package::open(&tunnel).unwrap();
    for (file, name) in [("wings", "model"), ("controller", "model.drive")] {
        let text =
            String::from_utf8(p.read(&format!("resources/RoboBee/{file}.ssv")).unwrap()).unwrap();
        let values = parse_ssv(&text).unwrap();
        assert_eq!(
            values.iter().find(|(n, _)| n == name).map(|(_, v)| v),
            Some(&Value::Integer(2)),
            "{file}.{name}"
        );
    }
}
