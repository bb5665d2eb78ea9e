//! One co-simulation instance of an FMU, called through the raw FMI 2.0 functions of its library
//! (the `fmi` crate's import unpacks and loads it). The `fmi` crate's `InstanceCS` offers no
//! `fmi2SetRealInputDerivatives` and hides its component, and the master needs the function to
//! hand BodyDynamics the wrench as a polynomial over each step.
//!
//! Each instance gets its own logger context (the `componentEnvironment` of its callbacks), which
//! keeps the last problem the FMU reported, so a failing call names its reason without a
//! process-wide logger: the master is a library and leaves the `log` global to its caller.
#![deny(clippy::undocumented_unsafe_blocks)]

use std::ffi::{CStr, CString, c_char, c_int, c_void};
use std::sync::Mutex;

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::{CallbackFunctions, Fmi2Error, Fmi2Res, Fmi2Status, binding};
use fmi::traits::{FmiImport, FmiStatus};

pub struct Slave {
    binding: binding::Fmi2Binding,
    step: StepFunctions,
    component: binding::fmi2Component,
    name: String,
    /// The FMU may keep a pointer to its callbacks, and to their context, for as long as it lives.
    _callbacks: Box<CallbackFunctions>,
    log: Box<InstanceLog>,
    /// The orders of the last `fmi2SetRealInputDerivatives`.
    orders: Vec<i32>,
    /// FMU states kept in the FMU's memory ([`Slave::keep`]), freed with the instance.
    kept: Vec<binding::fmi2FMUstate>,
}

// SAFETY: the instance is called from one thread at a time (a Slave is not Sync, and every call
// that changes it takes `&mut self`), FMI 2.0 ties no instance to the thread that instantiated
// it, and the logger's context the instance points to is the Slave's own (a Mutex inside). A
// flight held open moves so to the thread that steps it (Python's, a vector environment's).
unsafe impl Send for Slave {}

pub type Outcome = Result<Fmi2Res, Fmi2Error>;

type Component = binding::fmi2Component;
type ValueReference = binding::fmi2ValueReference;
type Status = binding::fmi2Status;

/// The functions a co-simulation calls every step, looked up once: the binding checks at each
/// call that the library has the function (and panics if not).
struct StepFunctions {
    get_real: unsafe extern "C" fn(Component, *const ValueReference, usize, *mut f64) -> Status,
    set_real: unsafe extern "C" fn(Component, *const ValueReference, usize, *const f64) -> Status,
    do_step: unsafe extern "C" fn(Component, f64, f64, i32) -> Status,
    /// Only units that can interpolate inputs are given derivatives.
    set_real_input_derivatives: Option<
        unsafe extern "C" fn(
            Component,
            *const ValueReference,
            usize,
            *const i32,
            *const f64,
        ) -> Status,
    >,
}

impl StepFunctions {
    fn of(binding: &binding::Fmi2Binding) -> Result<StepFunctions, String> {
        fn required<F: Copy, E: std::fmt::Display>(
            function: &Result<F, E>,
            name: &str,
        ) -> Result<F, String> {
            function
                .as_ref()
                .copied()
                .map_err(|e| format!("the FMU's library has no {name}: {e}"))
        }
        Ok(StepFunctions {
            get_real: required(&binding.fmi2GetReal, "fmi2GetReal")?,
            set_real: required(&binding.fmi2SetReal, "fmi2SetReal")?,
            do_step: required(&binding.fmi2DoStep, "fmi2DoStep")?,
            set_real_input_derivatives: binding.fmi2SetRealInputDerivatives.as_ref().ok().copied(),
        })
    }
}

fn outcome(status: binding::fmi2Status) -> Outcome {
    // the call of every step, inline (the crate's conversion is not)
    if status == binding::fmi2Status_fmi2OK {
        return Ok(Fmi2Res::OK);
    }
    Fmi2Status::from(status).ok()
}

/// The context of one instance's logger: the last message it logged with a status of Warning or
/// worse (an OK message is information, not a reason).
#[derive(Default)]
struct InstanceLog {
    last_problem: Mutex<Option<String>>,
}

