//! One FMU instance: the state machine, variable access and stepping, in safe Rust. The C entry
//! points in [`super::api`] only convert pointers and report the outcome.
//!
//! An argument error (unknown value reference, wrong type, NaN, value out of range, call in the
//! wrong state, bad step) returns fmi2Error and leaves the instance as it was, so the master may
//! correct the call and go on.
//!
//! A step the physics cannot take (a state that stops being finite, or more work than the unit's
//! budget for one step: the body spins too fast for the step, too many wingbeats or optic-flow
//! substeps) returns fmi2Discard with the reason and puts the instance in StepFailed (FMI 2.0,
//! section 4.2.3). The units check their budgets before they change anything, so nothing of such
//! a step is applied: fmi2LastSuccessfulTime is its communication point and fmi2Terminated is false (the unit does not ask to stop; the step was too long).
//! A unit may also end the run within a step ([`Stepped::Ended`]: the body touched a surface):
//! fmi2Discard with the reason, StepFailed, fmi2LastSuccessfulTime the instant it ended at (the
//! unit's state and outputs are those of that instant) and fmi2Terminated true.
//! From StepFailed the master may read values and statuses, then either restore an FMU state
//! got before the step (fmi2SetFMUstate, back to StepComplete) and retry with a shorter step, or
//! terminate, reset or free the instance; fmi2DoStep itself is refused until then (as in the
//! Reference FMUs' state masks).

use super::adapter::Forward;
use super::input_derivatives::{self, InputDerivatives};
use super::interface::{Causality, Interface, Values, VarType, Variability, Variable};
use super::logger::Logger;
use super::model::{Model, Stepped};
use super::state::{Function, State};
use super::state_cursor;
use super::types::*;

/// Why a call did not succeed: the status to return and the message for the logger.
#[derive(Debug)]
pub struct Failure {
    pub status: fmi2Status,
    pub message: String,
}

pub type Outcome<T = ()> = Result<T, Failure>;

pub fn error(message: impl Into<String>) -> Failure {
    Failure {
        status: fmi2Status::Error,
        message: message.into(),
    }
}

fn discard(message: impl Into<String>) -> Failure {
    Failure {
        status: fmi2Status::Discard,
        message: message.into(),
    }
}

/// What an FMU state (`fmi2FMUstate`) holds: everything that evolves during a run.
#[derive(Clone)]
pub struct Snapshot<M> {
    pub state: State,
    pub values: Values,
    pub model: Option<M>,
    pub time: f64,
    pub start_time: f64,
    pub stop_time: Option<f64>,
    pub last_step_status: fmi2Status,
    /// The unit ended the run within the last step ([`Stepped::Ended`]).
    pub ended: bool,
}

pub struct Instance<M: Model> {
    pub(super) logger: Logger,
    /// Instantiated as Model Exchange (else co-simulation), for the life of the instance.
    pub(super) model_exchange: bool,
    pub(super) run: Snapshot<M>,
    pub(super) outputs: Outputs,
    /// Derivatives of the inputs for the next step only, so not part of an FMU state: restoring a
    /// state or resetting clears them, as a step does.
    input_derivatives: InputDerivatives,
    /// Strings returned by the last `fmi2GetString`, kept alive until the next call (FMI 2.0).
    pub(super) returned_strings: Vec<std::ffi::CString>,
    /// Slots of the Real outputs as runs of consecutive slots (build.rs numbers a unit's
    /// outputs mostly together), checked to be finite after each computation: a run is checked
    /// in one pass with no branch per value.
    real_output_runs: Vec<std::ops::Range<usize>>,
    /// By value reference, what a Real get or set checks.
    real_access: Vec<RealAccess>,
    /// The states (bits of [`State`]) in which the only Reals that may be set are inputs (all
    /// but initialization where the unit has no tunable parameter): a set there leaves the
    /// outputs of the state alone as they were, with no test per value.
    real_inputs_only: u32,
}

/// How many models a thread keeps of each kind ([`Instance::build`], [`from_parameters`]): a run
/// builds a unit from its start inputs, then from those the connections bring, and the next run
/// the same again.
const KEPT: usize = 4;

/// What a thread built lately, the latest last, each with what it was built from.
type Kept = std::cell::RefCell<Vec<Box<dyn std::any::Any>>>;

thread_local! {
    /// The models ([`Instance::build`]). A library is one unit, so they serve every instance of
    /// it; a test binary holding several units keeps each one's among them.
    static BUILT: Kept = const { std::cell::RefCell::new(Vec::new()) };
    /// What [`from_parameters`] built, with the interface and the parameters.
    static FROM_PARAMETERS: Kept = const { std::cell::RefCell::new(Vec::new()) };
}

/// A copy of what `kept` holds as built from `key` (a `T` of the same key), else `build()` now,
/// then kept in place of the oldest.
fn kept_or_built<K: PartialEq + 'static, T: Clone + 'static>(
    kept: &'static std::thread::LocalKey<Kept>,
    key: K,
    build: impl FnOnce() -> Result<T, String>,
) -> Result<T, String> {
    let copy = kept.with_borrow(|kept| {
        kept.iter().find_map(|b| {
            let (from, made) = b.downcast_ref::<(K, T)>()?;
            (*from == key).then(|| made.clone())
        })
    });
    if let Some(made) = copy {
        return Ok(made);
    }
    let made = build()?;
    kept.with_borrow_mut(|kept| {
        if kept.len() == KEPT {
            kept.remove(0);
        }
        kept.push(Box::new((key, made.clone())));
    });
    Ok(made)
}

/// A copy of what `build` made lately on this thread from parameters of the same bits (of the
/// same interface), else `build` now: for the costly part of a model that reads parameters
/// alone (a controller's design), which the builds of initialization, from the same
/// parameters and changing inputs, then share. `build` is given the parameters of `values` and
/// every other variable at its start value, so what it makes depends on nothing else.
pub fn from_parameters<T: Clone + 'static>(
    interface: &'static Interface,
    values: &Values,
    build: impl FnOnce(&Values) -> Result<T, String>,
) -> Result<T, String> {
    let key = (
        std::ptr::from_ref(interface),
        Given::of(interface, values, None),
    );
    kept_or_built(&FROM_PARAMETERS, key, || {
        let mut parameters = interface.start_values();
        for v in interface.variables {
            if v.causality == Causality::Parameter {
                match v.ty {
                    VarType::Real => parameters.real[v.slot] = values.real[v.slot],
                    VarType::Integer => parameters.integer[v.slot] = values.integer[v.slot],
                    VarType::Boolean => parameters.boolean[v.slot] = values.boolean[v.slot],
                    VarType::String => parameters.string[v.slot].clone_from(&values.string[v.slot]),
                }
            }
        }
        build(&parameters)
    })
}

