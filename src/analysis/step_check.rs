//! The time-step convergence report of an analysis (DESIGN §7: a fixed step with a convergence
//! check): the same request at half the step, and how every station's peaks and the nonlinear
//! increment Δ move — the criterion of VALIDATION W4 (peaks within 0.1 %) and, since a study
//! differences Δ and not the peaks, Δ within 1 %.

use serde::Serialize;

use super::request::{AnalysisError, AnalysisRequest, AnalysisResult, Increment, run_analysis};
use crate::model::ValidatedModel;
use crate::structure::Kinematics;

/// Largest relative change of a peak on halving the step that counts as converged (VALIDATION
/// W4).
pub const STEP_TOLERANCE: f64 = 1e-3;

/// Largest relative change of Δ = M_NL − M_L on halving the step that counts as converged: a
/// study's ζ and prediction errors are differences of Δ, so a step that moves Δ by more is
/// not converged for it even when both peaks are (Δ is a few % of the peak: GBJ 0.2–4 %).
pub const INCREMENT_STEP_TOLERANCE: f64 = 1e-2;

/// A change of Δ is measured against |Δ|, but not less than this fraction of the nonlinear
/// peak: a Δ within the peaks' own tolerance ([`STEP_TOLERANCE`]) is round-off of the peaks.
pub const NEGLIGIBLE_INCREMENT: f64 = STEP_TOLERANCE;

/// A station's changes are measured against its own largest |peak|, but not less than this
/// fraction of the run's largest station peak: a station that carries almost nothing in this
/// gust (a fin root in a symmetric one) is not judged by the round-off of its load.
pub const NEGLIGIBLE_LOAD: f64 = 0.01;

/// One station's peaks at the half step and their change.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StationStepChange {
    pub station: String,
    pub max_half_step: f64,
    pub min_half_step: f64,
    /// |max(h/2) − max(h)| and |min(h/2) − min(h)| over the station's largest |peak| at h
    /// (at least [`NEGLIGIBLE_LOAD`] of the run's largest).
    pub max_change: f64,
    pub min_change: f64,
}

/// The step check of one kinematics.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunStepChange {
    pub kinematics: Kinematics,
    pub stations: Vec<StationStepChange>,
}

/// How one station's Δ moves when the step is halved.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct IncrementStepChange {
    pub station: String,
    /// |Δ_max(h/2) − Δ_max(h)| and the same for Δ_min over max(|Δ(h)|, [`NEGLIGIBLE_INCREMENT`]
    /// × the station's nonlinear peak).
    pub max_change: f64,
    pub min_change: f64,
}

/// How an analysis moves when its time step is halved.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StepConvergence {
    pub step: f64,
    pub half_step: f64,
    pub runs: Vec<RunStepChange>,
    /// Δ = M_NL − M_L at the half step (when both kinematics ran), to set beside the result's.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub nonlinear_increment_half_step: Vec<Increment>,
    /// The change of every station's Δ (when both kinematics ran).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub increment_changes: Vec<IncrementStepChange>,
    /// The largest relative peak change over every run and station.
    pub worst_change: f64,
    /// The largest relative change of Δ over every station (0 without Δ).
    pub worst_increment_change: f64,
    /// `worst_change` below [`STEP_TOLERANCE`] and `worst_increment_change` below
    /// [`INCREMENT_STEP_TOLERANCE`].
    pub converged: bool,
}

/// Runs `request` again at half its step and compares with its `result` at the full step.
pub fn step_convergence(
    request: &AnalysisRequest,
    model: &ValidatedModel,
    result: &AnalysisResult,
) -> Result<StepConvergence, AnalysisError> {
    let mut half = request.clone();
    half.options.step *= 0.5;
    let (fine, _) = run_analysis(&half, model)?;
    let mut worst = 0.0_f64;
    let runs = result
        .runs
        .iter()
        .zip(&fine.runs)
        .map(|(coarse, fine)| {
            let peak = |s: &super::run_result::StationResult| s.max.abs().max(s.min.abs());
            let largest = coarse.stations.iter().map(peak).fold(0.0, f64::max);
            RunStepChange {
                kinematics: coarse.kinematics,
                stations: coarse
                    .stations
                    .iter()
                    .zip(&fine.stations)
                    .map(|(c, f)| {
                        let scale = peak(c)
                            .max(NEGLIGIBLE_LOAD * largest)
                            .max(f64::MIN_POSITIVE);
                        let max_change = (f.max - c.max).abs() / scale;
                        let min_change = (f.min - c.min).abs() / scale;
                        worst = worst.max(max_change).max(min_change);
                        StationStepChange {
                            station: c.station.clone(),
                            max_half_step: f.max,
                            min_half_step: f.min,
                            max_change,
                            min_change,
                        }
                    })
                    .collect(),
            }
        })
        .collect();
    let nonlinear_peak = |station: &str| {
        result
            .runs
            .iter()
            .filter(|r| r.kinematics == Kinematics::Nonlinear)
            .flat_map(|r| &r.stations)
            .find(|s| s.station == station)
            .map_or(0.0, |s| s.max.abs().max(s.min.abs()))
    };
    let mut worst_increment = 0.0_f64;
    let increment_changes: Vec<IncrementStepChange> = result
        .nonlinear_increment
        .iter()
        .zip(&fine.nonlinear_increment)
        .map(|(c, f)| {
            let floor = NEGLIGIBLE_INCREMENT * nonlinear_peak(&c.station);
            let change = |coarse: f64, fine: f64| {
                (fine - coarse).abs() / coarse.abs().max(floor).max(f64::MIN_POSITIVE)
            };
            let (max_change, min_change) = (change(c.max, f.max), change(c.min, f.min));
            worst_increment = worst_increment.max(max_change).max(min_change);
            IncrementStepChange {
                station: c.station.clone(),
                max_change,
                min_change,
            }
        })
        .collect();
    Ok(StepConvergence {
        step: request.options.step,
        half_step: half.options.step,
        runs,
        nonlinear_increment_half_step: fine.nonlinear_increment,
        increment_changes,
        worst_change: worst,
        worst_increment_change: worst_increment,
        converged: worst < STEP_TOLERANCE && worst_increment < INCREMENT_STEP_TOLERANCE,
    })
}
