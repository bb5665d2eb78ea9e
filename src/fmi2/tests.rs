//! The runtime with a tiny model of its own, called through the C entry points directly: the
//! state machine, panic containment, FMU state tags and the checks of serialised states,
//! without an importer.
// The tests call the C entry points as a host would, bad pointers included on purpose; each
// test says what it passes.
#![allow(clippy::undocumented_unsafe_blocks)]

use std::sync::Mutex;

use super::InputDerivatives;
use super::api;
use super::instance::Snapshot;
use super::interface::*;
use super::model::{Model, Stepped};
use super::serialize;
use super::state::State;
use super::state_cursor::{StateCursor, StateVisitor};
use super::types::*;

static TOY: Interface = Interface {
    model_identifier: "Toy",
    guid: "{toy}",
    variables: &[
        Variable {
            name: "u",
            value_reference: 0,
            ty: VarType::Real,
            slot: 0,
            causality: Causality::Input,
            variability: Variability::Continuous,
            has_start_initial: false,
            start: Start::Real(0.0),
            min: -100.0,
            max: 100.0,
            unit: "1",
            description: "input",
        },
        Variable {
            name: "y",
            value_reference: 1,
            ty: VarType::Real,
            slot: 1,
            causality: Causality::Output,
            variability: Variability::Continuous,
            has_start_initial: false,
            start: Start::None,
            min: f64::NEG_INFINITY,
            max: f64::INFINITY,
            unit: "1",
            description: "integral of u",
        },
    ],
    log_categories: &["logEvents", "logStatusError"],
    can_interpolate_inputs: true,
    model_exchange: false,
    provides_directional_derivative: false,
    continuous_states: &[],
    counts: [2, 0, 0, 0],
};

/// The same variables under another GUID: another unit type in the same library.
static OTHER: Interface = Interface {
    model_identifier: "Other",
    guid: "{other}",
    ..TOY
};

/// Where the toy ends its run.
const TOY_LIMIT: f64 = 1000.0;

/// y = integral of u; panics on u = 13 (a bug in a unit must not take the host down).
#[derive(Clone)]
pub(super) struct Toy {
    y: f64,
}

impl Model for Toy {
    const INTERFACE: &'static Interface = &TOY;
    const STATE_LAYOUT: u32 = 1;
    fn new(_: &Values, _: f64) -> Result<Self, String> {
        Ok(Toy { y: 0.0 })
    }
    fn calculate_outputs(&mut self, v: &mut Values) -> Result<(), String> {
        v.real[1] = self.y;
        Ok(())
    }
    fn do_step(&mut self, v: &Values, _: f64, h: f64) -> Result<(), String> {
        assert!(v.real[0] != 13.0, "unlucky input");
        self.y += v.real[0] * h;
        Ok(())
    }
    /// Simpson's rule: exact for the quadratic the input derivatives describe. A held input
    /// that takes y to [`TOY_LIMIT`] ends the run where it does.
    fn do_step_interpolated(
        &mut self,
        v: &Values,
        d: &InputDerivatives,
        t: f64,
        h: f64,
    ) -> Result<Stepped, String> {
        if d.all_zero() {
            let u = v.real[0];
            if u > 0.0 && self.y + u * h >= TOY_LIMIT {
                let time = t + (TOY_LIMIT - self.y) / u;
                self.y = TOY_LIMIT;
                let reason = format!("y reached {TOY_LIMIT} at t = {time}");
                return Ok(Stepped::Ended { time, reason });
            }
            return self.do_step(v, t, h).map(|()| Stepped::Completed);
        }
        let u = |tau| d.value_at(v, RealSlot(0), tau);
        self.y += h / 6.0 * (u(0.0) + 4.0 * u(0.5 * h) + u(h));
        Ok(Stepped::Completed)
    }
    fn state(&mut self, c: &mut StateCursor) -> Result<(), String> {
        c.field(&mut self.y)
    }
}

