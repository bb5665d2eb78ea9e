//! The physics built from a unit's parameter values, once: the Aerodynamics and BodyDynamics
//! units build their models from their variables, `vifs linearize` from a package's parameter
//! set, and both call these constructors, so they cannot build different insects from the same
//! numbers. The values are asked for by the names of the units' interfaces (`wing.length`,
//! `inertia.xy`); where they are kept (an FMU's variables, a package's files) is the caller's
//! [`Parameters`]. This crate knows nothing of FMI.

use nalgebra::{Matrix3, Vector3};

use crate::aero::{
    AddedMassModel, AeroOptions, BladeElementModel, CoefficientModel, Planform, RotationalModel,
    WingGeometry,
};
use crate::body::{BodyDamping, RigidBody};
use crate::thorax::Thorax;

/// Parameter values by the name of the variable that holds them, or why there is none.
pub trait Parameters {
    fn real(&self, name: &str) -> Result<f64, String>;
    fn integer(&self, name: &str) -> Result<i32, String>;
    fn boolean(&self, name: &str) -> Result<bool, String>;

    /// The vector of `prefix.x`, `prefix.y`, `prefix.z`.
    fn vector(&self, prefix: &str) -> Result<Vector3<f64>, String> {
        Ok(Vector3::new(
            self.real(&format!("{prefix}.x"))?,
            self.real(&format!("{prefix}.y"))?,
            self.real(&format!("{prefix}.z"))?,
        ))
    }

    /// An integer that selects a model, through `from_index`, or the message naming it.
    fn choice<T>(&self, name: &str, from_index: fn(i32) -> Option<T>) -> Result<T, String> {
        let index = self.integer(name)?;
        from_index(index).ok_or_else(|| format!("{name} {index} names no model"))
    }
}

/// The parameters of `.1` whose names begin with `.0`, by the rest of their names: a unit's
/// `model.thorax.resonance` read as the `thorax.resonance` of [`Thorax::from_parameters`].
pub struct Prefixed<'a, P>(pub &'a str, pub &'a P);

impl<P: Parameters> Parameters for Prefixed<'_, P> {
    fn real(&self, name: &str) -> Result<f64, String> {
        self.1.real(&format!("{}{name}", self.0))
    }
    fn integer(&self, name: &str) -> Result<i32, String> {
        self.1.integer(&format!("{}{name}", self.0))
    }
    fn boolean(&self, name: &str) -> Result<bool, String> {
        self.1.boolean(&format!("{}{name}", self.0))
    }
}

impl BladeElementModel {
    /// Both wings from the parameters of the Aerodynamics unit (`modeldescriptions/Aerodynamics.xml`).
    pub fn from_parameters(p: &impl Parameters) -> Result<BladeElementModel, String> {
        let planform = match p.integer("wing.planform")? {
            1 => Planform::Beta {
                r1: p.real("wing.r1")?,
                r2: p.real("wing.r2")?,
            },
            _ => Planform::Uniform,
        };
        let geometry = WingGeometry {
            length: p.real("wing.length")?,
            mean_chord: p.real("wing.mean_chord")?,
            planform,
            rotation_axis: p.real("wing.rotation_axis")?,
            hinge_left_body: p.vector("hinge")?,
            stroke_plane_angle: p.real("stroke_plane_angle")?,
        };
        let strips = p.integer("strips")?;
        let options = AeroOptions {
            coefficients: p.choice("coefficient_model", CoefficientModel::from_index)?,
            strips: usize::try_from(strips).map_err(|_| format!("strips is {strips}"))?,
            rotational_force: p.boolean("rotational_force")?,
            rotational_model: p.choice("rotational_model", RotationalModel::from_index)?,
            added_mass: p.boolean("added_mass")?,
            added_mass_model: p.choice("added_mass_model", AddedMassModel::from_index)?,
        };
        BladeElementModel::new(p.real("air_density")?, geometry, options)
    }
}

impl RigidBody {
    /// The body from the parameters of the BodyDynamics unit (`modeldescriptions/BodyDynamics.xml`).
    pub fn from_parameters(p: &impl Parameters) -> Result<RigidBody, String> {
        let r = |n: &str| p.real(n);
        let (xy, xz, yz) = (r("inertia.xy")?, r("inertia.xz")?, r("inertia.yz")?);
        #[rustfmt::skip]
        let inertia = Matrix3::new(
            r("inertia.xx")?, xy, xz,
            xy, r("inertia.yy")?, yz,
            xz, yz, r("inertia.zz")?,
        );
        let damping = BodyDamping {
            coefficient: r("damping.coefficient")?,
            air_density: r("air_density")?,
            length: r("shape.length")?,
            radius: r("shape.radius")?,
            l1: r("shape.l1")?,
        };
        RigidBody::new(r("mass")?, inertia, r("gravity")?, damping)
    }
}

