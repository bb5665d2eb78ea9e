//! `vifs simulate`: one run, its summary, its results recorded.

use std::io::Write;
use std::path::{Path, PathBuf};

use vifs_master::error::Error;
use vifs_master::format::{quantity, significant};
use vifs_master::run::{self, Summary};
use vifs_physics::body::euler_zyx;
use vifs_physics::nalgebra::{Quaternion, UnitQuaternion};

use super::{RunArgs, eprintln_quietly};
use crate::exit::Failure;
use crate::signals::on_signals;

/// Run an SSP package with the project's master (fixed step, connections in data-flow order),
/// print a summary and, with --output, record the results.
///
/// Exit status: 0 when the run reached its stop time; 3 when a unit ended it earlier (the body
/// touched a wall, the floor or the ceiling: the message says which, where and when, and the
/// results go up to that instant); 1 on an error; 2 on a usage error.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    run: RunArgs,
    /// Results: Apache Parquet for a .parquet name, CSV for .csv or a name without an extension
    /// (time first, quoted headers: fmpy's layout); another extension is refused.
    #[arg(long)]
    output: Option<PathBuf>,
    /// Record every N-th communication point (from the first).
    #[arg(long, value_name = "N", default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..))]
    output_interval: u32,
    /// The outputs to record: component.variable names or patterns (`*`, `?`, `[...]`),
    /// comma-separated (default: all).
    #[arg(
        long,
        value_name = "PATTERN",
        value_delimiter = ',',
        requires = "output"
    )]
    variables: Vec<String>,
    /// Step a component every N-th communication point, by N steps, its outputs held in
    /// between (over the package's own rates); repeatable or comma-separated.
    #[arg(long = "rate", value_name = "COMPONENT=N", value_delimiter = ',')]
    rates: Vec<String>,
}

pub fn run(args: Args, out: &mut impl Write) -> Result<(), Failure> {
    let run = &args.run;
    run.check_replacements()?;
    let options = run::Options {
        stop_time: run.stop_time,
        step: run.step,
        parameter_set: run.parameter_set.clone(),
        assignments: run.assignments.clone(),
        output: args.output.clone(),
        output_interval: args.output_interval as usize,
        variables: args.variables,
        rates: args.rates,
        progress: super::progress(),
        hold_inputs: run.hold_inputs,
        no_cache: run.no_cache,
        max_steps: Some(run.max_steps),
        replacements: run.replacements.clone(),
        cancel: Some(on_signals()?),
        ..run::Options::default()
    };
    let mut tumble = Tumble::default();
    let summary = run::simulate_with(&run.package, &options, &mut [&mut tumble])?;
    write_summary(out, &summary, args.output.as_deref())?;
    if let Some(warning) = tumble.warning() {
        eprintln_quietly(&format!("warning: {warning}"));
    }
    match summary.ended {
        Some(ended) => Err(Failure::Ended(match &args.output {
            Some(p) => format!("{ended}; the results up to then are in {}", p.display()),
            None => ended.to_string(),
        })),
        None => Ok(()),
    }
}

/// A run's one-screen summary: steps, wall time, and where the system ended, a body's attitude
/// as its Euler angles in place of its quaternion.
fn write_summary(out: &mut impl Write, s: &Summary, output: Option<&Path>) -> std::io::Result<()> {
    writeln!(
        out,
        "{}: {} steps to {} in {} wall time (real-time factor {}){}",
        s.system,
        s.steps,
        quantity(s.stop_time, "s"),
        quantity(s.wall_seconds, "s"),
        significant(s.stop_time / s.wall_seconds, 3),
        output
            .map(|p| format!(", results in {}", p.display()))
            .unwrap_or_default()
    )?;
    let value = |name: &str| {
        let found = s.final_values.iter().find(|(n, ..)| n == name);
        found.map(|(_, x, _)| *x)
    };
    for (name, x, unit) in &s.final_values {
        let Some((component, part)) = name.split_once(QUATERNION) else {
            writeln!(out, "  {name} = {}", quantity(*x, unit))?;
            continue;
        };
        let parts = ["w", "x", "y", "z"].map(|p| value(&format!("{component}{QUATERNION}{p}")));
        match parts {
            [Some(w), Some(x), Some(y), Some(z)] if part == "w" => {
                let q = UnitQuaternion::from_quaternion(Quaternion::new(w, x, y, z));
                let (roll, pitch, yaw) = euler_zyx(&q);
                for (angle, a) in [("roll", roll), ("pitch", pitch), ("yaw", yaw)] {
                    writeln!(
                        out,
                        "  {component}.{angle} = {}",
                        quantity(a.to_degrees(), "deg")
                    )?;
                }
            }
            [Some(_), Some(_), Some(_), Some(_)] => {} // shown with w
            _ => writeln!(out, "  {name} = {}", quantity(*x, unit))?,
        }
    }
    Ok(())
}

