//! The physics of VIFS as a plain library: no FMI in sight, tested on its own. Each FMU in
//! `fmus/` binds one of these models to its variables.
//!
//! Frames and angles follow `docs/conventions.md`: world z up; body x to the head, y to the left
//! wing, z dorsal; the stroke plane of each wing tilted about +y_B. Names carry their frame
//! (`velocity_body`, `force_body`).

pub mod aero;
mod angles;
pub mod body;
pub mod control;
pub mod defaults;
pub mod environment;
pub mod flight;
pub mod ground_flow;
pub mod linearize;
pub mod lqr;
pub mod mfi;
pub mod ode;
pub mod parameters;
pub mod pilot;
pub mod policy;
pub mod power;
pub mod sensors;
pub mod state;
pub mod thorax;
pub mod vision;
pub mod wind;
pub mod wing;
pub mod wingbeat;

pub use nalgebra;
pub use nalgebra::Vector3;
/// Dual numbers for forward-mode differentiation of the generic physics (`Dual64::new(x, dx)`).
pub use num_dual::{Dual64, DualNum};
pub use state::StateVisitor;
