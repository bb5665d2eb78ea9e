//! The flight controller's schedule (the FlightController unit's behaviour, free of FMI): every
//! communication step it updates the estimate from the sensors and sums the readings of the
//! wingbeat; once per wingbeat it turns the wingbeat's means into new wing commands (hover, or
//! the tunnel's centring on the eyes' imbalance and the speed from the mean image motion).

use std::f64::consts::PI;

use nalgebra::{Quaternion, UnitQuaternion, Vector3, Vector4};

use crate::control::{Commands, Controller, Estimator, Readings, Reference, ventral_clearance};
use crate::ground_flow::{FloorEye, GroundFlow};
use crate::policy::Observation;
use crate::state::StateVisitor;
use crate::vision::gaze;

/// The commands are computed at the first communication point at least this fraction of a
/// wingbeat before the wingbeat's end: the WingActuator takes up at a wingbeat boundary the
/// commands it holds over the step that crosses it, so a master whose steps are shorter than
/// this lead hands the new commands over in time, whatever its step sizes (a longer step
/// delays them by a wingbeat).
pub const LEAD: f64 = 1.0 / 16.0;

/// How the pilot flies, fixed at initialisation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Settings {
    /// Tunnel flight (centre between the walls, hold the speed) rather than hover.
    pub tunnel: bool,
    /// Take the true state (`Inputs::truth`) instead of the estimate from the sensors.
    pub ground_truth: bool,
    /// [`Estimator::correction`] [s] and the gyro's first-order time constant [s] (0: none).
    pub correction_time: f64,
    pub gyro_time_constant: f64,
    /// Half the tunnel's width [m]: the eyes' imbalance times it is the offset from the midline.
    pub half_width: f64,
    /// The ventral eye's height correction (tunnel flight): on or off, the eyes' pitch relative
    /// to the body [rad], the clearance above the floor at the reference height [m], crossover
    /// [rad/s] (None: the gains'), start time [s].
    pub ventral: bool,
    pub head_pitch: f64,
    pub clearance: f64,
    pub crossover: Option<f64>,
    pub ventral_start: f64,
    /// How long from `ventral_start` the ventral eye's reading is compared with dead reckoning to
    /// learn its scale ([`VentralScale`]) [s].
    pub ventral_calibration: f64,
    /// The head's gaze stabilisation time [s] (OpticFlow's; 0: the eyes fixed to the body),
    /// for the eyes' attitude in the tunnel's clearance reading.
    pub head_stabilization_time: f64,
    /// Hover: hold the position on the ventral eye's view of the floor ([`crate::ground_flow`]).
    pub floor_eye: Option<FloorEye>,
}

/// The scale of the ventral eye's clearance reading, learned in flight. The reading
/// ([`ventral_clearance`]) is the floor's response over the walls', exact for a body that
/// glides; a flapping body also rocks in pitch within each wingbeat, which sweeps the floor's
/// image along the ventral row (the walls' image moves along their stripes, unseen): the floor
/// looks blurred and reads low, by more the more the body rocks (RoboBee, rocking +-0.02 rad
/// at 120 Hz, reads a steady 50 mm clearance 2 mm low, and 0.8 mm for each mm of height; flown
/// from its sensors it read 5 mm low and climbed 10 mm in 3 s following the reading). Over the
/// calibration, while dead reckoning is still exact (its drift is millimetres in seconds),
/// the time integrals of the clearance read and of the clearance dead reckoning gives (the
/// estimate less the ventral corrections' share of it) give the scale that turns the one into
/// the other; every correction uses the reading scaled by the integrals so far, so the first
/// corrections start from the estimate, not from the reading's bias, and at a crossover that
/// grows over the calibration as the scale firms up. Compared with the
/// corrected estimate instead, the scale learned its own errors: the first wingbeats' scale,
/// taken in the swing after a gust (the body's sideslip and rotation rates, which the reading
/// does not model, took it 6 mm low over 0.1 s), pulled the estimate of Drosophila's designs
/// with longer wings 1-2 mm high within 0.2 s, the integrals learned that as the reading's
/// bias, and the flight ended 3-4 mm low (0.2 mm on ground truth).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct VentralScale {
    /// [m s]
    pub read: f64,
    pub reckoned: f64,
    /// The corrections' share of the estimate's height [m], vertical velocity [m/s] and
    /// vertical acceleration bias [m/s^2] ([`Estimator::correct_position`]): the estimate
    /// integrates the accelerometer linearly, so less this share it is dead reckoning's.
    pub corrected: [f64; 3],
}

