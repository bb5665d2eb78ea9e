#![allow(non_snake_case)] // the crate is named after its modelIdentifier, as the FMU library must be
//! The FlightController unit: binds `vifs_physics::control` to
//! `modeldescriptions/FlightController.xml`. Every step it updates its estimate from the
//! sensors; once per wingbeat it turns the wingbeat-averaged readings into new wing commands,
//! which the WingActuator takes up at its next wingbeat.

use vifs_physics::Vector3;
use vifs_physics::aero::{CoefficientModel, Planform};
use vifs_physics::body::saved_attitude;
use vifs_physics::control::{
    Commands, Controller, Estimator, InsectModel, LqrWeights, Readings, attitude_from,
};
use vifs_physics::pilot::{Inputs, Pilot, Settings, Truth};
use vifs_units::fmi2::{Interface, Model, Values};
use vifs_units::interfaces::flight_controller::{INTERFACE, boolean, integer, real};

#[derive(Clone)]
pub struct FlightController {
    pilot: Pilot,
}

fn vector(v: &Values, slots: [usize; 3]) -> Vector3<f64> {
    Vector3::new(v.real[slots[0]], v.real[slots[1]], v.real[slots[2]])
}

fn readings(v: &Values) -> Readings {
    Readings {
        gyro: vector(v, [real::GYRO_X, real::GYRO_Y, real::GYRO_Z]),
        accelerometer: vector(
            v,
            [
                real::ACCELEROMETER_X,
                real::ACCELEROMETER_Y,
                real::ACCELEROMETER_Z,
            ],
        ),
        ocelli_roll: v.real[real::OCELLI_ROLL],
        ocelli_pitch: v.real[real::OCELLI_PITCH],
        heading: v.real[real::HEADING],
    }
}

fn inputs(v: &Values) -> Inputs {
    Inputs {
        readings: readings(v),
        eyes: [
            v.real[real::LEFT_EYE_RESPONSE],
            v.real[real::RIGHT_EYE_RESPONSE],
            v.real[real::VENTRAL_EYE_RESPONSE],
        ],
        reference_position_world: vector(
            v,
            [
                real::REFERENCE_POSITION_X,
                real::REFERENCE_POSITION_Y,
                real::REFERENCE_POSITION_Z,
            ],
        ),
        reference_yaw: v.real[real::REFERENCE_YAW],
        reference_speed: v.real[real::REFERENCE_SPEED],
        reference_image_motion: v.real[real::REFERENCE_IMAGE_MOTION],
        reference_ventral_image_motion: v.real[real::REFERENCE_VENTRAL_IMAGE_MOTION],
        truth: Truth {
            attitude: attitude_from(
                v.real[real::QUATERNION_W],
                v.real[real::QUATERNION_X],
                v.real[real::QUATERNION_Y],
                v.real[real::QUATERNION_Z],
            ),
            position_world: vector(v, [real::POSITION_X, real::POSITION_Y, real::POSITION_Z]),
            velocity_world: vector(v, [real::VELOCITY_X, real::VELOCITY_Y, real::VELOCITY_Z]),
        },
    }
}

fn lqr_weights(v: &Values) -> LqrWeights {
    LqrWeights {
        position: v.real[real::LQR_POSITION],
        velocity: v.real[real::LQR_VELOCITY],
        tilt: v.real[real::LQR_TILT],
        angular_velocity: v.real[real::LQR_ANGULAR_VELOCITY],
        stroke: v.real[real::LQR_STROKE],
        split_cycle: v.real[real::LQR_SPLIT_CYCLE],
    }
}

impl Model for FlightController {
    const INTERFACE: &'static Interface = &INTERFACE;

