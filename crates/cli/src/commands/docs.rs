//! `vifs docs`: the book's generated pages.

use std::io::Write;
use std::path::PathBuf;

use clap::CommandFactory;

use super::Cli;
use crate::docs;
use crate::exit::Failure;

/// Write the documentation book's generated pages: one per unit and this command's reference.
#[derive(clap::Args)]
pub struct Args {
    /// The book's source folder (default: <workspace>/docs).
    #[arg(long)]
    out: Option<PathBuf>,
}

pub fn run(args: Args, out: &mut impl Write) -> Result<(), Failure> {
    for page in docs::write(args.out, Cli::command())? {
        writeln!(out, "{}", page.display())?;
    }
    Ok(())
}
