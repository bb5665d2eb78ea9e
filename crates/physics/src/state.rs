//! A physics type's evolving state described once: its `state` function hands every field to a
//! [`StateVisitor`], which either saves it or overwrites it with a saved value. One function
//! serves both directions, so what is saved and what is restored cannot differ. The FMI runtime's
//! state cursor is one visitor; this crate knows nothing of FMI.

/// Saves or restores the fields handed to it, in the order they come.
pub trait StateVisitor {
    /// Saves `x`, or overwrites it with the next saved value (refused unless finite).
    fn field(&mut self, x: &mut f64) -> Result<(), String>;

    /// True when restoring: the visited type checks and rebuilds what follows from its fields.
    fn restoring(&self) -> bool;

    #[inline]
    fn fields(&mut self, xs: &mut [f64]) -> Result<(), String> {
        xs.iter_mut().try_for_each(|x| self.field(x))
    }

    /// A flag, saved as 0 or 1.
    #[inline]
    fn flag(&mut self, b: &mut bool) -> Result<(), String> {
        flag(self, b)
    }

    /// A count of at most `max` (the length of a list that follows), saved as a whole number.
    #[inline]
    fn count(&mut self, n: &mut usize, max: usize) -> Result<(), String> {
        count(self, n, max)
    }
}

/// [`StateVisitor::flag`] through `v`'s fields, for a visitor that replaces the default.
pub fn flag(v: &mut (impl StateVisitor + ?Sized), b: &mut bool) -> Result<(), String> {
    let mut x = if *b { 1.0 } else { 0.0 };
    v.field(&mut x)?;
    *b = match x {
        0.0 => false,
        1.0 => true,
        x => return Err(format!("model state has a flag {x}, not 0 or 1")),
    };
    Ok(())
}

/// [`StateVisitor::count`] through `v`'s fields, for a visitor that replaces the default.
pub fn count(
    v: &mut (impl StateVisitor + ?Sized),
    n: &mut usize,
    max: usize,
) -> Result<(), String> {
    let mut x = *n as f64;
    v.field(&mut x)?;
    if x.fract() != 0.0 || !(0.0..=max as f64).contains(&x) {
        return Err(format!(
            "model state has a count {x}, at most {max} expected"
        ));
    }
    *n = x as usize;
    Ok(())
}