    fn new(v: &Values, start_time: f64) -> Result<Self, String> {
        let r = |s: usize| v.real[s];
        let index = v.integer[integer::MODEL_COEFFICIENT_MODEL];
        let planform = Planform::Beta {
            r1: r(real::MODEL_WING_R1),
            r2: r(real::MODEL_WING_R2),
        };
        planform.validate()?;
        let model = InsectModel {
            mass: r(real::MODEL_MASS),
            inertia: vector(
                v,
                [
                    real::MODEL_INERTIA_XX,
                    real::MODEL_INERTIA_YY,
                    real::MODEL_INERTIA_ZZ,
                ],
            ),
            gravity: r(real::MODEL_GRAVITY),
            air_density: r(real::MODEL_AIR_DENSITY),
            wing_length: r(real::MODEL_WING_LENGTH),
            mean_chord: r(real::MODEL_WING_MEAN_CHORD),
            r2: r(real::MODEL_WING_R2),
            center_of_pressure: planform.moment(3) / planform.moment(2),
            hinge_y: r(real::MODEL_HINGE_Y),
            hinge_z: r(real::MODEL_HINGE_Z),
            planform,
            rotation_axis: r(real::MODEL_WING_ROTATION_AXIS),
            rotation_duration: r(real::MODEL_ROTATION_DURATION),
            stroke_plane_angle: r(real::MODEL_STROKE_PLANE_ANGLE),
            frequency: r(real::WINGBEAT_FREQUENCY),
            angle_of_attack: r(real::WINGBEAT_ANGLE_OF_ATTACK),
            coefficients: CoefficientModel::from_index(index)
                .ok_or_else(|| format!("model.coefficient_model {index} names no model"))?,
        };
        let trim = model.trim_amplitude();
        if !(trim.is_finite() && trim < std::f64::consts::PI) {
            return Err(format!(
                "the modelled insect cannot hover: its trim stroke amplitude would be {:.0} deg",
                trim.to_degrees()
            ));
        }
        let controller = match v.integer[integer::LAW] {
            2 => Controller::with_lqr(model, &lqr_weights(v))
                .map_err(|e| format!("the LQR law has no design for this model: {e}"))?,
            _ => Controller::new(model),
        };
        let settings = Settings {
            tunnel: v.integer[integer::MODE] == 2,
            ground_truth: v.boolean[boolean::USE_GROUND_TRUTH],
            correction_time: r(real::ESTIMATOR_CORRECTION_TIME),
            gyro_time_constant: match r(real::ESTIMATOR_GYRO_BANDWIDTH) {
                0.0 => 0.0,
                bandwidth => 1.0 / (std::f64::consts::TAU * bandwidth),
            },
            half_width: 0.5 * r(real::TUNNEL_WIDTH),
            clearance: r(real::VENTRAL_CLEARANCE),
            crossover: std::f64::consts::TAU * r(real::VENTRAL_CROSSOVER),
            ventral_start: start_time + r(real::VENTRAL_START_TIME),
        };
        let commands = match &controller.lqr {
            Some(lqr) => lqr.model.trim.commands,
            None => Commands {
                amplitude: trim,
                differential_amplitude: 0.0,
                offset: 0.0,
                split_cycle: 0.0,
            },
        };
        Ok(FlightController {
            pilot: Pilot::new(controller, settings, commands, start_time),
        })
    }

    fn calculate_outputs(&mut self, v: &mut Values) -> Result<(), String> {
        let m = &self.pilot.controller.model;
        let c = &self.pilot.commands;
        v.real[real::CMD_FREQUENCY] = m.frequency;
        let wings = [
            (
                real::CMD_LEFT_STROKE_AMPLITUDE,
                real::CMD_LEFT_STROKE_OFFSET,
                real::CMD_LEFT_SPLIT_CYCLE,
                real::CMD_LEFT_ANGLE_OF_ATTACK,
                real::CMD_LEFT_ROTATION_TIMING,
                1.0,
            ),
            (
                real::CMD_RIGHT_STROKE_AMPLITUDE,
                real::CMD_RIGHT_STROKE_OFFSET,
                real::CMD_RIGHT_SPLIT_CYCLE,
                real::CMD_RIGHT_ANGLE_OF_ATTACK,
                real::CMD_RIGHT_ROTATION_TIMING,
                -1.0,
            ),
        ];
        for (amplitude, offset, split, alpha, timing, side) in wings {
            v.real[amplitude] = c.amplitude + side * 0.5 * c.differential_amplitude;
            v.real[offset] = c.offset;
            v.real[split] = side * c.split_cycle;
            v.real[alpha] = m.angle_of_attack;
            v.real[timing] = 0.0;
        }
        let (p, (roll, pitch, yaw)) = match &self.pilot.estimator {
            Some(e) => (e.position_world, e.attitude.euler_angles()),
            None => (
                vector(
                    v,
                    [
                        real::REFERENCE_POSITION_X,
                        real::REFERENCE_POSITION_Y,
                        real::REFERENCE_POSITION_Z,
                    ],
                ),
                (0.0, 0.0, 0.0),
            ),
        };
        for (slot, value) in [
            (real::ESTIMATE_POSITION_X, p.x),
            (real::ESTIMATE_POSITION_Y, p.y),
            (real::ESTIMATE_POSITION_Z, p.z),
            (real::ESTIMATE_ROLL, roll),
            (real::ESTIMATE_PITCH, pitch),
            (real::ESTIMATE_YAW, yaw),
            (real::IMBALANCE, self.pilot.imbalance),
        ] {
            v.real[slot] = value;
        }
        Ok(())
    }