/// What [`Model::new`] builds a model from: the time and the values the master may set (the
/// parameters and inputs; the outputs, which the model writes, are left out), Reals by their
/// bits; without a time, the parameters alone ([`from_parameters`]).
#[derive(PartialEq)]
struct Given {
    time: Option<u64>,
    real: Vec<u64>,
    integer: Vec<i32>,
    boolean: Vec<bool>,
    string: Vec<String>,
}

impl Given {
    fn of(interface: &Interface, values: &Values, time: Option<f64>) -> Given {
        let mut given = Given {
            time: time.map(f64::to_bits),
            real: Vec::new(),
            integer: Vec::new(),
            boolean: Vec::new(),
            string: Vec::new(),
        };
        let set = interface.variables.iter().filter(|v| {
            v.causality == Causality::Parameter
                || (time.is_some() && v.causality == Causality::Input)
        });
        for v in set {
            match v.ty {
                VarType::Real => given.real.push(values.real[v.slot].to_bits()),
                VarType::Integer => given.integer.push(values.integer[v.slot]),
                VarType::Boolean => given.boolean.push(values.boolean[v.slot]),
                VarType::String => given.string.push(values.string[v.slot].clone()),
            }
        }
        given
    }
}

/// How far the outputs in the values are those of the present inputs, parameters, state and time.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Outputs {
    Current,
    /// Only inputs were set since they were computed: the outputs of the state alone still
    /// hold, the others are computed again by [`Model::calculate_feedthrough`].
    InputsChanged,
    /// Something else changed (a step, a parameter, the state, the time): all are computed again.
    Stale,
}

/// What `fmi2GetReal` and `fmi2SetReal` check of one value reference, packed so a call checks
/// all its references in one pass over a small table; a call that fails it goes through the
/// checks one by one ([`Instance::writable`]), which name the reason. Derived from the same
/// rules ([`settable`], [`check_range`]), so both accept the same calls.
#[derive(Clone, Copy)]
struct RealAccess {
    /// The variable is a Real, in this Real slot.
    real: bool,
    slot: usize,
    /// The states (bits of [`State`]) in which it may be set.
    settable: u32,
    /// A continuous input: it takes derivatives.
    continuous_input: bool,
    /// The range `[min, max]` narrowed to the finite numbers, so that one pair of comparisons
    /// refuses NaN (every comparison false), the infinities and the values out of range:
    /// `lowest <= x <= highest` exactly where [`within`]`(x, min, max)`.
    lowest: f64,
    highest: f64,
}

impl RealAccess {
    fn of(v: &Variable) -> RealAccess {
        let states = states();
        RealAccess {
            real: v.ty == VarType::Real,
            slot: v.slot,
            settable: match v.ty {
                VarType::Real => states.filter(|&s| settable(v, s)).map(|s| s as u32).sum(),
                _ => 0,
            },
            continuous_input: v.ty == VarType::Real
                && v.causality == Causality::Input
                && v.variability == Variability::Continuous,
            lowest: v.min.max(-f64::MAX),
            highest: v.max.min(f64::MAX),
        }
    }

    /// Whether `value` may be set in `state`: every check of [`Instance::writable`] with
    /// [`check_range`] passes.
    fn accepts(&self, state: State, value: f64) -> bool {
        self.settable & state as u32 != 0 && self.lowest <= value && value <= self.highest
    }
}

/// Every state of the machine.
fn states() -> impl Iterator<Item = State> {
    (0..u32::BITS).filter_map(|bit| State::from_bits(1 << bit))
}

/// Whether variable `v` may be set in `state` (FMI 2.0, sections 3.2.3 and 4.2.4).
fn settable(v: &Variable, state: State) -> bool {
    match state {
        State::Instantiated | State::InitializationMode => {
            v.variability != Variability::Constant
                && (v.causality == Causality::Input || v.has_start_initial)
        }
        // between events only continuous inputs may change
        State::ContinuousTimeMode => {
            v.causality == Causality::Input && v.variability == Variability::Continuous
        }
        _ => {
            v.causality == Causality::Input
                || (v.causality == Causality::Parameter && v.variability == Variability::Tunable)
        }
    }
}

/// Largest difference tolerated between the master's communication point and the FMU's time:
/// masters that compute `t = n h` drift from `t += h` by a few ulps.
fn time_tolerance(time: f64) -> f64 {
    1e-9 * time.abs().max(1.0)
}

/// Whether `value` may be set to a Real of range `[min, max]`: finite and within it.
fn within(value: f64, min: f64, max: f64) -> bool {
    value.is_finite() && min <= value && value <= max
}

/// Whether every value is finite, in one pass with no branch per value (the compiler
/// vectorises it): a value is not finite where its exponent bits are all ones, and only then
/// does adding one to the exponent carry into the sign bit.
#[inline]
fn all_finite(values: &[f64]) -> bool {
    const EXPONENT: u64 = 0x7ff0_0000_0000_0000;
    const EXPONENT_ONE: u64 = 1 << 52;
    let carries = values.iter().fold(0, |carries, x| {
        carries | ((x.to_bits() & EXPONENT) + EXPONENT_ONE)
    });
    carries >> 63 == 0
}

/// `slots` in order as runs of consecutive slots.
fn runs(slots: impl IntoIterator<Item = usize>) -> Vec<std::ops::Range<usize>> {
    let mut runs: Vec<std::ops::Range<usize>> = Vec::new();
    for slot in slots {
        match runs.last_mut() {
            Some(run) if run.end == slot => run.end += 1,
            _ => runs.push(slot..slot + 1),
        }
    }
    runs
}