unsafe extern "C" {
    /// src/logger.c
    fn vifs_master_fmi2_logger(
        environment: binding::fmi2ComponentEnvironment,
        instance_name: binding::fmi2String,
        status: binding::fmi2Status,
        category: binding::fmi2String,
        message: binding::fmi2String,
        ...
    );
}

/// Called by src/logger.c with the formatted message.
#[unsafe(no_mangle)]
extern "C" fn vifs_master_record(environment: *mut c_void, status: c_int, message: *const c_char) {
    if environment.is_null() || message.is_null() || status == binding::fmi2Status_fmi2OK as c_int {
        return;
    }
    // No panic may unwind into C.
    let _ = std::panic::catch_unwind(|| {
        // SAFETY: the environment is the InstanceLog the Slave owns (it outlives the instance).
        let log = unsafe { &*(environment as *const InstanceLog) };
        // SAFETY: not NULL (checked above): a NUL-terminated string from logger.c.
        let text = unsafe { CStr::from_ptr(message) }
            .to_string_lossy()
            .into_owned();
        log.tell(text);
    });
}

impl InstanceLog {
    /// Keeps `problem` as the last one.
    fn tell(&self, problem: impl Into<String>) {
        if let Ok(mut last) = self.last_problem.lock() {
            *last = Some(problem.into());
        }
    }
}

impl Slave {
    /// `fmi2Instantiate` as co-simulation, logging into the instance's own context.
    pub fn instantiate(import: &Fmi2Import, name: &str) -> Result<Slave, String> {
        let md = import.model_description();
        let identifier = &md
            .co_simulation
            .as_ref()
            .ok_or("not a co-simulation FMU")?
            .model_identifier;
        let binding = match import.binding(identifier) {
            Err(e) if crate::python_host::lacks_python(&e.to_string()) => {
                crate::python_host::load().map_err(|why| format!("{e}: {why}"))?;
                import.binding(identifier)
            }
            loaded => loaded,
        }
        .map_err(|e| e.to_string())?;
        let step = StepFunctions::of(&binding)?;
        let log = Box::<InstanceLog>::default();
        let callbacks = Box::new(CallbackFunctions {
            logger: Some(vifs_master_fmi2_logger),
            component_environment: &*log as *const InstanceLog as *mut c_void,
            ..CallbackFunctions::default()
        });
        let text = |s: &str| CString::new(s).map_err(|e| e.to_string());
        let (c_name, guid) = (text(name)?, text(&md.guid)?);
        let resources = text(&import.canonical_resource_path_string())?;
        // SAFETY: NUL-terminated strings and callbacks that outlive the instance (the Slave owns
        // them and frees the instance first, in Drop), as FMI 2.0 section 2.1.5 requires.
        let component = unsafe {
            binding.fmi2Instantiate(
                c_name.as_ptr(),
                binding::fmi2Type_fmi2CoSimulation,
                guid.as_ptr(),
                resources.as_ptr(),
                &*callbacks as *const CallbackFunctions as _,
                0,
                1,
            )
        };
        if component.is_null() {
            let reason = log.last_problem.lock().ok().and_then(|mut m| m.take());
            return Err(format!(
                "fmi2Instantiate returned NULL{}",
                reason.map(|m| format!(": {m}")).unwrap_or_default()
            ));
        }
        Ok(Slave {
            binding,
            step,
            component,
            name: name.to_owned(),
            _callbacks: callbacks,
            log,
            orders: Vec::new(),
            kept: Vec::new(),
        })
    }

    pub fn name(&self) -> &str {
        &self.name
    }

    /// ": <the last problem the FMU logged>", or nothing; each message is told once.
    pub fn reason(&self) -> String {
        self.log
            .last_problem
            .lock()
            .ok()
            .and_then(|mut m| m.take())
            .map(|m| format!(": {m}"))
            .unwrap_or_default()
    }

    /// `result` of a call, or the error "<instance>: <what> failed (<status>): <reason>".
    #[inline]
    pub fn check(&self, result: Outcome, what: &str) -> Result<Fmi2Res, String> {
        result.map_err(|e| self.failure(e, what))
    }

