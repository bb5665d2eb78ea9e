#![allow(non_snake_case)] // the crate is named after its modelIdentifier, as the FMU library must be
//! The WingActuator unit: the wingbeat commands through `vifs_physics::wingbeat` (kinematic
//! model: the wings follow the commanded wingbeat exactly) or, with `model = 2`, through the
//! electromechanical drive of `vifs_physics::thorax` (drive voltages that invert the resonant
//! wing-thorax along the commanded wingbeat, loaded by the air of the Aerodynamics unit with
//! `air_coupling`, else by the internal damping), bound to `modeldescriptions/WingActuator.xml`.
//! A command that needs more than the voltage limit is flown as `Thorax::achievable` makes it
//! (its offset and split cycle scaled down), said once per episode through the logger.
//!
//! The air's inputs act through the integrator only: they are held over each step, and every
//! output at the end of a step is computed from the state and the load of that step, so no output
//! depends on an input of the same instant (ModelStructure lists none) and the loop
//! WingActuator -> Aerodynamics -> WingActuator needs no iteration.

use vifs_physics::thorax::{Achievable, AirLoad, RotationServo, StrokeState, Thorax};
use vifs_physics::wing::WingKinematics;
use vifs_physics::wingbeat::{WingCommand, WingbeatCommand, WingbeatGenerator};
use vifs_units::fmi2::{Interface, Model, StateCursor, StateVisitor, Values};
use vifs_units::interfaces::wing_actuator::{INTERFACE, boolean, integer, real, real::sides};

#[derive(Clone)]
pub struct WingActuator {
    generator: WingbeatGenerator,
    time: f64,
    drive: Option<Electromechanical>,
}

/// The electromechanical drive, the state of each wing's stroke and rotation, and what the last
/// substep ended with (the outputs).
#[derive(Clone)]
struct Electromechanical {
    thorax: Thorax,
    servo: RotationServo,
    air_coupling: bool,
    stroke: [StrokeState; 2],
    rotation: [StrokeState; 2],
    /// The air's load held over the last step (with `air_coupling`).
    load: [AirLoad; 2],
    rotation_moment: [f64; 2],
    /// Drive targets at the end of the last substep.
    targets: [Targets; 2],
    /// Mean electrical and mechanical power over the last step [W].
    power: f64,
    mechanical_power: f64,
    /// The last command at the inputs, the bus voltage then, and what the drive flies for each
    /// wing.
    flown: Option<(WingbeatCommand, f64, [Achievable; 2])>,
    /// The smaller asymmetry and amplitude scale of both wings for that command [1].
    scales: [f64; 2],
    /// Whether that command saturates the drive: an episode lasts while commands do.
    saturated: bool,
    /// The warning that opened an episode, until the runtime takes it.
    warning: Option<String>,
}

/// What the drive applies to one wing at one instant.
#[derive(Clone, Copy, Default)]
struct Targets {
    /// Voltage the commanded stroke needs, before the limit [V].
    required: f64,
    /// Voltage applied [V].
    voltage: f64,
    /// Rotation servo reference [rad].
    reference: f64,
}

/// The step in which the drive takes up the bus voltage [V]: 1/300 of the MFI's 150 V.
const BUS_QUANTUM: f64 = 0.5;

/// Substeps per wingbeat of the RK4 integration of the drive.
const SUBSTEPS_PER_WINGBEAT: f64 = 400.0;
/// Work budget of one communication step of the drive (about 0.1 s): 500 wingbeats.
const MAX_SUBSTEPS: f64 = 200_000.0;

fn command(v: &Values) -> WingbeatCommand {
    WingbeatCommand {
        frequency: v.real[real::CMD_FREQUENCY],
        wings: [0, 1].map(|w| WingCommand {
            stroke_amplitude: v.real[sides::CMD_STROKE_AMPLITUDE[w]],
            stroke_offset: v.real[sides::CMD_STROKE_OFFSET[w]],
            split_cycle: v.real[sides::CMD_SPLIT_CYCLE[w]],
            angle_of_attack: v.real[sides::CMD_ANGLE_OF_ATTACK[w]],
            rotation_timing: v.real[sides::CMD_ROTATION_TIMING[w]],
        }),
    }
}

