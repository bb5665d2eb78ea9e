//! The wingbeat-averaged model of a flapping insect near hover, its trim and its linearisation
//! (Deng, Schenato, Wu & Sastry 2006, IEEE T-RO 22(4), Part II, section III: the wing motion is a
//! few parameters per wingbeat; averaging the time-periodic dynamics over a wingbeat gives a
//! time-invariant system, which is linearised about hover for control design).
//!
//! **Averaging** (Khalil, Nonlinear Systems, 3rd ed., section 10.4): with the body state `x`
//! frozen over a wingbeat of period T, the averaged vector field is
//! `f_avg(x, u) = 1/T integral_0^T f(x, u, t) dt`; only the aerodynamic wrench depends on the
//! wing phase, so `f_avg` is the rigid body driven by the mean wrench of a wingbeat flown with the
//! wingbeat parameters `u` at the body's velocities. Gravity and the body damping are evaluated
//! at the frozen state. The mean is taken over the third wingbeat after the command is given (the
//! generator blends from rest in the first), at [`SAMPLES`] midpoints.
//!
//! **State** (12): position (world), velocity (world), the attitude's deviation from the trim
//! as a world-frame rotation vector `tilt` (`q = exp(tilt) q_trim`: roll-like about world x,
//! pitch-like about world y, yaw about world z, with the signs of docs/conventions.md), and the
//! angular velocity (body). **Inputs** (4): the controller's [`Commands`]: stroke amplitude,
//! differential amplitude (left minus right), stroke offset, split cycle (left `+s`, right `-s`).
//!
//! The Jacobians are central differences of `f_avg`, which is smooth in `x` and `u` (its
//! mean over a wingbeat smooths the strips' switching of flow direction): at the steps of
//! [`STATE_STEP`] their truncation error is below 1e-8 of each entry.

use nalgebra::{Complex, SMatrix, SVector, UnitQuaternion, Vector3};

use crate::aero::BladeElementModel;
use crate::body::{BodyState, RigidBody, Wrench};
use crate::control::Commands;
use crate::flight::{OpenLoopFlight, aerodynamic_wrench};
use crate::ode::Tolerance;
use crate::wing::WingKinematics;
use crate::wingbeat::{WingCommand, WingbeatCommand, WingbeatGenerator};

pub const STATES: usize = 12;
pub const INPUTS: usize = 4;
pub type StateVector = SVector<f64, STATES>;
pub type InputVector = SVector<f64, INPUTS>;
pub type StateMatrix = SMatrix<f64, STATES, STATES>;
pub type InputMatrix = SMatrix<f64, STATES, INPUTS>;

pub const STATE_NAMES: [&str; STATES] = [
    "position.x",
    "position.y",
    "position.z",
    "velocity.x",
    "velocity.y",
    "velocity.z",
    "tilt.x",
    "tilt.y",
    "tilt.z",
    "angular_velocity.x",
    "angular_velocity.y",
    "angular_velocity.z",
];
pub const STATE_UNITS: [&str; STATES] = [
    "m", "m", "m", "m/s", "m/s", "m/s", "rad", "rad", "rad", "rad/s", "rad/s", "rad/s",
];
pub const INPUT_NAMES: [&str; INPUTS] = [
    "amplitude",
    "differential_amplitude",
    "offset",
    "split_cycle",
];
pub const INPUT_UNITS: [&str; INPUTS] = ["rad", "rad", "rad", "1"];

/// Samples of the wingbeat in each mean (midpoint rule on a periodic integrand).
pub const SAMPLES: usize = 240;
/// Central-difference steps of the state (per block: m, m/s, rad, rad/s) and of the inputs.
pub const STATE_STEP: [f64; 4] = [1e-4, 1e-4, 1e-5, 1e-4];
pub const INPUT_STEP: f64 = 1e-5;

