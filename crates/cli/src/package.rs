//! Packaging: builds every unit's library (for glibc 2.17 with cargo-zigbuild, or natively) and
//! writes `target/fmu/<Unit>.fmu` with the zip crate, adding prebuilt libraries of other platforms.
//! The archive is reproducible: fixed entry order, timestamps (1980-01-01) and permissions, so the
//! same library and XML give the same FMU bytes.

use std::path::{Path, PathBuf};
use std::process::Command;

use vifs_modeldescription::ModelDescription;

use crate::binaries::Platform;
use crate::reference::Reference;

/// The workspace this command was built in, which `vifs package` and `vifs docs` build from (a
/// vifs installed from the wheel has none).
pub fn workspace_root() -> Result<PathBuf, String> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    root.canonicalize().map_err(|e| {
        format!(
            "this vifs was built in {}, which is not here ({e}): `vifs package` and `vifs docs` \
             work from the project's sources, in a clone of its repository (scripts/main builds it)",
            root.display()
        )
    })
}

/// A unit: `fmus/<name>/` with its crate and documentation, `modeldescriptions/<name>.xml`.
#[derive(Clone, Debug)]
pub struct Unit {
    pub name: String,
    pub package: String,
    pub dir: PathBuf,
    pub model_description: PathBuf,
}

/// What `cargo metadata` says of the workspace at `root` (its own packages only).
fn metadata(root: &Path) -> Result<serde_json::Value, String> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let output = Command::new(&cargo)
        .current_dir(root)
        .args(["metadata", "--format-version", "1", "--no-deps"])
        .output()
        .map_err(|e| format!("cannot run {cargo} metadata: {e}"))?;
    if !output.status.success() {
        return Err(format!(
            "{cargo} metadata failed: {}",
            String::from_utf8_lossy(&output.stderr).trim()
        ));
    }
    serde_json::from_slice(&output.stdout).map_err(|e| format!("{cargo} metadata: {e}"))
}

/// The workspace's units: each package under `fmus/` whose library is a `cdylib`, named after it
/// (the library's name is the modelIdentifier, as FMI wants the binary named).
pub fn units(root: &Path) -> Result<Vec<Unit>, String> {
    let fmus = root.join("fmus");
    let metadata = metadata(root)?;
    let mut units = Vec::new();
    for package in metadata["packages"].as_array().into_iter().flatten() {
        let manifest = Path::new(package["manifest_path"].as_str().unwrap_or_default());
        let Some(dir) = manifest
            .parent()
            .filter(|d| d.parent() == Some(fmus.as_path()))
        else {
            continue;
        };
        let library = package["targets"]
            .as_array()
            .into_iter()
            .flatten()
            .find(|t| {
                t["kind"]
                    .as_array()
                    .is_some_and(|k| k.iter().any(|k| k == "cdylib"))
            });
        let (Some(name), Some(package)) = (
            library.and_then(|t| t["name"].as_str()),
            package["name"].as_str(),
        ) else {
            return Err(format!("{}: no cdylib library", manifest.display()));
        };
        units.push(Unit {
            name: name.to_owned(),
            package: package.to_owned(),
            dir: dir.to_path_buf(),
            model_description: root.join("modeldescriptions").join(format!("{name}.xml")),
        });
    }
    units.sort_by(|a, b| a.name.cmp(&b.name));
    Ok(units)
}

/// The Rust target of the portable build: x86_64 Linux, linked against glibc 2.17 (the
/// manylinux2014 baseline; CentOS 7 and every later distribution) by cargo-zigbuild.
pub const PORTABLE_TARGET: &str = "x86_64-unknown-linux-gnu.2.17";

/// How the units' libraries are built.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Build {
    /// cargo-zigbuild for [`PORTABLE_TARGET`]: loads on any Linux since glibc 2.17.
    Portable,
    /// Plain cargo for this machine: needs the glibc of the machine it was built on.
    Native,
}

/// Libraries of one platform to put under `binaries/<platform>/`: `dir` holds each unit's as
/// named in an FMU (`<modelIdentifier>.so`) or as cargo names it (`lib<modelIdentifier>.so`).
#[derive(Clone, Debug)]
pub struct Binaries {
    pub platform: &'static Platform,
    pub dir: PathBuf,
}

impl Binaries {
    /// `PLATFORM=DIR`, as given to `vifs package --add-binaries`.
    pub fn parse(spec: &str) -> Result<Binaries, String> {
        let (platform, dir) = spec
            .split_once('=')
            .ok_or_else(|| format!("{spec}: expected PLATFORM=DIR, e.g. win64=dist/win64"))?;
        Ok(Binaries {
            platform: Platform::named(platform)?,
            dir: PathBuf::from(dir),
        })
    }

    /// The unit's library, checked to be of the platform's format.
    fn library(&self, model_identifier: &str) -> Result<Vec<u8>, String> {
        let names = [
            self.platform.file_name(model_identifier),
            self.platform.cargo_file_name(model_identifier),
        ];
        let path = names
            .iter()
            .map(|n| self.dir.join(n))
            .find(|p| p.is_file())
            .ok_or_else(|| {
                format!(
                    "{}: no {} library {} in {}",
                    model_identifier,
                    self.platform.name,
                    names[0],
                    self.dir.display()
                )
            })?;
        let library = std::fs::read(&path).map_err(|e| format!("{}: {e}", path.display()))?;
        self.platform
            .check(&library)
            .map_err(|e| format!("{}: {e}", path.display()))?;
        Ok(library)
    }
}

