//! What a link from one unit's outputs to another's inputs has read, has sent, may skip and must
//! send again, as a type rather than flags: the master sets an input only when the destination
//! does not hold its bits already, and that rests on what the master knows the destination
//! holds. A reset or a restored FMU state makes that unknown ([`Transfer::forget`]), and every
//! input of the link then goes again at the destination's next point.

/// The values read from the source, as far as the destination is concerned.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Buffer {
    /// Nothing read yet.
    Empty,
    /// Read and not yet set: the destination's next point sets them (unless it holds them).
    Fresh,
    /// Set, or found held, at the destination's last point.
    Delivered,
}

/// What the destination holds of the link's inputs, as far as the master knows.
#[derive(Clone, Debug, PartialEq)]
enum Held {
    /// Not known: before the first set, and after the destination was reset or its FMU state
    /// restored (it holds what that state held).
    Unknown,
    /// The values last set, bit for bit: a point that brings the same bits sets nothing (an FMU
    /// keeps an input until it is set, FMI 2.0 section 2.1.4; the commands change once a
    /// wingbeat, the wind not at all), and the input's derivative stays zero.
    Sent(Vec<f64>),
}

/// The first derivatives an interpolating destination gets (`canInterpolateInputs`), from the
/// values at its last point.
#[derive(Clone, Debug, PartialEq)]
enum Ramp {
    /// The destination holds its inputs over each step: no derivatives.
    None,
    /// No values of a last point yet: the next sets none, and the ramp starts there.
    Start,
    /// The values at the destination's last point.
    From(Vec<f64>),
}

/// One link's values on their way, and what the destination holds of them.
#[derive(Clone, Debug)]
pub(crate) struct Transfer {
    values: Vec<f64>,
    buffer: Buffer,
    held: Held,
    ramp: Ramp,
    derivatives: Vec<f64>,
    /// The derivatives were set at the destination's last point (for its step from there).
    ramped: bool,
}

impl Transfer {
    /// A link of `n` inputs; `interpolated` when the destination gets their derivatives.
    pub(crate) fn new(n: usize, interpolated: bool) -> Transfer {
        Transfer {
            values: vec![0.0; n],
            buffer: Buffer::Empty,
            held: Held::Unknown,
            ramp: if interpolated {
                Ramp::Start
            } else {
                Ramp::None
            },
            derivatives: vec![0.0; n],
            ramped: false,
        }
    }

    /// Reads the source's outputs through `read` into the link; they are then fresh.
    pub(crate) fn read<E>(
        &mut self,
        read: impl FnOnce(&mut [f64]) -> Result<(), E>,
    ) -> Result<(), E> {
        read(&mut self.values)?;
        self.buffer = Buffer::Fresh;
        Ok(())
    }

    /// At a point of the destination: whether to set the values ([`Transfer::values`], then
    /// [`Transfer::set`]): they are fresh and the destination does not hold their bits. Values it
    /// holds count as delivered (and start the ramp, as after a step their derivatives would be
    /// zero).
    pub(crate) fn due(&mut self) -> bool {
        self.ramped = false;
        if self.buffer != Buffer::Fresh {
            return false;
        }
        if let Held::Sent(sent) = &self.held
            && sent
                .iter()
                .zip(&self.values)
                .all(|(a, b)| a.to_bits() == b.to_bits())
        {
            self.buffer = Buffer::Delivered;
            if self.ramp == Ramp::Start {
                self.ramp = Ramp::From(self.values.clone());
            }
            return false;
        }
        true
    }

    /// The values read last.
    pub(crate) fn values(&self) -> &[f64] {
        &self.values
    }

    /// The values were set: the destination holds them.
    pub(crate) fn set(&mut self) {
        self.buffer = Buffer::Delivered;
        match &mut self.held {
            Held::Sent(sent) => sent.copy_from_slice(&self.values),
            Held::Unknown => self.held = Held::Sent(self.values.clone()),
        }
    }

