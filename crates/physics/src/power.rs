//! The power-supply unit of the seed's MFI: "a thin sheet of solar cells at the base of the MFI
//! body", which "can generate up to 20 mW" per cm² (the VIFS paper of Schenato, Deng, Sastry et
//! al., UC Berkeley), an energy store it charges, and the converter that feeds the wing drive's
//! bus from the store.
//!
//! The store is a capacitor of capacitance C charged to at most `voltage_max`, holding
//! E = C v² / 2, leaking through a resistance R (a power v² / R = 2 E / (R C)). The converter
//! passes power at `efficiency` η both ways: the sheet's power P_s charges the store with η P_s,
//! the drive's demand P_d draws P_d / η from it, and the power the drive returns (a negative P_d)
//! charges it with η |P_d|. It has a fixed ratio, so the drive's bus follows the store's voltage:
//! v_bus = v_bus,max v / v_max = v_bus,max sqrt(E / E_max). A full store lets the drive apply its
//! whole voltage; a draining one lowers what it can apply, and the stroke falls short, until the
//! sheet alone sustains what the drive then draws.
//!
//! Over a step the powers are held, so the store's energy follows dE/dt = P - E / τ with
//! P = η P_s - P_d / η (or + η |P_d|) and τ = R C / 2 exactly:
//! E(t + h) = P τ + (E(t) - P τ) e^(-h/τ), kept within [0, E_max] (the sheet's surplus on a full
//! store is shunted; an empty store supplies nothing).

/// The solar sheet: its area, the light it is rated at and the fraction it converts.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SolarSheet {
    /// [m²]
    pub area: f64,
    /// Irradiance at full light [W/m²].
    pub irradiance: f64,
    /// Electrical over incident power [1].
    pub efficiency: f64,
}

impl SolarSheet {
    /// The electrical power at `light`, the fraction of full light on the sheet [W].
    pub fn power(&self, light: f64) -> f64 {
        light * self.irradiance * self.efficiency * self.area
    }
}

/// The energy store: a capacitor with its leakage.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Store {
    /// [F]
    pub capacitance: f64,
    /// The voltage it is charged to at most [V].
    pub voltage_max: f64,
    /// Leakage resistance [Ω].
    pub leakage_resistance: f64,
}

impl Store {
    /// The energy it holds full [J].
    pub fn energy_max(&self) -> f64 {
        0.5 * self.capacitance * self.voltage_max * self.voltage_max
    }

    pub fn energy_at(&self, voltage: f64) -> f64 {
        0.5 * self.capacitance * voltage * voltage
    }

    pub fn voltage_of(&self, energy: f64) -> f64 {
        (2.0 * energy.max(0.0) / self.capacitance).sqrt()
    }

    /// The time constant of the energy's leakage, R C / 2 [s].
    pub fn leakage_time(&self) -> f64 {
        0.5 * self.leakage_resistance * self.capacitance
    }
}

/// The sheet, the store, the converter and the energy stored.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PowerSupply {
    pub sheet: SolarSheet,
    pub store: Store,
    /// The converter's efficiency, each way [1].
    pub efficiency: f64,
    /// The bus voltage at a full store: the most the drive can apply [V].
    pub bus_voltage_max: f64,
    /// [J]
    pub energy: f64,
}

impl PowerSupply {
    /// The power into the store for the sheet's `sheet_power` and the drive's `demand` [W].
    pub fn charging_power(&self, sheet_power: f64, demand: f64) -> f64 {
        let drawn = if demand >= 0.0 {
            demand / self.efficiency
        } else {
            demand * self.efficiency
        };
        self.efficiency * sheet_power - drawn
    }

    /// Advances the store over `step` [s] with the light and the demand held; the sheet's
    /// power and the power into the store over it [W].
    pub fn step(&mut self, light: f64, demand: f64, step: f64) -> (f64, f64) {
        let sheet = self.sheet.power(light);
        let power = self.charging_power(sheet, demand);
        // E e^(-h/τ) + P τ (1 - e^(-h/τ)), in expm1 so that a long τ (a store that hardly
        // leaks) gives E + P h to rounding instead of cancelling P τ against itself
        let tau = self.store.leakage_time();
        let decay = -step / tau;
        let energy = self.energy * decay.exp() - power * tau * decay.exp_m1();
        self.energy = energy.clamp(0.0, self.store.energy_max());
        (sheet, power)
    }

    pub fn store_voltage(&self) -> f64 {
        self.store.voltage_of(self.energy)
    }

