//! Flight control in the VIFS lineage (docs/physics.md, Control): the wing motion is a few
//! parameters per wingbeat; averaged over a wingbeat the insect is a time-invariant system, and the
//! controller reschedules the parameters once per wingbeat by proportional-derivative output
//! feedback on that averaged, linearised model, with gains computed from the insect's parameters,
//! or by the linear-quadratic regulator of its linearisation ([`Lqr`]).
//!
//! **From forces and torques to wing commands** (wingbeat averages, quasi-steady, alpha fixed at
//! mid-stroke; `A` peak-to-peak stroke, `f` frequency):
//! - thrust: each wing lifts `1/2 rho C_L S R^2 r2^2 <phi_dot^2>` with `S = R c` and
//!   `<phi_dot^2> = (pi f A)^2 / 2`, so both wings give `F = k_T A^2`, `k_T = rho C_L c R^3 r2^2 pi^2 f^2 / 2`;
//! - roll (x): amplitudes `A +- dA/2` on the left/right wing change each lift by `+-k_T A dA / 2`
//!   at the lateral arm `y_cp` (hinge plus the spanwise centre of pressure `R r3^3 / r2^2`), so
//!   `tau_x = k_T A y_cp dA` (positive: right wing down);
//! - pitch (y): a stroke offset `phi0` moves the lift forward by `r_cp sin(phi0)`, so
//!   `tau_y = -F r_cp sin(phi0)` (a forward offset raises the nose; positive pitch is nose down);
//! - yaw (z): a split cycle `s` makes the forward stroke faster; the wing's mean drag becomes
//!   `k_D (pi f A)^2 s / (2 (1 - s^2)) ~ k_D (pi f A)^2 s / 2` backward, `k_D = rho C_D c R^3 r2^2 / 2`;
//!   opposite split cycles on the two wings (left `+s`, right `-s`) give `tau_z = y_cp k_D (pi f A)^2 s`.

use nalgebra::{UnitQuaternion, Vector3};

use crate::aero::{AeroOptions, BladeElementModel, CoefficientModel, Planform, WingGeometry};
use crate::body::{BodyDamping, BodyState, RigidBody};
use crate::linearize::{
    FlappingInsect, LinearModel, STATES, StateVector, Trim, commands, inputs, state_vector,
};
use crate::lqr;
use crate::policy::LinearPolicy;
use crate::thorax::Thorax;
use crate::vision::LowPass;
use crate::wingbeat::{WingCommand, WingbeatCommand};

/// What the controller knows of the insect: its wingbeat-averaged model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InsectModel {
    pub mass: f64,
    /// Principal moments of inertia (body axes) [kg m^2].
    pub inertia: Vector3<f64>,
    pub gravity: f64,
    pub air_density: f64,
    pub wing_length: f64,
    pub mean_chord: f64,
    pub r2: f64,
    /// Spanwise centre of pressure over R: r3^3 / r2^2.
    pub center_of_pressure: f64,
    pub hinge_y: f64,
    /// Height of the hinges above the centre of mass [m] (for the linear model of the LQR law).
    pub hinge_z: f64,
    /// The wing's planform (for the linear model; `r2` and `center_of_pressure` are its moments).
    pub planform: Planform,
    /// Rotation axis behind the leading edge over the chord, and the fraction of a wingbeat a
    /// wing rotation takes (for the linear model).
    pub rotation_axis: f64,
    pub rotation_duration: f64,
    /// Stroke-plane tilt relative to the body: the body is held at minus this pitch, so the
    /// stroke plane (and the mean lift) is level in hover.
    pub stroke_plane_angle: f64,
    pub frequency: f64,
    pub angle_of_attack: f64,
    pub coefficients: CoefficientModel,
    /// The electromechanical wing drive, whose voltage limit bounds the amplitude, stroke offset
    /// and split cycle the controller commands ([`InsectModel::limited`]); `None`: the
    /// kinematic wings, bounded by fixed limits.
    pub drive: Option<Thorax>,
}

/// Mean force and torques the controller asks of the wings, body frame.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Demand {
    pub thrust: f64,
    pub torque: Vector3<f64>,
}

/// The wing commands of one wingbeat (both wings; frequency fixed).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Commands {
    pub amplitude: f64,
    pub differential_amplitude: f64,
    pub offset: f64,
    pub split_cycle: f64,
}

impl InsectModel {
    fn area_moment(&self) -> f64 {
        self.air_density * self.mean_chord * self.wing_length.powi(3) * self.r2 * self.r2
    }

    /// `F = k_T A^2` for both wings.
    pub fn thrust_coefficient(&self) -> f64 {
        let (c_l, _) = self.coefficients.lift_drag(self.angle_of_attack);
        c_l * self.area_moment() * (std::f64::consts::PI * self.frequency).powi(2) / 2.0
    }

    fn drag_coefficient(&self) -> f64 {
        self.coefficients.lift_drag(self.angle_of_attack).1 * self.area_moment() / 2.0
    }

    fn lateral_arm(&self) -> f64 {
        self.hinge_y + self.center_of_pressure * self.wing_length
    }

    /// The stroke amplitude whose mean lift carries the weight.
    pub fn trim_amplitude(&self) -> f64 {
        (self.mass * self.gravity / self.thrust_coefficient()).sqrt()
    }