impl VentralScale {
    fn add(&mut self, read: f64, reckoned: f64, dt: f64) {
        self.read += read * dt;
        self.reckoned += reckoned * dt;
    }

    /// The corrections' share of the height over a wingbeat of `period` [s] since the last
    /// correction, which it carries on; returned at the wingbeat's middle (that of its mean).
    fn carry(&mut self, period: f64) -> f64 {
        let [p, v, b] = self.corrected;
        self.corrected = [
            p + v * period - 0.5 * b * period * period,
            v - b * period,
            b,
        ];
        p + 0.5 * v * period - 0.125 * b * period * period
    }

    /// The clearance `read` as dead reckoning measured it (as read where nothing was learned).
    pub fn clearance(&self, read: f64) -> f64 {
        if self.read > 0.0 && self.reckoned > 0.0 {
            read * self.reckoned / self.read
        } else {
            read
        }
    }

    pub fn state(&mut self, v: &mut impl StateVisitor) -> Result<(), String> {
        v.field(&mut self.read)?;
        v.field(&mut self.reckoned)?;
        v.fields(&mut self.corrected)
    }
}

/// The true state, for a pilot flying on ground truth.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Truth {
    pub attitude: UnitQuaternion<f64>,
    pub position_world: Vector3<f64>,
    pub velocity_world: Vector3<f64>,
}

/// What the pilot reads at one communication point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Inputs {
    pub readings: Readings,
    /// Responses of the left, right and ventral eyes.
    pub eyes: [f64; 3],
    /// The ventral eye's across row and its rows' contraction ([`crate::ground_flow`]).
    pub ventral_across: f64,
    pub ventral_contraction: f64,
    pub reference_position_world: Vector3<f64>,
    pub reference_yaw: f64,
    /// Tunnel: the forward speed and the mean lateral image motion to hold (0: the speed alone).
    pub reference_speed: f64,
    pub reference_image_motion: f64,
    /// The true state, read only by a pilot flying on ground truth ([`Settings::ground_truth`]),
    /// so left out (None) for one that is not: it is not worth its normalisation every step.
    pub truth: Option<Truth>,
}

/// What the linear policy observes ([`crate::policy::OBSERVATIONS`]): the wingbeat's means of
/// the estimate (`mean`, [`WingbeatMean::of`]) and of the gyro (`rate`), the attitude's yaw and
/// the position taken from the reference's.
pub fn observation(
    mean: &Estimator,
    rate: &Vector3<f64>,
    reference_position_world: &Vector3<f64>,
    reference_yaw: f64,
) -> Observation {
    let a = &mean.angles;
    let yaw = (a.z - reference_yaw + PI).rem_euclid(2.0 * PI) - PI;
    let v = &mean.velocity_world;
    let x = mean.position_world - reference_position_world;
    Observation::from_column_slice(&[
        a.x, a.y, yaw, rate.x, rate.y, rate.z, v.x, v.y, v.z, x.x, x.y, x.z,
    ])
}

