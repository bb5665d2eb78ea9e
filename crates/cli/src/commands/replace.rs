//! `vifs replace`: a package with components replaced by FMUs of one's own, for any SSP master.

use std::io::Write;
use std::path::PathBuf;

use vifs_master::replace::{Replacement, write_replaced};

use super::eprintln_quietly;
use crate::exit::Failure;

/// Write a new .ssp with components replaced by FMUs of one's own: each new FMU inside, the SSD
/// rewired to it (its connectors; a unit converted by a factor or an offset as the connection's
/// ssc:LinearTransformation), the parameters it lacks left out of the sets. The new units are
/// checked against every connection first, as `--replace` checks them.
#[derive(clap::Args)]
pub struct Args {
    /// The system: a name (tunnel, hover, ...) or an .ssp file.
    #[arg(value_parser = super::system)]
    package: PathBuf,
    /// The replacements; one or more.
    #[arg(value_name = "COMPONENT=PATH.FMU", value_parser = Replacement::parse, required = true)]
    replacements: Vec<Replacement>,
    /// The new package.
    #[arg(long)]
    output: PathBuf,
}

pub fn run(args: Args, out: &mut impl Write) -> Result<(), Failure> {
    let notes = write_replaced(&args.package, &args.replacements, &args.output)?;
    for note in &notes {
        eprintln_quietly(note);
    }
    let replaced: Vec<String> = args
        .replacements
        .iter()
        .map(|r| format!("{} by {}", r.component, r.fmu.display()))
        .collect();
    writeln!(
        out,
        "{}: {} replaced",
        args.output.display(),
        replaced.join(", ")
    )?;
    Ok(())
}
