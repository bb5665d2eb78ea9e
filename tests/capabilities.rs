//! Each packaged FMU's `<CoSimulation>` capability flags say what the runtime does: every flag is
//! read from the modelDescription and then shown by the FMU through the `fmi` crate (the
//! interface an importer trusts them for).

mod common;

use common::*;
use fmi::fmi2::Fmi2Error;
use fmi::fmi2::instance::{CoSimulation, Common};
use fmi::traits::{FmiImport, FmiStatus};

#[test]
fn every_capability_flag_matches_what_the_runtime_does() {
    for path in all_fmus() {
        let unit = Unit::from_path(path.clone());
        let md = unit.import.model_description();
        let cs = md.co_simulation.as_ref().expect("a co-simulation FMU");
        let what = path.file_stem().unwrap().to_string_lossy().into_owned();
        // the library is the whole FMU; it keeps no process-wide state (each instance its own),
        // allocates with Rust's allocator (the callbacks' functions are never called) and answers
        // every call before returning
        assert_eq!(cs.needs_execution_tool, Some(false), "{what}");
        assert_eq!(
            cs.can_be_instantiated_only_once_per_process,
            Some(false),
            "{what}"
        );
        assert_eq!(
            cs.can_not_use_memory_management_functions,
            Some(true),
            "{what}"
        );
        assert_eq!(cs.can_run_asynchronuously, Some(false), "{what}");
        // fmi2GetRealOutputDerivatives is exported as a refusal
        assert_eq!(cs.max_output_derivative_order, Some(0), "{what}");
        assert_eq!(
            cs.can_handle_variable_communication_step_size,
            Some(true),
            "{what}"
        );
        assert_eq!(cs.can_get_and_set_fmu_state, Some(true), "{what}");
        assert_eq!(cs.can_serialize_fmu_state, Some(true), "{what}");

        let name = format!("capabilities-{what}");
        let mut a = unit.ready(&name, None);
        let mut b = unit.ready(&format!("{name}-second"), None);
        // steps of changing size, two instances side by side
        for (t, h) in [(0.0, 1e-4), (1e-4, 2.5e-4), (3.5e-4, 1e-5)] {
            a.do_step(t, h, true).unwrap();
            b.do_step(t, h, true).unwrap();
        }
        // no asynchronous step to cancel
        assert!(matches!(a.cancel_step(), Err(Fmi2Error::Error)), "{what}");
        // FMU states: taken, restored, serialised and read back
        let state = a.get_fmu_state().unwrap();
        let bytes = a.serialize_fmu_state(&state).unwrap();
        let restored = b.deserialize_fmu_state(&bytes).unwrap();
        b.set_fmu_state(&restored).ok().unwrap();
        b.do_step(3.6e-4, 1e-4, true).unwrap();

        // directional derivatives: answered exactly where the flag is true
        let variables = &md.model_variables.variables;
        let first = |causality: fmi::schema::fmi2::Causality| {
            variables
                .iter()
                .find(|v| {
                    v.causality == causality
                        && matches!(v.elem, fmi::schema::fmi2::ScalarVariableElement::Real(_))
                })
                .map(|v| v.value_reference)
        };
        let output = first(fmi::schema::fmi2::Causality::Output).expect("an output");
        // one known for one unknown (the `fmi` crate asks for equal lengths); a unit without
        // inputs is asked about its output, which it refuses either way
        let known = first(fmi::schema::fmi2::Causality::Input).unwrap_or(output);
        let mut derivative = [f64::NAN];
        let answered = a
            .get_directional_derivative(&[output], &[known], &[1.0], &mut derivative)
            .is_ok();
        assert_eq!(
            answered,
            cs.provides_directional_derivative == Some(true),
            "{what}: providesDirectionalDerivative {:?}, {}",
            cs.provides_directional_derivative,
            last_message(&name)
        );
        Common::terminate(&mut a).unwrap();
        assert_eq!(
            interpolates(&unit),
            cs.can_interpolate_inputs == Some(true),
            "{what}: canInterpolateInputs {:?}",
            cs.can_interpolate_inputs
        );
    }
}

/// Whether the unit takes `fmi2SetRealInputDerivatives` (through the master's raw calls; the
/// `fmi` crate has none) and its step then follows them: a ramp on every continuous input gives
/// other outputs than the inputs held.
fn interpolates(unit: &Unit) -> bool {
    use fmi::schema::fmi2::{Causality, ScalarVariableElement, Variability};
    use vifs_master::slave::Slave;
    let md = unit.import.model_description();
    let inputs: Vec<u32> = md
        .model_variables
        .variables
        .iter()
        .filter(|v| v.causality == Causality::Input && v.variability != Some(Variability::Discrete))
        .filter(|v| matches!(v.elem, ScalarVariableElement::Real(_)))
        .map(|v| v.value_reference)
        .collect();
    let outputs = unit.outputs();
    let after_a_step = |ramp: Option<f64>| {
        let name = format!("interpolates-{}-{ramp:?}", md.model_name);
        let mut s = Slave::instantiate(&unit.import, &name).unwrap();
        s.enter_initialization_mode(0.0, 1.0).unwrap();
        s.exit_initialization_mode().unwrap();
        if let Some(rate) = ramp {
            s.set_real_input_derivatives(&inputs, 1, &vec![rate; inputs.len()])
                .ok()?;
        }
        s.do_step(0.0, 1e-3).unwrap();
        let mut y = vec![0.0; outputs.len()];
        s.get_real(&outputs, &mut y).unwrap();
        Some(y)
    };
    if inputs.is_empty() {
        return false;
    }
    match after_a_step(Some(1e-6)) {
        Some(ramped) => ramped != after_a_step(None).unwrap(),
        None => false,
    }
}
