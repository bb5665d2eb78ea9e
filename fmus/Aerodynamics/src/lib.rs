#![allow(non_snake_case)] // the crate is named after its modelIdentifier, as the FMU library must be
//! The Aerodynamics unit: binds `vifs_physics::aero::BladeElementModel` to the variables of
//! `modeldescriptions/Aerodynamics.xml`.

use vifs_physics::aero::{
    AddedMassModel, BladeElementModel, CoefficientModel, Planform, RotationalModel, WingForce,
};
use vifs_physics::wing::{Side, WingKinematics};
use vifs_units::fmi2::{Interface, Model, Values};
use vifs_units::interfaces::aerodynamics::{INTERFACE, boolean, integer, real, real::sides};

#[derive(Clone)]
pub struct Aerodynamics {
    wings: BladeElementModel,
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
        let mut wings = BladeElementModel::new(
            v.real[real::AIR_DENSITY],
            v.real[real::WING_LENGTH],
            v.real[real::WING_MEAN_CHORD],
            planform,
            v.real[real::WING_ROTATION_AXIS],
            v.vec3(real::HINGE),
            v.real[real::STROKE_PLANE_ANGLE],
            coefficients,
            v.integer[integer::STRIPS] as usize,
        )?;
        wings.rotational_force = v.boolean[boolean::ROTATIONAL_FORCE];
        wings.rotational_model = RotationalModel::from_index(v.integer[integer::ROTATIONAL_MODEL])
            .expect("range checked by the runtime");
        wings.added_mass = v.boolean[boolean::ADDED_MASS];
        wings.added_mass_model = AddedMassModel::from_index(v.integer[integer::ADDED_MASS_MODEL])
            .expect("range checked by the runtime");
        Ok(Aerodynamics { wings })
    }

    fn calculate_outputs(&mut self, v: &mut Values) -> Result<(), String> {
        let air_velocity = v.vec3(real::AIR_VELOCITY);
        let angular_velocity = v.vec3(real::ANGULAR_VELOCITY);
        let mut total = WingForce::default();
        for (w, side) in [Side::Left, Side::Right].into_iter().enumerate() {
            let kinematics = WingKinematics::from_array(
                [
                    sides::STROKE,
                    sides::STROKE_RATE,
                    sides::STROKE_ACCELERATION,
                    sides::ROTATION,
                    sides::ROTATION_RATE,
                    sides::ROTATION_ACCELERATION,
                ]
                .map(|slots| v.real[slots[w]]),
            );
            let f = self
                .wings
                .wing_force(side, &kinematics, &air_velocity, &angular_velocity);
            v.real[sides::LIFT[w]] = f.lift;
            v.real[sides::DRAG[w]] = f.drag;
            v.real[sides::ANGLE_OF_ATTACK[w]] = f.angle_of_attack;
            v.real[sides::STROKE_MOMENT[w]] = f.stroke_moment;
            v.real[sides::ROTATION_MOMENT[w]] = f.rotation_moment;
            v.real[sides::STROKE_ADDED_INERTIA[w]] = f.stroke_added_inertia;
            v.set_vec3(sides::FORCE[w], &f.force_body);
            v.set_vec3(sides::CENTER_OF_PRESSURE[w], &f.center_of_pressure_body);
            total.force_body += f.force_body;
            total.torque_body += f.torque_body;
        }
        v.set_vec3(real::FORCE, &total.force_body);
        v.set_vec3(real::TORQUE, &total.torque_body);
        Ok(())
    }
}

vifs_units::export_fmi2!(Aerodynamics);
