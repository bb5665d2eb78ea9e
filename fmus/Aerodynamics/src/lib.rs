#![allow(non_snake_case)] // the crate is named after its modelIdentifier, as the FMU library must be
//! The Aerodynamics unit: binds `vifs_physics::aero::BladeElementModel` to the variables of
//! `modeldescriptions/Aerodynamics.xml`. Directional derivatives are exact: the same blade-element
//! sum in dual numbers.

use vifs_physics::Vector3;
use vifs_physics::aero::BladeElementModel;
use vifs_physics::nalgebra::RealField;
use vifs_physics::wing::{Side, WingKinematics};
use vifs_units::fmi2::{Forward, Interface, Model, RealSlot, Values, put_all};
use vifs_units::interfaces::aerodynamics::{INTERFACE, REALS, real, real::sides};

#[derive(Clone)]
pub struct Aerodynamics {
    wings: BladeElementModel,
}

/// The inputs in scalar `T`, each from `input(slot)`: both wings' kinematics, the air
/// velocity and the angular velocity.
fn inputs<T: RealField + Copy>(
    input: impl Fn(RealSlot) -> T,
) -> ([WingKinematics<T>; 2], Vector3<T>, Vector3<T>) {
    let at = |slots: [RealSlot; 3]| Vector3::from(slots.map(&input));
    let wing = |w: usize| {
        WingKinematics::from_array(std::array::from_fn(|i| input(sides::KINEMATICS[i][w])))
    };
    let kinematics = [wing(0), wing(1)];
    (
        kinematics,
        at(real::AIR_VELOCITY),
        at(real::ANGULAR_VELOCITY),
    )
}

impl Aerodynamics {
    /// Every output from the inputs, in scalar `T` (`f64`, or a dual number for the directional
    /// derivatives), each given to `put(slot, x)`.
    fn evaluate<T: RealField + Copy>(
        &self,
        (kinematics, air_velocity, angular_velocity): (
            [WingKinematics<T>; 2],
            Vector3<T>,
            Vector3<T>,
        ),
        mut put: impl FnMut(RealSlot, T),
    ) {
        let (mut force, mut torque) = (Vector3::zeros(), Vector3::zeros());
        for (w, side) in [Side::Left, Side::Right].into_iter().enumerate() {
            let f = self
                .wings
                .wing_force(side, &kinematics[w], &air_velocity, &angular_velocity);
            put(sides::LIFT[w], f.lift);
            put(sides::DRAG[w], f.drag);
            put(sides::ANGLE_OF_ATTACK[w], f.angle_of_attack);
            put(sides::STROKE_MOMENT[w], f.stroke_moment);
            put(sides::ROTATION_MOMENT[w], f.rotation_moment);
            put(sides::STROKE_ADDED_INERTIA[w], f.stroke_added_inertia);
            put_all(&mut put, sides::FORCE[w], f.force_body);
            put_all(
                &mut put,
                sides::CENTER_OF_PRESSURE[w],
                f.center_of_pressure_body,
            );
            force += f.force_body;
            torque += f.torque_body;
        }
        put_all(&mut put, real::FORCE, force);
        put_all(&mut put, real::TORQUE, torque);
    }
}

impl Model for Aerodynamics {
    const INTERFACE: &'static Interface = &INTERFACE;
    const STATE_LAYOUT: u32 = 1; // no internal state: the layout of nothing

    fn new(v: &Values, _start_time: f64) -> Result<Self, String> {
        let wings = BladeElementModel::from_parameters(&INTERFACE.named(v))?;
        Ok(Aerodynamics { wings })
    }

    fn calculate_outputs(&mut self, v: &mut Values) -> Result<(), String> {
        let real = v.reals_mut::<REALS>()?;
        let input = inputs(|slot| real[slot]);
        self.evaluate(input, |slot, x| real[slot] = x);
        Ok(())
    }

    /// `evaluate` in dual numbers, each input seeded with its change.
    fn directional_derivative(&self, v: &Values, d: &mut Forward) -> Result<(), String> {
        let input = inputs(|slot| d.known(slot, v.real[slot]));
        self.evaluate(input, |slot, x| d.unknown(slot, x));
        Ok(())
    }
}

vifs_units::export_fmi2!(Aerodynamics);
