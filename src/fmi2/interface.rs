//! A unit's variables as data: the table `build.rs` generates from its modelDescription, and the
//! storage of their current values.

use nalgebra::{Quaternion, UnitQuaternion, Vector3};

pub use vifs_modeldescription::{Causality, VarType, Variability};

/// The slot types, each with its `Index` impls ([`Slot`] says what they guarantee).
macro_rules! slots {
    ($($(#[$meta:meta])* $slot:ident: $element:ty = $ty:ident),+ $(,)?) => {$(
        $(#[$meta])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
        pub struct $slot(pub(crate) usize);

        impl Slot for $slot {
            const TYPE: VarType = VarType::$ty;
            #[inline]
            fn index(self) -> usize {
                self.0
            }
        }

        impl $slot {
            /// The index into the vector of its type.
            #[inline]
            pub const fn index(self) -> usize {
                self.0
            }
        }

        impl std::ops::Index<$slot> for [$element] {
            type Output = $element;
            #[inline]
            fn index(&self, slot: $slot) -> &$element {
                &self[slot.0]
            }
        }

        impl std::ops::IndexMut<$slot> for [$element] {
            #[inline]
            fn index_mut(&mut self, slot: $slot) -> &mut $element {
                &mut self[slot.0]
            }
        }

        impl std::ops::Index<$slot> for Vec<$element> {
            type Output = $element;
            #[inline]
            fn index(&self, slot: $slot) -> &$element {
                &self[slot.0]
            }
        }

        impl std::ops::IndexMut<$slot> for Vec<$element> {
            #[inline]
            fn index_mut(&mut self, slot: $slot) -> &mut $element {
                &mut self[slot.0]
            }
        }
    )+};
}

slots! {
    /// The slot of a Real variable: an index into [`Values::real`].
    RealSlot: f64 = Real,
    /// The slot of an Integer variable: an index into [`Values::integer`].
    IntegerSlot: i32 = Integer,
    /// The slot of a Boolean variable: an index into [`Values::boolean`].
    BooleanSlot: bool = Boolean,
    /// The slot of a String variable: an index into [`Values::string`].
    StringSlot: String = String,
}

/// What the four slot types share: the type of their variables, and the index. Each slot type
/// indexes only the vector of its own type in [`Values`] (and slices and, through them, arrays
/// of that element type, such as [`Values::reals_mut`]'s), so the generated constant of an
/// Integer cannot index the Reals:
///
/// ```
/// use vifs_units::interfaces::wind::{INTERFACE, integer, real};
/// let v = INTERFACE.start_values();
/// let (_shape, _peak) = (v.integer[integer::GUST_SHAPE], v.real[real::GUST_PEAK]);
/// ```
///
/// ```compile_fail
/// use vifs_units::interfaces::wind::{INTERFACE, integer};
/// let v = INTERFACE.start_values();
/// let _ = v.real[integer::GUST_SHAPE]; // an Integer's slot among the Reals: refused
/// ```
pub trait Slot: Copy {
    const TYPE: VarType;
    fn index(self) -> usize;
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Start {
    None,
    Real(f64),
    Integer(i32),
    Boolean(bool),
    String(&'static str),
}

/// One `ScalarVariable` of the modelDescription.
#[derive(Debug)]
pub struct Variable {
    pub name: &'static str,
    pub value_reference: u32,
    pub ty: VarType,
    /// Index into the vector of its type in [`Values`].
    pub slot: usize,
    pub causality: Causality,
    pub variability: Variability,
    /// `initial` is `exact` or `approx`: the variable may be set before initialization.
    pub has_start_initial: bool,
    pub start: Start,
    /// Declared range (Real and Integer); infinite where the XML gives none.
    pub min: f64,
    pub max: f64,
    pub unit: &'static str,
    pub description: &'static str,
}

/// A continuous state of a Model Exchange unit (`ModelStructure/Derivatives`): the Real slots of
/// the state variable and of its derivative, and the state's nominal value.
#[derive(Debug)]
pub struct ContinuousState {
    pub state: usize,
    pub derivative: usize,
    pub nominal: f64,
}

/// The whole interface of a unit.
#[derive(Debug)]
pub struct Interface {
    pub model_identifier: &'static str,
    pub guid: &'static str,
    /// Indexed by value reference (build.rs checks they are 0..n in order).
    pub variables: &'static [Variable],
    pub log_categories: &'static [&'static str],
    /// `canInterpolateInputs` of `<CoSimulation>`: the unit takes `fmi2SetRealInputDerivatives`.
    pub can_interpolate_inputs: bool,
    /// The XML also declares `<ModelExchange>` (same modelIdentifier, so the same library).
    pub model_exchange: bool,
    /// `providesDirectionalDerivative`: the unit implements `Model::directional_derivative`.
    pub provides_directional_derivative: bool,
    /// Continuous states in the order of `ModelStructure/Derivatives` (Model Exchange).
    pub continuous_states: &'static [ContinuousState],
    /// Number of variables of each type: Real, Integer, Boolean, String.
    pub counts: [usize; 4],
}

impl Interface {
    pub fn variable(&self, vr: u32) -> Option<&'static Variable> {
        self.variables.get(vr as usize)
    }

    /// The value reference of the variable in `slot` (for a host's calls).
    pub fn value_reference<S: Slot>(&self, slot: S) -> u32 {
        self.variables
            .iter()
            .find(|v| v.ty == S::TYPE && v.slot == slot.index())
            .expect("every slot is a variable's")
            .value_reference
    }

    /// The values every variable takes at instantiation and after `fmi2Reset`.
    pub fn start_values(&self) -> Values {
        let [nr, ni, nb, ns] = self.counts;
        let mut values = Values {
            real: vec![0.0; nr],
            integer: vec![0; ni],
            boolean: vec![false; nb],
            string: vec![String::new(); ns],
        };
        for v in self.variables {
            match v.start {
                Start::Real(x) => values.real[v.slot] = x,
                Start::Integer(x) => values.integer[v.slot] = x,
                Start::Boolean(x) => values.boolean[v.slot] = x,
                Start::String(x) => values.string[v.slot] = x.to_owned(),
                Start::None => {}
            }
        }
        values
    }
}

/// Current values of a unit's variables, one vector per base type, indexed by the slot constants
/// of `vifs_units::interfaces::<unit>::{real, integer, boolean, string}`.
#[derive(Clone, Debug, PartialEq)]
pub struct Values {
    pub real: Vec<f64>,
    pub integer: Vec<i32>,
    pub boolean: Vec<bool>,
    pub string: Vec<String>,
}

// The helpers are inline: the units are other crates, which without it call them (a call, and
// three bounds checks on a vector of unknown length, for three loads or stores).
impl Values {
    /// The Reals as an array of the unit's count `N` (`REALS` of the unit's module): indexed by the
    /// generated slot constants, it needs no bounds check per value.
    #[inline]
    pub fn reals_mut<const N: usize>(&mut self) -> Result<&mut [f64; N], String> {
        let n = self.real.len();
        (&mut self.real[..])
            .try_into()
            .map_err(|_| format!("{n} Real values, not the unit's {N}"))
    }

    /// The Reals as a function of their slot, for a constructor's many reads of parameters:
    /// `let r = v.reals(); r(real::MASS)`.
    #[inline]
    pub fn reals(&self) -> impl Fn(RealSlot) -> f64 + Copy + '_ {
        |slot| self.real[slot]
    }

    /// The Real in `slot` where the Boolean in `enabled` is true (a surface's position where it
    /// is there), else None.
    #[inline]
    pub fn real_if(&self, enabled: BooleanSlot, slot: RealSlot) -> Option<f64> {
        self.boolean[enabled].then(|| self.real[slot])
    }

    /// The Real vector at the slots of a generated group (`real::FORCE`).
    #[inline]
    pub fn vec3(&self, slots: [RealSlot; 3]) -> Vector3<f64> {
        Vector3::from(slots.map(|s| self.real[s]))
    }

    #[inline]
    pub fn set_vec3(&mut self, slots: [RealSlot; 3], x: &Vector3<f64>) {
        for (slot, value) in slots.into_iter().zip(x.iter()) {
            self.real[slot] = *value;
        }
    }

    /// The quaternion at the slots of a generated `[w, x, y, z]` group, as it is (not normalised).
    #[inline]
    pub fn quaternion(&self, [w, x, y, z]: [RealSlot; 4]) -> Quaternion<f64> {
        Quaternion::new(self.real[w], self.real[x], self.real[y], self.real[z])
    }

    /// The attitude at the slots of a `[w, x, y, z]` input group, normalised. A quaternion of
    /// zero norm is no attitude: it is what a host sends before it has read the body (fmpy's SSP
    /// runner sets every input to 0 for its first step), and it is read as the inputs' start
    /// value, the identity (1, 0, 0, 0).
    #[inline]
    pub fn attitude(&self, slots: [RealSlot; 4]) -> UnitQuaternion<f64> {
        let q = self.quaternion(slots);
        if q.norm() > 0.0 {
            UnitQuaternion::from_quaternion(q)
        } else {
            UnitQuaternion::identity()
        }
    }
}
