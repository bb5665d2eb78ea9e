//! Bad input through the `fmi` importer: each gets fmi2Error (or fmi2Discard where FMI says so)
//! with a message through the logger, and the instance keeps working or can be reset.

mod common;

use std::ffi::CString;

use common::*;
use fmi::fmi2::Fmi2Error;
use fmi::fmi2::instance::{CoSimulation, Common};
use fmi::traits::{FmiImport, FmiInstance, FmiStatus};

fn assert_error<T: std::fmt::Debug>(result: Result<T, Fmi2Error>, instance: &str, needle: &str) {
    assert!(
        matches!(result, Err(Fmi2Error::Error)),
        "expected fmi2Error, got {result:?}"
    );
    let message = last_message(instance);
    assert!(
        message.contains(needle),
        "message {message:?} should mention {needle:?}"
    );
}

/// The instance still steps and answers after the bad call.
fn still_works(unit: &Unit, instance: &mut fmi::fmi2::instance::InstanceCS, time: f64) {
    let vrs = unit.vrs(&WING_INPUTS);
    instance.set_real(&vrs, &both_wings(time)).unwrap();
    instance.do_step(time, 1e-4, true).unwrap();
    let mut lift = [0.0];
    instance
        .get_real(&[unit.vr("left.lift")], &mut lift)
        .unwrap();
    assert!(lift[0].is_finite());
}

#[test]
fn wrong_guid_is_refused_with_a_reason() {
    let unit = Unit::load("Aerodynamics");
    let binding = unit.import.binding("Aerodynamics").unwrap();
    let callbacks = fmi::fmi2::CallbackFunctions::default();
    let name = CString::new("wrong-guid").unwrap();
    let guid = CString::new("{00000000-0000-0000-0000-000000000000}").unwrap();
    let resources = CString::new(unit.import.canonical_resource_path_string()).unwrap();
    let component = unsafe {
        binding.fmi2Instantiate(
            name.as_ptr(),
            1,
            guid.as_ptr(),
            resources.as_ptr(),
            &callbacks as *const _ as *const _,
            0,
            1,
        )
    };
    assert!(component.is_null());
    assert!(
        last_message("wrong-guid").contains("GUID"),
        "{:?}",
        messages("wrong-guid")
    );
    // Model exchange is not offered.
    let real_guid = CString::new(unit.import.model_description().guid.as_str()).unwrap();
    let component = unsafe {
        binding.fmi2Instantiate(
            name.as_ptr(),
            0,
            real_guid.as_ptr(),
            resources.as_ptr(),
            &callbacks as *const _ as *const _,
            0,
            1,
        )
    };
    assert!(component.is_null());
    assert!(last_message("wrong-guid").contains("co-simulation"));
}

#[test]
fn calls_out_of_order_are_refused_and_change_nothing() {
    let unit = Unit::load("Aerodynamics");
    let name = "out-of-order";
    let mut i = unit.instantiate(name);
    assert_error(
        i.do_step(0.0, 1e-4, true),
        name,
        "fmi2DoStep may not be called in state Instantiated",
    );
    assert_error(
        i.get_real(&[unit.vr("force.z")], &mut [0.0]),
        name,
        "fmi2GetReal",
    );
    assert_error(
        Common::exit_initialization_mode(&mut i),
        name,
        "Instantiated",
    );
    assert_error(Common::terminate(&mut i), name, "fmi2Terminate");
    FmiInstance::enter_initialization_mode(&mut i, None, 0.0, None).unwrap();
    assert_error(
        i.setup_experiment(None, 0.0, None),
        name,
        "fmi2SetupExperiment",
    );
    Common::exit_initialization_mode(&mut i).unwrap();
    assert_error(
        Common::enter_initialization_mode(&mut i),
        name,
        "StepComplete",
    );
    // a fixed parameter cannot change after initialization
    assert_error(
        i.set_real(&[unit.vr("air_density")], &[1.0]),
        name,
        "air_density",
    );
    assert_error(i.set_integer(&[unit.vr("strips")], &[5]), name, "strips");
    // outputs are never set
    assert_error(i.set_real(&[unit.vr("force.z")], &[1.0]), name, "force.z");
    assert_error(i.cancel_step(), name, "fmi2CancelStep");
    still_works(&unit, &mut i, 0.0);
    Common::terminate(&mut i).unwrap();
    assert_error(i.do_step(1e-4, 1e-4, true), name, "Terminated");
    // reset goes back to the instantiated state with start values
    Common::reset(&mut i).unwrap();
    FmiInstance::enter_initialization_mode(&mut i, None, 0.0, None).unwrap();
    let mut rotation = [0.0];
    i.get_real(&[unit.vr("left.rotation")], &mut rotation)
        .unwrap();
    assert_eq!(rotation[0], std::f64::consts::FRAC_PI_4);
}

