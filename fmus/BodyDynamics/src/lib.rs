#![allow(non_snake_case)] // the crate is named after its modelIdentifier, as the FMU library must be
//! The BodyDynamics unit: binds `vifs_physics::body::RigidBody` to the variables of
//! `modeldescriptions/BodyDynamics.xml`. In co-simulation the state is integrated inside each
//! communication step by the classical Runge-Kutta in equal steps of at most `integration.max_step`
//! (one at the default 0.1 ms communication step; its error against Dormand-Prince 5(4) at rtol
//! 1e-9 is in `RigidBody::advance_fixed_with`), the inputs following the polynomials of their
//! derivatives where the master gives them (`canInterpolateInputs`), held otherwise. As Model
//! Exchange the host integrates the 13 states (position, body velocity, quaternion, body rates)
//! from their derivatives. Directional derivatives are exact: the same equations in dual numbers.

use std::cell::Cell;

use vifs_physics::body::{BodyState, RigidBody, STATE_SIZE, Wrench, euler_zyx, from_euler_zyx};
use vifs_physics::nalgebra::RealField;
use vifs_physics::ode::FixedStep;
use vifs_physics::{Dual64, Vector3};
use vifs_units::fmi2::{InputDerivatives, Interface, Model, StateCursor, StateVisitor, Values};
use vifs_units::interfaces::body_dynamics::{INTERFACE, boolean, integer, real};

#[derive(Clone)]
pub struct BodyDynamics {
    body: RigidBody,
    /// The state vector (`vifs_physics::body::STATE_SIZE`): in co-simulation renormalised after
    /// each step, in Model Exchange exactly what the host's integrator set.
    y: [f64; STATE_SIZE],
    /// The quaternion of `y` is of unit norm (co-simulation), so it is used as it is; a host's
    /// integrator (Model Exchange) lets it drift, and the equations normalise it.
    unit_quaternion: bool,
    tethered: bool,
    integration: FixedStep,
    /// The outputs of the state alone (the state, the world velocity, the Euler angles) are in
    /// the values: the state has not changed since the last `calculate_outputs`, which the host
    /// calls again after setting an input (the force comes back from Aerodynamics after it read
    /// the air velocity).
    state_outputs_current: bool,
}

/// The slots of the inputs: force, torque (body frame), wind (world frame).
const INPUT_SLOTS: [usize; 9] = {
    let ([f0, f1, f2], [t0, t1, t2], [w0, w1, w2]) = (real::FORCE, real::TORQUE, real::WIND);
    [f0, f1, f2, t0, t1, t2, w0, w1, w2]
};

/// The inputs in scalar `T`, each from `input(slot)`.
fn inputs<T: RealField + Copy>(input: impl Fn(usize) -> T) -> (Wrench<T>, Vector3<T>) {
    inputs_of(INPUT_SLOTS.map(input))
}

/// The inputs from their values in the order of [`INPUT_SLOTS`].
fn inputs_of<T: RealField + Copy>(u: [T; 9]) -> (Wrench<T>, Vector3<T>) {
    let wrench = Wrench {
        force_body: Vector3::new(u[0], u[1], u[2]),
        torque_body: Vector3::new(u[3], u[4], u[5]),
    };
    (wrench, Vector3::new(u[6], u[7], u[8]))
}

/// The inputs over a communication step from their values and derivatives at its start (read
/// once a step, evaluated at each stage of the integrator).
struct InputsOverStep([[f64; 3]; 9]);

impl InputsOverStep {
    fn read(v: &Values, d: &InputDerivatives) -> Self {
        InputsOverStep(INPUT_SLOTS.map(|slot| d.taylor(v, slot)))
    }

    /// The inputs `tau` seconds into the step.
    fn at(&self, tau: f64) -> (Wrench, Vector3<f64>) {
        inputs_of(
            self.0
                .map(|taylor| InputDerivatives::polynomial_at(taylor, tau)),
        )
    }
}

/// The three components of `x` to `put`, into `slots`.
fn put3<T: RealField + Copy>(put: &mut impl FnMut(usize, T), slots: [usize; 3], x: Vector3<T>) {
    slots
        .iter()
        .zip(x.iter())
        .for_each(|(&slot, &x)| put(slot, x))
}

/// The slots of the state variables and of their derivatives, in the order of the state vector
/// (the XML's ModelStructure/Derivatives).
fn state_slots() -> impl Iterator<Item = (usize, usize)> {
    INTERFACE
        .continuous_states
        .iter()
        .map(|s| (s.state, s.derivative))
}

impl BodyDynamics {
    fn body_state(&self) -> BodyState {
        if self.unit_quaternion {
            BodyState::from_unit_array(&self.y)
        } else {
            BodyState::from_array(&self.y)
        }
    }

