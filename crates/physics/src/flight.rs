//! Open-loop free flight as one system: wing kinematics, blade-element aerodynamics and the rigid
//! body integrated together as one ODE, the aerodynamic wrench evaluated at every stage of the
//! integrator from the wing kinematics and body velocities of that instant. The units exchange
//! the wrench only at communication points, so this is the reference their coupling error is
//! measured against (validation/coupling_error.py, tests/coupling.rs).

use nalgebra::Vector3;

use crate::aero::BladeElementModel;
use crate::body::{BodyState, RigidBody, Wrench};
use crate::ode::Tolerance;
use crate::wing::{Side, WingKinematics};
use crate::wingbeat::{WingbeatCommand, WingbeatGenerator};

/// The sum of both wings' forces and torques about the centre of mass, body frame.
pub fn aerodynamic_wrench(
    wings: &BladeElementModel,
    kinematics: &[WingKinematics; 2],
    air_velocity_body: &Vector3<f64>,
    angular_velocity_body: &Vector3<f64>,
) -> Wrench {
    let mut wrench = Wrench::default();
    for (side, k) in [Side::Left, Side::Right].into_iter().zip(kinematics) {
        let f = wings.wing_force(side, k, air_velocity_body, angular_velocity_body);
        wrench.force_body += f.force_body;
        wrench.torque_body += f.torque_body;
    }
    wrench
}

/// An insect flying a constant wingbeat command in a steady wind.
#[derive(Clone, Debug)]
pub struct OpenLoopFlight {
    pub wings: BladeElementModel,
    pub body: RigidBody,
    pub command: WingbeatCommand,
    /// Fraction of a cycle a wing rotation takes (WingActuator's `rotation_duration`).
    pub rotation_duration: f64,
    pub wind_world: Vector3<f64>,
}

/// Length of the pieces the integration is cut into: the wingbeat generator is advanced to the
/// start of each, so that every stage inside evaluates the kinematics from a nearby state.
const PIECE: f64 = 1e-4;

impl OpenLoopFlight {
    /// The state after `steps` communication steps of `step` from `state` at time 0, co-simulated
    /// in-process as the free_flight system is: the wrench evaluated at each communication point
    /// and held over the step, the body advanced over it by `advance`.
    pub fn held_wrench(
        &self,
        mut state: BodyState,
        steps: usize,
        step: f64,
        mut advance: impl FnMut(&RigidBody, &BodyState, &Wrench) -> BodyState,
    ) -> Result<BodyState, String> {
        let mut generator = WingbeatGenerator::new(0.0, self.command, self.rotation_duration)?;
        for k in 0..steps {
            let t = k as f64 * step;
            let air = state.air_velocity_body(&self.wind_world);
            let wrench = aerodynamic_wrench(
                &self.wings,
                &generator.kinematics(t),
                &air,
                &state.angular_velocity_body,
            );
            generator.advance(t + step, &self.command)?;
            state = advance(&self.body, &state, &wrench);
        }
        Ok(state)
    }

    /// The state after `duration` seconds from `state` at time 0 (the generator starts there too).
    pub fn monolithic(
        &self,
        state: BodyState,
        duration: f64,
        tolerance: Tolerance,
    ) -> Result<BodyState, String> {
        let generator = WingbeatGenerator::new(0.0, self.command, self.rotation_duration)?;
        Ok(self.fly(generator, state, duration, tolerance)?.0)
    }

    /// The state after `duration` seconds from `state` at the generator's time, and the
    /// generator there: a flight that goes on from a wingbeat already under way.
    pub fn fly(
        &self,
        mut generator: WingbeatGenerator,
        state: BodyState,
        duration: f64,
        tolerance: Tolerance,
    ) -> Result<(BodyState, WingbeatGenerator), String> {
        let t0 = generator.time();
        let (mut state, mut h, mut t) = (state, PIECE.min(duration), 0.0);
        let pieces = (duration / PIECE).ceil() as usize;
        for k in 1..=pieces {
            let end = (k as f64 * PIECE).min(duration);
            let at_start = generator.clone();
            let start = t0 + t;
            let inputs = |tau: f64, s: &BodyState| {
                let mut g = at_start.clone();
                g.advance(start + tau, &self.command)
                    .expect("the command was checked when the generator was built");
                let kinematics = g.kinematics(start + tau);
                let air = s.air_velocity_body(&self.wind_world);
                let wrench =
                    aerodynamic_wrench(&self.wings, &kinematics, &air, &s.angular_velocity_body);
                (wrench, self.wind_world)
            };
            (state, h) =
                self.body
                    .advance_with(&state, inputs, end - t, h.min(end - t), tolerance)?;
            t = end;
            generator.advance(t0 + t, &self.command)?;
        }
        Ok((state, generator))
    }
}
