//! The MFI, the Calliphora-like target insect of VIFS (Deng, Schenato, Wu & Sastry 2006;
//! docs/physics.md, Parameter sets), ready-made for tests, benchmarks and examples: the units'
//! start values (modeldescriptions/*.xml, read through [`crate::defaults`]), which are the MFI's;
//! `ssp/MFI.ssv` gives each one's source.

use nalgebra::{Matrix3, UnitQuaternion, Vector3};

use crate::aero::{AeroOptions, BladeElementModel, CoefficientModel, Planform, WingGeometry};
use crate::body::{BodyDamping, BodyState, RigidBody};
use crate::control::InsectModel;
use crate::defaults::{aerodynamics, body_dynamics, flight_controller, wind, wing_actuator};
use crate::flight::OpenLoopFlight;
use crate::wingbeat::{WingCommand, WingbeatCommand};

pub const MASS: f64 = body_dynamics::MASS;
pub const WING_LENGTH: f64 = aerodynamics::WING_LENGTH;
pub const MEAN_CHORD: f64 = aerodynamics::WING_MEAN_CHORD;
pub const AIR_DENSITY: f64 = aerodynamics::AIR_DENSITY;
pub const FREQUENCY: f64 = wing_actuator::CMD_FREQUENCY;
/// The Aerodynamics unit's planform (its `wing.planform` 1: the beta distribution).
pub const PLANFORM: Planform = Planform::Beta {
    r1: aerodynamics::WING_R1,
    r2: aerodynamics::WING_R2,
};
/// Blade elements per wing.
pub const STRIPS: usize = aerodynamics::STRIPS as usize;

pub fn inertia() -> Vector3<f64> {
    use body_dynamics::{INERTIA_XX, INERTIA_YY, INERTIA_ZZ};
    Vector3::new(INERTIA_XX, INERTIA_YY, INERTIA_ZZ)
}

pub fn hinge() -> Vector3<f64> {
    use aerodynamics::{HINGE_X, HINGE_Y, HINGE_Z};
    Vector3::new(HINGE_X, HINGE_Y, HINGE_Z)
}

/// Both wings, with the Aerodynamics unit's geometry and options.
pub fn wings(strips: usize) -> BladeElementModel {
    BladeElementModel::new(
        AIR_DENSITY,
        wing_geometry(),
        AeroOptions::unit_defaults(strips),
    )
    .expect("valid MFI wings")
}

/// The MFI's wing: quarter-chord rotation axis, horizontal stroke plane.
pub fn wing_geometry() -> WingGeometry {
    WingGeometry {
        length: WING_LENGTH,
        mean_chord: MEAN_CHORD,
        planform: PLANFORM,
        rotation_axis: aerodynamics::WING_ROTATION_AXIS,
        hinge_left_body: hinge(),
        stroke_plane_angle: aerodynamics::STROKE_PLANE_ANGLE,
    }
}

pub fn damping() -> BodyDamping {
    use body_dynamics::{DAMPING_COEFFICIENT, SHAPE_L1, SHAPE_LENGTH, SHAPE_RADIUS};
    BodyDamping {
        coefficient: DAMPING_COEFFICIENT,
        air_density: body_dynamics::AIR_DENSITY,
        length: SHAPE_LENGTH,
        radius: SHAPE_RADIUS,
        l1: SHAPE_L1,
    }
}

pub fn body() -> RigidBody {
    RigidBody::new(
        MASS,
        Matrix3::from_diagonal(&inertia()),
        body_dynamics::GRAVITY,
        damping(),
    )
    .expect("valid MFI body")
}

/// The BodyDynamics unit's initial state.
pub fn at_rest() -> BodyState {
    use body_dynamics::*;
    BodyState {
        position_world: Vector3::new(INITIAL_POSITION_X, INITIAL_POSITION_Y, INITIAL_POSITION_Z),
        velocity_body: Vector3::new(INITIAL_VELOCITY_X, INITIAL_VELOCITY_Y, INITIAL_VELOCITY_Z),
        attitude: UnitQuaternion::from_euler_angles(INITIAL_ROLL, INITIAL_PITCH, INITIAL_YAW),
        angular_velocity_body: Vector3::new(
            INITIAL_ANGULAR_VELOCITY_X,
            INITIAL_ANGULAR_VELOCITY_Y,
            INITIAL_ANGULAR_VELOCITY_Z,
        ),
    }
}

/// The flight controller's model of the MFI.
pub fn insect_model() -> InsectModel {
    use flight_controller::*;
    let planform = Planform::Beta {
        r1: MODEL_WING_R1,
        r2: MODEL_WING_R2,
    };
    InsectModel {
        mass: MODEL_MASS,
        inertia: Vector3::new(MODEL_INERTIA_XX, MODEL_INERTIA_YY, MODEL_INERTIA_ZZ),
        gravity: MODEL_GRAVITY,
        air_density: MODEL_AIR_DENSITY,
        wing_length: MODEL_WING_LENGTH,
        mean_chord: MODEL_WING_MEAN_CHORD,
        r2: MODEL_WING_R2,
        center_of_pressure: planform.moment(3) / planform.moment(2),
        hinge_y: MODEL_HINGE_Y,
        hinge_z: MODEL_HINGE_Z,
        planform,
        rotation_axis: MODEL_WING_ROTATION_AXIS,
        rotation_duration: MODEL_ROTATION_DURATION,
        stroke_plane_angle: MODEL_STROKE_PLANE_ANGLE,
        frequency: WINGBEAT_FREQUENCY,
        angle_of_attack: WINGBEAT_ANGLE_OF_ATTACK,
        coefficients: CoefficientModel::from_index(MODEL_COEFFICIENT_MODEL)
            .expect("a coefficient model"),
        // the unit's `model.drive` 1: no drive model
        drive: None,
    }
}

/// The wingbeat of the WingActuator's defaults: 150 Hz, 120 deg stroke, 45 deg angle of attack,
/// symmetric, rotations at the reversals.
pub fn command() -> WingbeatCommand {
    use wing_actuator::*;
    WingbeatCommand {
        frequency: CMD_FREQUENCY,
        wings: [
            WingCommand {
                stroke_amplitude: CMD_LEFT_STROKE_AMPLITUDE,
                stroke_offset: CMD_LEFT_STROKE_OFFSET,
                split_cycle: CMD_LEFT_SPLIT_CYCLE,
                angle_of_attack: CMD_LEFT_ANGLE_OF_ATTACK,
                rotation_timing: CMD_LEFT_ROTATION_TIMING,
            },
            WingCommand {
                stroke_amplitude: CMD_RIGHT_STROKE_AMPLITUDE,
                stroke_offset: CMD_RIGHT_STROKE_OFFSET,
                split_cycle: CMD_RIGHT_SPLIT_CYCLE,
                angle_of_attack: CMD_RIGHT_ANGLE_OF_ATTACK,
                rotation_timing: CMD_RIGHT_ROTATION_TIMING,
            },
        ],
    }
}

/// The free_flight system with the units' defaults (rotations of a fifth of a cycle), in the
/// Wind unit's steady air (still; its default gust is no system's).
pub fn free_flight() -> OpenLoopFlight {
    OpenLoopFlight {
        wings: wings(STRIPS),
        body: body(),
        command: command(),
        rotation_duration: wing_actuator::ROTATION_DURATION,
        wind_world: Vector3::new(wind::STEADY_X, wind::STEADY_Y, wind::STEADY_Z),
    }
}