#[test]
fn unknown_and_mistyped_references_are_refused() {
    let unit = Unit::load("Aerodynamics");
    let name = "bad-references";
    let mut i = unit.ready(name, None);
    assert_error(
        i.get_real(&[9999], &mut [0.0]),
        name,
        "unknown value reference 9999",
    );
    assert_error(
        i.set_real(&[9999], &[0.0]),
        name,
        "unknown value reference 9999",
    );
    assert_error(
        i.get_integer(&[unit.vr("force.x")], &mut [0]),
        name,
        "is of type Real, not Integer",
    );
    assert_error(
        i.get_real(&[unit.vr("strips")], &mut [0.0]),
        name,
        "is of type Integer, not Real",
    );
    assert_error(
        i.get_boolean(&[unit.vr("strips")], &mut [0]),
        name,
        "is of type Integer, not Boolean",
    );
    assert_error(
        i.set_string(&[0], &[CString::new("x").unwrap()]),
        name,
        "is of type Real, not String",
    );
    still_works(&unit, &mut i, 0.0);
}

#[test]
fn non_finite_and_out_of_range_values_are_refused() {
    let unit = Unit::load("Aerodynamics");
    let name = "bad-values";
    let mut i = unit.instantiate(name);
    assert_error(
        i.set_real(&[unit.vr("wing.length")], &[-0.01]),
        name,
        "outside its range",
    );
    assert_error(
        i.set_real(&[unit.vr("air_density")], &[f64::NAN]),
        name,
        "not finite",
    );
    assert_error(
        i.set_integer(&[unit.vr("coefficient_model")], &[7]),
        name,
        "coefficient_model",
    );
    assert_error(i.set_integer(&[unit.vr("strips")], &[0]), name, "strips");
    // a refused set changes nothing, not even the other values of the same call
    let (length, chord) = (unit.vr("wing.length"), unit.vr("wing.mean_chord"));
    assert_error(
        i.set_real(&[chord, length], &[0.004, f64::INFINITY]),
        name,
        "wing.length",
    );
    FmiInstance::enter_initialization_mode(&mut i, None, 0.0, None).unwrap();
    let mut v = [0.0; 2];
    i.get_real(&[chord, length], &mut v).unwrap();
    assert_eq!(v, [0.003, 0.011]);
    Common::exit_initialization_mode(&mut i).unwrap();
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        assert_error(
            i.set_real(&[unit.vr("left.stroke_rate")], &[bad]),
            name,
            "left.stroke_rate",
        );
    }
    still_works(&unit, &mut i, 0.0);
}

#[test]
fn inconsistent_parameters_are_refused_at_initialization() {
    let unit = Unit::load("Aerodynamics");
    let name = "bad-planform";
    let mut i = unit.instantiate(name);
    // each within its range, but no beta planform has r2 < r1
    i.set_real(&[unit.vr("wing.r1"), unit.vr("wing.r2")], &[0.6, 0.5])
        .unwrap();
    FmiInstance::enter_initialization_mode(&mut i, None, 0.0, None).unwrap();
    assert_error(
        Common::exit_initialization_mode(&mut i),
        name,
        "no beta planform",
    );
    // the master can correct the parameter and go on
    i.set_real(&[unit.vr("wing.r2")], &[0.68]).unwrap();
    Common::exit_initialization_mode(&mut i).unwrap();
    still_works(&unit, &mut i, 0.0);
}