/// Time integrals over the present wingbeat: of the gyro and the eyes (the controller's rate and
/// the eyes' balance are wingbeat means), and of the estimate, for the LQR law. Its model is the
/// wingbeat-averaged insect, whose state is the flapping state's mean over a wingbeat; the
/// estimate at the update instead carries the wingbeat's ripple at the update's phase, which is
/// the same in every wingbeat and so reads as a steady deviation (the MFI's forward velocity
/// ripples by +-16 mm/s: answered as a steady 16 mm/s, it held the insect a millimetre back).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WingbeatMean {
    pub gyro: Vector3<f64>,
    /// The eyes' |left|, |right| and ventral responses.
    pub eyes: [f64; 3],
    pub position_world: Vector3<f64>,
    pub velocity_world: Vector3<f64>,
    /// The attitude quaternions' components, each signed toward the sum so far (q and -q are
    /// one rotation); normalised, the sum is the mean rotation to second order in the ripple.
    pub attitude: Vector4<f64>,
    pub duration: f64,
}

impl WingbeatMean {
    fn add(&mut self, e: &Estimator, inputs: &Inputs, dt: f64) {
        let q = e.attitude.into_inner().coords;
        let sign = if q.dot(&self.attitude) < 0.0 {
            -1.0
        } else {
            1.0
        };
        let [left, right, ventral] = inputs.eyes;
        self.gyro += inputs.readings.gyro * dt;
        for (sum, x) in self.eyes.iter_mut().zip([left.abs(), right.abs(), ventral]) {
            *sum += x * dt;
        }
        self.position_world += e.position_world * dt;
        self.velocity_world += e.velocity_world * dt;
        self.attitude += q * (sign * dt);
        self.duration += dt;
    }

    /// The wingbeat's mean gyro reading.
    fn rate(&self) -> Vector3<f64> {
        self.gyro / self.duration
    }

    /// The wingbeat's mean |left|, |right| and ventral responses.
    fn eyes(&self) -> [f64; 3] {
        self.eyes.map(|x| x / self.duration)
    }

    /// Moves the whole wingbeat's estimate by a correction made at its end.
    fn shift(&mut self, position_world: Vector3<f64>, velocity_world: Vector3<f64>) {
        self.position_world += position_world * self.duration;
        self.velocity_world += velocity_world * self.duration;
    }

    /// The estimate with the wingbeat's means for position, velocity and attitude.
    fn of(&self, e: &Estimator) -> Estimator {
        let mut mean = Estimator {
            position_world: self.position_world / self.duration,
            velocity_world: self.velocity_world / self.duration,
            ..*e
        };
        // the sum divided by the duration before it is normalised: a wingbeat of tiny steps
        // (1e-300 s) has a sum whose squared norm underflows to 0, and normalising it gave NaN
        let attitude = self.attitude / self.duration;
        if attitude.iter().all(|x| x.is_finite()) && attitude.norm() > 0.0 {
            mean.set_attitude(UnitQuaternion::from_quaternion(Quaternion::from(attitude)));
        }
        mean
    }

