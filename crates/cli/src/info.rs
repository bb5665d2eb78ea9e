//! `vifs info`: what a unit offers, read from its modelDescription.

use std::io::Read;
use std::path::Path;

use vifs_modeldescription::{Causality, ModelDescription};

use vifs_master::format::number;
use vifs_master::system::{Choice, System};
use vifs_physics::thorax::PowerBalance;
use vifs_physics::wingbeat::WingCommand;

/// The platforms an FMU carries binaries for, each with what its library needs (the glibc of a
/// Linux one).
pub fn platforms(fmu: &Path, md: &ModelDescription) -> Result<Vec<String>, String> {
    let origin = fmu.display().to_string();
    let file = std::fs::File::open(fmu).map_err(|e| format!("{origin}: {e}"))?;
    let mut archive =
        zip::ZipArchive::new(file).map_err(|e| format!("{origin}: not an FMU archive ({e})"))?;
    let mut out = Vec::new();
    for name in crate::binaries::platforms_in(&archive) {
        let library = crate::binaries::Platform::named(&name).ok().and_then(|p| {
            let entry = format!("binaries/{name}/{}", p.file_name(&md.model_identifier));
            let mut data = Vec::new();
            archive.by_name(&entry).ok()?.read_to_end(&mut data).ok()?;
            Some(data)
        });
        out.push(match library {
            Some(data) => crate::binaries::describe(&name, &data),
            None => format!("{name} (no {} library)", md.model_identifier),
        });
    }
    Ok(out)
}

/// A unit's description; `platforms` as from [`platforms`].
pub fn describe(md: &ModelDescription, platforms: &[String]) -> String {
    let mut out = format!(
        "{} (FMI {}, GUID {})\n{}\nbinaries: {}\n",
        md.model_name,
        md.fmi_version,
        md.guid,
        md.description,
        platforms.join(", ")
    );
    if let Some(e) = &md.default_experiment {
        out += &format!(
            "default experiment: start {} s, stop {} s, step {} s\n",
            number(e.start_time.unwrap_or(0.0)),
            e.stop_time.map_or("-".into(), number),
            e.step_size.map_or("-".into(), number)
        );
    }
    for causality in [Causality::Input, Causality::Output, Causality::Parameter] {
        out += &format!("\n{causality}s:\n");
        for v in md.variables.iter().filter(|v| v.causality == causality) {
            let start = v
                .start
                .as_deref()
                .map(|s| format!(" = {s}"))
                .unwrap_or_default();
            let unit = v
                .unit
                .as_deref()
                .map(|u| format!(" [{u}]"))
                .unwrap_or_default();
            let range = match (v.min, v.max) {
                (Some(min), Some(max)) => format!(" in [{}, {}]", number(min), number(max)),
                (Some(min), None) => format!(" >= {}", number(min)),
                (None, Some(max)) => format!(" <= {}", number(max)),
                (None, None) => String::new(),
            };
            out += &format!("  {}{unit}{start}{range}  {}\n", v.name, v.description);
        }
    }
    out
}

pub fn describe_package(path: &Path) -> Result<String, String> {
    let system = System::open(path, &Choice::default())?;
    let ssd = system.ssd();
    let mut out = format!("{}: {}\n", ssd.name, ssd.description);
    out += &format!(
        "default experiment: start {} s, stop {} s, step {} s\n\ncomponents (stepped in this order):\n",
        number(ssd.start_time),
        ssd.stop_time.map_or("-".into(), number),
        ssd.step.map_or("-".into(), number)
    );
    for c in &ssd.components {
        out += &format!(
            "  {} ({}), parameters from {}\n",
            c.name,
            c.source,
            c.parameter_files.join(", ")
        );
    }
    out += &format!(
        "\nparameter sets: {}\n",
        system.package.parameter_sets().join(", ")
    );
    if ["aero", "body", "wings"]
        .iter()
        .all(|name| ssd.components.iter().any(|c| c.name == *name))
    {
        out += "\npower of the electromechanical drive (wings.model = 2) at the hover trim, per wing, \
                with the drive's own model of the air:\n";
        for set in system.package.parameter_sets() {
            let balance = power_balance(path, &set)
                .map(|(trim, b)| {
                    format!(
                        "{:.1} deg at {} Hz: electrical {} = aerodynamic {} + structural {}; \
                         inertial {} (returned by the thorax's elasticity); up to {:.0} V",
                        trim.stroke_amplitude.to_degrees(),
                        number(trim.frequency),
                        milliwatts(b.electrical),
                        milliwatts(b.aerodynamic),
                        milliwatts(b.structural),
                        milliwatts(b.inertial),
                        b.peak_voltage
                    )
                })
                .unwrap_or_else(|e| format!("none: {e}"));
            out += &format!("  {set}: {balance}\n");
        }
    }
    let mapping = &system.mapping;
    if !mapping.entries.is_empty() {
        out += "\nfacts (one value for every target; --set, --vary and the sets name them):\n";
        for fact in mapping.sources() {
            let targets: Vec<&str> = mapping.targets(fact).collect();
            out += &format!("  {fact} -> {}\n", targets.join(", "));
        }
    }
    out += "\nconnections:\n";
    for k in &ssd.connections {
        out += &format!(
            "  {}.{} -> {}.{}\n",
            k.start_element, k.start_connector, k.end_element, k.end_connector
        );
    }
    Ok(out)
}

/// The wingbeat of parameter set `set`'s hover trim (the averaged flapping model's, as `vifs
/// linearize` finds it) and one wing's power there under its electromechanical drive, or why
/// the set has none.
pub fn power_balance(path: &Path, set: &str) -> Result<(TrimWingbeat, PowerBalance), String> {
    let system = System::open(path, &Choice::set(Some(set.to_owned())))?;
    let thorax = crate::linearize::thorax(&system)?;
    let (insect, trim) = crate::linearize::trim(&system)?;
    let wing = WingCommand {
        stroke_amplitude: trim.commands.amplitude,
        stroke_offset: trim.commands.offset,
        ..insect.nominal.wings[0]
    };
    let frequency = insect.nominal.frequency;
    Ok((
        TrimWingbeat {
            stroke_amplitude: wing.stroke_amplitude,
            frequency,
        },
        thorax.power_balance(&wing, frequency),
    ))
}

/// The wingbeat of a hover trim.
#[derive(Clone, Copy, Debug)]
pub struct TrimWingbeat {
    /// [rad]
    pub stroke_amplitude: f64,
    /// [Hz]
    pub frequency: f64,
}

fn milliwatts(watts: f64) -> String {
    format!("{} mW", vifs_master::format::significant(watts * 1e3, 3))
}
