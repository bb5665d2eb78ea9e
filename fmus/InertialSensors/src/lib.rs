#![allow(non_snake_case)] // the crate is named after its modelIdentifier, as the FMU library must be
//! The InertialSensors unit: binds `vifs_physics::sensors` (rate gyro for the halteres,
//! accelerometer, ocelli, compass) to `modeldescriptions/InertialSensors.xml`. Noise is drawn once
//! per communication step from a generator seeded by `seed`, so reads between steps agree and a
//! run repeats exactly.

use vifs_physics::Vector3;
use vifs_physics::nalgebra::{Quaternion, UnitQuaternion};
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
}

fn vector(v: &Values, slots: [usize; 3]) -> Vector3<f64> {
    Vector3::new(v.real[slots[0]], v.real[slots[1]], v.real[slots[2]])
}

fn write(v: &mut Values, slots: &[usize], x: &[f64]) {
    for (s, value) in slots.iter().zip(x) {
        v.real[*s] = *value;
    }
}

impl Model for InertialSensors {
    const INTERFACE: &'static Interface = &INTERFACE;

    fn new(v: &Values, _: f64) -> Result<Self, String> {
        let r = |s: usize| v.real[s];
        let gyro = RateGyro {
            bandwidth: r(real::GYRO_BANDWIDTH),
            errors: Errors {
                bias: vector(v, [real::GYRO_BIAS_X, real::GYRO_BIAS_Y, real::GYRO_BIAS_Z]),
                noise: r(real::GYRO_NOISE),
            },
            filtered: vector(
                v,
                [
                    real::ANGULAR_VELOCITY_X,
                    real::ANGULAR_VELOCITY_Y,
                    real::ANGULAR_VELOCITY_Z,
                ],
            ),
        };
        let accelerometer = Errors {
            bias: vector(
                v,
                [
                    real::ACCELEROMETER_BIAS_X,
                    real::ACCELEROMETER_BIAS_Y,
                    real::ACCELEROMETER_BIAS_Z,
                ],
            ),
            noise: r(real::ACCELEROMETER_NOISE),
        };
        let ocelli = Ocelli {
            elevation: r(real::OCELLI_ELEVATION),
            sky: r(real::OCELLI_SKY_LUMINANCE),
            ground: r(real::OCELLI_GROUND_LUMINANCE),
            noise: r(real::OCELLI_NOISE),
        };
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
        })
    }

    fn calculate_outputs(&mut self, v: &mut Values) -> Result<(), String> {
        let q = UnitQuaternion::from_quaternion(Quaternion::new(
            v.real[real::QUATERNION_W],
            v.real[real::QUATERNION_X],
            v.real[real::QUATERNION_Y],
            v.real[real::QUATERNION_Z],
        ));
        let specific_force = vector(
            v,
            [
                real::SPECIFIC_FORCE_X,
                real::SPECIFIC_FORCE_Y,
                real::SPECIFIC_FORCE_Z,
            ],
        );
        let mut noise = self.sample;
        let gyro = self.gyro.read(&mut noise);
        let accelerometer =
            specific_force + self.accelerometer.bias + noise.vector(self.accelerometer.noise);
        let (roll, pitch) = self.ocelli.read(&q, &mut noise);
        let (field, heading) = self.compass.read(&q, roll, pitch, &mut noise);
        write(
            v,
            &[real::GYRO_X, real::GYRO_Y, real::GYRO_Z],
            gyro.as_slice(),
        );
        write(
            v,
            &[
                real::ACCELEROMETER_X,
                real::ACCELEROMETER_Y,
                real::ACCELEROMETER_Z,
            ],
            accelerometer.as_slice(),
        );
        write(v, &[real::OCELLI_ROLL, real::OCELLI_PITCH], &[roll, pitch]);
        write(
            v,
            &[
                real::COMPASS_X,
                real::COMPASS_Y,
                real::COMPASS_Z,
                real::HEADING,
            ],
            &[field.x, field.y, field.z, heading],
        );
        Ok(())
    }

    fn do_step(&mut self, v: &Values, _: f64, step: f64) -> Result<(), String> {
        self.gyro.step(
            &vector(
                v,
                [
                    real::ANGULAR_VELOCITY_X,
                    real::ANGULAR_VELOCITY_Y,
                    real::ANGULAR_VELOCITY_Z,
                ],
            ),
            step,
        );
        self.sample = Noise::new(self.generator.next_u64(), 1);
        Ok(())
    }

    fn state(&mut self, c: &mut StateCursor) -> Result<(), String> {
        c.vec3(&mut self.gyro.filtered)?;
        c.u64(&mut self.generator.state)?;
        c.u64(&mut self.sample.state)
    }
}

vifs_units::export_fmi2!(InertialSensors);
