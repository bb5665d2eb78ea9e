//! `vifs package`: every unit as an FMU, every system as an SSP package.

use std::io::Write;
use std::path::{Path, PathBuf};

use vifs_master::ssp;

use crate::exit::Failure;
use crate::package::{self, Binaries, Build, Unit};
use crate::reference;

/// Build every unit and write target/fmu/<Unit>.fmu and the systems as target/ssp/<system>.ssp.
#[derive(clap::Args)]
pub struct Args {
    /// Output folder (default: <workspace>/target); FMUs go to fmu/, packages to ssp/.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Build with plain cargo for this machine instead of for glibc 2.17 with cargo-zigbuild.
    #[arg(long)]
    native: bool,
    /// Prebuilt libraries of other platforms to add, e.g. win64=DIR,darwin64=DIR; DIR holds
    /// <modelIdentifier>.dll (or cargo's lib<modelIdentifier>.dylib) for every unit.
    #[arg(long, value_name = "PLATFORM=DIR", value_delimiter = ',', value_parser = Binaries::parse)]
    add_binaries: Vec<Binaries>,
}

pub fn run(args: Args, out: &mut impl Write) -> Result<(), Failure> {
    let root = package::workspace_root()?;
    let folder = args.out.unwrap_or_else(|| root.join("target"));
    let units = package::units(&root)?;
    let build = if args.native {
        Build::Native
    } else {
        Build::Portable
    };
    let mut binaries = args.add_binaries;
    binaries.push(package::build_libraries(&root, &units, build)?);
    let fmus = folder.join("fmu");
    for unit in &units {
        let path = package::write_fmu(unit, &binaries, &fmus)?;
        writeln!(out, "{}", path.display())?;
    }
    let systems = folder.join("ssp");
    // the references run the systems, and then go into the FMUs the systems carry
    write_systems(&root, &fmus, &systems)?;
    for dir in with_references(&units, &binaries, &folder)? {
        writeln!(out, "{}", dir.display())?;
    }
    for path in write_systems(&root, &fmus, &systems)? {
        writeln!(out, "{}", path.display())?;
    }
    Ok(())
}

/// Every system of `ssp::SYSTEMS` as `<systems>/<name>.ssp`, of the FMUs in `fmus`.
fn write_systems(
    root: &Path,
    fmus: &Path,
    systems: &Path,
) -> Result<Vec<PathBuf>, vifs_master::error::Error> {
    ssp::SYSTEMS
        .iter()
        .map(|system| {
            let sources = root.join("ssp");
            ssp::write_ssp(system, fmus, &sources, ssp::DEFAULT_PARAMETER_SET, systems)
        })
        .collect()
}

/// Each unit's FMU written again with its reference results (run on the systems in
/// `<folder>/ssp`), and their cross-check layout in `<folder>/cross-check`; the layouts' folders.
fn with_references(
    units: &[Unit],
    binaries: &[Binaries],
    folder: &Path,
) -> Result<Vec<PathBuf>, String> {
    let (fmus, systems) = (folder.join("fmu"), folder.join("ssp"));
    let work = tempfile::tempdir().map_err(|e| format!("a temporary folder: {e}"))?;
    let mut dirs = Vec::new();
    for unit in units {
        let fmu = fmus.join(format!("{}.fmu", unit.name));
        let reference = reference::reference(&fmu, &systems, work.path())?;
        package::write_fmu_with(unit, binaries, &fmus, Some(&reference))?;
        dirs.push(reference::write_layout(
            &folder.join("cross-check"),
            &fmu,
            &reference,
        )?);
    }
    Ok(dirs)
}
