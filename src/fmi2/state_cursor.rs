//! A unit's internal state described once: [`Model::state`] hands every field that evolves to a
//! [`StateCursor`], which either saves it (appends its value) or restores it (overwrites it with
//! the next saved value). The same function serves both directions, so the layout cannot differ
//! between them. Restored values are checked like input: finite, flags 0 or 1, counts within
//! their bounds, nothing left over. The cursor is the physics crate's [`StateVisitor`], so a
//! physics type describes its own state once for both directions too.

use super::model::Model;
use nalgebra::{Quaternion, UnitQuaternion, Vector3};
pub use vifs_physics::StateVisitor;

/// Saves or restores the fields handed to it, in the order they come.
pub struct StateCursor<'a> {
    direction: Direction<'a>,
}

enum Direction<'a> {
    Save(Vec<f64>),
    Restore {
        from: &'a [f64],
        at: usize,
    },
    /// Notes whether every field is finite, branch-free: the pass after every step.
    Check {
        finite: bool,
    },
    /// Counts the fields and stops at the first that is not finite: the pass again for the
    /// message, once [`Direction::Check`] found one.
    Locate {
        at: usize,
    },
}

// The check after every step walks every field of every unit: its finite case is inlined into
// each unit's library (another crate), the rest is out of line.
impl StateVisitor for StateCursor<'_> {
    #[inline]
    fn field(&mut self, x: &mut f64) -> Result<(), String> {
        if let Direction::Check { finite } = &mut self.direction {
            *finite &= x.is_finite();
            return Ok(());
        }
        self.visit(x)
    }

    #[inline]
    fn fields(&mut self, xs: &mut [f64]) -> Result<(), String> {
        if let Direction::Check { finite } = &mut self.direction {
            // no early exit: the test of the whole run vectorises
            *finite &= xs.iter().fold(true, |all, x| all & x.is_finite());
            return Ok(());
        }
        self.visit_all(xs)
    }

    #[inline]
    fn restoring(&self) -> bool {
        matches!(self.direction, Direction::Restore { .. })
    }

    /// A flag is finite whatever it is: the check passes it by.
    #[inline]
    fn flag(&mut self, b: &mut bool) -> Result<(), String> {
        if self.passed_by(1) {
            return Ok(());
        }
        self.convert_flag(b)
    }

    /// A count is finite whatever it is: the check passes it by.
    #[inline]
    fn count(&mut self, n: &mut usize, max: usize) -> Result<(), String> {
        if self.passed_by(1) {
            return Ok(());
        }
        self.convert_count(n, max)
    }
}

