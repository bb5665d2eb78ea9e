//! The VIFS master as a library: reads SSP packages (and writes the ones VIFS ships), unpacks
//! their FMUs with bounded sizes, runs them with a fixed step, and sweeps designs of experiments
//! over them (metrics computed while stepping, one table row per run). The `vifs` command, the sweep
//! and the Python module all call it. It installs no process-wide state: each FMU instance logs
//! through its own callback context (see [`slave`]), and what the master mends on its own and
//! warns of (a damaged entry of the cache unpacked again) goes through the `log` facade, to
//! whatever logger the front end installed (the command line's prints `vifs: warning: ...`,
//! the Python module's is Python's `logging`, logger `vifs_master`); it never prints.

pub mod cache;
pub mod column_units;
pub mod error;
pub mod facts;
pub mod files;
pub mod flight;
pub mod format;
mod link;
pub mod metrics;
pub mod names;
pub mod python_host;
pub mod record;
pub mod replace;
pub mod run;
pub mod slave;
pub mod ssp;
pub mod sweep;
pub mod system;
pub mod table;
pub mod unpack;

pub use run::{Observer, Options, Summary, simulate, simulate_observed, simulate_with};
