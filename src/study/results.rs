//! Study results from analysis peaks (DESIGN §8, paper §III–§V): per design point the linear and
//! nonlinear peaks of the total wing root bending moment and Δ = M_NL − M_L; per parameter ζ at
//! the baseline (Eq. 43/44) of Δ, M_L and M_NL, the local-linear prediction, its normalised
//! error, the verdict against the allowable error and the ranking (paper Fig. 26).

use std::collections::BTreeMap;

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use super::plan::StudyPlan;
use super::sensitivity::{
    Derivative, Grid, PredictionCheck, Scheme, Verdict, check_prediction, derivative, peak_change,
    rank,
};
use crate::structure::Kinematics;

/// Positive (max) and negative (min) peak over time of the total wing root bending moment of
/// one analysis [N m].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct PeakPair {
    pub max: f64,
    pub min: f64,
}

/// Which peak.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Side {
    Positive,
    Negative,
}

impl Side {
    fn of(self, p: PeakPair) -> f64 {
        match self {
            Side::Positive => p.max,
            Side::Negative => p.min,
        }
    }
    /// True when `a` is worse (larger positive, more negative) than `b`.
    fn worse(self, a: f64, b: f64) -> bool {
        match self {
            Side::Positive => a > b,
            Side::Negative => a < b,
        }
    }
}

/// One gust's peaks at a design point.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct GustPeaks {
    pub gust: usize,
    pub linear: PeakPair,
    pub nonlinear: PeakPair,
    /// Δ = M_NL − M_L of each peak.
    pub increment: PeakPair,
}

/// The worst peak of one sign over all gusts, linear and nonlinear separately (the envelope):
/// Δ is the envelope difference, the two peaks may come from different gusts.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct GoverningPeak {
    pub linear: f64,
    pub linear_gust: usize,
    pub nonlinear: f64,
    pub nonlinear_gust: usize,
    pub increment: f64,
}

/// Peaks of one design point.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DesignPointResult {
    pub design_point: usize,
    pub gusts: Vec<GustPeaks>,
    pub positive: GoverningPeak,
    pub negative: GoverningPeak,
}

/// Change of a peak over the range, max_k |M(x_k) − M(x₀)| / normaliser.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PeakChange {
    pub linear: f64,
    pub nonlinear: f64,
    pub increment: f64,
}

/// One peak series of a parameter (k ascending) and its sensitivity analysis.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SeriesResult {
    pub side: Side,
    /// None: the governing envelope over gusts; Some(j): gust j of the plan.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub gust: Option<usize>,
    pub linear: Vec<f64>,
    pub nonlinear: Vec<f64>,
    pub increment: Vec<f64>,
    /// ζ = ∂Δ/∂x at x₀.
    pub zeta: Derivative,
    pub zeta_linear: Derivative,
    pub zeta_nonlinear: Derivative,
    /// |M_NL(x₀)| of this side: the scale of every normalised error and change.
    pub normaliser: f64,
    pub check: PredictionCheck,
    pub peak_change: PeakChange,
}

/// Sensitivity results of one parameter entry.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ParameterResult {
    /// The preset's or generic parameter's name.
    pub parameter: String,
    /// Unit of its value.
    pub unit: String,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub label: Option<String>,
    pub path: String,
    pub scheme: Scheme,
    pub values: Vec<f64>,
    pub design_points: Vec<usize>,
    /// Governing positive and negative peaks.
    pub positive: SeriesResult,
    pub negative: SeriesResult,
    /// Every gust's positive then negative series, gust by gust (informative: the verdict is
    /// the governing one).
    pub per_gust: Vec<SeriesResult>,
    /// Largest normalised prediction error of the governing series.
    pub max_error: f64,
    /// Largest nonlinear peak change of the governing series.
    pub peak_change: f64,
    /// Where both governing predictions are within the allowable (intersection of the two).
    pub adequate_range: [f64; 2],
    pub verdict: Verdict,
}