#[derive(Clone)]
struct Other(Toy);

impl Model for Other {
    const INTERFACE: &'static Interface = &OTHER;
    const STATE_LAYOUT: u32 = 1;
    fn new(v: &Values, t: f64) -> Result<Self, String> {
        Toy::new(v, t).map(Other)
    }
    fn calculate_outputs(&mut self, v: &mut Values) -> Result<(), String> {
        self.0.calculate_outputs(v)
    }
}

/// What the FMU logged, gathered by [`capture`] for the instance whose environment it is.
pub(super) type Log = Mutex<Vec<String>>;

/// A logger for the tests. The host's logger is variadic in C; Rust cannot define one yet, and
/// the runtime passes no variadic arguments (its `%` are escaped), so a function of the five
/// fixed arguments is called the same way on x86-64 and aarch64 Linux.
unsafe extern "C" fn capture(
    environment: fmi2ComponentEnvironment,
    _name: fmi2String,
    _status: fmi2Status,
    _category: fmi2String,
    message: fmi2String,
) {
    let log = unsafe { &*(environment as *const Log) };
    let message = unsafe { std::ffi::CStr::from_ptr(message) };
    log.lock()
        .unwrap()
        .push(message.to_string_lossy().into_owned());
}

pub(super) fn logging_to(log: &Log) -> fmi2CallbackFunctions {
    type Fixed = unsafe extern "C" fn(
        fmi2ComponentEnvironment,
        fmi2String,
        fmi2Status,
        fmi2String,
        fmi2String,
    );
    type Variadic = unsafe extern "C" fn(
        fmi2ComponentEnvironment,
        fmi2String,
        fmi2Status,
        fmi2String,
        fmi2String,
        ...
    );
    fmi2CallbackFunctions {
        logger: Some(unsafe { std::mem::transmute::<Fixed, Variadic>(capture as Fixed) }),
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: log as *const Log as *mut _,
    }
}

/// An initialised instance of `M` that logs to `log`.
fn ready<M: Model>(log: &Log) -> fmi2Component {
    let guid = std::ffi::CString::new(M::INTERFACE.guid).unwrap();
    unsafe {
        let c = api::instantiate::<M>(
            c"toy".as_ptr(),
            1,
            guid.as_ptr(),
            std::ptr::null(),
            &logging_to(log),
            0,
            0,
        );
        assert!(!c.is_null());
        assert_eq!(api::enter_initialization_mode::<M>(c), fmi2Status::OK);
        assert_eq!(api::exit_initialization_mode::<M>(c), fmi2Status::OK);
        c
    }
}

pub(super) fn last(log: &Log) -> String {
    log.lock().unwrap().last().cloned().unwrap_or_default()
}

/// Callbacks without a logger: the runtime must work with none.
fn no_callbacks() -> fmi2CallbackFunctions {
    fmi2CallbackFunctions {
        logger: None,
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: std::ptr::null_mut(),
    }
}

fn instance() -> fmi2Component {
    unsafe {
        api::instantiate::<Toy>(
            c"toy".as_ptr(),
            1,
            c"{toy}".as_ptr(),
            std::ptr::null(),
            &no_callbacks(),
            0,
            0,
        )
    }
}

