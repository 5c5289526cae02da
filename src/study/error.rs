//! Why a list of design deltas cannot be applied: every error names the delta's index.

use serde::Serialize;

use crate::model::ValidationIssue;

/// A delta that cannot be applied, or whose result is not a valid stick model.
#[derive(Debug, Clone, PartialEq, Serialize, thiserror::Error)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum DeltaError {
    /// The model the deltas were to act on does not validate.
    #[error("the baseline model is invalid ({} issue(s)); first: {}", .issues.len(), first(.issues))]
    BaselineInvalid { issues: Vec<ValidationIssue> },
    /// A component name that the model does not have.
    #[error("delta {delta}: unknown component \"{name}\"")]
    UnknownComponent { delta: usize, name: String },
    /// A component named twice in one delta.
    #[error("delta {delta}: component \"{name}\" named more than once")]
    DuplicateComponent { delta: usize, name: String },
    /// A lumped-mass id the component does not have.
    #[error("delta {delta}: component \"{component}\" has no lumped mass \"{mass}\"")]
    UnknownMass {
        delta: usize,
        component: String,
        mass: String,
    },
    /// The delta selects nothing to act on (no components, or no beam elements).
    #[error("delta {delta}: nothing to act on: {what}")]
    EmptySelection { delta: usize, what: String },
    /// A section property that none of the selected elements has (optional shear stiffness).
    #[error("delta {delta}: no selected element has a {property}")]
    PropertyAbsent {
        delta: usize,
        property: &'static str,
    },
    /// A value outside its admissible range (non-finite, non-positive factor, Î₁₁ ∉ (0, 1.5]).
    #[error("delta {delta}: {field} = {value}, expected {expected}")]
    InvalidValue {
        delta: usize,
        field: &'static str,
        value: f64,
        expected: &'static str,
    },
    /// No thin-walled box reproduces the element's (EA, EI1, EI2).
    #[error("delta {delta}: no equivalent box fits element \"{element}\" of \"{component}\"")]
    NoEquivalentBox {
        delta: usize,
        component: String,
        element: String,
    },
    /// The box-height ratio for the requested Î₁₁ could not be found to the required accuracy.
    #[error("delta {delta}: no box height ratio gives Î₁₁ = {requested} (best {achieved})")]
    StiffnessNotReached {
        delta: usize,
        requested: f64,
        achieved: f64,
    },
    /// A component a geometric delta needs to be a lifting surface has none.
    #[error(
        "delta {delta}: component \"{name}\" has no lifting surface; {delta_kind} acts on lifting surfaces"
    )]
    NotALiftingSurface {
        delta: usize,
        /// Index of the name in the delta's `components`.
        index: usize,
        name: String,
        delta_kind: &'static str,
    },
    /// A component whose root-to-tip line is not sideways, so it has no right or left side that
    /// gives the sense of a sweep or dihedral change (e.g. a vertical tail).
    #[error(
        "delta {delta}: component \"{name}\" {found}; {delta_kind} needs a surface spanning sideways (root-to-tip line within 60° of the y axis)"
    )]
    NotSideways {
        delta: usize,
        index: usize,
        name: String,
        delta_kind: &'static str,
        found: String,
    },
    /// A component that cannot be made rigid on one master node.
    #[error("delta {delta}: component \"{name}\" cannot be made rigid: {reason}")]
    CannotBeRigid {
        delta: usize,
        index: usize,
        name: String,
        reason: String,
    },
    /// Applying the delta produced a model that fails validation.
    #[error("delta {delta} makes the model invalid ({} issue(s)); first: {}", .issues.len(), first(.issues))]
    MakesModelInvalid {
        delta: usize,
        issues: Vec<ValidationIssue>,
    },
}

fn first(issues: &[ValidationIssue]) -> String {
    issues
        .first()
        .map_or_else(|| "none".to_string(), |i| i.to_string())
}