impl Electromechanical {
    /// The wingbeat the drive flies for `command` (the last answer while the command is the
    /// same; a command the generator will refuse passes unchanged), and the warning that opens
    /// a saturation episode.
    fn flown(&mut self, command: &WingbeatCommand) -> WingbeatCommand {
        if WingbeatGenerator::check(command).is_err() {
            return *command;
        }
        let bus = self.thorax.bus_voltage;
        let achievable = match &self.flown {
            Some((last, last_bus, achievable)) if last == command && *last_bus == bus => {
                *achievable
            }
            _ => {
                let thorax = &self.thorax;
                let achievable = command
                    .wings
                    .map(|w| thorax.achievable(&w, command.frequency));
                self.flown = Some((*command, bus, achievable));
                achievable
            }
        };
        let scale = |pick: fn(&Achievable) -> f64| achievable.iter().map(pick).fold(1.0, f64::min);
        self.scales = [scale(|a| a.asymmetry_scale), scale(|a| a.amplitude_scale)];
        let saturated = self.scales.iter().any(|&x| x < 1.0);
        if saturated && !self.saturated {
            let needed = command
                .wings
                .iter()
                .map(|w| self.thorax.peak_required_voltage(w, command.frequency))
                .fold(0.0, f64::max);
            let limit = if self.thorax.bus_voltage < self.thorax.max_voltage {
                format!(
                    "the {:.0} V the supply's bus gives (below actuator.max_voltage = {:.0} V)",
                    self.thorax.bus_voltage, self.thorax.max_voltage
                )
            } else {
                format!("actuator.max_voltage = {:.0} V", self.thorax.max_voltage)
            };
            self.warning = Some(format!(
                "the commanded wingbeat needs {needed:.0} V, more than {limit}: the drive flies \
                 its stroke offset and split cycle at {:.2} of the command and its amplitude at \
                 {:.2}, until a command fits again",
                self.scales[0], self.scales[1]
            ));
        }
        self.saturated = saturated;
        WingbeatCommand {
            frequency: command.frequency,
            wings: achievable.map(|a| a.command),
        }
    }

    /// Takes up the bus voltage for the next step, in steps of [`BUS_QUANTUM`]: a draining
    /// supply makes the drive plan its wingbeat again ([`Self::flown`]) only when its limit has
    /// moved by one, and a pure function of the input plans the same after a restored state.
    fn hold_supply(&mut self, v: &Values) {
        let bus = v.real[real::BUS_VOLTAGE];
        self.thorax.bus_voltage = (bus / BUS_QUANTUM).floor() * BUS_QUANTUM;
    }

    /// Takes up the air's inputs for the next step (kept as they are without `air_coupling`).
    fn hold_air(&mut self, v: &Values) {
        if self.air_coupling {
            for w in 0..2 {
                self.load[w] = AirLoad {
                    moment: v.real[sides::STROKE_MOMENT[w]],
                    added_inertia: v.real[sides::STROKE_ADDED_INERTIA[w]],
                };
                self.rotation_moment[w] = v.real[sides::ROTATION_MOMENT[w]];
            }
        }
    }

    /// The air on wing `w` moving at `rate`: the held inputs, or the internal damping.
    fn air(&self, w: usize, rate: f64) -> AirLoad {
        if self.air_coupling {
            self.load[w]
        } else {
            self.thorax.internal_air(rate)
        }
    }

    /// The drive's targets for the commanded `kinematics`: the voltage that makes the stroke
    /// follow it (under the air as the drive knows it: the held inputs, or the internal damping
    /// at the commanded rate) and the servo reference that makes the rotation follow it.
    fn targets(&self, kinematics: &[WingKinematics; 2]) -> [Targets; 2] {
        [0, 1].map(|w| {
            let k = &kinematics[w];
            let required = self.thorax.required_voltage(
                k.stroke,
                k.stroke_rate,
                k.stroke_acceleration,
                &self.air(w, k.stroke_rate),
            );
            Targets {
                required,
                voltage: self.thorax.limit(required),
                reference: self.servo.reference_for(
                    k.rotation,
                    k.rotation_rate,
                    k.rotation_acceleration,
                    self.rotation_moment[w],
                ),
            }
        })
    }