    /// After [`Transfer::set`], for an interpolating destination that steps `h` next: the
    /// derivatives to set, the difference from the values at its last point over `h`; None where
    /// there are none to set (a destination that holds its inputs, or the ramp's first point).
    pub(crate) fn derivatives(&mut self, h: f64) -> Option<&[f64]> {
        match &mut self.ramp {
            Ramp::None => None,
            Ramp::Start => {
                self.ramp = Ramp::From(self.values.clone());
                None
            }
            Ramp::From(previous) => {
                for ((d, u), p) in self
                    .derivatives
                    .iter_mut()
                    .zip(&self.values)
                    .zip(&*previous)
                {
                    *d = (u - p) / h;
                }
                previous.copy_from_slice(&self.values);
                self.ramped = true;
                Some(&self.derivatives)
            }
        }
    }

    /// The derivatives set at the destination's last point, if they were (what a destination
    /// whose FMU state was restored there needs again: an FMU state holds no derivatives).
    pub(crate) fn ramped(&self) -> Option<&[f64]> {
        self.ramped.then_some(&self.derivatives[..])
    }

    /// The destination was reset or its FMU state restored, or is in initialization mode
    /// (where every value flows): what it holds is unknown, so the values read last go again at
    /// its next point, and its ramp starts anew.
    pub(crate) fn forget(&mut self) {
        self.held = Held::Unknown;
        if self.buffer == Buffer::Delivered {
            self.buffer = Buffer::Fresh;
        }
        if self.ramp != Ramp::None {
            self.ramp = Ramp::Start;
        }
        self.ramped = false;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn read(t: &mut Transfer, values: [f64; 2]) {
        t.read(|buffer| {
            buffer.copy_from_slice(&values);
            Ok::<(), ()>(())
        })
        .unwrap();
    }

    /// Sets the link's values if due; what was set.
    fn point(t: &mut Transfer) -> Option<Vec<f64>> {
        t.due().then(|| {
            let values = t.values().to_vec();
            t.set();
            values
        })
    }

    #[test]
    fn a_link_skips_what_the_destination_holds_and_ramps_from_its_last_point() {
        let mut t = Transfer::new(2, true);
        assert_eq!(point(&mut t), None, "nothing read: nothing to set");
        read(&mut t, [1.0, 2.0]);
        assert_eq!(point(&mut t), Some(vec![1.0, 2.0]));
        assert_eq!(t.derivatives(0.5), None, "the ramp starts here");
        assert_eq!(point(&mut t), None, "not read again: nothing to set");
        read(&mut t, [1.0, 2.0]);
        assert_eq!(point(&mut t), None, "the destination holds these bits");
        read(&mut t, [3.0, 2.0]);
        assert_eq!(point(&mut t), Some(vec![3.0, 2.0]));
        assert_eq!(t.derivatives(0.5), Some(&[4.0, 0.0][..]));
    }

    #[test]
    fn restoring_or_resetting_the_destination_resends_every_input() {
        let mut t = Transfer::new(2, true);
        read(&mut t, [1.0, 2.0]);
        assert_eq!(point(&mut t), Some(vec![1.0, 2.0]));
        t.derivatives(0.5);
        // reset or restored: the values read last go again without a new read...
        t.forget();
        assert_eq!(point(&mut t), Some(vec![1.0, 2.0]));
        assert_eq!(t.derivatives(0.5), None, "a restored state ramps anew");
        // ...and the same bits read again are set again
        t.forget();
        read(&mut t, [1.0, 2.0]);
        assert_eq!(point(&mut t), Some(vec![1.0, 2.0]));
        // a link that never read has nothing to resend
        let mut empty = Transfer::new(2, false);
        empty.forget();
        assert_eq!(point(&mut empty), None);
        assert_eq!(
            empty.derivatives(0.5),
            None,
            "a holding destination gets none"
        );
    }
}
