#![allow(non_snake_case)] // the crate is named after its modelIdentifier, as the FMU library must be
//! The BodyDynamics unit: binds `vifs_physics::body::RigidBody` to the variables of
//! `modeldescriptions/BodyDynamics.xml`. In co-simulation the state is integrated inside each
//! communication step by the classical Runge-Kutta in equal steps of at most `integration.max_step`
//! (one at the default 0.1 ms communication step; its error against Dormand-Prince 5(4) at rtol
//! 1e-9 is in `RigidBody::advance_fixed_with`), the inputs following the polynomials of their
//! derivatives where the master gives them (`canInterpolateInputs`), held otherwise. As Model
//! Exchange the host integrates the 13 states (position, body velocity, quaternion, body rates)
//! from their derivatives. Directional derivatives are exact: the same equations in dual numbers.
//! With surfaces around it (`environment.*`: `vifs_physics::environment`, the eyes' geometry),
//! the first contact of the body's outline ends the co-simulation step at its instant
//! (`RigidBody::advance_fixed_until`) and the run with it ([`Stepped::Ended`]); a Model
//! Exchange host integrates the body itself and gets no contact check.

use std::cell::Cell;

use vifs_physics::Vector3;
use vifs_physics::body::{
    BodyState, RigidBody, STATE_SIZE, StateTerms, Wrench, euler_zyx, from_euler_zyx,
};
use vifs_physics::environment::{Environment, Outline, Surface};
use vifs_physics::nalgebra::RealField;
use vifs_physics::ode::FixedStep;
use vifs_units::fmi2::{
    Forward, InputDerivatives, Interface, Model, RealSlot, StateCursor, StateVisitor, Stepped,
    Values, put_all,
};
use vifs_units::interfaces::body_dynamics::{INTERFACE, REALS, boolean, integer, real};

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
    /// The terms of the equations that the state sets, as the last `calculate_outputs` computed
    /// them, with the wind they are for: `calculate_feedthrough` starts from them (the force
    /// comes back from Aerodynamics after it read the state).
    terms: Option<(Vector3<f64>, StateTerms)>,
    /// The surfaces the body may not touch, and what of the body counts.
    environment: Environment,
    outline: Outline,
    /// The surface whose contact ended the run.
    contact: Option<Surface>,
}

/// The slots of the inputs: force, torque (body frame), wind (world frame).
const INPUT_SLOTS: [RealSlot; 9] = {
    let ([f0, f1, f2], [t0, t1, t2], [w0, w1, w2]) = (real::FORCE, real::TORQUE, real::WIND);
    [f0, f1, f2, t0, t1, t2, w0, w1, w2]
};

