//! The one error type of the core. The Python binding maps `InvalidParameter` to ValueError and
//! `Diverged` to a dedicated exception, so both name what went wrong.

use std::fmt;

#[derive(Debug, Clone, PartialEq)]
pub enum Error {
    /// Input refused before any step: `name` is the parameter as the user spells it.
    InvalidParameter { name: String, message: String },
    /// The state became non-physical during a step; the records up to that step are kept.
    Diverged { step: u64, time: f64, particle: usize, reason: String },
    /// The GPU path failed (out of memory, lost device); the fluid falls back to the CPU path.
    Device { message: String },
}

impl Error {
    pub fn invalid(name: &str, message: impl Into<String>) -> Self {
        Error::InvalidParameter { name: name.to_string(), message: message.into() }
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::InvalidParameter { name, message } => write!(f, "{name}: {message}"),
            Error::Diverged { step, time, particle, reason } => write!(
                f,
                "diverged at step {step} (t = {time:.6e} s), particle {particle}: {reason}; \
                 likely causes: a time step too close to the critical one, a stiffness far too high \
                 for the mass, or large overlaps at creation"
            ),
            Error::Device { message } => write!(f, "GPU: {message}"),
        }
    }
}

impl std::error::Error for Error {}
