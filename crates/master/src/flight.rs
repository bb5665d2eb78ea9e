//! A flight held open and stepped by its caller (Python's `vifs.Flight`, the Gymnasium
//! environments), through the loop a whole run takes ([`crate::run`]): reset, stepped a number
//! of base steps at a time, its FMU states saved and restored.
//!
//! ```text
//! pub enum Controller { Unit, External }
//! pub struct FlightOptions { controller, true_state, step, stop_time, rates, hold_inputs,
//!                            unpack_dir, unpacked, start_commands,
//!                            leave_out_controller }                        // Default: Unit
//! impl Flight {
//!     pub fn open(system: System, options: FlightOptions) -> Result<Flight, Error>;
//!     pub fn reset(&mut self, seed: Option<i64>, parameters: &[(String, Value)])
//!         -> Result<Vec<f64>, Error>;                                      // the observation
//!     pub fn step(&mut self, commands: Option<&[f64]>, base_steps: usize) -> Result<Step, Error>;
//!     pub fn wingbeat_steps(&self) -> usize;
//!     pub fn observation(&self) -> Vec<f64>;
//!     pub fn observation_names(&self) -> &[String];  pub fn observation_units(&self) -> &[String];
//!     pub fn command_names(&self) -> &[String];      pub fn command_units(&self) -> &[String];
//!     pub fn command_ranges(&self) -> Vec<(f64, f64)>;
//!     pub fn commands(&mut self) -> Result<Vec<f64>, Error>;
//!     pub fn time(&self) -> f64;  pub fn stop_time(&self) -> f64;  pub fn step_size(&self) -> f64;
//!     pub fn terminated(&self) -> Option<&Ended>;
//!     pub fn state(&mut self) -> Result<Snapshot, Error>;
//!     pub fn restore(&mut self, snapshot: &Snapshot) -> Result<(), Error>;
//! }
//! pub struct Step { pub observation: Vec<f64>, pub terminated: Option<Ended> }
//! ```
//!
//! The observation is what the FlightController reads of the sensors (the outputs connected to
//! its inputs, the body's true state left out: gyro, accelerometer, ocelli, compass, the eyes'
//! responses), then the controller's own observation of the last wingbeat (its outputs
//! `policy.observation.*`, the linear-policy law's input: the wingbeat's means of its estimate),
//! named `component.variable` as the recording's columns, and with
//! [`FlightOptions::true_state`] the body's state after them (its outputs: position,
//! velocity, attitude quaternion, angular velocity). With [`Controller::External`] the
//! FlightController's outputs are connected to nothing (the unit still runs on the sensors, so
//! its observation is read) and the caller's commands go to the inputs its outputs fed (the wing
//! drive's `cmd.*`), in the order of [`Flight::command_names`] (with
//! [`FlightOptions::leave_out_controller`] the unit is left out altogether); the drive
//! takes them up at its next wingbeat and holds them over it, as it does the unit's, so a
//! command a wingbeat ([`Flight::wingbeat_steps`] base steps) is the unit's schedule.
//!
//! A reset reuses the loaded and instantiated units. Without a seed or parameters it restores
//! the FMU states saved when the flight was last initialised (no unit initialises again: the
//! same flight again, bit for bit); with them, every unit is reset (`fmi2Reset`) and initialised
//! again with the system's values, the seed given to every noise seed (`seed` parameters), then
//! the parameters (`component.variable` or facts), and those states saved anew: they hold for
//! the resets without arguments that follow. Either way what the units hold is what their
//! initial FMU state held, so every input goes again from the links' values of that instant
//! before the first step (each link's transfer forgotten), as at the flight's opening.
//! [`Flight::restore`] goes back to a [`Flight::state`] exactly: the FMU states hold the inputs
//! set at that point, the snapshot the master's links as they were there (what each
//! destination holds, the input ramps), and the input derivatives set at that point (which an
//! FMU state does not hold) are set again, so the restored flight steps on bit for bit as it
//! did from that point the first time. The FMU states
//! stay in the units' memory (`fmi2GetFMUstate`, `fmi2SetFMUstate`): a reset or a restore
//! costs microseconds. A flight is `Send`: it may be stepped on another thread than the one
//! that opened it, one thread at a time.
//! A unit that ends the flight (a contact with a wall, the floor or the ceiling) ends it as it
//! ends a run ([`Ended`]): [`Step::terminated`], and a step after it is refused until a reset.