/// A flapping insect as the averaging sees it: its wings, its body, and the wingbeat whose
/// frequency, angle of attack and rotation timing stay fixed while the inputs change the rest.
#[derive(Clone, Debug)]
pub struct FlappingInsect {
    pub wings: BladeElementModel,
    pub body: RigidBody,
    pub nominal: WingbeatCommand,
    /// Fraction of a cycle a wing rotation takes (WingActuator's `rotation_duration`).
    pub rotation_duration: f64,
}

/// The hover trim: the wingbeat parameters and body attitude at which the mean wrench balances
/// gravity at rest.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Trim {
    pub commands: Commands,
    pub attitude: UnitQuaternion<f64>,
}

impl Trim {
    pub fn inputs(&self) -> InputVector {
        inputs(&self.commands)
    }
}

/// The input vector of commands (the inverse of [`commands`]).
pub fn inputs(c: &Commands) -> InputVector {
    InputVector::new(
        c.amplitude,
        c.differential_amplitude,
        c.offset,
        c.split_cycle,
    )
}

/// The commands of an input vector (amplitude, differential amplitude, offset, split cycle).
pub fn commands(u: &InputVector) -> Commands {
    Commands {
        amplitude: u[0],
        differential_amplitude: u[1],
        offset: u[2],
        split_cycle: u[3],
    }
}

/// The body state of the 12-vector `x` about the trim attitude.
pub fn body_state(x: &StateVector, trim_attitude: &UnitQuaternion<f64>) -> BodyState {
    let attitude = UnitQuaternion::from_scaled_axis(Vector3::new(x[6], x[7], x[8])) * trim_attitude;
    BodyState {
        position_world: Vector3::new(x[0], x[1], x[2]),
        velocity_body: attitude.inverse() * Vector3::new(x[3], x[4], x[5]),
        attitude,
        angular_velocity_body: Vector3::new(x[9], x[10], x[11]),
    }
}

/// The 12-vector of a body state about the trim attitude (the inverse of [`body_state`]).
pub fn state_vector(s: &BodyState, trim_attitude: &UnitQuaternion<f64>) -> StateVector {
    let tilt = (s.attitude * trim_attitude.inverse()).scaled_axis();
    let (p, v, w) = (
        s.position_world,
        s.velocity_world(),
        s.angular_velocity_body,
    );
    StateVector::from_column_slice(&[
        p.x, p.y, p.z, v.x, v.y, v.z, tilt.x, tilt.y, tilt.z, w.x, w.y, w.z,
    ])
}

/// `d tilt/dt` for the world angular velocity `omega`: the inverse left Jacobian of SO(3)
/// (Barfoot, State Estimation for Robotics, 2017, eq. 7.78), identity at zero tilt.
fn tilt_rate(tilt: &Vector3<f64>, omega_world: &Vector3<f64>) -> Vector3<f64> {
    let angle = tilt.norm();
    let cross = tilt.cross(omega_world);
    let second = if angle < 1e-8 {
        1.0 / 12.0
    } else {
        (1.0 - angle * 0.5 / (angle * 0.5).tan()) / (angle * angle)
    };
    omega_world - 0.5 * cross + second * tilt.cross(&cross)
}

impl FlappingInsect {
    /// The wingbeat command of the inputs (the controller's map: left `A + dA/2`, right
    /// `A - dA/2`, one offset, split cycles `+s` and `-s`).
    pub fn command(&self, c: &Commands) -> WingbeatCommand {
        let wing = |nominal: &WingCommand, side: f64| WingCommand {
            stroke_amplitude: c.amplitude + side * 0.5 * c.differential_amplitude,
            stroke_offset: c.offset,
            split_cycle: side * c.split_cycle,
            ..*nominal
        };
        let [left, right] = &self.nominal.wings;
        WingbeatCommand {
            frequency: self.nominal.frequency,
            wings: [wing(left, 1.0), wing(right, -1.0)],
        }
    }

