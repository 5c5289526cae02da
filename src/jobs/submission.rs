//! Turning submitted documents into stored work: a model upload into its canonical form and
//! summary, an analysis request or a study definition into the runs to enqueue. CPU-bound (a
//! study plan applies and validates every design point's deltas): call it off the async
//! threads.

use std::collections::BTreeMap;

use serde::Serialize;

use super::run_spec::{CanonicalModel, EncodeError, RunSpec, new_run};
use crate::analysis::{
    AnalysisRequest, KinematicsChoice, ModelSource, ModelSummary, SUMMARY_MODES,
};
use crate::kinematics::Kinematics;
use crate::model::{
    MALFORMED_JSON, ModelError, StickModel, ValidatedModel, ValidationIssue, read_document,
};
use crate::store::NewRun;
use crate::study::{KINEMATICS, StudyDefinition, StudyError, StudyPlan, plan};

/// Bounds on what one request may ask for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SubmissionLimits {
    pub max_nodes: usize,
    pub max_elements: usize,
    /// Most time steps of one run (duration / step).
    pub max_steps: usize,
    /// Most unique analyses of one study.
    pub max_study_runs: usize,
}

impl Default for SubmissionLimits {
    fn default() -> Self {
        SubmissionLimits {
            max_nodes: 5000,
            max_elements: 5000,
            max_steps: 100_000,
            max_study_runs: 5000,
        }
    }
}

/// A problem with a submission, located by JSON path: the one form in which the CLI and the
/// API report a rejected document.
#[derive(Debug, Clone, PartialEq, Serialize, thiserror::Error)]
pub enum SubmissionError {
    /// Not one JSON document, or not of the format (wrong type, missing or unknown field, wrong
    /// length): reading stops at this issue.
    #[error("{0}")]
    Document(ValidationIssue),
    /// The model does not parse or validate: every issue with its path.
    #[error("the model is invalid ({} issue(s))", .0.len())]
    Model(Vec<ValidationIssue>),
    /// A value beyond a service limit.
    #[error("{path}: {found} exceeds the limit {limit}")]
    TooLarge {
        path: String,
        limit: usize,
        found: usize,
    },
    /// Values the format admits but that cannot be used: all of them.
    #[error("{} invalid value(s); first: {}", .0.len(), .0.first().map(ToString::to_string).unwrap_or_default())]
    Invalid(Vec<ValidationIssue>),
    /// A document the service could not encode for storage: a fault of the code.
    #[error(transparent)]
    Encoding(#[from] EncodeError),
}

impl SubmissionError {
    fn from_study(e: StudyError) -> SubmissionError {
        match e {
            StudyError::Parse { issue } => SubmissionError::Document(issue),
            other => SubmissionError::Invalid(other.issues()),
        }
    }

    /// The machine-readable kind: `malformed_json` (not JSON), `invalid_document` (not of the
    /// format), `invalid_model`, `invalid_value` or `too_large`.
    pub fn code(&self) -> &'static str {
        match self {
            SubmissionError::Document(i) if i.code == MALFORMED_JSON => MALFORMED_JSON,
            SubmissionError::Document(_) => "invalid_document",
            SubmissionError::Model(_) => "invalid_model",
            SubmissionError::TooLarge { .. } => "too_large",
            SubmissionError::Invalid(_) => "invalid_value",
            SubmissionError::Encoding(_) => "internal",
        }
    }

    /// Every issue, in the order found.
    pub fn issues(&self) -> Vec<ValidationIssue> {
        match self {
            SubmissionError::Document(i) => vec![i.clone()],
            SubmissionError::Model(v) | SubmissionError::Invalid(v) => v.clone(),
            SubmissionError::TooLarge { path, limit, found } => vec![ValidationIssue {
                path: path.clone(),
                code: "too_large",
                expected: format!("at most {limit}"),
                found: found.to_string(),
            }],
            SubmissionError::Encoding(_) => Vec::new(),
        }
    }

    /// The same error about a model found at `prefix` of the enclosing document (`$.model`).
    pub fn within(self, prefix: &str) -> SubmissionError {
        let under = |mut i: ValidationIssue| {
            i.path = format!("{prefix}{}", i.path.strip_prefix('$').unwrap_or(&i.path));
            i
        };
        match self {
            SubmissionError::Document(i) => SubmissionError::Document(under(i)),
            SubmissionError::Model(v) => SubmissionError::Model(v.into_iter().map(under).collect()),
            SubmissionError::Invalid(v) => {
                SubmissionError::Invalid(v.into_iter().map(under).collect())
            }
            SubmissionError::TooLarge { path, limit, found } => SubmissionError::TooLarge {
                path: format!("{prefix}{}", path.strip_prefix('$').unwrap_or(&path)),
                limit,
                found,
            },
            e @ SubmissionError::Encoding(_) => e,
        }
    }
}

