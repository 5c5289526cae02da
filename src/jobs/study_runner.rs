//! Runs a planned study on the local compute threads: one task per design point (the model,
//! its aeroelastic set-up and trims are shared by that point's analyses), then evaluates the
//! sensitivities and verdicts from the peaks of the monitored quantities (the wing root bending
//! moment by default), read from each run's [`RunResult`] as the service reads its stored ones.

use std::collections::BTreeMap;
use std::time::Instant;

use serde::Serialize;

use super::local_pool::run_parallel;
use super::run_failure::RunFailure;
use crate::analysis::{
    AeroelasticModel, FlightPoint, GustRunOptions, MissingPeaks, RunResult, STANDARD_GRAVITY,
    StationResult, TipResult, VlmCache, gust_response, peaks_of, trim,
};
use crate::kinematics::Kinematics;
use crate::store::FailureKind;
use crate::study::{Monitor, PeakPair, PeaksError, StudyPlan, StudyResults, evaluate_monitored};

/// One analysis that could not be completed, with the kind of failure and its stated reason.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AnalysisFailure {
    pub analysis: usize,
    pub design_point: usize,
    pub kind: FailureKind,
    pub reason: String,
}

/// The outcome of running a study.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StudyRun {
    /// The station or tip of the headline monitored quantity.
    pub station: String,
    /// The monitored quantities, the headline first.
    pub monitors: Vec<Monitor>,
    /// Peaks of every analysis that completed, one pair per monitored quantity.
    pub peaks: BTreeMap<usize, Vec<PeakPair>>,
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

/// Runs every unique analysis of `plan` on `threads` threads; `progress(done, total)` counts
/// design points.
pub fn run_study(plan: &StudyPlan, threads: usize, progress: impl FnMut(usize, usize)) -> StudyRun {
    let start = Instant::now();
    let tasks: Vec<usize> = (0..plan.design_points.len()).collect();
    // Design points that move no lifting surface share one vortex-lattice solution.
    let vlm = VlmCache::default();
    let outcomes = run_parallel(
        &tasks,
        threads,
        |&dp| run_design_point(plan, dp, &vlm),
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
                Err(failure) => failures.push(AnalysisFailure {
                    analysis,
                    design_point: plan.analyses[analysis].design_point,
                    kind: failure.kind(),
                    reason: failure.to_string(),
                }),
            }
        }
    }
    StudyRun {
        station: plan
            .monitors
            .first()
            .map(|m| m.location().to_string())
            .unwrap_or_default(),
        monitors: plan.monitors.clone(),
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
    Ok(evaluate_monitored(plan, &run.peaks)?)
}

/// All analyses of one design point: (analysis index, peaks of every monitored quantity or the
/// reason it failed).
fn run_design_point(
    plan: &StudyPlan,
    dp: usize,
    vlm: &VlmCache,
) -> Vec<(usize, Result<Vec<PeakPair>, RunFailure>)> {
    let mine: Vec<usize> = (0..plan.analyses.len())
        .filter(|&a| plan.analyses[a].design_point == dp)
        .collect();
    let fail_all = |failure: RunFailure| {
        mine.iter()
            .map(|&a| (a, Err(failure.clone())))
            .collect::<Vec<_>>()
    };
    let model = match plan.models[dp].clone().validate() {
        Ok(m) => m,
        Err(e) => return fail_all(e.into()),
    };
    let o = &plan.options;
    let f = &plan.flight;
    let flight = FlightPoint {
        density: f.density,
        airspeed: f.airspeed,
        load_factor: f.load_factor,
        gravity: STANDARD_GRAVITY,
    };
    let pg = match f.prandtl_glauert() {
        Ok(pg) => pg,
        Err(e) => return fail_all(e.into()),
    };
    let system = match AeroelasticModel::compressible(
        &model,
        flight,
        o.damping_ratio,
        o.vlm_correction,
        pg,
        Some(vlm),
    ) {
        Ok(s) => s,
        Err(e) => return fail_all(e.into()),
    };
    let trim_options = match plan.trim.options(system.aero.strips().controls()) {
        Ok(o) => o,
        Err(e) => return fail_all(e.into()),
    };
    let trims: Vec<Result<_, RunFailure>> = [Kinematics::Linear, Kinematics::Nonlinear]
        .iter()
        .map(|&kinematics| {
            trim(&system, kinematics, &trim_options)
                .map_err(|source| RunFailure::Trim { kinematics, source })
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
            let kinematics = planned.kinematics;
            let result = (|| -> Result<Vec<PeakPair>, RunFailure> {
                let t = trims[usize::from(kinematics == Kinematics::Nonlinear)]
                    .as_ref()
                    .map_err(Clone::clone)?;
                let encounter = plan.gusts[planned.gust].spec.encounter(f.airspeed)?;
                let r = gust_response(&model, &system, t, encounter, &options)
                    .map_err(|source| RunFailure::Response { kinematics, source })?;
                let result = RunResult::new(&t.report, &r);
                Ok(monitored_peaks(
                    &result.stations,
                    &result.tips,
                    &plan.monitors,
                )?)
            })();
            (a, result)
        })
        .collect()
}

/// The peaks of every monitored quantity among one run's station and tip results.
pub(crate) fn monitored_peaks(
    stations: &[StationResult],
    tips: &[TipResult],
    monitors: &[Monitor],
) -> Result<Vec<PeakPair>, MissingPeaks> {
    monitors
        .iter()
        .map(|m| {
            peaks_of(stations, tips, m.location(), m.quantity).map(|p| PeakPair {
                max: p.max,
                min: p.min,
            })
        })
        .collect()
}
