#![allow(non_snake_case)] // the crate is named after its modelIdentifier, as the FMU library must be
//! The FlightController unit: binds `vifs_physics::control` to
//! `modeldescriptions/FlightController.xml`. Every step it updates its estimate from the
//! sensors; once per wingbeat it turns the wingbeat-averaged readings into new wing commands,
//! which the WingActuator takes up at its next wingbeat.

use vifs_physics::Vector3;
use vifs_physics::aero::{CoefficientModel, Planform};
use vifs_physics::control::{
    Commands, Controller, Estimator, InsectModel, Readings, Reference, attitude_from,
    ventral_height,
};
use vifs_physics::nalgebra::UnitQuaternion;
use vifs_units::fmi2::{Interface, Model, StateCursor, Values};
use vifs_units::interfaces::flight_controller::{INTERFACE, boolean, integer, real, real::sides};

#[derive(Clone)]
pub struct FlightController {
    controller: Controller,
    estimator: Option<Estimator>,
    commands: Commands,
    tunnel: bool,
    ground_truth: bool,
    correction_time: f64,
    gyro_time_constant: f64,
    half_width: f64,
    clearance: f64,
    /// The ventral height correction's crossover [rad/s] and the time it starts.
    crossover: f64,
    ventral_start: f64,
    next_update: f64,
    /// Sums over the current wingbeat: gyro, eyes (|left|, |right|, ventral), sample count.
    gyro_sum: Vector3<f64>,
    eye_sum: [f64; 3],
    samples: f64,
    imbalance: f64,
}

fn readings(v: &Values) -> Readings {
    Readings {
        gyro: v.vec3(real::GYRO),
        accelerometer: v.vec3(real::ACCELEROMETER),
        ocelli_roll: v.real[real::OCELLI_ROLL],
        ocelli_pitch: v.real[real::OCELLI_PITCH],
        heading: v.real[real::HEADING],
    }
}