    /// Inverts the map of the module docs, within the actuator's limits.
    pub fn commands(&self, demand: &Demand) -> Commands {
        let k_t = self.thrust_coefficient();
        let amplitude = self.limited_amplitude((demand.thrust.max(0.0) / k_t).sqrt());
        let thrust = k_t * amplitude * amplitude;
        let arm = self.lateral_arm();
        let differential_amplitude = demand.torque.x / (k_t * amplitude * arm);
        let offset = (-demand.torque.y / (thrust * self.center_of_pressure * self.wing_length))
            .clamp(-0.5, 0.5)
            .asin();
        let yaw_gain = arm
            * self.drag_coefficient()
            * (std::f64::consts::PI * self.frequency * amplitude).powi(2);
        self.limited(Commands {
            amplitude,
            differential_amplitude,
            offset,
            split_cycle: demand.torque.z / yaw_gain,
        })
    }

    /// The torques (stroke-plane axes) the map of the module docs gives for `c`: the inverse of
    /// [`InsectModel::commands`] within the limits.
    pub fn torque(&self, c: &Commands) -> Vector3<f64> {
        let k_t = self.thrust_coefficient();
        let arm = self.lateral_arm();
        let thrust = k_t * c.amplitude * c.amplitude;
        let yaw_gain = arm
            * self.drag_coefficient()
            * (std::f64::consts::PI * self.frequency * c.amplitude).powi(2);
        Vector3::new(
            k_t * c.amplitude * arm * c.differential_amplitude,
            -thrust * self.center_of_pressure * self.wing_length * c.offset.sin(),
            yaw_gain * c.split_cycle,
        )
    }

    /// The largest stroke amplitude the wings fly: 162 deg, or less where the drive's voltage
    /// allows less. An insect whose trim needs more cannot hover.
    pub fn largest_amplitude(&self) -> f64 {
        let ceiling = std::f64::consts::PI * 0.9;
        match &self.drive {
            Some(drive) => drive.amplitude_limit(self.frequency, ceiling),
            None => ceiling,
        }
    }

    fn limited_amplitude(&self, amplitude: f64) -> f64 {
        let largest = self.largest_amplitude();
        amplitude.clamp((0.3 * self.trim_amplitude()).min(largest), largest)
    }

    /// The largest tilt of the lift the PD loops demand [rad]: 0.5, or less where the largest
    /// stroke could not hold the height tilted so far (its thrust is `(A_max / A_trim)^2` times
    /// the weight, of which `cos(tilt)` lifts). Against the tunnel's gust the designs with
    /// longer wings than Drosophila's, whose wings catch more of it, need more than 0.35 rad.
    pub fn tilt_limit(&self) -> f64 {
        let weight_share = (self.trim_amplitude() / self.largest_amplitude()).powi(2);
        weight_share.min(1.0).acos().min(0.5)
    }

    /// The largest stroke offset [rad] and split cycle [1] the wings fly at `amplitude`: 30 deg
    /// and 0.3 for the kinematic wings; within those, what the drive's voltage allows.
    pub fn asymmetry_limits(&self, amplitude: f64) -> (f64, f64) {
        let (offset, split_cycle) = (0.5f64.asin(), 0.3);
        match &self.drive {
            Some(drive) => (
                drive.stroke_offset_limit(amplitude, self.frequency, offset),
                drive.split_cycle_limit(amplitude, self.frequency, split_cycle),
            ),
            None => (offset, split_cycle),
        }
    }

    /// The commands within the actuator's limits: the amplitude between 0.3 of the trim and
    /// 162 deg (or what the drive's voltage allows), each wing's stroke below 180 deg and the
    /// differential within 0.3 of the amplitude, the offset and the split cycle within
    /// [`InsectModel::asymmetry_limits`] at the larger wing's amplitude (each alone: commanded
    /// together at their limits, the drive scales both down, signs kept).
    pub fn limited(&self, c: Commands) -> Commands {
        let amplitude = self.limited_amplitude(c.amplitude);
        let room = (0.3 * amplitude).min(2.0 * (std::f64::consts::PI - amplitude));
        let differential_amplitude = c.differential_amplitude.clamp(-room, room);
        let (offset_limit, split_limit) =
            self.asymmetry_limits(amplitude + 0.5 * differential_amplitude.abs());
        Commands {
            amplitude,
            differential_amplitude,
            offset: c.offset.clamp(-offset_limit, offset_limit),
            split_cycle: c.split_cycle.clamp(-split_limit, split_limit),
        }
    }