/// Reads an analysis request (`flexloads/analysis/1`) and checks everything in it that needs no
/// model; the CLI and the API both start here.
pub fn read_analysis(bytes: &[u8]) -> Result<AnalysisRequest, SubmissionError> {
    let request: AnalysisRequest = read_document(bytes).map_err(SubmissionError::Document)?;
    let issues = request.issues();
    checked(request, issues, |r| &r.model)
}

/// Reads a study definition (`flexloads/study/1`) and checks everything in it that needs no
/// model; the CLI and the API both start here.
pub fn read_study(bytes: &[u8]) -> Result<StudyDefinition, SubmissionError> {
    let study: StudyDefinition = read_document(bytes).map_err(SubmissionError::Document)?;
    let issues = study.issues();
    checked(study, issues, |s| &s.model)
}

/// `document` if it has no `issues`; else all of them, with those of an inline model (which a
/// valid document has validated when its model is resolved).
fn checked<T>(
    document: T,
    mut issues: Vec<ValidationIssue>,
    model: impl Fn(&T) -> &ModelSource,
) -> Result<T, SubmissionError> {
    if issues.is_empty() {
        return Ok(document);
    }
    if let ModelSource::Inline(m) = model(&document)
        && let Err(e) = validate_inline(m.as_ref().clone())
    {
        issues.extend(e.issues());
    }
    Err(SubmissionError::Invalid(issues))
}

/// Validates a model given inline at `$.model` of a request (issues at `$.model…`).
pub fn validate_inline(model: StickModel) -> Result<ValidatedModel, SubmissionError> {
    model
        .validate()
        .map_err(|e| SubmissionError::Model(e.issues()).within("$.model"))
}

/// Plans `study` about its resolved baseline `model`: the errors that need the model (names,
/// deltas) in the same form as [`read_study`]'s.
pub fn plan_study(
    study: &StudyDefinition,
    model: &StickModel,
) -> Result<StudyPlan, SubmissionError> {
    plan(study, model).map_err(SubmissionError::from_study)
}

/// A model ready to store.
#[derive(Debug, Clone, PartialEq)]
pub struct UploadedModel {
    pub name: String,
    pub canonical: CanonicalModel,
    pub summary: ModelSummary,
}

fn check_size(model: &StickModel, limits: &SubmissionLimits) -> Result<(), SubmissionError> {
    let nodes: usize = model.components.iter().map(|c| c.nodes.len()).sum();
    let elements: usize = model.components.iter().map(|c| c.elements.len()).sum();
    if nodes > limits.max_nodes {
        return Err(SubmissionError::TooLarge {
            path: "$.components[*].nodes".into(),
            limit: limits.max_nodes,
            found: nodes,
        });
    }
    if elements > limits.max_elements {
        return Err(SubmissionError::TooLarge {
            path: "$.components[*].elements".into(),
            limit: limits.max_elements,
            found: elements,
        });
    }
    Ok(())
}

/// Parses, bounds and validates a model document, and computes its summary.
pub fn validate_upload(
    model: StickModel,
    limits: &SubmissionLimits,
) -> Result<(ValidatedModel, ModelSummary), SubmissionError> {
    check_size(&model, limits)?;
    let validated = model
        .validate()
        .map_err(|e: ModelError| SubmissionError::Model(e.issues()))?;
    let summary = ModelSummary::compute(&validated, SUMMARY_MODES).map_err(|e| {
        SubmissionError::Model(vec![ValidationIssue {
            path: "$".into(),
            code: "no_modes",
            expected: "a model whose structure can be assembled and its modes computed".into(),
            found: e.to_string(),
        }])
    })?;
    Ok((validated, summary))
}

/// The canonical form and summary of an uploaded model.
pub fn prepare_upload(
    model: StickModel,
    limits: &SubmissionLimits,
) -> Result<UploadedModel, SubmissionError> {
    let (validated, summary) = validate_upload(model, limits)?;
    Ok(UploadedModel {
        name: validated.model().name.clone(),
        canonical: CanonicalModel::of(validated.model())?,
        summary,
    })
}

fn check_steps(
    spec_duration: f64,
    step: f64,
    limits: &SubmissionLimits,
) -> Result<(), SubmissionError> {
    let steps = (spec_duration / step).ceil();
    // NaN (from a NaN duration) fails the comparison too.
    if steps.is_nan() || steps > limits.max_steps as f64 {
        return Err(SubmissionError::TooLarge {
            path: "$.options.duration".into(),
            limit: limits.max_steps,
            found: if steps.is_finite() {
                steps as usize
            } else {
                usize::MAX
            },
        });
    }
    Ok(())
}

/// The pitch trim variable a request names is one of `model`'s control variables.
pub fn check_pitch_control(
    request: &AnalysisRequest,
    model: &StickModel,
) -> Result<(), SubmissionError> {
    match crate::analysis::pitch_control_issue(&request.trim, model) {
        Some(issue) => Err(SubmissionError::Invalid(vec![issue])),
        None => Ok(()),
    }
}