impl StateCursor<'_> {
    /// In the check after a step, passes by `n` saved values that are finite whatever the model
    /// holds (a flag, a count, an integer): only the Reals are looked at. Their places are
    /// counted in the pass that locates one, so that its message names the value's place in the
    /// saved state.
    #[inline]
    fn passed_by(&mut self, n: usize) -> bool {
        match &mut self.direction {
            Direction::Check { .. } => true,
            Direction::Locate { at } => {
                *at += n;
                true
            }
            Direction::Save(_) | Direction::Restore { .. } => false,
        }
    }

    #[inline(never)]
    fn convert_flag(&mut self, b: &mut bool) -> Result<(), String> {
        vifs_physics::state::flag(self, b)
    }

    #[inline(never)]
    fn convert_count(&mut self, n: &mut usize, max: usize) -> Result<(), String> {
        vifs_physics::state::count(self, n, max)
    }

    #[inline(never)]
    fn visit_all(&mut self, xs: &mut [f64]) -> Result<(), String> {
        match &mut self.direction {
            Direction::Save(saved) => saved.extend_from_slice(xs),
            Direction::Locate { at } => {
                if let Some(i) = xs.iter().position(|x| !x.is_finite()) {
                    return Err(format!(
                        "value {} of the model's state became {}",
                        *at + i,
                        xs[i]
                    ));
                }
                *at += xs.len();
            }
            Direction::Restore { .. } => return xs.iter_mut().try_for_each(|x| self.visit(x)),
            Direction::Check { .. } => unreachable!("a check's fields are taken inline"),
        }
        Ok(())
    }

    #[inline(never)]
    fn visit(&mut self, x: &mut f64) -> Result<(), String> {
        match &mut self.direction {
            Direction::Save(saved) => saved.push(*x),
            Direction::Restore { from, at } => {
                let restored = *from.get(*at).ok_or("model state is truncated")?;
                if !restored.is_finite() {
                    return Err(format!("model state holds {restored} at value {at}"));
                }
                *at += 1;
                *x = restored;
            }
            Direction::Locate { at } if x.is_finite() => *at += 1,
            Direction::Locate { at } => {
                return Err(format!("value {at} of the model's state became {x}"));
            }
            Direction::Check { .. } => unreachable!("a check's fields are taken inline"),
        }
        Ok(())
    }

    #[inline]
    pub fn vec3(&mut self, v: &mut Vector3<f64>) -> Result<(), String> {
        self.fields(v.as_mut_slice())
    }

    /// A rotation, refused on restore unless its norm is 1 to within 1e-6 (rounding of the
    /// saved numbers, nothing more); kept bit for bit, not renormalised.
    #[inline]
    pub fn unit_quaternion(&mut self, q: &mut UnitQuaternion<f64>) -> Result<(), String> {
        if let Direction::Check { .. } | Direction::Locate { .. } = self.direction {
            // the norm is checked on restore; a step keeps it
            return self.fields(q.as_mut_unchecked().coords.as_mut_slice());
        }
        let mut coords = q.into_inner().coords;
        self.fields(coords.as_mut_slice())?;
        let restored = Quaternion::from(coords);
        if (restored.norm() - 1.0).abs() > 1e-6 {
            return Err(format!(
                "model state has an attitude quaternion of norm {}, not 1",
                restored.norm()
            ));
        }
        *q = UnitQuaternion::new_unchecked(restored);
        Ok(())
    }

    /// A 64-bit integer (a random generator's state), as two exact 32-bit halves.
    #[inline]
    pub fn u64(&mut self, n: &mut u64) -> Result<(), String> {
        if self.passed_by(2) {
            return Ok(());
        }
        let half = |h: f64| {
            if h.fract() == 0.0 && (0.0..4_294_967_296.0).contains(&h) {
                Ok(h as u64)
            } else {
                Err(format!("model state has {h} for a 32-bit half"))
            }
        };
        let (mut high, mut low) = ((*n >> 32) as f64, (*n & 0xffff_ffff) as f64);
        self.field(&mut high)?;
        self.field(&mut low)?;
        *n = half(high)? << 32 | half(low)?;
        Ok(())
    }

    /// A part that may be absent: a flag, then the part's fields through `each`; restored onto
    /// `make()` where the model holds none.
    #[inline]
    pub fn option<T>(
        &mut self,
        x: &mut Option<T>,
        make: impl FnOnce() -> T,
        each: impl FnOnce(&mut Self, &mut T) -> Result<(), String>,
    ) -> Result<(), String> {
        let mut present = x.is_some();
        self.flag(&mut present)?;
        if !present {
            *x = None;
            return Ok(());
        }
        each(self, x.get_or_insert_with(make))
    }
}

/// The model's internal state, from a copy of it (saving goes through the same `&mut` fields).
pub fn save<M: Model>(model: &M) -> Result<Vec<f64>, String> {
    let mut cursor = StateCursor {
        direction: Direction::Save(Vec::new()),
    };
    model.clone().state(&mut cursor)?;
    match cursor.direction {
        Direction::Save(saved) => Ok(saved),
        _ => unreachable!("the cursor saves"),
    }
}

/// Restores what [`save`] gave onto `model`, every value used.
pub fn restore<M: Model>(model: &mut M, saved: &[f64]) -> Result<(), String> {
    let mut cursor = StateCursor {
        direction: Direction::Restore { from: saved, at: 0 },
    };
    model.state(&mut cursor)?;
    match cursor.direction {
        Direction::Restore { at, .. } if at < saved.len() => Err(format!(
            "model state has {} values, this unit's has {at}",
            saved.len()
        )),
        _ => Ok(()),
    }
}