#[test]
fn bad_steps_are_refused() {
    let unit = Unit::load("Aerodynamics");
    let name = "bad-steps";
    let mut i = unit.ready(name, Some(1e-3));
    assert_error(i.do_step(0.0, -1e-4, true), name, "not positive");
    assert_error(i.do_step(0.0, 0.0, true), name, "not positive");
    assert_error(i.do_step(0.0, f64::NAN, true), name, "not positive");
    assert_error(
        i.do_step(0.5, 1e-4, true),
        name,
        "differs from the FMU's time 0",
    );
    assert_error(i.do_step(0.0, 2e-3, true), name, "stop time");
    // a communication point off by a few ulps, and a changing step size, are fine
    i.do_step(0.0, 1e-4, true).unwrap();
    i.do_step(1e-4 + 1e-19, 2.5e-4, true).unwrap();
    i.do_step(3.5e-4, 0.65e-3, true).unwrap();
    assert!((i.last_successful_time().unwrap() - 1e-3).abs() < 1e-15);
}

#[test]
fn logging_honours_logging_on_and_categories() {
    let unit = Unit::load("Aerodynamics");
    // logging off: no debug events, but errors still carry their reason
    let quiet = "quiet";
    let mut i = unit.import.instantiate_cs(quiet, false, false).unwrap();
    FmiInstance::enter_initialization_mode(&mut i, None, 0.0, None).unwrap();
    assert!(messages(quiet).is_empty(), "{:?}", messages(quiet));
    assert_error(i.get_real(&[9999], &mut [0.0]), quiet, "9999");
    // events appear once logEvents is switched on
    Common::set_debug_logging(&mut i, true, &["logEvents"]).unwrap();
    Common::exit_initialization_mode(&mut i).unwrap();
    assert!(last_message(quiet).contains("InitializationMode -> StepComplete"));
    let before = messages(quiet).len();
    Common::set_debug_logging(&mut i, false, &[]).unwrap();
    Common::terminate(&mut i).unwrap();
    assert_eq!(messages(quiet).len(), before);
    // an unknown category is an error; '%' reaches the host escaped (the logger is printf-like)
    assert_error(
        Common::set_debug_logging(&mut i, true, &["100%s%n"]),
        quiet,
        "unknown log category \"100%s%n\"",
    );
}

#[test]
fn every_unit_refuses_an_impossible_configuration_with_a_reason() {
    // BodyDynamics: principal moments that break the triangle inequality are no rigid body
    let body = Unit::load("BodyDynamics");
    let name = "impossible-body";
    let mut i = body.instantiate(name);
    i.set_real(
        &body.vrs(&["inertia.xx", "inertia.yy", "inertia.zz"]),
        &[1e-10, 1e-10, 5e-10],
    )
    .unwrap();
    FmiInstance::enter_initialization_mode(&mut i, None, 0.0, None).unwrap();
    assert_error(
        Common::exit_initialization_mode(&mut i),
        name,
        "triangle inequality",
    );
    // WingActuator: a command outside its range is refused when set
    let wings = Unit::load("WingActuator");
    let name = "impossible-wingbeat";
    let mut i = wings.ready(name, None);
    assert_error(
        i.set_real(&[wings.vr("cmd.left.split_cycle")], &[0.9]),
        name,
        "outside its range",
    );
    assert_error(
        i.set_real(&[wings.vr("cmd.frequency")], &[f64::NAN]),
        name,
        "not finite",
    );
    assert_error(
        i.set_integer(&[wings.vr("model")], &[2]),
        name,
        "may not be set",
    );
    i.do_step(0.0, 1e-4, true).unwrap();
}