#[test]
fn the_state_machine_and_a_panicking_step() {
    let c = instance();
    assert!(!c.is_null());
    unsafe {
        assert_eq!(
            api::do_step::<Toy>(c, 0.0, 0.1, 1),
            fmi2Status::Error,
            "not initialised"
        );
        assert_eq!(api::enter_initialization_mode::<Toy>(c), fmi2Status::OK);
        assert_eq!(api::exit_initialization_mode::<Toy>(c), fmi2Status::OK);
        let (vr, mut y) = ([0u32], [0.0f64]);
        assert_eq!(
            api::set_real::<Toy>(c, vr.as_ptr(), 1, [2.0].as_ptr()),
            fmi2Status::OK
        );
        assert_eq!(api::do_step::<Toy>(c, 0.0, 0.5, 1), fmi2Status::OK);
        assert_eq!(
            api::get_real::<Toy>(c, [1].as_ptr(), 1, y.as_mut_ptr()),
            fmi2Status::OK
        );
        assert_eq!(y[0], 1.0);
        // NULL arrays with a length are refused, not dereferenced
        assert_eq!(
            api::get_real::<Toy>(c, std::ptr::null(), 1, y.as_mut_ptr()),
            fmi2Status::Error
        );
        // a panic inside the model becomes fmi2Fatal, and the instance refuses to go on
        assert_eq!(
            api::set_real::<Toy>(c, vr.as_ptr(), 1, [13.0].as_ptr()),
            fmi2Status::OK
        );
        assert_eq!(api::do_step::<Toy>(c, 0.5, 0.5, 1), fmi2Status::Fatal);
        assert_eq!(api::do_step::<Toy>(c, 0.5, 0.5, 1), fmi2Status::Error);
        assert_eq!(
            api::reset::<Toy>(c),
            fmi2Status::Error,
            "nothing but freeing after fatal"
        );
        api::free_instance::<Toy>(c);
        // NULL components are refused
        assert_eq!(
            api::terminate::<Toy>(std::ptr::null_mut()),
            fmi2Status::Error
        );
    }
}

#[test]
fn a_unit_that_ends_the_run_within_a_step_says_so_the_fmi_way() {
    let log = Log::default();
    let c = ready::<Toy>(&log);
    let (mut terminated, mut reached, mut status) = (FMI2_TRUE, 0.0, fmi2Status::OK);
    unsafe {
        assert_eq!(
            api::set_real::<Toy>(c, [0].as_ptr(), 1, [100.0].as_ptr()),
            fmi2Status::OK
        );
        assert_eq!(api::do_step::<Toy>(c, 0.0, 4.0, 1), fmi2Status::OK);
        assert_eq!(
            api::get_boolean_status::<Toy>(c, FMI2_TERMINATED, &mut terminated),
            fmi2Status::OK
        );
        assert_eq!(terminated, FMI2_FALSE, "no stop time, not ended");
        // y = 400 at t = 4; 100 more a second reach the limit at t = 10, within the step to 24
        assert_eq!(api::do_step::<Toy>(c, 4.0, 20.0, 1), fmi2Status::Discard);
        assert_eq!(last(&log), "y reached 1000 at t = 10");
        assert_eq!(
            api::get_boolean_status::<Toy>(c, FMI2_TERMINATED, &mut terminated),
            fmi2Status::OK
        );
        assert_eq!(terminated, FMI2_TRUE);
        assert_eq!(
            api::get_real_status::<Toy>(c, FMI2_LAST_SUCCESSFUL_TIME, &mut reached),
            fmi2Status::OK
        );
        assert_eq!(reached, 10.0);
        assert_eq!(
            api::get_status::<Toy>(c, FMI2_DO_STEP_STATUS, &mut status),
            fmi2Status::OK
        );
        assert_eq!(status, fmi2Status::Discard);
        // the outputs are those of the instant it ended at
        assert_eq!(real(c, 1), 1000.0);
        // a state saved there comes back ended
        let mut state: fmi2FMUstate = std::ptr::null_mut();
        assert_eq!(api::get_fmu_state::<Toy>(c, &mut state), fmi2Status::OK);
        let mut size = 0;
        assert_eq!(
            api::serialized_fmu_state_size::<Toy>(c, state, &mut size),
            fmi2Status::OK
        );
        let mut bytes = vec![0u8; size];
        assert_eq!(
            api::serialize_fmu_state::<Toy>(c, state, bytes.as_mut_ptr().cast(), size),
            fmi2Status::OK
        );
        let snapshot = serialize::from_bytes::<Toy>(&bytes).unwrap();
        assert!(snapshot.ended && snapshot.state == State::StepFailed && snapshot.time == 10.0);
        assert_eq!(api::free_fmu_state::<Toy>(c, &mut state), fmi2Status::OK);
        // no step goes on from there; the master terminates
        assert_eq!(api::do_step::<Toy>(c, 10.0, 1.0, 1), fmi2Status::Error);
        assert_eq!(api::terminate::<Toy>(c), fmi2Status::OK);
        // a reset starts a run that has not ended
        assert_eq!(api::reset::<Toy>(c), fmi2Status::OK);
        assert_eq!(api::enter_initialization_mode::<Toy>(c), fmi2Status::OK);
        assert_eq!(api::exit_initialization_mode::<Toy>(c), fmi2Status::OK);
        assert_eq!(
            api::get_boolean_status::<Toy>(c, FMI2_TERMINATED, &mut terminated),
            fmi2Status::OK
        );
        assert_eq!(terminated, FMI2_FALSE);
        api::free_instance::<Toy>(c);
    }
}