/// Reads the Real values of `vrs` into `out` in one pass that checks each reference as it goes;
/// whether all are known Reals (else `out` holds no result).
#[inline]
fn read_reals(
    real: &[f64],
    access: &[RealAccess],
    vrs: &[fmi2ValueReference],
    out: &mut [f64],
) -> bool {
    let mut known = true;
    for (o, &vr) in out.iter_mut().zip(vrs) {
        match access.get(vr as usize) {
            Some(a) if a.real => *o = real[a.slot],
            _ => known = false,
        }
    }
    known
}

/// The smallest range that holds every one of `slots` (empty if none).
fn slot_range(slots: impl Iterator<Item = usize> + Clone) -> std::ops::Range<usize> {
    match (slots.clone().min(), slots.max()) {
        (Some(first), Some(last)) => first..last + 1,
        _ => 0..0,
    }
}

fn check_range(v: &Variable, value: f64) -> Result<(), String> {
    if within(value, v.min, v.max) {
        return Ok(());
    }
    if !value.is_finite() {
        return Err(format!("value {value:?} for {} is not finite", v.name));
    }
    Err(format!(
        "value {value:?} for {} is outside its range [{:?}, {:?}] {}",
        v.name, v.min, v.max, v.unit
    ))
}

/// Checks values read back from bytes as the setters check input: every Real finite, every
/// parameter and input within its declared range.
pub fn check_values(interface: &Interface, values: &Values) -> Result<(), String> {
    for v in interface.variables {
        let ranged = matches!(v.causality, Causality::Parameter | Causality::Input);
        match v.ty {
            VarType::Real if ranged => check_range(v, values.real[v.slot])?,
            VarType::Real if !values.real[v.slot].is_finite() => {
                return Err(format!(
                    "value {} for {} is not finite",
                    values.real[v.slot], v.name
                ));
            }
            VarType::Integer if ranged => check_range(v, values.integer[v.slot] as f64)?,
            _ => {}
        }
    }
    Ok(())
}

impl<M: Model> Snapshot<M> {
    /// Checks that a snapshot read back from bytes is one a run can go on from: a machine state
    /// to resume in (with a model wherever the run has one) and finite times in order.
    pub fn check_resumable(&self) -> Result<(), String> {
        let has_model = self.model.is_some();
        let resumable = match self.state {
            State::Instantiated => !has_model,
            State::InitializationMode => true,
            State::StepComplete
            | State::StepFailed
            | State::Terminated
            | State::EventMode
            | State::ContinuousTimeMode => has_model,
            _ => false,
        };
        if !resumable {
            return Err(format!(
                "serialised state is in machine state {:?} {} a model, from which no run goes on",
                self.state,
                if has_model { "with" } else { "without" }
            ));
        }
        let times_in_order = self.start_time.is_finite()
            && self.time.is_finite()
            && self.time >= self.start_time
            && self
                .stop_time
                .is_none_or(|stop| stop.is_finite() && stop >= self.start_time);
        if !times_in_order {
            return Err(format!(
                "serialised state has times out of order: start {:?}, time {:?}, stop {:?}",
                self.start_time, self.time, self.stop_time
            ));
        }
        Ok(())
    }
}

impl<M: Model> Instance<M> {
    pub fn new(logger: Logger, model_exchange: bool) -> Self {
        Instance {
            logger,
            model_exchange,
            run: Self::fresh_run(),
            outputs: Outputs::Stale,
            input_derivatives: InputDerivatives::new(
                M::INTERFACE.counts[0],
                slot_range(
                    M::INTERFACE
                        .variables
                        .iter()
                        .filter(|&v| RealAccess::of(v).continuous_input)
                        .map(|v| v.slot),
                ),
            ),
            returned_strings: Vec::new(),
            real_output_runs: runs(
                M::INTERFACE
                    .variables
                    .iter()
                    .filter(|v| v.causality == Causality::Output && v.ty == VarType::Real)
                    .map(|v| v.slot),
            ),
            real_access: M::INTERFACE.variables.iter().map(RealAccess::of).collect(),
            real_inputs_only: states()
                .filter(|&state| {
                    M::INTERFACE.variables.iter().all(|v| {
                        v.ty != VarType::Real
                            || v.causality == Causality::Input
                            || !settable(v, state)
                    })
                })
                .map(|state| state as u32)
                .sum(),
        }
    }

    /// The model of the present values and time: a copy of one this thread built lately from the
    /// same parameters, inputs and time, else built now. Initialization
    /// reads the outputs several times and then exits with the same values, the runs of a sweep
    /// on one thread mostly build a unit from the same parameters, and a build may be costly
    /// (the controller's design). A model is a function of what it is built from (its instances
    /// share nothing), and the copy is taken before any output or step changed it.
    fn build(&self) -> Result<M, String> {
        let given = Given::of(M::INTERFACE, &self.run.values, Some(self.run.time));
        kept_or_built(&BUILT, given, || M::new(&self.run.values, self.run.time))
    }

    fn fresh_run() -> Snapshot<M> {
        Snapshot {
            state: State::Instantiated,
            values: M::INTERFACE.start_values(),
            model: None,
            time: 0.0,
            start_time: 0.0,
            stop_time: None,
            last_step_status: fmi2Status::OK,
            ended: false,
        }
    }

    pub fn state(&self) -> State {
        self.run.state
    }

    pub fn check(&self, function: Function) -> Outcome {
        if self.run.state as u32 & function.allowed() == 0 {
            Err(error(format!(
                "{function} may not be called in state {:?}",
                self.run.state
            )))
        } else {
            Ok(())
        }
    }

    pub(super) fn enter(&mut self, state: State) {
        self.logger
            .event(&format!("state {:?} -> {:?}", self.run.state, state));
        self.run.state = state;
    }

    /// The instance can no longer be used: only reset or free it.
    pub fn fail(&mut self, state: State) {
        self.run.state = state;
    }

    pub fn set_debug_logging(&mut self, logging_on: bool, categories: &[String]) -> Outcome {
        self.check(Function::SetDebugLogging)?;
        self.logger
            .set_debug_logging(logging_on, categories)
            .map_err(error)
    }

    pub fn setup_experiment(&mut self, start_time: f64, stop_time: Option<f64>) -> Outcome {
        self.check(Function::SetupExperiment)?;
        if !start_time.is_finite() {
            return Err(error(format!("start time {start_time:?} is not finite")));
        }
        if let Some(stop) = stop_time
            && !(stop.is_finite() && stop >= start_time)
        {
            return Err(error(format!(
                "stop time {stop:?} is not a finite time after the start time {start_time:?}"
            )));
        }
        self.run.start_time = start_time;
        self.run.time = start_time;
        self.run.stop_time = stop_time;
        Ok(())
    }