#[test]
fn every_fmu_refuses_bad_input_and_keeps_working() {
    use fmi::schema::fmi2::{Causality, ScalarVariableElement};
    for path in all_fmus() {
        let unit = Unit::from_path(path.clone());
        let md = unit.import.model_description();
        let name = format!("bad-input-{}", md.model_name);
        let variables = &md.model_variables.variables;
        // a parameter with a finite range, pushed past its maximum before initialization
        let mut i = unit.instantiate(&name);
        let ranged = variables.iter().find(|v| {
            v.causality == Causality::Parameter && matches!(v.elem, ScalarVariableElement::Real(_))
        });
        if let Some(p) = ranged {
            assert_error(
                i.set_real(&[p.value_reference], &[f64::INFINITY]),
                &name,
                "not finite",
            );
        }
        FmiInstance::enter_initialization_mode(&mut i, None, 0.0, None).unwrap();
        Common::exit_initialization_mode(&mut i).unwrap();
        assert_error(
            i.get_real(&[u32::MAX], &mut [0.0]),
            &name,
            "unknown value reference",
        );
        if let Some(input) = variables.iter().find(|v| v.causality == Causality::Input) {
            assert_error(
                i.set_real(&[input.value_reference], &[f64::NAN]),
                &name,
                "not finite",
            );
        }
        assert_error(i.do_step(0.0, -1e-4, true), &name, "not positive");
        assert_error(
            i.do_step(1.0, 1e-4, true),
            &name,
            "differs from the FMU's time",
        );
        i.do_step(0.0, 1e-4, true)
            .unwrap_or_else(|e| panic!("{}: {e:?}", path.display()));
        Common::terminate(&mut i).unwrap();
    }
}

/// fmi2DoStep must have returned fmi2Discard, with a message containing `needle`.
fn assert_discard<T: std::fmt::Debug>(result: Result<T, Fmi2Error>, instance: &str, needle: &str) {
    assert!(
        matches!(result, Err(Fmi2Error::Discard)),
        "expected fmi2Discard, got {result:?}"
    );
    let message = last_message(instance);
    assert!(
        message.contains(needle),
        "message {message:?} should mention {needle:?}"
    );
}

#[test]
fn a_step_beyond_the_work_budget_is_discarded_and_may_be_retried_shorter() {
    // the fastest spin the declared ranges allow, over a 10 s step with no stop time
    let body = Unit::load("BodyDynamics");
    let name = "spinning-body";
    let mut i = body.instantiate(name);
    i.set_real(&[body.vr("initial.angular_velocity.x")], &[1e4])
        .unwrap();
    FmiInstance::enter_initialization_mode(&mut i, None, 0.0, None).unwrap();
    Common::exit_initialization_mode(&mut i).unwrap();
    let before = i.get_fmu_state().unwrap();
    assert_discard(
        i.do_step(0.0, 10.0, true),
        name,
        "the body spins at 1.000e4 rad/s",
    );
    // FMI 2.0 after fmi2Discard: nothing of the step applied, the unit does not ask to stop
    assert_eq!(i.last_successful_time().unwrap(), 0.0);
    assert!(!i.terminated().unwrap());
    assert_error(i.do_step(0.0, 1e-3, true), name, "StepFailed");
    let mut rate = [0.0];
    i.get_real(&[body.vr("angular_velocity.x")], &mut rate)
        .unwrap();
    assert_eq!(rate[0], 1e4);
    // the master that can shorten the step goes back and retries
    i.set_fmu_state(&before).ok().unwrap();
    i.do_step(0.0, 1e-3, true).unwrap();
    i.get_real(&[body.vr("angular_velocity.x")], &mut rate)
        .unwrap();
    assert_eq!(
        rate[0], 1e4,
        "a torque-free spin about a principal axis keeps its rate"
    );
}

#[test]
fn a_steady_torque_ends_in_a_discard_not_a_crawl() {
    // each step costs more as the body spins up; within a bounded number of steps one exceeds
    // the work budget and is discarded with the reason
    let body = Unit::load("BodyDynamics");
    let name = "torqued-body";
    let mut i = body.ready(name, None);
    i.set_real(&[body.vr("torque.x")], &[0.1]).unwrap();
    let h = 1e-4;
    let steps = (0..20_000).position(|k| i.do_step(k as f64 * h, h, true).is_err());
    let steps = steps.expect("a step is discarded within 20,000 steps");
    assert!(steps > 10, "the first steps are ordinary ({steps})");
    let message = last_message(name);
    assert!(
        message.contains("the body spins at") && message.contains("integration steps"),
        "{message}"
    );
}