#[test]
fn a_step_that_leaves_the_state_not_finite_is_discarded_with_the_reason() {
    let log = Log::default();
    let c = ready::<Toy>(&log);
    unsafe {
        assert_eq!(
            api::set_real::<Toy>(c, [0].as_ptr(), 1, [-100.0].as_ptr()),
            fmi2Status::OK
        );
        // legal input and step, but y = -100 * 1e307 overflows: not OK now and NaN at the next get
        assert_eq!(api::do_step::<Toy>(c, 0.0, 1e307, 1), fmi2Status::Discard);
        assert!(
            last(&log).contains("value 0 of the model's state became -inf"),
            "{}",
            last(&log)
        );
        let mut reached = f64::NAN;
        assert_eq!(
            api::get_real_status::<Toy>(c, FMI2_LAST_SUCCESSFUL_TIME, &mut reached),
            fmi2Status::OK
        );
        assert_eq!(reached, 0.0);
        api::free_instance::<Toy>(c);
    }
}

#[test]
fn wrong_guid_and_missing_callbacks_give_no_instance() {
    unsafe {
        let callbacks = no_callbacks();
        assert!(
            api::instantiate::<Toy>(
                c"toy".as_ptr(),
                1,
                c"{other}".as_ptr(),
                std::ptr::null(),
                &callbacks,
                0,
                0
            )
            .is_null()
        );
        assert!(
            api::instantiate::<Toy>(
                c"toy".as_ptr(),
                1,
                c"{toy}".as_ptr(),
                std::ptr::null(),
                std::ptr::null(),
                0,
                0
            )
            .is_null()
        );
        assert!(
            api::instantiate::<Toy>(
                std::ptr::null(),
                1,
                c"{toy}".as_ptr(),
                std::ptr::null(),
                &callbacks,
                0,
                0
            )
            .is_null()
        );
    }
}

/// The Real of value reference `vr` of the Toy instance `c`, read with fmi2OK.
fn real(c: fmi2Component, vr: u32) -> f64 {
    let mut x = [0.0];
    assert_eq!(
        unsafe { api::get_real::<Toy>(c, [vr].as_ptr(), 1, x.as_mut_ptr()) },
        fmi2Status::OK
    );
    x[0]
}

