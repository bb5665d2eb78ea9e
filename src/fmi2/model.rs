use super::adapter::Forward;
use super::input_derivatives::InputDerivatives;
use super::interface::{Interface, Values};
use super::state_cursor::StateCursor;

/// How a step the unit could take ended.
#[derive(Clone, Debug, PartialEq)]
pub enum Stepped {
    /// At the communication point asked for.
    Completed,
    /// Earlier, at `time` within the step, where the unit ends the run (the body touched a
    /// surface), its state now that of `time`. The runtime returns fmi2Discard with `reason`
    /// through the logger; fmi2LastSuccessfulTime then reads `time` and fmi2Terminated true, so
    /// a master stops there (FMI 2.0, section 4.2.3).
    Ended { time: f64, reason: String },
}

/// What a unit provides: its equations. Everything else (state machine, variable access, range
/// checks, logging, state copies) is done once by [`super::Instance`].
///
/// The runtime builds the model from the parameter values ([`Model::new`]) when the master leaves
/// initialization mode (and, in initialization mode, whenever outputs are asked for), so a model
/// may precompute whatever depends on parameters only.
pub trait Model: Clone + Send + Sized + 'static {
    const INTERFACE: &'static Interface;

    /// The version of the layout [`Model::state`] gives the internal state, written into a
    /// serialised FMU state and compared on reading it back, so a state saved by another layout
    /// is refused by name (a change of the interface changes the GUID instead). Raise it with
    /// every change of what `state` hands to the cursor, or in which order.
    const STATE_LAYOUT: u32;

    /// Builds the model from its parameters and initial state; a parameter combination that the
    /// declared ranges cannot express (e.g. `r2 <= r1`) is refused here with a message.
    fn new(values: &Values, start_time: f64) -> Result<Self, String>;

    /// Writes the outputs for the present inputs and internal state (at the current time).
    fn calculate_outputs(&mut self, values: &mut Values) -> Result<(), String>;

    /// Writes the outputs that depend on inputs (direct feedthrough: an input among their
    /// ModelStructure dependencies), and in Model Exchange the state derivatives that do, when
    /// only inputs changed since the last [`Model::calculate_outputs`]: the internal state, the
    /// parameters and the time are what they were then, and the other outputs still hold what
    /// it wrote. A unit whose outputs of the state alone cost something worth saving writes the
    /// others only and returns `Some` (BodyDynamics, whose accelerations depend on the force the
    /// master sets after reading its state); the default, `None`, has the runtime call
    /// [`Model::calculate_outputs`] (one call site, which the compiler may inline).
    fn calculate_feedthrough(&mut self, _values: &mut Values) -> Option<Result<(), String>> {
        None
    }

    /// Advances the internal state from `time` to `time + step` with the inputs held, substepping
    /// as the physics needs. Units without internal state keep the default.
    fn do_step(&mut self, _values: &Values, _time: f64, _step: f64) -> Result<(), String> {
        Ok(())
    }

    /// What the last step did that the host should know of although it succeeded (a drive
    /// flying less than it was commanded), taken once: the runtime logs it with status Warning
    /// and the step still returns OK. A unit says it once per episode, not every step.
    fn take_warning(&mut self) -> Option<String> {
        None
    }

    /// Advances with each continuous input following the polynomial `fmi2SetRealInputDerivatives`
    /// gave for this step (held where none was given), and says whether the step went all the
    /// way or the unit ended the run within it ([`Stepped`]). Only a unit that declares
    /// `canInterpolateInputs="true"` is given derivatives; the default ignores them and always
    /// completes the step.
    fn do_step_interpolated(
        &mut self,
        values: &Values,
        _derivatives: &InputDerivatives,
        time: f64,
        step: f64,
    ) -> Result<Stepped, String> {
        self.do_step(values, time, step)
            .map(|()| Stepped::Completed)
    }

    /// Model Exchange: takes the continuous states `x` from the host's integrator, in the order
    /// of [`Interface::continuous_states`](super::Interface); the runtime has checked their
    /// number and that they are finite. [`Model::calculate_outputs`] then writes, besides the
    /// outputs, every state variable and its derivative. Only a unit whose XML declares
    /// `<ModelExchange>` is asked.
    fn set_continuous_states(&mut self, _x: &[f64]) -> Result<(), String> {
        Err("this unit has no continuous states".into())
    }

    /// `fmi2GetDirectionalDerivative`, forward mode: the model evaluates what it computes in
    /// [`Model::calculate_outputs`] (outputs, and state derivatives) in dual numbers, each known
    /// (inputs, and in Model Exchange the continuous states) from [`Forward::known`], and gives
    /// each result to [`Forward::unknown`]. Exact, not a difference quotient. Only a unit that
    /// declares `providesDirectionalDerivative="true"` is asked.
    fn directional_derivative(&self, _values: &Values, _: &mut Forward) -> Result<(), String> {
        Err("providesDirectionalDerivative is false".into())
    }

    /// Hands every internal field not held in [`Values`] (integrator states, filters, sums) to
    /// `cursor`, one function for both directions: saving (on a copy) and restoring (on a model
    /// freshly built by [`Model::new`] from the saved values). A unit checks what it cannot take
    /// (e.g. a quaternion of norm other than 1) and rebuilds what it derives from the fields
    /// when [`StateCursor::restoring`]. Units without internal state keep the default.
    fn state(&mut self, _cursor: &mut StateCursor) -> Result<(), String> {
        Ok(())
    }
}