    pub fn enter_initialization_mode(&mut self) -> Outcome {
        self.check(Function::EnterInitializationMode)?;
        self.run.time = self.run.start_time;
        self.outputs = Outputs::Stale;
        self.enter(State::InitializationMode);
        Ok(())
    }

    pub fn exit_initialization_mode(&mut self) -> Outcome {
        self.check(Function::ExitInitializationMode)?;
        let model = self.build().map_err(error)?;
        self.run.model = Some(model);
        self.outputs = Outputs::Stale;
        self.update_outputs()?;
        self.enter(if self.model_exchange {
            State::EventMode
        } else {
            State::StepComplete
        });
        Ok(())
    }

    pub fn terminate(&mut self) -> Outcome {
        self.check(Function::Terminate)?;
        self.enter(State::Terminated);
        Ok(())
    }

    pub fn reset(&mut self) -> Outcome {
        self.check(Function::Reset)?;
        self.run = Self::fresh_run();
        self.outputs = Outputs::Stale;
        self.input_derivatives.clear();
        self.logger.event("reset to start values");
        Ok(())
    }

    /// Recomputes the outputs if an input, parameter or the state changed since they were last
    /// computed (the test inline: most gets after the first of a step find them current).
    #[inline]
    pub(super) fn update_outputs(&mut self) -> Outcome {
        if self.outputs != Outputs::Current {
            self.compute_outputs()
        } else {
            Ok(())
        }
    }

    /// Computes the outputs, after a change of inputs alone those that depend on them; in
    /// initialization mode the model is rebuilt, since parameters may still change.
    fn compute_outputs(&mut self) -> Outcome {
        let rebuild = self.run.state == State::InitializationMode || self.run.model.is_none();
        if rebuild {
            self.run.model = Some(self.build().map_err(error)?);
        }
        let model = self.run.model.as_mut().expect("built above");
        let values = &mut self.run.values;
        let feedthrough = !rebuild && self.outputs == Outputs::InputsChanged;
        if feedthrough && let Some(result) = model.calculate_feedthrough(values) {
            result
        } else {
            model.calculate_outputs(values)
        }
        .map_err(error)?;
        if let Some(slot) = self.non_finite_output() {
            let real = &self.run.values.real;
            let v = M::INTERFACE.variables.iter().find(|v| {
                v.causality == Causality::Output && v.ty == VarType::Real && v.slot == slot
            });
            return Err(error(format!(
                "output {} is not finite ({:?})",
                v.map_or("?", |v| v.name),
                real[slot]
            )));
        }
        self.outputs = Outputs::Current;
        Ok(())
    }

    /// The first Real output slot whose value is not finite, if any.
    fn non_finite_output(&self) -> Option<usize> {
        let real = &self.run.values.real;
        let runs = &self.real_output_runs;
        if runs.iter().all(|run| all_finite(&real[run.clone()])) {
            return None;
        }
        runs.iter()
            .cloned()
            .flatten()
            .find(|&s| !real[s].is_finite())
    }

