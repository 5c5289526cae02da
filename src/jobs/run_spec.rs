//! What one queued run is: a canonical model (by content hash) under one flight condition,
//! gust, set of solver options and kinematics. The run key is the SHA-256 of the code version, the model's content hash and the specification, so identical analyses are
//! computed once (the hash stands for the model: no second serialisation of it per analysis).

use serde::{Deserialize, Serialize};

use crate::analysis::{
    AnalysisOptions, AnalysisRequest, FlightSpec, GustSpec, ModelSource, Provenance, TrimSpec,
    code_version,
};
use crate::kinematics::Kinematics;
use crate::model::StickModel;
use crate::store::{NewRun, sha256_hex};
use crate::study::{CODE_VERSION, StudyDefinition};

/// The specification a worker reads from the queue (the model travels by hash).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunSpec {
    pub flight: FlightSpec,
    pub gust: GustSpec,
    /// Absent (the first control variable trims) in the runs of studies and requests that name
    /// none, so their run keys are those of the code before the field existed.
    #[serde(default, skip_serializing_if = "TrimSpec::is_default")]
    pub trim: TrimSpec,
    pub options: AnalysisOptions,
    pub kinematics: Kinematics,
}

/// A document of the crate's own types that serde_json could not encode. None can today (their
/// maps have text keys); one that could is named here rather than hashed as empty text.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, thiserror::Error)]
#[error("the {what} could not be encoded as JSON: {message}")]
pub struct EncodeError {
    pub what: &'static str,
    pub message: String,
}

/// Compact JSON text of `value`, the `what` of a failure.
fn json_text<T: Serialize>(what: &'static str, value: &T) -> Result<String, EncodeError> {
    serde_json::to_string(value).map_err(|e| EncodeError {
        what,
        message: e.to_string(),
    })
}

/// A model in canonical form: SI units, compact JSON, and its SHA-256.
#[derive(Debug, Clone, PartialEq)]
pub struct CanonicalModel {
    pub hash: String,
    pub document: String,
}

impl CanonicalModel {
    /// `model` must already be in SI (a validated or delta-applied model).
    pub fn of(model: &StickModel) -> Result<CanonicalModel, EncodeError> {
        let document = json_text("model", model)?;
        Ok(CanonicalModel {
            hash: sha256_hex(document.as_bytes()),
            document,
        })
    }
}

/// The queue row of `spec` on the model with content hash `model_hash`; its key is the SHA-256
/// of `code version|model hash|spec JSON`.
pub fn new_run(model_hash: &str, spec: &RunSpec) -> Result<NewRun, EncodeError> {
    let text = json_text("run specification", spec)?;
    Ok(NewRun {
        key: sha256_hex(format!("{CODE_VERSION}|{model_hash}|{text}").as_bytes()),
        model_hash: model_hash.to_string(),
        spec: text,
        kinematics: kinematics_name(spec.kinematics).to_string(),
    })
}

/// `linear` or `nonlinear`.
pub fn kinematics_name(k: Kinematics) -> &'static str {
    match k {
        Kinematics::Linear => "linear",
        Kinematics::Nonlinear => "nonlinear",
    }
}

/// What the result of run `spec` on the model `model_hash` was computed from: its run key.
pub fn run_provenance(model_hash: &str, spec: &RunSpec) -> Result<Provenance, EncodeError> {
    Ok(Provenance {
        code_version: code_version(),
        model_hash: model_hash.to_string(),
        request_hash: new_run(model_hash, spec)?.key,
    })
}

/// SHA-256 of a document with its model given by content hash, so that the same request reads
/// the same whether its model came inline, by path (CLI) or by stored id (API).
fn document_hash<T: Serialize>(document: &T) -> Result<String, EncodeError> {
    Ok(sha256_hex(json_text("document", document)?.as_bytes()))
}

/// What an analysis result was computed from (the CLI's `flexloads run`).
pub fn analysis_provenance(
    request: &AnalysisRequest,
    model_hash: &str,
) -> Result<Provenance, EncodeError> {
    let by_hash = AnalysisRequest {
        model: ModelSource::Path(model_hash.to_string()),
        ..request.clone()
    };
    provenance(&by_hash, model_hash)
}

/// What a study's results were computed from (the CLI and the service alike).
pub fn study_provenance(
    study: &StudyDefinition,
    model_hash: &str,
) -> Result<Provenance, EncodeError> {
    let by_hash = StudyDefinition {
        model: ModelSource::Path(model_hash.to_string()),
        ..study.clone()
    };
    provenance(&by_hash, model_hash)
}

/// A document that names its model by `model_hash`, hashed with the code version.
fn provenance(by_hash: &impl Serialize, model_hash: &str) -> Result<Provenance, EncodeError> {
    Ok(Provenance {
        code_version: code_version(),
        model_hash: model_hash.to_string(),
        request_hash: document_hash(by_hash)?,
    })
}