use std::path::PathBuf;
use std::sync::Arc;

use vifs_modeldescription::{Causality, ScalarVariable};

use crate::error::Error;
use crate::format::number;
use crate::link::Transfer;
use crate::run::{Ended, Experiment, Options, Running, Unpacked};
use crate::ssp::Value;
use crate::system::System;

/// Who commands the wings.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Controller {
    /// The system's FlightController unit.
    #[default]
    Unit,
    /// The caller, through [`Flight::step`]'s commands: the FlightController's outputs are
    /// connected to nothing.
    External,
}

/// How a flight is flown; the step, stop time, rates and unpacking as [`Options`] has them.
#[derive(Clone, Debug, Default)]
pub struct FlightOptions {
    pub controller: Controller,
    /// The body's true state in the observation, after the sensors.
    pub true_state: bool,
    /// The base step [s] (default: the package's).
    pub step: Option<f64>,
    /// The latest time the flight may reach [s] (default: the package's stop time).
    pub stop_time: Option<f64>,
    /// `component=n`, as [`Options::rates`].
    pub rates: Vec<String>,
    /// As [`Options::hold_inputs`].
    pub hold_inputs: bool,
    /// As [`Options::unpack_dir`].
    pub unpack_dir: Option<PathBuf>,
    /// As [`Options::unpacked`].
    pub unpacked: Option<Arc<Unpacked>>,
    /// With [`Controller::External`]: the commands the wing drive starts with, given it before
    /// its initialisation at each reset (it takes up its first wingbeat's there), in the order of
    /// [`Flight::command_names`]; default: the drive's start values. The unit's trim is the
    /// [`Flight::commands`] of a flight with [`Controller::Unit`] at its start.
    pub start_commands: Option<Vec<f64>>,
    /// With [`Controller::External`]: the FlightController left out of the system altogether
    /// (neither loaded nor stepped), for a caller that needs nothing of it: the observation then
    /// has the sensors' readings (and the true state) alone, the same values as with the unit
    /// running, as no other unit reads its outputs.
    pub leave_out_controller: bool,
}

/// What a step returns.
#[derive(Clone, Debug)]
pub struct Step {
    /// At the point reached (at the instant a unit ended the flight, if one did).
    pub observation: Vec<f64>,
    /// The unit that ended the flight within the step, when and why (the contact).
    pub terminated: Option<Ended>,
}

/// A flight's state at a point, to restore any number of times: every unit's FMU state, kept in
/// the unit's memory (`fmi2GetFMUstate`; nothing is serialised), and the master's. The FMU
/// states belong to the flight's instances: they go with the flight, and a snapshot dropped
/// leaves its slots to the next [`Flight::state`].
#[derive(Clone, Debug)]
pub struct Snapshot(Arc<Kept>);

#[derive(Debug)]
struct Kept {
    /// The flight's [`Flight::id`].
    flight: u64,
    /// The slot of each unit's FMU state ([`crate::slave::Slave::keep`]).
    slots: Vec<usize>,
    master: Master,
    /// Where the slots go when the last clone of the snapshot is dropped.
    free: Free,
}

/// Slots of dropped snapshots, per unit, for the flight to keep states in again.
type Free = Arc<std::sync::Mutex<Vec<Vec<usize>>>>;

impl Drop for Kept {
    fn drop(&mut self) {
        if let Ok(mut free) = self.free.lock() {
            free.push(std::mem::take(&mut self.slots));
        }
    }
}

/// Tells flights apart, for [`Flight::restore`].
static FLIGHTS: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);

/// The master's part of a flight's state: the links' transfers (their values, what each
/// destination holds, the input ramps), the outputs held and last read, the point and the
/// caller's commands.
#[derive(Clone, Debug)]
struct Master {
    transfers: Vec<Transfer>,
    buffers: Vec<Vec<f64>>,
    last: Vec<f64>,
    k: usize,
    commands: Option<Vec<f64>>,
}

impl Master {
    fn of(running: &Running, k: usize, commands: Option<Vec<f64>>) -> Master {
        Master {
            transfers: running.links.iter().map(|l| l.transfer.clone()).collect(),
            buffers: running.buffers.clone(),
            last: running.last.clone(),
            k,
            commands,
        }
    }
}