    pub fn period(&self) -> f64 {
        1.0 / self.nominal.frequency
    }

    /// Both wings' kinematics at the [`SAMPLES`] midpoints of a wingbeat flown with `c` (the
    /// third after the command is given: the generator blends from rest in the first).
    pub fn wingbeat(&self, c: &Commands) -> Result<Vec<[WingKinematics; 2]>, String> {
        let command = self.command(c);
        let period = self.period();
        let mut generator = WingbeatGenerator::new(0.0, command, self.rotation_duration)?;
        (0..SAMPLES)
            .map(|k| {
                let t = (2.0 + (k as f64 + 0.5) / SAMPLES as f64) * period;
                generator.advance(t, &command)?;
                Ok(generator.kinematics(t))
            })
            .collect()
    }

    /// The rates of the 12-state in still air under the aerodynamic wrench `wrench(v_body,
    /// omega_body)`.
    fn rates(
        &self,
        x: &StateVector,
        trim_attitude: &UnitQuaternion<f64>,
        wrench: impl Fn(&Vector3<f64>, &Vector3<f64>) -> Wrench,
    ) -> StateVector {
        let s = body_state(x, trim_attitude);
        let (v_body, w) = (s.velocity_body, s.angular_velocity_body);
        let a = self
            .body
            .accelerations(&s, &wrench(&v_body, &w), &Vector3::zeros());
        // d(R v_b)/dt = R (dv_b/dt + omega x v_b)
        let acc = s.attitude * (a.velocity_body_rate + w.cross(&v_body));
        let tilt_dot = tilt_rate(&Vector3::new(x[6], x[7], x[8]), &(s.attitude * w));
        let (p, o) = (s.velocity_world(), a.angular_acceleration_body);
        StateVector::from_column_slice(&[
            p.x, p.y, p.z, acc.x, acc.y, acc.z, tilt_dot.x, tilt_dot.y, tilt_dot.z, o.x, o.y, o.z,
        ])
    }

    /// `f(x, t_k)`: the rates at the wing phase of one sample of the wingbeat.
    fn rates_at(
        &self,
        x: &StateVector,
        trim_attitude: &UnitQuaternion<f64>,
        kinematics: &[WingKinematics; 2],
    ) -> StateVector {
        self.rates(x, trim_attitude, |v, w| {
            aerodynamic_wrench(&self.wings, kinematics, v, w)
        })
    }

    /// The averaged rates `f_avg(x, u)` in still air, to second order in the wingbeat period
    /// (Sanders, Verhulst & Murdock, Averaging Methods in Nonlinear Dynamical Systems, 2007,
    /// section 2.9): `f_avg = <f> + <D_x f . U>`, with `U(x, t)` the zero-mean antiderivative
    /// of `f - <f>` (the state's ripple within the wingbeat) and `<.>` the mean over the
    /// wingbeat. The second term is how the ripple meets the wing phase: with rates that change
    /// within a fraction of a wingbeat (the MFI's roll damping is 66/s against 150 Hz) the
    /// first-order mean alone is 20% off in the roll-sway mode.
    pub fn averaged_rates(
        &self,
        x: &StateVector,
        u: &InputVector,
        trim_attitude: &UnitQuaternion<f64>,
    ) -> Result<StateVector, String> {
        self.averaged_to(x, u, trim_attitude, true)
    }

    /// [`FlappingInsect::averaged_rates`], or its first term alone, the mean `<f>`, unless
    /// `second_order` (a third of the cost: what the trim's first Jacobian is taken from).
    fn averaged_to(
        &self,
        x: &StateVector,
        u: &InputVector,
        trim_attitude: &UnitQuaternion<f64>,
        second_order: bool,
    ) -> Result<StateVector, String> {
        let wingbeat = self.wingbeat(&commands(u))?;
        let n = wingbeat.len() as f64;
        let Ripple { mean, at, .. } = self.ripple(x, trim_attitude, &wingbeat);
        if !second_order {
            return Ok(mean);
        }
        let mut second = StateVector::zeros();
        for (k, r) in wingbeat.iter().zip(&at) {
            // D_x f . r as a directional difference along r
            let h = 1e-3;
            second += (self.rates_at(&(x + r * h), trim_attitude, k)
                - self.rates_at(&(x - r * h), trim_attitude, k))
                / (2.0 * h);
        }
        Ok(mean + second / n)
    }