    pub fn state(&mut self, v: &mut impl StateVisitor) -> Result<(), String> {
        v.fields(self.gyro.as_mut_slice())?;
        v.fields(&mut self.eyes)?;
        v.fields(self.position_world.as_mut_slice())?;
        v.fields(self.velocity_world.as_mut_slice())?;
        v.fields(self.attitude.as_mut_slice())?;
        v.field(&mut self.duration)?;
        // a wingbeat begun has a mean attitude (the sum's norm taken over its duration: the sum
        // of tiny steps has a squared norm that underflows)
        let begun = self.duration > 0.0;
        if self.duration < 0.0 || (begun && (self.attitude / self.duration).norm() == 0.0) {
            return Err(format!(
                "model state has a wingbeat of {:?} s so far with attitudes summing to {:?}",
                self.duration,
                self.attitude.norm()
            ));
        }
        Ok(())
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct Pilot {
    pub controller: Controller,
    pub settings: Settings,
    /// Started at the first step, where the insect is told it is.
    pub estimator: Option<Estimator>,
    pub commands: Commands,
    /// The end of the present wingbeat [s].
    pub next_update: f64,
    pub mean: WingbeatMean,
    /// The last wingbeat's `(|left| - |right|) / (|left| + |right|)` of the eyes.
    pub imbalance: f64,
    pub ventral_scale: VentralScale,
    /// Tunnel: the head's gaze, the wingbeats' mean attitudes through its stabilisation
    /// ([`gaze`]): the eyes' view of the walls and the floor turns with it.
    pub gaze: Option<UnitQuaternion<f64>>,
    pub ground: GroundFlow,
    /// The last wingbeat's observation ([`observation`]), whatever the law: the linear
    /// policy's input, and the FlightController's outputs `policy.observation.*`.
    pub observation: Observation,
}

impl Pilot {
    /// Starts at `start_time` flying `commands` (the trim) until the first wingbeat ends.
    pub fn new(
        controller: Controller,
        settings: Settings,
        commands: Commands,
        start_time: f64,
    ) -> Pilot {
        let period = 1.0 / controller.model.frequency;
        Pilot {
            controller,
            settings,
            estimator: None,
            commands,
            next_update: start_time + period,
            mean: WingbeatMean::default(),
            imbalance: 0.0,
            ventral_scale: VentralScale::default(),
            gaze: None,
            ground: GroundFlow::default(),
            observation: Observation::zeros(),
        }
    }

    pub fn period(&self) -> f64 {
        1.0 / self.controller.model.frequency
    }

    /// The step from `time` to `time + step` [s]: the estimate, and at the wingbeat's end the
    /// new commands.
    pub fn step(&mut self, inputs: &Inputs, time: f64, step: f64) {
        let s = self.settings;
        let r = &inputs.readings;
        // the estimate starts where the insect is told it is, with the attitude its sensors read,
        // at rest in hover and at the reference speed in the tunnel (it is launched at cruise)
        let initial_speed = if s.tunnel {
            inputs.reference_speed
        } else {
            0.0
        };
        let e = self.estimator.get_or_insert_with(|| {
            let mut e = Estimator::at_rest(s.correction_time, s.gyro_time_constant);
            e.set_attitude(UnitQuaternion::from_euler_angles(
                r.ocelli_roll,
                r.ocelli_pitch,
                r.heading,
            ));
            e.velocity_world = Vector3::new(initial_speed, 0.0, 0.0);
            e.position_world = inputs.reference_position_world;
            e
        });
        if s.ground_truth {
            let t = (inputs.truth.as_ref())
                .expect("a pilot flying on ground truth is given the true state (Inputs::truth)");
            e.set_attitude(t.attitude);
            (e.position_world, e.velocity_world) = (t.position_world, t.velocity_world);
        } else {
            e.step(r, self.controller.model.gravity, step);
        }
        self.mean.add(e, inputs, step);
        if s.floor_eye.is_some() {
            let ventral = [
                inputs.eyes[2],
                inputs.ventral_across,
                inputs.ventral_contraction,
            ];
            self.ground.add(ventral, step);
        }
        if time + step >= self.next_update - LEAD * self.period() - 1e-12 {
            self.update(inputs, time);
        }
    }

    /// The height from the ventral eye (`floor` the floor's height [m], `ventral` and `lateral`
    /// the wingbeat's mean responses, read by eyes turned with the head's gaze): over the
    /// calibration its scale is learned ([`VentralScale`]); the estimate is pulled toward the
    /// scaled reading.
    fn ventral_correction(
        &mut self,
        e: &mut Estimator,
        time: f64,
        floor: f64,
        ventral: f64,
        lateral: f64,
    ) {
        let (s, period) = (self.settings, self.period());
        let mean = self.mean.of(e);
        let corrected = self.ventral_scale.carry(period);
        let head = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), s.head_pitch);
        let eyes = self.gaze.unwrap_or(mean.attitude) * head;
        let Some(h) = ventral_clearance(ventral, lateral, s.half_width, &eyes) else {
            return;
        };
        if time < s.ventral_start + s.ventral_calibration {
            let reckoned = mean.position_world.z - corrected - floor;
            self.ventral_scale.add(h, reckoned, period);
        }
        // the scale's error falls as the square root of the time it has been learned (the
        // reading's ripple averaged): the corrections' crossover grows as that root, from 0 to
        // its own at the calibration's end
        let learned = match s.ventral_calibration {
            0.0 => 1.0,
            t => ((time - s.ventral_start) / t).clamp(0.0, 1.0).sqrt(),
        };
        let crossover = learned * (s.crossover).unwrap_or(self.controller.gains.ventral_crossover);
        let vertical = |e: &Estimator| {
            [
                e.position_world.z,
                e.velocity_world.z,
                e.acceleration_bias_world.z,
            ]
        };
        let before = vertical(e);
        e.correct_position(
            2,
            floor + self.ventral_scale.clearance(h),
            crossover,
            period,
        );
        let corrections = self.ventral_scale.corrected.iter_mut();
        for ((c, a), b) in corrections.zip(vertical(e)).zip(before) {
            *c += a - b;
        }
    }

