#![allow(non_snake_case)] // the crate is named after its modelIdentifier, as the FMU library must be
//! The WingActuator unit: binds `vifs_physics::wingbeat::WingbeatGenerator` (the kinematic
//! model: the wings follow the commanded wingbeat exactly) to the variables of
//! `modeldescriptions/WingActuator.xml`.

use vifs_physics::wingbeat::{WingCommand, WingbeatCommand, WingbeatGenerator};
use vifs_units::fmi2::{Interface, Model, Values};
use vifs_units::interfaces::wing_actuator::{INTERFACE, real};

#[derive(Clone)]
pub struct WingActuator {
    generator: WingbeatGenerator,
    time: f64,
}

/// Slots of each wing's five commands and six outputs.
const COMMANDS: [[usize; 5]; 2] = [
    [
        real::CMD_LEFT_STROKE_AMPLITUDE,
        real::CMD_LEFT_STROKE_OFFSET,
        real::CMD_LEFT_SPLIT_CYCLE,
        real::CMD_LEFT_ANGLE_OF_ATTACK,
        real::CMD_LEFT_ROTATION_TIMING,
    ],
    [
        real::CMD_RIGHT_STROKE_AMPLITUDE,
        real::CMD_RIGHT_STROKE_OFFSET,
        real::CMD_RIGHT_SPLIT_CYCLE,
        real::CMD_RIGHT_ANGLE_OF_ATTACK,
        real::CMD_RIGHT_ROTATION_TIMING,
    ],
];
const OUTPUTS: [[usize; 6]; 2] = [
    [
        real::LEFT_STROKE,
        real::LEFT_STROKE_RATE,
        real::LEFT_STROKE_ACCELERATION,
        real::LEFT_ROTATION,
        real::LEFT_ROTATION_RATE,
        real::LEFT_ROTATION_ACCELERATION,
    ],
    [
        real::RIGHT_STROKE,
        real::RIGHT_STROKE_RATE,
        real::RIGHT_STROKE_ACCELERATION,
        real::RIGHT_ROTATION,
        real::RIGHT_ROTATION_RATE,
        real::RIGHT_ROTATION_ACCELERATION,
    ],
];

fn command(v: &Values) -> WingbeatCommand {
    WingbeatCommand {
        frequency: v.real[real::CMD_FREQUENCY],
        wings: COMMANDS.map(|[amplitude, offset, split, alpha, timing]| WingCommand {
            stroke_amplitude: v.real[amplitude],
            stroke_offset: v.real[offset],
            split_cycle: v.real[split],
            angle_of_attack: v.real[alpha],
            rotation_timing: v.real[timing],
        }),
    }
}

impl Model for WingActuator {
    const INTERFACE: &'static Interface = &INTERFACE;

    fn new(v: &Values, start_time: f64) -> Result<Self, String> {
        let generator =
            WingbeatGenerator::new(start_time, command(v), v.real[real::ROTATION_DURATION])?;
        Ok(WingActuator {
            generator,
            time: start_time,
        })
    }

    fn calculate_outputs(&mut self, v: &mut Values) -> Result<(), String> {
        for (k, slots) in self.generator.kinematics(self.time).iter().zip(OUTPUTS) {
            let values = [
                k.stroke,
                k.stroke_rate,
                k.stroke_acceleration,
                k.rotation,
                k.rotation_rate,
                k.rotation_acceleration,
            ];
            for (slot, value) in slots.iter().zip(values) {
                v.real[*slot] = value;
            }
        }
        Ok(())
    }

    fn do_step(&mut self, v: &Values, time: f64, step: f64) -> Result<(), String> {
        self.generator.advance(time + step, &command(v))?;
        self.time = time + step;
        Ok(())
    }

    fn state(&self) -> Vec<f64> {
        [vec![self.time], self.generator.to_state()].concat()
    }

    fn set_state(&mut self, x: &[f64]) -> Result<(), String> {
        let (&time, generator) = x.split_first().ok_or("empty wing actuator state")?;
        self.generator =
            WingbeatGenerator::from_state(self.generator.rotation_duration, generator)?;
        self.time = time;
        Ok(())
    }
}

vifs_units::export_fmi2!(WingActuator);