fn true_attitude(v: &Values) -> UnitQuaternion<f64> {
    let q = v.quaternion(real::QUATERNION);
    attitude_from(q.w, q.i, q.j, q.k)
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
            inertia: Vector3::new(
                r(real::MODEL_INERTIA_XX),
                r(real::MODEL_INERTIA_YY),
                r(real::MODEL_INERTIA_ZZ),
            ),
            gravity: r(real::MODEL_GRAVITY),
            air_density: r(real::MODEL_AIR_DENSITY),
            wing_length: r(real::MODEL_WING_LENGTH),
            mean_chord: r(real::MODEL_WING_MEAN_CHORD),
            r2: r(real::MODEL_WING_R2),
            center_of_pressure: planform.moment(3) / planform.moment(2),
            hinge_y: r(real::MODEL_HINGE_Y),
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
        Ok(FlightController {
            controller: Controller::new(model),
            estimator: None,
            commands: Commands {
                amplitude: trim,
                differential_amplitude: 0.0,
                offset: 0.0,
                split_cycle: 0.0,
            },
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
            next_update: start_time + 1.0 / model.frequency,
            gyro_sum: Vector3::zeros(),
            eye_sum: [0.0; 3],
            samples: 0.0,
            imbalance: 0.0,
        })
    }

    fn calculate_outputs(&mut self, v: &mut Values) -> Result<(), String> {
        let m = &self.controller.model;
        let c = &self.commands;
        v.real[real::CMD_FREQUENCY] = m.frequency;
        for (w, side) in [1.0, -1.0].into_iter().enumerate() {
            v.real[sides::CMD_STROKE_AMPLITUDE[w]] =
                c.amplitude + side * 0.5 * c.differential_amplitude;
            v.real[sides::CMD_STROKE_OFFSET[w]] = c.offset;
            v.real[sides::CMD_SPLIT_CYCLE[w]] = side * c.split_cycle;
            v.real[sides::CMD_ANGLE_OF_ATTACK[w]] = m.angle_of_attack;
            v.real[sides::CMD_ROTATION_TIMING[w]] = 0.0;
        }
        let (p, (roll, pitch, yaw)) = match &self.estimator {
            Some(e) => (e.position_world, e.attitude.euler_angles()),
            None => (v.vec3(real::REFERENCE_POSITION), (0.0, 0.0, 0.0)),
        };
        v.set_vec3(real::ESTIMATE_POSITION, &p);
        for (slot, value) in [
            (real::ESTIMATE_ROLL, roll),
            (real::ESTIMATE_PITCH, pitch),
            (real::ESTIMATE_YAW, yaw),
            (real::IMBALANCE, self.imbalance),
        ] {
            v.real[slot] = value;
        }
        Ok(())
    }

    fn do_step(&mut self, v: &Values, time: f64, step: f64) -> Result<(), String> {
        let r = readings(v);
        let gravity = self.controller.model.gravity;
        let reference_position = v.vec3(real::REFERENCE_POSITION);
        let (correction_time, gyro_time_constant) = (self.correction_time, self.gyro_time_constant);
        // the estimate starts where the insect is told it is, with the attitude its sensors read,
        // at rest in hover and at the reference speed in the tunnel (it is launched at cruise)
        let initial_speed = if self.tunnel {
            v.real[real::REFERENCE_SPEED]
        } else {
            0.0
        };
        let e = self.estimator.get_or_insert_with(|| Estimator {
            attitude: UnitQuaternion::from_euler_angles(r.ocelli_roll, r.ocelli_pitch, r.heading),
            velocity_world: Vector3::new(initial_speed, 0.0, 0.0),
            position_world: reference_position,
            correction: correction_time,
            corrections: 0.0,
            gyro_time_constant,
            previous_gyro: None,
            acceleration_bias_world: Vector3::zeros(),
        });
        if self.ground_truth {
            e.attitude = true_attitude(v);
            e.position_world = v.vec3(real::POSITION);
            e.velocity_world = v.vec3(real::VELOCITY);
        } else {
            e.step(&r, gravity, step);
        }
        self.gyro_sum += r.gyro;
        self.eye_sum[0] += v.real[real::LEFT_EYE_RESPONSE].abs();
        self.eye_sum[1] += v.real[real::RIGHT_EYE_RESPONSE].abs();
        self.eye_sum[2] += v.real[real::VENTRAL_EYE_RESPONSE];
        self.samples += 1.0;
        // Update in the last step before the wingbeat boundary: a Gauss-Seidel master hands the new
        // commands to the WingActuator for its step across the boundary, where it takes them up.
        if time + 2.0 * step >= self.next_update - 1e-12 {
            let period = 1.0 / self.controller.model.frequency;
            let [left, right, ventral] = self.eye_sum.map(|x| x / self.samples);
            self.imbalance = if left + right > 0.0 {
                (left - right) / (left + right)
            } else {
                0.0
            };
            let mut reference = Reference {
                position_world: reference_position,
                yaw: v.real[real::REFERENCE_YAW],
                speed: None,
            };
            if self.tunnel {
                let speed = v.real[real::REFERENCE_SPEED];
                let image_motion = v.real[real::REFERENCE_IMAGE_MOTION];
                // Srinivasan: hold the mean image motion; the response grows with speed below its peak
                reference.speed = Some(if image_motion > 0.0 {
                    e.velocity_world.x
                        + speed * (image_motion - 0.5 * (left + right)) / image_motion
                } else {
                    speed
                });
                // centre on the midline (y = 0): the nearer wall's response is the smaller, so the
                // eyes read the offset as -imbalance half-widths, fused with the accelerometer
                reference.position_world.y = 0.0;
                if !self.ground_truth {
                    let crossover = self.controller.gains.eye_crossover;
                    e.correct_position(1, -self.half_width * self.imbalance, crossover, period);
                }
                let setpoint = v.real[real::REFERENCE_VENTRAL_IMAGE_MOTION];
                if setpoint > 0.0 && time >= self.ventral_start && !self.ground_truth {
                    let z = ventral_height(ventral, setpoint, self.clearance, reference_position.z);
                    e.correct_position(2, z, self.crossover, period);
                }
            }
            let rate = self.gyro_sum / self.samples;
            self.commands = self.controller.update(e, &rate, &reference, period);
            self.gyro_sum = Vector3::zeros();
            self.eye_sum = [0.0; 3];
            self.samples = 0.0;
            self.next_update += period;
        }
        Ok(())
    }

    fn state(&mut self, c: &mut StateCursor) -> Result<(), String> {
        let commands = &mut self.commands;
        c.field(&mut commands.amplitude)?;
        c.field(&mut commands.differential_amplitude)?;
        c.field(&mut commands.offset)?;
        c.field(&mut commands.split_cycle)?;
        c.field(&mut self.next_update)?;
        c.field(&mut self.samples)?;
        c.field(&mut self.imbalance)?;
        c.field(&mut self.controller.altitude_integral)?;
        c.field(&mut self.controller.speed_integral)?;
        c.vec3(&mut self.gyro_sum)?;
        c.fields(&mut self.eye_sum)?;
        let (correction, gyro_time_constant) = (self.correction_time, self.gyro_time_constant);
        let unstarted = || Estimator {
            attitude: UnitQuaternion::identity(),
            velocity_world: Vector3::zeros(),
            position_world: Vector3::zeros(),
            correction,
            corrections: 0.0,
            gyro_time_constant,
            previous_gyro: None,
            acceleration_bias_world: Vector3::zeros(),
        };
        c.option(&mut self.estimator, unstarted, |c, e| {
            c.unit_quaternion(&mut e.attitude)?;
            c.vec3(&mut e.velocity_world)?;
            c.vec3(&mut e.position_world)?;
            c.option(&mut e.previous_gyro, Vector3::zeros, |c, g| c.vec3(g))?;
            c.vec3(&mut e.acceleration_bias_world)?;
            c.field(&mut e.corrections)
        })
    }
}

vifs_units::export_fmi2!(FlightController);