/// A flight held open: see the module's documentation.
pub struct Flight {
    /// Which flight of the process this is (its snapshots carry it).
    id: u64,
    /// The slots of the snapshots dropped.
    free: Free,
    running: Running,
    system: System,
    /// Per component, the values the system gave it when opened (a reset's parameters go over
    /// these).
    base: Vec<Vec<(String, Value)>>,
    options: Options,
    controller: Controller,
    experiment: Experiment,
    /// The point reached.
    k: usize,
    ended: Option<Ended>,
    /// Why the flight cannot step (it ended, or a unit failed), with the fix.
    halted: Option<String>,
    /// The state after the last initialisation, at point 0 before its exchange: the slot each
    /// unit keeps its FMU state in ([`crate::slave::Slave::keep`]: a reset serialises nothing),
    /// and the master's part.
    initial: (Vec<usize>, Master),
    /// The columns of the observation.
    observed: Vec<usize>,
    observation_names: Vec<String>,
    observation_units: Vec<String>,
    /// (component, value reference) of each wing drive input the controller feeds.
    targets: Vec<(usize, u32)>,
    command_names: Vec<String>,
    command_units: Vec<String>,
    /// The caller's last commands (with [`Controller::External`]).
    commands: Option<Vec<f64>>,
    /// [`FlightOptions::start_commands`], checked.
    start_commands: Vec<(String, Value)>,
    wingbeat_steps: usize,
}

/// `component.variable` names and units of the sources of the controller's inputs (each once,
/// the body's true state left out), of the controller's observation outputs
/// (`policy.observation.*`: its linear policy's input), and of the inputs the controller's
/// outputs feed.
struct Ports {
    sensors: Vec<(String, String)>,
    observation: Vec<(String, String)>,
    drive: Vec<(String, String)>,
}

/// The variable `component.variable` of `system`, where both are there.
fn variable_of<'a>(
    system: &'a System,
    component: &str,
    variable: &str,
) -> Option<&'a ScalarVariable> {
    system.component(component)?.md.variable(variable)
}

fn unit_of(system: &System, component: &str, variable: &str) -> String {
    variable_of(system, component, variable)
        .and_then(|v| v.unit.clone())
        .unwrap_or_default()
}

fn ports(system: &System, controller: Option<&str>) -> Ports {
    let mut ports = Ports {
        sensors: Vec::new(),
        observation: Vec::new(),
        drive: Vec::new(),
    };
    let Some(controller) = controller else {
        return ports;
    };
    if let Some(unit) = system.component(controller) {
        ports.observation = (unit.md.variables.iter())
            .filter(|v| {
                v.causality == Causality::Output && v.name.starts_with("policy.observation.")
            })
            .map(|v| {
                (
                    format!("{controller}.{}", v.name),
                    v.unit.clone().unwrap_or_default(),
                )
            })
            .collect();
    }
    let body = |name: &str| {
        system
            .component(name)
            .is_some_and(|c| c.md.model_identifier == "BodyDynamics")
    };
    for k in &system.ssd().connections {
        if k.end_element == controller && !body(&k.start_element) {
            let name = format!("{}.{}", k.start_element, k.start_connector);
            if !ports.sensors.iter().any(|(n, _)| *n == name) {
                let unit = unit_of(system, &k.start_element, &k.start_connector);
                ports.sensors.push((name, unit));
            }
        }
        if k.start_element == controller {
            let unit = unit_of(system, &k.end_element, &k.end_connector);
            let name = format!("{}.{}", k.end_element, k.end_connector);
            ports.drive.push((name, unit));
        }
    }
    ports
}

/// The body's state as its outputs give it, in this order: position and velocity (world frame),
/// attitude quaternion, angular velocity (body frame). Not its Model Exchange states, whose
/// velocity is in the body frame and no output.
const TRUE_STATE: [&str; 4] = ["position", "velocity", "quaternion", "angular_velocity"];

/// [`TRUE_STATE`]'s outputs of the body, as `component.variable` and unit.
fn true_state(system: &System) -> Vec<(String, String)> {
    let Some(body) = system.unit("BodyDynamics") else {
        return Vec::new();
    };
    TRUE_STATE
        .iter()
        .flat_map(|group| {
            body.md.variables.iter().filter(move |v| {
                v.causality == Causality::Output
                    && v.name.rsplit_once('.').is_some_and(|(g, _)| g == *group)
            })
        })
        .map(|v| {
            let name = format!("{}.{}", body.name, v.name);
            (name, v.unit.clone().unwrap_or_default())
        })
        .collect()
}

