#![allow(non_snake_case)] // the crate is named after its modelIdentifier, as the FMU library must be
//! The Aerodynamics unit: binds `vifs_physics::aero::BladeElementModel` to the variables of
//! `modeldescriptions/Aerodynamics.xml`. Directional derivatives are exact: the same blade-element
//! sum in dual numbers.

use vifs_physics::aero::{
    AddedMassModel, AeroOptions, BladeElementModel, CoefficientModel, Planform, RotationalModel,
    WingGeometry,
};
use vifs_physics::nalgebra::RealField;
use vifs_physics::wing::{Side, WingKinematics};
use vifs_physics::{Dual64, Vector3};
use vifs_units::fmi2::{Interface, Model, Values};
use vifs_units::interfaces::aerodynamics::{INTERFACE, boolean, integer, real};

#[derive(Clone)]
pub struct Aerodynamics {
    wings: BladeElementModel,
}

/// Slots of one wing's kinematic inputs and per-wing outputs.
struct WingSlots {
    side: Side,
    kinematics: [usize; 6],
    lift: usize,
    drag: usize,
    angle_of_attack: usize,
    force: [usize; 3],
    center_of_pressure: [usize; 3],
    stroke_moment: usize,
    rotation_moment: usize,
    stroke_added_inertia: usize,
}

const WINGS: [WingSlots; 2] = [
    WingSlots {
        side: Side::Left,
        kinematics: [
            real::LEFT_STROKE,
            real::LEFT_STROKE_RATE,
            real::LEFT_STROKE_ACCELERATION,
            real::LEFT_ROTATION,
            real::LEFT_ROTATION_RATE,
            real::LEFT_ROTATION_ACCELERATION,
        ],
        lift: real::LEFT_LIFT,
        drag: real::LEFT_DRAG,
        angle_of_attack: real::LEFT_ANGLE_OF_ATTACK,
        force: [real::LEFT_FORCE_X, real::LEFT_FORCE_Y, real::LEFT_FORCE_Z],
        center_of_pressure: [
            real::LEFT_CENTER_OF_PRESSURE_X,
            real::LEFT_CENTER_OF_PRESSURE_Y,
            real::LEFT_CENTER_OF_PRESSURE_Z,
        ],
        stroke_moment: real::LEFT_STROKE_MOMENT,
        rotation_moment: real::LEFT_ROTATION_MOMENT,
        stroke_added_inertia: real::LEFT_STROKE_ADDED_INERTIA,
    },
    WingSlots {
        side: Side::Right,
        kinematics: [
            real::RIGHT_STROKE,
            real::RIGHT_STROKE_RATE,
            real::RIGHT_STROKE_ACCELERATION,
            real::RIGHT_ROTATION,
            real::RIGHT_ROTATION_RATE,
            real::RIGHT_ROTATION_ACCELERATION,
        ],
        lift: real::RIGHT_LIFT,
        drag: real::RIGHT_DRAG,
        angle_of_attack: real::RIGHT_ANGLE_OF_ATTACK,
        force: [
            real::RIGHT_FORCE_X,
            real::RIGHT_FORCE_Y,
            real::RIGHT_FORCE_Z,
        ],
        center_of_pressure: [
            real::RIGHT_CENTER_OF_PRESSURE_X,
            real::RIGHT_CENTER_OF_PRESSURE_Y,
            real::RIGHT_CENTER_OF_PRESSURE_Z,
        ],
        stroke_moment: real::RIGHT_STROKE_MOMENT,
        rotation_moment: real::RIGHT_ROTATION_MOMENT,
        stroke_added_inertia: real::RIGHT_STROKE_ADDED_INERTIA,
    },
];

fn vector(v: &Values, slots: [usize; 3]) -> Vector3<f64> {
    Vector3::new(v.real[slots[0]], v.real[slots[1]], v.real[slots[2]])
}

const AIR_VELOCITY: [usize; 3] = [
    real::AIR_VELOCITY_X,
    real::AIR_VELOCITY_Y,
    real::AIR_VELOCITY_Z,
];
const ANGULAR_VELOCITY: [usize; 3] = [
    real::ANGULAR_VELOCITY_X,
    real::ANGULAR_VELOCITY_Y,
    real::ANGULAR_VELOCITY_Z,
];

