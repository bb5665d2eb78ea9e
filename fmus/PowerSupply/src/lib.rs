#![allow(non_snake_case)] // the crate is named after its modelIdentifier, as the FMU library must be
//! The PowerSupply unit: binds `vifs_physics::power::PowerSupply` to
//! `modeldescriptions/PowerSupply.xml`. The light and the drive's power are held over each step;
//! the outputs follow from the state alone (the bus voltage from the stored energy, the powers
//! as means over the last step), so no output depends on an input of the same instant and the
//! loop WingActuator -> PowerSupply -> WingActuator needs no iteration.

use vifs_physics::power::{PowerSupply as Supply, SolarSheet, Store};
use vifs_units::fmi2::{Interface, Model, StateCursor, StateVisitor, Values};
use vifs_units::interfaces::power_supply::{INTERFACE, real};

#[derive(Clone)]
pub struct PowerSupply {
    supply: Supply,
    /// Means over the last step [W].
    sheet_power: f64,
    charging_power: f64,
}

impl Model for PowerSupply {
    const INTERFACE: &'static Interface = &INTERFACE;
    const STATE_LAYOUT: u32 = 1;

    fn new(v: &Values, _start_time: f64) -> Result<Self, String> {
        let r = v.reals();
        let store = Store {
            capacitance: r(real::STORE_CAPACITANCE),
            voltage_max: r(real::STORE_VOLTAGE_MAX),
            leakage_resistance: r(real::STORE_LEAKAGE_RESISTANCE),
        };
        let initial = r(real::STORE_VOLTAGE_INITIAL);
        if initial > store.voltage_max {
            return Err(format!(
                "store.voltage_initial = {initial} V is above store.voltage_max = {} V",
                store.voltage_max
            ));
        }
        let supply = Supply {
            sheet: SolarSheet {
                area: r(real::SHEET_AREA),
                irradiance: r(real::SHEET_IRRADIANCE),
                efficiency: r(real::SHEET_EFFICIENCY),
            },
            store,
            efficiency: r(real::CONVERTER_EFFICIENCY),
            bus_voltage_max: r(real::BUS_VOLTAGE_MAX),
            energy: store.energy_at(initial),
        };
        Ok(PowerSupply {
            supply,
            sheet_power: 0.0,
            charging_power: 0.0,
        })
    }

    fn calculate_outputs(&mut self, v: &mut Values) -> Result<(), String> {
        let s = &self.supply;
        v.real[real::BUS_VOLTAGE] = s.bus_voltage();
        v.real[real::STORE_VOLTAGE] = s.store_voltage();
        v.real[real::STORE_ENERGY] = s.energy;
        v.real[real::STORE_STATE_OF_CHARGE] = s.state_of_charge();
        v.real[real::SHEET_POWER] = self.sheet_power;
        v.real[real::STORE_CHARGING_POWER] = self.charging_power;
        Ok(())
    }

    fn do_step(&mut self, v: &Values, _time: f64, step: f64) -> Result<(), String> {
        let (light, demand) = (v.real[real::LIGHT], v.real[real::POWER]);
        (self.sheet_power, self.charging_power) = self.supply.step(light, demand, step);
        Ok(())
    }

    fn state(&mut self, c: &mut StateCursor) -> Result<(), String> {
        c.field(&mut self.supply.energy)?;
        c.field(&mut self.sheet_power)?;
        c.field(&mut self.charging_power)
    }
}

vifs_units::export_fmi2!(PowerSupply);