/// Whether every field of the model's internal state is finite: a step that leaves a NaN or an
/// infinity there (an in-range but subnormal parameter divided by, an overflow) is discarded
/// with the reason, not reported OK to fail at the next get. One pass without branches per
/// field; where it finds one, a second names it.
pub fn check_finite<M: Model>(model: &mut M) -> Result<(), String> {
    let mut cursor = StateCursor {
        direction: Direction::Check { finite: true },
    };
    model.state(&mut cursor)?;
    if let Direction::Check { finite: true } = cursor.direction {
        return Ok(());
    }
    let mut cursor = StateCursor {
        direction: Direction::Locate { at: 0 },
    };
    model.state(&mut cursor)?;
    Err("a value of the model's state is not finite".into())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fmi2::{Interface, Values};

    /// A state of every kind the cursor knows.
    #[derive(Clone, Debug, PartialEq)]
    struct Parts {
        x: f64,
        v: Vector3<f64>,
        flag: bool,
        seed: u64,
        q: UnitQuaternion<f64>,
        list: Vec<f64>,
        part: Option<Vector3<f64>>,
    }

    static NONE: Interface = Interface {
        model_identifier: "Parts",
        guid: "{0}",
        variables: &[],
        log_categories: &[],
        can_interpolate_inputs: false,
        model_exchange: false,
        provides_directional_derivative: false,
        continuous_states: &[],
        counts: [0; 4],
    };

    impl Model for Parts {
        const INTERFACE: &'static Interface = &NONE;
        const STATE_LAYOUT: u32 = 1;
        fn new(_: &Values, _: f64) -> Result<Self, String> {
            Ok(Parts {
                x: 0.0,
                v: Vector3::zeros(),
                flag: false,
                seed: 0,
                q: UnitQuaternion::identity(),
                list: vec![],
                part: None,
            })
        }
        fn calculate_outputs(&mut self, _: &mut Values) -> Result<(), String> {
            Ok(())
        }
        fn state(&mut self, c: &mut StateCursor) -> Result<(), String> {
            c.field(&mut self.x)?;
            c.vec3(&mut self.v)?;
            c.flag(&mut self.flag)?;
            c.u64(&mut self.seed)?;
            c.unit_quaternion(&mut self.q)?;
            let mut n = self.list.len();
            c.count(&mut n, 2)?;
            self.list.resize(n, 0.0);
            c.fields(&mut self.list)?;
            c.option(&mut self.part, Vector3::zeros, |c, p| c.vec3(p))
        }
    }

    fn fresh() -> Parts {
        Parts::new(&NONE.start_values(), 0.0).unwrap()
    }

    #[test]
    fn every_kind_of_field_round_trips() {
        let parts = Parts {
            x: 0.5,
            v: Vector3::new(1.5, -2.5, 3.5),
            flag: true,
            seed: 0x0123_4567_89ab_cdef,
            q: UnitQuaternion::from_euler_angles(0.1, 0.2, 0.3),
            list: vec![4.5, 5.5],
            part: Some(Vector3::new(6.5, 7.5, 8.5)),
        };
        let saved = save(&parts).unwrap();
        let mut restored = fresh();
        restore(&mut restored, &saved).unwrap();
        assert_eq!(restored, parts);
        // x, v, flag, seed halves, q: 11 values; then the list's length and items
        let mut shorter = saved[..13].to_vec();
        shorter[11] = 1.0; // the list, now of one value
        shorter.push(0.0); // and no part
        restore(&mut restored, &shorter).unwrap();
        assert_eq!((restored.list.len(), restored.part), (1, None));
    }

    #[test]
    fn the_check_names_the_place_of_a_value_not_finite_as_saved() {
        let finite = Parts {
            list: vec![4.5, 5.5],
            part: Some(Vector3::new(6.5, 7.5, 8.5)),
            ..fresh()
        };
        assert_eq!(check_finite(&mut finite.clone()), Ok(()));
        // x, v, flag, seed halves, q, the list's length: 12 values before the list; then the
        // part's flag, and the part
        for (at, mut parts) in [
            (
                0,
                Parts {
                    x: f64::NAN,
                    ..finite.clone()
                },
            ),
            (
                13,
                Parts {
                    list: vec![4.5, f64::INFINITY],
                    ..finite.clone()
                },
            ),
            (
                16,
                Parts {
                    part: Some(Vector3::new(6.5, f64::NAN, 8.5)),
                    ..finite.clone()
                },
            ),
        ] {
            let saved = save(&parts).unwrap();
            assert!(!saved[at].is_finite());
            let message = check_finite(&mut parts).unwrap_err();
            assert!(message.starts_with(&format!("value {at} of")), "{message}");
        }
    }

    #[test]
    fn what_a_state_cannot_hold_is_refused() {
        let saved = save(&fresh()).unwrap();
        let with = |at: usize, x: f64| {
            let mut s = saved.clone();
            s[at] = x;
            restore(&mut fresh(), &s).err().unwrap_or_default()
        };
        assert!(with(0, f64::NAN).contains("holds NaN at value 0"));
        assert!(with(4, 0.5).contains("flag 0.5"));
        assert!(with(5, 2f64.powi(32)).contains("32-bit half"));
        assert!(with(10, 0.5).contains("norm"));
        assert!(with(11, 3.0).contains("count 3"));
        assert!(with(12, 2.0).contains("flag 2"));
        assert!(
            restore(&mut fresh(), &saved[..5])
                .unwrap_err()
                .contains("truncated")
        );
        let longer = [&saved[..], &[0.0]].concat();
        assert!(
            restore(&mut fresh(), &longer)
                .unwrap_err()
                .contains("has 14 values")
        );
    }
}
