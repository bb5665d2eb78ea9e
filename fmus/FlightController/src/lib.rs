#![allow(non_snake_case)] // the crate is named after its modelIdentifier, as the FMU library must be
//! The FlightController unit: binds `vifs_physics::control` to
//! `modeldescriptions/FlightController.xml`. Every step it updates its estimate from the
//! sensors; once per wingbeat it turns the wingbeat-averaged readings into new wing commands,
//! which the WingActuator takes up at its next wingbeat.

use vifs_physics::Vector3;
use vifs_physics::aero::{CoefficientModel, Planform};
use vifs_physics::control::{Controller, Estimator, InsectModel, LqrWeights, Readings};
use vifs_physics::ground_flow::FloorEye;
use vifs_physics::nalgebra::UnitQuaternion;
use vifs_physics::parameters::Prefixed;
use vifs_physics::pilot::{Inputs, Pilot, Settings, Truth};
use vifs_physics::policy::{LinearPolicy, OBSERVATIONS};
use vifs_physics::thorax::Thorax;
use vifs_units::fmi2::{Interface, Model, StateCursor, StateVisitor, Values, from_parameters};
use vifs_units::interfaces::flight_controller::{INTERFACE, boolean, integer, real, real::sides};

/// The slowest gyro lag the estimator inverts [Hz] (a time constant of 160 s): inverting it
/// multiplies a reading's change by 1/(2 pi f dt), 1.6e6 at a 0.1 ms step, and by so much more
/// below that at 1e-155 Hz the estimate overflows to NaN; a gyro that slow measures no wingbeat.
const MIN_GYRO_BANDWIDTH: f64 = 1e-3;