#[test]
fn huge_steps_without_a_stop_time_are_discarded_with_the_reason() {
    let wings = Unit::load("WingActuator");
    for model in [1, 2] {
        let name = format!("huge-steps-wings-{model}");
        let mut i = wings.instantiate(&name);
        i.set_integer(&[wings.vr("model")], &[model]).unwrap();
        FmiInstance::enter_initialization_mode(&mut i, None, 0.0, None).unwrap();
        Common::exit_initialization_mode(&mut i).unwrap();
        let before = i.get_fmu_state().unwrap();
        for h in [1e6, 1e300] {
            assert_discard(i.do_step(0.0, h, true), &name, "wingbeats");
            i.set_fmu_state(&before).ok().unwrap();
        }
        i.do_step(0.0, 1e-3, true).unwrap();
    }
    let eyes = Unit::load("OpticFlow");
    let name = "huge-steps-eyes";
    let mut i = eyes.ready(name, None);
    let before = i.get_fmu_state().unwrap();
    for h in [1e6, 1e300] {
        assert_discard(i.do_step(0.0, h, true), name, "receptor samples");
        i.set_fmu_state(&before).ok().unwrap();
    }
    i.do_step(0.0, 1e-3, true).unwrap();
}

#[test]
fn a_wingbeat_at_2_to_the_46_s_runs_as_one_at_zero() {
    // 2^46 s: the ulp of the time (1/64 s) exceeds the wingbeat period; steps of 1/64 s
    let wings = Unit::load("WingActuator");
    let outputs = wings.outputs();
    for model in [1, 2] {
        let run = |start: f64| {
            let name = format!("late-wings-{model}-{start}");
            let mut i = wings.instantiate(&name);
            i.set_integer(&[wings.vr("model")], &[model]).unwrap();
            FmiInstance::enter_initialization_mode(&mut i, None, start, None).unwrap();
            Common::exit_initialization_mode(&mut i).unwrap();
            let h = 1.0 / 64.0;
            let mut trace = vec![];
            for k in 0..40 {
                i.do_step(start + k as f64 * h, h, true).unwrap();
                let mut y = vec![0.0; outputs.len()];
                i.get_real(&outputs, &mut y).unwrap();
                trace.extend(y);
            }
            trace
        };
        let reference = run(0.0);
        assert!(reference.iter().any(|&x| x != reference[0]));
        assert_eq!(run(2f64.powi(46)), reference, "model {model}");
    }
}

/// Sets parameter `v` of `unit` to `x`, initialises and takes 20 steps of 0.1 ms with the
/// default inputs, checking every output is finite. Ok(false) if initialization refused the
/// combination with a reason, Ok(true) if every step ran, Err(reason) if a step was discarded;
/// fails on anything else (no reason, a fatal error, a non-finite output).
fn runs_at(unit: &Unit, v: &vifs_units::fmi2::Variable, x: f64) -> Result<bool, String> {
    use vifs_units::fmi2::VarType;
    let name = format!(
        "extreme-{}-{}-{x}",
        unit.import.model_description().model_name,
        v.name
    );
    let mut i = unit.instantiate(&name);
    match v.ty {
        VarType::Real => i.set_real(&[v.value_reference], &[x]).unwrap(),
        _ => i.set_integer(&[v.value_reference], &[x as i32]).unwrap(),
    };
    FmiInstance::enter_initialization_mode(&mut i, None, 0.0, None).unwrap();
    if Common::exit_initialization_mode(&mut i).is_err() {
        assert!(
            !last_message(&name).is_empty(),
            "{name}: refused with no reason"
        );
        return Ok(false);
    }
    let outputs = unit.outputs();
    let mut y = vec![0.0; outputs.len()];
    for k in 0..20 {
        i.get_real(&outputs, &mut y).unwrap();
        assert!(y.iter().all(|y| y.is_finite()), "{name}: {y:?}");
        match i.do_step(k as f64 * 1e-4, 1e-4, true) {
            Ok(_) => {}
            Err(Fmi2Error::Discard) => return Err(last_message(&name)),
            Err(e) => panic!("{name}: {e:?}: {}", last_message(&name)),
        }
    }
    Ok(true)
}