    /// The fraction of the full store's energy held [1].
    pub fn state_of_charge(&self) -> f64 {
        self.energy / self.store.energy_max()
    }

    /// The voltage the bus gives the drive: the store's, through the converter's fixed ratio [V].
    pub fn bus_voltage(&self) -> f64 {
        self.bus_voltage_max * self.state_of_charge().sqrt()
    }

    /// The sheet area at which the sheet alone covers a steady `demand` at `light` [m²]:
    /// η P_s = P_d / η.
    pub fn area_to_sustain(&self, demand: f64, light: f64) -> f64 {
        demand / (self.efficiency * self.efficiency * self.sheet.power(light) / self.sheet.area)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn supply() -> PowerSupply {
        let store = Store {
            capacitance: 0.01,
            voltage_max: 3.0,
            leakage_resistance: 1e300,
        };
        PowerSupply {
            sheet: SolarSheet {
                area: 4e-5,
                irradiance: 1000.0,
                efficiency: 0.2,
            },
            store,
            efficiency: 0.8,
            bus_voltage_max: 150.0,
            energy: store.energy_max(),
        }
    }

    #[test]
    fn full_light_gives_the_seeds_twenty_milliwatts_a_square_centimetre() {
        let sheet = supply().sheet;
        let per_cm2 = sheet.power(1.0) / (sheet.area * 1e4);
        assert!((per_cm2 - 0.020).abs() < 1e-15, "{per_cm2}");
        assert_eq!(sheet.power(0.0), 0.0);
    }

    #[test]
    fn the_store_drains_linearly_without_leakage_and_stops_empty() {
        let mut s = supply();
        let (demand, light) = (0.01, 1.0);
        let net = s.charging_power(s.sheet.power(light), demand);
        // 0.8 * 8 mW - 10 mW / 0.8 = -6.1 mW
        assert!((net - (0.8 * 0.008 - 0.01 / 0.8)).abs() < 1e-15);
        let e0 = s.energy;
        for _ in 0..1000 {
            s.step(light, demand, 1e-3);
        }
        assert!((s.energy - (e0 + net * 1.0)).abs() < 1e-12, "{}", s.energy);
        for _ in 0..100_000 {
            s.step(light, demand, 1e-3);
        }
        assert_eq!(s.energy, 0.0);
        assert_eq!(s.bus_voltage(), 0.0);
        // the sheet alone charges it again, up to full and no further
        for _ in 0..100_000 {
            s.step(light, 0.0, 1e-3);
        }
        assert_eq!(s.energy, s.store.energy_max());
        assert_eq!(s.bus_voltage(), 150.0);
    }

    #[test]
    fn leakage_decays_the_energy_with_its_time_constant() {
        let mut s = supply();
        s.store.leakage_resistance = 1000.0; // tau = R C / 2 = 5 s
        let e0 = s.energy;
        let n = 5000;
        for _ in 0..n {
            s.step(0.0, 0.0, 1e-3);
        }
        let expected = e0 * (-1.0_f64).exp();
        assert!((s.energy / expected - 1.0).abs() < 1e-12, "{}", s.energy);
        // one long step is the same as many short ones: the solution is exact
        let mut once = supply();
        once.store.leakage_resistance = 1000.0;
        once.step(0.0, 0.0, 5.0);
        assert!((once.energy / s.energy - 1.0).abs() < 1e-12);
    }

    #[test]
    fn returned_power_charges_the_store_at_the_converters_efficiency() {
        let s = supply();
        assert!((s.charging_power(0.0, -0.001) - 0.0008).abs() < 1e-18);
        assert!((s.charging_power(0.0, 0.001) + 0.00125).abs() < 1e-18);
    }

    #[test]
    fn the_bus_follows_the_stores_voltage_through_a_fixed_ratio() {
        let mut s = supply();
        s.energy = s.store.energy_at(1.5);
        assert!((s.store_voltage() - 1.5).abs() < 1e-12);
        assert!((s.bus_voltage() - 75.0).abs() < 1e-9);
        assert!((s.state_of_charge() - 0.25).abs() < 1e-12);
    }

    #[test]
    fn the_area_that_sustains_a_demand_balances_it() {
        let mut s = supply();
        let area = s.area_to_sustain(0.01, 1.0);
        s.sheet.area = area;
        assert!(s.charging_power(s.sheet.power(1.0), 0.01).abs() < 1e-15);
        // 10 mW / (0.8^2 * 200 W/m^2) = 0.78 cm^2
        assert!((area * 1e4 - 0.01 / (0.64 * 200.0) * 1e4).abs() < 1e-12);
    }
}
