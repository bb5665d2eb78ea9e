//! Position hold in hover from the floor's image motion (docs/physics.md, Control): flies and
//! bees hold station and gauge their travel by the translational optic flow of the ground below,
//! the ground speed over the height (Srinivasan, Zhang, Lehrer & Collett 1996, "Honeybee
//! navigation en route to the goal: visual flight control and odometry", J. Exp. Biol.
//! 199:237-244). The ventral eye's two rows of Reichardt detectors, one along the body's x
//! axis and one along its y axis, look straight down at a plaid floor ([`crate::vision::Tunnel::floor_plaid`]); each
//! row's mean response is a known function of the ground speed along it, and the difference of
//! its halves of the climb rate (the image of a nearing floor expands). The controller inverts
//! that function ([`FloorEye::motion`]) and the estimator fuses the speeds with the accelerometer
//! ([`crate::control::Estimator::correct_velocity`]): the position it holds is the integrated
//! image motion, an odometer without drift of its own.
//!
//! **The rows' mean response** (photoreceptors without the band-pass, sine stripes of period P
//! and contrast c, each plaid component at c/2, mean luminance L0, receptors `dphi` apart with a
//! Gaussian acceptance of standard deviation `sigma`): receptor i looks `alpha_i` off the nadir,
//! so at height h it sees the floor at `h tan(alpha_i)` along its row, blurred over
//! `sigma h / cos^2(alpha_i)`, its stripes' amplitude `m_i = c/2 L0 exp(-(k sigma h /
//! cos^2 alpha_i)^2 / 2)`, `k = 2 pi / P`. The eye moving at u along the row and climbing at w,
//! receptor i's phase advances at `k (u + w tan alpha_i)`; a detector of neighbours A, B (A the
//! farther forward or left) then responds on average with
//! `S_AB g(k tau (u + w tan alpha_AB))`, `S_AB = m_A m_B sin(k h (tan alpha_A - tan alpha_B))`,
//! `g(x) = x / (1 + x^2)` (the Reichardt detector's tuning, tau its delay; alpha_AB the pair's
//! middle). The plaid's other component is common to a row's receptors and cancels from the
//! mean. The photoreceptors' high-pass is left out of the hover's eyes: below its corner times
//! P (20 mm/s at 1 Hz and 20 mm) it makes the response fall as the cube of the speed, and a
//! drift of millimetres per second would go unseen.

use nalgebra::{UnitQuaternion, Vector3};

use crate::control::Estimator;
use crate::state::StateVisitor;
use crate::vision::LowPass;

/// What the controller knows of its ventral eye and the floor below it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FloorEye {
    /// The floor's stripe period [m], contrast [1] and mean luminance (the responses' unit).
    pub period: f64,
    pub contrast: f64,
    pub mean_luminance: f64,
    /// Detectors per row, the receptors' spacing [rad] and acceptance (full width at half
    /// maximum) [rad], the detectors' delay [s].
    pub detectors: usize,
    pub spacing: f64,
    pub acceptance: f64,
    pub delay: f64,
    /// The floor's height (world z) [m].
    pub floor_height: f64,
    /// The head's gaze stabilisation time [s] (0: the eyes fixed to the body).
    pub stabilization_time: f64,
}

/// FWHM over the standard deviation of a Gaussian: `2 sqrt(2 ln 2)`.
const FWHM_PER_SIGMA: f64 = 2.354_820_045_030_949;

/// The detector's tuning `x / (1 + x^2)` and its slope.
fn tuning(x: f64) -> f64 {
    x / (1.0 + x * x)
}

fn tuning_slope(x: f64) -> f64 {
    (1.0 - x * x) / (1.0 + x * x).powi(2)
}

impl FloorEye {
    /// The ground speed of the detectors' peak response, `k tau u = 1`.
    pub fn peak_speed(&self) -> f64 {
        1.0 / (self.wavenumber() * self.delay)
    }

    fn wavenumber(&self) -> f64 {
        std::f64::consts::TAU / self.period
    }

