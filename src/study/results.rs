//! Study results from analysis peaks (DESIGN §8, paper §III–§V): per design point the linear and
//! nonlinear peaks of a monitored quantity (by default the total wing root bending moment) and
//! Δ = M_NL − M_L; per parameter ζ at the baseline (Eq. 43/44) of Δ, M_L and M_NL, the
//! local-linear prediction, its normalised error, the verdict against the allowable error and
//! the ranking (paper Fig. 26) — for each monitored quantity, the first one the headline.

use std::collections::BTreeMap;

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use super::monitor::Monitor;
use super::plan::StudyPlan;
use super::sensitivity::{
    Derivative, Grid, PredictionCheck, Scheme, Verdict, check_prediction, derivative, peak_change,
    rank,
};
use crate::analysis::Provenance;
use crate::structure::Kinematics;

/// Positive (max) and negative (min) peak over time of a monitored quantity (the total wing
/// root bending moment by default [N·m]) of one analysis.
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

/// The results of one monitored quantity.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MonitorResults {
    pub monitor: Monitor,
    pub design_points: Vec<DesignPointResult>,
    pub parameters: Vec<ParameterResult>,
    pub ranking: Vec<RankEntry>,
}

/// The results of a study: those of the headline (first) monitored quantity, and of each
/// further one.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StudyResults {
    pub allowable_error: f64,
    /// The headline quantity the fields below are about.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub monitor: Option<Monitor>,
    pub design_points: Vec<DesignPointResult>,
    pub parameters: Vec<ParameterResult>,
    pub ranking: Vec<RankEntry>,
    /// The second and further monitored quantities, in the study's order.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub further_monitors: Vec<MonitorResults>,
    /// Unit of every numeric field with one, keyed by its path (`[]`: each element of an
    /// array; a unit naming a field, such as `parameters[].unit`, is the unit that field holds).
    pub units: BTreeMap<String, String>,
    /// The inputs' hashes and the code version, when the caller knows them.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub inputs: Option<Provenance>,
}