    /// The rates `f(x, t_k)` over `wingbeat`'s samples, their mean, and `U`, the zero-mean
    /// antiderivative of `f - <f>` (the state's ripple within the wingbeat), at each sample's
    /// midpoint and at the wingbeat's start.
    fn ripple(
        &self,
        x: &StateVector,
        trim_attitude: &UnitQuaternion<f64>,
        wingbeat: &[[WingKinematics; 2]],
    ) -> Ripple {
        let n = wingbeat.len() as f64;
        let f: Vec<StateVector> = wingbeat
            .iter()
            .map(|k| self.rates_at(x, trim_attitude, k))
            .collect();
        let mean = f.iter().sum::<StateVector>() / n;
        // the integral of the ripple from the start, at each midpoint; then its mean removed
        let dt = self.period() / n;
        let mut integral = StateVector::zeros();
        let mut at: Vec<StateVector> = f
            .iter()
            .map(|fk| {
                let at = integral + (fk - mean) * (0.5 * dt);
                integral += (fk - mean) * dt;
                at
            })
            .collect();
        let integral_mean = at.iter().sum::<StateVector>() / n;
        for u in &mut at {
            *u -= integral_mean;
        }
        Ripple {
            mean,
            at,
            start: -integral_mean,
        }
    }

    /// The mean aerodynamic wrench of a wingbeat flown with `c`, the body moving at
    /// `air_velocity_body` and turning at `angular_velocity_body` (frozen).
    pub fn mean_wrench(
        &self,
        c: &Commands,
        air_velocity_body: &Vector3<f64>,
        angular_velocity_body: &Vector3<f64>,
    ) -> Result<Wrench, String> {
        let wingbeat = self.wingbeat(c)?;
        let mut sum = Wrench::default();
        for kinematics in &wingbeat {
            let w = aerodynamic_wrench(
                &self.wings,
                kinematics,
                air_velocity_body,
                angular_velocity_body,
            );
            sum.force_body += w.force_body;
            sum.torque_body += w.torque_body;
        }
        let n = wingbeat.len() as f64;
        Ok(Wrench {
            force_body: sum.force_body / n,
            torque_body: sum.torque_body / n,
        })
    }