    /// The controller's model as a flapping insect for [`crate::linearize`]: its wings (blade
    /// elements with the units' default options, [`MODEL_STRIPS`] strips, hinges at
    /// `(0, hinge_y, hinge_z)`), its rigid body (principal axes; no body damping, whose
    /// quadratic terms vanish from the linear model at rest) and its wingbeat.
    pub fn flapping(&self) -> Result<FlappingInsect, String> {
        let geometry = WingGeometry {
            length: self.wing_length,
            mean_chord: self.mean_chord,
            planform: self.planform,
            rotation_axis: self.rotation_axis,
            hinge_left_body: Vector3::new(0.0, self.hinge_y, self.hinge_z),
            stroke_plane_angle: self.stroke_plane_angle,
        };
        let options = AeroOptions {
            coefficients: self.coefficients,
            ..AeroOptions::unit_defaults(MODEL_STRIPS)
        };
        let wings = BladeElementModel::new(self.air_density, geometry, options)?;
        let damping = BodyDamping {
            coefficient: 0.0,
            air_density: self.air_density,
            length: 1.0,
            radius: 1.0,
            l1: 0.5,
        };
        let body = RigidBody::new(
            self.mass,
            nalgebra::Matrix3::from_diagonal(&self.inertia),
            self.gravity,
            damping,
        )?;
        let wing = WingCommand {
            stroke_amplitude: self.trim_amplitude(),
            stroke_offset: 0.0,
            split_cycle: 0.0,
            angle_of_attack: self.angle_of_attack,
            rotation_timing: 0.0,
        };
        Ok(FlappingInsect {
            wings,
            body,
            nominal: WingbeatCommand {
                frequency: self.frequency,
                wings: [wing, wing],
            },
            rotation_duration: self.rotation_duration,
        })
    }

    /// The hover trim of the averaged flapping model and its linearisation there.
    pub fn linear_model(&self) -> Result<LinearModel, String> {
        let (insect, trim) = self.trim()?;
        insect.linearize(&trim)
    }

    /// The averaged model and its hover trim, found from the closed form's amplitude.
    pub fn trim(&self) -> Result<(FlappingInsect, Trim), String> {
        let insect = self.flapping()?;
        let start = Commands {
            amplitude: self.trim_amplitude(),
            differential_amplitude: 0.0,
            offset: 0.0,
            split_cycle: 0.0,
        };
        let trim = insect.trim(start, -self.stroke_plane_angle)?;
        Ok((insect, trim))
    }
}

/// Blade-element strips of the controller's model (the Aerodynamics unit's default).
pub const MODEL_STRIPS: usize = crate::defaults::aerodynamics::STRIPS as usize;

/// Proportional-derivative gains of second-order loops with natural frequency `w` and damping 0.7.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Loop {
    pub proportional: f64,
    pub derivative: f64,
}

impl Loop {
    pub fn second_order(natural_frequency: f64) -> Loop {
        Loop {
            proportional: natural_frequency * natural_frequency,
            derivative: 2.0 * 0.7 * natural_frequency,
        }
    }
}

/// The loops, scaled to the wingbeat: attitude at a twelfth of the wingbeat frequency (the
/// commands change once per wingbeat), the translational loops five times slower, and the
/// crossover at which the position estimate turns from the eyes to the accelerometer five times
/// slower again (0.5 Hz for the MFI's 150 Hz): what the lateral eyes read besides the offset from
/// the midline (the image motion of the body's own roll and sideslip, the photoreceptors' onset)
/// lies at the position loop's frequencies and above, and must not drive it. The ventral eye's
/// height crossover is five times below the lateral one (0.1 Hz for the MFI): the floor's image
/// also moves with the body's pitch, and the speed loop pitches the body at the translational
/// loops' frequencies (RoboBee, which pitches 16 deg to cruise at 0.2 m/s against its drag,
/// climbed out of the tunnel with the height pulled toward the floor's reading at 0.5 Hz).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Gains {
    pub attitude: Loop,
    pub position: Loop,
    pub altitude_integral: f64,
    /// [rad/s], for [`Estimator::correct_position`] from the lateral eyes and the ventral eye.
    pub eye_crossover: f64,
    pub ventral_crossover: f64,
    /// [rad/s], the lateral eyes' crossover in the tunnel: half the eyes' (0.25 Hz for the MFI).
    /// Through the gust the eyes also read the body's own yaw and roll, whose image motion
    /// unbalances them as an offset would: Drosophila's designs with 5-10% longer wings, which
    /// the gust swings ±15-30 deg at 2 Hz, read it as much as their offset, and an estimate
    /// that followed it rang the centring loop into the walls.
    pub wall_crossover: f64,
}

impl Gains {
    pub fn for_wingbeat(frequency: f64) -> Gains {
        let attitude = std::f64::consts::TAU * frequency / 12.0;
        let position = attitude / 5.0;
        Gains {
            attitude: Loop::second_order(attitude),
            position: Loop::second_order(position),
            altitude_integral: position * position * position / 4.0,
            eye_crossover: position / 5.0,
            ventral_crossover: position / 25.0,
            wall_crossover: position / 10.0,
        }
    }
}

/// Weights of the LQR law by Bryson's rule (Bryson & Ho, Applied Optimal Control, 1975,
/// section 5.8): each state and input is weighed by one over the square of the deviation that
/// is acceptable, so a deviation of that size costs as much in any of them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LqrWeights {
    pub position: f64,
    pub velocity: f64,
    pub tilt: f64,
    pub angular_velocity: f64,
    /// For amplitude, differential amplitude and offset [rad].
    pub stroke: f64,
    pub split_cycle: f64,
}

