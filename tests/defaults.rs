//! The MFI's values are written once as the units' start values (modeldescriptions/*.xml, read
//! here through the tables build.rs generates from them). ssp/MFI.ssv restates them, the MFI's
//! parameter set beside Drosophila's and RoboBee's with the source of every value; these tests
//! fail when it parts from the XML. `vifs_physics::mfi`, the preset of the tests and benchmarks
//! that use no FMI, is built from the physics crate's constants generated from the same XML
//! (`vifs_physics::defaults`): the tests check that each value lands in its place (a mass not
//! taken for the model's, the left wing's command not the right's). (`vifs animate` without a
//! package reads the XML itself.)

use vifs_master::ssp::{FACTS, SYSTEMS, Value, parse_ssv};
use vifs_physics::aero::{AddedMassModel, CoefficientModel, Planform, RotationalModel};
use vifs_physics::mfi;
use vifs_units::fmi2::interface::{Interface, Start};
use vifs_units::interfaces as units;

fn interface(unit: &str) -> &'static Interface {
    match unit {
        "Aerodynamics" => &units::aerodynamics::INTERFACE,
        "BodyDynamics" => &units::body_dynamics::INTERFACE,
        "FlightController" => &units::flight_controller::INTERFACE,
        "InertialSensors" => &units::inertial_sensors::INTERFACE,
        "OpticFlow" => &units::optic_flow::INTERFACE,
        "PowerSupply" => &units::power_supply::INTERFACE,
        "Wind" => &units::wind::INTERFACE,
        "WingActuator" => &units::wing_actuator::INTERFACE,
        _ => panic!("no unit {unit}"),
    }
}

/// The XML start value of `unit`'s variable `name`, as a number (a Boolean as 0 or 1).
fn start(unit: &str, name: &str) -> f64 {
    let variable = interface(unit)
        .variables
        .iter()
        .find(|v| v.name == name)
        .unwrap_or_else(|| panic!("{unit} has no variable {name}"));
    match variable.start {
        Start::Real(x) => x,
        Start::Integer(k) => k as f64,
        Start::Boolean(b) => b as i32 as f64,
        _ => panic!("{unit}.{name} has no numeric start value"),
    }
}

/// The pairs that differ, one line each, so a failure names every value that parted.
fn differences(pairs: &[(&str, String, f64)]) -> Vec<String> {
    pairs
        .iter()
        .filter(|(unit, name, value)| start(unit, name) != *value)
        .map(|(unit, name, value)| {
            format!(
                "{unit}.{name}: the XML starts at {}, the restatement says {value}",
                start(unit, name)
            )
        })
        .collect()
}

/// (unit, variable, value) of each of `targets` (`component.variable` names of the systems).
fn at(targets: &[&str], value: f64) -> Vec<(&'static str, String, f64)> {
    targets
        .iter()
        .map(|target| {
            let (component, variable) = target.split_once('.').unwrap();
            let unit = SYSTEMS
                .iter()
                .flat_map(|s| s.components.iter())
                .find(|(i, _)| *i == component)
                .unwrap()
                .1;
            (unit, variable.to_owned(), value)
        })
        .collect()
}

#[test]
fn the_mfi_parameter_set_is_the_units_start_values() {
    let text = std::fs::read_to_string(
        vifs_cli::package::workspace_root()
            .unwrap()
            .join("ssp/MFI.ssv"),
    )
    .unwrap();
    let parameters = parse_ssv(&text).unwrap();
    // a fact is each of its targets; a scenario's facts (the tunnel flight's) are no defaults
    let named: Vec<(&str, String, f64)> = parameters
        .iter()
        .filter(|(name, _)| {
            !FACTS
                .iter()
                .any(|f| f.name == name && !f.systems.is_empty())
        })
        .flat_map(|(name, value)| {
            let targets = FACTS
                .iter()
                .find(|f| f.name == name)
                .map_or(vec![name.as_str()], |f| f.targets.to_vec());
            let value = match value {
                Value::Real(x) => *x,
                Value::Integer(k) => *k as f64,
                Value::Boolean(b) => *b as i32 as f64,
                Value::String(s) => panic!("{name} = {s}: the MFI set has no strings"),
            };
            at(&targets, value)
        })
        .collect();
    assert!(named.len() >= 27, "the whole set is read: {}", named.len());
    let parted = differences(&named);
    assert!(parted.is_empty(), "ssp/MFI.ssv: {parted:#?}");
}

