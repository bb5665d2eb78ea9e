#![allow(non_snake_case)] // the crate is named after its modelIdentifier, as the FMU library must be
//! The BodyDynamics unit: binds `vifs_physics::body::RigidBody` to the variables of
//! `modeldescriptions/BodyDynamics.xml`. In co-simulation the state is integrated inside each
//! communication step by Dormand-Prince 5(4), the inputs following the polynomials of their
//! derivatives where the master gives them (`canInterpolateInputs`), held otherwise. As Model
//! Exchange the host integrates the 13 states (position, body velocity, quaternion, body rates)
//! from their derivatives. Directional derivatives are exact: the same equations in dual numbers.

use vifs_physics::body::{
    BodyDamping, BodyState, RigidBody, STATE_SIZE, Wrench, from_euler_zyx, saved_attitude,
};
use vifs_physics::nalgebra::{Matrix3, RealField};
use vifs_physics::ode::Tolerance;
use vifs_physics::{Dual64, Vector3};
use vifs_units::fmi2::{InputDerivatives, Interface, Model, Values};
use vifs_units::interfaces::body_dynamics::{INTERFACE, boolean, real};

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
    tolerance: Tolerance,
    /// Step size the integrator tries next.
    step: f64,
}

fn vector(v: &Values, slots: [usize; 3]) -> Vector3<f64> {
    Vector3::new(v.real[slots[0]], v.real[slots[1]], v.real[slots[2]])
}

const FORCE: [usize; 3] = [real::FORCE_X, real::FORCE_Y, real::FORCE_Z];
const TORQUE: [usize; 3] = [real::TORQUE_X, real::TORQUE_Y, real::TORQUE_Z];
const WIND: [usize; 3] = [real::WIND_X, real::WIND_Y, real::WIND_Z];

/// The inputs in scalar `T`, each from `input(slot)`.
fn inputs<T: RealField + Copy>(input: impl Fn(usize) -> T) -> (Wrench<T>, Vector3<T>) {
    let at = |slots: [usize; 3]| Vector3::from(slots.map(&input));
    let wrench = Wrench {
        force_body: at(FORCE),
        torque_body: at(TORQUE),
    };
    (wrench, at(WIND))
}

/// The inputs `tau` seconds into the step, from their derivatives at its start.
fn inputs_at(v: &Values, d: &InputDerivatives, tau: f64) -> (Wrench, Vector3<f64>) {
    inputs(|s| d.value_at(v, s, tau))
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
    /// (`f64`, or a dual number for the directional derivatives), each given to `put(slot, x)`.
    fn evaluate<T: RealField + Copy>(
        &self,
        y: &[T; STATE_SIZE],
        (wrench, wind): (Wrench<T>, Vector3<T>),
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
        let (roll, pitch, yaw) = s.attitude.euler_angles();
        let mut put3 = |slots: [usize; 3], x: Vector3<T>| {
            slots
                .iter()
                .zip(x.iter())
                .for_each(|(&slot, &x)| put(slot, x))
        };
        put3(
            [real::VELOCITY_X, real::VELOCITY_Y, real::VELOCITY_Z],
            s.velocity_world(),
        );
        put3(
            [
                real::AIR_VELOCITY_X,
                real::AIR_VELOCITY_Y,
                real::AIR_VELOCITY_Z,
            ],
            s.air_velocity_body(&wind),
        );
        put3(
            [
                real::SPECIFIC_FORCE_X,
                real::SPECIFIC_FORCE_Y,
                real::SPECIFIC_FORCE_Z,
            ],
            a.specific_force_body,
        );
        put3(
            [
                real::ANGULAR_ACCELERATION_X,
                real::ANGULAR_ACCELERATION_Y,
                real::ANGULAR_ACCELERATION_Z,
            ],
            a.angular_acceleration_body,
        );
        put3(
            [real::ROLL, real::PITCH, real::YAW],
            Vector3::new(roll, pitch, yaw),
        );
        // position, velocity_body, quaternion and angular_velocity are the state itself
        for ((state, derivative), (&x, &dx)) in state_slots().zip(y.iter().zip(&rate)) {
            put(state, x);
            put(derivative, dx);
        }
    }
}

impl Model for BodyDynamics {
    const INTERFACE: &'static Interface = &INTERFACE;

