//! Runs a planned study on the local compute threads: one task per design point (the model,
//! its aeroelastic set-up and trims are shared by that point's analyses), then evaluates the
//! sensitivities and verdicts from the peaks of the wing root bending moment.

use std::collections::BTreeMap;
use std::time::Instant;

use serde::Serialize;

use super::local_pool::run_parallel;
use crate::analysis::{
    AeroelasticModel, FlightPoint, GustRunOptions, STANDARD_GRAVITY, TrimOptions, VlmCache,
    gust_response, trim,
};
use crate::kinematics::Kinematics;
use crate::study::{PeakPair, PeaksError, StudyPlan, StudyResults, evaluate};

/// One analysis that could not be completed, with its stated reason.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AnalysisFailure {
    pub analysis: usize,
    pub design_point: usize,
    pub reason: String,
}

/// The outcome of running a study.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StudyRun {
    /// The monitoring station whose out-of-plane bending moment the study is about.
    pub station: String,
    /// Peaks of every analysis that completed.
    pub peaks: BTreeMap<usize, PeakPair>,
    pub failures: Vec<AnalysisFailure>,
    pub wall_time_s: f64,
    pub threads: usize,
}

/// Why a study produced no results.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StudyRunError {
    #[error("{} analyses failed; first: analysis {} (design point {}): {}", .0.len(), .0[0].analysis, .0[0].design_point, .0[0].reason)]
    Failed(Vec<AnalysisFailure>),
    #[error(transparent)]
    Peaks(#[from] PeaksError),
}

/// The wing-root station of a model: `wing_root_right` if present, else the first station whose
/// name starts with `wing_root`, else the first station.
pub(crate) fn root_station(names: &[String]) -> Option<String> {
    names
        .iter()
        .find(|n| *n == "wing_root_right")
        .or_else(|| names.iter().find(|n| n.starts_with("wing_root")))
        .or_else(|| names.first())
        .cloned()
}

/// Runs every unique analysis of `plan` on `threads` threads; `progress(done, total)` counts
/// design points.
pub fn run_study(plan: &StudyPlan, threads: usize, progress: impl FnMut(usize, usize)) -> StudyRun {
    let start = Instant::now();
    let tasks: Vec<usize> = (0..plan.design_points.len()).collect();
    let station_name = plan
        .models
        .first()
        .and_then(|m| {
            root_station(
                &m.monitoring_stations
                    .iter()
                    .map(|s| s.name.clone())
                    .collect::<Vec<_>>(),
            )
        })
        .unwrap_or_else(|| "wing_root_right".into());
    // Design points that move no lifting surface share one vortex-lattice solution.
    let vlm = VlmCache::default();
    let outcomes = run_parallel(
        &tasks,
        threads,
        |&dp| run_design_point(plan, dp, &station_name, &vlm),
        progress,
    );
    let mut peaks = BTreeMap::new();
    let mut failures = Vec::new();
    for outcome in outcomes {
        for (analysis, result) in outcome {
            match result {
                Ok(p) => {
                    peaks.insert(analysis, p);
                }
                Err(reason) => failures.push(AnalysisFailure {
                    analysis,
                    design_point: plan.analyses[analysis].design_point,
                    reason,
                }),
            }
        }
    }
    StudyRun {
        station: station_name,
        peaks,
        failures,
        wall_time_s: start.elapsed().as_secs_f64(),
        threads,
    }
}

/// Sensitivities and verdicts of a completed run.
pub fn study_results(plan: &StudyPlan, run: &StudyRun) -> Result<StudyResults, StudyRunError> {
    if !run.failures.is_empty() {
        return Err(StudyRunError::Failed(run.failures.clone()));
    }
    Ok(evaluate(plan, &run.peaks)?)
}

/// All analyses of one design point: (analysis index, peaks or the reason it failed).
fn run_design_point(
    plan: &StudyPlan,
    dp: usize,
    station: &str,
    vlm: &VlmCache,
) -> Vec<(usize, Result<PeakPair, String>)> {
    let mine: Vec<usize> = (0..plan.analyses.len())
        .filter(|&a| plan.analyses[a].design_point == dp)
        .collect();
    let fail_all = |reason: String| {
        mine.iter()
            .map(|&a| (a, Err(reason.clone())))
            .collect::<Vec<_>>()
    };
    let model = match plan.models[dp].clone().validate() {
        Ok(m) => m,
        Err(e) => return fail_all(format!("model: {e}")),
    };
    let o = &plan.options;
    let f = &plan.flight;
    let flight = FlightPoint {
        density: f.density,
        airspeed: f.airspeed,
        load_factor: f.load_factor,
        gravity: STANDARD_GRAVITY,
    };
    let system = match AeroelasticModel::with_vlm_cache(
        &model,
        flight,
        o.damping_ratio,
        o.vlm_correction,
        vlm,
    ) {
        Ok(s) => s,
        Err(e) => return fail_all(format!("aeroelastic model: {e}")),
    };
    let trims: Vec<Result<_, String>> = [Kinematics::Linear, Kinematics::Nonlinear]
        .iter()
        .map(|&k| {
            trim(&system, k, &TrimOptions::default()).map_err(|e| format!("trim ({k:?}): {e}"))
        })
        .collect();
    let options = GustRunOptions {
        step: o.step,
        duration: o.duration,
        spectral_radius: o.spectral_radius,
        ..GustRunOptions::default()
    };
    mine.iter()
        .map(|&a| {
            let planned = &plan.analyses[a];
            let result = (|| -> Result<PeakPair, String> {
                let t = trims[usize::from(planned.kinematics == Kinematics::Nonlinear)]
                    .as_ref()
                    .map_err(|e| e.clone())?;
                let encounter = plan.gusts[planned.gust]
                    .spec
                    .encounter(f.airspeed)
                    .map_err(|e| format!("gust: {e}"))?;
                let r = gust_response(&model, &system, t, encounter, &options)
                    .map_err(|e| format!("{:?}: {e}", planned.kinematics))?;
                let p = r
                    .peaks
                    .iter()
                    .find(|p| p.name == station)
                    .ok_or_else(|| format!("no monitoring station {station}"))?;
                Ok(PeakPair {
                    max: p.max.value,
                    min: p.min.value,
                })
            })();
            (a, result)
        })
        .collect()
}
