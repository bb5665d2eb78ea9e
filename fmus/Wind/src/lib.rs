#![allow(non_snake_case)] // the crate is named after its modelIdentifier, as the FMU library must be
//! The Wind unit: binds `vifs_physics::wind::Wind` to `modeldescriptions/Wind.xml`.

use vifs_physics::wind::{GustShape, Wind as WindModel};
use vifs_units::fmi2::{Interface, Model, StateCursor, StateVisitor, Values};
use vifs_units::interfaces::wind::{INTERFACE, integer, real};

#[derive(Clone)]
pub struct Wind {
    wind: WindModel,
    time: f64,
}

impl Model for Wind {
    const INTERFACE: &'static Interface = &INTERFACE;
    const STATE_LAYOUT: u32 = 1;

    fn new(v: &Values, start_time: f64) -> Result<Self, String> {
        let r = v.reals();
        let direction_world = v
            .vec3(real::GUST_DIRECTION)
            .try_normalize(1e-12)
            .ok_or("the gust direction must not be zero")?;
        let shape = match v.integer[integer::GUST_SHAPE] {
            1 => GustShape::OneMinusCosine,
            2 => GustShape::Step,
            _ => GustShape::None,
        };
        let wind = WindModel {
            steady_world: v.vec3(real::STEADY),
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
        v.set_vec3(real::WIND, &self.wind.velocity_world(self.time));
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