/// The linear-quadratic regulator of the wingbeat-averaged model, sampled once per wingbeat:
/// `u_k = u_trim - K [x_k; u_k-1 - u_trim]` on the estimated deviation `x_k` from the trim at
/// the reference, with `K` the discrete LQR gain of the model sampled at the wingbeat period.
/// The new commands reach the wings' mean wrench late: the wingbeat generator blends each
/// stroke from the last one's reversal, so over the first [`Lqr::DELAY`] of a wingbeat the
/// previous commands still act. The sampled model says so (a fractional input delay, Franklin,
/// Powell & Workman, Digital Control of Dynamic Systems, 3rd ed., 1998, section 4.3.4):
/// `x_k+1 = Phi(T) x_k + Phi(T - dT) Gamma(dT) u_k-1 + Gamma(T - dT) u_k`, `Gamma(t)` the
/// zero-order hold's input matrix over `t`; the previous commands become four more states.
/// The state is the 12-vector of [`crate::linearize`] in the frame of the reference heading.
/// The law is given the wingbeat's mean state (the averaged model's state is the flapping one's
/// mean over a wingbeat), which is that of the wingbeat's middle, half a wingbeat before the
/// update; the model carries it over that half-wingbeat, under the previous commands:
/// `z_k = [Phi(T/2), Gamma(T/2); 0, I] [x_mean; u_k-1]`.
#[derive(Clone, Debug, PartialEq)]
pub struct Lqr {
    pub model: LinearModel,
    pub gain: nalgebra::SMatrix<f64, 4, { STATES + 4 }>,
    /// `[x_mean; u_k-1] -> z_k`, from the middle of the wingbeat to the update.
    pub from_mean: nalgebra::SMatrix<f64, { STATES + 4 }, { STATES + 4 }>,
}

impl Lqr {
    /// The fraction of a wingbeat over which the previous commands still act: the forward
    /// stroke starts from the previous wingbeat's back reversal and reaches the new command's
    /// front reversal along a half-cosine, on which the previous reversal's weight
    /// `(1 + cos pi x) / 2` averages 1/2 over the half-stroke, and the backward stroke is the new
    /// command's alone: a quarter of the wingbeat. (Taken as half the wingbeat, the design
    /// over-corrected the previous commands: RoboBee's closed loop, a pole at -0.12 as designed,
    /// has one at -0.74 where they act over 0.3 of the wingbeat, and in the tunnel its stroke
    /// offset, its limit reached, alternated between -30 and +15 deg from wingbeat to wingbeat.)
    pub const DELAY: f64 = 0.25;

    /// The model sampled once per wingbeat with the previous commands as four more states:
    /// `z_k+1 = A_z z_k + B_z u_k`, `z = [x; u_k-1]`.
    pub fn sampled(model: &LinearModel) -> (nalgebra::DMatrix<f64>, nalgebra::DMatrix<f64>) {
        use nalgebra::DMatrix;
        let (n, t) = (STATES, model.period);
        let a = DMatrix::from_column_slice(n, n, model.a.as_slice());
        let b = DMatrix::from_column_slice(n, 4, model.b.as_slice());
        let (phi_late, gamma_early) = lqr::zero_order_hold(&a, &b, Self::DELAY * t);
        let (phi_early, gamma_late) = lqr::zero_order_hold(&a, &b, (1.0 - Self::DELAY) * t);
        let mut a_z = DMatrix::zeros(n + 4, n + 4);
        a_z.view_mut((0, 0), (n, n))
            .copy_from(&(&phi_early * &phi_late));
        a_z.view_mut((0, n), (n, 4))
            .copy_from(&(&phi_early * gamma_early));
        let mut b_z = DMatrix::zeros(n + 4, 4);
        b_z.view_mut((0, 0), (n, 4)).copy_from(&gamma_late);
        b_z.view_mut((n, 0), (4, 4)).fill_with_identity();
        (a_z, b_z)
    }

    pub fn design(model: LinearModel, w: &LqrWeights) -> Result<Lqr, String> {
        use nalgebra::{DMatrix, DVector};
        let (a_z, b_z) = Self::sampled(&model);
        let scales = [w.position, w.velocity, w.tilt, w.angular_velocity];
        let q = DVector::from_fn(STATES + 4, |i, _| {
            if i < STATES {
                scales[i / 3].powi(-2)
            } else {
                0.0
            }
        });
        let r = DVector::from_row_slice(&[w.stroke, w.stroke, w.stroke, w.split_cycle])
            .map(|x| x.powi(-2));
        let k = lqr::dlqr(
            &a_z,
            &b_z,
            &DMatrix::from_diagonal(&q),
            &DMatrix::from_diagonal(&r),
        )?;
        Ok(Lqr {
            gain: nalgebra::SMatrix::from_column_slice(k.as_slice()),
            from_mean: Self::from_mean(&model),
            model,
        })
    }

    fn from_mean(model: &LinearModel) -> nalgebra::SMatrix<f64, { STATES + 4 }, { STATES + 4 }> {
        use nalgebra::DMatrix;
        let a = DMatrix::from_column_slice(STATES, STATES, model.a.as_slice());
        let b = DMatrix::from_column_slice(STATES, 4, model.b.as_slice());
        let (phi, gamma) = lqr::zero_order_hold(&a, &b, 0.5 * model.period);
        let mut m = nalgebra::SMatrix::<f64, { STATES + 4 }, { STATES + 4 }>::identity();
        m.fixed_view_mut::<STATES, STATES>(0, 0).copy_from(&phi);
        m.fixed_view_mut::<STATES, 4>(0, STATES).copy_from(&gamma);
        m
    }

