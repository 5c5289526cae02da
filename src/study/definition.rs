//! A sensitivity study as data (`flexloads/study/1`, DESIGN §8): the model, the parameters
//! (Table 1 presets or generic, [`super::range`]) with baseline, bounds, step and
//! finite-difference scheme, the flight condition,
//! the gusts (explicit, and optionally a CS-25.341(a) gradient sweep), the allowable error of
//! the local-sensitivity prediction (paper §V: 0.8 %) and the solver options.

use crate::model::{ValidationIssue, read_document};
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

pub use super::error::StudyError;
use super::error::invalid;
use super::monitor::{MonitorSpec, monitor_issues};
use super::range::ParameterRange;
pub use super::range::{MAX_POINTS_PER_PARAMETER, STEP_TOLERANCE};
use super::sensitivity::Grid;
use crate::aero::{Alleviation, Cs25Gust};
use crate::analysis::{
    AnalysisOptions, FlightSpec, GustAxis, GustSense, GustSpec, ModelSource, TrimSpec,
    flight_issues, gust_issues, options_issues, schema_issue, with_id,
};

/// Schema identifier of a study definition.
pub const STUDY_SCHEMA: &str = "flexloads/study/1";
/// Default allowable error of the local-sensitivity prediction, a fraction of the baseline
/// peak (paper §V: 0.8 %).
pub const DEFAULT_ALLOWABLE_ERROR: f64 = 0.008;

/// A sensitivity study.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct StudyDefinition {
    /// Format identifier: `flexloads/study/1`.
    #[schemars(extend("const" = STUDY_SCHEMA))]
    pub schema: String,
    /// The baseline model, as in an analysis request (a path is resolved by the caller).
    pub model: ModelSource,
    /// Parameters varied one at a time about the baseline model.
    #[schemars(length(min = 1))]
    pub parameters: Vec<ParameterRange>,
    /// The flight condition of every design point.
    pub flight: FlightSpec,
    /// The pitch trim variable of every analysis, as in an analysis request; default: the
    /// model's first control variable in name order.
    #[serde(default, skip_serializing_if = "TrimSpec::is_default")]
    pub trim: TrimSpec,
    /// Explicit gusts; the paper gust up and down are two entries.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub gusts: Vec<GustSpec>,
    /// A CS-25 gradient sweep, expanded after the explicit gusts.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cs25_sweep: Option<Cs25Sweep>,
    /// The quantities whose peaks the sensitivities are about, the first one the headline;
    /// default: the out-of-plane bending moment at the wing-root station (`wing_root_right`,
    /// else the first station named `wing_root…`, else the first station).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(length(min = 1))]
    pub monitor: Option<Vec<MonitorSpec>>,
    /// Allowable error of Δ̂ as a fraction of the baseline nonlinear peak of the same sign
    /// (0.008 = 0.8 %; at most 1: an error as large as the peak accepts anything) [-].
    #[serde(default = "default_allowable")]
    #[schemars(extend("exclusiveMinimum" = 0), range(max = 1.0))]
    pub allowable_error: f64,
    /// Time integration and modelling options of every analysis.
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
    /// Number of gradients; one gives 350 ft.
    #[schemars(range(min = 1))]
    pub gradients: usize,
    /// Pressure altitude for U_ref [m].
    pub altitude: f64,
    /// Flight-profile alleviation factor F_g [-].
    #[schemars(extend("exclusiveMinimum" = 0), range(max = 1))]
    pub alleviation_factor: f64,
    /// At V_D U_ref is halved.
    #[serde(default)]
    pub at_vd: bool,
    /// Axis of the gusts' velocity.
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

impl StudyDefinition {
    /// Parses a study ([`read_document`]): the first issue with its JSON path.
    pub fn from_json(text: &str) -> Result<Self, StudyError> {
        read_document(text.as_bytes()).map_err(|issue| StudyError::Parse { issue })
    }

    /// The JSON Schema of a study definition (`api/study.schema.json`).
    pub fn json_schema() -> serde_json::Value {
        with_id(
            serde_json::to_value(schemars::schema_for!(StudyDefinition)).unwrap_or_default(),
            STUDY_SCHEMA,
        )
    }

