//! Electromechanical wing drive (Deng et al. 2006 Part I; docs/physics.md, Electromechanical
//! drive): a piezoelectric actuator (force proportional to voltage, with its own stiffness) drives
//! each wing through a transmission (four-bar and slider-crank, taken as a ratio n of stroke angle
//! to actuator displacement), and the wing-thorax is a second-order system resonant near the
//! wingbeat frequency, damped by the structure and loaded by the air:
//!
//! `(J + J_a) phi_dd + (J w0 / Q) phi_d + k phi = a V / n + M_air`, with
//! `k = k_p / n^2` (the actuator's stiffness seen at the wing), `J = k / w0^2` (the inertia that
//! puts the resonance at the designed `w0`), `a = F_blocking / V_max`, and the air's moment about
//! the stroke axis `M_air` and added inertia `J_a` ([`AirLoad`]): those of the Aerodynamics unit
//! when coupled, else the internal quadratic damping `M_air = -b_aero phi_d |phi_d|`, `J_a = 0`.
//!
//! The drive inverts that equation ([`Thorax::required_voltage`]): the voltage that makes the
//! stroke follow a commanded waveform exactly is `V = n/a ((J + J_a) phi_dd + (J w0/Q) phi_d +
//! k phi - M_air)` along the waveform, every harmonic through the inverse of the thorax's
//! response, magnitude and phase (at resonance the voltage leads the stroke by 90 deg), limited
//! to `+-V_max`. A command whose steady wingbeat would need more is not clipped but flown
//! within the limit ([`Thorax::achievable`]): its stroke offset and split cycle scaled down,
//! signs kept, the amplitude only where the symmetric stroke alone needs more; the
//! controller asks the same model what it may command ([`Thorax::split_cycle_limit`],
//! [`Thorax::stroke_offset_limit`]).
//!
//! The electrical side is a transducer with capacitance C: `I = C dV/dt + a dx/dt`, so the
//! electrical energy drawn is `C (V1^2 - V0^2)/2` for the charge of every voltage change plus the
//! mechanical work `(a V / n) phi_d dt`; over whole wingbeats the first term cancels.

use std::f64::consts::PI;

use crate::wingbeat::{WingCommand, steady_stroke};

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Thorax {
    /// Designed wing-thorax resonance [Hz].
    pub resonance: f64,
    /// Quality factor of the structure alone (no air) [1].
    pub quality_factor: f64,
    /// Piezo blocking force at `max_voltage` [N] (Fearing's MFI actuators: 43 mN).
    pub blocking_force: f64,
    /// Piezo stiffness [N/m] (122 N/m).
    pub actuator_stiffness: f64,
    /// Drive voltage limit [V] (150 V).
    pub max_voltage: f64,
    /// The voltage the supply's bus gives the drive [V]: it applies at most the smaller of this
    /// and `max_voltage` (infinite: no supply limit; the force per volt stays that of the
    /// actuator at `max_voltage`).
    pub bus_voltage: f64,
    /// Transmission ratio: stroke angle per actuator displacement [rad/m].
    pub transmission_ratio: f64,
    /// Quadratic aerodynamic damping of the stroke [N m s^2].
    pub aero_damping: f64,
    /// Actuator capacitance [F].
    pub capacitance: f64,
}

/// Stroke angle and rate of one wing.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StrokeState {
    pub angle: f64,
    pub rate: f64,
}

impl Thorax {
    pub fn validate(&self) -> Result<(), String> {
        for (name, value) in [
            ("resonance", self.resonance),
            ("quality factor", self.quality_factor),
            ("blocking force", self.blocking_force),
            ("actuator stiffness", self.actuator_stiffness),
            ("maximum voltage", self.max_voltage),
            ("transmission ratio", self.transmission_ratio),
        ] {
            if value.is_nan() || value <= 0.0 {
                return Err(format!("thorax {name} must be positive, got {value}"));
            }
        }
        Ok(())
    }

    fn omega0(&self) -> f64 {
        2.0 * PI * self.resonance
    }

    /// Stiffness seen at the wing [N m/rad].
    pub fn stiffness(&self) -> f64 {
        self.actuator_stiffness / self.transmission_ratio.powi(2)
    }

