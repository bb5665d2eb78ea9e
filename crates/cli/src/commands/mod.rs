//! The commands of `vifs`, one file each: its arguments (clap) and what it does with them.
//! `main.rs` parses the command line into [`Cli`] and hands it to [`run`].

use std::io::Write;
use std::path::PathBuf;

use clap::{Parser, Subcommand};
use vifs_master::replace::Replacement;

use crate::exit::{Failure, STATUSES};

pub mod animate;
pub mod cache;
pub mod docs;
pub mod info;
pub mod linearize;
pub mod package;
pub mod plot;
pub mod replace;
pub mod simulate;
pub mod sweep;

/// The command line (its `--help`, and the reference pages generated from it, are these
/// definitions).
#[derive(Parser)]
#[command(
    name = "vifs",
    version,
    about = "Virtual Insect Flight Simulator as FMI 2.0 units",
    after_help = STATUSES
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Subcommand)]
pub enum Command {
    Package(package::Args),
    Simulate(simulate::Args),
    Sweep(sweep::Args),
    Animate(animate::Args),
    Plot(plot::Args),
    Linearize(linearize::Args),
    Info(info::Args),
    Replace(replace::Args),
    #[command(subcommand)]
    Cache(cache::Command),
    Docs(docs::Args),
}

/// Runs `command`, writing what it reports to `out`.
pub fn run(command: Command, out: &mut impl Write) -> Result<(), Failure> {
    match command {
        Command::Package(args) => package::run(args, out),
        Command::Simulate(args) => simulate::run(args, out),
        Command::Sweep(args) => sweep::run(args, out),
        Command::Animate(args) => animate::run(args, out),
        Command::Plot(args) => plot::run(args, out),
        Command::Linearize(args) => linearize::run(args, out),
        Command::Info(args) => info::run(args, out),
        Command::Replace(args) => replace::run(args, out),
        Command::Cache(command) => cache::run(command, out),
        Command::Docs(args) => docs::run(args, out),
    }
}

/// A run as `simulate` and `sweep` take it: the package, its experiment and its parameters.
#[derive(clap::Args)]
pub struct RunArgs {
    /// The system: a name (tunnel, hover, ...: the packages `vifs package` writes, or those
    /// installed with the Python package; an unknown name is answered with the list) or an .ssp
    /// file.
    #[arg(value_parser = system)]
    pub package: PathBuf,
    /// Stop time [s] (default: the package's DefaultExperiment).
    #[arg(long, value_parser = finite, allow_hyphen_values = true)]
    pub stop_time: Option<f64>,
    /// Communication step [s] (default: the package's).
    #[arg(long, value_parser = positive, allow_hyphen_values = true)]
    pub step: Option<f64>,
    /// The most steps a run may take; more is refused as a likely typo in --step.
    #[arg(long, default_value_t = vifs_master::run::DEFAULT_MAX_STEPS)]
    pub max_steps: u64,
    /// A parameter set the package carries (MFI, Drosophila, RoboBee) or a .ssv file.
    #[arg(long)]
    pub parameter_set: Option<String>,
    /// component.variable=value, applied after the parameter set (in a sweep, under every
    /// run); repeatable.
    #[arg(long = "set", value_name = "COMPONENT.VARIABLE=VALUE", value_parser = assignment)]
    pub assignments: Vec<String>,
    /// Send no input derivatives: hold every input over each step, as fmpy and libcosim do.
    #[arg(long)]
    pub hold_inputs: bool,
    /// Unpack the FMUs afresh for this run instead of loading them from the cache of unpacked
    /// FMUs (`vifs cache`).
    #[arg(long)]
    pub no_cache: bool,
    /// Replace a component by an FMU of one's own, checked against the component's connections
    /// before the run (units converted, parameters it lacks skipped with a warning);
    /// repeatable.
    #[arg(long = "replace", value_name = "COMPONENT=PATH.FMU", value_parser = Replacement::parse)]
    pub replacements: Vec<Replacement>,
}

impl RunArgs {
    /// Checks the replacements against the system before any run, showing the notes and
    /// warnings of the check on stderr.
    pub fn check_replacements(&self) -> Result<(), Failure> {
        if self.replacements.is_empty() {
            return Ok(());
        }
        let choice = vifs_master::system::Choice {
            parameter_set: self.parameter_set.clone(),
            assignments: self.assignments.clone(),
            replacements: self.replacements.clone(),
        };
        let system = vifs_master::system::System::open(&self.package, &choice)?;
        for note in &system.notes {
            eprintln_quietly(note);
        }
        Ok(())
    }
}

/// The folder of the shipped packages of `kind` (`ssp`, `fmu`): beside the binary's own
/// folder, which is `target/ssp` for `target/release/vifs` and the Python package's `ssp` for
/// its `bin/vifs`.
pub fn shipped(kind: &str) -> PathBuf {
    std::env::current_exe()
        .ok()
        .and_then(|exe| Some(exe.parent()?.parent()?.join(kind)))
        .unwrap_or_else(|| PathBuf::from(kind))
}

/// A system by name or an .ssp path (see [`vifs_master::ssp::package_path`]).
pub fn system(text: &str) -> Result<PathBuf, vifs_master::error::Error> {
    vifs_master::ssp::package_path(text, &shipped("ssp"))
}

pub fn finite(text: &str) -> Result<f64, String> {
    text.parse::<f64>()
        .ok()
        .filter(|x| x.is_finite())
        .ok_or_else(|| "not a finite number".to_owned())
}

/// `name=value`: its `=` checked here (a usage error), its name and value against the system.
fn assignment(text: &str) -> Result<String, String> {
    match text.split_once('=') {
        Some((name, _)) if !name.trim().is_empty() => Ok(text.to_owned()),
        _ => Err("expected component.variable=value or fact=value".to_owned()),
    }
}

pub fn positive(text: &str) -> Result<f64, String> {
    let x = finite(text)?;
    if x > 0.0 {
        Ok(x)
    } else {
        Err("not a positive number".to_owned())
    }
}

/// Whether stderr is a terminal a progress bar can be drawn on.
fn progress() -> bool {
    std::io::IsTerminal::is_terminal(&std::io::stderr())
}

/// A line on stderr that cannot panic (stderr may be closed).
pub fn eprintln_quietly(message: &str) {
    let _ = writeln!(std::io::stderr(), "vifs: {message}");
}
