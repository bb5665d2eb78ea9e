#![allow(non_snake_case)] // the crate is named after its modelIdentifier, as the FMU library must be
//! The Wind unit: binds `vifs_physics::wind::Wind` to `modeldescriptions/Wind.xml`.

use vifs_physics::Vector3;
use vifs_physics::wind::{GustShape, Wind as WindModel};
use vifs_units::fmi2::{Interface, Model, StateCursor, Values};
use vifs_units::interfaces::wind::{INTERFACE, integer, real};

#[derive(Clone)]
pub struct Wind {
    wind: WindModel,
    time: f64,
}

impl Model for Wind {
    const INTERFACE: &'static Interface = &INTERFACE;

    fn new(v: &Values, start_time: f64) -> Result<Self, String> {
        let r = |s: usize| v.real[s];
        let direction = Vector3::new(
            r(real::GUST_DIRECTION_X),
            r(real::GUST_DIRECTION_Y),
            r(real::GUST_DIRECTION_Z),
        );
        let direction_world = direction
            .try_normalize(1e-12)
            .ok_or("the gust direction must not be zero")?;
        let shape = match v.integer[integer::GUST_SHAPE] {
            1 => GustShape::OneMinusCosine,
            2 => GustShape::Step,
            _ => GustShape::None,
        };
        let wind = WindModel {
            steady_world: Vector3::new(r(real::STEADY_X), r(real::STEADY_Y), r(real::STEADY_Z)),
            shape,
            start: r(real::GUST_START),
            duration: r(real::GUST_DURATION),
            peak: r(real::GUST_PEAK),
            direction_world,
        };
        Ok(Wind {
            wind,
            time: start_time,
        })
    }

    fn calculate_outputs(&mut self, v: &mut Values) -> Result<(), String> {
        let w = self.wind.velocity_world(self.time);
        (
            v.real[real::WIND_X],
            v.real[real::WIND_Y],
            v.real[real::WIND_Z],
        ) = (w.x, w.y, w.z);
        Ok(())
    }

    fn do_step(&mut self, _: &Values, time: f64, step: f64) -> Result<(), String> {
        self.time = time + step;
        Ok(())
    }

    fn state(&mut self, c: &mut StateCursor) -> Result<(), String> {
        c.field(&mut self.time)
    }
}

vifs_units::export_fmi2!(Wind);
