//! A unit's values by variable name, for the physics' constructors from parameters
//! (`vifs_physics::parameters`), which know the names of an interface, not its slots.

use vifs_physics::parameters::Parameters;

use super::interface::{Interface, Values, VarType, Variable};

/// `values` of the unit `interface` describes, read by name.
pub struct Named<'a> {
    pub interface: &'static Interface,
    pub values: &'a Values,
}

impl Interface {
    /// `values` of this unit, read by name.
    pub fn named<'a>(&'static self, values: &'a Values) -> Named<'a> {
        Named {
            interface: self,
            values,
        }
    }
}

impl Named<'_> {
    fn variable(&self, name: &str, ty: VarType) -> Result<&'static Variable, String> {
        let unit = self.interface.model_identifier;
        self.interface
            .variables
            .iter()
            .find(|v| v.name == name && v.ty == ty)
            .ok_or_else(|| format!("{unit} has no {ty:?} variable {name}"))
    }
}

impl Parameters for Named<'_> {
    fn real(&self, name: &str) -> Result<f64, String> {
        Ok(self.values.real[self.variable(name, VarType::Real)?.slot])
    }
    fn integer(&self, name: &str) -> Result<i32, String> {
        Ok(self.values.integer[self.variable(name, VarType::Integer)?.slot])
    }
    fn boolean(&self, name: &str) -> Result<bool, String> {
        Ok(self.values.boolean[self.variable(name, VarType::Boolean)?.slot])
    }
}