/// The inputs in scalar `T`, each from `input(slot)`: both wings' kinematics, the air
/// velocity and the angular velocity.
fn inputs<T: RealField + Copy>(
    input: impl Fn(usize) -> T,
) -> ([WingKinematics<T>; 2], Vector3<T>, Vector3<T>) {
    let at = |slots: [usize; 3]| Vector3::from(slots.map(&input));
    let kinematics = WINGS
        .each_ref()
        .map(|w| WingKinematics::from_array(w.kinematics.map(&input)));
    (kinematics, at(AIR_VELOCITY), at(ANGULAR_VELOCITY))
}

fn put3<T: RealField + Copy>(put: &mut impl FnMut(usize, T), slots: [usize; 3], x: &Vector3<T>) {
    for (&slot, &x) in slots.iter().zip(x.iter()) {
        put(slot, x);
    }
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
        mut put: impl FnMut(usize, T),
    ) {
        let (mut force, mut torque) = (Vector3::zeros(), Vector3::zeros());
        for (wing, kinematics) in WINGS.iter().zip(&kinematics) {
            let f = self
                .wings
                .wing_force(wing.side, kinematics, &air_velocity, &angular_velocity);
            put(wing.lift, f.lift);
            put(wing.drag, f.drag);
            put(wing.angle_of_attack, f.angle_of_attack);
            put(wing.stroke_moment, f.stroke_moment);
            put(wing.rotation_moment, f.rotation_moment);
            put(wing.stroke_added_inertia, f.stroke_added_inertia);
            put3(&mut put, wing.force, &f.force_body);
            put3(
                &mut put,
                wing.center_of_pressure,
                &f.center_of_pressure_body,
            );
            force += f.force_body;
            torque += f.torque_body;
        }
        put3(
            &mut put,
            [real::FORCE_X, real::FORCE_Y, real::FORCE_Z],
            &force,
        );
        put3(
            &mut put,
            [real::TORQUE_X, real::TORQUE_Y, real::TORQUE_Z],
            &torque,
        );
    }
}

impl Model for Aerodynamics {
    const INTERFACE: &'static Interface = &INTERFACE;

    fn new(v: &Values, _start_time: f64) -> Result<Self, String> {
        let planform = match v.integer[integer::WING_PLANFORM] {
            1 => Planform::Beta {
                r1: v.real[real::WING_R1],
                r2: v.real[real::WING_R2],
            },
            _ => Planform::Uniform,
        };
        let index = v.integer[integer::COEFFICIENT_MODEL];
        let coefficients = CoefficientModel::from_index(index)
            .ok_or_else(|| format!("coefficient_model {index} names no model"))?;
        let geometry = WingGeometry {
            length: v.real[real::WING_LENGTH],
            mean_chord: v.real[real::WING_MEAN_CHORD],
            planform,
            rotation_axis: v.real[real::WING_ROTATION_AXIS],
            hinge_left_body: vector(v, [real::HINGE_X, real::HINGE_Y, real::HINGE_Z]),
            stroke_plane_angle: v.real[real::STROKE_PLANE_ANGLE],
        };
        let options = AeroOptions {
            coefficients,
            strips: v.integer[integer::STRIPS] as usize,
            rotational_force: v.boolean[boolean::ROTATIONAL_FORCE],
            rotational_model: RotationalModel::from_index(v.integer[integer::ROTATIONAL_MODEL])
                .expect("range checked by the runtime"),
            added_mass: v.boolean[boolean::ADDED_MASS],
            added_mass_model: AddedMassModel::from_index(v.integer[integer::ADDED_MASS_MODEL])
                .expect("range checked by the runtime"),
        };
        let wings = BladeElementModel::new(v.real[real::AIR_DENSITY], geometry, options)?;
        Ok(Aerodynamics { wings })
    }

    fn calculate_outputs(&mut self, v: &mut Values) -> Result<(), String> {
        let input = inputs(|slot| v.real[slot]);
        self.evaluate(input, |slot, x| v.real[slot] = x);
        Ok(())
    }

    /// `evaluate` in dual numbers, each input seeded with its change.
    fn directional_derivative(
        &self,
        v: &Values,
        seed: &[f64],
        out: &mut [f64],
    ) -> Result<(), String> {
        let input = inputs(|slot| Dual64::new(v.real[slot], seed[slot]));
        self.evaluate(input, |slot, x| out[slot] = x.eps);
        Ok(())
    }
}

vifs_units::export_fmi2!(Aerodynamics);