impl Build {
    /// Where this build puts the libraries, and their platform.
    pub fn binaries(self, target_dir: &Path) -> Result<Binaries, String> {
        Ok(match self {
            Build::Portable => Binaries {
                platform: Platform::of_target(PORTABLE_TARGET)?,
                // cargo-zigbuild drops the glibc suffix from the folder name.
                dir: target_dir
                    .join(PORTABLE_TARGET.split('.').next().unwrap())
                    .join("release"),
            },
            Build::Native => Binaries {
                platform: Platform::host()?,
                dir: target_dir.join("release"),
            },
        })
    }

    fn command(self, root: &Path) -> Command {
        match self {
            Build::Native => {
                let mut command =
                    Command::new(std::env::var("CARGO").unwrap_or_else(|_| "cargo".into()));
                command.arg("build");
                command
            }
            Build::Portable => {
                // scripts/setup installs cargo-zigbuild and zig (the `ziglang` package) in .venv.
                let venv = root.join(".venv/bin");
                let zigbuild = venv.join("cargo-zigbuild");
                let mut command = Command::new(if zigbuild.exists() {
                    zigbuild.into_os_string()
                } else {
                    "cargo-zigbuild".into()
                });
                if std::env::var_os("CARGO_ZIGBUILD_PYTHON_PATH").is_none()
                    && venv.join("python").exists()
                {
                    // Where cargo-zigbuild finds zig: `python -m ziglang`.
                    command.env("CARGO_ZIGBUILD_PYTHON_PATH", venv.join("python"));
                }
                command.args(["zigbuild", "--target", PORTABLE_TARGET]);
                command
            }
        }
    }
}

/// The cargo target folder, as cargo resolves it ($CARGO_TARGET_DIR, a config's
/// `build.target-dir`, else `<root>/target`).
pub fn target_dir(root: &Path) -> Result<PathBuf, String> {
    metadata(root)?["target_directory"]
        .as_str()
        .map(PathBuf::from)
        .ok_or_else(|| "cargo metadata names no target directory".into())
}

/// Builds the units' libraries in release mode; returns where they are.
pub fn build_libraries(root: &Path, units: &[Unit], build: Build) -> Result<Binaries, String> {
    let mut command = build.command(root);
    command.current_dir(root).args(["--release", "--quiet"]);
    for unit in units {
        command.args(["-p", &unit.package]);
    }
    let program = command.get_program().to_string_lossy().into_owned();
    let status = command.status().map_err(|e| match build {
        Build::Portable => format!(
            "cannot run {program} ({e}): scripts/setup installs it and zig into .venv; \
             `vifs package --native` builds for this machine's glibc instead"
        ),
        Build::Native => format!("cannot run {program}: {e}"),
    })?;
    if !status.success() {
        return Err(format!(
            "{program}: the build of the units failed ({status})"
        ));
    }
    build.binaries(&target_dir(root)?)
}

/// Writes `<out>/<Unit>.fmu` from the unit's XML, its libraries (one per platform) and its
/// documentation.
pub fn write_fmu(unit: &Unit, binaries: &[Binaries], out: &Path) -> Result<PathBuf, String> {
    write_fmu_with(unit, binaries, out, None)
}

/// [`write_fmu`], with the unit's reference results under `documentation/`, named on its page.
pub fn write_fmu_with(
    unit: &Unit,
    binaries: &[Binaries],
    out: &Path,
    reference: Option<&Reference>,
) -> Result<PathBuf, String> {
    let xml = std::fs::read_to_string(&unit.model_description)
        .map_err(|e| format!("{}: {e}", unit.model_description.display()))?;
    let md = vifs_modeldescription::parse(&xml)?;
    let mut binaries: Vec<&Binaries> = binaries.iter().collect();
    binaries.sort_by_key(|b| b.platform.name);
    if let Some(w) = binaries.windows(2).find(|w| w[0].platform == w[1].platform) {
        return Err(format!("two sets of {} binaries", w[0].platform.name));
    }
    let mut libraries = Vec::new();
    for b in binaries {
        let library = b.library(&md.model_identifier)?;
        libraries.push((b.platform, library));
    }
    let platforms: Vec<String> = libraries
        .iter()
        .map(|(p, library)| crate::binaries::describe(p.name, library))
        .collect();
    let fragment_path = unit.dir.join("documentation.html");
    let mut fragment = std::fs::read_to_string(&fragment_path)
        .map_err(|e| format!("{}: {e}", fragment_path.display()))?;
    if let Some(r) = reference {
        fragment += &r.section;
    }
    let documentation = documentation(&md, &fragment, &platforms);

    let mut entries = vec![("modelDescription.xml".to_owned(), xml.into_bytes(), 0o644)];
    for (platform, library) in libraries {
        let name = platform.file_name(&md.model_identifier);
        entries.push((format!("binaries/{}/{name}", platform.name), library, 0o755));
    }
    entries.push((
        "documentation/index.html".into(),
        documentation.into_bytes(),
        0o644,
    ));
    for (name, data) in reference.iter().flat_map(|r| &r.files) {
        if name != "README.md" {
            entries.push((format!("documentation/{name}"), data.clone(), 0o644));
        }
    }
    std::fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
    let path = out.join(format!("{}.fmu", unit.name));
    vifs_master::ssp::write_archive(&path, entries).map_err(|e| e.to_string())?;
    Ok(path)
}

fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// `documentation/index.html`: the unit's own page (equations and sources) followed by the
/// conventions shared by all units and a table of its variables generated from the XML.
/// `platforms` describes the binaries the FMU carries, one entry per platform.
pub fn documentation(md: &ModelDescription, fragment: &str, platforms: &[String]) -> String {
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
            v.ty,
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
<p>Binaries for: {platforms}.</p>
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
        platforms = escape(&platforms.join(", ")),
    )
}