    fn do_step(&mut self, v: &Values, time: f64, step: f64) -> Result<(), String> {
        self.pilot.step(&inputs(v), time, step);
        Ok(())
    }

    fn state(&self) -> Vec<f64> {
        let c = &self.pilot.commands;
        let mut x = vec![
            c.amplitude,
            c.differential_amplitude,
            c.offset,
            c.split_cycle,
            self.pilot.next_update,
            self.pilot.samples,
            self.pilot.imbalance,
            self.pilot.controller.altitude_integral,
            self.pilot.controller.speed_integral,
        ];
        x.extend(self.pilot.gyro_sum.iter());
        x.extend(self.pilot.eye_sum);
        if let Some(e) = &self.pilot.estimator {
            let q = e.attitude.quaternion();
            x.extend([q.w, q.i, q.j, q.k]);
            x.extend(e.velocity_world.iter().chain(e.position_world.iter()));
            let previous = e.previous_gyro;
            x.push(if previous.is_some() { 1.0 } else { 0.0 });
            x.extend(previous.unwrap_or_default().iter());
            x.extend(e.acceleration_bias_world.iter());
            x.push(e.corrections);
        }
        x
    }

    fn set_state(&mut self, x: &[f64]) -> Result<(), String> {
        if x.len() != 15 && x.len() != 33 {
            return Err(format!(
                "flight controller state has {} values, expected 15 or 33",
                x.len()
            ));
        }
        self.pilot.commands = Commands {
            amplitude: x[0],
            differential_amplitude: x[1],
            offset: x[2],
            split_cycle: x[3],
        };
        (
            self.pilot.next_update,
            self.pilot.samples,
            self.pilot.imbalance,
        ) = (x[4], x[5], x[6]);
        (
            self.pilot.controller.altitude_integral,
            self.pilot.controller.speed_integral,
        ) = (x[7], x[8]);
        self.pilot.gyro_sum = Vector3::new(x[9], x[10], x[11]);
        self.pilot.eye_sum = [x[12], x[13], x[14]];
        let estimator = |x: &[f64]| -> Result<Estimator, String> {
            Ok(Estimator {
                attitude: saved_attitude(x[15], x[16], x[17], x[18])?,
                velocity_world: Vector3::new(x[19], x[20], x[21]),
                position_world: Vector3::new(x[22], x[23], x[24]),
                correction: self.pilot.settings.correction_time,
                corrections: x[32],
                gyro_time_constant: self.pilot.settings.gyro_time_constant,
                previous_gyro: match x[25] {
                    0.0 => None,
                    1.0 => Some(Vector3::new(x[26], x[27], x[28])),
                    flag => return Err(format!("previous-gyro flag {flag} is not 0 or 1")),
                },
                acceleration_bias_world: Vector3::new(x[29], x[30], x[31]),
            })
        };
        self.pilot.estimator = (x.len() == 33).then(|| estimator(x)).transpose()?;
        Ok(())
    }
}

vifs_units::export_fmi2!(FlightController);
