//! The linear-policy law (the FlightController's law 3): once per wingbeat, wing commands
//! `u = trim + bias + K (o - offset)` from the controller's observation `o` of the wingbeat (the
//! wingbeat's means of its estimate from the onboard sensors, [`OBSERVATIONS`]), the form of policy that augmented random search learns (Mania, Guy & Recht 2018, "Simple random
//! search of static linear policies is competitive for reinforcement learning", NeurIPS), so a
//! policy learned from Python (`vifs.gym`) flies in any FMI host. Its gains, offsets and biases
//! are parameters named after the commands and the observation's components.

use nalgebra::{SMatrix, SVector, Vector4};

use crate::control::Commands;
use crate::parameters::Parameters;

/// What the policy observes, in the order of its gain's columns, each the mean over the wingbeat
/// just flown (the flapping body's state ripples within a wingbeat; a reading at one instant of
/// it carries the ripple at that instant's phase), from the sensors alone, through the estimate
/// the other laws fly on ([`crate::control::Estimator`]: the gyro integrated and corrected toward
/// the ocelli and the compass, the accelerometer dead-reckoned):
/// - `attitude.roll`, `attitude.pitch` [rad]: the estimated attitude's roll and pitch (ZYX);
///   `attitude.yaw` [rad]: its yaw less the reference yaw, within +-pi;
/// - `rate.x`, `.y`, `.z` [rad/s]: the gyro's reading, body frame;
/// - `velocity.x`, `.y`, `.z` [m/s]: the estimated velocity, world frame;
/// - `position.x`, `.y`, `.z` [m]: the estimated position less the reference position, world frame.
pub const OBSERVATIONS: [&str; 12] = [
    "attitude.roll",
    "attitude.pitch",
    "attitude.yaw",
    "rate.x",
    "rate.y",
    "rate.z",
    "velocity.x",
    "velocity.y",
    "velocity.z",
    "position.x",
    "position.y",
    "position.z",
];

/// The units of [`OBSERVATIONS`].
pub const UNITS: [&str; 12] = [
    "rad", "rad", "rad", "rad/s", "rad/s", "rad/s", "m/s", "m/s", "m/s", "m", "m", "m",
];

/// The commands the policy sets, in the order of its gain's rows ([`Commands`]' fields).
pub const COMMANDS: [&str; 4] = [
    "amplitude",
    "differential_amplitude",
    "offset",
    "split_cycle",
];

pub type Observation = SVector<f64, 12>;

/// `u = trim + bias + K (o - offset)`, each wingbeat, limited to what the drive can do.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinearPolicy {
    /// `K`, one row per command of [`COMMANDS`], one column per component of [`OBSERVATIONS`].
    pub gain: SMatrix<f64, 4, 12>,
    /// The observation at which the policy commands the trim (plus bias).
    pub offset: Observation,
    /// Added to the trim, per command.
    pub bias: Vector4<f64>,
}

impl LinearPolicy {
    /// From the parameters `policy.gain.<command>.<observed>`, `policy.offset.<observed>` and
    /// `policy.bias.<command>`.
    pub fn from_parameters(p: &impl Parameters) -> Result<LinearPolicy, String> {
        let mut policy = LinearPolicy {
            gain: SMatrix::zeros(),
            offset: Observation::zeros(),
            bias: Vector4::zeros(),
        };
        for (j, observed) in OBSERVATIONS.iter().enumerate() {
            policy.offset[j] = p.real(&format!("policy.offset.{observed}"))?;
            for (i, command) in COMMANDS.iter().enumerate() {
                policy.gain[(i, j)] = p.real(&format!("policy.gain.{command}.{observed}"))?;
            }
        }
        for (i, command) in COMMANDS.iter().enumerate() {
            policy.bias[i] = p.real(&format!("policy.bias.{command}"))?;
        }
        Ok(policy)
    }

    /// The commands for the observation `o` about `trim` (not yet limited).
    pub fn commands(&self, trim: &Commands, o: &Observation) -> Commands {
        let u = Vector4::new(
            trim.amplitude,
            trim.differential_amplitude,
            trim.offset,
            trim.split_cycle,
        ) + self.bias
            + self.gain * (o - self.offset);
        Commands {
            amplitude: u[0],
            differential_amplitude: u[1],
            offset: u[2],
            split_cycle: u[3],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::HashMap;

    struct Named(HashMap<String, f64>);

    impl Parameters for Named {
        fn real(&self, name: &str) -> Result<f64, String> {
            self.0.get(name).copied().ok_or(format!("no {name}"))
        }
        fn integer(&self, name: &str) -> Result<i32, String> {
            Err(format!("no {name}"))
        }
        fn boolean(&self, name: &str) -> Result<bool, String> {
            Err(format!("no {name}"))
        }
    }

    #[test]
    fn the_parameters_name_the_rows_and_columns() {
        let mut values = HashMap::new();
        for (j, o) in OBSERVATIONS.iter().enumerate() {
            values.insert(format!("policy.offset.{o}"), j as f64);
            for (i, c) in COMMANDS.iter().enumerate() {
                values.insert(format!("policy.gain.{c}.{o}"), (10 * i + j) as f64);
            }
        }
        for (i, c) in COMMANDS.iter().enumerate() {
            values.insert(format!("policy.bias.{c}"), -(i as f64));
        }
        let policy = LinearPolicy::from_parameters(&Named(values.clone())).unwrap();
        assert_eq!(policy.gain[(2, 7)], 27.0);
        assert_eq!(policy.offset[11], 11.0);
        assert_eq!(policy.bias[3], -3.0);
        // one observation off its offset by 1 moves each command by its gain in that column, plus bias
        let trim = Commands {
            amplitude: 2.0,
            differential_amplitude: 0.0,
            offset: 0.0,
            split_cycle: 0.0,
        };
        let mut o = policy.offset;
        o[4] += 1.0;
        let u = policy.commands(&trim, &o);
        assert_eq!(
            [
                u.amplitude,
                u.differential_amplitude,
                u.offset,
                u.split_cycle
            ],
            [2.0 + 4.0, 14.0 - 1.0, 24.0 - 2.0, 34.0 - 3.0]
        );
        values.remove("policy.bias.offset");
        let missing = LinearPolicy::from_parameters(&Named(values)).unwrap_err();
        assert!(missing.contains("policy.bias.offset"), "{missing}");
    }
}