    fn new(v: &Values, _start_time: f64) -> Result<Self, String> {
        let r = |slot: usize| v.real[slot];
        let (xy, xz, yz) = (
            r(real::INERTIA_XY),
            r(real::INERTIA_XZ),
            r(real::INERTIA_YZ),
        );
        let inertia = Matrix3::new(
            r(real::INERTIA_XX),
            xy,
            xz,
            xy,
            r(real::INERTIA_YY),
            yz,
            xz,
            yz,
            r(real::INERTIA_ZZ),
        );
        let damping = BodyDamping {
            coefficient: r(real::DAMPING_COEFFICIENT),
            air_density: r(real::AIR_DENSITY),
            length: r(real::SHAPE_LENGTH),
            radius: r(real::SHAPE_RADIUS),
            l1: r(real::SHAPE_L1),
        };
        let body = RigidBody::new(r(real::MASS), inertia, r(real::GRAVITY), damping)?;
        let attitude = from_euler_zyx(
            r(real::INITIAL_ROLL),
            r(real::INITIAL_PITCH),
            r(real::INITIAL_YAW),
        );
        let velocity_world = vector(
            v,
            [
                real::INITIAL_VELOCITY_X,
                real::INITIAL_VELOCITY_Y,
                real::INITIAL_VELOCITY_Z,
            ],
        );
        let state: BodyState = BodyState {
            position_world: vector(
                v,
                [
                    real::INITIAL_POSITION_X,
                    real::INITIAL_POSITION_Y,
                    real::INITIAL_POSITION_Z,
                ],
            ),
            velocity_body: attitude.inverse() * velocity_world,
            attitude,
            angular_velocity_body: vector(
                v,
                [
                    real::INITIAL_ANGULAR_VELOCITY_X,
                    real::INITIAL_ANGULAR_VELOCITY_Y,
                    real::INITIAL_ANGULAR_VELOCITY_Z,
                ],
            ),
        };
        let tolerance = Tolerance {
            relative: r(real::TOLERANCE_RELATIVE),
            absolute: r(real::TOLERANCE_ABSOLUTE),
        };
        Ok(BodyDynamics {
            body,
            y: state.to_array(),
            unit_quaternion: true,
            tethered: v.boolean[boolean::TETHERED],
            tolerance,
            step: 1e-5,
        })
    }

    fn calculate_outputs(&mut self, v: &mut Values) -> Result<(), String> {
        let input = inputs(|slot| v.real[slot]);
        self.evaluate(&self.y, input, |slot, x| v.real[slot] = x);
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
        self.evaluate(&y, input, |slot, x| out[slot] = x.eps);
        Ok(())
    }

    fn set_continuous_states(&mut self, x: &[f64]) -> Result<(), String> {
        self.y = x
            .try_into()
            .map_err(|_| format!("expected {STATE_SIZE} states, got {}", x.len()))?;
        self.unit_quaternion = false;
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
        let (state, next) = self.body.advance_with(
            &self.body_state(),
            |tau, _| inputs_at(v, d, tau),
            step,
            self.step.min(step),
            self.tolerance,
        )?;
        self.y = state.to_array();
        self.unit_quaternion = true;
        self.step = next;
        Ok(())
    }

    fn state(&self) -> Vec<f64> {
        let unit = if self.unit_quaternion { 1.0 } else { 0.0 };
        [&self.y[..], &[self.step, unit]].concat()
    }

    fn set_state(&mut self, x: &[f64]) -> Result<(), String> {
        let [
            px,
            py,
            pz,
            vx,
            vy,
            vz,
            qw,
            qx,
            qy,
            qz,
            wx,
            wy,
            wz,
            step,
            unit,
        ] = x
            .try_into()
            .map_err(|_| format!("expected 15 state values, got {}", x.len()))?;
        if step <= 0.0 {
            return Err(format!("integrator step {step} is not positive"));
        }
        if unit != 0.0 && unit != 1.0 {
            return Err(format!("unit-quaternion flag {unit} is neither 0 nor 1"));
        }
        let attitude = saved_attitude(qw, qx, qy, qz)?.into_inner();
        let [qw, qx, qy, qz] = [attitude.w, attitude.i, attitude.j, attitude.k];
        self.y = [px, py, pz, vx, vy, vz, qw, qx, qy, qz, wx, wy, wz];
        self.step = step;
        self.unit_quaternion = unit == 1.0;
        Ok(())
    }
}

vifs_units::export_fmi2!(BodyDynamics);
vifs_units::export_fmi2_model_exchange!(BodyDynamics);
