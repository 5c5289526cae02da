//! A sensitivity study as data (`flexloads/study/1`, DESIGN §8): the model, the parameters
//! (Table 1 presets or generic, [`super::range`]) with baseline, bounds, step and
//! finite-difference scheme, the flight condition,
//! the gusts (explicit, and optionally a CS-25.341(a) gradient sweep), the allowable error of
//! the local-sensitivity prediction (paper §V: 0.8 %) and the solver options.

use crate::model::json_path;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use super::error::DeltaError;
use super::range::ParameterRange;
use super::sensitivity::{Grid, Scheme};
use crate::aero::{Alleviation, Cs25Gust};
use crate::analysis::{AnalysisOptions, FlightSpec, GustAxis, GustSense, GustSpec, ModelSource};

/// Schema identifier of a study definition.
pub const STUDY_SCHEMA: &str = "flexloads/study/1";
/// Default allowable error of the local-sensitivity prediction, a fraction of the baseline
/// peak (paper §V: 0.8 %).
pub const DEFAULT_ALLOWABLE_ERROR: f64 = 0.008;
/// Largest |(bound − baseline)/step| − integer accepted as "a whole number of steps".
pub const STEP_TOLERANCE: f64 = 1e-9;
/// Most grid points one parameter may expand into.
pub const MAX_POINTS_PER_PARAMETER: usize = 1001;

/// A sensitivity study.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct StudyDefinition {
    /// Must be [`STUDY_SCHEMA`].
    pub schema: String,
    /// The baseline model, as in an analysis request (a path is resolved by the caller).
    pub model: ModelSource,
    /// Parameters varied one at a time about the baseline model.
    pub parameters: Vec<ParameterRange>,
    pub flight: FlightSpec,
    /// Explicit gusts; the paper gust up and down are two entries.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub gusts: Vec<GustSpec>,
    /// A CS-25 gradient sweep, expanded after the explicit gusts.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cs25_sweep: Option<Cs25Sweep>,
    /// Allowable error of Δ̂ as a fraction of the baseline nonlinear peak of the same sign.
    #[serde(default = "default_allowable")]
    pub allowable_error: f64,
    #[serde(default)]
    pub options: AnalysisOptions,
}

fn default_allowable() -> f64 {
    DEFAULT_ALLOWABLE_ERROR
}

/// CS-25.341(a) gust sweep: `gradients` values of H spaced linearly over 30–350 ft
/// ([`crate::aero::cs25_gradients`]), each flown up and down with U_ds = U_ref F_g (H/350 ft)^⅙
/// at `altitude`, converted from EAS to TAS at the flight density.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Cs25Sweep {
    /// Number of gradients (≥ 1; one gives 350 ft).
    pub gradients: usize,
    /// Pressure altitude for U_ref [m].
    pub altitude: f64,
    /// Flight-profile alleviation factor F_g in (0, 1].
    pub alleviation_factor: f64,
    /// At V_D U_ref is halved.
    #[serde(default)]
    pub at_vd: bool,
    #[serde(default = "vertical")]
    pub direction: GustAxis,
    /// x of the gust front at t = 0 [m].
    #[serde(default)]
    pub front_x: f64,
}

fn vertical() -> GustAxis {
    GustAxis::Vertical
}

/// A gust of the expanded list and where it came from.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ExpandedGust {
    pub spec: GustSpec,
    /// JSON path of its definition: `$.gusts[1]`, or `$.cs25_sweep` with the gradient index.
    pub source: String,
}

/// Why a study cannot be planned. Every variant names the JSON path of the offending value.
#[derive(Debug, Clone, PartialEq, Serialize, thiserror::Error)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum StudyError {
    /// Malformed JSON, a wrong type or an unknown field.
    #[error("{path}: {message}")]
    Parse { path: String, message: String },
    /// A value outside its admissible range.
    #[error("{path}: {found}, expected {expected}")]
    InvalidValue {
        path: String,
        found: String,
        expected: String,
    },
    /// A bound that is not a whole number of steps from the baseline.
    #[error(
        "{path}: ({bound} − baseline)/step = {quotient} is not a whole number of steps (tolerance {STEP_TOLERANCE:e})"
    )]
    NotMultipleOfStep {
        path: String,
        bound: &'static str,
        quotient: f64,
    },
    /// The range lacks a point the finite-difference scheme needs.
    #[error("{path}: the {scheme:?} scheme needs a grid point at baseline {side} one step")]
    SchemeOutOfRange {
        path: String,
        scheme: Scheme,
        side: &'static str,
    },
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
    /// JSON path of the offending value.
    pub fn path(&self) -> &str {
        match self {
            StudyError::Parse { path, .. }
            | StudyError::InvalidValue { path, .. }
            | StudyError::NotMultipleOfStep { path, .. }
            | StudyError::SchemeOutOfRange { path, .. }
            | StudyError::Delta { path, .. }
            | StudyError::KeyCollision { path, .. } => path,
        }
    }
}

pub(super) fn invalid(path: impl Into<String>, found: impl ToString, expected: &str) -> StudyError {
    StudyError::InvalidValue {
        path: path.into(),
        found: found.to_string(),
        expected: expected.into(),
    }
}

pub(super) fn require(ok: bool, path: &str, found: f64, expected: &str) -> Result<(), StudyError> {
    if ok {
        Ok(())
    } else {
        Err(invalid(path, found, expected))
    }
}

