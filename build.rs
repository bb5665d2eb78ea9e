//! Keeps each unit's Rust interface in step with its modelDescription: reads every
//! `modeldescriptions/<Unit>.xml`, refuses one that breaks the rules of
//! `vifs_modeldescription::ModelDescription::problems`, and generates
//! `$OUT_DIR/interfaces.rs` with, per unit, the variable table and the slot constants the
//! physics adapter uses, singly and in groups (vectors, quaternions, left-right pairs). The XML is the one source of truth; nothing here is written by hand.
//! Each XML's guid must be the fingerprint of its content (`vifs_modeldescription::derived_guid`):
//! an XML edited without its guid is refused with the value to write, so a changed interface
//! never ships under the GUID of the old one.

use std::collections::{BTreeMap, BTreeSet};
use std::fmt::Write;
use std::path::Path;

use vifs_modeldescription::{
    ModelDescription, ScalarVariable, VarType, constant_name, module_name,
};

fn float(x: f64) -> String {
    if x == f64::INFINITY {
        "f64::INFINITY".into()
    } else if x == f64::NEG_INFINITY {
        "f64::NEG_INFINITY".into()
    } else {
        format!("{x:?}")
    }
}

/// The wing ports of docs/conventions.md, in their order there (and
/// `WingKinematics::from_array`'s).
const WING_KINEMATICS: [&str; 6] = [
    "stroke",
    "stroke_rate",
    "stroke_acceleration",
    "rotation",
    "rotation_rate",
    "rotation_acceleration",
];

/// The vector `name` is a component of, and its axis: `velocity.x` is axis `x` of `velocity`,
/// `der(position.x)` axis `x` of `der(position)`.
fn vector_axis(name: &str) -> Option<(String, &str)> {
    let derivative = name.strip_prefix("der(").and_then(|n| n.strip_suffix(')'));
    let (prefix, axis) = derivative.unwrap_or(name).rsplit_once('.')?;
    let prefix = match derivative {
        Some(_) => format!("der({prefix})"),
        None => prefix.to_owned(),
    };
    ["w", "x", "y", "z"]
        .contains(&axis)
        .then_some((prefix, axis))
}

/// The vectors among a unit's Real names: every structured name (or derivative of one) with x,
/// y, z (and w) children, by name, with the names of its components in order.
fn vectors<'a>(names: &BTreeSet<&'a str>) -> BTreeMap<String, Vec<&'a str>> {
    let mut axes: BTreeMap<String, Vec<(&str, &str)>> = BTreeMap::new();
    for name in names {
        if let Some((prefix, axis)) = vector_axis(name) {
            axes.entry(prefix).or_default().push((axis, name));
        }
    }
    axes.into_iter()
        .filter_map(|(prefix, components)| {
            let (axes, names): (Vec<&str>, Vec<&str>) = components.into_iter().unzip();
            matches!(axes.as_slice(), ["x", "y", "z"] | ["w", "x", "y", "z"])
                .then_some((prefix, names))
        })
        .collect()
}

/// The right twin of a name with a `left` part, and the name without it.
fn twin(name: &str) -> Option<(String, String)> {
    let parts: Vec<&str> = name.split('.').collect();
    let at = parts.iter().position(|p| *p == "left")?;
    let mut right = parts.clone();
    right[at] = "right";
    let mut shared = parts;
    shared.remove(at);
    Some((right.join("."), shared.join(".")))
}

/// The module `real::sides`: a pair `[LEFT_.., RIGHT_..]` for every Real name or vector with a
/// `left` part whose `right` twin exists, and `KINEMATICS` where both wings' kinematics are
/// ports. Empty if there is no pair.
fn sides(names: &BTreeSet<&str>, vectors: &BTreeMap<String, Vec<&str>>) -> String {
    let mut sides = String::new();
    let scalars = names.iter().map(|n| (*n, "RealSlot".to_owned()));
    let vector_types = vectors
        .iter()
        .map(|(p, a)| (p.as_str(), format!("[RealSlot; {}]", a.len())));
    for (name, ty) in scalars.chain(vector_types) {
        if let Some((right, shared)) = twin(name)
            && (names.contains(right.as_str()) || vectors.contains_key(&right))
        {
            writeln!(
                sides,
                "            pub const {}: [{ty}; 2] = [super::{}, super::{}];",
                constant_name(&shared),
                constant_name(name),
                constant_name(&right)
            )
            .unwrap();
        }
    }
    let kinematics = WING_KINEMATICS.map(|n| format!("left.{n}"));
    if kinematics
        .iter()
        .all(|n| twin(n).is_some_and(|(r, _)| names.contains(r.as_str())))
    {
        writeln!(
            sides,
            "            /// Each wing's kinematics, in the order of `WingKinematics::from_array`.\n            \
             pub const KINEMATICS: [[RealSlot; 2]; 6] = [{}];",
            WING_KINEMATICS.map(constant_name).join(", ")
        )
        .unwrap();
    }
    if sides.is_empty() {
        return sides;
    }
    format!(
        "        /// Pairs of slots, `[left, right]`.\n        pub mod sides {{\n            \
         use crate::fmi2::interface::RealSlot;\n{sides}        }}\n"
    )
}

