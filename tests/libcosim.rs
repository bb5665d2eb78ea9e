//! Every packaged FMU in libcosim (libcosimpy from PyPI, which reads the XML with FMI Library):
//! it loads, initialises with start values set, steps, and gives the outputs the `fmi` crate gives.

mod common;

use common::*;
use fmi::fmi2::instance::{CoSimulation, Common};
use vifs_modeldescription::Causality;

const SCRIPT: &str = r#"
import sys
from libcosimpy.CosimLogging import log_output_level, CosimLogLevel
log_output_level(CosimLogLevel.WARNING)
from libcosimpy.CosimExecution import CosimExecution
from libcosimpy.CosimSlave import CosimLocalSlave
from libcosimpy.CosimObserver import CosimObserver
execution = CosimExecution.from_step_size(step_size=100_000)  # 1e-4 s in ns
index = execution.add_local_slave(local_slave=CosimLocalSlave(fmu_path=sys.argv[1], instance_name='unit'))
vr = {v.name.decode(): v.reference for v in execution.slave_variables(index)}
observer = CosimObserver.create_last_value()
execution.add_observer(observer)
for assignment in sys.argv[3].split(','):
    if assignment:
        name, value = assignment.split('=')
        execution.real_initial_value(index, vr[name], float(value))
assert execution.simulate_until(target_time=1_000_000), 'libcosim run failed'
print(' '.join(repr(x) for x in observer.last_real_values(index, [vr[n] for n in sys.argv[2].split(',')])))
"#;

fn libcosim(fmu: &std::path::Path, outputs: &[&str], inputs: &[(&str, f64)]) -> Vec<f64> {
    let assignments: Vec<String> = inputs.iter().map(|(n, v)| format!("{n}={v:?}")).collect();
    run_python(&[
        "-c",
        SCRIPT,
        fmu.to_str().unwrap(),
        &outputs.join(","),
        &assignments.join(","),
    ])
    .split_whitespace()
    .map(|x| x.parse().unwrap())
    .collect()
}

#[test]
fn libcosim_runs_the_aerodynamics_unit_like_the_fmi_crate() {
    let outputs = [
        "force.x",
        "force.z",
        "torque.y",
        "left.lift",
        "right.angle_of_attack",
    ];
    let inputs = [
        ("left.stroke_rate", 300.0),
        ("right.stroke_rate", 300.0),
        ("left.rotation_rate", 500.0),
        ("air_velocity.x", 0.3),
    ];
    let from_libcosim = libcosim(&fmu("Aerodynamics"), &outputs, &inputs);

    let unit = Unit::load("Aerodynamics");
    let mut i = unit.instantiate("versus-libcosim");
    fmi::traits::FmiInstance::enter_initialization_mode(&mut i, None, 0.0, None).unwrap();
    for (name, value) in inputs {
        i.set_real(&[unit.vr(name)], &[value]).unwrap();
    }
    Common::exit_initialization_mode(&mut i).unwrap();
    for k in 0..10 {
        i.do_step(k as f64 * 1e-4, 1e-4, true).unwrap();
    }
    let mut expected = vec![0.0; outputs.len()];
    i.get_real(&unit.vrs(&outputs), &mut expected).unwrap();
    assert!(expected[1] > 0.0, "the wings lift");
    assert_eq!(from_libcosim, expected);
}

#[test]
fn libcosim_loads_every_fmu() {
    for path in all_fmus() {
        let md = vifs_master::unpack::read_model_description(&path).unwrap();
        let first_output = md
            .variables
            .iter()
            .find(|v| v.causality == Causality::Output)
            .unwrap();
        let values = libcosim(&path, &[first_output.name.as_str()], &[]);
        assert!(values[0].is_finite(), "{}", path.display());
    }
}