    pub(super) fn variable(
        &self,
        vr: fmi2ValueReference,
        ty: VarType,
    ) -> Outcome<&'static Variable> {
        let v = M::INTERFACE
            .variable(vr)
            .ok_or_else(|| error(format!("unknown value reference {vr}")))?;
        if v.ty != ty {
            return Err(error(format!(
                "variable {} (value reference {vr}) is of type {:?}, not {ty:?}",
                v.name, v.ty
            )));
        }
        Ok(v)
    }

    /// Checks a get of `vrs` (state, known references of type `ty`) and brings the outputs up to
    /// date; then the caller reads the slots.
    fn readable(&mut self, function: Function, vrs: &[fmi2ValueReference], ty: VarType) -> Outcome {
        self.check(function)?;
        for &vr in vrs {
            self.variable(vr, ty)?;
        }
        self.update_outputs()
    }

    /// Checks a set of `vrs`: known, of type `ty`, settable in the present state (FMI 2.0,
    /// sections 3.2.3 and 4.2.4), and each value accepted by `accept`. Nothing is written unless
    /// all pass.
    fn writable<T: Copy>(
        &self,
        function: Function,
        vrs: &[fmi2ValueReference],
        values: &[T],
        ty: VarType,
        accept: impl Fn(&Variable, T) -> Outcome,
    ) -> Outcome {
        self.check(function)?;
        for (&vr, &value) in vrs.iter().zip(values) {
            let v = self.variable(vr, ty)?;
            if !settable(v, self.run.state) {
                return Err(error(format!(
                    "variable {} ({:?}, {:?}) may not be set in state {:?}",
                    v.name, v.causality, v.variability, self.run.state
                )));
            }
            accept(v, value)?;
        }
        Ok(())
    }

    /// The slot of `vr`, which a check before has found to exist.
    fn slot(vr: fmi2ValueReference) -> usize {
        M::INTERFACE.variables[vr as usize].slot
    }

    fn check_range(v: &Variable, value: f64) -> Outcome {
        check_range(v, value).map_err(error)
    }

    pub fn get_real(&mut self, vrs: &[fmi2ValueReference], out: &mut [f64]) -> Outcome {
        // one pass that reads and checks, once the outputs are current; but where computing them
        // builds the model, which may fail on a parameter, the references are checked first, so
        // that a wrong one is the reason given
        let model_built = self.run.model.is_some() && self.run.state != State::InitializationMode;
        if model_built && self.check(Function::GetReal).is_ok() {
            self.update_outputs()?;
            if read_reals(&self.run.values.real, &self.real_access, vrs, out) {
                return Ok(());
            }
        }
        self.readable(Function::GetReal, vrs, VarType::Real)?;
        read_reals(&self.run.values.real, &self.real_access, vrs, out);
        Ok(())
    }

    pub fn get_integer(&mut self, vrs: &[fmi2ValueReference], out: &mut [i32]) -> Outcome {
        self.readable(Function::GetInteger, vrs, VarType::Integer)?;
        for (o, &vr) in out.iter_mut().zip(vrs) {
            *o = self.run.values.integer[Self::slot(vr)];
        }
        Ok(())
    }

    pub fn get_boolean(&mut self, vrs: &[fmi2ValueReference], out: &mut [fmi2Boolean]) -> Outcome {
        self.readable(Function::GetBoolean, vrs, VarType::Boolean)?;
        for (o, &vr) in out.iter_mut().zip(vrs) {
            *o = if self.run.values.boolean[Self::slot(vr)] {
                FMI2_TRUE
            } else {
                FMI2_FALSE
            };
        }
        Ok(())
    }

    /// The strings of `vrs`; the caller keeps them alive until the next call (FMI 2.0).
    pub fn get_string(&mut self, vrs: &[fmi2ValueReference]) -> Outcome<Vec<String>> {
        self.readable(Function::GetString, vrs, VarType::String)?;
        Ok(vrs
            .iter()
            .map(|&vr| self.run.values.string[Self::slot(vr)].clone())
            .collect())
    }

    pub fn set_real(&mut self, vrs: &[fmi2ValueReference], values: &[f64]) -> Outcome {
        let state = self.run.state;
        let accepted = |(vr, x): (&u32, &f64)| {
            self.real_access
                .get(*vr as usize)
                .is_some_and(|a| a.accepts(state, *x))
        };
        if !(self.check(Function::SetReal).is_ok() && vrs.iter().zip(values).all(accepted)) {
            self.writable(
                Function::SetReal,
                vrs,
                values,
                VarType::Real,
                Self::check_range,
            )?;
        }
        // slices, so that their bounds stay in registers across the stores
        let (real, access): (&mut [f64], &[RealAccess]) =
            (&mut self.run.values.real, &self.real_access);
        for (&vr, &x) in vrs.iter().zip(values) {
            real[access[vr as usize].slot] = x;
        }
        // a new value is held over the step unless a derivative is set after it
        if !self.input_derivatives.all_zero() {
            for &vr in vrs {
                self.input_derivatives.clear_slot(access[vr as usize].slot);
            }
        }
        // inputs alone leave the outputs of the state alone as they were; outputs already
        // stale (as after a step) stay so
        if self.outputs != Outputs::Stale {
            self.outputs = if self.real_inputs_only & state as u32 != 0 {
                Outputs::InputsChanged
            } else {
                Outputs::Stale
            };
        }
        Ok(())
    }

    pub fn set_integer(&mut self, vrs: &[fmi2ValueReference], values: &[i32]) -> Outcome {
        self.writable(
            Function::SetInteger,
            vrs,
            values,
            VarType::Integer,
            |v, x| Self::check_range(v, x as f64),
        )?;
        for (&vr, &x) in vrs.iter().zip(values) {
            self.run.values.integer[Self::slot(vr)] = x;
        }
        self.outputs = Outputs::Stale;
        Ok(())
    }

    /// Any value but fmi2False is true, as C reads it.
    pub fn set_boolean(&mut self, vrs: &[fmi2ValueReference], values: &[fmi2Boolean]) -> Outcome {
        self.writable(
            Function::SetBoolean,
            vrs,
            values,
            VarType::Boolean,
            |_, _| Ok(()),
        )?;
        for (&vr, &x) in vrs.iter().zip(values) {
            self.run.values.boolean[Self::slot(vr)] = x != FMI2_FALSE;
        }
        self.outputs = Outputs::Stale;
        Ok(())
    }

    pub fn set_string(&mut self, vrs: &[fmi2ValueReference], values: Vec<String>) -> Outcome {
        let placeholders = vec![(); values.len()];
        self.writable(
            Function::SetString,
            vrs,
            &placeholders,
            VarType::String,
            |_, _| Ok(()),
        )?;
        for (&vr, x) in vrs.iter().zip(values) {
            self.run.values.string[Self::slot(vr)] = x;
        }
        self.outputs = Outputs::Stale;
        Ok(())
    }

    /// `fmi2SetRealInputDerivatives`: checked like `fmi2SetReal` (state, known Real references),
    /// and each must be a continuous input, of an order 1..=2, finite; nothing is written unless
    /// all pass. Semantics in [`super::input_derivatives`].
    pub fn set_real_input_derivatives(
        &mut self,
        vrs: &[fmi2ValueReference],
        orders: &[fmi2Integer],
        values: &[f64],
    ) -> Outcome {
        const FUNCTION: Function = Function::SetRealInputDerivatives;
        let access = &self.real_access;
        // every value tested, with no branch per value, as most calls pass
        let accepted = |ok: bool, ((vr, order), value): ((&u32, &fmi2Integer), &f64)| {
            ok & access.get(*vr as usize).is_some_and(|a| a.continuous_input)
                & (1..=input_derivatives::MAX_ORDER as fmi2Integer).contains(order)
                & value.is_finite()
        };
        let all_accepted = M::INTERFACE.can_interpolate_inputs
            && self.check(FUNCTION).is_ok()
            && vrs.iter().zip(orders).zip(values).fold(true, accepted);
        if !all_accepted {
            self.derivatives_refused(vrs, orders, values)?;
        }
        for ((&vr, &order), &value) in vrs.iter().zip(orders).zip(values) {
            self.input_derivatives
                .set(access[vr as usize].slot, order as usize, value);
        }
        Ok(())
    }

    /// The checks of `fmi2SetRealInputDerivatives` one by one, for the reason of a refusal.
    fn derivatives_refused(
        &self,
        vrs: &[fmi2ValueReference],
        orders: &[fmi2Integer],
        values: &[f64],
    ) -> Outcome {
        const FUNCTION: Function = Function::SetRealInputDerivatives;
        self.check(FUNCTION)?;
        if !M::INTERFACE.can_interpolate_inputs {
            return Err(error(format!("{FUNCTION}: canInterpolateInputs is false")));
        }
        for ((&vr, &order), &value) in vrs.iter().zip(orders).zip(values) {
            let v = self.variable(vr, VarType::Real)?;
            if v.causality != Causality::Input || v.variability != Variability::Continuous {
                return Err(error(format!(
                    "{FUNCTION}: {} is not a continuous input",
                    v.name
                )));
            }
            if !(1..=input_derivatives::MAX_ORDER as fmi2Integer).contains(&order) {
                return Err(error(format!(
                    "{FUNCTION}: order {order} for {} is not 1 to {}",
                    v.name,
                    input_derivatives::MAX_ORDER
                )));
            }
            if !value.is_finite() {
                return Err(error(format!(
                    "{FUNCTION}: derivative {value} of {} is not finite",
                    v.name
                )));
            }
        }
        Ok(())
    }

    pub fn do_step(&mut self, time: f64, step: f64) -> Outcome {
        self.check(Function::DoStep)?;
        // NaN fails both comparisons
        if !(step > 0.0 && step < f64::INFINITY) {
            return Err(error(format!(
                "communication step size {step:?} is not positive"
            )));
        }
        let tolerance = time_tolerance(self.run.time);
        if !time.is_finite() || (time - self.run.time).abs() > tolerance {
            return Err(error(format!(
                "communication point {time:?} differs from the FMU's time {:?}",
                self.run.time
            )));
        }
        if let Some(stop) = self.run.stop_time
            && time + step > stop + tolerance
        {
            return Err(error(format!(
                "step from {time:?} by {step:?} would pass the stop time {stop:?}"
            )));
        }
        // a step below the float spacing at t (1e-300 at 0.1, 1e-4 at 1e17) would leave the
        // time where it is while the model integrates over it: nothing to compute
        if time + step == time {
            return Err(self.step_discarded(format!(
                "step {step:?} is below the spacing of floats at t = {time:?} ({:?}): the time would not advance",
                time.next_up() - time
            )));
        }
        let model = self.run.model.as_mut().ok_or_else(|| {
            error(format!(
                "{}: the instance has no model to step",
                Function::DoStep
            ))
        })?;
        let result = model
            .do_step_interpolated(&self.run.values, &self.input_derivatives, time, step)
            .and_then(|stepped| state_cursor::check_finite(model).map(|()| stepped));
        self.input_derivatives.clear();
        if result.is_ok()
            && let Some(warning) = model.take_warning()
        {
            self.logger.status(fmi2Status::Warning, &warning);
        }
        match result {
            Ok(Stepped::Completed) => {
                self.run.time = time + step;
                self.run.last_step_status = fmi2Status::OK;
                self.outputs = Outputs::Stale;
                Ok(())
            }
            Ok(Stepped::Ended {
                time: reached,
                reason,
            }) => {
                self.run.time = reached.clamp(time, time + step);
                self.run.ended = true;
                self.outputs = Outputs::Stale;
                Err(self.step_discarded(reason))
            }
            Err(message) => {
                Err(self
                    .step_discarded(format!("step from {time:?} by {step:?} failed: {message}")))
            }
        }
    }

    /// A step that did not complete: fmi2Discard, the instance in StepFailed (FMI 2.0 section
    /// 4.2.2), from which the master restores a state, resets or terminates.
    fn step_discarded(&mut self, message: String) -> Failure {
        self.run.last_step_status = fmi2Status::Discard;
        self.enter(State::StepFailed);
        discard(message)
    }

    /// `fmi2GetDirectionalDerivative`: `dv_unknown = J dv_known` with J the Jacobian of the
    /// unknowns (outputs, and in Model Exchange state derivatives) with respect to the knowns
    /// (inputs, and in Model Exchange continuous states), exact, from [`Model::directional_derivative`].
    /// Derivatives with respect to parameters (the initial unknowns of initialization mode) are
    /// not provided: such a known is refused with the reason.
    pub fn directional_derivative(
        &mut self,
        unknowns: &[fmi2ValueReference],
        knowns: &[fmi2ValueReference],
        dv_known: &[f64],
        dv_unknown: &mut [f64],
    ) -> Outcome {
        const FUNCTION: Function = Function::GetDirectionalDerivative;
        self.check(FUNCTION)?;
        if !M::INTERFACE.provides_directional_derivative {
            return Err(error(format!(
                "{FUNCTION}: providesDirectionalDerivative is false"
            )));
        }
        // the continuous states are knowns, their derivatives unknowns, in Model Exchange only
        let slots = |pick: fn(&super::interface::ContinuousState) -> usize| -> Vec<usize> {
            let states = M::INTERFACE.continuous_states.iter();
            states.filter(|_| self.model_exchange).map(pick).collect()
        };
        let (states, derivatives) = (slots(|s| s.state), slots(|s| s.derivative));
        let mut seed = vec![0.0; M::INTERFACE.counts[0]];
        for (&vr, &dv) in knowns.iter().zip(dv_known) {
            let v = self.variable(vr, VarType::Real)?;
            if v.causality != Causality::Input && !states.contains(&v.slot) {
                return Err(error(format!(
                    "{FUNCTION}: {} is not a known (an input{})",
                    v.name,
                    if self.model_exchange {
                        " or a state"
                    } else {
                        ""
                    }
                )));
            }
            if !dv.is_finite() {
                return Err(error(format!(
                    "{FUNCTION}: seed {dv} of {} is not finite",
                    v.name
                )));
            }
            seed[v.slot] += dv;
        }
        for &vr in unknowns {
            let v = self.variable(vr, VarType::Real)?;
            if v.causality != Causality::Output && !derivatives.contains(&v.slot) {
                return Err(error(format!(
                    "{FUNCTION}: {} is not an unknown (an output{})",
                    v.name,
                    if self.model_exchange {
                        " or a state derivative"
                    } else {
                        ""
                    }
                )));
            }
        }
        self.update_outputs()?;
        let model = self
            .run
            .model
            .as_ref()
            .ok_or_else(|| error(format!("{FUNCTION}: the instance has no model")))?;
        let mut out = vec![0.0; M::INTERFACE.counts[0]];
        model
            .directional_derivative(&self.run.values, &mut Forward::new(&seed, &mut out))
            .map_err(|e| error(format!("{FUNCTION}: {e}")))?;
        for (o, &vr) in dv_unknown.iter_mut().zip(unknowns) {
            *o = out[Self::slot(vr)];
        }
        Ok(())
    }

    pub fn do_step_status(&self) -> Outcome<fmi2Status> {
        self.check(Function::GetStatus)?;
        Ok(self.run.last_step_status)
    }

    pub fn last_successful_time(&self) -> Outcome<f64> {
        self.check(Function::GetRealStatus)?;
        Ok(self.run.time)
    }

    /// fmi2Terminated: true once the stop time is reached, or once the unit ended the run
    /// ([`Stepped::Ended`]).
    pub fn terminated(&self) -> Outcome<bool> {
        self.check(Function::GetBooleanStatus)?;
        Ok(self.run.ended
            || self
                .run
                .stop_time
                .is_some_and(|stop| self.run.time >= stop - time_tolerance(stop)))
    }

    pub fn snapshot(&self) -> Outcome<Snapshot<M>> {
        self.check(Function::GetFMUstate)?;
        Ok(self.run.clone())
    }

    pub fn restore(&mut self, snapshot: &Snapshot<M>) -> Outcome {
        self.check(Function::SetFMUstate)?;
        self.check_kind(snapshot)?;
        self.run = snapshot.clone();
        self.outputs = Outputs::Stale;
        self.input_derivatives.clear();
        Ok(())
    }

    /// Refuses a state whose machine state this kind of instance (co-simulation or Model
    /// Exchange) cannot be in: at fmi2SetFMUstate and already at fmi2DeSerializeFMUstate.
    pub fn check_kind(&self, snapshot: &Snapshot<M>) -> Outcome {
        if !snapshot.state.belongs_to(self.model_exchange) {
            return Err(error(format!(
                "FMUstate is in machine state {:?}, which a {} instance cannot be in",
                snapshot.state,
                if self.model_exchange {
                    "Model Exchange"
                } else {
                    "co-simulation"
                }
            )));
        }
        Ok(())
    }
}