    /// In the tunnel, from the eyes' wingbeat means `[left, right, ventral]`: the forward speed
    /// that holds the mean image motion, the midline from the lateral eyes' imbalance and, with
    /// the ventral eye, the height, as corrections of the estimate `e` and the `reference`.
    fn tunnel_correction(
        &mut self,
        e: &mut Estimator,
        reference: &mut Reference,
        inputs: &Inputs,
        time: f64,
        [left, right, ventral]: [f64; 3],
    ) {
        let (s, period) = (self.settings, self.period());
        let attitude = self.mean.of(e).attitude;
        self.gaze = Some(gaze(
            self.gaze,
            &attitude,
            s.head_stabilization_time,
            period,
        ));
        let (speed, image_motion) = (inputs.reference_speed, inputs.reference_image_motion);
        // Srinivasan: hold the mean image motion; the response grows with speed below its peak
        reference.speed = Some(if image_motion > 0.0 {
            // the LQR acts on the wingbeat's means, the PD loops on the estimate
            let forward = if self.controller.lqr.is_some() {
                self.mean.of(e).velocity_world.x
            } else {
                e.velocity_world.x
            };
            forward + speed * (image_motion - 0.5 * (left + right)) / image_motion
        } else {
            speed
        });
        // centre on the midline (y = 0): the nearer wall's response is the smaller, so the
        // eyes read the offset as -imbalance half-widths, fused with the accelerometer
        reference.position_world.y = 0.0;
        if !s.ground_truth {
            let crossover = self.controller.gains.wall_crossover;
            e.correct_position(1, -s.half_width * self.imbalance, crossover, period);
        }
        if s.ventral && time >= s.ventral_start && !s.ground_truth {
            let floor = inputs.reference_position_world.z - s.clearance;
            let lateral = 0.5 * (left + right);
            self.ventral_correction(e, time, floor, ventral, lateral);
        }
    }

