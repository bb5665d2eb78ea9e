//! What the units' adapters share beyond the variable access of [`Values`](super::Values):
//! handing groups of computed Reals to a writer, and forward-mode directional derivatives in
//! dual numbers.

use vifs_physics::Dual64;

use super::interface::RealSlot;

/// Gives the components of `x` to `put`, one to each slot of `slots` (a generated group such as
/// `real::FORCE`, or an adapter's array of slots), in order.
#[inline]
pub fn put_all<T, const N: usize>(
    put: &mut impl FnMut(RealSlot, T),
    slots: [RealSlot; N],
    x: impl Into<[T; N]>,
) {
    for (slot, x) in slots.into_iter().zip(x.into()) {
        put(slot, x);
    }
}

/// One `fmi2GetDirectionalDerivative` in forward mode, as [`Model::directional_derivative`]
/// (super::Model::directional_derivative) is given it: each known (an input, in Model Exchange a
/// continuous state) enters the unit's equations as a dual number whose derivative part is its
/// seed (the change asked for; zero for a Real that is not a known), and the derivative part of
/// each computed Real is its directional derivative.
pub struct Forward<'a> {
    seed: &'a [f64],
    out: &'a mut [f64],
}

impl<'a> Forward<'a> {
    /// Over the seed and the derivatives of every Real slot.
    pub(super) fn new(seed: &'a [f64], out: &'a mut [f64]) -> Self {
        Forward { seed, out }
    }

    /// `x`, the value of the Real in `slot`, with its seed.
    #[inline]
    pub fn known(&self, slot: RealSlot, x: f64) -> Dual64 {
        Dual64::new(x, self.seed[slot])
    }

    /// Takes the derivative part of `x`, the Real computed for `slot`, as its directional
    /// derivative.
    #[inline]
    pub fn unknown(&mut self, slot: RealSlot, x: Dual64) {
        self.out[slot] = x.eps;
    }
}