/// A set that fails writes nothing, whichever value fails, in a short call or a long one, with a
/// reference given many times; a get refuses an unknown reference among known ones.
#[test]
fn a_refused_set_real_leaves_every_value_as_it_was() {
    let c = instance();
    let get_u = || real(c, 0);
    let set = |vrs: &[u32], values: &[f64]| unsafe {
        api::set_real::<Toy>(c, vrs.as_ptr(), vrs.len(), values.as_ptr())
    };
    unsafe {
        assert_eq!(api::enter_initialization_mode::<Toy>(c), fmi2Status::OK);
        assert_eq!(api::exit_initialization_mode::<Toy>(c), fmi2Status::OK);
    }
    assert_eq!(set(&[0], &[50.0]), fmi2Status::OK);
    for n in [3, 40] {
        let vrs = vec![0; n];
        let mut values: Vec<f64> = (0..n).map(|i| i as f64).collect();
        for bad in [f64::NAN, 101.0, f64::NEG_INFINITY] {
            values[n - 1] = bad;
            assert_eq!(set(&vrs, &values), fmi2Status::Error, "{n} {bad}");
            assert_eq!(get_u(), 50.0, "{n} values, the last {bad}");
        }
        let mut refs = vrs.clone();
        refs[n - 1] = 1; // an output
        values[n - 1] = 0.0;
        assert_eq!(set(&refs, &values), fmi2Status::Error, "{n}");
        refs[n - 1] = 9; // unknown
        assert_eq!(set(&refs, &values), fmi2Status::Error, "{n}");
        assert_eq!(get_u(), 50.0, "{n} values, the last not settable");
        // the last of a reference given many times is the one set
        assert_eq!(set(&vrs, &values), fmi2Status::OK, "{n}");
        assert_eq!(get_u(), 0.0);
        assert_eq!(set(&[0], &[50.0]), fmi2Status::OK);
    }
    // a get that reads as it checks refuses an unknown reference after good ones
    let mut out = [0.0; 3];
    let get = |vrs: &[u32], out: &mut [f64]| unsafe {
        api::get_real::<Toy>(c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr())
    };
    assert_eq!(get(&[0, 1, 9], &mut out), fmi2Status::Error);
    assert_eq!(get(&[0, 1, 0], &mut out), fmi2Status::OK);
    assert_eq!(out, [50.0, 0.0, 50.0]);
    unsafe { api::free_instance::<Toy>(c) };
}

#[test]
fn input_derivatives_shape_one_step_and_are_checked() {
    let c = instance();
    let get_y = || real(c, 1);
    let set_derivatives = |vr: u32, order: i32, value: f64| unsafe {
        api::set_real_input_derivatives::<Toy>(
            c,
            [vr].as_ptr(),
            1,
            [order].as_ptr(),
            [value].as_ptr(),
        )
    };
    unsafe {
        assert_eq!(api::enter_initialization_mode::<Toy>(c), fmi2Status::OK);
        assert_eq!(api::exit_initialization_mode::<Toy>(c), fmi2Status::OK);
        assert_eq!(
            api::set_real::<Toy>(c, [0].as_ptr(), 1, [1.0].as_ptr()),
            fmi2Status::OK
        );
        // u = 1 + 2 t + 3 t^2 / 2 over [0, 1]: integral 1 + 1 + 1/2
        assert_eq!(set_derivatives(0, 1, 2.0), fmi2Status::OK);
        assert_eq!(set_derivatives(0, 2, 3.0), fmi2Status::OK);
        assert_eq!(api::do_step::<Toy>(c, 0.0, 1.0, 1), fmi2Status::OK);
        assert_eq!(get_y(), 2.5);
        // cleared by the step: the next one holds u
        assert_eq!(api::do_step::<Toy>(c, 1.0, 1.0, 1), fmi2Status::OK);
        assert_eq!(get_y(), 3.5);
        // cleared by setting the input again
        assert_eq!(set_derivatives(0, 1, 2.0), fmi2Status::OK);
        assert_eq!(
            api::set_real::<Toy>(c, [0].as_ptr(), 1, [1.0].as_ptr()),
            fmi2Status::OK
        );
        assert_eq!(api::do_step::<Toy>(c, 2.0, 1.0, 1), fmi2Status::OK);
        assert_eq!(get_y(), 4.5);
        // refused, leaving nothing set: an output, order 0 or 3, a non-finite value, an unknown
        // reference, a NULL array
        for (vr, order, value) in [
            (1, 1, 1.0),
            (0, 0, 1.0),
            (0, 3, 1.0),
            (0, 1, f64::NAN),
            (7, 1, 1.0),
        ] {
            assert_eq!(
                set_derivatives(vr, order, value),
                fmi2Status::Error,
                "{vr} {order} {value}"
            );
        }
        assert_eq!(
            api::set_real_input_derivatives::<Toy>(
                c,
                std::ptr::null(),
                1,
                [1].as_ptr(),
                [1.0].as_ptr()
            ),
            fmi2Status::Error
        );
        assert_eq!(api::do_step::<Toy>(c, 3.0, 1.0, 1), fmi2Status::OK);
        assert_eq!(get_y(), 5.5);
        // and in a state where fmi2SetReal is not allowed either
        assert_eq!(api::terminate::<Toy>(c), fmi2Status::OK);
        assert_eq!(set_derivatives(0, 1, 1.0), fmi2Status::Error);
        api::free_instance::<Toy>(c);
    }
}