#[cfg(test)]
mod packed_checks {
    use super::*;
    use crate::interfaces::*;

    /// The packed table accepts a Real set exactly where the checks one by one do (a settable
    /// Real in the state, a finite value in its range), for every variable of every unit, in
    /// every state, at values inside, at and beyond each end of its range and not finite.
    #[test]
    fn the_packed_table_accepts_what_the_checks_one_by_one_accept() {
        let interfaces = [
            &aerodynamics::INTERFACE,
            &body_dynamics::INTERFACE,
            &flight_controller::INTERFACE,
            &inertial_sensors::INTERFACE,
            &optic_flow::INTERFACE,
            &wind::INTERFACE,
            &wing_actuator::INTERFACE,
        ];
        let states: Vec<State> = states().collect();
        let (mut accepted, mut refused) = (0, 0);
        for v in interfaces.iter().flat_map(|i| i.variables) {
            let access = RealAccess::of(v);
            let ends = [v.min, v.max].into_iter().filter(|x| x.is_finite());
            let values: Vec<f64> = ends
                .flat_map(|x| [x, x - 1.0, x + 1.0, x.next_down(), x.next_up()])
                .chain([
                    0.0,
                    -0.0,
                    1e300,
                    -1e300,
                    f64::NAN,
                    f64::INFINITY,
                    -f64::INFINITY,
                ])
                .collect();
            for &state in &states {
                for &x in &values {
                    let one_by_one =
                        v.ty == VarType::Real && settable(v, state) && check_range(v, x).is_ok();
                    assert_eq!(
                        access.accepts(state, x),
                        one_by_one,
                        "{} in {state:?} = {x}",
                        v.name
                    );
                    if one_by_one {
                        accepted += 1
                    } else {
                        refused += 1
                    }
                }
            }
            // between events only continuous inputs may change
            let continuous_input = v.ty == VarType::Real && settable(v, State::ContinuousTimeMode);
            assert_eq!(access.continuous_input, continuous_input, "{}", v.name);
        }
        assert!(
            accepted > 1000 && refused > 1000,
            "{accepted} accepted, {refused} refused"
        );
    }