/// Cuts the connections from the component `name` (the controller's commands to the drive):
/// the unit still runs on its inputs, its outputs read by no other.
fn disconnect_outputs(system: &mut System, name: &str) {
    let ssd = &mut system.package.ssd;
    ssd.connections.retain(|k| k.start_element != name);
}

/// Base steps of a wingbeat of the system's wing drive, at least 1 (1 for a system without one).
fn wingbeat_steps(system: &System, step: f64) -> usize {
    system
        .unit("WingActuator")
        .and_then(|wings| wings.number("cmd.frequency").ok())
        .filter(|f| *f > 0.0)
        .map_or(1, |f| ((1.0 / (f * step)).round() as usize).max(1))
}

impl Flight {
    /// Loads, instantiates and initialises the system's units for a flight at its start.
    pub fn open(mut system: System, options: FlightOptions) -> Result<Flight, Error> {
        let controller = system.unit("FlightController").map(|c| c.name.clone());
        let ports = ports(&system, controller.as_deref());
        if options.controller == Controller::External {
            let controller = controller.as_deref().ok_or_else(|| {
                Error::Package(format!(
                    "the {} system has no FlightController to take the commands from: fly it \
                     with its own controller (Controller::Unit)",
                    system.ssd().name
                ))
            })?;
            if options.leave_out_controller {
                system.leave_out(controller);
            } else {
                disconnect_outputs(&mut system, controller);
            }
        } else if options.leave_out_controller {
            return Err(Error::Parameter(
                "the FlightController unit cannot be left out where it commands the wings: \
                 leave it out with the external controller alone"
                    .into(),
            ));
        }
        let run_options = Options {
            stop_time: options.stop_time,
            step: options.step,
            rates: options.rates,
            hold_inputs: options.hold_inputs,
            unpack_dir: options.unpack_dir,
            unpacked: options.unpacked,
            ..Options::default()
        };
        let experiment = Experiment::of(system.ssd(), &run_options)?;
        let path = system.package.path.clone();
        let unpacked = crate::run::unpacked(&path, &mut system.package, &run_options)?;
        let mut running = Running::new(&system, unpacked, &run_options, &experiment)?;
        let mut observed_ports = ports.sensors;
        if !options.leave_out_controller {
            observed_ports.extend(ports.observation);
        }
        if options.true_state {
            observed_ports.extend(true_state(&system));
        }
        let observed = observed_columns(&running, &observed_ports)?;
        let targets = command_targets(&running, &ports.drive)?;
        let (observation_names, observation_units) = observed_ports.into_iter().unzip();
        let (command_names, command_units): (Vec<String>, _) = ports.drive.into_iter().unzip();
        let start_commands = start_commands(
            options.controller,
            options.start_commands.as_deref(),
            &command_names,
        )?;
        let base = system.given();
        for (name, value) in &start_commands {
            system.set(name, value)?;
        }
        running.initialise(&system, &experiment)?;
        let initial = (keep(&mut running, &[])?, Master::of(&running, 0, None));
        let mut flight = Flight {
            id: FLIGHTS.fetch_add(1, std::sync::atomic::Ordering::Relaxed),
            free: Free::default(),
            base,
            start_commands,
            wingbeat_steps: wingbeat_steps(&system, experiment.step),
            running,
            system,
            options: run_options,
            controller: options.controller,
            experiment,
            k: 0,
            ended: None,
            halted: None,
            initial,
            observed,
            observation_names,
            observation_units,
            targets,
            command_names,
            command_units,
            commands: None,
        };
        flight.start_over()?;
        Ok(flight)
    }

    /// Back to the start; returns the observation there. See the module's documentation.
    pub fn reset(
        &mut self,
        seed: Option<i64>,
        parameters: &[(String, Value)],
    ) -> Result<Vec<f64>, Error> {
        if seed.is_some() || !parameters.is_empty() {
            self.reinitialise(seed, parameters)?;
        }
        self.start_over()?;
        Ok(self.observation())
    }