impl Thorax {
    /// The electromechanical drive from the parameters of the WingActuator unit
    /// (`modeldescriptions/WingActuator.xml`), or why the insect has none: a parameter set that
    /// gives no sourced actuator and thorax marks `actuator.available` false.
    pub fn from_parameters(p: &impl Parameters) -> Result<Thorax, String> {
        if !p.boolean("actuator.available")? {
            return Err(
                "the electromechanical drive (model = 2) is not available for this \
                        insect: its parameters give no sourced actuator and thorax \
                        (actuator.available = false; an insect's wings are driven by its flight \
                        muscles through an elastic thorax, which this unit does not model); fly it \
                        with the kinematic wings, model = 1"
                    .into(),
            );
        }
        let r = |n: &str| p.real(n);
        let thorax = Thorax {
            resonance: r("thorax.resonance")?,
            quality_factor: r("thorax.quality_factor")?,
            blocking_force: r("actuator.blocking_force")?,
            actuator_stiffness: r("actuator.stiffness")?,
            max_voltage: r("actuator.max_voltage")?,
            bus_voltage: f64::INFINITY,
            transmission_ratio: r("transmission.ratio")?,
            aero_damping: r("thorax.aero_damping")?,
            capacitance: r("actuator.capacitance")?,
        };
        thorax.validate()?;
        Ok(thorax)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mfi;
    use std::collections::HashMap;

    /// The MFI's values of both units by name (`vifs_physics::mfi`).
    struct Mfi(HashMap<&'static str, f64>);

    impl Parameters for Mfi {
        fn real(&self, name: &str) -> Result<f64, String> {
            self.0.get(name).copied().ok_or(format!("no {name}"))
        }
        fn integer(&self, name: &str) -> Result<i32, String> {
            self.real(name).map(|x| x as i32)
        }
        fn boolean(&self, name: &str) -> Result<bool, String> {
            self.real(name).map(|x| x != 0.0)
        }
    }

    fn mfi() -> Mfi {
        let g = mfi::wing_geometry();
        let (r1, r2) = match g.planform {
            Planform::Beta { r1, r2 } => (r1, r2),
            Planform::Uniform => unreachable!("the MFI's wing is a beta planform"),
        };
        let i = mfi::inertia();
        let d = mfi::damping();
        Mfi(HashMap::from([
            ("air_density", mfi::AIR_DENSITY),
            ("wing.length", g.length),
            ("wing.mean_chord", g.mean_chord),
            ("wing.planform", 1.0),
            ("wing.r1", r1),
            ("wing.r2", r2),
            ("wing.rotation_axis", g.rotation_axis),
            ("hinge.x", g.hinge_left_body.x),
            ("hinge.y", g.hinge_left_body.y),
            ("hinge.z", g.hinge_left_body.z),
            ("stroke_plane_angle", g.stroke_plane_angle),
            ("coefficient_model", 1.0),
            ("strips", mfi::STRIPS as f64),
            ("rotational_force", 1.0),
            ("rotational_model", 3.0),
            ("added_mass", 1.0),
            ("added_mass_model", 1.0),
            ("mass", mfi::MASS),
            ("inertia.xx", i.x),
            ("inertia.yy", i.y),
            ("inertia.zz", i.z),
            ("inertia.xy", 0.0),
            ("inertia.xz", 0.0),
            ("inertia.yz", 0.0),
            ("gravity", 9.81),
            ("damping.coefficient", d.coefficient),
            ("shape.length", d.length),
            ("shape.radius", d.radius),
            ("shape.l1", d.l1),
        ]))
    }

    #[test]
    fn the_mfi_from_its_parameters_is_the_mfi() {
        let p = mfi();
        let wings = BladeElementModel::from_parameters(&p).unwrap();
        assert_eq!(*wings.geometry(), mfi::wing_geometry());
        assert_eq!(
            *wings.options(),
            AeroOptions::new(CoefficientModel::Dickinson1999, mfi::STRIPS)
        );
        assert_eq!(RigidBody::from_parameters(&p).unwrap(), mfi::body());
    }

    #[test]
    fn a_bad_value_is_refused_by_name() {
        for (name, value, needle) in [
            (
                "coefficient_model",
                9.0,
                "coefficient_model 9 names no model",
            ),
            ("strips", -1.0, "strips is -1"),
            ("rotational_model", 0.0, "rotational_model 0 names no model"),
        ] {
            let mut p = mfi();
            p.0.insert(name, value);
            let error = BladeElementModel::from_parameters(&p).unwrap_err();
            assert!(error.contains(needle), "{error}");
        }
        let mut p = mfi();
        p.0.remove("shape.l1");
        assert_eq!(RigidBody::from_parameters(&p).unwrap_err(), "no shape.l1");
    }
}