    /// Each detector's weight `S_AB` and the tangent of its middle's angle off the nadir at
    /// height `h` (positive toward A: forward, or left).
    fn detectors(&self, h: f64) -> impl Iterator<Item = (f64, f64)> + '_ {
        let (k, n) = (self.wavenumber(), self.detectors);
        let sigma = self.acceptance / FWHM_PER_SIGMA;
        let angle = move |i: usize| (0.5 * n as f64 - i as f64) * self.spacing;
        let amplitude = move |a: f64| {
            let blur = k * sigma * h / a.cos().powi(2);
            0.5 * self.contrast * self.mean_luminance * (-0.5 * blur * blur).exp()
        };
        (0..n).map(move |i| {
            let (a, b) = (angle(i), angle(i + 1));
            let weight = amplitude(a) * amplitude(b) * (k * h * (a.tan() - b.tan())).sin();
            (weight, (0.5 * (a + b)).tan())
        })
    }

    /// A row's mean response and its halves' difference (the contraction) at height `h`
    /// moving at `u` along the row and climbing at `w` [m/s].
    pub fn response(&self, h: f64, u: f64, w: f64) -> (f64, f64) {
        let scale = self.wavenumber() * self.delay;
        self.detectors(h)
            .fold((0.0, 0.0), |(sum, contraction), (weight, tan)| {
                let r = weight * tuning(scale * (u + w * tan));
                (sum + r, contraction + tan.signum() * r)
            })
    }

    /// The ground speeds along the rows and the climb rate from the rows' mean responses
    /// `rows` and their summed contraction at height `h`, by inverting [`FloorEye::response`]
    /// to first order in the climb. A response below the detectors' peak is given by a speed
    /// below the peak (`k tau u = x`) and one above it (`1 / x`); the one nearer the
    /// `expected` speeds (the inertial estimate's) is taken. `None` where the response exceeds
    /// the model's peak.
    pub fn motion(
        &self,
        h: f64,
        rows: [f64; 2],
        contraction: f64,
        expected: [f64; 2],
    ) -> Option<([f64; 2], f64)> {
        let scale = self.wavenumber() * self.delay;
        let (total, spread) = self.detectors(h).fold((0.0, 0.0), |(t, s), (weight, tan)| {
            (t + weight, s + weight * tan.abs())
        });
        let mut speeds = [0.0; 2];
        let mut slopes = 0.0;
        for ((speed, r), expected) in speeds.iter_mut().zip(rows).zip(expected) {
            // y = x / (1 + x^2): x on the rising branch |x| <= 1, or 1 / x beyond
            let y = r / total;
            if !y.is_finite() || 4.0 * y * y > 1.0 {
                return None;
            }
            let rising = 2.0 * y / (1.0 + (1.0 - 4.0 * y * y).sqrt());
            let x = if rising != 0.0
                && (1.0 / rising - scale * expected).abs() < (rising - scale * expected).abs()
            {
                1.0 / rising
            } else {
                rising
            };
            *speed = x / scale;
            slopes += tuning_slope(x);
        }
        let climb = contraction / (scale * spread * slopes);
        climb.is_finite().then_some((speeds, climb))
    }
}

/// The wingbeat's rotational image motion (the eyes' rate times the height) beyond which its
/// responses are not used, as a fraction of the detectors' peak speed: there the rotation, not
/// the ground speed, sets where on the tuning curve the detectors work.
const GATE: f64 = 0.5;

/// Wingbeat means of the ventral eye's rows and contraction, and the hover's use of them.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct GroundFlow {
    /// Time integrals over the present wingbeat of the along and across rows' responses and of
    /// the contraction, and its duration [s].
    pub sums: [f64; 3],
    pub duration: f64,
    /// The eyes' rotation rate, body frame: the body's through the head's gaze stabilisation.
    pub gaze_rate: Vector3<f64>,
    /// The image motion the estimate predicts, through the detectors' delay filter: along and
    /// across the rows and the climb [m/s], and the rotation's share of the first two.
    pub predicted: Vector3<f64>,
    pub predicted_rotation: [f64; 2],
}

impl GroundFlow {
    pub fn add(&mut self, responses: [f64; 3], dt: f64) {
        for (sum, r) in self.sums.iter_mut().zip(responses) {
            *sum += r * dt;
        }
        self.duration += dt;
    }

