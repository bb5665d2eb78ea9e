//! The same SSP package with the same step in three masters: the project's own (`vifs simulate`),
//! an fmpy loop over FMU2Slave instances (Gauss-Seidel in the same order) and libcosim (whose
//! fixed-step algorithm exchanges values between steps, Jacobi-style).

mod common;

use std::process::Command;

use common::*;

const COLUMNS: [&str; 4] = [
    "body.position.z",
    "body.velocity.x",
    "body.pitch",
    "aero.force.z",
];
const STOP: f64 = 0.05;

fn package(name: &str) -> std::path::PathBuf {
    let path = root().join("target/ssp").join(format!("{name}.ssp"));
    assert!(
        path.exists(),
        "run `cargo run -p vifs-cli -- package` first"
    );
    path
}

/// Rows of COLUMNS at t = 0, h, 2h, ... from the project's master.
fn own(name: &str) -> Vec<Vec<f64>> {
    let csv = root().join(format!("target/test-output/masters-{name}.csv"));
    std::fs::create_dir_all(csv.parent().unwrap()).unwrap();
    let options = vifs_cli::master::Options {
        stop_time: Some(STOP),
        output: Some(csv.clone()),
        ..Default::default()
    };
    vifs_cli::master::simulate(&package(name), &options).unwrap();
    let text = std::fs::read_to_string(csv).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines
        .next()
        .unwrap()
        .split(',')
        .map(|h| h.trim_matches('"'))
        .collect();
    let index: Vec<usize> = COLUMNS
        .iter()
        .map(|c| header.iter().position(|h| h == c).unwrap())
        .collect();
    lines
        .map(|l| l.split(',').collect::<Vec<_>>())
        .map(|f| index.iter().map(|&i| f[i].parse().unwrap()).collect())
        .collect()
}

fn python(script: &str, args: &[&str]) -> Vec<Vec<f64>> {
    let out = Command::new(common::python())
        .arg("-c")
        .arg(script)
        .args(args)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout)
        .unwrap()
        .lines()
        .map(|l| l.split_whitespace().map(|x| x.parse().unwrap()).collect())
        .collect()
}