    #[cold]
    fn failure(&self, e: Fmi2Error, what: &str) -> String {
        format!("{}: {what} failed ({e:?}){}", self.name, self.reason())
    }

    /// `fmi2SetupExperiment` (no tolerance) and `fmi2EnterInitializationMode`.
    pub fn enter_initialization_mode(&mut self, start: f64, stop: f64) -> Outcome {
        let c = self.component;
        // SAFETY: the instance's own component (not NULL: checked at instantiation; freed only in Drop).
        outcome(unsafe { self.binding.fmi2SetupExperiment(c, 0, 0.0, start, 1, stop) })?;
        // SAFETY: the instance's own component (not NULL: checked at instantiation; freed only in Drop).
        outcome(unsafe { self.binding.fmi2EnterInitializationMode(c) })
    }

    pub fn exit_initialization_mode(&mut self) -> Outcome {
        // SAFETY: the instance's own component (not NULL: checked at instantiation; freed only in Drop).
        outcome(unsafe { self.binding.fmi2ExitInitializationMode(self.component) })
    }

    pub fn terminate(&mut self) -> Outcome {
        // SAFETY: the instance's own component (not NULL: checked at instantiation; freed only in Drop).
        outcome(unsafe { self.binding.fmi2Terminate(self.component) })
    }

    /// `fmi2Reset`: back to the instantiated state, the values given before initialization
    /// forgotten (FMI 2.0 section 2.1.6); what the instance logged before is no reason for what
    /// fails after.
    pub fn reset(&mut self) -> Outcome {
        // SAFETY: the instance's own component (not NULL: checked at instantiation; freed only in Drop).
        let result = outcome(unsafe { self.binding.fmi2Reset(self.component) });
        if result.is_ok()
            && let Ok(mut last) = self.log.last_problem.lock()
        {
            *last = None;
        }
        result
    }

    /// Keeps the instance's FMU state in the FMU's memory (`fmi2GetFMUstate`), in `slot` (one of
    /// an earlier call, overwritten) or a new one; the slot. Nothing is serialised.
    pub fn keep(&mut self, slot: Option<usize>) -> Result<usize, String> {
        let c = self.component;
        let (slot, mut state) = match slot.and_then(|s| Some((s, *self.kept.get(s)?))) {
            Some(kept) => kept,
            None => (self.kept.len(), std::ptr::null_mut()),
        };
        // SAFETY: the instance's own component, and a state of this instance (or NULL for a new).
        let got = outcome(unsafe { self.binding.fmi2GetFMUstate(c, &mut state) });
        self.check(got, "fmi2GetFMUstate")?;
        if slot == self.kept.len() {
            self.kept.push(state);
        }
        Ok(slot)
    }

    /// Restores the FMU state kept in `slot` ([`Slave::keep`]).
    pub fn restore_kept(&mut self, slot: usize) -> Result<(), String> {
        let state = *self
            .kept
            .get(slot)
            .ok_or_else(|| format!("{}: no FMU state kept in slot {slot}", self.name))?;
        // SAFETY: a state this instance made and keeps.
        let set = outcome(unsafe { self.binding.fmi2SetFMUstate(self.component, state) });
        self.check(set, "fmi2SetFMUstate").map(|_| ())
    }

    pub fn do_step(&mut self, time: f64, step: f64) -> Outcome {
        // SAFETY: the instance's own component (not NULL: checked at instantiation; freed only in Drop).
        outcome(unsafe { (self.step.do_step)(self.component, time, step, 1) })
    }

    /// After a step returned fmi2Discard: the time the FMU reached if it asks to end the run
    /// there (fmi2Terminated true, fmi2LastSuccessfulTime; FMI 2.0 section 4.2.3), else `None`
    /// (the step failed; also where the FMU cannot say).
    pub fn ended(&mut self) -> Option<f64> {
        let b = &self.binding;
        let get_boolean_status = b.fmi2GetBooleanStatus.as_ref().ok().copied()?;
        let get_real_status = b.fmi2GetRealStatus.as_ref().ok().copied()?;
        let (c, mut terminated, mut time) = (self.component, 0, 0.0);
        let kind = binding::fmi2StatusKind_fmi2Terminated;
        // SAFETY: the instance's own component, and a local for the answer.
        let asked = unsafe { get_boolean_status(c, kind, &mut terminated) };
        if asked != binding::fmi2Status_fmi2OK || terminated == 0 {
            return None;
        }
        let kind = binding::fmi2StatusKind_fmi2LastSuccessfulTime;
        // SAFETY: the instance's own component, and a local for the answer.
        let told = unsafe { get_real_status(c, kind, &mut time) };
        (told == binding::fmi2Status_fmi2OK && time.is_finite()).then_some(time)
    }