    /// The hover trim: stroke amplitude, stroke offset and body pitch for which the averaged
    /// forward and vertical accelerations and pitch acceleration vanish at rest (the lateral ones
    /// vanish by the wings' symmetry), starting from `commands` and `pitch` (nose down positive).
    /// Broyden's method (Broyden 1965, Math. Comp. 19(92), "A class of methods for solving
    /// nonlinear simultaneous equations"): the Jacobian is taken once, by central differences of
    /// the first-order mean, and then corrected by each step's change of the residual. The root is
    /// Newton's to the tolerance, for the three insects in 8-11 evaluations of the residual where
    /// Newton with central differences at every iterate took 29-33 (the most of the controller's
    /// design at initialisation).
    pub fn trim(&self, commands: Commands, pitch: f64) -> Result<Trim, String> {
        let mut z = nalgebra::Vector3::new(commands.amplitude, commands.offset, pitch);
        let at = |z: &Vector3<f64>| Trim {
            commands: Commands {
                amplitude: z[0],
                differential_amplitude: 0.0,
                offset: z[1],
                split_cycle: 0.0,
            },
            attitude: UnitQuaternion::from_euler_angles(0.0, z[2], 0.0),
        };
        // residual in m/s^2, with the pitch acceleration as the lift's moment arm R times it
        let arm = self.wings.geometry().length;
        let residual_to = |z: &Vector3<f64>, second_order| -> Result<Vector3<f64>, String> {
            let (t, x) = (at(z), StateVector::zeros());
            let r = self.averaged_to(&x, &t.inputs(), &t.attitude, second_order)?;
            Ok(Vector3::new(r[3], r[5], r[10] * arm))
        };
        let mut jacobian = nalgebra::Matrix3::zeros();
        for j in 0..3 {
            let mut dz = Vector3::zeros();
            dz[j] = INPUT_STEP;
            let column = (residual_to(&(z + dz), false)? - residual_to(&(z - dz), false)?)
                / (2.0 * INPUT_STEP);
            jacobian.set_column(j, &column);
        }
        let residual = |z: &Vector3<f64>| residual_to(z, true);
        let tolerance = 1e-10 * self.body.gravity();
        let mut r = residual(&z)?;
        for _ in 0..30 {
            if r.norm() < tolerance {
                return Ok(at(&z));
            }
            let step = jacobian.lu().solve(&-r).ok_or(
                "the trim's Jacobian is singular: amplitude, offset and pitch do not move the mean wrench",
            )?;
            // a step of at most 0.2 rad in any of them
            let dz = step * (0.2 / step.amax()).min(1.0);
            z += dz;
            let next = residual(&z)?;
            // Broyden's update: the least change of the Jacobian that maps dz to the change of r
            jacobian += (next - r - jacobian * dz) * dz.transpose() / dz.norm_squared();
            r = next;
        }
        Err(format!(
            "no hover trim found from amplitude {:.3} rad, offset {:.3} rad, pitch {:.3} rad: \
             the insect may not lift its weight at this wingbeat",
            commands.amplitude, commands.offset, pitch
        ))
    }

    /// Column `j` of the linearisation's `A` about `trim` (the rates' central difference along
    /// state `j`), for a design that needs only some ([`FlappingInsect::linearize`] has all).
    pub fn state_column(&self, trim: &Trim, j: usize) -> Result<StateVector, String> {
        let (x0, u0) = (StateVector::zeros(), trim.inputs());
        let f = |x: &StateVector| self.averaged_rates(x, &u0, &trim.attitude);
        let h = STATE_STEP[j / 3];
        let mut dx = StateVector::zeros();
        dx[j] = h;
        Ok((f(&(x0 + dx))? - f(&(x0 - dx))?) / (2.0 * h))
    }

    /// The averaged model linearised about `trim`: `x_dot = A x + B u` in deviations.
    pub fn linearize(&self, trim: &Trim) -> Result<LinearModel, String> {
        let (x0, u0) = (StateVector::zeros(), trim.inputs());
        let f = |x: &StateVector, u: &InputVector| self.averaged_rates(x, u, &trim.attitude);
        let mut a = StateMatrix::zeros();
        for j in 0..STATES {
            a.set_column(j, &self.state_column(trim, j)?);
        }
        let mut b = InputMatrix::zeros();
        for j in 0..INPUTS {
            let mut du = InputVector::zeros();
            du[j] = INPUT_STEP;
            let column = (f(&x0, &(u0 + du))? - f(&x0, &(u0 - du))?) / (2.0 * INPUT_STEP);
            b.set_column(j, &column);
        }
        Ok(LinearModel {
            a,
            b,
            trim: *trim,
            period: self.period(),
        })
    }
}

/// See [`FlappingInsect::ripple`].
struct Ripple {
    mean: StateVector,
    at: Vec<StateVector>,
    start: StateVector,
}