    /// The branch-free check finds a value that is not finite wherever `f64::is_finite` does,
    /// at each place of runs of every length up to two vector widths and a tail.
    #[test]
    fn all_finite_agrees_with_is_finite() {
        let finite = [
            0.0,
            -0.0,
            1.0,
            -f64::MAX,
            f64::MAX,
            f64::MIN_POSITIVE,
            5e-324,
            -5e-324,
        ];
        let not_finite = [
            f64::NAN,
            -f64::NAN,
            f64::from_bits(0x7ff0_0000_0000_0001),
            f64::from_bits(0xfff8_dead_beef_0000),
            f64::INFINITY,
            f64::NEG_INFINITY,
        ];
        for n in 0..=9 {
            let values: Vec<f64> = finite.iter().cycle().take(n).copied().collect();
            assert!(all_finite(&values), "{values:?}");
            for k in 0..n {
                for &bad in &not_finite {
                    let mut values = values.clone();
                    values[k] = bad;
                    assert!(!all_finite(&values), "{values:?}");
                }
            }
        }
    }

    #[test]
    fn runs_join_consecutive_slots_in_order() {
        assert_eq!(runs([3, 4, 5, 9, 10, 2]), vec![3..6, 9..11, 2..3]);
        assert_eq!(runs([]), Vec::<std::ops::Range<usize>>::new());
    }
}

#[cfg(test)]
mod feedthrough {
    use super::*;
    use crate::fmi2::interface::Start;

    const fn variable(
        name: &'static str,
        slot: usize,
        causality: Causality,
        variability: Variability,
    ) -> Variable {
        let output = matches!(causality, Causality::Output);
        Variable {
            name,
            value_reference: slot as u32,
            ty: VarType::Real,
            slot,
            causality,
            variability,
            has_start_initial: matches!(causality, Causality::Parameter),
            start: if output {
                Start::None
            } else {
                Start::Real(0.0)
            },
            min: f64::NEG_INFINITY,
            max: f64::INFINITY,
            unit: "1",
            description: "",
        }
    }

    const U: Variable = variable("u", 0, Causality::Input, Variability::Continuous);
    const X: Variable = variable("x", 2, Causality::Output, Variability::Continuous);
    const Y: Variable = variable("y", 3, Causality::Output, Variability::Continuous);

    static FIXED: Interface = Interface {
        model_identifier: "Feed",
        guid: "{feed}",
        variables: &[
            U,
            variable("p", 1, Causality::Parameter, Variability::Fixed),
            X,
            Y,
        ],
        log_categories: &[],
        can_interpolate_inputs: false,
        model_exchange: false,
        provides_directional_derivative: false,
        continuous_states: &[],
        counts: [4, 0, 0, 0],
    };

    /// The same with the parameter tunable: it may be set with the inputs.
    static TUNABLE: Interface = Interface {
        variables: &[
            U,
            variable("p", 1, Causality::Parameter, Variability::Tunable),
            X,
            Y,
        ],
        ..FIXED
    };