    /// Every unit reset and initialised again with the system's values, the seed and the
    /// parameters; the states saved as the flight's start.
    fn reinitialise(
        &mut self,
        seed: Option<i64>,
        parameters: &[(String, Value)],
    ) -> Result<(), Error> {
        let given = self.system.given();
        let chosen = self.choose(seed, parameters);
        if chosen.is_err() {
            // refused before any unit was touched: the flight stays as it was
            self.system.give_back(&given);
            return chosen;
        }
        self.halted = Some("a reset failed: call reset again once its cause is fixed".into());
        self.running.reset()?;
        self.running.initialise(&self.system, &self.experiment)?;
        let slots = keep(&mut self.running, &self.initial.0)?;
        self.initial = (slots, Master::of(&self.running, 0, None));
        self.wingbeat_steps = wingbeat_steps(&self.system, self.experiment.step);
        Ok(())
    }

    /// The system's values, the seed on every noise seed, then the parameters.
    fn choose(&mut self, seed: Option<i64>, parameters: &[(String, Value)]) -> Result<(), Error> {
        self.system.give_back(&self.base);
        if let Some(seed) = seed {
            let value = i32::try_from(seed).map_err(|_| {
                Error::Parameter(format!(
                    "the seed {seed} is not a 32-bit integer (the units' seed): give one from \
                     {} to {}",
                    i32::MIN,
                    i32::MAX
                ))
            })?;
            let seeds: Vec<String> = self
                .system
                .components
                .iter()
                .filter(|c| {
                    c.md.variable("seed")
                        .is_some_and(|v| v.causality == Causality::Parameter)
                })
                .map(|c| format!("{}.seed", c.name))
                .collect();
            for name in seeds {
                self.system.set(&name, &Value::Integer(value))?;
            }
        }
        for (name, value) in self.start_commands.iter().chain(parameters) {
            self.system.set(name, value)?;
        }
        if !self.running.wired_for(&self.system) {
            return Err(Error::Parameter(
                "the parameters change which inputs the units read (as \
                 controller.use_ground_truth does), and the flight's connections were made for \
                 those it was opened with: open a flight with them"
                    .into(),
            ));
        }
        Ok(())
    }

    /// The saved start restored, and point 0 set up.
    fn start_over(&mut self) -> Result<(), Error> {
        self.halted = Some("a reset failed: call reset again once its cause is fixed".into());
        self.ended = None;
        for (c, &slot) in self.running.components.iter_mut().zip(&self.initial.0) {
            c.instance.restore_kept(slot).map_err(Error::Unit)?;
        }
        let initial = self.initial.1.clone();
        self.resume(&initial)
    }

    /// Steps `base_steps` base steps (a wingbeat is [`Flight::wingbeat_steps`]), the
    /// `commands` first given to the wing drive (with [`Controller::External`]; None holds
    /// the last ones, at the start the drive's own).
    pub fn step(&mut self, commands: Option<&[f64]>, base_steps: usize) -> Result<Step, Error> {
        if let Some(why) = &self.halted {
            return Err(Error::Experiment(why.clone()));
        }
        if base_steps == 0 {
            return Err(Error::Experiment(
                "a step of 0 base steps: give 1 or more".into(),
            ));
        }
        let until = self.k + base_steps;
        if until > self.experiment.steps {
            return Err(Error::Experiment(format!(
                "{base_steps} base steps from t = {} s would pass the flight's stop time {} s: \
                 reset it, or open it with a later stop time",
                number(self.time()),
                number(self.experiment.stop)
            )));
        }
        if let Some(commands) = commands {
            self.command(commands)?;
        }
        let stepped = self.running.advance(
            self.k..until,
            &self.experiment,
            &self.options,
            &mut [],
            &[],
            None,
        );
        match stepped {
            Ok(None) => self.k = until,
            Ok(Some((ended, steps))) => {
                self.k = steps;
                self.halted = Some(format!(
                    "the flight has ended ({ended}): call reset() before stepping again"
                ));
                self.ended = Some(ended);
            }
            Err(e) => {
                self.halted = Some(format!("the flight failed ({}): call reset()", e.chain()));
                return Err(e);
            }
        }
        Ok(Step {
            observation: self.observation(),
            terminated: self.ended.clone(),
        })
    }

    /// Checks the caller's commands and sets them on the wing drive.
    fn command(&mut self, commands: &[f64]) -> Result<(), Error> {
        if self.controller == Controller::Unit {
            return Err(Error::Experiment(
                "the flight's FlightController unit commands the wings: open the flight with \
                 the external controller (Python: controller=\"python\") to give commands, or \
                 step without them"
                    .into(),
            ));
        }
        checked(commands, &self.command_names)?;
        self.send(commands)?;
        self.commands = Some(commands.to_vec());
        Ok(())
    }