impl FlappingInsect {
    /// The check of the averaging, independent of it: the map of the 12-state over `wingbeats`
    /// wingbeats of full flapping flight (blade elements at every integrator stage, the
    /// Dormand-Prince body at `tolerance`) from the trim at rest with the trim's wingbeat under
    /// way, by central differences over the initial state. The flights start from the trim plus
    /// the ripple at the wingbeat's start (the averaging's `U`), on the periodic orbit to the
    /// averaging's order: from the mean state itself the flight drifts by the ripple's offset,
    /// which a perturbation of the heading turns into a spurious exponent of the heading (with
    /// the added mass's pitch moment at the wingbeat, -0.65/s for Drosophila against 0). Its eigenvalues `mu` are the Floquet
    /// multipliers; `ln(mu) / (wingbeats T)` are what the eigenvalues of A approximate.
    pub fn flapping_map(
        &self,
        trim: &Trim,
        wingbeats: usize,
        tolerance: Tolerance,
    ) -> Result<StateMatrix, String> {
        let flight = OpenLoopFlight {
            wings: self.wings.clone(),
            body: self.body.clone(),
            command: self.command(&trim.commands),
            rotation_duration: self.rotation_duration,
            wind_world: Vector3::zeros(),
        };
        let period = self.period();
        let mut generator = WingbeatGenerator::new(0.0, flight.command, self.rotation_duration)?;
        generator.advance(2.0 * period, &flight.command)?;
        let start = self
            .ripple(
                &StateVector::zeros(),
                &trim.attitude,
                &self.wingbeat(&trim.commands)?,
            )
            .start;
        let end = |x: &StateVector| -> Result<StateVector, String> {
            let s = body_state(&(start + x), &trim.attitude);
            let (s, _) = flight.fly(generator.clone(), s, wingbeats as f64 * period, tolerance)?;
            Ok(state_vector(&s, &trim.attitude) - start)
        };
        let mut map = StateMatrix::zeros();
        for j in 0..STATES {
            let h = STATE_STEP[j / 3];
            let mut dx = StateVector::zeros();
            dx[j] = h;
            map.set_column(j, &((end(&dx)? - end(&-dx)?) / (2.0 * h)));
        }
        Ok(map)
    }
}

/// An eigenvalue of the averaged model and its partner among the Floquet exponents of flapping.
pub type Pair = (Complex<f64>, Complex<f64>);

/// Each eigenvalue of A beside the Floquet exponent of full flapping nearest to it (from the
/// flapping map over `wingbeats` wingbeats at a tolerance far below the differences' steps),
/// in the order of [`LinearModel::modes`].
pub fn against_flapping(
    insect: &FlappingInsect,
    model: &LinearModel,
    wingbeats: usize,
) -> Result<Vec<Pair>, String> {
    let tolerance = Tolerance {
        relative: 1e-10,
        absolute: 1e-13,
    };
    let map = insect.flapping_map(&model.trim, wingbeats, tolerance)?;
    let mut flapping = floquet_exponents(&map, wingbeats as f64 * model.period);
    Ok(model
        .modes()
        .iter()
        .map(|mode| {
            let lambda = mode.eigenvalue;
            let nearest = (0..flapping.len())
                .min_by(|&i, &j| {
                    (flapping[i] - lambda)
                        .norm()
                        .total_cmp(&(flapping[j] - lambda).norm())
                })
                .expect("as many exponents as eigenvalues");
            (lambda, flapping.remove(nearest))
        })
        .collect())
}

/// Whether the eigenvalues of A agree with their partners in full flapping: each within 5%,
/// and each neutral mode's (position, heading: exactly zero in A) below 5% of the slowest other
/// mode (the unit multipliers of the flapping map carry the differences' noise, amplified where
/// the heading couples into position). Modes with `|lambda| T` above `fast` are left out: the
/// averaging assumes a state that changes little within a wingbeat. Returns the disagreements.
pub fn disagreements(pairs: &[Pair], period: f64, fast: f64) -> Vec<Pair> {
    let neutral = |l: &Complex<f64>| l.norm() < 1e-6;
    let slowest = pairs
        .iter()
        .filter(|(l, _)| !neutral(l))
        .map(|(l, _)| l.norm())
        .fold(f64::INFINITY, f64::min);
    pairs
        .iter()
        .filter(|(l, f)| {
            if neutral(l) {
                f.norm() >= 0.05 * slowest
            } else {
                l.norm() * period <= fast && (f - l).norm() > 0.05 * l.norm()
            }
        })
        .copied()
        .collect()
}