    /// Corrects the estimate's velocity by the ground's motion the wingbeat's responses read, at
    /// `crossover` [rad/s] over the wingbeat `period`, and starts the next wingbeat's sums.
    /// `rate_body` is the wingbeat's mean body rate, whose rotation of the eye moves the floor's
    /// image too, `head` the eyes' attitude on the body, `mean_velocity_world` the estimate's
    /// mean velocity over the wingbeat (the responses are the wingbeat's means; the estimate at
    /// the update carries the wingbeat's ripple at the update's phase, the MFI's forward
    /// velocity +-16 mm/s, the same every wingbeat, which would otherwise read as a steady
    /// error).
    ///
    /// A detector answers a change of the image motion through its delay filter: to first
    /// order in the motion its mean output is `k tau sin(k dx) LP(u)`, the image speed `u`
    /// through the delay's low-pass, so the reading lags the motion by the delay (35 ms). The
    /// reading is therefore compared with the image motion the estimate predicts, through the
    /// same low-pass, and the difference corrects the estimate. Compared instead with the
    /// motion of this instant, the eye's own rotation, which the reading shows late and small,
    /// was taken for ground speed: Drosophila's attitude loops (18 Hz) rock its body at 25 Hz,
    /// whose image motion through the gaze stabilisation, 30 mm/s at 0.1 m, the detectors
    /// attenuate five-fold, and its hover oscillated by +-2.5 mm at 2 Hz on the misread speed.
    #[allow(clippy::too_many_arguments)]
    pub fn correct(
        &mut self,
        eye: &FloorEye,
        estimate: &mut Estimator,
        mean_velocity_world: &Vector3<f64>,
        rate_body: &Vector3<f64>,
        head: &UnitQuaternion<f64>,
        crossover: f64,
        period: f64,
    ) {
        let [along, across, contraction] = self.sums.map(|s| s / self.duration);
        // the eyes turn with the body through the head's low-pass (OpticFlow's)
        self.gaze_rate = match eye.stabilization_time {
            0.0 => *rate_body,
            tau => self.gaze_rate + LowPass::gain(period, tau) * (rate_body - self.gaze_rate),
        };
        let rate_body = self.gaze_rate;
        (self.sums, self.duration) = ([0.0; 3], 0.0);
        let h = estimate.position_world.z - eye.floor_height;
        if h.is_nan() || h <= 0.0 {
            return;
        }
        // a nose-down pitch rate sweeps the view backward as flying backward would, a roll to
        // the right (right wing down) sweeps it left as flying left would
        let rate_eye = head.inverse() * rate_body;
        let heading = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), estimate.angles.z);
        let rotation = [-rate_eye.y * h, rate_eye.x * h];
        let motion =
            heading.inverse() * mean_velocity_world + Vector3::new(rotation[0], rotation[1], 0.0);
        let delay = LowPass::gain(period, eye.delay);
        self.predicted += delay * (motion - self.predicted);
        for (p, r) in self.predicted_rotation.iter_mut().zip(rotation) {
            *p += delay * (r - *p);
        }
        let rotating = self.predicted_rotation.map(f64::abs);
        if rotating[0].max(rotating[1]) > GATE * eye.peak_speed() {
            return;
        }
        let predicted = self.predicted;
        let expected = [predicted.x, predicted.y];
        let Some(([u_x, u_y], climb)) = eye.motion(h, [along, across], contraction, expected)
        else {
            return;
        };
        let unexplained = heading * (Vector3::new(u_x, u_y, climb) - predicted);
        for axis in 0..3 {
            let v = estimate.velocity_world[axis];
            estimate.correct_velocity(axis, v + unexplained[axis], crossover, period);
        }
    }

    pub fn state(&mut self, v: &mut impl StateVisitor) -> Result<(), String> {
        v.fields(&mut self.sums)?;
        v.field(&mut self.duration)?;
        v.fields(self.gaze_rate.as_mut_slice())?;
        v.fields(self.predicted.as_mut_slice())?;
        v.fields(&mut self.predicted_rotation)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::environment::Environment;
    use crate::vision::{Eye, EyeGeometry, Filters, Grating, Row, Tunnel, Waveform};
    use std::f64::consts::{FRAC_PI_2, PI};

    const EYE: FloorEye = FloorEye {
        period: 0.02,
        contrast: 1.0,
        mean_luminance: 1.0,
        detectors: 20,
        spacing: 1.5 * PI / 180.0,
        acceptance: 1.5 * PI / 180.0,
        delay: 0.035,
        floor_height: -0.1,
        stabilization_time: 0.0,
    };

    /// The two rows' mean responses and their contraction over 4 s after 1 s, moving at
    /// `velocity` from the origin, as the OpticFlow unit traces them.
    fn traced(velocity: Vector3<f64>, rate: Vector3<f64>) -> [f64; 3] {
        let stripes = Grating {
            period: EYE.period,
            contrast: EYE.contrast,
            mean_luminance: EYE.mean_luminance,
            waveform: Waveform::Sine,
            drift_speed: 0.0,
        };
        let scene = Tunnel {
            geometry: Environment::new(None, Some(EYE.floor_height), None).unwrap(),
            left_wall: stripes,
            right_wall: stripes,
            floor: stripes,
            ceiling: stripes,
            floor_plaid: true,
            background: 1.0,
        };
        let filters = Filters {
            photoreceptor: None,
            delay: EYE.delay,
        };
        let mut rows = [PI, -FRAC_PI_2].map(|azimuth| {
            Eye::new(EyeGeometry {
                azimuth,
                elevation: -FRAC_PI_2,
                row: Row::Elevation,
                detectors: EYE.detectors,
                spacing: EYE.spacing,
                acceptance: EYE.acceptance,
            })
        });
        let dt = 5e-4;
        let mut sums = [0.0; 3];
        for k in 0..10000 {
            let t = k as f64 * dt;
            let (p, q) = (velocity * t, UnitQuaternion::from_scaled_axis(rate * t));
            let [along, across] = rows
                .each_mut()
                .map(|eye| eye.update(&scene, &p, &q, t, dt, &filters));
            let contraction: f64 = rows.iter().map(Eye::contraction).sum();
            if k >= 2000 {
                for (s, r) in sums.iter_mut().zip([along, across, contraction]) {
                    *s += r / 8000.0;
                }
            }
        }
        sums
    }

    #[test]
    fn the_rows_read_the_ground_speed_and_the_climb() {
        for velocity in [
            Vector3::new(0.01, 0.0, 0.0),
            Vector3::new(-0.01, 0.02, 0.0),
            Vector3::new(0.0, 0.0, 0.005),
        ] {
            let [along, across, contraction] = traced(velocity, Vector3::zeros());
            let h = -EYE.floor_height + 3.0 * velocity.z;
            // the model's rows against the traced ones (a level flight: the climb moves the
            // rows' mean by its second order, which the model leaves out)
            if velocity.z == 0.0 {
                let [x, y] = [velocity.x, velocity.y].map(|u| EYE.response(h, u, 0.0).0);
                assert!(
                    (x - along).abs() < 0.01 * along.abs().max(across.abs()),
                    "{x} {along}"
                );
                assert!(
                    (y - across).abs() < 0.01 * along.abs().max(across.abs()),
                    "{y} {across}"
                );
            }
            let ([u_x, u_y], climb) = EYE
                .motion(h, [along, across], contraction, [velocity.x, velocity.y])
                .unwrap();
            assert!((u_x - velocity.x).abs() < 0.1 * velocity.norm(), "{u_x}");
            assert!((u_y - velocity.y).abs() < 0.1 * velocity.norm(), "{u_y}");
            assert!(
                (climb - velocity.z).abs() < 0.1 * velocity.norm(),
                "{climb}"
            );
        }
    }

    #[test]
    fn a_slow_turn_reads_as_the_ground_speed_its_sweep_makes() {
        // pitching nose down at q sweeps the view backward at q h, as flying backward would;
        // rolling right wing down at p sweeps it left at p h, as flying left would (the signs
        // the hover's correction takes; within 25%: over the 4 s window the slow sweep covers
        // less than one stripe, so the row's end receptors' ripple is not averaged out)
        let h = -EYE.floor_height;
        let [along, across, _] = traced(Vector3::zeros(), Vector3::new(0.01, 0.02, 0.0));
        let ([u_x, u_y], _) = EYE
            .motion(h, [along, across], 0.0, [-0.1 * h, 0.05 * h])
            .unwrap();
        assert!((u_x + 0.02 * h).abs() < 0.25 * 0.02 * h, "{u_x} {u_y}");
        assert!((u_y - 0.01 * h).abs() < 0.25 * 0.01 * h, "{u_y}");
    }
}
