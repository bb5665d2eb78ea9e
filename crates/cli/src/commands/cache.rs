//! `vifs cache`: the cache of unpacked FMUs (`vifs_master::cache`), listed and cleaned.

use std::io::Write;

use vifs_master::cache::{CACHE_VARIABLE, Cache, Listed, location};

use crate::exit::Failure;

/// The cache of unpacked FMUs that `simulate` and `sweep` load from: one entry per FMU archive,
/// named by its BLAKE3 hash, in $VIFS_CACHE (default: $XDG_CACHE_HOME/vifs, else ~/.cache/vifs).
#[derive(clap::Subcommand)]
pub enum Command {
    /// List the entries: digest, model, size, last use, and whether a run holds it or it is
    /// damaged (a damaged entry is unpacked again at its next use).
    List,
    /// Remove the entries no run holds (every one, or those unused for --older-than days) and
    /// every damaged one.
    Clean {
        /// Keep the entries used within this many days.
        #[arg(long, value_name = "DAYS", value_parser = super::finite)]
        older_than: Option<f64>,
    },
}

fn megabytes(bytes: u64) -> String {
    format!("{:.1} MB", bytes as f64 / 1e6)
}

fn describe(e: &Listed) -> String {
    let age = e.last_used.and_then(|t| t.elapsed().ok()).map_or_else(
        || "never used".to_owned(),
        |d| format!("used {:.1} days ago", d.as_secs_f64() / 86_400.0),
    );
    let state = match (e.intact, e.in_use) {
        (_, true) => ", in use",
        (false, _) => ", damaged",
        _ => "",
    };
    let model = if e.model.is_empty() { "?" } else { &e.model };
    format!(
        "{}  {model}  {}  {age}{state}",
        e.digest,
        megabytes(e.bytes)
    )
}

/// Each entry's line (after `prefix`), then `summary` given the count and the size of all.
fn report(
    out: &mut impl Write,
    entries: &[Listed],
    prefix: &str,
    summary: impl Fn(usize, String) -> String,
) -> std::io::Result<()> {
    for e in entries {
        writeln!(out, "{prefix}{}", describe(e))?;
    }
    let bytes: u64 = entries.iter().map(|e| e.bytes).sum();
    writeln!(out, "{}", summary(entries.len(), megabytes(bytes)))
}

pub fn run(command: Command, out: &mut impl Write) -> Result<(), Failure> {
    let cache = Cache::new(location());
    let root = cache.root().display();
    match command {
        Command::List => report(out, &cache.list(), "", |n, size| {
            format!("{n} entries, {size} in {root} (${CACHE_VARIABLE} to choose another folder)")
        })?,
        Command::Clean { older_than } => {
            if older_than.is_some_and(|d| d < 0.0) {
                return Err("--older-than: a number of days, 0 or more"
                    .to_owned()
                    .into());
            }
            let age = older_than.map(|days| std::time::Duration::from_secs_f64(days * 86_400.0));
            report(out, &cache.clean(age)?, "removed ", |n, size| {
                format!("{n} entries removed, {size} freed in {root}")
            })?;
        }
    }
    Ok(())
}
