//! Electromechanical wing drive (REFERENCE §3; Deng et al. 2006 Part I): a piezoelectric
//! actuator (force proportional to voltage, with its own stiffness) drives each wing through a
//! transmission (four-bar and slider-crank, taken as a ratio n of stroke angle to actuator
//! displacement), and the wing-thorax is a second-order system resonant near the wingbeat
//! frequency, damped by the structure and by the air:
//!
//! `J phi_dd + (J w0 / Q) phi_d + b_aero phi_d |phi_d| + k phi = a V / n`, with
//! `k = k_p / n^2` (the actuator's stiffness seen at the wing), `J = k / w0^2` (the inertia that
//! puts the resonance at the designed `w0`) and `a = F_blocking / V_max`.
//!
//! The electrical side is a transducer with capacitance C: `I = C dV/dt + a dx/dt`, so the
//! electrical power is `V I` and its mean equals the mean mechanical power `(a V / n) phi_d`.

use std::f64::consts::PI;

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
            if !(value > 0.0) {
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

    /// Stroke acceleration at `state` under `voltage`.
    pub fn acceleration(&self, state: &StrokeState, voltage: f64) -> f64 {
        let j = self.inertia();
        let damping = j * self.omega0() / self.quality_factor * state.rate
            + self.aero_damping * state.rate * state.rate.abs();
        (self.torque(voltage) - damping - self.stiffness() * state.angle) / j
    }

    /// Voltage amplitude that gives a sinusoidal stroke of half-amplitude `amplitude` at
    /// `frequency`: the linear response, with the air's quadratic damping replaced by its
    /// describing function `8/(3 pi) b_aero w amplitude` (equal dissipation per cycle).
    pub fn voltage_for(&self, amplitude: f64, frequency: f64) -> f64 {
        let (w, w0) = (2.0 * PI * frequency, self.omega0());
        let j = self.inertia();
        let damping =
            j * w0 / self.quality_factor + 8.0 / (3.0 * PI) * self.aero_damping * w * amplitude;
        let impedance = ((self.stiffness() - j * w * w).powi(2) + (damping * w).powi(2)).sqrt();
        amplitude * impedance * self.transmission_ratio / self.force_per_volt()
    }

    /// Electrical current drawn at `voltage` changing at `voltage_rate` with the wing at `rate`.
    pub fn current(&self, voltage_rate: f64, stroke_rate: f64) -> f64 {
        self.capacitance * voltage_rate
            + self.force_per_volt() * stroke_rate / self.transmission_ratio
    }

    /// One fourth-order Runge-Kutta step of length `h` under the voltages at its start, middle and end.
    pub fn rk4(&self, state: &StrokeState, h: f64, voltage: [f64; 3]) -> StrokeState {
        rk4(state, h, |s, i| self.acceleration(s, voltage[i]))
    }
}

/// The rotation actuator as a second-order servo following the commanded rotation angle:
/// `psi_dd = w^2 (psi_cmd - psi) - 2 zeta w psi_d` (assumption: the second actuator and the wing
/// differential are stiff enough to be summarised by a bandwidth and a damping ratio).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RotationServo {
    pub natural_frequency: f64,
    pub damping_ratio: f64,
}

impl RotationServo {
    pub fn acceleration(&self, state: &StrokeState, command: f64) -> f64 {
        let w = 2.0 * PI * self.natural_frequency;
        w * w * (command - state.angle) - 2.0 * self.damping_ratio * w * state.rate
    }

    /// One RK4 step under the commanded angles at its start, middle and end.
    pub fn rk4(&self, state: &StrokeState, h: f64, command: [f64; 3]) -> StrokeState {
        rk4(state, h, |s, i| self.acceleration(s, command[i]))
    }
}

/// Classical RK4 for `angle_dd = acceleration(state, stage)`, stage 0 at the start, 1 mid-step,
/// 2 at the end.
fn rk4(
    state: &StrokeState,
    h: f64,
    acceleration: impl Fn(&StrokeState, usize) -> f64,
) -> StrokeState {
    let f = |s: &StrokeState, stage: usize| (s.rate, acceleration(s, stage));
    let shift = |s: &StrokeState, d: (f64, f64), c: f64| StrokeState {
        angle: s.angle + c * d.0,
        rate: s.rate + c * d.1,
    };
    let k1 = f(state, 0);
    let k2 = f(&shift(state, k1, 0.5 * h), 1);
    let k3 = f(&shift(state, k2, 0.5 * h), 1);
    let k4 = f(&shift(state, k3, h), 2);
    StrokeState {
        angle: state.angle + h / 6.0 * (k1.0 + 2.0 * k2.0 + 2.0 * k3.0 + k4.0),
        rate: state.rate + h / 6.0 * (k1.1 + 2.0 * k2.1 + 2.0 * k3.1 + k4.1),
    }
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