const FMPY_LOOP: &str = r#"
import sys, zipfile, tempfile, os, xml.etree.ElementTree as ET
from fmpy import read_model_description, extract
from fmpy.fmi2 import FMU2Slave
ssp, stop, columns = sys.argv[1], float(sys.argv[2]), sys.argv[3].split(',')
ns = {'ssd': 'http://ssp-standard.org/SSP1/SystemStructureDescription', 'ssv': 'http://ssp-standard.org/SSP1/SystemStructureParameterValues'}
tmp = tempfile.mkdtemp()
zipfile.ZipFile(ssp).extractall(tmp)
root = ET.parse(os.path.join(tmp, 'SystemStructure.ssd')).getroot()
step = float(root.find('.//{*}FixedStepAlgorithm').get('baseStepSize'))
units = {}
order = []
for c in root.iter('{%s}Component' % ns['ssd']):
    name, path = c.get('name'), os.path.join(tmp, c.get('source'))
    md = read_model_description(path)
    vr = {v.name: (v.valueReference, v.type) for v in md.modelVariables}
    s = FMU2Slave(guid=md.guid, unzipDirectory=extract(path), modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
    s.instantiate()
    for b in c.iter('{%s}ParameterBinding' % ns['ssd']):
        for p in ET.parse(os.path.join(tmp, b.get('source'))).getroot().iter('{%s}Parameter' % ns['ssv']):
            value = p[0]
            ref, kind = vr[p.get('name')]
            text = value.get('value')
            if kind == 'Real': s.setReal([ref], [float(text)])
            elif kind == 'Integer': s.setInteger([ref], [int(text)])
            elif kind == 'Boolean': s.setBoolean([ref], [text == 'true'])
    s.setupExperiment(startTime=0.0, stopTime=stop)
    s.enterInitializationMode()
    units[name] = (s, vr)
    order.append(name)
for name in order:
    units[name][0].exitInitializationMode()
links = [(k.get('startElement'), k.get('startConnector'), k.get('endElement'), k.get('endConnector')) for k in root.iter('{%s}Connection' % ns['ssd'])]
n = int(round(stop / step))
for k in range(n + 1):
    t = k * step
    for name in order:  # Gauss-Seidel in the SSD's order, like vifs simulate
        for a, ac, b, bc in links:
            if b == name:
                units[b][0].setReal([units[b][1][bc][0]], units[a][0].getReal([units[a][1][ac][0]]))
    row = []
    for col in columns:
        comp, var = col.split('.', 1)
        row += units[comp][0].getReal([units[comp][1][var][0]])
    print(' '.join(repr(x) for x in row))
    if k < n:
        for name in order:
            units[name][0].doStep(t, step)
"#;

const LIBCOSIM: &str = r#"
import sys
from libcosimpy.CosimLogging import log_output_level, CosimLogLevel
log_output_level(CosimLogLevel.WARNING)
from libcosimpy.CosimExecution import CosimExecution
from libcosimpy.CosimObserver import CosimObserver
ssp, stop, columns = sys.argv[1], float(sys.argv[2]), sys.argv[3].split(',')
execution = CosimExecution.from_ssp_file(ssp_path=ssp, step_size=100_000)
observer = CosimObserver.create_last_value()
execution.add_observer(observer)
index = {i.name.decode(): i.index for i in execution.slave_infos()}
refs = {name: {v.name.decode(): v.reference for v in execution.slave_variables(i)} for name, i in index.items()}
def row():
    out = []
    for col in columns:
        comp, var = col.split('.', 1)
        out += observer.last_real_values(index[comp], [refs[comp][var]])
    return out
execution.step(1)  # libcosim initialises on the first step
for k in range(int(round(stop / 1e-4))):
    print(' '.join(repr(x) for x in row()))
    execution.step(1)
"#;

#[test]
fn own_master_and_an_fmpy_loop_give_the_same_trajectory() {
    let ours = own("free_flight");
    let theirs = python(
        FMPY_LOOP,
        &[
            package("free_flight").to_str().unwrap(),
            &STOP.to_string(),
            &COLUMNS.join(","),
        ],
    );
    assert_eq!(ours.len(), theirs.len());
    // the same FMUs, the same order, the same step: identical up to text formatting
    for (k, (a, b)) in ours.iter().zip(&theirs).enumerate() {
        for (x, y) in a.iter().zip(b) {
            assert!(
                (x - y).abs() <= 1e-12 * y.abs().max(1e-9),
                "step {k}: {x} vs {y}"
            );
        }
    }
    assert!(ours.last().unwrap()[0] > 1e-3, "the insect climbs");
}

#[test]
fn libcosim_agrees_within_its_one_step_exchange_delay() {
    for name in ["free_flight", "tethered"] {
        let ours = own(name);
        let theirs = python(
            LIBCOSIM,
            &[
                package(name).to_str().unwrap(),
                &STOP.to_string(),
                &COLUMNS.join(","),
            ],
        );
        assert!(theirs.len() >= ours.len() - 2);
        // libcosim hands each output to the next step (Jacobi), a delay of one 0.1 ms step in a
        // 6.7 ms wingbeat; over 0.05 s the climb differs by a few percent
        let (z_ours, z_theirs) = (ours[theirs.len() - 1][0], theirs.last().unwrap()[0]);
        if name == "tethered" {
            assert_eq!((z_ours, z_theirs), (0.0, 0.0), "the tether holds in both");
        } else {
            assert!(
                (z_theirs / z_ours - 1.0).abs() < 0.05,
                "{name}: climb {z_ours} vs {z_theirs}"
            );
        }
        // mean lift over the run agrees within 2%
        let mean = |rows: &[Vec<f64>]| rows.iter().map(|r| r[3]).sum::<f64>() / rows.len() as f64;
        let (l_ours, l_theirs) = (mean(&ours[..theirs.len()]), mean(&theirs));
        println!(
            "{name}: climb {z_ours:.6} m (own) vs {z_theirs:.6} m (libcosim); mean lift {l_ours:.4e} N vs {l_theirs:.4e} N"
        );
        assert!(
            (l_theirs / l_ours - 1.0).abs() < 0.02,
            "{name}: mean lift {l_ours} vs {l_theirs}"
        );
    }
}