    pub fn inertia(&self) -> f64 {
        self.stiffness() / self.omega0().powi(2)
    }

    /// Actuator force per volt [N/V].
    fn force_per_volt(&self) -> f64 {
        self.blocking_force / self.max_voltage
    }

    /// Torque on the wing at drive voltage `voltage` [N m].
    pub fn torque(&self, voltage: f64) -> f64 {
        self.force_per_volt() * voltage / self.transmission_ratio
    }

    /// Static stroke per volt [rad/V]: `a n / k_p`.
    pub fn static_gain(&self) -> f64 {
        self.force_per_volt() * self.transmission_ratio / self.actuator_stiffness
    }

    /// Damping coefficient of the structure alone, `J w0 / Q` [N m s].
    pub fn structural_damping(&self) -> f64 {
        self.inertia() * self.omega0() / self.quality_factor
    }

    /// The internal model of the air at stroke rate `rate`: quadratic damping, no added inertia.
    pub fn internal_air(&self, rate: f64) -> AirLoad {
        AirLoad {
            moment: -self.aero_damping * rate * rate.abs(),
            added_inertia: 0.0,
        }
    }

    /// Stroke acceleration at `state` under `voltage` and the air's `load`.
    pub fn acceleration(&self, state: &StrokeState, voltage: f64, load: &AirLoad) -> f64 {
        (self.torque(voltage)
            - self.structural_damping() * state.rate
            - self.stiffness() * state.angle
            + load.moment)
            / (self.inertia() + load.added_inertia)
    }

    /// The voltage that gives the stroke `angle`, `rate`, `acceleration` under the air's `load`:
    /// the thorax equation solved for V (before the limit).
    pub fn required_voltage(
        &self,
        angle: f64,
        rate: f64,
        acceleration: f64,
        load: &AirLoad,
    ) -> f64 {
        let torque = (self.inertia() + load.added_inertia) * acceleration
            + self.structural_damping() * rate
            + self.stiffness() * angle
            - load.moment;
        torque * self.transmission_ratio / self.force_per_volt()
    }

    /// The most the drive can apply now: the actuator's limit, or the bus's where lower [V].
    pub fn applicable_voltage(&self) -> f64 {
        self.max_voltage.min(self.bus_voltage)
    }

    /// `voltage` within the actuator's and the bus's limits.
    pub fn limit(&self, voltage: f64) -> f64 {
        let most = self.applicable_voltage();
        voltage.clamp(-most, most)
    }

    /// Electrical energy drawn while the voltage goes from `from` to `to` and the actuator does
    /// `work` on the wing [J]: the charge of the voltage change (lossless, whatever the path) plus
    /// the work.
    pub fn electrical_energy(&self, from: f64, to: f64, work: f64) -> f64 {
        0.5 * self.capacitance * (to * to - from * from) + work
    }

    /// Electrical current drawn at `voltage` changing at `voltage_rate` with the wing at `rate`.
    pub fn current(&self, voltage_rate: f64, stroke_rate: f64) -> f64 {
        self.capacitance * voltage_rate
            + self.force_per_volt() * stroke_rate / self.transmission_ratio
    }

    /// One fourth-order Runge-Kutta step of length `h` under the voltages at its start, middle
    /// and end and the air's load at each stage's state; also returns the actuator's work on the
    /// wing over the step, `integral a V / n phi_d dt`, by the same stages.
    pub fn rk4(
        &self,
        state: &StrokeState,
        h: f64,
        voltage: [f64; 3],
        load: impl Fn(&StrokeState) -> AirLoad,
    ) -> (StrokeState, f64) {
        rk4(
            state,
            h,
            |s, i| self.acceleration(s, voltage[i], &load(s)),
            |s, i| self.torque(voltage[i]) * s.rate,
        )
    }