impl StudyDefinition {
    /// Parses a study; errors carry the JSON path (`serde_path_to_error`).
    pub fn from_json(text: &str) -> Result<Self, StudyError> {
        let de = &mut serde_json::Deserializer::from_str(text);
        serde_path_to_error::deserialize(de).map_err(|e| StudyError::Parse {
            path: json_path(e.path()),
            message: e.inner().to_string(),
        })
    }

    /// The JSON Schema of a study definition.
    pub fn json_schema() -> serde_json::Value {
        serde_json::to_value(schemars::schema_for!(StudyDefinition)).unwrap_or_default()
    }

    /// Checks schema, flight, allowable error and options (parameters and gusts are checked by
    /// [`Self::grids`] and [`Self::expand_gusts`]).
    pub fn check(&self) -> Result<(), StudyError> {
        if self.schema != STUDY_SCHEMA {
            return Err(invalid(
                "$.schema",
                format!("\"{}\"", self.schema),
                &format!("\"{STUDY_SCHEMA}\""),
            ));
        }
        check_flight_and_options(&self.flight, &self.options)?;
        require(
            self.allowable_error.is_finite() && self.allowable_error > 0.0,
            "$.allowable_error",
            self.allowable_error,
            "a positive fraction of the baseline peak",
        )?;
        if self.parameters.is_empty() {
            return Err(invalid("$.parameters", "[]", "at least one parameter"));
        }
        Ok(())
    }

    /// The design grid of every parameter, in order.
    pub fn grids(&self) -> Result<Vec<Grid>, StudyError> {
        self.parameters
            .iter()
            .enumerate()
            .map(|(i, p)| p.grid(&format!("$.parameters[{i}]")))
            .collect()
    }

    /// The gust list: the explicit gusts in order, then the CS-25 sweep by increasing H, up
    /// before down. Each gust is checked as the analysis would check it.
    pub fn expand_gusts(&self) -> Result<Vec<ExpandedGust>, StudyError> {
        let mut out: Vec<ExpandedGust> = self
            .gusts
            .iter()
            .enumerate()
            .map(|(i, g)| ExpandedGust {
                spec: *g,
                source: format!("$.gusts[{i}]"),
            })
            .collect();
        if let Some(s) = &self.cs25_sweep {
            if s.gradients == 0 {
                return Err(invalid(
                    "$.cs25_sweep.gradients",
                    0,
                    "at least one gradient",
                ));
            }
            for (j, h) in crate::aero::cs25_gradients(s.gradients)
                .into_iter()
                .enumerate()
            {
                let condition = Cs25Gust {
                    altitude: s.altitude,
                    gradient: h,
                    alleviation: Alleviation::Factor(s.alleviation_factor),
                    at_vd: s.at_vd,
                    density: self.flight.density,
                };
                let u_ds = condition
                    .u_ds_tas()
                    .map_err(|e| invalid("$.cs25_sweep", e, "a valid CS-25.341(a) gust"))?;
                for sign in [GustSense::Up, GustSense::Down] {
                    out.push(ExpandedGust {
                        spec: GustSpec {
                            u_ds,
                            gradient: h,
                            direction: s.direction,
                            sign,
                            front_x: s.front_x,
                        },
                        source: format!("$.cs25_sweep (gradient {j}, H = {h} m, {sign:?})"),
                    });
                }
            }
        }
        if out.is_empty() {
            return Err(invalid("$.gusts", "no gusts", "at least one gust"));
        }
        for g in &out {
            check_gust(&g.spec, self.flight.airspeed).map_err(|e| {
                let path = if g.source.starts_with("$.gusts") {
                    g.source.clone()
                } else {
                    "$.cs25_sweep".into()
                };
                invalid(path, e, "a valid 1-cos gust")
            })?;
        }
        Ok(out)
    }
}

fn check_gust(g: &GustSpec, airspeed: f64) -> Result<(), crate::aero::GustError> {
    g.encounter(airspeed).map(|_| ())
}

/// Checks a flight condition (`$.flight`) and solver options (`$.options`) as every analysis
/// needs them: positive density, airspeed, step and duration, ρ∞ in [0, 1], ζ ≥ 0.
pub fn check_flight_and_options(
    flight: &FlightSpec,
    options: &AnalysisOptions,
) -> Result<(), StudyError> {
    let f = flight;
    let positive = |x: f64| x.is_finite() && x > 0.0;
    require(
        positive(f.density),
        "$.flight.density",
        f.density,
        "a positive density",
    )?;
    require(
        positive(f.airspeed),
        "$.flight.airspeed",
        f.airspeed,
        "a positive airspeed",
    )?;
    require(
        f.load_factor.is_finite(),
        "$.flight.load_factor",
        f.load_factor,
        "a finite load factor",
    )?;
    let o = options;
    require(
        positive(o.step),
        "$.options.step",
        o.step,
        "a positive time step",
    )?;
    require(
        positive(o.duration),
        "$.options.duration",
        o.duration,
        "a positive duration",
    )?;
    require(
        (0.0..=1.0).contains(&o.spectral_radius),
        "$.options.spectral_radius",
        o.spectral_radius,
        "a spectral radius in [0, 1]",
    )?;
    require(
        o.damping_ratio.is_finite() && o.damping_ratio >= 0.0,
        "$.options.damping_ratio",
        o.damping_ratio,
        "a non-negative damping ratio",
    )?;
    Ok(())
}
