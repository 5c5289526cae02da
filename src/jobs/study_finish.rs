//! The last step of a study run through the queue: when every run has finished, the plan is
//! expanded again from the stored definition and baseline (deterministic, so analysis indices
//! match the ones enqueued) and the peaks become sensitivities, errors and verdicts.

use std::collections::BTreeMap;

use serde::Deserialize;

use super::study_runner::root_station;
use crate::model::StickModel;
use crate::store::{RunStatus, StudyRunState};
use crate::study::{PeakPair, StudyDefinition, StudyResults, evaluate, plan};

/// How a study ended.
#[derive(Debug, Clone, PartialEq)]
pub enum StudyOutcome {
    Completed {
        /// The wing-root station the sensitivities are about.
        station: String,
        results: StudyResults,
    },
    /// With the stated reason (failed runs, or peaks that cannot be evaluated).
    Failed(String),
}

/// The part of a stored run result the study needs.
#[derive(Debug, Deserialize)]
struct StoredResult {
    stations: Vec<StoredStation>,
}

#[derive(Debug, Deserialize)]
struct StoredStation {
    station: String,
    max: f64,
    min: f64,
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
    let names: Vec<String> = model
        .monitoring_stations
        .iter()
        .map(|s| s.name.clone())
        .collect();
    let Some(station) = root_station(&names) else {
        return StudyOutcome::Failed("the model has no monitoring station".into());
    };
    let mut peaks = BTreeMap::new();
    for r in runs {
        let parsed: Result<StoredResult, _> =
            serde_json::from_str(r.result.as_deref().unwrap_or(""));
        let Ok(result) = parsed else {
            return StudyOutcome::Failed(format!("run {}: unreadable result", r.run_id));
        };
        let Some(s) = result.stations.iter().find(|s| s.station == station) else {
            return StudyOutcome::Failed(format!("run {}: no station {station}", r.run_id));
        };
        let Ok(index) = usize::try_from(r.analysis_index) else {
            return StudyOutcome::Failed(format!("run {}: bad analysis index", r.run_id));
        };
        peaks.insert(
            index,
            PeakPair {
                max: s.max,
                min: s.min,
            },
        );
    }
    if peaks.len() != planned.analyses.len() {
        return StudyOutcome::Failed(format!(
            "the study has {} runs but its plan {} analyses (was the code version changed?)",
            peaks.len(),
            planned.analyses.len()
        ));
    }
    match evaluate(&planned, &peaks) {
        Ok(results) => StudyOutcome::Completed { station, results },
        Err(e) => StudyOutcome::Failed(format!("evaluation: {e}")),
    }
}