    /// The voltage a steady wingbeat of `command` at `frequency` needs (before the limit), with
    /// the internal model of the air, at [`ENVELOPE_SAMPLES`] instants of the wingbeat.
    fn required_voltages(
        &self,
        command: &WingCommand,
        frequency: f64,
    ) -> impl Iterator<Item = (f64, [f64; 3])> {
        (0..ENVELOPE_SAMPLES).map(move |i| {
            let stroke = steady_stroke(command, frequency, i as f64 / ENVELOPE_SAMPLES as f64);
            let [angle, rate, acceleration] = stroke;
            let load = self.internal_air(rate);
            (
                self.required_voltage(angle, rate, acceleration, &load),
                stroke,
            )
        })
    }

    /// The largest voltage a steady wingbeat of `command` at `frequency` needs, with the
    /// internal model of the air [V].
    pub fn peak_required_voltage(&self, command: &WingCommand, frequency: f64) -> f64 {
        self.required_voltages(command, frequency)
            .map(|(v, _)| v.abs())
            .fold(0.0, f64::max)
    }

    fn fits(&self, command: &WingCommand, frequency: f64) -> bool {
        self.peak_required_voltage(command, frequency) <= self.applicable_voltage()
    }

    /// The wingbeat the drive flies for `command` at `frequency` within [`Thorax::max_voltage`]
    /// (under the internal model of the air), keeping the command's shape as far as the voltage
    /// allows: the command itself where it fits; else its asymmetry (stroke offset and split
    /// cycle, which cost the most: the offset holds the stiffness away from rest, the split
    /// cycle's harmonics are driven far above the resonance) scaled down together, signs and
    /// ordering kept, as far as needed; and only where even the symmetric stroke does not fit,
    /// its amplitude scaled down too. The amplitude is kept first because it carries the lift:
    /// scaling it instead leaves a yaw torque of about `A^2 s` with `A ~ 1/(a + b s)` at the
    /// limit, which falls as the split cycle grows (the torque would reverse its trend beyond a
    /// split cycle of about 0.05 on the MFI at 120 deg).
    pub fn achievable(&self, command: &WingCommand, frequency: f64) -> Achievable {
        if self.fits(command, frequency) {
            return Achievable {
                command: *command,
                asymmetry_scale: 1.0,
                amplitude_scale: 1.0,
            };
        }
        let scaled = |asymmetry: f64, amplitude: f64| WingCommand {
            stroke_amplitude: amplitude * command.stroke_amplitude,
            stroke_offset: asymmetry * command.stroke_offset,
            split_cycle: asymmetry * command.split_cycle,
            ..*command
        };
        let (asymmetry_scale, amplitude_scale) = if self.fits(&scaled(0.0, 1.0), frequency) {
            let fitting = largest_fitting(|x| self.fits(&scaled(x, 1.0), frequency));
            (fitting, 1.0)
        } else {
            (
                0.0,
                largest_fitting(|x| self.fits(&scaled(0.0, x), frequency)),
            )
        };
        Achievable {
            command: scaled(asymmetry_scale, amplitude_scale),
            asymmetry_scale,
            amplitude_scale,
        }
    }

    /// The largest amplitude a symmetric wingbeat at `frequency` can fly within the voltage
    /// limit, at most `ceiling` [rad].
    pub fn amplitude_limit(&self, frequency: f64, ceiling: f64) -> f64 {
        let wing = |x: f64| WingCommand {
            stroke_amplitude: x * ceiling,
            stroke_offset: 0.0,
            split_cycle: 0.0,
            angle_of_attack: 0.0,
            rotation_timing: 0.0,
        };
        largest_fitting(|x| self.fits(&wing(x), frequency)) * ceiling
    }

    /// The largest split cycle magnitude a wingbeat of `stroke_amplitude` at `frequency`
    /// (symmetric otherwise) can fly within the voltage limit, at most `ceiling` [1].
    pub fn split_cycle_limit(&self, stroke_amplitude: f64, frequency: f64, ceiling: f64) -> f64 {
        self.asymmetry_limit(stroke_amplitude, frequency, |x| (0.0, x * ceiling)) * ceiling
    }

    /// The largest stroke offset magnitude a wingbeat of `stroke_amplitude` at `frequency`
    /// (symmetric otherwise) can fly within the voltage limit, at most `ceiling` [rad].
    pub fn stroke_offset_limit(&self, stroke_amplitude: f64, frequency: f64, ceiling: f64) -> f64 {
        self.asymmetry_limit(stroke_amplitude, frequency, |x| (x * ceiling, 0.0)) * ceiling
    }