#[test]
fn a_panic_is_logged_with_its_place_and_kept_off_stderr() {
    let log = Log::default();
    let c = ready::<Toy>(&log);
    unsafe {
        assert_eq!(
            api::set_real::<Toy>(c, [0].as_ptr(), 1, [13.0].as_ptr()),
            fmi2Status::OK
        );
        assert_eq!(api::do_step::<Toy>(c, 0.0, 0.5, 1), fmi2Status::Fatal);
        api::free_instance::<Toy>(c);
    }
    let message = last(&log);
    assert!(
        message.contains("unlucky input at src/fmi2/tests.rs:"),
        "{message}"
    );
    // the same in a process of its own, whose stderr is not captured by the test harness
    let out = std::process::Command::new(std::env::current_exe().unwrap())
        .args(["--ignored", "--exact", "--nocapture"])
        .arg("fmi2::tests::a_panicking_step_in_a_process_of_its_own")
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    assert!(String::from_utf8_lossy(&out.stdout).contains("1 passed"));
    assert!(!stderr.contains("panicked"), "{stderr}");
}

/// Run by [`a_panic_is_logged_with_its_place_and_kept_off_stderr`] in a child process.
#[test]
#[ignore = "run by a_panic_is_logged_with_its_place_and_kept_off_stderr"]
fn a_panicking_step_in_a_process_of_its_own() {
    let log = Log::default();
    let c = ready::<Toy>(&log);
    unsafe {
        api::set_real::<Toy>(c, [0].as_ptr(), 1, [13.0].as_ptr());
        assert_eq!(api::do_step::<Toy>(c, 0.0, 0.5, 1), fmi2Status::Fatal);
        api::free_instance::<Toy>(c);
    }
    assert!(last(&log).contains("unlucky input"));
}

/// An initialised Toy with a state of it, and an initialised Other: two units of one library.
fn toy_state_and_other(
    toy_log: &Log,
    other_log: &Log,
) -> (fmi2Component, fmi2FMUstate, fmi2Component) {
    let (toy, other) = (ready::<Toy>(toy_log), ready::<Other>(other_log));
    let mut state: fmi2FMUstate = std::ptr::null_mut();
    assert_eq!(
        unsafe { api::get_fmu_state::<Toy>(toy, &mut state) },
        fmi2Status::OK
    );
    (toy, state, other)
}

