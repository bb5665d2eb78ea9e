//! Electromechanical wing drive (REFERENCE §3; Deng et al. 2006 Part I): a piezoelectric
//! actuator (force proportional to voltage, with its own stiffness) drives each wing through a
//! transmission (four-bar and slider-crank, taken as a ratio n of stroke angle to actuator
//! displacement), and the wing-thorax is a second-order system resonant near the wingbeat
//! frequency, damped by the structure and loaded by the air:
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
//! to `+-V_max`.
//!
//! The electrical side is a transducer with capacitance C: `I = C dV/dt + a dx/dt`, so the
//! electrical energy drawn is `C (V1^2 - V0^2)/2` for the charge of every voltage change plus the
//! mechanical work `(a V / n) phi_d dt`; over whole wingbeats the first term cancels.

use std::f64::consts::PI;

use crate::wingbeat::{WingCommand, WingbeatCommand, WingbeatGenerator};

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

    /// `voltage` within the actuator's limits.
    pub fn limit(&self, voltage: f64) -> f64 {
        voltage.clamp(-self.max_voltage, self.max_voltage)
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

    /// The largest voltage a steady wingbeat of `command` at `frequency` needs, with the
    /// internal model of the air [V]; beyond [`Thorax::max_voltage`] the drive clips and the
    /// stroke falls short of the command.
    pub fn peak_required_voltage(&self, command: &WingCommand, frequency: f64) -> f64 {
        let wingbeat = WingbeatCommand {
            frequency,
            wings: [*command; 2],
        };
        let mut generator = WingbeatGenerator::new(0.0, wingbeat, 0.2).expect("a valid command");
        let samples = 2000;
        let h = 1.0 / (frequency * samples as f64);
        // the second wingbeat: the first starts from rest
        (0..2 * samples)
            .filter_map(|k| {
                generator
                    .advance_by(h, &wingbeat)
                    .expect("within the budget");
                let s = generator.kinematics_ahead(0.0)[0];
                let load = self.internal_air(s.stroke_rate);
                (k >= samples).then(|| {
                    self.required_voltage(s.stroke, s.stroke_rate, s.stroke_acceleration, &load)
                        .abs()
                })
            })
            .fold(0.0, f64::max)
    }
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
/// quadratic damping of the default MFI wing, 1/2 rho C_D c R^4 r3^3 with C_D = 1.7 (REFERENCE §2).
pub const MFI_THORAX: Thorax = Thorax {
    resonance: 150.0,
    quality_factor: 20.0,
    blocking_force: 0.043,
    actuator_stiffness: 122.0,
    max_voltage: 150.0,
    transmission_ratio: 1000.0,
    aero_damping: 0.5 * 1.2 * 1.7 * 0.003 * 1.4641e-8 * 0.216,
    capacitance: 10e-9,
};
