//! The last step of a study run through the queue: when every run has finished, the plan is
//! expanded again from the stored definition and baseline (deterministic, so analysis indices
//! match the ones enqueued) and the peaks of each monitored quantity become sensitivities,
//! errors and verdicts. Stored results are read leniently ([`RunPeaks`]): those stored before a
//! field existed still serve every quantity they hold.

use std::collections::BTreeMap;

use super::run_spec::study_provenance;
use super::study_runner::monitored_peaks;
use crate::analysis::RunPeaks;
use crate::model::StickModel;
use crate::store::{RunStatus, StudyRunState, sha256_hex};
use crate::study::{StudyDefinition, StudyResults, evaluate_monitored, plan};

/// How a study ended.
#[derive(Debug, Clone, PartialEq)]
pub enum StudyOutcome {
    Completed {
        /// The station or tip of the headline monitored quantity.
        station: String,
        results: Box<StudyResults>,
    },
    /// With the stated reason (failed runs, or peaks that cannot be evaluated).
    Failed(String),
}

/// Evaluates a study whose runs have all finished.
pub fn finish_study(definition: &str, baseline: &str, runs: &[StudyRunState]) -> StudyOutcome {
    let failed: Vec<&StudyRunState> = runs
        .iter()
        .filter(|r| r.status != RunStatus::Done)
        .collect();
    if let Some(first) = failed.first() {
        return StudyOutcome::Failed(format!(
            "{} of {} runs did not complete; first: run {} (analysis {}): {}",
            failed.len(),
            runs.len(),
            first.run_id,
            first.analysis_index,
            first.error.as_deref().unwrap_or(first.status.as_str())
        ));
    }
    let study = match StudyDefinition::from_json(definition) {
        Ok(s) => s,
        Err(e) => return StudyOutcome::Failed(format!("stored definition: {e}")),
    };
    let model = match StickModel::from_json_str(baseline) {
        Ok(m) => m,
        Err(e) => return StudyOutcome::Failed(format!("stored baseline model: {e}")),
    };
    let planned = match plan(&study, &model) {
        Ok(p) => p,
        Err(e) => return StudyOutcome::Failed(format!("plan: {e}")),
    };
    let station = planned
        .monitors
        .first()
        .map(|m| m.location().to_string())
        .unwrap_or_default();
    let mut peaks = BTreeMap::new();
    for r in runs {
        let parsed: Result<RunPeaks, _> = serde_json::from_str(r.result.as_deref().unwrap_or(""));
        let Ok(result) = parsed else {
            return StudyOutcome::Failed(format!("run {}: unreadable result", r.run_id));
        };
        let pairs = match monitored_peaks(&result.stations, &result.tips, &planned.monitors) {
            Ok(p) => p,
            Err(e) => return StudyOutcome::Failed(format!("run {}: {e}", r.run_id)),
        };
        let Ok(index) = usize::try_from(r.analysis_index) else {
            return StudyOutcome::Failed(format!("run {}: bad analysis index", r.run_id));
        };
        peaks.insert(index, pairs);
    }
    if peaks.len() != planned.analyses.len() {
        return StudyOutcome::Failed(format!(
            "the study has {} runs but its plan {} analyses (was the code version changed?)",
            peaks.len(),
            planned.analyses.len()
        ));
    }
    let inputs = match study_provenance(&study, &sha256_hex(baseline.as_bytes())) {
        Ok(p) => p,
        Err(e) => return StudyOutcome::Failed(e.to_string()),
    };
    match evaluate_monitored(&planned, &peaks) {
        Ok(mut results) => {
            results.inputs = Some(inputs);
            StudyOutcome::Completed {
                station,
                results: Box::new(results),
            }
        }
        Err(e) => StudyOutcome::Failed(format!("evaluation: {e}")),
    }
}