impl StudyResults {
    /// The results of monitored quantity `i` (0: the headline).
    pub fn monitor_results(&self, i: usize) -> Option<MonitorResults> {
        if i == 0 {
            Some(MonitorResults {
                monitor: self.monitor.clone()?,
                design_points: self.design_points.clone(),
                parameters: self.parameters.clone(),
                ranking: self.ranking.clone(),
            })
        } else {
            self.further_monitors.get(i - 1).cloned()
        }
    }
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

impl PeaksError {
    /// The error of monitored quantity `m` (`$.monitor[m]`, its label in the path).
    fn about(self, m: usize, monitor: &Monitor) -> PeaksError {
        let within = |path: String| format!("{path} ($.monitor[{m}]: {})", monitor.label());
        match self {
            PeaksError::ZeroBaseline { path, side } => PeaksError::ZeroBaseline {
                path: within(path),
                side,
            },
            PeaksError::Grid { path, scheme } => PeaksError::Grid {
                path: within(path),
                scheme,
            },
            other => other,
        }
    }
}

/// Turns every analysis's peaks of the headline quantity (keyed by analysis index in `plan`)
/// into study results.
pub fn evaluate(
    plan: &StudyPlan,
    peaks: &BTreeMap<usize, PeakPair>,
) -> Result<StudyResults, PeaksError> {
    let (design_points, parameters, ranking) = evaluate_quantity(plan, peaks)?;
    let monitor = plan.monitors.first().cloned();
    Ok(StudyResults {
        allowable_error: plan.allowable_error,
        units: study_units(monitor.as_ref().map_or("", |m| m.unit.as_str()), &[]),
        monitor,
        design_points,
        parameters,
        ranking,
        further_monitors: Vec::new(),
        inputs: None,
    })
}

/// Turns every analysis's peaks of each monitored quantity (keyed by analysis index in `plan`,
/// one pair per entry of `plan.monitors`) into study results.
pub fn evaluate_monitored(
    plan: &StudyPlan,
    peaks: &BTreeMap<usize, Vec<PeakPair>>,
) -> Result<StudyResults, PeaksError> {
    let of = |m: usize| -> BTreeMap<usize, PeakPair> {
        peaks
            .iter()
            .filter_map(|(&a, v)| v.get(m).map(|p| (a, *p)))
            .collect()
    };
    let mut results = evaluate(plan, &of(0))?;
    for (m, monitor) in plan.monitors.iter().enumerate().skip(1) {
        let (design_points, parameters, ranking) =
            evaluate_quantity(plan, &of(m)).map_err(|e| e.about(m, monitor))?;
        results.further_monitors.push(MonitorResults {
            monitor: monitor.clone(),
            design_points,
            parameters,
            ranking,
        });
    }
    let further: Vec<&str> = plan.monitors[1.min(plan.monitors.len())..]
        .iter()
        .map(|m| m.unit.as_str())
        .collect();
    results.units = study_units(
        plan.monitors.first().map_or("", |m| m.unit.as_str()),
        &further,
    );
    Ok(results)
}

type QuantityResults = (Vec<DesignPointResult>, Vec<ParameterResult>, Vec<RankEntry>);

/// Units of a study's results: the headline quantity's unit `unit`, the further quantities'.
fn study_units(unit: &str, further: &[&str]) -> BTreeMap<String, String> {
    let mut u = BTreeMap::new();
    u.insert("allowable_error".into(), "-".into());
    let mut quantity = |prefix: &str, unit: &str| {
        for s in ["positive", "negative"] {
            for k in ["linear", "nonlinear", "increment"] {
                u.insert(format!("{prefix}design_points[].{s}.{k}"), unit.into());
            }
        }
        for k in ["linear", "nonlinear", "increment"] {
            for e in ["max", "min"] {
                u.insert(
                    format!("{prefix}design_points[].gusts[].{k}.{e}"),
                    unit.into(),
                );
            }
        }
        let p = format!("{prefix}parameters[]");
        for field in ["values[]", "adequate_range[]"] {
            u.insert(format!("{p}.{field}"), "parameters[].unit".into());
        }
        for field in ["max_error", "peak_change"] {
            u.insert(format!("{p}.{field}"), "-".into());
        }
        for series in ["positive", "negative", "per_gust[]"] {
            let s = format!("{p}.{series}");
            for k in ["linear[]", "nonlinear[]", "increment[]", "normaliser"] {
                u.insert(format!("{s}.{k}"), unit.into());
            }
            for z in ["zeta", "zeta_linear", "zeta_nonlinear"] {
                for f in [
                    "value",
                    "richardson.coarse",
                    "richardson.correction",
                    "richardson.extrapolated",
                ] {
                    u.insert(
                        format!("{s}.{z}.{f}"),
                        format!("{unit}/(parameters[].unit)"),
                    );
                }
                u.insert(format!("{s}.{z}.step"), "parameters[].unit".into());
            }
            u.insert(format!("{s}.check.prediction[]"), unit.into());
            u.insert(
                format!("{s}.check.adequate_range[]"),
                "parameters[].unit".into(),
            );
            for f in ["check.error[]", "check.max_error"] {
                u.insert(format!("{s}.{f}"), "-".into());
            }
            for k in ["linear", "nonlinear", "increment"] {
                u.insert(format!("{s}.peak_change.{k}"), "-".into());
            }
        }
        for field in ["max_error", "peak_change"] {
            u.insert(format!("{prefix}ranking[].{field}"), "-".into());
        }
    };
    quantity("", unit);
    for (i, f) in further.iter().enumerate() {
        quantity(&format!("further_monitors[{i}]."), f);
    }
    u
}

/// The design points, parameter results and ranking of one quantity's peaks.
fn evaluate_quantity(
    plan: &StudyPlan,
    peaks: &BTreeMap<usize, PeakPair>,
) -> Result<QuantityResults, PeaksError> {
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
    Ok((design_points, parameters, ranking))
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
