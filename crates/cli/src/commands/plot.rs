//! `vifs plot`: the plots of a run, or of a sweep's table.

use std::io::Write;
use std::path::{Path, PathBuf};

use vifs_master::ssp::Package;
use vifs_master::table::Table;

use super::system;
use crate::exit::Failure;
use crate::{animate, plot, sweep_plot};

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
    let written = if csv.extension().is_some_and(|e| e == "parquet") || is_sweep_csv(csv) {
        let table = Table::read(csv)?;
        if !sweep_plot::is_sweep_table(&table) {
            return Err(format!("{}: not a table of vifs sweep", csv.display()).into());
        }
        sweep_plot::plot_table(&table, args.package.as_deref(), &dir)?
    } else {
        let surroundings = match &args.package {
            Some(p) => plot::surroundings(&mut Package::open(p)?, args.parameter_set.as_deref())?,
            None => Default::default(),
        };
        plot::plot(&animate::read_csv(csv)?, &surroundings, &dir)?
    };
    for path in written {
        writeln!(out, "{}", path.display())?;
    }
    Ok(())
}

/// A CSV whose header begins with the `run` column of a sweep's table.
fn is_sweep_csv(path: &Path) -> bool {
    use std::io::BufRead;
    let Ok(file) = std::fs::File::open(path) else {
        return false;
    };
    let mut first = String::new();
    std::io::BufReader::new(file).read_line(&mut first).is_ok()
        && first.trim_start_matches('"').starts_with("run")
}
