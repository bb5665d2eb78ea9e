#![allow(non_snake_case)] // the crate is named after its modelIdentifier, as the FMU library must be
//! The InertialSensors unit: binds `vifs_physics::sensors` (rate gyro for the halteres,
//! accelerometer, ocelli, compass) to `modeldescriptions/InertialSensors.xml`. Noise is drawn once
//! per communication step from a generator seeded by `seed`, so reads between steps agree and a
//! run repeats exactly.

use vifs_physics::sensors::{Compass, Errors, Noise, Ocelli, RateGyro};
use vifs_units::fmi2::{Interface, Model, StateCursor, Values};
use vifs_units::interfaces::inertial_sensors::{INTERFACE, integer, real};

#[derive(Clone)]
pub struct InertialSensors {
    gyro: RateGyro,
    accelerometer: Errors,
    ocelli: Ocelli,
    compass: Compass,
    /// Advances once per step; `sample` draws this step's noise.
    generator: Noise,
    sample: Noise,
    /// The last step size and the gyro filter's gain for it (derived, not state): the steps
    /// are mostly of one size, so the exponential is taken once.
    gyro_gain: (f64, f64),
}

impl Model for InertialSensors {
    const INTERFACE: &'static Interface = &INTERFACE;
    const STATE_LAYOUT: u32 = 1;

    fn new(v: &Values, _: f64) -> Result<Self, String> {
        let r = v.reals();
        let gyro = RateGyro {
            bandwidth: r(real::GYRO_BANDWIDTH),
            errors: Errors {
                bias: v.vec3(real::GYRO_BIAS),
                noise: r(real::GYRO_NOISE),
            },
            filtered: v.vec3(real::ANGULAR_VELOCITY),
        };
        let accelerometer = Errors {
            bias: v.vec3(real::ACCELEROMETER_BIAS),
            noise: r(real::ACCELEROMETER_NOISE),
        };
        let ocelli = Ocelli::new(
            r(real::OCELLI_ELEVATION),
            r(real::OCELLI_SKY_LUMINANCE),
            r(real::OCELLI_GROUND_LUMINANCE),
            r(real::OCELLI_NOISE),
        );
        if ocelli.sky <= ocelli.ground {
            return Err(format!(
                "the sky ({}) must be brighter than the ground ({}) for the ocelli",
                ocelli.sky, ocelli.ground
            ));
        }
        let compass = Compass::earth(
            r(real::COMPASS_FIELD_STRENGTH),
            r(real::COMPASS_INCLINATION),
            r(real::COMPASS_DECLINATION),
            r(real::COMPASS_NOISE),
        );
        let mut generator = Noise::new(v.integer[integer::SEED] as u64, 0);
        let sample = Noise::new(generator.next_u64(), 1);
        Ok(InertialSensors {
            gyro,
            accelerometer,
            ocelli,
            compass,
            generator,
            sample,
            gyro_gain: (f64::NAN, 0.0),
        })
    }

    fn calculate_outputs(&mut self, v: &mut Values) -> Result<(), String> {
        let q = v.attitude(real::QUATERNION);
        let specific_force = v.vec3(real::SPECIFIC_FORCE);
        let mut noise = self.sample;
        let gyro = self.gyro.read(&mut noise);
        let accelerometer =
            specific_force + self.accelerometer.bias + noise.vector(self.accelerometer.noise);
        let (roll, pitch) = self.ocelli.read(&q, &mut noise);
        let (field, heading) = self.compass.read(&q, roll, pitch, &mut noise);
        v.set_vec3(real::GYRO, &gyro);
        v.set_vec3(real::ACCELEROMETER, &accelerometer);
        v.set_vec3(real::COMPASS, &field);
        (v.real[real::OCELLI_ROLL], v.real[real::OCELLI_PITCH]) = (roll, pitch);
        v.real[real::HEADING] = heading;
        Ok(())
    }

    fn do_step(&mut self, v: &Values, _: f64, step: f64) -> Result<(), String> {
        if self.gyro_gain.0 != step {
            self.gyro_gain = (step, self.gyro.gain(step));
        }
        self.gyro
            .step_by(&v.vec3(real::ANGULAR_VELOCITY), self.gyro_gain.1);
        self.sample = Noise::new(self.generator.next_u64(), 1);
        Ok(())
    }

    fn state(&mut self, c: &mut StateCursor) -> Result<(), String> {
        c.vec3(&mut self.gyro.filtered)?;
        // `calculate_outputs` draws from a copy of `sample`: each generator is its u64
        c.u64(&mut self.generator.state)?;
        c.u64(&mut self.sample.state)
    }
}

vifs_units::export_fmi2!(InertialSensors);