    /// The deviation of the estimated state from the trim at the reference, in the reference
    /// heading's frame (the model is linearised heading along world x).
    pub fn deviation(
        &self,
        estimate: &Estimator,
        angular_velocity_body: &Vector3<f64>,
        reference: &Reference,
    ) -> StateVector {
        let heading = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), -reference.yaw);
        let attitude = heading * estimate.attitude;
        let state = BodyState {
            position_world: heading * (estimate.position_world - reference.position_world),
            velocity_body: estimate.attitude.inverse() * estimate.velocity_world,
            attitude,
            angular_velocity_body: *angular_velocity_body,
        };
        state_vector(&state, &self.model.trim.attitude)
    }

    /// The commands for the wingbeat's mean deviation `x` after the wingbeat flown with
    /// `previous`, before the actuator's limits.
    pub fn commands(&self, x: &StateVector, previous: &Commands) -> Commands {
        let trim = self.model.trim.inputs();
        let z_mean = nalgebra::SVector::<f64, { STATES + 4 }>::from_iterator(
            x.iter()
                .copied()
                .chain((inputs(previous) - trim).iter().copied()),
        );
        commands(&(trim - self.gain * (self.from_mean * z_mean)))
    }
}

/// What the sensors give the controller at one instant.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Readings {
    pub gyro: Vector3<f64>,
    pub accelerometer: Vector3<f64>,
    pub ocelli_roll: f64,
    pub ocelli_pitch: f64,
    pub heading: f64,
}

/// State estimate from the sensors alone: the gyro integrated for attitude, corrected toward the
/// ocelli (roll, pitch) and the compass (yaw) with time constant `correction`; velocity and
/// position by integrating the accelerometer's specific force rotated to the world, plus gravity.
/// Until `correction` has passed the correction weighs every reading so far equally (gain
/// `1/n` for the n-th, then `dt/correction`): the estimate starts from the mean of the first
/// readings rather than from the first alone, whose noise would otherwise take `correction` to
/// fade (0.2 deg of roll and pitch from the ocelli's noise, enough to launch the tunnel flight
/// sideways at 10 mm/s).
///
/// The gyro's first-order lag (time constant `gyro_time_constant`, 0 for none) is inverted before
/// integrating: its phase lag at the wingbeat (56 deg for a 100 Hz gyro at 150 Hz) turns the
/// body's pitch oscillation into an attitude error correlated with the oscillating lift, which
/// the rotation of the accelerometer to the world rectifies into a bias of the dead-reckoned
/// acceleration (-0.015 m/s^2 vertically in the tunnel flight: +68 mm of altitude in 3 s).
/// Inverting the exact discretisation `g_k = g_k-1 + a (w - g_k-1)`, `a = 1 - exp(-dt/tau)`, gives
/// `w = g_k-1 + (g_k - g_k-1) / a`; the extra term telescopes in the attitude's integral to
/// `tau (g_k - g_0)`, so noise on the reading is not amplified in the attitude.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Estimator {
    pub attitude: UnitQuaternion<f64>,
    /// The attitude's roll, pitch and yaw (ZYX) [rad] as the last [`Estimator::step`] set them
    /// (the correction works on the angles; kept, the outputs need not take them afresh).
    pub angles: Vector3<f64>,
    pub velocity_world: Vector3<f64>,
    pub position_world: Vector3<f64>,
    pub correction: f64,
    /// How many readings have corrected the attitude.
    pub corrections: f64,
    pub gyro_time_constant: f64,
    /// The gyro reading of the previous step, once there is one.
    pub previous_gyro: Option<Vector3<f64>>,
    /// Bias of the dead-reckoned acceleration, world frame, estimated from position measurements
    /// ([`Estimator::correct_position`]) and subtracted [m/s^2].
    pub acceleration_bias_world: Vector3<f64>,
}

impl Estimator {
    /// Level at the origin, at rest, uncorrected.
    pub fn at_rest(correction: f64, gyro_time_constant: f64) -> Estimator {
        Estimator {
            attitude: UnitQuaternion::identity(),
            angles: Vector3::zeros(),
            velocity_world: Vector3::zeros(),
            position_world: Vector3::zeros(),
            correction,
            corrections: 0.0,
            gyro_time_constant,
            previous_gyro: None,
            acceleration_bias_world: Vector3::zeros(),
        }
    }

    /// The body rate that, through the gyro's lag, gives this step's reading.
    fn body_rate(&mut self, gyro: &Vector3<f64>, dt: f64) -> Vector3<f64> {
        let previous = self.previous_gyro.replace(*gyro).unwrap_or(*gyro);
        if self.gyro_time_constant > 0.0 {
            previous + (gyro - previous) / LowPass::gain(dt, self.gyro_time_constant)
        } else {
            *gyro
        }
    }

    /// Sets the attitude, and its [`Estimator::angles`].
    pub fn set_attitude(&mut self, attitude: UnitQuaternion<f64>) {
        let (roll, pitch, yaw) = attitude.euler_angles();
        (self.attitude, self.angles) = (attitude, Vector3::new(roll, pitch, yaw));
    }

