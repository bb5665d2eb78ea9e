//! The `vifs` command: parses the command line, hands it to its command (src/commands/) and
//! ends with the exit status of src/exit.rs.

use std::io::Write;

use clap::Parser;
use vifs_cli::commands::{Cli, eprintln_quietly, run};
use vifs_cli::exit::{Output, outcome};
use vifs_cli::signals;

/// The master's warnings (what it mended on its own, such as a damaged cache entry) on stderr,
/// as the command's other warnings are; installed by the command alone, the master being a
/// library that never prints.
struct Warnings;

impl log::Log for Warnings {
    fn enabled(&self, metadata: &log::Metadata) -> bool {
        metadata.level() <= log::Level::Warn
    }

    fn log(&self, record: &log::Record) {
        let kind = match record.level() {
            log::Level::Error => "error",
            _ => "warning",
        };
        if self.enabled(record.metadata()) {
            eprintln_quietly(&format!("{kind}: {}", record.args()));
        }
    }

    fn flush(&self) {}
}

fn main() {
    // the only logger: set once, before anything runs
    if log::set_logger(&Warnings).is_ok() {
        log::set_max_level(log::LevelFilter::Warn);
    }
    let cli = Cli::parse();
    let mut stdout = Output::new(std::io::stdout().lock());
    let result = run(cli.command, &mut stdout).and_then(|()| Ok(stdout.flush()?));
    let (message, status) = outcome(result, stdout.failed);
    let signal = signals::received();
    let _exiting = signals::exiting();
    if let Some(signal) = signal {
        let name = signal_hook::low_level::signal_name(signal).unwrap_or("a signal");
        eprintln_quietly(&match message {
            Some(message) => format!("stopped by {name}: {message}"),
            None => format!("{name} came as the command finished: its output is complete"),
        });
        signals::die_of(signal);
    }
    if let Some(message) = &message {
        eprintln_quietly(message);
    }
    std::process::exit(status);
}
