//! Why a run produced no result: the solver's own error, kept typed from the analysis through
//! the worker to the store, which keeps its [`FailureKind`] beside its text (`runs.error_kind`).

use std::sync::Arc;

use super::run_spec::{EncodeError, kinematics_name};
use crate::analysis::{
    AeroelasticError, AnalysisError, CompressibilityError, FailureReason, GustError, GustRunError,
    MissingPeaks, NonlinearError, TrimError,
};
use crate::kinematics::Kinematics;
use crate::model::ModelError;
use crate::store::{FailureKind, HistoryCodecError, StoreError};

/// A failed run; its text is the reason users read.
#[derive(Debug, Clone, thiserror::Error)]
pub enum RunFailure {
    #[error("model: {0}")]
    Model(#[from] ModelError),
    #[error("aeroelastic model: {0}")]
    Aeroelastic(#[from] AeroelasticError),
    /// A flight point past the compressibility model's Mach limit.
    #[error("flight: {0}")]
    Flight(#[from] CompressibilityError),
    /// The trim options of the request (an unknown pitch control).
    #[error(transparent)]
    TrimOptions(#[from] AnalysisError),
    #[error("trim ({}): {source}", kinematics_name(*.kinematics))]
    Trim {
        kinematics: Kinematics,
        source: TrimError,
    },
    #[error("gust: {0}")]
    Gust(#[from] GustError),
    #[error("gust response ({}): {source}", kinematics_name(*.kinematics))]
    Response {
        kinematics: Kinematics,
        source: GustRunError,
    },
    /// A monitored quantity the run's result does not hold.
    #[error(transparent)]
    Peaks(#[from] MissingPeaks),
    #[error("model document {0} is missing")]
    MissingDocument(String),
    #[error("loading the model: {0}")]
    Store(Arc<StoreError>),
    #[error("unreadable run specification: {0}")]
    Spec(Arc<serde_json::Error>),
    #[error("the result could not be encoded: {0}")]
    Encoding(String),
    /// A panic in the solver: a bug, reported as such.
    #[error("internal error: the solver panicked ({0}); please report it")]
    Panicked(String),
}

impl From<StoreError> for RunFailure {
    fn from(e: StoreError) -> RunFailure {
        RunFailure::Store(Arc::new(e))
    }
}

impl From<serde_json::Error> for RunFailure {
    fn from(e: serde_json::Error) -> RunFailure {
        RunFailure::Spec(Arc::new(e))
    }
}

impl From<EncodeError> for RunFailure {
    fn from(e: EncodeError) -> RunFailure {
        RunFailure::Encoding(e.to_string())
    }
}

impl From<HistoryCodecError> for RunFailure {
    fn from(e: HistoryCodecError) -> RunFailure {
        RunFailure::Encoding(e.to_string())
    }
}

impl RunFailure {
    /// What made the run fail, as stored and reported beside the reason.
    pub fn kind(&self) -> FailureKind {
        match self {
            RunFailure::Model(_)
            | RunFailure::Aeroelastic(_)
            | RunFailure::TrimOptions(_)
            | RunFailure::Gust(_)
            | RunFailure::Peaks(_) => FailureKind::InvalidInput,
            RunFailure::Flight(_) => FailureKind::BeyondValidity,
            RunFailure::Trim { source, .. } => trim_kind(source),
            RunFailure::Response { source, .. } => response_kind(source),
            RunFailure::MissingDocument(_) | RunFailure::Store(_) => FailureKind::Store,
            RunFailure::Spec(_) | RunFailure::Encoding(_) | RunFailure::Panicked(_) => {
                FailureKind::Internal
            }
        }
    }
}

fn trim_kind(e: &TrimError) -> FailureKind {
    match e {
        TrimError::NoTrimVariable | TrimError::PitchControlOutOfRange { .. } => {
            FailureKind::InvalidInput
        }
        TrimError::NotConverged { .. }
        | TrimError::Singular(_)
        | TrimError::AttitudeNotSettled { .. } => FailureKind::NotConverged,
        TrimError::NoEquilibrium { .. } | TrimError::Aero(_) => FailureKind::Diverged,
        TrimError::BeyondAttachedFlow { .. } => FailureKind::BeyondValidity,
    }
}

fn response_kind(e: &GustRunError) -> FailureKind {
    match e {
        // A validity note says the response left the attached flow the strips hold for.
        GustRunError::Integration {
            source,
            validity: "",
            ..
        } => step_kind(source),
        GustRunError::Integration { .. } => FailureKind::BeyondValidity,
        GustRunError::Aero { .. } => FailureKind::Diverged,
        GustRunError::Unstable { .. } => FailureKind::Unstable,
        GustRunError::NoStations | GustRunError::Options(_) => FailureKind::InvalidInput,
    }
}

fn step_kind(e: &NonlinearError) -> FailureKind {
    match e.reason {
        FailureReason::MaxIterations | FailureReason::SingularTangent => FailureKind::NotConverged,
        FailureReason::NotFinite => FailureKind::Diverged,
    }
}

/// The text of a panic's payload (a `&str` or `String` message; empty otherwise).
pub fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::Reached;

    /// A dynamic step failure says at what time; its kind follows its reason.
    #[test]
    fn a_dynamic_failure_names_its_time_and_kind() {
        let f = RunFailure::Response {
            kinematics: Kinematics::Nonlinear,
            source: GustRunError::Integration {
                time: 0.2525,
                source: NonlinearError {
                    reason: FailureReason::NotFinite,
                    reached: Reached::Time(0.2525),
                },
                incidence_deg: 3.0,
                validity: "",
            },
        };
        let text = f.to_string();
        assert!(
            text.starts_with("gust response (nonlinear): time integration failed at t = 0.2525 s"),
            "{text}"
        );
        assert!(
            text.contains("(NotFinite) after its last converged instant t = 0.2525 s"),
            "{text}"
        );
        assert!(!text.contains("load factor"), "{text}");
        assert_eq!(f.kind(), FailureKind::Diverged);
    }

    #[test]
    fn kinds_of_trim_and_response_failures() {
        let trim = |source| RunFailure::Trim {
            kinematics: Kinematics::Linear,
            source,
        };
        assert_eq!(
            trim(TrimError::NoTrimVariable).kind(),
            FailureKind::InvalidInput
        );
        assert_eq!(
            trim(TrimError::BeyondAttachedFlow {
                incidence_deg: 20.0,
                limit_deg: 15.0
            })
            .kind(),
            FailureKind::BeyondValidity
        );
        let unstable = RunFailure::Response {
            kinematics: Kinematics::Linear,
            source: GustRunError::Unstable {
                time: 1.0,
                growth: 3.0,
                station: "root".into(),
            },
        };
        assert_eq!(unstable.kind(), FailureKind::Unstable);
        assert_eq!(
            RunFailure::Panicked("index out of bounds".into()).to_string(),
            "internal error: the solver panicked (index out of bounds); please report it"
        );
    }
}