/// A component that is not an instance of this unit (another unit's, an FMU state, zeroed or
/// misaligned memory) is refused with fmi2Error by every call and left alone by
/// fmi2FreeInstance: nothing is read beyond its tag, nothing logged through another's logger.
#[test]
fn a_component_of_another_unit_or_garbage_is_refused() {
    let (toy_log, other_log) = (Log::default(), Log::default());
    let (toy, mut state, other) = toy_state_and_other(&toy_log, &other_log);
    unsafe {
        let garbage = Box::new([0u64; 32]);
        let zeroed = garbage.as_ptr() as fmi2Component;
        let misaligned = (garbage.as_ptr() as *mut u8).add(1) as fmi2Component;
        let logged = other_log.lock().unwrap().len();
        for (what, c) in [
            ("another unit's instance", other),
            ("an FMU state", state),
            ("zeroed memory", zeroed),
            ("a misaligned pointer", misaligned),
        ] {
            let (vr, mut x) = ([0u32], [0.0]);
            let mut slot: fmi2FMUstate = std::ptr::null_mut();
            for (call, status) in [
                ("do step", api::do_step::<Toy>(c, 0.0, 0.5, 1)),
                (
                    "get",
                    api::get_real::<Toy>(c, vr.as_ptr(), 1, x.as_mut_ptr()),
                ),
                (
                    "set",
                    api::set_real::<Toy>(c, vr.as_ptr(), 1, [1.0].as_ptr()),
                ),
                ("get state", api::get_fmu_state::<Toy>(c, &mut slot)),
                ("reset", api::reset::<Toy>(c)),
                ("terminate", api::terminate::<Toy>(c)),
            ] {
                assert_eq!(status, fmi2Status::Error, "{what}: {call}");
            }
            assert!(slot.is_null(), "{what}: no state made");
            api::free_instance::<Toy>(c);
        }
        assert_eq!(other_log.lock().unwrap().len(), logged, "nothing logged");
        // the other unit's instance was neither used nor freed, nor the state: both still work
        assert_eq!(api::do_step::<Other>(other, 0.0, 0.5, 1), fmi2Status::OK);
        assert_eq!(api::set_fmu_state::<Toy>(toy, state), fmi2Status::OK);
        assert_eq!(api::free_fmu_state::<Toy>(toy, &mut state), fmi2Status::OK);
        api::free_instance::<Toy>(toy);
        api::free_instance::<Other>(other);
    }
}

#[test]
fn a_state_of_another_unit_or_garbage_is_refused() {
    let (toy_log, other_log) = (Log::default(), Log::default());
    let (toy, mut state, other) = toy_state_and_other(&toy_log, &other_log);
    unsafe {
        let mut size = 0;
        let mut slot = state;
        for (call, status) in [
            ("set", api::set_fmu_state::<Other>(other, state)),
            ("get into", api::get_fmu_state::<Other>(other, &mut slot)),
            (
                "size",
                api::serialized_fmu_state_size::<Other>(other, state, &mut size),
            ),
            ("free", api::free_fmu_state::<Other>(other, &mut slot)),
        ] {
            assert_eq!(status, fmi2Status::Error, "{call}");
            assert!(
                last(&other_log).contains("belongs to GUID {toy}"),
                "{call}: {}",
                last(&other_log)
            );
        }
        assert_eq!(slot, state, "a refused free leaves the pointer");
        let garbage = Box::new([0u64; 32]);
        let at = garbage.as_ptr() as fmi2FMUstate;
        assert_eq!(api::set_fmu_state::<Other>(other, at), fmi2Status::Error);
        assert!(last(&other_log).contains("not an FMU state of this runtime"));
        let misaligned = (garbage.as_ptr() as *mut u8).add(1) as fmi2FMUstate;
        assert_eq!(
            api::set_fmu_state::<Other>(other, misaligned),
            fmi2Status::Error
        );
        assert!(last(&other_log).contains("misaligned"));
        // the owner still uses and frees its state
        assert_eq!(api::set_fmu_state::<Toy>(toy, state), fmi2Status::OK);
        assert_eq!(api::free_fmu_state::<Toy>(toy, &mut state), fmi2Status::OK);
        assert!(state.is_null());
        api::free_instance::<Toy>(toy);
        api::free_instance::<Other>(other);
    }
}