    /// The largest `x` in [0, 1] at which the wingbeat of `stroke_amplitude` with the stroke
    /// offset and split cycle `asymmetry(x)` fits (0 if the symmetric stroke does not).
    fn asymmetry_limit(
        &self,
        stroke_amplitude: f64,
        frequency: f64,
        asymmetry: impl Fn(f64) -> (f64, f64),
    ) -> f64 {
        let wing = |x: f64| {
            let (stroke_offset, split_cycle) = asymmetry(x);
            WingCommand {
                stroke_amplitude,
                stroke_offset,
                split_cycle,
                angle_of_attack: 0.0,
                rotation_timing: 0.0,
            }
        };
        if !self.fits(&wing(0.0), frequency) {
            return 0.0;
        }
        largest_fitting(|x| self.fits(&wing(x), frequency))
    }

    /// The power of a steady wingbeat of `command` at `frequency` with the internal model of the
    /// air, one wing, each a mean over the wingbeat [W]. The electrical power is the mechanical
    /// work the actuator does on the wing (the charge of the capacitance returns over a wingbeat);
    /// it is the aerodynamic plus the structural power, the inertial power being returned by the
    /// thorax's elasticity at resonance.
    pub fn power_balance(&self, command: &WingCommand, frequency: f64) -> PowerBalance {
        let n = ENVELOPE_SAMPLES as f64;
        let mut balance = PowerBalance::default();
        for (voltage, [_, rate, acceleration]) in self.required_voltages(command, frequency) {
            balance.peak_voltage = balance.peak_voltage.max(voltage.abs());
            balance.electrical += self.torque(voltage) * rate / n;
            balance.aerodynamic += -self.internal_air(rate).moment * rate / n;
            balance.structural += self.structural_damping() * rate * rate / n;
            balance.inertial += (self.inertia() * acceleration * rate).max(0.0) / n;
        }
        balance
    }
}

/// Instants of a wingbeat at which [`Thorax::achievable`] checks the voltage a command needs.
const ENVELOPE_SAMPLES: usize = 200;

/// The largest `x` in [0, 1] with `fits(x)`, for `fits` true at 0 and turning false once, to
/// within 1/1024 (from below: what it returns fits).
fn largest_fitting(fits: impl Fn(f64) -> bool) -> f64 {
    if fits(1.0) {
        return 1.0;
    }
    let (mut low, mut high) = (0.0, 1.0);
    for _ in 0..10 {
        let mid = 0.5 * (low + high);
        if fits(mid) {
            low = mid;
        } else {
            high = mid;
        }
    }
    low
}

/// What [`Thorax::achievable`] makes of a command.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Achievable {
    /// The wingbeat flown.
    pub command: WingCommand,
    /// The stroke offset and split cycle flown over those commanded [1].
    pub asymmetry_scale: f64,
    /// The stroke amplitude flown over that commanded [1].
    pub amplitude_scale: f64,
}

/// The power of one wing's steady wingbeat ([`Thorax::power_balance`]), means over the
/// wingbeat [W], and the largest voltage it needs [V].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PowerBalance {
    pub electrical: f64,
    /// Against the air's damping.
    pub aerodynamic: f64,
    /// Against the structure's damping.
    pub structural: f64,
    /// What accelerating the wing and transmission would take with no elastic storage: the
    /// positive part of `J phi_dd phi_d` (Ellington 1984; Lehmann & Dickinson 1997).
    pub inertial: f64,
    pub peak_voltage: f64,
}

/// The air's load on one wing's stroke: the moment about the stroke axis (positive along a
/// positive stroke rate) without the added-mass part proportional to the stroke acceleration,
/// which enters as the added inertia instead (so the thorax needs no acceleration from the air).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct AirLoad {
    /// [N m]
    pub moment: f64,
    /// [kg m^2]
    pub added_inertia: f64,
}