    /// x, the time integral of 1, is of the state alone; y = x + u + p depends on the input u
    /// (and the parameter p). Counts its calls of each kind.
    #[derive(Clone)]
    struct Feed<const P_TUNABLE: bool> {
        x: f64,
        all: usize,
        feedthrough: usize,
    }

    impl<const P_TUNABLE: bool> Model for Feed<P_TUNABLE> {
        const INTERFACE: &'static Interface = if P_TUNABLE { &TUNABLE } else { &FIXED };
        const STATE_LAYOUT: u32 = 1;
        fn new(_: &Values, _: f64) -> Result<Self, String> {
            Ok(Feed {
                x: 0.0,
                all: 0,
                feedthrough: 0,
            })
        }
        fn calculate_outputs(&mut self, v: &mut Values) -> Result<(), String> {
            self.all += 1;
            v.real[2] = self.x;
            v.real[3] = self.x + v.real[0] + v.real[1];
            Ok(())
        }
        fn calculate_feedthrough(&mut self, v: &mut Values) -> Option<Result<(), String>> {
            self.feedthrough += 1;
            v.real[3] = self.x + v.real[0] + v.real[1];
            Some(Ok(()))
        }
        fn do_step(&mut self, _: &Values, _: f64, h: f64) -> Result<(), String> {
            self.x += h;
            Ok(())
        }
    }

    fn initialised<const P_TUNABLE: bool>(u: f64, p: f64) -> Instance<Feed<P_TUNABLE>> {
        let logger = Logger::new(None, std::ptr::null_mut(), "feed", &[], false);
        let mut i = Instance::new(logger, false);
        i.setup_experiment(0.0, None).unwrap();
        i.enter_initialization_mode().unwrap();
        i.set_real(&[0, 1], &[u, p]).unwrap();
        // in initialization the model is built anew for each computation, of all outputs
        assert_eq!(read(&mut i), ([0.0, u + p], [1, 0]));
        i.exit_initialization_mode().unwrap();
        i
    }

    /// (x, y) read back, and the calls (all outputs, feedthrough only) since the model was built.
    fn read<const P_TUNABLE: bool>(i: &mut Instance<Feed<P_TUNABLE>>) -> ([f64; 2], [usize; 2]) {
        let mut out = [0.0; 2];
        i.get_real(&[2, 3], &mut out).unwrap();
        let m = i.run.model.as_ref().unwrap();
        (out, [m.all, m.feedthrough])
    }

    /// Inputs set alone after the outputs were computed ask the model for the feedthrough only;
    /// a step, a restored state or initialization for all of them.
    #[test]
    fn only_the_feedthrough_is_computed_after_inputs_alone_changed() {
        let mut i = initialised::<false>(1.0, 0.5);
        assert_eq!(read(&mut i), ([0.0, 1.5], [1, 0]));
        i.set_real(&[0], &[2.0]).unwrap();
        assert_eq!(read(&mut i), ([0.0, 2.5], [1, 1]));
        assert_eq!(read(&mut i), ([0.0, 2.5], [1, 1]), "current: no call");
        i.set_real(&[0], &[3.0]).unwrap();
        i.set_real(&[0], &[4.0]).unwrap();
        assert_eq!(read(&mut i), ([0.0, 4.5], [1, 2]));
        let before = i.snapshot().unwrap();
        i.do_step(0.0, 0.25).unwrap();
        i.set_real(&[0], &[6.0]).unwrap();
        assert_eq!(read(&mut i), ([0.25, 6.75], [2, 2]), "a step");
        i.restore(&before).unwrap();
        i.set_real(&[0], &[7.0]).unwrap();
        assert_eq!(read(&mut i), ([0.0, 7.5], [2, 2]), "a restored state");
    }

    /// Where a parameter may be set with the inputs, every set asks for all outputs.
    #[test]
    fn a_unit_with_a_tunable_parameter_computes_all_outputs_after_a_set() {
        let mut i = initialised::<true>(1.0, 0.5);
        i.set_real(&[0], &[2.0]).unwrap();
        assert_eq!(read(&mut i), ([0.0, 2.5], [2, 0]));
        i.set_real(&[1], &[1.5]).unwrap();
        assert_eq!(read(&mut i), ([0.0, 3.5], [3, 0]));
    }

    #[test]
    fn what_is_built_from_parameters_is_shared_across_inputs_and_sees_no_input() {
        let values = |u: f64, p: f64| {
            let mut v = FIXED.start_values();
            v.real[0] = u;
            v.real[1] = p;
            v
        };
        let builds = std::cell::Cell::new(0);
        // what the build is given: the parameter as set, the input at its start value
        let build = |v: &Values| {
            builds.set(builds.get() + 1);
            Ok((v.real[0], v.real[1]))
        };
        let p = 0.25;
        assert_eq!(
            from_parameters(&FIXED, &values(1.0, p), build),
            Ok((0.0, p))
        );
        assert_eq!(
            from_parameters(&FIXED, &values(2.0, p), build),
            Ok((0.0, p))
        );
        assert_eq!(
            builds.get(),
            1,
            "another input, the same parameters: copied"
        );
        // another parameter, by one bit (and -0 against 0): built again
        let next = f64::from_bits(p.to_bits() + 1);
        assert_eq!(
            from_parameters(&FIXED, &values(1.0, next), build),
            Ok((0.0, next))
        );
        from_parameters(&FIXED, &values(1.0, 0.0), build).unwrap();
        let negative_zero = from_parameters(&FIXED, &values(1.0, -0.0), build).unwrap();
        assert!(negative_zero.1.is_sign_negative());
        assert_eq!(builds.get(), 4);
        // of another interface with the same parameters: its own
        from_parameters(&TUNABLE, &values(1.0, p), build).unwrap();
        assert_eq!(builds.get(), 5);
        // a build that fails is not kept
        let failing = |_: &Values| Err::<(f64, f64), _>("no design".to_string());
        let p = 0.5;
        assert!(from_parameters(&FIXED, &values(1.0, p), failing).is_err());
        assert_eq!(
            from_parameters(&FIXED, &values(1.0, p), build),
            Ok((0.0, p))
        );
        assert_eq!(builds.get(), 6);
    }
}