#[test]
fn every_declared_extreme_of_every_parameter_runs_or_is_refused_at_initialization() {
    // A range cannot say that r1 < r2 or that principal moments obey the triangle inequality:
    // such combinations are refused at initialization with the reason. No single extreme may
    // hang, fail a step, or give a non-finite output.
    use vifs_units::fmi2::{Causality, Interface, VarType};
    use vifs_units::interfaces::*;
    let units: [(&str, &Interface); 8] = [
        ("Aerodynamics", &aerodynamics::INTERFACE),
        ("BodyDynamics", &body_dynamics::INTERFACE),
        ("FlightController", &flight_controller::INTERFACE),
        ("InertialSensors", &inertial_sensors::INTERFACE),
        ("OpticFlow", &optic_flow::INTERFACE),
        ("PowerSupply", &power_supply::INTERFACE),
        ("Wind", &wind::INTERFACE),
        ("WingActuator", &wing_actuator::INTERFACE),
    ];
    let (mut ran, mut discarded) = (0, vec![]);
    for (name, interface) in units {
        let unit = Unit::load(name);
        let parameters = interface.variables.iter().filter(|v| {
            v.causality == Causality::Parameter && matches!(v.ty, VarType::Real | VarType::Integer)
        });
        for v in parameters {
            for x in [v.min, v.max].into_iter().filter(|x| x.is_finite()) {
                match runs_at(&unit, v, x) {
                    Ok(true) => ran += 1,
                    Ok(false) => {}
                    Err(reason) => discarded.push(format!("{name} {} = {x}: {reason}", v.name)),
                }
            }
        }
    }
    assert!(
        discarded.is_empty(),
        "declared extremes that fail a step:\n{}",
        discarded.join("\n")
    );
    assert!(
        ran > 200,
        "only {ran} extremes ran: are the parameters found?"
    );
}

/// An instance made through a unit's C functions directly, for calls the importer's safe API
/// cannot make (huge counts, raw resource locations, states of another FMU).
struct Raw {
    binding: fmi::fmi2::binding::Fmi2Binding,
    c: fmi::fmi2::binding::fmi2Component,
    _callbacks: Box<fmi::fmi2::CallbackFunctions>,
}

impl Raw {
    /// Instantiated with `resources` (a C string) and initialised; None if fmi2Instantiate
    /// returned NULL.
    fn new(unit: &Unit, name: &str, resources: &[u8]) -> Option<Raw> {
        let md = unit.import.model_description();
        let binding = unit.import.binding(&md.model_name).unwrap();
        let callbacks = Box::new(fmi::fmi2::CallbackFunctions::default());
        let name = CString::new(name).unwrap();
        let guid = CString::new(md.guid.as_str()).unwrap();
        let resources = CString::new(resources).unwrap();
        let c = unsafe {
            binding.fmi2Instantiate(
                name.as_ptr(),
                1,
                guid.as_ptr(),
                resources.as_ptr(),
                &*callbacks as *const _ as *const _,
                0,
                1,
            )
        };
        if c.is_null() {
            return None;
        }
        unsafe {
            assert_eq!(binding.fmi2EnterInitializationMode(c), 0);
            assert_eq!(binding.fmi2ExitInitializationMode(c), 0);
        }
        Some(Raw {
            binding,
            c,
            _callbacks: callbacks,
        })
    }
}

impl Drop for Raw {
    fn drop(&mut self) {
        unsafe { self.binding.fmi2FreeInstance(self.c) }
    }
}

const ERROR: u32 = 3;

