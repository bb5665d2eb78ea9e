//! `vifs info`: a unit's variables, or a package's components and connections.

use std::io::Write;
use std::path::PathBuf;

use vifs_master::ssp::package_path;

use super::shipped;
use crate::exit::Failure;
use crate::info;

/// Show a unit's variables, units and defaults, or a package's components and connections.
#[derive(clap::Args)]
pub struct Args {
    /// An .fmu or .ssp file, or a shipped system or unit by name (tunnel, Aerodynamics).
    #[arg(value_parser = file)]
    file: PathBuf,
}

/// A path as it is; a name, a shipped system's package or else a shipped unit's FMU.
fn file(text: &str) -> Result<PathBuf, vifs_master::error::Error> {
    if text.ends_with(".fmu") {
        return Ok(text.into());
    }
    let unit = shipped("fmu").join(format!("{text}.fmu"));
    match package_path(text, &shipped("ssp")) {
        Err(_) if unit.is_file() => Ok(unit),
        found => found,
    }
}

pub fn run(args: Args, out: &mut impl Write) -> Result<(), Failure> {
    let file = &args.file;
    let text = if file.extension().is_some_and(|e| e == "ssp") {
        info::describe_package(file)?
    } else {
        let md = vifs_master::unpack::read_model_description(file)?;
        info::describe(&md, &info::platforms(file, &md)?)
    };
    write!(out, "{text}")?;
    Ok(())
}