/// A place in the ranking.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RankEntry {
    /// 1 = largest prediction error.
    pub rank: usize,
    /// Index of the parameter entry.
    pub index: usize,
    pub parameter: String,
    pub unit: String,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub label: Option<String>,
    pub max_error: f64,
    pub peak_change: f64,
    pub verdict: Verdict,
}

/// The results of a study.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StudyResults {
    pub allowable_error: f64,
    pub design_points: Vec<DesignPointResult>,
    pub parameters: Vec<ParameterResult>,
    pub ranking: Vec<RankEntry>,
}

/// Why peaks cannot be turned into results.
#[derive(Debug, Clone, PartialEq, Serialize, thiserror::Error)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum PeaksError {
    #[error("analysis {analysis}: no peaks given")]
    Missing { analysis: usize },
    #[error("analysis {analysis}: peaks must be finite with max ≥ min")]
    Invalid { analysis: usize },
    #[error("{path}: the baseline nonlinear {side:?} peak is zero; errors cannot be normalised")]
    ZeroBaseline { path: String, side: Side },
    #[error("{path}: the grid has no point the {scheme:?} scheme needs")]
    Grid { path: String, scheme: Scheme },
}

/// Turns every analysis's peaks (keyed by analysis index in `plan`) into study results.
pub fn evaluate(
    plan: &StudyPlan,
    peaks: &BTreeMap<usize, PeakPair>,
) -> Result<StudyResults, PeaksError> {
    let peak = |analysis: usize| -> Result<PeakPair, PeaksError> {
        let p = *peaks
            .get(&analysis)
            .ok_or(PeaksError::Missing { analysis })?;
        if p.max.is_finite() && p.min.is_finite() && p.max >= p.min {
            Ok(p)
        } else {
            Err(PeaksError::Invalid { analysis })
        }
    };
    let mut design_points = Vec::with_capacity(plan.design_points.len());
    for dp in 0..plan.design_points.len() {
        let gusts = (0..plan.gusts.len())
            .map(|g| {
                let linear = peak(plan.analysis(dp, g, Kinematics::Linear))?;
                let nonlinear = peak(plan.analysis(dp, g, Kinematics::Nonlinear))?;
                Ok(GustPeaks {
                    gust: g,
                    linear,
                    nonlinear,
                    increment: PeakPair {
                        max: nonlinear.max - linear.max,
                        min: nonlinear.min - linear.min,
                    },
                })
            })
            .collect::<Result<Vec<_>, PeaksError>>()?;
        design_points.push(DesignPointResult {
            design_point: dp,
            positive: governing(&gusts, Side::Positive),
            negative: governing(&gusts, Side::Negative),
            gusts,
        });
    }
    let allowable = plan.allowable_error;
    let mut parameters = Vec::with_capacity(plan.parameters.len());
    for p in &plan.parameters {
        let rows: Vec<&DesignPointResult> =
            p.design_points.iter().map(|&d| &design_points[d]).collect();
        let envelope = |side: Side| {
            let pick = |r: &DesignPointResult| match side {
                Side::Positive => r.positive,
                Side::Negative => r.negative,
            };
            let l = rows.iter().map(|r| pick(r).linear).collect();
            let n = rows.iter().map(|r| pick(r).nonlinear).collect();
            series(&p.path, p.scheme, &p.grid, side, None, l, n, allowable)
        };
        let positive = envelope(Side::Positive)?;
        let negative = envelope(Side::Negative)?;
        let mut per_gust = Vec::with_capacity(2 * plan.gusts.len());
        for g in 0..plan.gusts.len() {
            for side in [Side::Positive, Side::Negative] {
                let l = rows.iter().map(|r| side.of(r.gusts[g].linear)).collect();
                let n = rows.iter().map(|r| side.of(r.gusts[g].nonlinear)).collect();
                per_gust.push(series(
                    &p.path,
                    p.scheme,
                    &p.grid,
                    side,
                    Some(g),
                    l,
                    n,
                    allowable,
                )?);
            }
        }
        let lo = positive.check.adequate_k[0].max(negative.check.adequate_k[0]);
        let hi = positive.check.adequate_k[1].min(negative.check.adequate_k[1]);
        parameters.push(ParameterResult {
            parameter: p.parameter.clone(),
            unit: p.unit.clone(),
            label: p.label.clone(),
            path: p.path.clone(),
            scheme: p.scheme,
            values: p.grid.values(),
            design_points: p.design_points.clone(),
            max_error: positive.check.max_error.max(negative.check.max_error),
            peak_change: positive
                .peak_change
                .nonlinear
                .max(negative.peak_change.nonlinear),
            adequate_range: [p.grid.value(lo), p.grid.value(hi)],
            verdict: positive.check.verdict.worst(negative.check.verdict),
            positive,
            negative,
            per_gust,
        });
    }
    let order = rank(
        &parameters
            .iter()
            .map(|p| (p.max_error, p.peak_change))
            .collect::<Vec<_>>(),
    );
    let ranking = order
        .into_iter()
        .enumerate()
        .map(|(r, i)| {
            let p = &parameters[i];
            RankEntry {
                rank: r + 1,
                index: i,
                parameter: p.parameter.clone(),
                unit: p.unit.clone(),
                label: p.label.clone(),
                max_error: p.max_error,
                peak_change: p.peak_change,
                verdict: p.verdict,
            }
        })
        .collect();
    Ok(StudyResults {
        allowable_error: allowable,
        design_points,
        parameters,
        ranking,
    })
}