impl DeltaError {
    /// Index of the offending delta in the list given to [`super::apply`]; `None` for the
    /// baseline.
    pub fn delta(&self) -> Option<usize> {
        match self {
            DeltaError::BaselineInvalid { .. } => None,
            DeltaError::UnknownComponent { delta, .. }
            | DeltaError::DuplicateComponent { delta, .. }
            | DeltaError::UnknownMass { delta, .. }
            | DeltaError::EmptySelection { delta, .. }
            | DeltaError::PropertyAbsent { delta, .. }
            | DeltaError::InvalidValue { delta, .. }
            | DeltaError::NoEquivalentBox { delta, .. }
            | DeltaError::StiffnessNotReached { delta, .. }
            | DeltaError::NotALiftingSurface { delta, .. }
            | DeltaError::NotSideways { delta, .. }
            | DeltaError::CannotBeRigid { delta, .. }
            | DeltaError::MakesModelInvalid { delta, .. } => Some(*delta),
        }
    }

    /// JSON path of the offending delta inside a document whose delta list is at `list`, down
    /// to its field where one is to blame: `path("$.deltas")` → `$.deltas[2]`,
    /// `$.deltas[2].factor`, `$.deltas[0].components[1]`.
    pub fn path(&self, list: &str) -> Option<String> {
        let field = match self {
            DeltaError::InvalidValue { field, .. } => format!(".{field}"),
            DeltaError::NotALiftingSurface { index, .. }
            | DeltaError::NotSideways { index, .. }
            | DeltaError::CannotBeRigid { index, .. } => format!(".components[{index}]"),
            _ => String::new(),
        };
        self.delta().map(|i| format!("{list}[{i}]{field}"))
    }
}

/// Why a study cannot be planned. Every variant names the JSON path of the offending value.
#[derive(Debug, Clone, PartialEq, Serialize, thiserror::Error)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum StudyError {
    /// Not one JSON document, or not of the format (reading stops at the first such issue).
    #[error("{issue}")]
    Parse { issue: ValidationIssue },
    /// Values the format admits but a study cannot use: all of them, each with its path.
    #[error("{} issue(s); first: {}", .issues.len(), first(.issues))]
    Invalid { issues: Vec<ValidationIssue> },
    /// A design delta could not be applied at a design value.
    #[error("{path}: at value {value}: {source}")]
    Delta {
        path: String,
        value: f64,
        source: DeltaError,
    },
    /// Two different analyses got the same content key (FNV-1a-64 collision).
    #[error("{path}: content key {key} of two different analyses")]
    KeyCollision { path: String, key: String },
}

impl StudyError {
    /// JSON path of the (first) offending value.
    pub fn path(&self) -> &str {
        match self {
            StudyError::Parse { issue } => &issue.path,
            StudyError::Invalid { issues } => issues.first().map_or("$", |i| i.path.as_str()),
            StudyError::Delta { path, .. } | StudyError::KeyCollision { path, .. } => path,
        }
    }

    /// The error as issues with codes, the form the CLI and the API report.
    pub fn issues(&self) -> Vec<ValidationIssue> {
        match self {
            StudyError::Parse { issue } => vec![issue.clone()],
            StudyError::Invalid { issues } => issues.clone(),
            StudyError::Delta {
                path,
                value,
                source,
            } => match source {
                DeltaError::BaselineInvalid { issues }
                | DeltaError::MakesModelInvalid { issues, .. } => issues
                    .iter()
                    .map(|i| ValidationIssue {
                        path: path.clone(),
                        code: "delta_makes_model_invalid",
                        expected: "deltas that leave a valid model at every grid value".into(),
                        found: format!("at x = {value}: {i}"),
                    })
                    .collect(),
                other => vec![ValidationIssue {
                    path: path.clone(),
                    code: "invalid_delta",
                    expected: "deltas that can be applied at every grid value".into(),
                    found: format!("at x = {value}: {other}"),
                }],
            },
            StudyError::KeyCollision { path, key } => vec![ValidationIssue {
                path: path.clone(),
                code: "key_collision",
                expected: "analyses with distinct content keys".into(),
                found: format!("content key {key} of two different analyses"),
            }],
        }
    }
}

/// One issue as a study error.
pub(super) fn invalid(
    path: impl Into<String>,
    code: &'static str,
    found: impl ToString,
    expected: &str,
) -> StudyError {
    StudyError::Invalid {
        issues: vec![ValidationIssue {
            path: path.into(),
            code,
            expected: expected.into(),
            found: found.to_string(),
        }],
    }
}