/// `ln(mu) / duration` for the eigenvalues `mu` of a map over `duration`: the rates of the
/// continuous system it samples.
pub fn floquet_exponents(map: &StateMatrix, duration: f64) -> Vec<Complex<f64>> {
    map.complex_eigenvalues()
        .iter()
        .map(|mu| mu.ln() / duration)
        .collect()
}

/// `x_dot = A x + B u` about a hover trim, x and u the deviations from it.
#[derive(Clone, Debug, PartialEq)]
pub struct LinearModel {
    pub a: StateMatrix,
    pub b: InputMatrix,
    pub trim: Trim,
    /// The wingbeat period T [s], the sampling time of a law that acts once per wingbeat.
    pub period: f64,
}

/// One eigenvalue of A with its eigenvector: a mode of the averaged dynamics.
#[derive(Clone, Debug, PartialEq)]
pub struct Mode {
    pub eigenvalue: Complex<f64>,
    /// Unit-norm eigenvector over the states (complex for an oscillatory mode).
    pub shape: SVector<Complex<f64>, STATES>,
}

impl Mode {
    pub fn unstable(&self) -> bool {
        self.eigenvalue.re > 0.0
    }

    /// `1/|Re lambda|` [s]: the e-folding time of growth (unstable) or decay.
    pub fn time_constant(&self) -> f64 {
        1.0 / self.eigenvalue.re.abs()
    }

    /// The period of an oscillatory mode [s], `2 pi / |Im lambda|`.
    pub fn period(&self) -> Option<f64> {
        (self.eigenvalue.im.abs() > 1e-9 * self.eigenvalue.norm())
            .then(|| std::f64::consts::TAU / self.eigenvalue.im.abs())
    }

    /// The states that carry the mode, largest first: those within a tenth of the largest
    /// component, after scaling each by `scale` (the size of a typical deviation of it).
    pub fn carried_by(&self, scale: &StateVector) -> Vec<&'static str> {
        let weight: Vec<f64> = (0..STATES)
            .map(|i| self.shape[i].norm() / scale[i])
            .collect();
        let largest = weight.iter().cloned().fold(0.0, f64::max);
        let mut states: Vec<usize> = (0..STATES)
            .filter(|&i| weight[i] >= 0.1 * largest)
            .collect();
        states.sort_by(|&i, &j| weight[j].total_cmp(&weight[i]));
        states.into_iter().map(|i| STATE_NAMES[i]).collect()
    }
}

impl LinearModel {
    /// The eigenvalues of A with their eigenvectors, sorted by real part, largest first; each
    /// eigenvector is the null vector of `A - lambda I` (its smallest right singular vector).
    pub fn modes(&self) -> Vec<Mode> {
        let a = self.a.map(|x| Complex::new(x, 0.0));
        let mut modes: Vec<Mode> = self
            .a
            .complex_eigenvalues()
            .iter()
            .map(|&lambda| {
                let shifted = a - SMatrix::<Complex<f64>, STATES, STATES>::identity() * lambda;
                let svd = shifted.svd(false, true);
                let v_t = svd.v_t.expect("asked for");
                let smallest = svd.singular_values.imin();
                Mode {
                    eigenvalue: lambda,
                    shape: v_t.row(smallest).adjoint(),
                }
            })
            .collect();
        modes.sort_by(|m, n| n.eigenvalue.re.total_cmp(&m.eigenvalue.re));
        modes
    }
}