    pub fn step(&mut self, r: &Readings, gravity: f64, dt: f64) {
        let w = self.body_rate(&r.gyro, dt);
        let half_step = UnitQuaternion::from_scaled_axis(w * (0.5 * dt));
        self.attitude *= half_step * half_step;
        let (roll, pitch, yaw) = self.attitude.euler_angles();
        self.corrections += 1.0;
        let k = (dt / self.correction).max(1.0 / self.corrections).min(1.0);
        // pitch stays within +-pi/2 (so do the ocelli's), roll and yaw are wrapped back
        self.angles = Vector3::new(
            wrap_angle(roll + k * wrap_angle(r.ocelli_roll - roll)),
            pitch + k * wrap_angle(r.ocelli_pitch - pitch),
            wrap_angle(yaw + k * wrap_angle(r.heading - yaw)),
        );
        let [roll, pitch, yaw] = self.angles.into();
        self.attitude = UnitQuaternion::from_euler_angles(roll, pitch, yaw);
        // The accelerometer reads the specific force of this instant, the gyro the rate of the
        // step before (a sensor filter advances over a step with the rate at its start; the lag
        // inverted, the rate is that one). Summed by left rectangles, the attitude so far lags the
        // instant's by half a step of the rate: the force is rotated by the attitude half a step
        // on. Rotated by the lagging one, the wingbeat's pitch-rate ripple times its horizontal
        // force ripple rectified into a vertical bias (-0.004 m/s^2 for Drosophila: 2 mm in 1 s).
        let specific_force_world = self.attitude * half_step * r.accelerometer;
        let acceleration =
            specific_force_world - Vector3::new(0.0, 0.0, gravity) - self.acceleration_bias_world;
        self.position_world += self.velocity_world * dt + 0.5 * acceleration * dt * dt;
        self.velocity_world += acceleration * dt;
    }

    /// Pulls one world coordinate (`axis` 0, 1, 2: x, y, z) toward a measurement of it (the
    /// ventral eye's clearance, [`ventral_clearance`]; the lateral eyes' offset from the midline) by a
    /// third-order complementary filter (a triple pole at `crossover` [rad/s]): below it the
    /// measurement, above it the accelerometer. Position, velocity and the acceleration's bias are
    /// corrected, so dead reckoning's drift goes with no steady error, and what the measurement
    /// reads besides the position at higher frequencies (the stimulus' ripple, the image motion
    /// of the body's own oscillation) is filtered out. `dt` is the time since the last correction.
    pub fn correct_position(&mut self, axis: usize, measured: f64, crossover: f64, dt: f64) {
        let (w, error) = (crossover, measured - self.position_world[axis]);
        self.position_world[axis] += (3.0 * w * dt).min(1.0) * error;
        self.velocity_world[axis] += 3.0 * w * w * dt * error;
        self.acceleration_bias_world[axis] -= w * w * w * dt * error;
    }

    /// Pulls one world velocity component toward a measurement of it (the ground's motion under
    /// the ventral eye, [`crate::ground_flow`]) by a second-order complementary filter (a double
    /// pole at `crossover` [rad/s]): below it the measurement, above it the accelerometer. The
    /// velocity and the acceleration's bias are corrected, so the velocity has no steady error;
    /// the position, left to integrate it, is the odometer of the measured motion.
    pub fn correct_velocity(&mut self, axis: usize, measured: f64, crossover: f64, dt: f64) {
        let (w, error) = (crossover, measured - self.velocity_world[axis]);
        self.velocity_world[axis] += (2.0 * w * dt).min(1.0) * error;
        self.acceleration_bias_world[axis] -= w * w * dt * error;
    }
}

/// An angle (difference) brought into (-pi, pi]; one within it is returned as it is (most are,
/// and the remainder is a division's cost).
fn wrap_angle(a: f64) -> f64 {
    use std::f64::consts::{PI, TAU};
    if a > -PI && a <= PI {
        a
    } else {
        (a + PI).rem_euclid(TAU) - PI
    }
}

/// What the controller is asked to hold.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Reference {
    pub position_world: Vector3<f64>,
    pub yaw: f64,
    /// Forward speed along world x, used instead of x position hold when `Some`.
    pub speed: Option<f64>,
}

/// The hover and tunnel controller: every wingbeat, from the estimate, new wing commands: by
/// the PD loops (a demanded thrust and torques, mapped to wing commands) or by the LQR law.
#[derive(Clone, Debug, PartialEq)]
pub struct Controller {
    pub model: InsectModel,
    pub gains: Gains,
    /// The LQR law, used instead of the PD loops when present.
    pub lqr: Option<Lqr>,
    /// The linear-policy law on the sensors' readings, used instead of either when present
    /// ([`Pilot`](crate::pilot::Pilot) applies it: it reads no estimate).
    pub policy: Option<LinearPolicy>,
    /// For the PD loops, the linear model's angular acceleration per velocity (body axes per
    /// world axes of the reference heading), which the torques cancel, when present.
    pub velocity_moment: Option<nalgebra::Matrix3<f64>>,
    /// For the PD loops, the torques (stroke-plane axes) that give the hover trim's commands
    /// of the linear model, which the loops add to theirs (zero without a linear model).
    pub trim_torque: Vector3<f64>,
    pub altitude_integral: f64,
    /// Integral of the forward speed error (tunnel flight), which holds the pitch that balances drag.
    pub speed_integral: f64,
}

impl Controller {
    pub fn new(model: InsectModel) -> Controller {
        Controller {
            model,
            gains: Gains::for_wingbeat(model.frequency),
            lqr: None,
            policy: None,
            velocity_moment: None,
            trim_torque: Vector3::zeros(),
            altitude_integral: 0.0,
            speed_integral: 0.0,
        }
    }

