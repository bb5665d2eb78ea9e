//! Why the master refused or stopped a run, by kind, so a caller can tell a parameter refused
//! from a unit that failed its step, from a file that could not be written: the command line
//! turns the kind into its exit status, a sweep keeps it in the row of a failed run. Each
//! variant's message is the one the user reads; [`std::error::Error::source`] gives the cause
//! beneath it where there is one (an I/O error, the failure a recording was cut short by).

use std::path::{Path, PathBuf};

use crate::format::number;

/// Why the master refused or stopped a run.
#[derive(Debug)]
#[non_exhaustive]
pub enum Error {
    /// The package, an FMU in it or its structure (components, connections) cannot be used.
    Package(String),
    /// A parameter set, fact or assignment is refused, or a unit refused a value given it.
    Parameter(String),
    /// An assignment names a component, variable or fact the system does not have (the
    /// message gives the nearest names).
    UnknownName(String),
    /// The experiment asked for (stop time, step, rates, steps allowed) is refused.
    Experiment(String),
    /// A unit failed a call outside its step: instantiation, initialization, reading outputs,
    /// setting inputs, termination (the message names the unit and the call).
    Unit(String),
    /// A unit failed its step from `time`: neither a success nor the end of the run that a
    /// contact is (that is [`crate::run::Summary::ended`], not an error).
    Step {
        component: String,
        /// Where the step began [s].
        time: f64,
        /// The FMI status, as `Error` or `Fatal`.
        status: String,
        /// What the unit logged with it (`: ...`, or empty).
        reason: String,
    },
    /// An observer of the run failed: the recording (its file), the metrics.
    Observer(String),
    /// A file could not be read or written.
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    /// The front end cancelled the run ([`crate::run::Options::cancel`]), at `time` [s].
    Cancelled { time: f64 },
    /// The run panicked (a fault of the master or of a unit's library), with the panic's message.
    Panicked(String),
    /// `source`, in `place` (a file of the package, a set): the kind is the source's.
    Context { place: String, source: Box<Error> },
    /// The run failed after its results had begun: they are in `path` up to then, and `source`
    /// says why it stopped.
    Recorded { path: PathBuf, source: Box<Error> },
}

/// The kind of an [`Error`], for exit statuses and sweep rows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    Package,
    Parameter,
    UnknownName,
    Experiment,
    Unit,
    Step,
    Observer,
    Io,
    Cancelled,
    Panicked,
}

impl Error {
    /// The kind of the error; of a recorded run's, the kind of why it stopped.
    pub fn kind(&self) -> Kind {
        match self {
            Error::Package(_) => Kind::Package,
            Error::Parameter(_) => Kind::Parameter,
            Error::UnknownName(_) => Kind::UnknownName,
            Error::Experiment(_) => Kind::Experiment,
            Error::Unit(_) => Kind::Unit,
            Error::Step { .. } => Kind::Step,
            Error::Observer(_) => Kind::Observer,
            Error::Io { .. } => Kind::Io,
            Error::Cancelled { .. } => Kind::Cancelled,
            Error::Panicked(_) => Kind::Panicked,
            Error::Recorded { source, .. } | Error::Context { source, .. } => source.kind(),
        }
    }

    /// An [`Error::Io`] on `path` whose cause is `source`: an I/O error, or a format's (CSV,
    /// Parquet, zip, JSON) or a message saying what in the file is wrong.
    pub fn io(path: &Path, source: impl Into<Box<dyn std::error::Error + Send + Sync>>) -> Error {
        Error::Io {
            path: path.to_owned(),
            source: std::io::Error::other(source),
        }
    }

    /// The error as the cause of a failure in `place` ([`Error::Context`]): `place: error`.
    pub fn context(self, place: impl Into<String>) -> Error {
        Error::Context {
            place: place.into(),
            source: Box::new(self),
        }
    }

    /// The error and every cause beneath it, one after another (`a; the results up to then are
    /// in b`, `a.ssv: No such file`): what a user reads on one line.
    pub fn chain(&self) -> String {
        chain(self)
    }
}

impl std::fmt::Display for Error {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Error::Package(m)
            | Error::Parameter(m)
            | Error::UnknownName(m)
            | Error::Experiment(m)
            | Error::Unit(m)
            | Error::Observer(m) => f.write_str(m),
            Error::Step {
                component,
                time,
                status,
                reason,
            } => write!(
                f,
                "{component} failed in the step from t = {} s ({status}){reason}",
                number(*time)
            ),
            Error::Io { path, .. } => write!(f, "{}", path.display()),
            Error::Context { place, .. } => f.write_str(place),
            Error::Panicked(what) => write!(f, "the run panicked: {what}"),
            Error::Cancelled { time } => {
                write!(f, "{} at t = {} s", crate::run::INTERRUPTED, number(*time))
            }
            Error::Recorded { path, source } => {
                write!(
                    f,
                    "{source}; the results up to then are in {}",
                    path.display()
                )
            }
        }
    }
}

/// The chain on one line ([`Error::chain`]), for callers that carry messages.
impl From<Error> for String {
    fn from(e: Error) -> String {
        e.chain()
    }
}

/// An I/O failure on `path` as an [`Error::Io`], for `map_err`.
pub(crate) fn io_at(path: &Path) -> impl Fn(std::io::Error) -> Error + '_ {
    move |source| Error::Io {
        path: path.to_owned(),
        source,
    }
}

/// `error: cause: cause's cause`, following [`std::error::Error::source`], a cause left out
/// where the message before already says it: any error on one line (the command line's too).
pub fn chain(error: &(dyn std::error::Error + 'static)) -> String {
    let mut text = error.to_string();
    let mut cause = error.source();
    while let Some(e) = cause {
        let said = e.to_string();
        if !text.contains(&said) {
            text += ": ";
            text += &said;
        }
        cause = e.source();
    }
    text
}

impl std::error::Error for Error {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            Error::Io { source, .. } => Some(source),
            Error::Context { source, .. } => Some(source.as_ref()),
            // its message already holds the error's own: the causes go on beneath that
            Error::Recorded { source, .. } => source.source(),
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::error::Error as _;

    #[test]
    fn a_recorded_failure_keeps_its_kind_and_its_cause() {
        let step = Error::Step {
            component: "body".into(),
            time: 0.25,
            status: "Error".into(),
            reason: ": the state is not finite".into(),
        };
        let recorded = Error::Recorded {
            path: "run.csv".into(),
            source: Box::new(step),
        };
        assert_eq!(recorded.kind(), Kind::Step);
        let Error::Recorded { source, .. } = &recorded else {
            unreachable!()
        };
        assert_eq!(
            source.to_string(),
            "body failed in the step from t = 0.25 s (Error): the state is not finite"
        );
        // its message holds the cause's, so the chain does not say it twice
        assert!(recorded.source().is_none());
        assert_eq!(
            recorded.chain(),
            "body failed in the step from t = 0.25 s (Error): the state is not finite; \
             the results up to then are in run.csv"
        );
        let io = Error::Io {
            path: "set.ssv".into(),
            source: std::io::Error::from(std::io::ErrorKind::NotFound),
        };
        assert_eq!(io.kind(), Kind::Io);
        assert!(io.chain().starts_with("set.ssv: "), "{}", io.chain());
    }
}
