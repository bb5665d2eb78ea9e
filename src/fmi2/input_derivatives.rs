//! Time derivatives of continuous inputs over a communication step (`fmi2SetRealInputDerivatives`,
//! FMI 2.0.4 section 4.2.1), for units that declare `canInterpolateInputs="true"`.
//!
//! What FMI 2.0 says: the function sets the n-th time derivative of Real inputs (order 1 is the
//! first derivative, order 0 is not allowed); its restrictions are those of `fmi2SetReal`; inputs
//! and their derivatives are set with respect to the beginning of a communication step, and a
//! unit that can interpolate uses them to follow the inputs inside the step. It does not say how
//! long a derivative stays in force. Since it is defined at the start of one step, here it is that
//! step's: `fmi2DoStep` uses it and clears it, and `fmi2SetReal` of the input clears it too (a new
//! value with no derivative is held), so a master sets the value first, then its derivatives.
//! Masters that never call it (fmpy, libcosim, OMSimulator) get the inputs held over each step.

use super::interface::{RealSlot, Values};

/// Highest order taken: the input over a step is `u + u' tau + u'' tau^2 / 2`.
pub const MAX_ORDER: usize = 2;

/// The derivatives set for the present communication step, per Real slot.
#[derive(Clone, Debug, PartialEq)]
pub struct InputDerivatives {
    by_slot: Vec<[f64; MAX_ORDER]>,
    /// The slots that may be given a derivative (the continuous inputs') lie in this range.
    inputs: std::ops::Range<usize>,
    /// Whether a derivative was set since the last clear: a unit that is given none clears
    /// nothing after its steps, one that is, its input slots in one fill (cheaper than keeping
    /// a list of the few slots set, which costs a test and a push per value set).
    any_set: bool,
}

impl InputDerivatives {
    /// For `real_slots` Real slots, of which those in `inputs` may be given derivatives.
    pub fn new(real_slots: usize, inputs: std::ops::Range<usize>) -> Self {
        InputDerivatives {
            by_slot: vec![[0.0; MAX_ORDER]; real_slots],
            inputs,
            any_set: false,
        }
    }

    /// No derivative is set: every input is held over the step.
    #[inline]
    pub fn all_zero(&self) -> bool {
        !self.any_set
    }

    #[inline]
    pub fn clear(&mut self) {
        if self.any_set {
            self.by_slot[self.inputs.clone()].fill([0.0; MAX_ORDER]);
            self.any_set = false;
        }
    }

    #[inline]
    pub fn clear_slot(&mut self, slot: usize) {
        self.by_slot[slot] = [0.0; MAX_ORDER];
    }

    /// Sets derivative `order` (1..=MAX_ORDER, checked by the caller) of the input in `slot`.
    #[inline]
    pub fn set(&mut self, slot: usize, order: usize, value: f64) {
        debug_assert!(
            self.inputs.contains(&slot),
            "slot {slot} takes no derivative"
        );
        self.by_slot[slot][order - 1] = value;
        self.any_set = true;
    }

    /// The input in `slot` and its derivatives at the communication point, `[u, u', u'']`: the
    /// coefficients of its polynomial over the step, for a unit that reads them once a step and
    /// evaluates them at each stage of its integrator.
    #[inline]
    pub fn taylor(&self, values: &Values, slot: RealSlot) -> [f64; MAX_ORDER + 1] {
        let [first, second] = self.by_slot[slot.index()];
        [values.real[slot], first, second]
    }

    /// The input in `slot` at `tau` seconds after the communication point.
    pub fn value_at(&self, values: &Values, slot: RealSlot, tau: f64) -> f64 {
        Self::polynomial_at(self.taylor(values, slot), tau)
    }

    /// An input `tau` seconds after the communication point from its [`Self::taylor`]
    /// coefficients: `u + u' tau + u'' tau^2 / 2`.
    #[inline]
    pub fn polynomial_at([value, first, second]: [f64; MAX_ORDER + 1], tau: f64) -> f64 {
        value + tau * (first + 0.5 * tau * second)
    }
}