#[derive(Clone)]
pub struct FlightController {
    pilot: Pilot,
    /// The slots of the outputs `policy.observation.*`, in the order of [`OBSERVATIONS`].
    observation_slots: [usize; OBSERVATIONS.len()],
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

/// The inputs of a step; the true state only for a pilot flying on it.
fn inputs(v: &Values, ground_truth: bool) -> Inputs {
    Inputs {
        readings: readings(v),
        eyes: [
            v.real[real::LEFT_EYE_RESPONSE],
            v.real[real::RIGHT_EYE_RESPONSE],
            v.real[real::VENTRAL_EYE_RESPONSE],
        ],
        ventral_across: v.real[real::VENTRAL_EYE_ACROSS_RESPONSE],
        ventral_contraction: v.real[real::VENTRAL_EYE_CONTRACTION],
        reference_position_world: v.vec3(real::REFERENCE_POSITION),
        reference_yaw: v.real[real::REFERENCE_YAW],
        reference_speed: v.real[real::REFERENCE_SPEED],
        reference_image_motion: v.real[real::REFERENCE_IMAGE_MOTION],
        truth: ground_truth.then(|| Truth {
            attitude: v.attitude(real::QUATERNION),
            position_world: v.vec3(real::POSITION),
            velocity_world: v.vec3(real::VELOCITY),
        }),
    }
}

/// The controller's model of the ventral eye over the floor, for the hover's position hold.
fn floor_eye(v: &Values) -> FloorEye {
    FloorEye {
        period: v.real[real::FLOOR_GRATING_PERIOD],
        contrast: v.real[real::FLOOR_GRATING_CONTRAST],
        mean_luminance: v.real[real::FLOOR_GRATING_MEAN_LUMINANCE],
        detectors: v.integer[integer::EYE_DETECTORS] as usize,
        spacing: v.real[real::EYE_SPACING],
        acceptance: v.real[real::EYE_ACCEPTANCE],
        delay: v.real[real::EYE_DELAY],
        floor_height: v.real[real::FLOOR_HEIGHT],
        stabilization_time: v.real[real::MODEL_HEAD_STABILIZATION_TIME],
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

/// The controller's model of the insect it flies: its parameters `model.*` (not the body's)
/// and the wingbeat it commands.
fn insect_model(v: &Values) -> Result<InsectModel, String> {
    let r = v.reals();
    let index = v.integer[integer::MODEL_COEFFICIENT_MODEL];
    let planform = Planform::Beta {
        r1: r(real::MODEL_WING_R1),
        r2: r(real::MODEL_WING_R2),
    };
    planform.validate()?;
    Ok(InsectModel {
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
        hinge_z: r(real::MODEL_HINGE_Z),
        planform,
        rotation_axis: r(real::MODEL_WING_ROTATION_AXIS),
        rotation_duration: r(real::MODEL_ROTATION_DURATION),
        stroke_plane_angle: r(real::MODEL_STROKE_PLANE_ANGLE),
        frequency: r(real::WINGBEAT_FREQUENCY),
        angle_of_attack: r(real::WINGBEAT_ANGLE_OF_ATTACK),
        coefficients: CoefficientModel::from_index(index)
            .ok_or_else(|| format!("model.coefficient_model {index} names no model"))?,
        drive: match v.integer[integer::MODEL_DRIVE] {
            2 => Some(
                Thorax::from_parameters(&Prefixed("model.", &INTERFACE.named(v)))
                    .map_err(|e| format!("model.drive = 2: {e}"))?,
            ),
            _ => None,
        },
    })
}

/// The controller of the law `law`, designed for the modelled insect: of the parameters alone
/// (the design, a trim and a linearisation, is the costly part of a build).
fn controller(v: &Values) -> Result<Controller, String> {
    let model = insect_model(v)?;
    let (trim, largest) = (model.trim_amplitude(), model.largest_amplitude());
    if !(trim.is_finite() && trim <= largest) {
        return Err(format!(
            "the modelled insect cannot hover: its trim stroke amplitude would be {:.0} deg, more than the {:.0} deg its wings can fly",
            trim.to_degrees(),
            largest.to_degrees()
        ));
    }
    match v.integer[integer::LAW] {
        2 => Controller::with_lqr(model, &lqr_weights(v))
            .map_err(|e| format!("the LQR law has no design for this model: {e}")),
        3 => Ok(Controller::with_policy(
            model,
            LinearPolicy::from_parameters(&INTERFACE.named(v))?,
        )),
        _ => Controller::with_velocity_moment(model)
            .map_err(|e| format!("the PD law has no linear model of this insect: {e}")),
    }
}

impl Model for FlightController {
    const INTERFACE: &'static Interface = &INTERFACE;
    const STATE_LAYOUT: u32 = 5;

    fn new(v: &Values, start_time: f64) -> Result<Self, String> {
        let r = v.reals();
        let bandwidth = r(real::ESTIMATOR_GYRO_BANDWIDTH);
        if bandwidth > 0.0 && bandwidth < MIN_GYRO_BANDWIDTH {
            return Err(format!(
                "estimator.gyro_bandwidth {bandwidth:?} Hz: 0 (no lag to invert) or at least {MIN_GYRO_BANDWIDTH:?} Hz (inverting a slower lag multiplies the reading's changes by more than the steps can carry)"
            ));
        }
        let controller = from_parameters(&INTERFACE, v, controller)?;
        let settings = Settings {
            tunnel: v.integer[integer::MODE] == 2,
            ground_truth: v.boolean[boolean::USE_GROUND_TRUTH],
            correction_time: r(real::ESTIMATOR_CORRECTION_TIME),
            gyro_time_constant: match r(real::ESTIMATOR_GYRO_BANDWIDTH) {
                0.0 => 0.0,
                bandwidth => 1.0 / (std::f64::consts::TAU * bandwidth),
            },
            half_width: 0.5 * r(real::TUNNEL_WIDTH),
            ventral: v.boolean[boolean::VENTRAL_ENABLED],
            head_pitch: r(real::MODEL_HEAD_PITCH),
            clearance: r(real::VENTRAL_CLEARANCE),
            crossover: match r(real::VENTRAL_CROSSOVER) {
                0.0 => None,
                hertz => Some(std::f64::consts::TAU * hertz),
            },
            ventral_start: start_time + r(real::VENTRAL_START_TIME),
            // the scale learned over twice as long as the eyes' onset took: past the swing of a
            // gust, whose sideways motion moves the lateral eyes' mean response
            ventral_calibration: 2.0 * r(real::VENTRAL_START_TIME),
            head_stabilization_time: r(real::MODEL_HEAD_STABILIZATION_TIME),
            floor_eye: v.boolean[boolean::GROUND_ENABLED].then(|| floor_eye(v)),
        };
        let commands = match &controller.lqr {
            Some(lqr) => lqr.model.trim.commands,
            None => controller.policy_trim(),
        };
        let mut observation_slots = [0; OBSERVATIONS.len()];
        for (slot, o) in observation_slots.iter_mut().zip(OBSERVATIONS) {
            let name = format!("policy.observation.{o}");
            *slot = (INTERFACE.variables.iter().find(|v| v.name == name))
                .ok_or_else(|| format!("the interface has no output {name}"))?
                .slot;
        }
        Ok(FlightController {
            pilot: Pilot::new(controller, settings, commands, start_time),
            observation_slots,
        })
    }

    fn calculate_outputs(&mut self, v: &mut Values) -> Result<(), String> {
        let m = &self.pilot.controller.model;
        let c = &self.pilot.commands;
        v.real[real::CMD_FREQUENCY] = m.frequency;
        for (w, side) in [1.0, -1.0].into_iter().enumerate() {
            v.real[sides::CMD_STROKE_AMPLITUDE[w]] =
                c.amplitude + side * 0.5 * c.differential_amplitude;
            v.real[sides::CMD_STROKE_OFFSET[w]] = c.offset;
            v.real[sides::CMD_SPLIT_CYCLE[w]] = side * c.split_cycle;
            v.real[sides::CMD_ANGLE_OF_ATTACK[w]] = m.angle_of_attack;
            v.real[sides::CMD_ROTATION_TIMING[w]] = 0.0;
        }
        let (p, [roll, pitch, yaw]) = match &self.pilot.estimator {
            Some(e) => (e.position_world, e.angles.into()),
            None => (v.vec3(real::REFERENCE_POSITION), [0.0; 3]),
        };
        v.set_vec3(real::ESTIMATE_POSITION, &p);
        for (slot, value) in [
            (real::ESTIMATE_ROLL, roll),
            (real::ESTIMATE_PITCH, pitch),
            (real::ESTIMATE_YAW, yaw),
            (real::IMBALANCE, self.pilot.imbalance),
        ] {
            v.real[slot] = value;
        }
        for (&slot, &x) in self.observation_slots.iter().zip(&self.pilot.observation) {
            v.real[slot] = x;
        }
        Ok(())
    }

    fn do_step(&mut self, v: &Values, time: f64, step: f64) -> Result<(), String> {
        let ground_truth = self.pilot.settings.ground_truth;
        self.pilot.step(&inputs(v, ground_truth), time, step);
        Ok(())
    }

    fn state(&mut self, c: &mut StateCursor) -> Result<(), String> {
        let commands = &mut self.pilot.commands;
        c.field(&mut commands.amplitude)?;
        c.field(&mut commands.differential_amplitude)?;
        c.field(&mut commands.offset)?;
        c.field(&mut commands.split_cycle)?;
        c.field(&mut self.pilot.next_update)?;
        c.field(&mut self.pilot.imbalance)?;
        c.field(&mut self.pilot.controller.altitude_integral)?;
        c.field(&mut self.pilot.controller.speed_integral)?;
        self.pilot.mean.state(c)?;
        let s = self.pilot.settings;
        let unstarted = || Estimator::at_rest(s.correction_time, s.gyro_time_constant);
        c.option(&mut self.pilot.estimator, unstarted, |c, e| {
            c.unit_quaternion(&mut e.attitude)?;
            c.vec3(&mut e.angles)?;
            c.vec3(&mut e.velocity_world)?;
            c.vec3(&mut e.position_world)?;
            c.option(&mut e.previous_gyro, Vector3::zeros, |c, g| c.vec3(g))?;
            c.vec3(&mut e.acceleration_bias_world)?;
            c.field(&mut e.corrections)?;
            if !c.restoring() {
                return Ok(());
            }
            let [roll, pitch, yaw] = e.angles.into();
            let apart = UnitQuaternion::from_euler_angles(roll, pitch, yaw).angle_to(&e.attitude);
            if apart > 1e-6 {
                return Err(format!(
                    "model state has estimated angles {roll}, {pitch}, {yaw} rad {apart:.1e} rad away from its attitude"
                ));
            }
            Ok(())
        })?;
        self.pilot.ventral_scale.state(c)?;
        c.option(&mut self.pilot.gaze, UnitQuaternion::identity, |c, q| {
            c.unit_quaternion(q)
        })?;
        self.pilot.ground.state(c)?;
        c.fields(self.pilot.observation.as_mut_slice())
    }
}

vifs_units::export_fmi2!(FlightController);
