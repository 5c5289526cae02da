//! The kind of a failed run, stored beside its reason (`runs.error_kind`) so that a client can
//! tell a model to fix from a flight point past the model's range or a fault of the service.

/// What made a run fail; the reason text says the rest.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FailureKind {
    /// The model, gust or options cannot be analysed as given.
    InvalidInput,
    /// An iteration (trim or time step) did not converge within its limits.
    NotConverged,
    /// The solution left every bounded state: no equilibrium, or non-finite numbers.
    Diverged,
    /// The response grows after the gust has passed: past a flutter or divergence speed.
    Unstable,
    /// The solution needs flow beyond the attached flow the strip theory holds for.
    BeyondValidity,
    /// The workers that ran it were lost while running it, again and again.
    WorkerLost,
    /// The service could not read what the run needs (its model document).
    Store,
    /// A fault of the code (a panic, an unencodable result): please report it.
    Internal,
    /// Stored before kinds were recorded, with a reason no kind could be read from.
    Unclassified,
}

impl FailureKind {
    pub const ALL: [FailureKind; 9] = [
        FailureKind::InvalidInput,
        FailureKind::NotConverged,
        FailureKind::Diverged,
        FailureKind::Unstable,
        FailureKind::BeyondValidity,
        FailureKind::WorkerLost,
        FailureKind::Store,
        FailureKind::Internal,
        FailureKind::Unclassified,
    ];

    pub fn as_str(self) -> &'static str {
        match self {
            FailureKind::InvalidInput => "invalid_input",
            FailureKind::NotConverged => "not_converged",
            FailureKind::Diverged => "diverged",
            FailureKind::Unstable => "unstable",
            FailureKind::BeyondValidity => "beyond_validity",
            FailureKind::WorkerLost => "worker_lost",
            FailureKind::Store => "store",
            FailureKind::Internal => "internal",
            FailureKind::Unclassified => "unclassified",
        }
    }

    pub fn parse(s: &str) -> Option<FailureKind> {
        FailureKind::ALL.into_iter().find(|k| k.as_str() == s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The stored word and the JSON word are one.
    #[test]
    fn stored_and_serialised_words_agree() {
        for k in FailureKind::ALL {
            assert_eq!(FailureKind::parse(k.as_str()), Some(k));
            assert_eq!(
                serde_json::to_value(k).ok(),
                Some(serde_json::Value::from(k.as_str()))
            );
        }
    }
}
