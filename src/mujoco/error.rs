//! Errors of the safe MuJoCo layer. Every message says what failed and, where
//! it can, what to do about it.

use std::path::PathBuf;

/// Anything that can go wrong between us and MuJoCo.
#[derive(Debug, Clone, thiserror::Error, PartialEq)]
pub enum MjError {
    /// `mj_loadXML` refused the model; `reason` is MuJoCo's own text.
    #[error("cannot load MuJoCo model {file}: {reason}", file = .file.display())]
    Load { file: PathBuf, reason: String },

    /// A name → id lookup found nothing.
    #[error("no {kind} named '{name}' in model {model}")]
    NameNotFound {
        kind: &'static str,
        name: String,
        model: String,
    },

    /// `mju_error` fired inside a MuJoCo call; the call was abandoned.
    #[error("MuJoCo error in {call}: {message}")]
    Engine { call: &'static str, message: String },

    /// MuJoCo raised a warning while simulating (the rollout is not
    /// trustworthy); a bad number in qpos/qvel/qacc means it diverged.
    #[error("{}MuJoCo warning '{warning}' at sim time {time:.4} s (info {info}) in {call}", if warning.starts_with("bad number") { "the simulation diverged: " } else { "" })]
    Warning {
        call: &'static str,
        warning: &'static str,
        time: f64,
        info: i32,
    },

    /// The Data saw an error earlier and must be reset before further use.
    #[error("MuJoCo data is unusable after an earlier error; reset it or restore a saved state")]
    Poisoned,

    /// The linked library is not the MuJoCo we were built for.
    #[error("spamplan needs MuJoCo 2.2.x, but the linked libmujoco is {found}; install Debian's libmujoco-dev 2.2.2")]
    Version { found: String },

    /// An argument was out of range before it ever reached MuJoCo.
    #[error("invalid argument: {0}")]
    InvalidArgument(String),
}

pub type MjResult<T> = Result<T, MjError>;