    /// The PD loops cancelling the moment the air exerts on a body that moves (the linear
    /// model's `d omega_dot / d v`): flapping wings meet a sideslip or a forward speed with a
    /// drag above the centre of mass, which rolls or pitches the body toward the motion (the
    /// "pendulum" instability of hovering flappers). The attitude loops' stiffness, scaled with
    /// the wingbeat and the inertia alone, does not dominate it for every insect: for RoboBee a
    /// lateral speed of 1 m/s rolls the body as hard as a roll error of 1.1 rad (the MFI's:
    /// 0.24 rad), and its PD hover diverged in a second.
    ///
    /// The loops also start from the torques of the hover trim: the wings' moment at zero
    /// stroke offset, which the map of the module docs leaves out (drag and lift about a
    /// centre of mass below and behind the hinges), is balanced by the trim's offset (0.1 rad
    /// for Drosophila); without it the loops held it by a pitch error, and the position 4.3 mm
    /// off (the MFI's 1.1 mm).
    pub fn with_velocity_moment(model: InsectModel) -> Result<Controller, String> {
        // of the linear model's A only the velocity columns' angular accelerations: 3 of its
        // 12 columns, each as the full linearisation has it
        let (insect, trim) = model.trim()?;
        let mut velocity_moment = nalgebra::Matrix3::zeros();
        for j in 0..3 {
            let column = insect.state_column(&trim, 3 + j)?;
            velocity_moment.set_column(j, &column.fixed_rows::<3>(9));
        }
        Ok(Controller {
            velocity_moment: Some(velocity_moment),
            trim_torque: model.torque(&trim.commands),
            ..Controller::new(model)
        })
    }

    /// The linear-policy law about the trim of `model`.
    pub fn with_policy(model: InsectModel, policy: LinearPolicy) -> Controller {
        Controller {
            policy: Some(policy),
            ..Controller::new(model)
        }
    }

    /// The trim the linear policy commands about: the hover amplitude, level and symmetric.
    pub fn policy_trim(&self) -> Commands {
        Commands {
            amplitude: self.model.trim_amplitude(),
            differential_amplitude: 0.0,
            offset: 0.0,
            split_cycle: 0.0,
        }
    }

    /// The LQR law designed at initialisation on the linear model of `model`.
    pub fn with_lqr(model: InsectModel, weights: &LqrWeights) -> Result<Controller, String> {
        Ok(Controller {
            lqr: Some(Lqr::design(model.linear_model()?, weights)?),
            ..Controller::new(model)
        })
    }

    /// The wingbeat's commands after a wingbeat flown with `previous`; `dt` is the wingbeat
    /// period (for the integrals).
    pub fn update(
        &mut self,
        estimate: &Estimator,
        angular_velocity: &Vector3<f64>,
        reference: &Reference,
        previous: &Commands,
        dt: f64,
    ) -> Commands {
        match &self.lqr {
            Some(lqr) => {
                // speed held by its integral: the along-track position error
                let mut estimate = *estimate;
                if let Some(speed) = reference.speed {
                    let v = estimate.velocity_world.x;
                    self.speed_integral = (self.speed_integral + (speed - v) * dt).clamp(-1.0, 1.0);
                    estimate.position_world.x = reference.position_world.x - self.speed_integral;
                    estimate.velocity_world.x -= speed;
                }
                let integral = &mut self.altitude_integral;
                hold_altitude(integral, &self.gains, &mut estimate, reference, dt);
                let x = lqr.deviation(&estimate, angular_velocity, reference);
                self.model.limited(lqr.commands(&x, previous))
            }
            None => self.pd(estimate, angular_velocity, reference, dt),
        }
    }

    fn pd(
        &mut self,
        estimate: &Estimator,
        angular_velocity: &Vector3<f64>,
        reference: &Reference,
        dt: f64,
    ) -> Commands {
        let m = &self.model;
        let (p, v) = (estimate.position_world, estimate.velocity_world);
        let pos = self.gains.position;
        let error = reference.position_world - p;
        let forward = match reference.speed {
            Some(speed) => {
                self.speed_integral = (self.speed_integral + (speed - v.x) * dt).clamp(-1.0, 1.0);
                pos.derivative * (speed - v.x) + pos.proportional * self.speed_integral
            }
            None => pos.proportional * error.x - pos.derivative * v.x,
        };
        let lateral = pos.proportional * error.y - pos.derivative * v.y;
        self.altitude_integral = (self.altitude_integral + error.z * dt).clamp(-1.0, 1.0);
        let vertical = pos.proportional * error.z - pos.derivative * v.z
            + self.gains.altitude_integral * self.altitude_integral;
        // Attitude is controlled in the stroke-plane frame (the body turned by the stroke-plane
        // angle about y): the mean lift is along its z axis, and differential amplitude, stroke
        // offset and split cycle torque it about its x, y and z axes. For an insect that hovers
        // body-up (Drosophila) this frame is level in hover while the body is not.
        let to_stroke_plane =
            UnitQuaternion::from_axis_angle(&Vector3::y_axis(), m.stroke_plane_angle);
        let attitude = estimate.attitude * to_stroke_plane;
        let w = to_stroke_plane.inverse() * angular_velocity;
        let inertia = {
            let r = to_stroke_plane.to_rotation_matrix();
            let i =
                r.matrix().transpose() * nalgebra::Matrix3::from_diagonal(&m.inertia) * r.matrix();
            Vector3::new(i[(0, 0)], i[(1, 1)], i[(2, 2)])
        };
        // tilt the lift: nose down (positive pitch) accelerates forward, right wing down (positive
        // roll) accelerates right (-y); rotate the demand into the insect's heading
        let (roll, pitch, yaw) = attitude.euler_angles();
        let (s, c) = yaw.sin_cos();
        let (ax, ay) = (c * forward + s * lateral, -s * forward + c * lateral);
        let limit = m.tilt_limit();
        let pitch_demand = (ax / m.gravity).clamp(-limit, limit);
        let roll_demand = (-ay / m.gravity).clamp(-limit, limit);
        let att = self.gains.attitude;
        // the air's moment on the moving body, cancelled (body axes, then the stroke plane's)
        let cancelled = self.velocity_moment.map_or(Vector3::zeros(), |c| {
            let heading = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), -yaw);
            let moment = -(c * (heading * v)).component_mul(&m.inertia);
            to_stroke_plane.inverse() * moment
        });
        let torque = cancelled
            + self.trim_torque
            + Vector3::new(
                inertia.x * (att.proportional * (roll_demand - roll) - att.derivative * w.x),
                inertia.y * (att.proportional * (pitch_demand - pitch) - att.derivative * w.y),
                inertia.z
                    * (att.proportional * wrap_angle(reference.yaw - yaw) - att.derivative * w.z),
            );
        let tilt = (roll.cos() * pitch.cos()).max(0.5);
        let thrust = m.mass * (m.gravity + vertical) / tilt;
        m.commands(&Demand { thrust, torque })
    }
}