    /// Advances the drive and the generator by `step`, in spans rather than absolute times so
    /// substeps keep their resolution late in a run.
    fn step(
        &mut self,
        generator: &mut WingbeatGenerator,
        command: &WingbeatCommand,
        step: f64,
    ) -> Result<(), String> {
        let frequency = command.frequency.max(generator.command().frequency);
        let n = (step * frequency * SUBSTEPS_PER_WINGBEAT).ceil().max(1.0);
        if n.is_nan() || n > MAX_SUBSTEPS {
            return Err(format!(
                "a step of {step:.3e} s is {:.3e} wingbeats of the electromechanical drive, more \
                 than the {:.0} one step may take",
                step * frequency,
                MAX_SUBSTEPS / SUBSTEPS_PER_WINGBEAT
            ));
        }
        let n = n as usize;
        let h = step / n as f64;
        let command = &self.flown(command);
        let (mut electrical, mut mechanical) = (0.0, 0.0);
        for _ in 0..n {
            let mut stages = [self.targets; 3];
            for (stage, span) in [0.0, 0.5 * h, 0.5 * h].into_iter().enumerate() {
                generator.advance_by(span, command)?;
                stages[stage] = self.targets(&generator.kinematics_ahead(0.0));
            }
            for w in 0..2 {
                let (stroke, work) =
                    self.thorax
                        .rk4(&self.stroke[w], h, stages.map(|s| s[w].voltage), |s| {
                            self.air(w, s.rate)
                        });
                self.stroke[w] = stroke;
                self.rotation[w] = self.servo.rk4(
                    &self.rotation[w],
                    h,
                    stages.map(|s| s[w].reference),
                    self.rotation_moment[w],
                );
                // the charge from the voltage the last substep ended with, a step from it
                // included (the held air changes at a communication point)
                electrical += self.thorax.electrical_energy(
                    self.targets[w].voltage,
                    stages[2][w].voltage,
                    work,
                );
                mechanical += work;
            }
            self.targets = stages[2];
        }
        (self.power, self.mechanical_power) = (electrical / step, mechanical / step);
        Ok(())
    }

    /// Both wings' kinematics: the state, and the accelerations under the last targets and load.
    fn kinematics(&self) -> [WingKinematics; 2] {
        [0, 1].map(|w| {
            let (s, r, t) = (self.stroke[w], self.rotation[w], self.targets[w]);
            WingKinematics {
                stroke: s.angle,
                stroke_rate: s.rate,
                stroke_acceleration: self
                    .thorax
                    .acceleration(&s, t.voltage, &self.air(w, s.rate)),
                rotation: r.angle,
                rotation_rate: r.rate,
                rotation_acceleration: self.servo.acceleration(
                    &r,
                    t.reference,
                    self.rotation_moment[w],
                ),
            }
        })
    }

    /// Every number of the drive that evolves (the rest follows from the parameters; the
    /// targets, from the generator: see [`WingActuator::state`]).
    fn state(&mut self, c: &mut StateCursor) -> Result<(), String> {
        for s in self.stroke.iter_mut().chain(&mut self.rotation) {
            c.field(&mut s.angle)?;
            c.field(&mut s.rate)?;
        }
        for l in &mut self.load {
            c.field(&mut l.moment)?;
            c.field(&mut l.added_inertia)?;
        }
        c.fields(&mut self.rotation_moment)?;
        c.field(&mut self.power)?;
        c.field(&mut self.mechanical_power)?;
        c.fields(&mut self.scales)?;
        c.flag(&mut self.saturated)
    }
}

impl Model for WingActuator {
    const INTERFACE: &'static Interface = &INTERFACE;
    const STATE_LAYOUT: u32 = 2;