/// A snapshot of the toy after a step, as the runtime would hold it.
fn stepped() -> Snapshot<Toy> {
    Snapshot {
        state: State::StepComplete,
        values: Values {
            real: vec![2.0, 1.0],
            integer: vec![],
            boolean: vec![],
            string: vec![],
        },
        model: Some(Toy { y: 1.0 }),
        time: 0.5,
        start_time: 0.0,
        stop_time: Some(1.0),
        last_step_status: fmi2Status::OK,
        ended: false,
    }
}

fn refusal(snapshot: &Snapshot<Toy>) -> String {
    match serialize::from_bytes::<Toy>(&serialize::to_bytes(snapshot).unwrap()) {
        Ok(_) => String::new(),
        Err(reason) => reason,
    }
}

#[test]
fn a_deserialised_state_is_checked_like_input() {
    assert_eq!(refusal(&stepped()), "", "a sound state is accepted");
    let changed = |change: fn(&mut Snapshot<Toy>)| {
        let mut s = stepped();
        change(&mut s);
        s
    };
    for state in [
        State::StartAndEnd,
        State::StepInProgress,
        State::StepCanceled,
        State::Fatal,
    ] {
        let mut s = stepped();
        s.state = state;
        assert!(refusal(&s).contains("no run goes on"), "{state:?}");
    }
    for (what, snapshot, needle) in [
        (
            "StepComplete, no model",
            changed(|s| s.model = None),
            "without a model",
        ),
        (
            "NaN time",
            changed(|s| s.time = f64::NAN),
            "times out of order",
        ),
        (
            "time before start",
            changed(|s| s.time = -1.0),
            "times out of order",
        ),
        (
            "infinite stop",
            changed(|s| s.stop_time = Some(f64::INFINITY)),
            "times out of order",
        ),
        (
            "input out of range",
            changed(|s| s.values.real[0] = 1e3),
            "outside its range",
        ),
        (
            "NaN output",
            changed(|s| s.values.real[1] = f64::NAN),
            "not finite",
        ),
        (
            "NaN model state",
            changed(|s| s.model = Some(Toy { y: f64::NAN })),
            "holds NaN",
        ),
    ] {
        let reason = refusal(&snapshot);
        assert!(reason.contains(needle), "{what}: {reason:?}");
    }
}

#[test]
fn a_blob_with_any_bit_flipped_or_a_value_too_many_is_refused() {
    let bytes = serialize::to_bytes(&stepped()).unwrap();
    for bit in 0..8 * bytes.len() {
        let mut flipped = bytes.clone();
        flipped[bit / 8] ^= 1 << (bit % 8);
        assert!(serialize::from_bytes::<Toy>(&flipped).is_err(), "bit {bit}");
    }
    // one model value too many, sealed with a good checksum: the model refuses it
    let body = &bytes[..bytes.len() - 8];
    let (head, y) = body.split_at(body.len() - 8);
    let mut longer = head[..head.len() - 4].to_vec();
    longer.extend(2u32.to_le_bytes());
    longer.extend(y);
    longer.extend(y);
    longer.extend(serialize::fnv1a64(&longer).to_le_bytes());
    let reason = serialize::from_bytes::<Toy>(&longer).err().unwrap();
    assert!(
        reason.contains("model state has 2 values, this unit's has 1"),
        "{reason}"
    );
}

#[test]
fn an_attitude_input_is_normalised_and_a_zero_quaternion_reads_as_the_identity() {
    let values = |q: [f64; 4]| Values {
        real: q.to_vec(),
        integer: vec![],
        boolean: vec![],
        string: vec![],
    };
    let slots = [0, 1, 2, 3].map(RealSlot);
    // fmpy's SSP runner sets every input to 0 for its first step
    let zero = values([0.0; 4]).attitude(slots);
    assert_eq!(zero, nalgebra::UnitQuaternion::identity());
    let half_turn = values([0.0, 0.0, 0.0, 2.0]).attitude(slots);
    assert!((half_turn.angle() - std::f64::consts::PI).abs() < 1e-15);
    assert!((half_turn.quaternion().norm() - 1.0).abs() < 1e-15);
}