/// The rotation actuator as a second-order servo about the wing's span axis:
/// `psi_dd = w^2 (psi_ref - psi) - 2 zeta w psi_d + M_rot / J_rot` (assumption: the second
/// actuator and the wing differential are summarised by a bandwidth, a damping ratio and the
/// inertia they and the wing have about the span axis). The reference leads the commanded
/// rotation by the servo's inverse ([`RotationServo::reference_for`]), so the wing turns in step
/// with the command rather than a servo lag behind it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RotationServo {
    pub natural_frequency: f64,
    pub damping_ratio: f64,
    /// [kg m^2]
    pub inertia: f64,
}

impl RotationServo {
    fn omega(&self) -> f64 {
        2.0 * PI * self.natural_frequency
    }

    /// Rotation acceleration at `state` following `reference` under the air's `moment` [N m].
    pub fn acceleration(&self, state: &StrokeState, reference: f64, moment: f64) -> f64 {
        let w = self.omega();
        w * w * (reference - state.angle) - 2.0 * self.damping_ratio * w * state.rate
            + moment / self.inertia
    }

    /// The reference that makes the rotation `angle`, `rate`, `acceleration` under `moment`:
    /// the servo equation solved for it.
    pub fn reference_for(&self, angle: f64, rate: f64, acceleration: f64, moment: f64) -> f64 {
        let w = self.omega();
        angle
            + (acceleration + 2.0 * self.damping_ratio * w * rate - moment / self.inertia) / (w * w)
    }

    /// One RK4 step under the references at its start, middle and end and a held `moment`.
    pub fn rk4(
        &self,
        state: &StrokeState,
        h: f64,
        reference: [f64; 3],
        moment: f64,
    ) -> StrokeState {
        rk4(
            state,
            h,
            |s, i| self.acceleration(s, reference[i], moment),
            |_, _| 0.0,
        )
        .0
    }
}

/// Classical RK4 for `angle_dd = acceleration(state, stage)`, stage 0 at the start, 1 mid-step,
/// 2 at the end; also integrates `power(state, stage)` over the step with the same weights.
fn rk4(
    state: &StrokeState,
    h: f64,
    acceleration: impl Fn(&StrokeState, usize) -> f64,
    power: impl Fn(&StrokeState, usize) -> f64,
) -> (StrokeState, f64) {
    let f = |s: &StrokeState, stage: usize| (s.rate, acceleration(s, stage), power(s, stage));
    let shift = |s: &StrokeState, d: (f64, f64, f64), c: f64| StrokeState {
        angle: s.angle + c * d.0,
        rate: s.rate + c * d.1,
    };
    let k1 = f(state, 0);
    let k2 = f(&shift(state, k1, 0.5 * h), 1);
    let k3 = f(&shift(state, k2, 0.5 * h), 1);
    let k4 = f(&shift(state, k3, h), 2);
    let sum =
        |g: fn(&(f64, f64, f64)) -> f64| h / 6.0 * (g(&k1) + 2.0 * g(&k2) + 2.0 * g(&k3) + g(&k4));
    (
        StrokeState {
            angle: state.angle + sum(|k| k.0),
            rate: state.rate + sum(|k| k.1),
        },
        sum(|k| k.2),
    )
}

/// The MFI drive: Fearing's piezo bimorphs (blocking force 43 mN, stiffness 122 N/m at 150 V), a
/// transmission of 1000 rad/m (a four-bar with a 1 mm output link), the wing-thorax tuned to the
/// 150 Hz wingbeat with a structural Q of 20 (the actuators' measured 19-22), and the air's
/// quadratic damping of the default MFI wing, 1/2 rho C_D c R^4 r3^3 with C_D = 1.7 (Dickinson
/// et al. 1999's fit at 45 deg).
pub const MFI_THORAX: Thorax = Thorax {
    resonance: 150.0,
    quality_factor: 20.0,
    blocking_force: 0.043,
    actuator_stiffness: 122.0,
    max_voltage: 150.0,
    bus_voltage: f64::INFINITY,
    transmission_ratio: 1000.0,
    aero_damping: 0.5 * 1.2 * 1.7 * 0.003 * 1.4641e-8 * 0.216,
    capacitance: 10e-9,
};