/// The groups of a unit's Real names, as Rust constants in its `real` module: a vector
/// `[X, Y, Z]` (`[W, X, Y, Z]` for a quaternion) for every structured name with x, y, z (and w)
/// children, `der(..)` ones included (`DER_POSITION`), and the pairs of [`sides`], so no adapter
/// lists slots by hand.
fn groups(reals: &[&str]) -> String {
    let names: BTreeSet<&str> = reals.iter().copied().collect();
    let vectors = vectors(&names);
    let mut code = String::new();
    for (prefix, components) in &vectors {
        let slots: Vec<String> = components.iter().map(|n| constant_name(n)).collect();
        writeln!(
            code,
            "        pub const {}: [RealSlot; {}] = [{}];",
            constant_name(prefix),
            slots.len(),
            slots.join(", ")
        )
        .unwrap();
    }
    code + &sides(&names, &vectors)
}

/// The Rust type of a slot of `ty`, and the module of its constants.
fn slot_type(ty: VarType) -> (&'static str, &'static str) {
    match ty {
        VarType::Real => ("RealSlot", "real"),
        VarType::Integer => ("IntegerSlot", "integer"),
        VarType::Boolean => ("BooleanSlot", "boolean"),
        VarType::String => ("StringSlot", "string"),
    }
}

const TYPES: [VarType; 4] = [
    VarType::Real,
    VarType::Integer,
    VarType::Boolean,
    VarType::String,
];

/// The start value of `v` as a `Start`, refused where it is not a value of its type.
fn start(v: &ScalarVariable) -> Result<String, String> {
    let Some(s) = &v.start else {
        return Ok("Start::None".to_owned());
    };
    let bad = || format!("variable {}: start {s:?} is not a {}", v.name, v.ty);
    Ok(match v.ty {
        VarType::Real => format!("Start::Real({})", float(s.parse().map_err(|_| bad())?)),
        VarType::Integer => format!("Start::Integer({})", s.parse::<i32>().map_err(|_| bad())?),
        VarType::Boolean => match s.as_str() {
            "true" | "1" => "Start::Boolean(true)".to_owned(),
            "false" | "0" => "Start::Boolean(false)".to_owned(),
            _ => return Err(bad()),
        },
        VarType::String => format!("Start::String({s:?})"),
    })
}

/// The row of `v`, whose slot is `slot`, in the table of variables.
fn variable_row(v: &ScalarVariable, slot: usize) -> Result<String, String> {
    // the enums' Debug is their variants' names
    Ok(format!(
        "        Variable {{ name: {:?}, value_reference: {}, ty: VarType::{:?}, slot: {slot}, causality: Causality::{:?}, \
         variability: Variability::{:?}, has_start_initial: {}, start: {}, min: {}, max: {}, unit: {:?}, description: {:?} }},\n",
        v.name,
        v.value_reference,
        v.ty,
        v.causality,
        v.variability,
        v.has_start(),
        start(v)?,
        float(v.min.unwrap_or(f64::NEG_INFINITY)),
        float(v.max.unwrap_or(f64::INFINITY)),
        v.unit.as_deref().unwrap_or(""),
        v.description
    ))
}

/// The slot of each variable, in the vector of its type.
fn slots(md: &ModelDescription) -> Vec<usize> {
    let mut counts = [0; 4];
    md.variables
        .iter()
        .map(|v| {
            let count = &mut counts[v.ty as usize];
            *count += 1;
            *count - 1
        })
        .collect()
}

/// The modules `real`, `integer`, `boolean` and `string` of slot constants (and the groups).
fn slot_modules(md: &ModelDescription, slots: &[usize]) -> String {
    let mut code = String::new();
    for ty in TYPES {
        let (slot_type, module) = slot_type(ty);
        writeln!(
            code,
            "    /// Slots of the {module} variables in `Values::{module}`.\n    pub mod {module} {{\n        \
             #[allow(unused_imports)]\n        use crate::fmi2::interface::{slot_type};"
        )
        .unwrap();
        for (v, slot) in md.variables.iter().zip(slots).filter(|(v, _)| v.ty == ty) {
            let name = constant_name(&v.name);
            writeln!(
                code,
                "        pub const {name}: {slot_type} = {slot_type}({slot});"
            )
            .unwrap();
        }
        if ty == VarType::Real {
            let reals: Vec<&str> = md
                .variables
                .iter()
                .filter(|v| v.ty == VarType::Real)
                .map(|v| v.name.as_str())
                .collect();
            code.push_str(&groups(&reals));
        }
        writeln!(code, "    }}").unwrap();
    }
    code
}