/// The inputs in scalar `T`, each from `input(slot)`.
fn inputs<T: RealField + Copy>(input: impl Fn(RealSlot) -> T) -> (Wrench<T>, Vector3<T>) {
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

/// The slots of the state vector's components (`vifs_physics::body::STATE_SIZE`): the order of
/// the XML's ModelStructure/Derivatives (a test checks it), named so that they are constants.
const STATE: [RealSlot; STATE_SIZE] = {
    let (p, v, q, w) = (
        real::POSITION,
        real::VELOCITY_BODY,
        real::QUATERNION,
        real::ANGULAR_VELOCITY,
    );
    [
        p[0], p[1], p[2], v[0], v[1], v[2], q[0], q[1], q[2], q[3], w[0], w[1], w[2],
    ]
};

impl BodyDynamics {
    /// The surface nearest the body in state `s` and its gap [m], if there are surfaces.
    fn nearest(&self, s: &BodyState) -> Option<(Surface, f64)> {
        self.environment
            .nearest(&self.outline, &s.position_world, &s.attitude)
    }

    /// What the log says of a contact with `surface` at time `t` in state `s`.
    fn contact_report(&self, surface: Surface, t: f64, s: &BodyState) -> String {
        let (axis, _) = surface.normal_axis();
        let at = self
            .environment
            .coordinate(surface)
            .expect("a surface touched is there");
        let name = surface.coordinate_name();
        format!(
            "the body touched the {} at t = {t:.4} s, its centre of mass at {name} = {:.1} mm \
             (the {} at {name} = {:.1} mm)",
            surface.name(),
            1e3 * s.position_world[axis],
            surface.name(),
            1e3 * at
        )
    }

    fn body_state(&self) -> BodyState {
        self.state_of(&self.y)
    }

    fn state_of<T: RealField + Copy>(&self, y: &[T; STATE_SIZE]) -> BodyState<T> {
        if self.unit_quaternion {
            BodyState::from_unit_array(y)
        } else {
            BodyState::from_array(y)
        }
    }

    /// Every Real the unit computes, from the state vector `y` and the inputs, in scalar `T`
    /// (`f64`, or a dual number for the directional derivatives), each given to `put(slot, x)`;
    /// returns the terms of the state for the inputs' wind.
    fn evaluate<T: RealField + Copy>(
        &self,
        y: &[T; STATE_SIZE],
        (wrench, wind): (Wrench<T>, Vector3<T>),
        mut put: impl FnMut(RealSlot, T),
    ) -> StateTerms<T> {
        let s = self.state_of(y);
        let terms = self.body.state_terms(&s, &wind);
        self.put_of_state(y, &s, &mut put);
        self.put_feedthrough(&s, &terms, &wrench, &mut put);
        terms
    }

    /// The Reals of the state alone: the world velocity, the Euler angles, the state itself and
    /// the rates of the position and the quaternion (zero on a tether).
    fn put_of_state<T: RealField + Copy>(
        &self,
        y: &[T; STATE_SIZE],
        s: &BodyState<T>,
        put: &mut impl FnMut(RealSlot, T),
    ) {
        let (velocity_world, q_dot) = RigidBody::kinematic_rates(y, s);
        put_all(put, real::VELOCITY, velocity_world);
        let (roll, pitch, yaw) = euler_zyx(&s.attitude);
        put_all(
            put,
            [real::ROLL, real::PITCH, real::YAW],
            [roll, pitch, yaw],
        );
        put_all(put, STATE, *y);
        let (p_dot, q_dot) = if self.tethered {
            (Vector3::zeros(), [T::zero(); 4])
        } else {
            (velocity_world, [q_dot.w, q_dot.i, q_dot.j, q_dot.k])
        };
        put_all(put, real::DER_POSITION, p_dot);
        put_all(put, real::DER_QUATERNION, q_dot);
    }

    /// [`Model::calculate_feedthrough`]: the state is that of the last `calculate_outputs`, so
    /// are its terms unless the wind changed (compared bit for bit: the terms are then those
    /// computed from it). Kept apart (not inlined into the runtime's computation of the
    /// outputs, whose every call of the state's outputs it would make dearer).
    #[inline(never)]
    fn write_feedthrough(&mut self, v: &mut Values) -> Result<(), String> {
        let real = v.reals_mut::<REALS>()?;
        let (wrench, wind) = inputs(|slot| real[slot]);
        let s = self.body_state();
        let same_wind = |then: &Vector3<f64>| then.map(f64::to_bits) == wind.map(f64::to_bits);
        if !matches!(&self.terms, Some((then, _)) if same_wind(then)) {
            self.terms = Some((wind, self.body.state_terms(&s, &wind)));
        }
        let (_, terms) = self.terms.as_ref().expect("set above");
        self.put_feedthrough(&s, terms, &wrench, &mut |slot, x| real[slot] = x);
        Ok(())
    }

    /// The Reals that depend on the inputs (the force, the torque, the wind), from the terms of
    /// the state `s` for the wind: air velocity, accelerations and the rates of the velocity and
    /// the angular velocity (zero on a tether, which reads the reaction to gravity).
    fn put_feedthrough<T: RealField + Copy>(
        &self,
        s: &BodyState<T>,
        terms: &StateTerms<T>,
        wrench: &Wrench<T>,
        put: &mut impl FnMut(RealSlot, T),
    ) {
        let a = if self.tethered {
            self.body.held_accelerations(s)
        } else {
            self.body.accelerations_with(terms, wrench)
        };
        put_all(put, real::AIR_VELOCITY, terms.air_velocity_body);
        put_all(put, real::SPECIFIC_FORCE, a.specific_force_body);
        put_all(put, real::ANGULAR_ACCELERATION, a.angular_acceleration_body);
        put_all(put, real::DER_VELOCITY_BODY, a.velocity_body_rate);
        put_all(put, real::DER_ANGULAR_VELOCITY, a.angular_acceleration_body);
    }
}

impl Model for BodyDynamics {
    const INTERFACE: &'static Interface = &INTERFACE;
    const STATE_LAYOUT: u32 = 2;

    fn new(v: &Values, _start_time: f64) -> Result<Self, String> {
        let r = v.reals();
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
        let environment = Environment::new(
            v.real_if(
                boolean::ENVIRONMENT_TUNNEL_ENABLED,
                real::ENVIRONMENT_TUNNEL_WIDTH,
            ),
            v.real_if(
                boolean::ENVIRONMENT_FLOOR_ENABLED,
                real::ENVIRONMENT_FLOOR_HEIGHT,
            ),
            v.real_if(
                boolean::ENVIRONMENT_CEILING_ENABLED,
                real::ENVIRONMENT_CEILING_HEIGHT,
            ),
        )?;
        let shape = body.damping();
        let model = BodyDynamics {
            body,
            y: state.to_array(),
            unit_quaternion: true,
            tethered: v.boolean[boolean::TETHERED],
            integration,
            terms: None,
            environment,
            outline: Outline {
                length: shape.length,
                radius: shape.radius,
                l1: shape.l1,
                margin: r(real::ENVIRONMENT_CONTACT_MARGIN),
            },
            contact: None,
        };
        // a tethered body does not move, so it touches nothing
        if !model.tethered
            && let Some((surface, gap)) = model.nearest(&state)
            && gap <= 0.0
        {
            let (axis, _) = surface.normal_axis();
            return Err(format!(
                "the body starts touching the {} ({} = {:.1} mm), its centre of mass at {} = \
                 {:.1} mm and its outline reaching {:.1} mm beyond it",
                surface.name(),
                surface.coordinate_name(),
                1e3 * model.environment.coordinate(surface).expect("there"),
                surface.coordinate_name(),
                1e3 * state.position_world[axis],
                1e3 * (0.0 - gap) // not -gap: a gap of 0 would print as "-0.0"
            ));
        }
        Ok(model)
    }

    fn calculate_outputs(&mut self, v: &mut Values) -> Result<(), String> {
        let real = v.reals_mut::<REALS>()?;
        let input = inputs(|slot| real[slot]);
        let wind = input.1;
        let terms = self.evaluate(&self.y, input, |slot, x| real[slot] = x);
        self.terms = Some((wind, terms));
        real[real::CONTACT_SURFACE] = self.contact.map_or(0.0, |s| f64::from(s.code()));
        Ok(())
    }

    fn calculate_feedthrough(&mut self, v: &mut Values) -> Option<Result<(), String>> {
        Some(self.write_feedthrough(v))
    }

    /// Forward mode through the same equations in dual numbers: each known carries its seed
    /// as the derivative part, each unknown's derivative part is its directional derivative.
    fn directional_derivative(&self, v: &Values, d: &mut Forward) -> Result<(), String> {
        let y = std::array::from_fn(|i| d.known(STATE[i], self.y[i]));
        let input = inputs(|slot| d.known(slot, v.real[slot]));
        self.evaluate(&y, input, |slot, x| d.unknown(slot, x));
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
        time: f64,
        step: f64,
    ) -> Result<Stepped, String> {
        if self.tethered {
            return Ok(Stepped::Completed);
        }
        let over_step = InputsOverStep::read(v, d);
        // the inputs of the last time asked: the Runge-Kutta's two middle stages share theirs
        let last = Cell::new((0.0, over_step.at(0.0)));
        let (state, reached) = self.body.advance_fixed_until(
            &self.body_state(),
            |tau, _| {
                if last.get().0 != tau {
                    last.set((tau, over_step.at(tau)));
                }
                last.get().1
            },
            step,
            self.integration,
            |s| self.nearest(s).map_or(f64::INFINITY, |(_, gap)| gap),
        )?;
        self.y = state.to_array();
        self.unit_quaternion = true;
        // the integration ends early exactly where the gap falls to zero
        match self.nearest(&state) {
            Some((surface, gap)) if gap <= 0.0 => {
                self.contact = Some(surface);
                let time = time + reached;
                let reason = self.contact_report(surface, time, &state);
                Ok(Stepped::Ended { time, reason })
            }
            _ => Ok(Stepped::Completed),
        }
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
        // the surface whose contact ended the run, by its code (0: none)
        let mut contact = self.contact.map_or(0.0, |s| f64::from(s.code()));
        c.field(&mut contact)?;
        self.contact = Surface::from_code(contact);
        if contact != 0.0 && self.contact.is_none() {
            return Err(format!("{contact} names no surface"));
        }
        Ok(())
    }
}

vifs_units::export_fmi2!(BodyDynamics);
vifs_units::export_fmi2_model_exchange!(BodyDynamics);

#[cfg(test)]
mod tests {
    use super::*;

    /// The named slots of the state vector and of its derivative are the XML's continuous
    /// states in their order, which Model Exchange gives the state vector in.
    #[test]
    fn the_named_state_slots_are_the_continuous_states_in_order() {
        let derivatives = [
            &real::DER_POSITION[..],
            &real::DER_VELOCITY_BODY,
            &real::DER_QUATERNION,
            &real::DER_ANGULAR_VELOCITY,
        ]
        .concat();
        let named: Vec<(usize, usize)> = STATE
            .into_iter()
            .zip(derivatives)
            .map(|(s, d)| (s.index(), d.index()))
            .collect();
        let declared: Vec<(usize, usize)> = INTERFACE
            .continuous_states
            .iter()
            .map(|s| (s.state, s.derivative))
            .collect();
        assert_eq!(named, declared);
    }

    /// After inputs alone changed, the feedthrough leaves every Real as a computation of all
    /// outputs writes it, to the bit: a new force and torque (the state's terms reused), a new
    /// wind (its terms computed again), then a new force at that wind; free and on a tether, from
    /// the unit's own state and from one a Model Exchange host set (quaternion not of unit norm).
    #[test]
    fn the_feedthrough_writes_what_the_whole_computation_writes() {
        // force, torque, wind
        let inputs = [
            ([1e-3, -2e-4, 9e-4], [1e-7, 2e-7, -3e-8], [0.0, 0.0, 0.0]),
            ([-4e-4, 3e-4, 1.2e-3], [-2e-7, 5e-8, 1e-7], [0.0, 0.0, 0.0]),
            (
                [-4e-4, 3e-4, 1.2e-3],
                [-2e-7, 5e-8, 1e-7],
                [0.3, -0.1, 0.05],
            ),
            ([2e-4, 0.0, 8e-4], [0.0, -1e-7, 4e-8], [0.3, -0.1, 0.05]),
        ];
        for tethered in [false, true] {
            for host_state in [false, true] {
                let mut v = INTERFACE.start_values();
                v.boolean[boolean::TETHERED] = tethered;
                let mut put = |slots, x| put_all(&mut |s, x| v.real[s] = x, slots, x);
                put(real::INITIAL_VELOCITY, [0.3, -0.2, 0.1]);
                put(real::INITIAL_ANGULAR_VELOCITY, [5.0, -3.0, 2.0]);
                put(
                    [real::INITIAL_ROLL, real::INITIAL_PITCH, real::INITIAL_YAW],
                    [0.4, -0.3, 1.0],
                );
                let mut model = BodyDynamics::new(&v, 0.0).unwrap();
                if host_state {
                    let mut y = model.y;
                    y[6] *= 1.01;
                    model.set_continuous_states(&y).unwrap();
                }
                for (k, (force, torque, wind)) in inputs.into_iter().enumerate() {
                    let mut put = |slots, x| put_all(&mut |s, x| v.real[s] = x, slots, x);
                    put(real::FORCE, force);
                    put(real::TORQUE, torque);
                    put(real::WIND, wind);
                    if k == 0 {
                        model.calculate_outputs(&mut v).unwrap();
                        continue;
                    }
                    let mut whole = v.clone();
                    model.clone().calculate_outputs(&mut whole).unwrap();
                    model.calculate_feedthrough(&mut v).unwrap().unwrap();
                    let bits = |v: &Values| v.real.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                    assert_eq!(bits(&v), bits(&whole), "tethered {tethered}, {k}");
                }
            }
        }
    }
}
