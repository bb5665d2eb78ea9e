//! `vifs plot`: the plots of a run, or of a sweep's table.

use std::io::Write;
use std::path::PathBuf;

use vifs_master::system::{Choice, System};
use vifs_master::table::Table;

use super::system;
use crate::exit::Failure;
use crate::{plot, sweep_plot};

/// Plot a run (SVG): forces, trajectory, attitude, sensors and wing commands, with units; or a
/// sweep's table: heat maps over two varied parameters, lines against one.
#[derive(clap::Args)]
pub struct Args {
    /// Results of `vifs simulate` (CSV), or a table of `vifs sweep` (CSV or Parquet).
    csv: PathBuf,
    /// Folder for the plots (default: beside the CSV).
    #[arg(long)]
    output_dir: Option<PathBuf>,
    /// The package that made the run (a system's name or an .ssp file), for the tunnel's
    /// walls, floor and ceiling on the trajectories, or the units of a sweep's parameters
    /// (default: no walls; units from the units' own descriptions).
    #[arg(long, value_parser = system)]
    package: Option<PathBuf>,
    /// The parameter set the run used (default: the package's).
    #[arg(long, requires = "package")]
    parameter_set: Option<String>,
}

pub fn run(args: Args, out: &mut impl Write) -> Result<(), Failure> {
    let csv = &args.csv;
    let dir = args
        .output_dir
        .clone()
        .unwrap_or_else(|| csv.parent().map(PathBuf::from).unwrap_or_default());
    let table = Table::load(csv)?;
    let written = if sweep_plot::is_sweep_table(&table) {
        sweep_plot::plot_table(&table, args.package.as_deref(), &dir)?
    } else {
        let surroundings = match &args.package {
            Some(p) => {
                plot::surroundings(&System::open(p, &Choice::set(args.parameter_set.clone()))?)?
            }
            None => Default::default(),
        };
        plot::plot(&table.into_results(csv)?, &surroundings, &dir)?
    };
    for path in written {
        writeln!(out, "{}", path.display())?;
    }
    Ok(())
}