/// The unit's `INTERFACE`, with the table of its variables.
fn interface(md: &ModelDescription, slots: &[usize]) -> Result<String, String> {
    let table = md
        .variables
        .iter()
        .zip(slots)
        .map(|(v, &slot)| variable_row(v, slot))
        .collect::<Result<String, String>>()?;
    let categories: Vec<String> = md
        .log_categories
        .iter()
        .map(|(c, _)| format!("{c:?}"))
        .collect();
    let states: Vec<String> = md
        .continuous_states()
        .iter()
        .map(|&(state, derivative)| {
            format!(
                "ContinuousState {{ state: {}, derivative: {}, nominal: {} }}",
                slots[state - 1],
                slots[derivative - 1],
                float(md.variables[state - 1].nominal.unwrap_or(1.0))
            )
        })
        .collect();
    let counts = TYPES.map(|ty| md.variables.iter().filter(|v| v.ty == ty).count());
    Ok(format!(
        "    pub static INTERFACE: Interface = Interface {{
        model_identifier: MODEL_IDENTIFIER,
        guid: GUID,
        log_categories: &[{}],
        can_interpolate_inputs: {},
        model_exchange: {},
        provides_directional_derivative: {},
        continuous_states: &[{}],
        counts: {counts:?},
        variables: &[\n{table}        ],\n    }};\n",
        categories.join(", "),
        md.can_interpolate_inputs(),
        md.model_exchange.is_some(),
        md.provides_directional_derivative(),
        states.join(", "),
    ))
}

/// The module of `unit`: its identifier, GUID, slot constants and `INTERFACE`.
fn generate(unit: &str, md: &ModelDescription) -> Result<String, String> {
    let slots = slots(md);
    Ok(format!(
        "/// The {unit} unit, generated from `modeldescriptions/{unit}.xml`.
pub mod {} {{
    #[allow(unused_imports)]
    use crate::fmi2::interface::*;
    pub const MODEL_IDENTIFIER: &str = {:?};
    pub const GUID: &str = {:?};
    /// The number of Real slots: the Reals as an array of it (`Values::reals_mut`) need no
    /// bounds check per value.
    pub const REALS: usize = {};
{}{}}}\n",
        module_name(unit),
        md.model_identifier,
        md.guid,
        md.variables
            .iter()
            .filter(|v| v.ty == VarType::Real)
            .count(),
        slot_modules(md, &slots),
        interface(md, &slots)?
    ))
}

fn main() {
    let dir = Path::new("modeldescriptions");
    println!("cargo:rerun-if-changed={}", dir.display());
    let files = vifs_modeldescription::xml_files(dir).expect("modeldescriptions/ is readable");
    let mut code = String::new();
    let mut failures = Vec::new();
    for path in files {
        println!("cargo:rerun-if-changed={}", path.display());
        let unit = path.file_stem().unwrap().to_string_lossy().into_owned();
        let xml = std::fs::read_to_string(&path).expect("readable XML");
        let md = match vifs_modeldescription::parse(&xml) {
            Ok(md) => md,
            Err(e) => {
                failures.push(format!("{}: {e}", path.display()));
                continue;
            }
        };
        let mut problems = md.problems();
        match vifs_modeldescription::derived_guid(&xml) {
            Ok(guid) if guid == md.guid => {}
            Ok(guid) => problems.push(format!(
                "guid {} is not the fingerprint of this XML's content, which changed: write guid=\"{guid}\"",
                md.guid
            )),
            Err(e) => problems.push(e),
        }
        if md.model_identifier != unit {
            problems.push(format!(
                "modelIdentifier {} differs from the file name",
                md.model_identifier
            ));
        }
        if problems.is_empty() {
            match generate(&unit, &md) {
                Ok(module) => code.push_str(&module),
                Err(e) => problems.push(e),
            }
        }
        failures.extend(
            problems
                .into_iter()
                .map(|p| format!("{}: {p}", path.display())),
        );
    }
    if !failures.is_empty() {
        panic!("modelDescription problems:\n  {}", failures.join("\n  "));
    }
    let out = Path::new(&std::env::var("OUT_DIR").unwrap()).join("interfaces.rs");
    std::fs::write(out, code).expect("writable OUT_DIR");
}
