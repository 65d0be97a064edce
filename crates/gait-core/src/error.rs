//! The crate's error type.

/// Everything that can go wrong in gait-core. No library function panics on bad input:
/// it returns one of these, naming the field, file, line or column at fault.
#[derive(Debug, thiserror::Error)]
pub enum GaitError {
    /// A model parameter is out of its allowed range.
    #[error("invalid parameter `{name}`: {reason}")]
    InvalidParameter {
        /// The parameter's name (Table A1 symbol where there is one).
        name: String,
        /// What is wrong and what is allowed.
        reason: String,
    },
    /// A function argument (array, option) is out of its allowed range.
    #[error("invalid argument `{name}`: {reason}")]
    InvalidArgument {
        /// The argument's name.
        name: String,
        /// What is wrong and what is allowed.
        reason: String,
    },
    /// A mass matrix could not be factorised.
    #[error("mass matrix not positive definite at t = {t} s (phase {phase})")]
    SingularMassMatrix {
        /// Simulation time (s); 0 outside a simulation.
        t: f64,
        /// The phase or contact case.
        phase: String,
    },
    /// A simulation was stopped by a limit (wall-clock budget, event chattering).
    #[error("stopped: {reason}")]
    Aborted {
        /// Which limit, with the time.
        reason: String,
    },
    /// A file could not be parsed.
    #[error("{file}:{line}:{column}: {reason}")]
    Parse {
        /// The file (or `<string>`).
        file: String,
        /// 1-based line, 0 when unknown.
        line: usize,
        /// The column name or 1-based column number, empty when unknown.
        column: String,
        /// What is wrong.
        reason: String,
    },
    /// An operating-system error, with the path it concerns.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
}

/// Result alias used throughout gait-core.
pub type Result<T> = std::result::Result<T, GaitError>;

impl GaitError {
    /// Shorthand for [`GaitError::InvalidArgument`].
    pub fn invalid_argument(name: impl Into<String>, reason: impl Into<String>) -> Self {
        Self::InvalidArgument {
            name: name.into(),
            reason: reason.into(),
        }
    }
    /// Shorthand for [`GaitError::InvalidParameter`].
    pub fn invalid_parameter(name: impl Into<String>, reason: impl Into<String>) -> Self {
        Self::InvalidParameter {
            name: name.into(),
            reason: reason.into(),
        }
    }
}