    /// Sets `commands` on the wing drive's inputs.
    fn send(&mut self, commands: &[f64]) -> Result<(), Error> {
        for (&(c, vr), &x) in self.targets.iter().zip(commands) {
            let instance = &mut self.running.components[c].instance;
            let result = instance.set_real(&[vr], &[x]);
            instance.check(result, "fmi2SetReal").map_err(Error::Unit)?;
        }
        Ok(())
    }

    /// What the wing drive's command inputs hold, in the order of [`Flight::command_names`].
    pub fn commands(&mut self) -> Result<Vec<f64>, Error> {
        self.targets
            .iter()
            .map(|&(c, vr)| {
                let instance = &mut self.running.components[c].instance;
                let mut value = [0.0];
                let result = instance.get_real(&[vr], &mut value);
                instance.check(result, "fmi2GetReal").map_err(Error::Unit)?;
                Ok(value[0])
            })
            .collect()
    }

    /// The observation at the point reached.
    pub fn observation(&self) -> Vec<f64> {
        self.observed
            .iter()
            .map(|&i| self.running.last.get(i).copied().unwrap_or(f64::NAN))
            .collect()
    }

    pub fn observation_names(&self) -> &[String] {
        &self.observation_names
    }

    pub fn observation_units(&self) -> &[String] {
        &self.observation_units
    }

    /// The wing drive's inputs the controller feeds, `component.variable` (`wings.cmd.frequency`,
    /// `wings.cmd.left.stroke_amplitude`, ...).
    pub fn command_names(&self) -> &[String] {
        &self.command_names
    }

    pub fn command_units(&self) -> &[String] {
        &self.command_units
    }

    /// Each command's range as the wing drive declares it, `(min, max)` (infinite where it
    /// declares none): what the drive accepts, for a caller that clips to it.
    pub fn command_ranges(&self) -> Vec<(f64, f64)> {
        (self.command_names.iter())
            .map(|name| {
                let v = (name.split_once('.')).and_then(|(component, variable)| {
                    variable_of(&self.system, component, variable)
                });
                (
                    v.and_then(|v| v.min).unwrap_or(f64::NEG_INFINITY),
                    v.and_then(|v| v.max).unwrap_or(f64::INFINITY),
                )
            })
            .collect()
    }

    /// Base steps per wingbeat (the wing drive's frequency, rounded to whole steps).
    pub fn wingbeat_steps(&self) -> usize {
        self.wingbeat_steps
    }

    /// The time reached [s]: where a unit ended the flight, that instant.
    pub fn time(&self) -> f64 {
        match &self.ended {
            Some(ended) => ended.time,
            None => self.experiment.start + self.k as f64 * self.experiment.step,
        }
    }

    /// The base step [s].
    pub fn step_size(&self) -> f64 {
        self.experiment.step
    }

    /// The latest time the flight may reach [s].
    pub fn stop_time(&self) -> f64 {
        self.experiment.stop
    }

    /// Who ended the flight, when and why, if a unit did.
    pub fn terminated(&self) -> Option<&Ended> {
        self.ended.as_ref()
    }

    /// The flight's state at the point reached (not of a flight that has ended).
    pub fn state(&mut self) -> Result<Snapshot, Error> {
        if let Some(why) = &self.halted {
            return Err(Error::Experiment(why.clone()));
        }
        let reused = self.free.lock().ok().and_then(|mut free| free.pop());
        let slots = keep(&mut self.running, reused.as_deref().unwrap_or_default())?;
        Ok(Snapshot(Arc::new(Kept {
            flight: self.id,
            slots,
            master: Master::of(&self.running, self.k, self.commands.clone()),
            free: self.free.clone(),
        })))
    }

    /// Back to the state `snapshot` of [`Flight::state`] of this flight: every unit's FMU state
    /// (its inputs as they were set there) and the master's, the input derivatives of that point
    /// set again: the flight goes on from there as it did the first time, bit for bit.
    pub fn restore(&mut self, snapshot: &Snapshot) -> Result<(), Error> {
        let kept = &snapshot.0;
        if kept.flight != self.id {
            return Err(Error::Experiment(
                "the snapshot is of another flight: restore a state() of this flight".into(),
            ));
        }
        self.halted = Some("a restore failed: call reset()".into());
        self.ended = None;
        for (c, &slot) in self.running.components.iter_mut().zip(&kept.slots) {
            c.instance.restore_kept(slot).map_err(Error::Unit)?;
        }
        self.take_back(&kept.master);
        self.running.ramp_again(self.k, &self.options)?;
        self.halted = None;
        Ok(())
    }

