//! `vifs linearize`: the hover trim of a flight package and its linear model.

use std::io::Write;
use std::path::PathBuf;

use vifs_master::ssp::Package;

use super::system;
use crate::exit::Failure;
use crate::linearize;

/// The hover trim of the wingbeat-averaged insect of a flight package and its linear model (A,
/// B over body state and wingbeat parameters), eigenvalues and modes; writes A.csv, B.csv and
/// linear_model.json.
#[derive(clap::Args)]
pub struct Args {
    /// A flight system with aero, body and wings components (a name, e.g. hover, or an .ssp
    /// file).
    #[arg(value_parser = system)]
    package: PathBuf,
    /// A parameter set the package carries (MFI, Drosophila, RoboBee); default: the bound one.
    #[arg(long)]
    parameter_set: Option<String>,
    /// Folder for A.csv, B.csv, linear_model.json (default: out/linearize/<set>, the set named
    /// or the package's bound one).
    #[arg(long)]
    output_dir: Option<PathBuf>,
    /// Also linearise full flapping flight by central differences and show its eigenvalues
    /// beside A's (a few seconds).
    #[arg(long)]
    check: bool,
}

pub fn run(args: Args, out: &mut impl Write) -> Result<(), Failure> {
    let set = args.parameter_set.as_deref();
    let (insect, model) = linearize::linearize(&args.package, set)?;
    let flapping = args
        .check
        .then(|| linearize::check(&insect, &model))
        .transpose()?;
    let name = match set {
        Some(set) => set.to_owned(),
        // a package whose components are bound to files of several sets (or none) has no one
        // name for its parameters: its own
        None => Package::open(&args.package)?
            .bound_parameter_set()
            .unwrap_or_else(|| stem(&args.package)),
    };
    let folder = args
        .output_dir
        .unwrap_or_else(|| PathBuf::from("out/linearize").join(&name));
    linearize::write(&model, &name, &folder)?;
    write!(out, "{}", linearize::report(&model, flapping.as_deref()))?;
    writeln!(
        out,
        "\nwritten: {}/{{A.csv, B.csv, linear_model.json}}",
        folder.display()
    )?;
    Ok(())
}

fn stem(path: &std::path::Path) -> String {
    path.file_stem()
        .map_or("package".into(), |s| s.to_string_lossy().into_owned())
}
