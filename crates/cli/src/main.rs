//! The `vifs` command.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};
use vifs_cli::{info, package};

#[derive(Parser)]
#[command(
    name = "vifs",
    version,
    about = "Virtual Insect Flight Simulator as FMI 2.0 units"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Build every unit and write target/fmu/<Unit>.fmu.
    Package {
        /// Output folder (default: <workspace>/target/fmu).
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Show a unit's variables, units and defaults.
    Info {
        /// An .fmu file.
        fmu: PathBuf,
    },
}

fn run(cli: Cli) -> Result<(), String> {
    match cli.command {
        Command::Package { out } => {
            let root = package::workspace_root();
            let out = out.unwrap_or_else(|| root.join("target/fmu"));
            let units = package::units(&root)?;
            let libraries = package::build_libraries(&root, &units)?;
            for unit in &units {
                let path = package::write_fmu(unit, &libraries, &out)?;
                println!("{}", path.display());
            }
            Ok(())
        }
        Command::Info { fmu } => {
            print!("{}", info::describe(&info::read_model_description(&fmu)?));
            Ok(())
        }
    }
}

fn main() -> ExitCode {
    match run(Cli::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("vifs: {message}");
            ExitCode::FAILURE
        }
    }
}