/// The envelope of one sign over gusts; ties keep the first gust.
fn governing(gusts: &[GustPeaks], side: Side) -> GoverningPeak {
    let worst = |f: &dyn Fn(&GustPeaks) -> f64| {
        gusts
            .iter()
            .fold(None, |best, g| match best {
                Some((v, _)) if !side.worse(f(g), v) => best,
                _ => Some((f(g), g.gust)),
            })
            .unwrap_or((f64::NAN, 0))
    };
    let (linear, linear_gust) = worst(&|g| side.of(g.linear));
    let (nonlinear, nonlinear_gust) = worst(&|g| side.of(g.nonlinear));
    GoverningPeak {
        linear,
        linear_gust,
        nonlinear,
        nonlinear_gust,
        increment: nonlinear - linear,
    }
}

#[allow(clippy::too_many_arguments)]
fn series(
    path: &str,
    scheme: Scheme,
    grid: &Grid,
    side: Side,
    gust: Option<usize>,
    linear: Vec<f64>,
    nonlinear: Vec<f64>,
    allowable: f64,
) -> Result<SeriesResult, PeaksError> {
    let grid_error = || PeaksError::Grid {
        path: path.into(),
        scheme,
    };
    let i0 = grid.baseline_index().ok_or_else(grid_error)?;
    let increment: Vec<f64> = nonlinear.iter().zip(&linear).map(|(n, l)| n - l).collect();
    let normaliser = nonlinear.get(i0).ok_or_else(grid_error)?.abs();
    if normaliser == 0.0 {
        return Err(PeaksError::ZeroBaseline {
            path: path.into(),
            side,
        });
    }
    let zeta = derivative(scheme, grid, &increment).ok_or_else(grid_error)?;
    let zeta_linear = derivative(scheme, grid, &linear).ok_or_else(grid_error)?;
    let zeta_nonlinear = derivative(scheme, grid, &nonlinear).ok_or_else(grid_error)?;
    let check = check_prediction(grid, &increment, zeta.value, normaliser, allowable)
        .ok_or_else(grid_error)?;
    let change = |f: &[f64]| peak_change(grid, f, normaliser).unwrap_or(f64::NAN);
    let peak_change = PeakChange {
        linear: change(&linear),
        nonlinear: change(&nonlinear),
        increment: change(&increment),
    };
    Ok(SeriesResult {
        side,
        gust,
        zeta,
        zeta_linear,
        zeta_nonlinear,
        normaliser,
        check,
        peak_change,
        linear,
        nonlinear,
        increment,
    })
}