#[test]
fn a_facts_default_is_its_targets_start_value() {
    let named: Vec<(&str, String, f64)> = FACTS
        .iter()
        .filter_map(|f| {
            // a Boolean as the MFI set's are compared: 1 or 0
            let value = match f.default? {
                "true" => 1.0,
                "false" => 0.0,
                number => number.parse().unwrap(),
            };
            Some(at(f.targets, value))
        })
        .flatten()
        .collect();
    assert!(named.len() >= 10, "{}", named.len());
    let parted = differences(&named);
    assert!(parted.is_empty(), "ssp::FACTS: {parted:#?}");
}

#[test]
fn the_physics_preset_is_the_units_start_values() {
    let body = mfi::body();
    let state = mfi::at_rest();
    let aero = mfi::wings(mfi::STRIPS);
    let (wings, options) = (aero.geometry(), aero.options());
    let flight = mfi::free_flight();
    let model = mfi::insect_model();
    let (roll, pitch, yaw) = state.attitude.euler_angles();
    let Planform::Beta { r1, r2 } = wings.planform else {
        panic!("the MFI's wing is a beta planform")
    };
    let b = "BodyDynamics";
    let a = "Aerodynamics";
    let w = "WingActuator";
    let c = "FlightController";
    let mut pairs: Vec<(&str, String, f64)> = vec![
        (b, "mass".into(), body.mass()),
        (b, "inertia.xx".into(), body.inertia()[(0, 0)]),
        (b, "inertia.yy".into(), body.inertia()[(1, 1)]),
        (b, "inertia.zz".into(), body.inertia()[(2, 2)]),
        (b, "inertia.xy".into(), body.inertia()[(0, 1)]),
        (b, "inertia.xz".into(), body.inertia()[(0, 2)]),
        (b, "inertia.yz".into(), body.inertia()[(1, 2)]),
        (b, "gravity".into(), body.gravity()),
        (b, "air_density".into(), body.damping().air_density),
        (b, "damping.coefficient".into(), body.damping().coefficient),
        (b, "shape.length".into(), body.damping().length),
        (b, "shape.radius".into(), body.damping().radius),
        (b, "shape.l1".into(), body.damping().l1),
        (b, "initial.roll".into(), roll),
        (b, "initial.pitch".into(), pitch),
        (b, "initial.yaw".into(), yaw),
        (a, "air_density".into(), aero.air_density()),
        (a, "wing.length".into(), wings.length),
        (a, "wing.mean_chord".into(), mfi::MEAN_CHORD),
        (a, "wing.r1".into(), r1),
        (a, "wing.r2".into(), r2),
        (a, "wing.rotation_axis".into(), wings.rotation_axis),
        (a, "stroke_plane_angle".into(), wings.stroke_plane_angle),
        (a, "strips".into(), mfi::STRIPS as f64),
        // the controller's own model of the wings has the Aerodynamics unit's default strips
        (
            a,
            "strips".into(),
            vifs_physics::control::MODEL_STRIPS as f64,
        ),
        (
            a,
            "rotational_force".into(),
            options.rotational_force as i32 as f64,
        ),
        (a, "added_mass".into(), options.added_mass as i32 as f64),
        (w, "rotation_duration".into(), flight.rotation_duration),
        (w, "cmd.frequency".into(), flight.command.frequency),
        (c, "model.mass".into(), model.mass),
        (c, "model.inertia.xx".into(), model.inertia.x),
        (c, "model.inertia.yy".into(), model.inertia.y),
        (c, "model.inertia.zz".into(), model.inertia.z),
        (c, "model.gravity".into(), model.gravity),
        (c, "model.air_density".into(), model.air_density),
        (c, "model.wing.length".into(), model.wing_length),
        (c, "model.wing.mean_chord".into(), model.mean_chord),
        (c, "model.wing.r2".into(), model.r2),
        (c, "model.hinge.y".into(), model.hinge_y),
        (
            c,
            "model.stroke_plane_angle".into(),
            model.stroke_plane_angle,
        ),
        (c, "wingbeat.frequency".into(), model.frequency),
        (c, "wingbeat.angle_of_attack".into(), model.angle_of_attack),
    ];
    for (axis, k) in [("x", 0), ("y", 1), ("z", 2)] {
        let initial = [
            ("position", state.position_world[k]),
            ("velocity", state.velocity_body[k]),
            ("angular_velocity", state.angular_velocity_body[k]),
        ];
        for (quantity, value) in initial {
            pairs.push((b, format!("initial.{quantity}.{axis}"), value));
        }
        pairs.push((a, format!("hinge.{axis}"), wings.hinge_left_body[k]));
        pairs.push(("Wind", format!("steady.{axis}"), flight.wind_world[k]));
    }
    for (side, wing) in ["left", "right"].iter().zip(flight.command.wings) {
        let command = [
            ("stroke_amplitude", wing.stroke_amplitude),
            ("stroke_offset", wing.stroke_offset),
            ("split_cycle", wing.split_cycle),
            ("angle_of_attack", wing.angle_of_attack),
            ("rotation_timing", wing.rotation_timing),
        ];
        for (name, value) in command {
            pairs.push((w, format!("cmd.{side}.{name}"), value));
        }
    }
    let mut parted = differences(&pairs);
    // the models the XML selects by index (the adapters' mapping)
    let index = |unit: &str, name: &str| start(unit, name) as i32;
    let selected = [
        (
            "Aerodynamics.wing.planform",
            index(a, "wing.planform") == 1, // 1 is the beta planform
        ),
        (
            "Aerodynamics.coefficient_model",
            CoefficientModel::from_index(index(a, "coefficient_model"))
                == Some(options.coefficients),
        ),
        (
            "Aerodynamics.rotational_model",
            RotationalModel::from_index(index(a, "rotational_model"))
                == Some(options.rotational_model),
        ),
        (
            "Aerodynamics.added_mass_model",
            AddedMassModel::from_index(index(a, "added_mass_model"))
                == Some(options.added_mass_model),
        ),
        (
            "FlightController.model.coefficient_model",
            CoefficientModel::from_index(index(c, "model.coefficient_model"))
                == Some(model.coefficients),
        ),
    ];
    parted.extend(
        selected
            .iter()
            .filter(|(_, same)| !same)
            .map(|(name, _)| format!("{name}: the preset selects another model")),
    );
    // the controller's centre of pressure is the planform's, from its r1 and r2
    let planform = Planform::Beta {
        r1: start(c, "model.wing.r1"),
        r2: start(c, "model.wing.r2"),
    };
    if planform.moment(3) / planform.moment(2) != model.center_of_pressure {
        parted.push(format!(
            "{c}: the centre of pressure is not that of r1 and r2"
        ));
    }
    // the preset's wind is steady; the unit's default gust (its own first run shows one) is in
    // no system: each that carries the unit fixes its own
    for system in SYSTEMS
        .iter()
        .filter(|s| s.components.iter().any(|(_, unit)| *unit == "Wind"))
    {
        let (component, _) = system.components.iter().find(|c| c.1 == "Wind").unwrap();
        let shape = format!("{component}.gust.shape");
        if !system.fixed.iter().any(|(name, _)| *name == shape) {
            parted.push(format!("{}: the gust is the unit's default", system.name));
        }
    }
    assert!(parted.is_empty(), "vifs_physics::mfi: {parted:#?}");
}
