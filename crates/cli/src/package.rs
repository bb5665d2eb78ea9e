//! Packaging: builds every unit's library and writes `target/fmu/<Unit>.fmu` with the zip crate.
//! The archive is reproducible: fixed entry order, timestamps (1980-01-01) and permissions, so the
//! same library and XML give the same FMU bytes.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;

use vifs_modeldescription::ModelDescription;
use zip::write::SimpleFileOptions;

/// The workspace this command was built in.
pub fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .canonicalize()
        .expect("workspace root exists")
}

/// A unit: `fmus/<name>/` with its crate and documentation, `modeldescriptions/<name>.xml`.
#[derive(Clone, Debug)]
pub struct Unit {
    pub name: String,
    pub package: String,
    pub dir: PathBuf,
    pub model_description: PathBuf,
}

pub fn units(root: &Path) -> Result<Vec<Unit>, String> {
    let fmus = root.join("fmus");
    let mut units = Vec::new();
    for entry in std::fs::read_dir(&fmus).map_err(|e| format!("{}: {e}", fmus.display()))? {
        let dir = entry.map_err(|e| e.to_string())?.path();
        let manifest = dir.join("Cargo.toml");
        let Ok(text) = std::fs::read_to_string(&manifest) else {
            continue;
        };
        let package = text
            .lines()
            .find_map(|l| {
                l.trim()
                    .strip_prefix("name = ")
                    .map(|n| n.trim_matches('"').to_owned())
            })
            .ok_or_else(|| format!("{}: no package name", manifest.display()))?;
        let name = dir.file_name().unwrap().to_string_lossy().into_owned();
        let model_description = root.join("modeldescriptions").join(format!("{name}.xml"));
        units.push(Unit {
            name,
            package,
            dir,
            model_description,
        });
    }
    units.sort_by(|a, b| a.name.cmp(&b.name));
    Ok(units)
}

/// Builds the units' libraries in release mode with the cargo that built this command.
pub fn build_libraries(root: &Path, units: &[Unit]) -> Result<PathBuf, String> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let mut command = Command::new(cargo);
    command
        .current_dir(root)
        .args(["build", "--release", "--quiet"]);
    for unit in units {
        command.args(["-p", &unit.package]);
    }
    let status = command
        .status()
        .map_err(|e| format!("cannot run cargo: {e}"))?;
    if !status.success() {
        return Err(format!("cargo build of the units failed ({status})"));
    }
    let target = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| root.join("target"));
    Ok(target.join("release"))
}

/// Writes `<out>/<Unit>.fmu` from the unit's XML, its built library and its documentation.
pub fn write_fmu(unit: &Unit, library_dir: &Path, out: &Path) -> Result<PathBuf, String> {
    let xml = std::fs::read_to_string(&unit.model_description)
        .map_err(|e| format!("{}: {e}", unit.model_description.display()))?;
    let md = vifs_modeldescription::parse(&xml)?;
    let library_path = library_dir.join(format!("lib{}.so", md.model_identifier));
    let library =
        std::fs::read(&library_path).map_err(|e| format!("{}: {e}", library_path.display()))?;
    let fragment_path = unit.dir.join("documentation.html");
    let fragment = std::fs::read_to_string(&fragment_path)
        .map_err(|e| format!("{}: {e}", fragment_path.display()))?;

    std::fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
    let path = out.join(format!("{}.fmu", unit.name));
    let file = std::fs::File::create(&path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut zip = zip::ZipWriter::new(file);
    let options = SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .last_modified_time(zip::DateTime::default());
    let entries: [(String, Vec<u8>, u32); 3] = [
        ("modelDescription.xml".into(), xml.into_bytes(), 0o644),
        (
            format!("binaries/linux64/{}.so", md.model_identifier),
            library,
            0o755,
        ),
        (
            "documentation/index.html".into(),
            documentation(&md, &fragment).into_bytes(),
            0o644,
        ),
    ];
    for (name, data, mode) in entries {
        zip.start_file(name.as_str(), options.unix_permissions(mode))
            .map_err(|e| e.to_string())?;
        zip.write_all(&data).map_err(|e| e.to_string())?;
    }
    zip.finish().map_err(|e| e.to_string())?;
    Ok(path)
}

fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// `documentation/index.html`: the unit's own page (equations and sources) followed by the
/// conventions shared by all units and a table of its variables generated from the XML.
pub fn documentation(md: &ModelDescription, fragment: &str) -> String {
    let mut rows = String::new();
    for v in &md.variables {
        let range = match (v.min, v.max) {
            (None, None) => String::new(),
            (min, max) => format!(
                "[{}, {}]",
                min.map_or("-inf".into(), |x| x.to_string()),
                max.map_or("inf".into(), |x| x.to_string())
            ),
        };
        rows.push_str(&format!(
            "<tr><td><code>{}</code></td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
            escape(&v.name),
            v.causality,
            v.type_name,
            escape(v.unit.as_deref().unwrap_or("")),
            escape(v.start.as_deref().unwrap_or("")),
            range,
            escape(&v.description)
        ));
    }
    format!(
        r#"<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>{name}: VIFS unit</title>
<style>body{{font-family:sans-serif;max-width:60em;margin:2em auto;line-height:1.4}}table{{border-collapse:collapse}}td,th{{border:1px solid #ccc;padding:2px 6px;font-size:90%}}code{{white-space:nowrap}}</style>
</head><body>
<h1>{name}</h1>
<p>{description}. Version {version}, GUID <code>{guid}</code>. An FMI 2.0 co-simulation unit of
VIFS, the Virtual Insect Flight Simulator.</p>
{fragment}
<h2>Conventions (all units)</h2>
<ul>
<li>SI units, angles in radians. World frame: z up, gravity (0, 0, -g). Body frame: origin at the
centre of mass, x toward the head, y toward the left wing, z dorsal.</li>
<li>Attitude: unit quaternion (w, x, y, z) from body to world; Euler angles ZYX,
R = Rz(yaw) Ry(pitch) Rx(roll). With y to the left and z up, <b>positive pitch is nose down and
positive roll is right wing down</b> (the opposite of the aerospace convention).</li>
<li>Stroke plane: fixed in the body through the hinge, tilted about +y by the stroke-plane angle
(positive tips its forward edge down). Stroke angle phi: span in the stroke plane, 0 lateral,
positive toward the head, for both wings. Rotation angle psi: chord (trailing to leading edge)
from the direction of increasing stroke, positive dorsal; 45 deg on the forward stroke and 135 deg
on the backward stroke is a 45 deg angle of attack.</li>
</ul>
<h2>Variables</h2>
<table><tr><th>name</th><th>causality</th><th>type</th><th>unit</th><th>start</th><th>range</th><th>description</th></tr>
{rows}</table>
</body></html>
"#,
        name = escape(&md.model_name),
        description = escape(md.description.trim_end_matches('.')),
        version = escape(&md.version),
        guid = escape(&md.guid),
    )
}
