//! How a command ends: its [`Failure`], the message `vifs` prints for it (the error and its
//! causes) and the exit status, all decided here.

use std::error::Error;

/// The command did what it was asked.
pub const SUCCESS: i32 = 0;
/// The command was refused or failed; the reason is on stderr.
pub const FAILED: i32 = 1;
/// The command line was not understood (clap's status for a usage error).
pub const USAGE: i32 = 2;
/// `vifs simulate`: a unit ended the run before its stop time (the body touched a wall, the
/// floor or the ceiling); the results go up to that instant.
pub const ENDED: i32 = 3;
/// Ended by signal n (SIGINT, SIGTERM, SIGHUP): 128 + n, as a shell reports it.
pub const SIGNALLED: i32 = 128;

/// The exit statuses, as `vifs --help` shows them (the README's table says the same).
pub const STATUSES: &str = "\
Exit status:
  0        done (a run reached its stop time; output closed early by its reader, e.g. `| head`)
  1        refused or failed: the reason, with its causes, in one line on stderr
  2        usage error: the command line was not understood
  3        vifs simulate: a unit ended the run before its stop time (a contact); the results go
           up to that instant
  128 + n  stopped by signal n (130 SIGINT, 143 SIGTERM): the files are complete up to then";

/// Why a command stopped short of success.
#[derive(Debug)]
pub enum Failure {
    /// Refused or failed (status [`FAILED`]): the error, whose sources say why.
    Error(Box<dyn Error + Send + Sync>),
    /// A unit ended the run before its stop time (status [`ENDED`]): what happened, where and
    /// when, and where the results are.
    Ended(String),
}

impl<E: Into<Box<dyn Error + Send + Sync>>> From<E> for Failure {
    fn from(e: E) -> Failure {
        Failure::Error(e.into())
    }
}

impl Failure {
    pub fn status(&self) -> i32 {
        match self {
            Failure::Error(_) => FAILED,
            Failure::Ended(_) => ENDED,
        }
    }

    /// The one line `vifs` prints: the error and each of its causes, `: `-separated, a cause
    /// left out where the message before already says it.
    pub fn message(&self) -> String {
        match self {
            Failure::Error(e) => vifs_master::error::chain(e.as_ref()),
            Failure::Ended(message) => message.clone(),
        }
    }
}

/// A writer (the command's stdout) that remembers the kind of its first failed write, so the
/// end of the command tells an output its reader closed (`vifs info x.fmu | head`: nothing is
/// wrong) from a failure of the command, whatever error type carried the write's failure up.
pub struct Output<W> {
    inner: W,
    pub failed: Option<std::io::ErrorKind>,
}

impl<W> Output<W> {
    pub fn new(inner: W) -> Output<W> {
        Output {
            inner,
            failed: None,
        }
    }
}

impl<W: std::io::Write> std::io::Write for Output<W> {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        let written = self.inner.write(buf);
        self.note(written)
    }

    fn flush(&mut self) -> std::io::Result<()> {
        let flushed = self.inner.flush();
        self.note(flushed)
    }
}

impl<W> Output<W> {
    fn note<T>(&mut self, result: std::io::Result<T>) -> std::io::Result<T> {
        if let Err(e) = &result {
            self.failed.get_or_insert(e.kind());
        }
        result
    }
}

/// The end of a command: the message to print (none for a success) and the exit status. An
/// output closed by its reader is a success; another failed write says so.
pub fn outcome(
    result: Result<(), Failure>,
    output: Option<std::io::ErrorKind>,
) -> (Option<String>, i32) {
    match (output, result) {
        (Some(std::io::ErrorKind::BrokenPipe), _) => (None, SUCCESS),
        (Some(_), Err(failure)) => (
            Some(format!("cannot write the output: {}", failure.message())),
            FAILED,
        ),
        (Some(kind), Ok(())) => (Some(format!("cannot write the output: {kind}")), FAILED),
        (None, Ok(())) => (None, SUCCESS),
        (None, Err(failure)) => (Some(failure.message()), failure.status()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug)]
    struct Layer(&'static str, Option<Box<Layer>>);

    impl std::fmt::Display for Layer {
        fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
            f.write_str(self.0)
        }
    }

    impl Error for Layer {
        fn source(&self) -> Option<&(dyn Error + 'static)> {
            self.1.as_deref().map(|l| l as _)
        }
    }

    #[test]
    fn the_message_follows_the_causes_once_each() {
        let io = Layer("No such file or directory", None);
        let opening = Layer("cannot open run.csv", Some(Box::new(io)));
        let plot = Layer("plotting", Some(Box::new(opening)));
        let failure = Failure::from(plot);
        assert_eq!(
            failure.message(),
            "plotting: cannot open run.csv: No such file or directory"
        );
        assert_eq!(failure.status(), FAILED);
        // a message that already carries its cause's text says it once
        let said = Layer(
            "a.csv: No such file",
            Some(Box::new(Layer("No such file", None))),
        );
        assert_eq!(Failure::from(said).message(), "a.csv: No such file");
        // a String error (the master's today) is one message without causes
        assert_eq!(Failure::from("refused".to_owned()).message(), "refused");
    }

    #[test]
    fn a_reader_that_left_is_no_failure() {
        use std::io::ErrorKind::{BrokenPipe, StorageFull};
        let failed = || Err(Failure::from("cannot write".to_owned()));
        assert_eq!(outcome(failed(), Some(BrokenPipe)), (None, SUCCESS));
        assert_eq!(outcome(failed(), Some(StorageFull)).1, FAILED);
        assert_eq!(outcome(Ok(()), None), (None, SUCCESS));
        let ended = outcome(Err(Failure::Ended("touched".into())), None);
        assert_eq!(ended, (Some("touched".into()), ENDED));
    }
}