    /// Every Real the unit computes, from the state vector `y` and the inputs, in scalar `T`
    /// (`f64`, or a dual number for the directional derivatives), each given to `put(slot, x)`;
    /// those of the state alone only if `of_state`.
    fn evaluate<T: RealField + Copy>(
        &self,
        y: &[T; STATE_SIZE],
        (wrench, wind): (Wrench<T>, Vector3<T>),
        of_state: bool,
        mut put: impl FnMut(usize, T),
    ) {
        let s = if self.unit_quaternion {
            BodyState::from_unit_array(y)
        } else {
            BodyState::from_array(y)
        };
        let (a, rate) = if self.tethered {
            (self.body.held_accelerations(&s), [T::zero(); STATE_SIZE])
        } else {
            let a = self.body.accelerations(&s, &wrench, &wind);
            (a, RigidBody::rate_of(y, &s, &a))
        };
        for ((_, derivative), &dx) in state_slots().zip(&rate) {
            put(derivative, dx);
        }
        put3(&mut put, real::AIR_VELOCITY, s.air_velocity_body(&wind));
        put3(&mut put, real::SPECIFIC_FORCE, a.specific_force_body);
        put3(
            &mut put,
            real::ANGULAR_ACCELERATION,
            a.angular_acceleration_body,
        );
        if !of_state {
            return;
        }
        put3(&mut put, real::VELOCITY, s.velocity_world());
        let (roll, pitch, yaw) = euler_zyx(&s.attitude);
        put3(
            &mut put,
            [real::ROLL, real::PITCH, real::YAW],
            Vector3::new(roll, pitch, yaw),
        );
        // position, velocity_body, quaternion and angular_velocity are the state itself
        for ((state, _), &x) in state_slots().zip(y) {
            put(state, x);
        }
    }
}

impl Model for BodyDynamics {
    const INTERFACE: &'static Interface = &INTERFACE;
    const STATE_LAYOUT: u32 = 1;

    fn new(v: &Values, _start_time: f64) -> Result<Self, String> {
        let r = |slot: usize| v.real[slot];
        let body = RigidBody::from_parameters(&INTERFACE.named(v))?;
        let attitude = from_euler_zyx(
            r(real::INITIAL_ROLL),
            r(real::INITIAL_PITCH),
            r(real::INITIAL_YAW),
        );
        let state: BodyState = BodyState {
            position_world: v.vec3(real::INITIAL_POSITION),
            velocity_body: attitude.inverse() * v.vec3(real::INITIAL_VELOCITY),
            attitude,
            angular_velocity_body: v.vec3(real::INITIAL_ANGULAR_VELOCITY),
        };
        let integration = FixedStep {
            max_step: r(real::INTEGRATION_MAX_STEP),
            max_steps: v.integer[integer::INTEGRATION_MAX_STEPS] as usize,
        };
        Ok(BodyDynamics {
            body,
            y: state.to_array(),
            unit_quaternion: true,
            tethered: v.boolean[boolean::TETHERED],
            integration,
            state_outputs_current: false,
        })
    }

    fn calculate_outputs(&mut self, v: &mut Values) -> Result<(), String> {
        let input = inputs(|slot| v.real[slot]);
        let of_state = !self.state_outputs_current;
        self.evaluate(&self.y, input, of_state, |slot, x| v.real[slot] = x);
        self.state_outputs_current = true;
        Ok(())
    }

    /// Forward mode through the same equations in dual numbers: each known carries its seed
    /// as the derivative part, each unknown's derivative part is its directional derivative.
    fn directional_derivative(
        &self,
        v: &Values,
        seed: &[f64],
        out: &mut [f64],
    ) -> Result<(), String> {
        let dual = |slot: usize, x: f64| Dual64::new(x, seed[slot]);
        let mut y = [Dual64::from(0.0); STATE_SIZE];
        for ((state, _), (y, &x)) in state_slots().zip(y.iter_mut().zip(&self.y)) {
            *y = dual(state, x);
        }
        let input = inputs(|slot| dual(slot, v.real[slot]));
        self.evaluate(&y, input, true, |slot, x| out[slot] = x.eps);
        Ok(())
    }

    fn set_continuous_states(&mut self, x: &[f64]) -> Result<(), String> {
        self.y = x
            .try_into()
            .map_err(|_| format!("expected {STATE_SIZE} states, got {}", x.len()))?;
        self.unit_quaternion = false;
        self.state_outputs_current = false;
        Ok(())
    }

    fn do_step_interpolated(
        &mut self,
        v: &Values,
        d: &InputDerivatives,
        _time: f64,
        step: f64,
    ) -> Result<(), String> {
        if self.tethered {
            return Ok(());
        }
        let over_step = InputsOverStep::read(v, d);
        // the inputs of the last time asked: the Runge-Kutta's two middle stages share theirs
        let last = Cell::new((0.0, over_step.at(0.0)));
        let state = self.body.advance_fixed_with(
            &self.body_state(),
            |tau, _| {
                if last.get().0 != tau {
                    last.set((tau, over_step.at(tau)));
                }
                last.get().1
            },
            step,
            self.integration,
        )?;
        self.y = state.to_array();
        self.unit_quaternion = true;
        self.state_outputs_current = false;
        Ok(())
    }

    fn state(&mut self, c: &mut StateCursor) -> Result<(), String> {
        c.flag(&mut self.unit_quaternion)?;
        // the quaternion as it is: of unit norm in co-simulation, the host's in Model Exchange
        let mut s = BodyState::from_unit_array(&self.y);
        c.vec3(&mut s.position_world)?;
        c.vec3(&mut s.velocity_body)?;
        if self.unit_quaternion {
            c.unit_quaternion(&mut s.attitude)?;
        } else {
            c.fields(s.attitude.as_mut_unchecked().coords.as_mut_slice())?;
        }
        c.vec3(&mut s.angular_velocity_body)?;
        self.y = s.to_array();
        self.state_outputs_current = false;
        Ok(())
    }
}

vifs_units::export_fmi2!(BodyDynamics);
vifs_units::export_fmi2_model_exchange!(BodyDynamics);