/// The runs of an analysis request on the stored model with content hash `model_hash`.
pub fn analysis_runs(
    request: &AnalysisRequest,
    model_hash: &str,
    limits: &SubmissionLimits,
) -> Result<Vec<NewRun>, SubmissionError> {
    let issues = request.issues();
    if !issues.is_empty() {
        return Err(SubmissionError::Invalid(issues));
    }
    check_steps(request.options.duration, request.options.step, limits)?;
    request
        .gust
        .encounter(request.flight.airspeed)
        .map_err(|e| {
            SubmissionError::Invalid(vec![ValidationIssue {
                path: "$.gust".into(),
                code: "invalid_gust",
                expected: "a valid 1-cos gust".into(),
                found: e.to_string(),
            }])
        })?;
    let kinds: &[Kinematics] = match request.kinematics {
        KinematicsChoice::Linear => &[Kinematics::Linear],
        KinematicsChoice::Nonlinear => &[Kinematics::Nonlinear],
        KinematicsChoice::Both => &KINEMATICS,
    };
    kinds
        .iter()
        .map(|&kinematics| {
            new_run(
                model_hash,
                &RunSpec {
                    flight: request.flight,
                    gust: request.gust,
                    trim: request.trim.clone(),
                    options: request.options,
                    kinematics,
                },
            )
            .map_err(SubmissionError::from)
        })
        .collect()
}

/// A study expanded into stored work.
#[derive(Debug, Clone, PartialEq)]
pub struct PlannedStudy {
    /// Canonical models of the design points (baseline included).
    pub documents: Vec<CanonicalModel>,
    /// Analysis index of the plan and its run, in plan order.
    pub runs: Vec<(i64, NewRun)>,
    /// Analyses of the definition computed once for several design points.
    pub shared_in_plan: i64,
    /// Parameter names the study varies.
    pub parameters: Vec<String>,
}

/// Plans `study` about the stored baseline `model`.
pub fn study_runs(
    study: &StudyDefinition,
    model: &StickModel,
    limits: &SubmissionLimits,
) -> Result<PlannedStudy, SubmissionError> {
    let planned = plan_study(study, model)?;
    check_steps(study.options.duration, study.options.step, limits)?;
    if planned.analyses.len() > limits.max_study_runs {
        return Err(SubmissionError::TooLarge {
            path: "$.parameters".into(),
            limit: limits.max_study_runs,
            found: planned.analyses.len(),
        });
    }
    let documents: Vec<CanonicalModel> = planned
        .models
        .iter()
        .map(CanonicalModel::of)
        .collect::<Result<_, _>>()?;
    let runs = planned
        .analyses
        .iter()
        .enumerate()
        .map(|(i, a)| {
            let spec = RunSpec {
                flight: planned.flight,
                gust: planned.gusts[a.gust].spec,
                trim: planned.trim.clone(),
                options: planned.options,
                kinematics: a.kinematics,
            };
            Ok((i as i64, new_run(&documents[a.design_point].hash, &spec)?))
        })
        .collect::<Result<_, SubmissionError>>()?;
    let names: BTreeMap<String, ()> = study
        .parameters
        .iter()
        .map(|p| (p.parameter.name().to_string(), ()))
        .collect();
    Ok(PlannedStudy {
        documents,
        runs,
        shared_in_plan: planned.shared_count as i64,
        parameters: names.into_keys().collect(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reference::gbj;

    #[test]
    fn model_size_limits_name_the_count() {
        let limits = SubmissionLimits {
            max_nodes: 10,
            ..SubmissionLimits::default()
        };
        match prepare_upload(gbj(1), &limits) {
            Err(SubmissionError::TooLarge { path, limit, found }) => {
                assert_eq!(path, "$.components[*].nodes");
                assert_eq!(limit, 10);
                assert!(found > 10);
            }
            other => panic!("expected TooLarge, got {other:?}"),
        }
        let limits = SubmissionLimits {
            max_elements: 3,
            ..SubmissionLimits::default()
        };
        assert!(matches!(
            prepare_upload(gbj(1), &limits),
            Err(SubmissionError::TooLarge { .. })
        ));
    }

    #[test]
    fn canonical_form_is_stable_and_identifies_the_content() {
        let limits = SubmissionLimits::default();
        let a = prepare_upload(gbj(1), &limits).expect("valid");
        let b = prepare_upload(gbj(1), &limits).expect("valid");
        assert_eq!(a.canonical, b.canonical);
        let c = prepare_upload(gbj(2), &limits).expect("valid");
        assert_ne!(a.canonical.hash, c.canonical.hash);
        // The canonical document is SI and re-validates to the same canonical form.
        let again = StickModel::from_json_str(&a.canonical.document).expect("parses");
        let d = prepare_upload(again, &limits).expect("valid");
        assert_eq!(d.canonical.hash, a.canonical.hash);
    }

    #[test]
    fn step_count_is_bounded() {
        let limits = SubmissionLimits::default();
        assert!(check_steps(1.5, 0.0025, &limits).is_ok());
        assert!(matches!(
            check_steps(1.5, 1e-9, &limits),
            Err(SubmissionError::TooLarge { .. })
        ));
        assert!(check_steps(f64::INFINITY, 0.0025, &limits).is_err());
    }
}
