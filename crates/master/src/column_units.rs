//! The unit of a table's column: a variable's from its unit's model description, a fact's from
//! its targets', a metric's from its signal's over its divisors' (a named unit where one has
//! those exponents, "1" for a ratio). `vifs plot` labels its axes with them; a sweep gives them
//! per column ([`crate::sweep::Sweep::units`]), which Python's `vifs.sweep` returns in its
//! frame's `attrs["units"]`.

use std::collections::BTreeMap;
use std::path::Path;

use vifs_modeldescription::ModelDescription;

use crate::error::Error;
use crate::facts::Mapping;
use crate::metrics::{Metric, preset_column};

/// The project's units, whose variables name the columns of a table read without its package.
const PROJECT_UNITS: [&str; 7] = [
    include_str!("../../../modeldescriptions/Aerodynamics.xml"),
    include_str!("../../../modeldescriptions/BodyDynamics.xml"),
    include_str!("../../../modeldescriptions/FlightController.xml"),
    include_str!("../../../modeldescriptions/InertialSensors.xml"),
    include_str!("../../../modeldescriptions/OpticFlow.xml"),
    include_str!("../../../modeldescriptions/Wind.xml"),
    include_str!("../../../modeldescriptions/WingActuator.xml"),
];

/// Where the columns' units come from: the system's components by name (and its facts), or
/// else any of the project's units that has the variable (when those that have it agree).
pub struct ColumnUnits {
    components: BTreeMap<String, ModelDescription>,
    mapping: Mapping,
    project: Vec<ModelDescription>,
}

impl ColumnUnits {
    /// The units of a system's components and facts.
    pub fn new(components: BTreeMap<String, ModelDescription>, mapping: Mapping) -> ColumnUnits {
        ColumnUnits {
            components,
            mapping,
            project: Vec::new(),
        }
    }

    /// The units of `package`'s components, with the project's units for any other name (all
    /// of them without a package).
    pub fn of_package(package: Option<&Path>) -> Result<ColumnUnits, Error> {
        let mut units = match package {
            Some(path) => {
                let system = crate::system::System::open(path, &Default::default())?;
                let components = system.components.into_iter().map(|c| (c.name, c.md));
                ColumnUnits::new(components.collect(), system.mapping)
            }
            None => ColumnUnits::new(BTreeMap::new(), Mapping::default()),
        };
        units.project = PROJECT_UNITS
            .iter()
            .map(|xml| vifs_modeldescription::parse(xml).map_err(Error::Package))
            .collect::<Result<_, _>>()?;
        Ok(units)
    }

    /// The unit of `component.variable`, or of a fact (its first target's).
    pub fn variable(&self, name: &str) -> Option<String> {
        self.defined(name).map(|(unit, _)| unit)
    }

    /// A column of a sweep's table: a parameter (`component.variable` or a fact), or a metric
    /// by its text (`max:body.position.y`) or a scenario's metric by its name (`lift_weight`).
    pub fn column(&self, name: &str) -> Option<String> {
        if is_parameter(name) {
            return self.variable(name);
        }
        self.metric(&preset_column(name).or_else(|| Metric::parse(name).ok())?)
    }

    /// The unit of a variable and the model description that defines it.
    fn defined(&self, name: &str) -> Option<(String, &ModelDescription)> {
        let name = self.mapping.targets(name).next().unwrap_or(name);
        let (component, variable) = name.split_once('.')?;
        let unit_in = |md: &ModelDescription| md.variable(variable)?.unit.clone();
        if let Some(md) = self.components.get(component) {
            return unit_in(md).map(|u| (u, md));
        }
        let mut found = self
            .project
            .iter()
            .filter_map(|md| Some((unit_in(md)?, md)));
        let first = found.next()?;
        found.all(|(u, _)| u == first.0).then_some(first)
    }

    /// The unit of a metric: its signal's (seconds for a time) over its divisors'.
    pub fn metric(&self, metric: &Metric) -> Option<String> {
        let (signal, divisors) = metric.unit_terms();
        let (numerator, md) = match signal {
            Some(s) => self.defined(&s)?,
            None => (
                "s".to_owned(),
                self.descriptions()
                    .find(|md| md.base_units.contains_key("s"))?,
            ),
        };
        if divisors.is_empty() {
            return Some(numerator);
        }
        let mut exponents: BTreeMap<String, f64> = BTreeMap::new();
        let mut quotient = numerator.clone();
        for (unit, sign, md) in std::iter::once((numerator, 1.0, md)).chain(
            divisors
                .iter()
                .map(|d| self.defined(d).map(|(u, md)| (u, -1.0, md)))
                .collect::<Option<Vec<_>>>()?,
        ) {
            if sign < 0.0 && unit.contains(['/', '.']) {
                quotient = format!("{quotient}/({unit})");
            } else if sign < 0.0 {
                quotient = format!("{quotient}/{unit}");
            }
            for (base, e) in md.base_units.get(&unit)? {
                *exponents.entry(base.clone()).or_default() += sign * e;
            }
        }
        exponents.retain(|_, e| e.abs() > 1e-12);
        // a unit of the SI base units' own scale (not mm, not a percent)
        let named = self.descriptions().find_map(|md| {
            md.base_units.iter().find(|(name, b)| {
                let b: BTreeMap<String, f64> =
                    b.iter().filter(|(_, e)| *e != 0.0).cloned().collect();
                b == exponents && md.unit_scales.get(*name).is_none_or(|&s| s == (1.0, 0.0))
            })
        });
        Some(named.map_or(quotient, |(name, _)| name.clone()))
    }

    /// The components' model descriptions, then the project's units'.
    fn descriptions(&self) -> impl Iterator<Item = &ModelDescription> {
        self.components.values().chain(&self.project)
    }
}

/// A parameter is named `component.variable` (or a fact, `insect.mass`); a metric by its own
/// name or its text (`max:body.position.y`).
pub fn is_parameter(name: &str) -> bool {
    name.contains('.') && !name.contains([':', '<', '/', '='])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_metric_has_its_signal_s_unit_over_its_divisors() {
        let units = ColumnUnits::of_package(None).unwrap();
        // N / kg / (m/s2): a ratio
        assert_eq!(units.column("lift_weight").as_deref(), Some("1"));
        assert_eq!(units.column("power").as_deref(), Some("W"));
        assert_eq!(units.column("excursion").as_deref(), Some("m"));
        assert_eq!(units.column("recovery_time").as_deref(), Some("s"));
        // a time over a speed
        let per_gust = "recovery:body.position.y<0.001/wind.gust.peak";
        assert_eq!(units.column(per_gust).as_deref(), Some("s/(m/s)"));
        assert_eq!(units.column("max:body.velocity.x").as_deref(), Some("m/s"));
        // no unit has kg/m: the quotient as it is
        assert_eq!(
            units.column("max:body.mass/aero.wing.length").as_deref(),
            Some("kg/m")
        );
        // a name the table alone cannot explain
        assert_eq!(units.column("z"), None);
        assert_eq!(units.variable("wings.cmd.frequency").as_deref(), Some("Hz"));
    }
}