    /// Every problem of the definition that needs no model, all at once: schema, flight,
    /// options, allowable error, each parameter's range, each gust, the CS-25 sweep and the
    /// monitored quantities.
    pub fn issues(&self) -> Vec<ValidationIssue> {
        let mut out: Vec<ValidationIssue> = schema_issue(&self.schema, STUDY_SCHEMA, "$.schema")
            .into_iter()
            .collect();
        out.extend(flight_issues(&self.flight, "$.flight"));
        out.extend(options_issues(&self.options, "$.options"));
        let mut own = crate::analysis::Issues::new("$");
        own.number(
            ".allowable_error",
            self.allowable_error,
            self.allowable_error > 0.0 && self.allowable_error <= 1.0,
            "a fraction of the baseline peak > 0 and ≤ 1",
        );
        if self.parameters.is_empty() {
            own.push(
                ".parameters",
                "empty_list",
                "at least one parameter",
                "an empty list".into(),
            );
        }
        out.extend(own.list);
        out.extend(super::limits::size_issues(
            &self.parameters,
            &self.gusts,
            self.cs25_sweep.map(|s| s.gradients),
        ));
        for (i, p) in self.parameters.iter().enumerate() {
            out.extend(p.issues(&format!("$.parameters[{i}]")));
        }
        for (i, g) in self.gusts.iter().enumerate() {
            out.extend(gust_issues(g, &format!("$.gusts[{i}]")));
        }
        if let Some(s) = &self.cs25_sweep {
            let mut c = crate::analysis::Issues::new("$.cs25_sweep");
            if s.gradients == 0 {
                c.push(
                    ".gradients",
                    crate::analysis::OUT_OF_RANGE,
                    "at least one gradient",
                    "0".into(),
                );
            }
            c.number(".altitude", s.altitude, true, "a finite altitude [m]");
            c.number(
                ".alleviation_factor",
                s.alleviation_factor,
                s.alleviation_factor > 0.0 && s.alleviation_factor <= 1.0,
                "an alleviation factor in (0, 1]",
            );
            c.number(".front_x", s.front_x, true, "a finite position [m]");
            out.extend(c.list);
        } else if self.gusts.is_empty() {
            out.push(ValidationIssue {
                path: "$.gusts".into(),
                code: "empty_list",
                expected: "at least one gust (`gusts` or `cs25_sweep`)".into(),
                found: "no gusts".into(),
            });
        }
        out.extend(monitor_issues(self.monitor.as_deref()));
        out
    }

    /// [`Self::issues`] as an error.
    pub fn check(&self) -> Result<(), StudyError> {
        let issues = self.issues();
        if issues.is_empty() {
            Ok(())
        } else {
            Err(StudyError::Invalid { issues })
        }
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
                let u_ds = condition.u_ds_tas().map_err(|e| {
                    invalid(
                        "$.cs25_sweep",
                        "invalid_gust",
                        e,
                        "a valid CS-25.341(a) gust",
                    )
                })?;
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
            return Err(invalid(
                "$.gusts",
                "empty_list",
                "no gusts",
                "at least one gust (`gusts` or `cs25_sweep`)",
            ));
        }
        for g in &out {
            check_gust(&g.spec, self.flight.airspeed).map_err(|e| {
                let path = if g.source.starts_with("$.gusts") {
                    g.source.clone()
                } else {
                    "$.cs25_sweep".into()
                };
                invalid(path, "invalid_gust", e, "a valid 1-cos gust")
            })?;
        }
        Ok(out)
    }
}

fn check_gust(g: &GustSpec, airspeed: f64) -> Result<(), crate::aero::GustError> {
    g.encounter(airspeed).map(|_| ())
}

/// Checks a flight condition (`$.flight`) and solver options (`$.options`) as every analysis
/// needs them ([`flight_issues`], [`options_issues`]): all issues, or none.
pub fn check_flight_and_options(
    flight: &FlightSpec,
    options: &AnalysisOptions,
) -> Result<(), StudyError> {
    let mut issues = flight_issues(flight, "$.flight");
    issues.extend(options_issues(options, "$.options"));
    if issues.is_empty() {
        Ok(())
    } else {
        Err(StudyError::Invalid { issues })
    }
}
