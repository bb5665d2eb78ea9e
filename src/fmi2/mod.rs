//! FMI 2.0 runtime (co-simulation, and Model Exchange for a unit that declares it): C types, the state machine, logging, variable access, FMU
//! state copies and their serialisation. Everything here is shared by every unit; a unit only
//! implements [`Model`] and calls [`export_fmi2!`](crate::export_fmi2).
//!
//! The layout follows the Reference FMUs (modelica/Reference-FMUs): one state machine with a mask
//! of allowed states per function, one logging path, and per model only its equations.
// Every unsafe block says why it is sound (the host's pointers under FMI 2.0, mostly): clippy
// refuses one that does not.
#![deny(clippy::undocumented_unsafe_blocks)]

mod adapter;
pub mod api;
mod export;
mod input_derivatives;
mod instance;
pub mod interface;
mod logger;
mod model;
pub mod model_exchange;
mod named;
mod serialize;
mod state;
mod state_cursor;
mod tag;
pub mod types;
pub mod uri;

pub use adapter::{Forward, put_all};
pub use input_derivatives::InputDerivatives;
pub use instance::{Instance, from_parameters};
pub use interface::{
    BooleanSlot, Causality, ContinuousState, IntegerSlot, Interface, RealSlot, Slot, Start,
    StringSlot, Values, VarType, Variability, Variable,
};
pub use model::{Model, Stepped};
pub use named::Named;
pub use state::State;
pub use state_cursor::{StateCursor, StateVisitor};

#[cfg(test)]
mod model_exchange_tests;
#[cfg(test)]
mod tests;