    fn new(v: &Values, start_time: f64) -> Result<Self, String> {
        let mut command = command(v);
        let mut drive = (v.integer[integer::MODEL] == 2)
            .then(|| {
                let servo = RotationServo {
                    natural_frequency: v.real[real::ROTATION_NATURAL_FREQUENCY],
                    damping_ratio: v.real[real::ROTATION_DAMPING_RATIO],
                    inertia: v.real[real::ROTATION_INERTIA],
                };
                Ok::<_, String>(Electromechanical {
                    thorax: Thorax::from_parameters(&INTERFACE.named(v))?,
                    servo,
                    air_coupling: v.boolean[boolean::AIR_COUPLING],
                    stroke: [StrokeState::default(); 2],
                    rotation: [StrokeState::default(); 2],
                    load: [AirLoad::default(); 2],
                    rotation_moment: [0.0; 2],
                    targets: [Targets::default(); 2],
                    power: 0.0,
                    mechanical_power: 0.0,
                    flown: None,
                    scales: [1.0; 2],
                    saturated: false,
                    warning: None,
                })
            })
            .transpose()?;
        if let Some(drive) = &mut drive {
            drive.hold_supply(v);
            command = drive.flown(&command);
        }
        let generator =
            WingbeatGenerator::new(start_time, command, v.real[real::ROTATION_DURATION])?;
        if let Some(drive) = &mut drive {
            // the wings start where the command starts them, at rest, with its targets
            let kinematics = generator.kinematics_ahead(0.0);
            drive.stroke = kinematics.map(|k| StrokeState {
                angle: k.stroke,
                rate: k.stroke_rate,
            });
            drive.rotation = kinematics.map(|k| StrokeState {
                angle: k.rotation,
                rate: k.rotation_rate,
            });
            drive.hold_air(v);
            drive.targets = drive.targets(&kinematics);
        }
        Ok(WingActuator {
            generator,
            time: start_time,
            drive,
        })
    }

    fn calculate_outputs(&mut self, v: &mut Values) -> Result<(), String> {
        let kinematics = match &self.drive {
            Some(d) => d.kinematics(),
            None => self.generator.kinematics_ahead(0.0),
        };
        for (w, k) in kinematics.iter().enumerate() {
            for (slots, value) in sides::KINEMATICS.iter().zip(k.to_array()) {
                v.real[slots[w]] = value;
            }
        }
        let (targets, power, mechanical_power) = match &self.drive {
            Some(d) => (d.targets, d.power, d.mechanical_power),
            None => ([Targets::default(); 2], 0.0, 0.0),
        };
        for (w, t) in targets.iter().enumerate() {
            v.real[sides::VOLTAGE[w]] = t.voltage;
            v.real[sides::REQUIRED_VOLTAGE[w]] = t.required;
        }
        v.real[real::POWER] = power;
        v.real[real::MECHANICAL_POWER] = mechanical_power;
        let [asymmetry, amplitude] = self.drive.as_ref().map_or([1.0; 2], |d| d.scales);
        v.real[real::ASYMMETRY_SCALE] = asymmetry;
        v.real[real::AMPLITUDE_SCALE] = amplitude;
        Ok(())
    }

    fn do_step(&mut self, v: &Values, time: f64, step: f64) -> Result<(), String> {
        let command = command(v);
        match &mut self.drive {
            Some(drive) => {
                drive.hold_supply(v);
                drive.hold_air(v);
                drive.step(&mut self.generator, &command, step)?
            }
            None => self.generator.advance_by(step, &command)?,
        }
        self.time = time + step;
        Ok(())
    }

    fn take_warning(&mut self) -> Option<String> {
        self.drive.as_mut().and_then(|d| d.warning.take())
    }

    /// The time, the drive where `model = 2` (the parameters say whether there is one), and
    /// the generator, which checks its own state like input.
    fn state(&mut self, c: &mut StateCursor) -> Result<(), String> {
        c.field(&mut self.time)?;
        if let Some(drive) = &mut self.drive {
            drive.state(c)?;
        }
        self.generator.state(c)?;
        if let Some(drive) = &mut self.drive
            && c.restoring()
        {
            // the targets the last step ended with: the generator's kinematics under the air held
            drive.targets = drive.targets(&self.generator.kinematics_ahead(0.0));
        }
        Ok(())
    }
}

vifs_units::export_fmi2!(WingActuator);