    /// The wingbeat's end, in the step from `time`: new commands from the wingbeat's means.
    fn update(&mut self, inputs: &Inputs, time: f64) {
        let (s, period) = (self.settings, self.period());
        let e = self.estimator.expect("started in this step");
        self.observation = observation(
            &self.mean.of(&e),
            &self.mean.rate(),
            &inputs.reference_position_world,
            inputs.reference_yaw,
        );
        if let Some(policy) = &self.controller.policy {
            let trim = self.controller.policy_trim();
            let commands = policy.commands(&trim, &self.observation);
            self.commands = self.controller.model.limited(commands);
            self.mean = WingbeatMean::default();
            self.next_update += period;
            return;
        }
        let eyes = self.mean.eyes();
        let [left, right, _] = eyes;
        self.imbalance = if left + right > 0.0 {
            (left - right) / (left + right)
        } else {
            0.0
        };
        // a copy, written back once corrected
        let mut e = self.estimator.expect("started in this step");
        let mut reference = Reference {
            position_world: inputs.reference_position_world,
            yaw: inputs.reference_yaw,
            speed: None,
        };
        let uncorrected = (e.position_world, e.velocity_world);
        // the LQR acts on the wingbeat's means (its model's state), the PD loops on the estimate
        let averaged = self.controller.lqr.is_some();
        if s.tunnel {
            self.tunnel_correction(&mut e, &mut reference, inputs, time, eyes);
        }
        if let Some(eye) = s.floor_eye.filter(|_| !s.tunnel && !s.ground_truth) {
            let head = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), s.head_pitch);
            let crossover = self.controller.gains.eye_crossover;
            let mean_velocity = self.mean.of(&e).velocity_world;
            let rate = self.mean.rate();
            (self.ground).correct(
                &eye,
                &mut e,
                &mean_velocity,
                &rate,
                &head,
                crossover,
                period,
            );
        }
        // the eyes' corrections move the estimate of the wingbeat as a whole
        self.mean.shift(
            e.position_world - uncorrected.0,
            e.velocity_world - uncorrected.1,
        );
        let rate = self.mean.rate();
        let estimate = if averaged { self.mean.of(&e) } else { e };
        self.estimator = Some(e);
        self.commands =
            self.controller
                .update(&estimate, &rate, &reference, &self.commands, period);
        self.mean = WingbeatMean::default();
        self.next_update += period;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mfi;

    #[test]
    fn the_commands_change_once_per_wingbeat_whatever_the_steps() {
        // at rest in hover, steps of three sizes in turn (none longer than the lead): each
        // wingbeat's update comes at the first communication point after the wingbeat's end
        // less the lead
        let model = mfi::insect_model();
        let trim = Commands {
            amplitude: model.trim_amplitude(),
            differential_amplitude: 0.0,
            offset: 0.0,
            split_cycle: 0.0,
        };
        let settings = Settings {
            tunnel: false,
            ground_truth: false,
            correction_time: 0.2,
            gyro_time_constant: 0.0,
            half_width: 0.05,
            ventral: false,
            head_pitch: 0.0,
            clearance: 0.05,
            crossover: None,
            ventral_start: 0.0,
            ventral_calibration: 0.0,
            head_stabilization_time: 0.0,
            floor_eye: None,
        };
        let mut pilot = Pilot::new(Controller::new(model), settings, trim, 0.0);
        let inputs = Inputs {
            readings: Readings {
                accelerometer: Vector3::new(0.0, 0.0, model.gravity),
                ..Default::default()
            },
            eyes: [0.0; 3],
            ventral_across: 0.0,
            ventral_contraction: 0.0,
            reference_position_world: Vector3::zeros(),
            reference_yaw: 0.0,
            reference_speed: 0.0,
            reference_image_motion: 0.0,
            truth: None,
        };
        let period = pilot.period();
        let steps = [1e-4, 0.37e-4, 2.5e-4];
        let (mut time, mut updates) = (0.0, Vec::new());
        for k in 0.. {
            let step = steps[k % 3];
            let before = pilot.next_update;
            pilot.step(&inputs, time, step);
            time += step;
            if pilot.next_update != before {
                updates.push((before, time));
            }
            if time > 0.1 {
                break;
            }
        }
        assert_eq!(updates.len(), 15, "{updates:?}");
        for (k, (end, at)) in updates.iter().enumerate() {
            assert!((end - (k + 1) as f64 * period).abs() < 1e-12);
            let due = end - LEAD * period;
            assert!(*at >= due - 1e-12 && *at < due + 2.5e-4, "{at} for {due}");
        }
        assert_eq!(pilot.commands, trim, "at rest the trim holds");
    }
}
