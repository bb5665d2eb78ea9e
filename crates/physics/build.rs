//! Generates `$OUT_DIR/defaults.rs`, the module [`defaults`](src/defaults.rs): per unit, the
//! start value of every variable of its `modeldescriptions/<Unit>.xml` as a plain constant, so
//! the physics' presets (`mfi`, the controller's model) read the units' defaults from the one
//! place they are written. Only numbers and texts come through: this crate stays free of FMI.
//! The root package's build.rs checks the XML; this one reads its start values.

use std::fmt::Write;
use std::path::Path;

use vifs_modeldescription::{ScalarVariable, VarType, constant_name, module_name};

/// `pub const NAME: type = value;` for `v`'s start value, with its description and unit.
fn constant(v: &ScalarVariable, start: &str) -> Result<String, String> {
    let bad = || format!("variable {}: start {start:?} is not a {}", v.name, v.ty);
    let (ty, value) = match v.ty {
        VarType::Real => {
            let x: f64 = start.parse().map_err(|_| bad())?;
            ("f64", format!("{x:?}"))
        }
        VarType::Integer => ("i32", start.parse::<i32>().map_err(|_| bad())?.to_string()),
        VarType::Boolean => match start {
            "true" | "1" => ("bool", "true".to_owned()),
            "false" | "0" => ("bool", "false".to_owned()),
            _ => return Err(bad()),
        },
        VarType::String => ("&str", format!("{start:?}")),
    };
    let unit = v
        .unit
        .as_deref()
        .map_or(String::new(), |u| format!(" [{u}]"));
    Ok(format!(
        "    /// `{}`: {}{unit}\n    pub const {}: {ty} = {value};\n",
        v.name,
        v.description,
        constant_name(&v.name)
    ))
}

fn main() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../modeldescriptions");
    println!("cargo:rerun-if-changed={}", dir.display());
    let files = vifs_modeldescription::xml_files(&dir).expect("modeldescriptions/ is readable");
    let mut code = String::new();
    for path in files {
        println!("cargo:rerun-if-changed={}", path.display());
        let unit = path.file_stem().unwrap().to_string_lossy().into_owned();
        let xml = std::fs::read_to_string(&path).expect("readable XML");
        let md = vifs_modeldescription::parse(&xml)
            .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        writeln!(
            code,
            "/// The start values of `modeldescriptions/{unit}.xml`.\npub mod {} {{",
            module_name(&unit)
        )
        .unwrap();
        for v in &md.variables {
            if let Some(start) = &v.start {
                let line = constant(v, start).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
                code.push_str(&line);
            }
        }
        code.push_str("}\n");
    }
    let out = Path::new(&std::env::var("OUT_DIR").unwrap()).join("defaults.rs");
    std::fs::write(out, code).expect("writable OUT_DIR");
}