    pub fn get_real(&mut self, vrs: &[u32], values: &mut [f64]) -> Outcome {
        assert_eq!(vrs.len(), values.len());
        let (c, n) = (self.component, vrs.len());
        // SAFETY: the instance's own component, and arrays of `n` values each (asserted) that outlive the call.
        outcome(unsafe { (self.step.get_real)(c, vrs.as_ptr(), n, values.as_mut_ptr()) })
    }

    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Outcome {
        assert_eq!(vrs.len(), values.len());
        let (c, n) = (self.component, vrs.len());
        // SAFETY: the instance's own component, and arrays of `n` values each (asserted) that outlive the call.
        outcome(unsafe { (self.step.set_real)(c, vrs.as_ptr(), n, values.as_ptr()) })
    }

    /// Derivatives of the order `order` of Real inputs (FMI 2.0 section 4.2.1).
    pub fn set_real_input_derivatives(
        &mut self,
        vrs: &[u32],
        order: i32,
        values: &[f64],
    ) -> Outcome {
        assert_eq!(vrs.len(), values.len());
        let (c, n) = (self.component, vrs.len());
        let Some(set_real_input_derivatives) = self.step.set_real_input_derivatives else {
            self.log
                .tell("the FMU's library has no fmi2SetRealInputDerivatives");
            return Err(Fmi2Error::Error);
        };
        // kept between calls: nothing is allocated while stepping
        if self.orders.len() != n || self.orders.first() != Some(&order) {
            self.orders.clear();
            self.orders.resize(n, order);
        }
        let orders = self.orders.as_ptr();
        // SAFETY: the instance's own component, and arrays of `n` values each (asserted) that outlive the call.
        outcome(unsafe { set_real_input_derivatives(c, vrs.as_ptr(), n, orders, values.as_ptr()) })
    }

    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Outcome {
        assert_eq!(vrs.len(), values.len());
        let (c, n) = (self.component, vrs.len());
        // SAFETY: the instance's own component, and arrays of `n` values each (asserted) that outlive the call.
        outcome(unsafe {
            self.binding
                .fmi2SetInteger(c, vrs.as_ptr(), n, values.as_ptr())
        })
    }

    pub fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> Outcome {
        assert_eq!(vrs.len(), values.len());
        let (c, n) = (self.component, vrs.len());
        let values: Vec<binding::fmi2Boolean> = values.iter().map(|&b| b as _).collect();
        // SAFETY: the instance's own component, and arrays of `n` values each (asserted) that outlive the call.
        outcome(unsafe {
            self.binding
                .fmi2SetBoolean(c, vrs.as_ptr(), n, values.as_ptr())
        })
    }

    pub fn set_string(&mut self, vrs: &[u32], values: &[CString]) -> Outcome {
        assert_eq!(vrs.len(), values.len());
        let (c, n) = (self.component, vrs.len());
        let pointers: Vec<_> = values.iter().map(|s| s.as_ptr()).collect();
        // SAFETY: the instance's own component, and arrays of `n` values each (asserted) that outlive the call.
        outcome(unsafe {
            self.binding
                .fmi2SetString(c, vrs.as_ptr(), n, pointers.as_ptr())
        })
    }
}

impl Drop for Slave {
    fn drop(&mut self) {
        for state in &mut self.kept {
            // SAFETY: a state this instance made, freed once, before the instance.
            unsafe { self.binding.fmi2FreeFMUstate(self.component, state) };
        }
        // SAFETY: the instance's own component, freed once; no call on it follows.
        unsafe { self.binding.fmi2FreeInstance(self.component) }
    }
}