/// The LQR law's altitude integral: the regulator of the hover linearisation leaves a
/// steady height error wherever the trim differs from hover's (RoboBee cruises the tunnel
/// pitched about 6 deg), so the height it is given is moved by the integral of
/// the error at the rate the PD loops' integral has over their proportional gain.
fn hold_altitude(
    integral: &mut f64,
    gains: &Gains,
    estimate: &mut Estimator,
    reference: &Reference,
    dt: f64,
) {
    let error = reference.position_world.z - estimate.position_world.z;
    *integral = (*integral + error * dt).clamp(-1.0, 1.0);
    let rate = gains.altitude_integral / gains.position.proportional;
    estimate.position_world.z -= rate * *integral;
}

/// The clearance above the floor the ventral eye reads, after the optic-flow regulator of
/// Franceschini, Ruffier & Serres 2007 ("A bio-inspired flying robot sheds light on insect
/// piloting abilities", Curr. Biol. 17:329-335), who hold the ventral optic flow `v_x / h` with
/// the lift. A Reichardt array over a grating of period P (receptor spacing dphi, delay tau) at
/// distance D, the grating moving past at v, responds on average with
/// `dI^2 |H|^2 (w tau) / (1 + (w tau)^2) sin(2 pi dphi D / P)` per detector, `w = 2 pi v / P`:
/// the temporal frequency `v / P` is the same for every surface striped alike, whatever its
/// distance, so the tuning `G(w)`, the photoreceptor's `|H|^2` and the contrast are common to the
/// floor and the walls, and only the spatial phase differs. The floor's response over the walls'
/// mean is therefore `sin(2 pi dphi h / P) / sin(2 pi dphi d / P)`, d the walls' mean distance
/// (the half-width, whatever the offset from the midline while `2 pi dphi D / P` is small), and
/// in that small-angle regime the clearance is `h = d R_ventral / R_lateral`: no speed, no
/// contrast, no constant measured for one insect, and the ratio is exactly 1 at `h = d` for any
/// grating (floor and walls then look alike). `lateral` is the mean of |left| and |right|.
///
/// The eyes turned (`eyes` their attitude, world from eyes: the head's gaze and pitch, M its
/// rotation matrix): neighbouring ventral receptors, the row along the eyes' x, then meet the
/// floor `h dphi M_yy / M_zz^2` apart along the stripes (world x), and the lateral rows meet
/// their walls `d dphi M_zz / M_yy^2` apart (the numerators are components of the row's
/// direction crossed with the view's), so the ratio reads `h M_yy^3 / (d M_zz^3)`. Pitched by
/// theta (`M_zz = cos theta`) it reads `1 / cos^3 theta` high (RoboBee cruises at 16 deg: 11%
/// high, 5 mm low in the tunnel); yawed by psi off the tunnel's axis (`M_yy = cos psi`),
/// `cos^3 psi` low (the tunnel's gust yaws the bodies of Drosophila's designs with longer
/// wings by up to 0.3 rad, their stabilised gaze by 0.12: 2%, 1 mm low); rolled, both
/// distances grow alike (`M_yy = M_zz = cos phi`) and it reads true.
/// `None` also where the eyes are turned so far that a row no longer faces its surface.
pub fn ventral_clearance(
    ventral: f64,
    lateral: f64,
    half_width: f64,
    eyes: &UnitQuaternion<f64>,
) -> Option<f64> {
    let m = eyes.to_rotation_matrix();
    let (m_yy, m_zz) = (m[(1, 1)], m[(2, 2)]);
    (lateral > 0.0 && m_yy > 0.0 && m_zz > 0.0)
        .then(|| half_width * ventral / lateral * (m_zz / m_yy).powi(3))
}