#[test]
fn raw_misuse_of_counts_resource_locations_and_states_is_refused() {
    let aero = Unit::load("Aerodynamics");
    let resources = aero.import.canonical_resource_path_string();
    // Get/SetBoolean with a count of 2^40: the references are checked before anything is
    // allocated for the values (the first is unknown, so nothing past it is read)
    let name = "raw-booleans";
    let raw = Raw::new(&aero, name, resources.as_bytes()).unwrap();
    let (vr, mut value) = ([u32::MAX], [0i32]);
    unsafe {
        let n = 1 << 40;
        assert_eq!(
            raw.binding
                .fmi2GetBoolean(raw.c, vr.as_ptr(), n, value.as_mut_ptr()),
            ERROR
        );
        assert!(last_message(name).contains("unknown value reference"));
        assert_eq!(
            raw.binding
                .fmi2SetBoolean(raw.c, vr.as_ptr(), n, value.as_ptr()),
            ERROR
        );
        assert!(last_message(name).contains("unknown value reference"));
    }
    // a resource location that is not UTF-8, or decodes to a NUL, is a warning, not a failure
    for (name, location, needle) in [
        ("raw-latin1", &b"file:///tmp/r\xe9sum\xe9"[..], "not UTF-8"),
        ("raw-nul", &b"file:///tmp/a%00b"[..], "NUL"),
    ] {
        let raw = Raw::new(&aero, name, location);
        assert!(raw.is_some(), "{name}: {:?}", messages(name));
        let warning = messages(name)
            .into_iter()
            .find(|r| r.level == log::Level::Warn);
        assert!(
            warning.is_some_and(|w| w.message.contains(needle)),
            "{name}: {:?}",
            messages(name)
        );
    }
    // a state of another FMU (another library) is refused by every function that takes one
    let body = Unit::load("BodyDynamics");
    let name = "raw-foreign-state";
    let other = Raw::new(&body, name, resources.as_bytes()).unwrap();
    unsafe {
        let mut state = std::ptr::null_mut();
        assert_eq!(raw.binding.fmi2GetFMUstate(raw.c, &mut state), 0);
        let mut slot = state;
        let mut size = 0;
        let statuses = [
            other.binding.fmi2SetFMUstate(other.c, state),
            other.binding.fmi2GetFMUstate(other.c, &mut slot),
            other
                .binding
                .fmi2SerializedFMUstateSize(other.c, state, &mut size),
            other.binding.fmi2FreeFMUstate(other.c, &mut slot),
        ];
        assert_eq!(statuses, [ERROR; 4]);
        assert!(
            last_message(name).contains("belongs to GUID"),
            "{}",
            last_message(name)
        );
        assert_eq!(slot, state);
        assert_eq!(raw.binding.fmi2SetFMUstate(raw.c, state), 0);
        assert_eq!(raw.binding.fmi2FreeFMUstate(raw.c, &mut state), 0);
    }
}

/// The LQR law after a long step, then a step far below the float spacing at t: a Discard with
/// the reason (the time would not advance), not a panic that kills the instance; from t = 0 a
/// tiny step is computed, and the controller goes on with finite commands.
#[test]
fn a_tiny_step_after_a_long_one_is_discarded_not_fatal() {
    let controller = Unit::load("FlightController");
    for tiny in [1e-300, 5e-324] {
        let name = format!("tiny-step-lqr-{tiny:e}");
        let mut i = controller.instantiate(&name);
        i.set_integer(&[controller.vr("law")], &[2]).unwrap();
        FmiInstance::enter_initialization_mode(&mut i, None, 0.0, None).unwrap();
        Common::exit_initialization_mode(&mut i).unwrap();
        i.do_step(0.0, 0.1, true).unwrap();
        assert_discard(
            i.do_step(0.1, tiny, true),
            &name,
            &format!("step {tiny:?} is below the spacing of floats at t = 0.1"),
        );
        assert_eq!(i.last_successful_time().unwrap(), 0.1);
        // from the start a tiny step advances the time: it is computed
        let name = format!("tiny-first-step-lqr-{tiny:e}");
        let mut i = controller.instantiate(&name);
        i.set_integer(&[controller.vr("law")], &[2]).unwrap();
        FmiInstance::enter_initialization_mode(&mut i, None, 0.0, None).unwrap();
        Common::exit_initialization_mode(&mut i).unwrap();
        i.do_step(0.0, tiny, true)
            .unwrap_or_else(|e| panic!("{e:?}: {}", last_message(&name)));
        i.do_step(tiny, 0.01, true).unwrap();
        let mut amplitude = [0.0];
        i.get_real(
            &[controller.vr("cmd.left.stroke_amplitude")],
            &mut amplitude,
        )
        .unwrap();
        assert!(
            amplitude[0].is_finite() && amplitude[0] > 0.0,
            "{amplitude:?}"
        );
    }
}

