//! SIGINT, SIGTERM and SIGHUP for the `vifs` binary: the first stops the run (or the sweep) at
//! its next communication point, which finishes its files (a recording complete with the rows so
//! far, the FMUs' folder removed), and the command then ends as the signal would, saying so. A
//! second signal ends it at once; the FMUs' folder is then left to the next run to remove (see
//! `vifs_master::files::RunFolder`). The binary's and not the master library's, which installs no
//! process-wide state.

use std::sync::atomic::{AtomicI32, Ordering::SeqCst};
use std::sync::{Mutex, MutexGuard};

use vifs_master::run;

/// Held by the signal handler as it ends the process, and by `main` as it exits: the process
/// never ends half-way through `main`'s last message.
static EXITING: Mutex<()> = Mutex::new(());

/// The signal that interrupted the command (0: none).
static SIGNAL: AtomicI32 = AtomicI32::new(0);

/// Taken to end the process (see [`EXITING`]).
pub fn exiting() -> MutexGuard<'static, ()> {
    EXITING.lock().unwrap_or_else(|e| e.into_inner())
}

/// The signal that interrupted the command, if one did.
pub fn received() -> Option<i32> {
    Some(SIGNAL.load(SeqCst)).filter(|&s| s != 0)
}

/// A cancel flag for the library, set on the first signal (see the module's text).
pub fn on_signals() -> Result<run::Cancel, String> {
    use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM};
    let cancel = run::Cancel::default();
    let flag = cancel.clone();
    let mut signals = signal_hook::iterator::Signals::new([SIGINT, SIGTERM, SIGHUP])
        .map_err(|e| format!("cannot handle signals: {e}"))?;
    std::thread::spawn(move || {
        for signal in signals.forever() {
            if SIGNAL.swap(signal, SeqCst) != 0 {
                let _exiting = exiting();
                die_of(signal);
            }
            flag.store(true, SeqCst);
        }
    });
    Ok(cancel)
}

/// Ends the process as `signal` would have (its exit status says so).
pub fn die_of(signal: i32) -> ! {
    let _ = signal_hook::low_level::emulate_default_handler(signal);
    std::process::exit(crate::exit::SIGNALLED + signal)
}