    /// The master's part of a state taken back as it was: the links' transfers, the outputs held
    /// and last read, the point and the caller's commands.
    fn take_back(&mut self, master: &Master) {
        for (link, transfer) in self.running.links.iter_mut().zip(&master.transfers) {
            link.transfer.clone_from(transfer);
        }
        self.running.buffers.clone_from(&master.buffers);
        self.running.last.clone_from(&master.last);
        self.k = master.k;
        self.commands.clone_from(&master.commands);
    }

    /// After every unit's FMU state was restored at the start (before point 0's exchange): the
    /// master's part of that state, every input sent again at its point.
    fn resume(&mut self, master: &Master) -> Result<(), Error> {
        self.take_back(master);
        for link in &mut self.running.links {
            link.transfer.forget();
        }
        if let Some(commands) = master.commands.as_deref() {
            self.send(commands)?;
        }
        self.running.point(
            self.k,
            self.k,
            &self.experiment,
            &self.options,
            &mut [],
            &[],
        )?;
        self.halted = None;
        Ok(())
    }
}

/// The columns of `running`'s outputs that the observation's `ports` are.
fn observed_columns(running: &Running, ports: &[(String, String)]) -> Result<Vec<usize>, Error> {
    ports
        .iter()
        .map(|(name, _)| {
            running
                .columns
                .iter()
                .position(|c| c == name)
                .ok_or_else(|| Error::Package(format!("{name} is not a Real output of the system")))
        })
        .collect()
}

/// The (component, value reference) of each of the wing drive's inputs `drive`.
fn command_targets(
    running: &Running,
    drive: &[(String, String)],
) -> Result<Vec<(usize, u32)>, Error> {
    drive
        .iter()
        .map(|(name, _)| {
            let (component, variable) = name.split_once('.').expect("component.variable");
            let i = running.components.iter().position(|c| c.name == component);
            let vr = i.and_then(|i| running.components[i].md.variable(variable));
            match (i, vr) {
                (Some(i), Some(v)) => Ok((i, v.value_reference)),
                _ => Err(Error::Package(format!("the system has no input {name}"))),
            }
        })
        .collect()
}

/// The `commands` a flight starts with, by the drive's input names: only for an external
/// controller (the unit commands its own).
fn start_commands(
    controller: Controller,
    commands: Option<&[f64]>,
    command_names: &[String],
) -> Result<Vec<(String, Value)>, Error> {
    match commands {
        Some(_) if controller == Controller::Unit => Err(Error::Parameter(
            "start commands are for the external controller: the FlightController \
             unit commands its own"
                .into(),
        )),
        Some(commands) => {
            checked(commands, command_names)?;
            let values = commands.iter().copied().map(Value::Real);
            Ok(command_names.iter().cloned().zip(values).collect())
        }
        None => Ok(Vec::new()),
    }
}

/// Refuses commands of another number than `names`, or not finite.
fn checked(commands: &[f64], names: &[String]) -> Result<(), Error> {
    if commands.len() != names.len() {
        return Err(Error::Parameter(format!(
            "{} commands given, the wing drive takes {} ({})",
            commands.len(),
            names.len(),
            names.join(", ")
        )));
    }
    match names.iter().zip(commands).find(|(_, x)| !x.is_finite()) {
        Some((name, x)) => Err(Error::Parameter(format!(
            "the command {name} is {x}: give a finite value"
        ))),
        None => Ok(()),
    }
}

/// Every unit's FMU state kept in its memory, in the slots `slots` (none: new ones); the slots.
fn keep(running: &mut Running, slots: &[usize]) -> Result<Vec<usize>, Error> {
    running
        .components
        .iter_mut()
        .enumerate()
        .map(|(i, c)| c.instance.keep(slots.get(i).copied()))
        .collect::<Result<_, _>>()
        .map_err(Error::Unit)
}

#[cfg(test)]
mod tests {
    #[test]
    fn a_flight_may_move_to_another_thread() {
        fn send<T: Send>() {}
        send::<super::Flight>();
    }
}