/// At t = 1e17 a step of 0.1 ms leaves t + h == t: discarded with the reason, numbers in
/// their shortest form.
#[test]
fn a_step_that_would_not_advance_the_time_is_discarded() {
    let wind = Unit::load("Wind");
    for start in [1e17, 1e300] {
        let name = format!("late-start-{start:e}");
        let mut i = wind.instantiate(&name);
        FmiInstance::enter_initialization_mode(&mut i, None, start, None).unwrap();
        Common::exit_initialization_mode(&mut i).unwrap();
        assert_discard(
            i.do_step(start, 1e-4, true),
            &name,
            &format!("step 0.0001 is below the spacing of floats at t = {start:?} ("),
        );
        assert!(!last_message(&name).contains("00000000"));
    }
}

/// In-range subnormal parameters: a step that returns OK leaves outputs that can be read (all
/// finite); one that cannot compute is discarded with the reason, never OK then NaN.
#[test]
fn a_step_that_returns_ok_leaves_a_state_that_can_be_read() {
    for (unit, parameter, value) in [
        ("FlightController", "estimator.gyro_bandwidth", 1e-160),
        ("FlightController", "estimator.gyro_bandwidth", 1e-155),
        ("OpticFlow", "left_eye.azimuth", 5e-324),
    ] {
        let u = Unit::load(unit);
        let name = format!("subnormal-{parameter}-{value:e}");
        let mut i = u.instantiate(&name);
        i.set_real(&[u.vr(parameter)], &[value]).unwrap();
        FmiInstance::enter_initialization_mode(&mut i, None, 0.0, None).unwrap();
        if Common::exit_initialization_mode(&mut i).is_err() {
            // a value the physics cannot compute may be refused here, by name
            assert!(
                last_message(&name).contains(parameter),
                "{}",
                last_message(&name)
            );
            continue;
        }
        // the gyro's readings change, so its lag has something to invert
        let inputs = if unit == "FlightController" {
            u.vrs(&["gyro.x", "gyro.y", "gyro.z"])
        } else {
            Vec::new()
        };
        let outputs = u.outputs();
        let mut values = vec![0.0; outputs.len()];
        for k in 0..200 {
            let t = k as f64 * 1e-3;
            let readings: Vec<f64> = (0..inputs.len())
                .map(|j| 0.1 * (t * (j + 1) as f64).sin())
                .collect();
            i.set_real(&inputs, &readings).unwrap();
            match i.do_step(t, 1e-3, true) {
                Ok(_) => {
                    i.get_real(&outputs, &mut values).unwrap_or_else(|e| {
                        panic!("{name}: OK at {t}, then {e:?}: {}", last_message(&name))
                    });
                    assert!(values.iter().all(|x| x.is_finite()), "{name}");
                }
                Err(e) => {
                    assert!(matches!(e, Fmi2Error::Discard), "{name}: {e:?}");
                    let message = last_message(&name);
                    assert!(message.contains(parameter), "{message}");
                    break;
                }
            }
        }
    }
}

/// Numbers in messages in their shortest form: 1e308, not 309 digits.
#[test]
fn numbers_in_messages_are_short() {
    let body = Unit::load("BodyDynamics");
    let name = "short-numbers";
    let mut i = body.instantiate(name);
    for x in [1e308, -5e-324] {
        assert_error(
            i.set_real(&[body.vr("mass")], &[x]),
            name,
            &format!("value {x:?} for mass is outside its range"),
        );
        assert!(last_message(name).len() < 200, "{}", last_message(name));
    }
}