/// What a body's attitude quaternion is called: `body.quaternion.w` and so on (BodyDynamics).
const QUATERNION: &str = ".quaternion.";

/// Watches whether a body turns over in a run: its attitude quaternion (`{w, x, y, z}` outputs
/// of one component) every [`Tumble::EVERY`] communication points, and the first instant it
/// was upside down.
#[derive(Default)]
pub struct Tumble {
    /// The component whose attitude it is (`body`), none when no unit has a quaternion.
    component: Option<String>,
    /// The columns of w, x, y, z.
    columns: [usize; 4],
    /// The time and attitude where the body first turned over.
    turned_over: Option<(f64, UnitQuaternion<f64>)>,
}

impl Tumble {
    /// Every 10th point (1 ms at the shipped systems' step): a body that turns over stays
    /// upside down for tens of milliseconds (a roll at 100 rad/s is 31 ms), and reading every
    /// output at every point would cost a run without recording a sixth of its time.
    const EVERY: usize = 10;

    /// The warning for a flight that turned over, if this one did.
    pub fn warning(&self) -> Option<String> {
        let (time, q) = self.turned_over?;
        let (roll, pitch, _) = euler_zyx(&q);
        Some(format!(
            "the {} turned over: upside down at t = {} (roll {}, pitch {}); the flight lost its attitude",
            self.component.as_deref()?,
            quantity(time, "s"),
            quantity(roll.to_degrees(), "deg"),
            quantity(pitch.to_degrees(), "deg"),
        ))
    }
}

/// Upside down: the body's dorsal axis (z) points below the horizon, R33 = cos(roll) cos(pitch)
/// = 1 - 2 (x^2 + y^2) < 0 for a unit quaternion. With pitch within +-90 deg (ZYX), that is
/// |roll| beyond 90 deg, a tilt from upright beyond 90 deg whichever way the body went over: the
/// stroke plane's lift then points down, a flight that lost the attitude it flies by, which an
/// upright hover or tunnel flight never comes near.
fn upside_down(q: &Quaternion<f64>) -> bool {
    q.w * q.w + q.k * q.k < q.i * q.i + q.j * q.j
}

impl run::Observer for Tumble {
    fn start(&mut self, columns: &[String]) -> Result<(), Error> {
        let column = |c: &str, p: &str| {
            let name = format!("{c}{QUATERNION}{p}");
            columns.iter().position(|n| *n == name)
        };
        for c in columns
            .iter()
            .filter_map(|n| n.strip_suffix(".quaternion.w"))
        {
            if let [Some(w), Some(x), Some(y), Some(z)] = ["w", "x", "y", "z"].map(|p| column(c, p))
            {
                self.component = Some(c.to_owned());
                self.columns = [w, x, y, z];
                break;
            }
        }
        Ok(())
    }

    fn every(&self) -> usize {
        Self::EVERY
    }

    fn reads(&self) -> Option<Vec<usize>> {
        Some(
            self.component
                .as_ref()
                .map_or(vec![], |_| self.columns.to_vec()),
        )
    }

    fn observe(&mut self, time: f64, values: &[f64]) -> Result<(), Error> {
        if self.component.is_none() || self.turned_over.is_some() {
            return Ok(());
        }
        let [w, x, y, z] = self.columns.map(|i| values[i]);
        let q = Quaternion::new(w, x, y, z);
        if upside_down(&q) {
            self.turned_over = Some((time, UnitQuaternion::from_quaternion(q)));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn upside_down_is_past_ninety_degrees_of_tilt_either_way() {
        let over = |roll: f64, pitch: f64, yaw: f64| {
            let q = UnitQuaternion::from_euler_angles(roll, pitch, yaw);
            let by_angles = roll.cos() * pitch.cos() < 0.0;
            assert_eq!(upside_down(q.quaternion()), by_angles);
            by_angles
        };
        let deg = f64::to_radians;
        assert!(!over(0.0, 0.0, deg(170.0)));
        assert!(!over(deg(89.0), deg(10.0), 0.0));
        assert!(over(deg(91.0), 0.0, deg(-40.0)));
        assert!(over(deg(-179.0), deg(-30.0), 0.0));
        assert!(over(deg(180.0), deg(5.0), deg(90.0)));
        // nose straight down is not yet over
        assert!(!over(0.0, deg(89.9), 0.0));
    }
}
