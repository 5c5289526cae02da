//! One analysis as data (`flexloads/analysis/1`): model, flight, gust, kinematics and options;
//! and its result: trims, station peaks per kinematics and the nonlinear increment Δ.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use super::aeroelastic::{AeroelasticError, AeroelasticModel, FlightPoint};
pub use super::flight_spec::{Compressibility, FlightReport, FlightSpec};
use super::flutter::{StaticDivergence, divergence_behind, divergence_note};
use super::gust_response::{GustResponse, GustRunError, GustRunOptions, gust_response};
use super::result_numbers::Provenance;
use super::run_result::RunResult;
use super::trim::{TrimError, TrimOptions, trim};
use crate::aero::{
    CompressibilityError, GustDirection, GustEncounter, GustError, GustProfile, GustSign,
};
use crate::model::{StickModel, ValidatedModel};
use crate::structure::Kinematics;

/// Schema identifier of an analysis request.
pub const ANALYSIS_SCHEMA: &str = "flexloads/analysis/1";

/// Where the model comes from: a path (resolved by the caller) or the model itself.
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
#[serde(untagged)]
pub enum ModelSource {
    /// A stick-model file relative to the document (CLI), or the id of a stored model (API).
    Path(String),
    /// The `flexloads/stick-model/1` document itself.
    Inline(Box<StickModel>),
}

/// A string is a path, an object the model: read in one pass, so that an error inside an inline
/// model keeps its JSON path (`$.model.components[0]…`).
impl<'de> Deserialize<'de> for ModelSource {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Source;
        impl<'de> serde::de::Visitor<'de> for Source {
            type Value = ModelSource;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a model path or id, or a stick-model document")
            }
            fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<ModelSource, E> {
                Ok(ModelSource::Path(v.to_string()))
            }
            fn visit_map<A: serde::de::MapAccess<'de>>(
                self,
                map: A,
            ) -> Result<ModelSource, A::Error> {
                StickModel::deserialize(serde::de::value::MapAccessDeserializer::new(map))
                    .map(|m| ModelSource::Inline(Box::new(m)))
            }
        }
        d.deserialize_any(Source)
    }
}

/// Which analyses to run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum KinematicsChoice {
    /// Linear kinematics only (constant K and M about the trimmed jig).
    Linear,
    /// Geometrically nonlinear (co-rotational) kinematics only.
    Nonlinear,
    /// Both, and the nonlinear increment Δ = M_NL − M_L of every station.
    #[default]
    Both,
}

/// A discrete 1-cos gust given directly by its design velocity and gradient.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct GustSpec {
    /// Design gust velocity U_ds, the peak of the 1-cos profile [m/s TAS].
    #[schemars(range(min = 0))]
    pub u_ds: f64,
    /// Gust gradient H (half the gust length) [m].
    #[schemars(extend("exclusiveMinimum" = 0))]
    pub gradient: f64,
    /// Axis of the gust velocity.
    #[serde(default = "vertical")]
    pub direction: GustAxis,
    /// Sense of the gust velocity along its axis.
    #[serde(default = "up")]
    pub sign: GustSense,
    /// x of the gust front at t = 0 [m] (negative: ahead of the nose at x = 0).
    #[serde(default)]
    pub front_x: f64,
}

impl GustSpec {
    /// The gust met at true airspeed `airspeed` (penetration from `front_x`).
    pub fn encounter(&self, airspeed: f64) -> Result<GustEncounter, GustError> {
        let direction = match self.direction {
            GustAxis::Vertical => GustDirection::Vertical,
            GustAxis::Lateral => GustDirection::Lateral,
        };
        let sign = match self.sign {
            GustSense::Up => GustSign::Up,
            GustSense::Down => GustSign::Down,
        };
        GustEncounter::new(
            GustProfile::new(self.u_ds, self.gradient, direction, sign)?,
            airspeed,
            self.front_x,
        )
    }
}

/// Axis of a gust's velocity.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum GustAxis {
    /// Along the flight-path vertical z.
    Vertical,
    /// Along y (towards starboard for `up`).
    Lateral,
}

/// Sense of a gust's velocity along its axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum GustSense {
    /// Along +z (vertical) or +y (lateral).
    Up,
    /// Along −z (vertical) or −y (lateral).
    Down,
}

fn vertical() -> GustAxis {
    GustAxis::Vertical
}
fn up() -> GustSense {
    GustSense::Up
}

/// Solver and modelling options.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct AnalysisOptions {
    /// Time step h of the time integration [s].
    #[schemars(extend("exclusiveMinimum" = 0))]
    pub step: f64,
    /// Simulated time from the gust front's start [s].
    #[schemars(extend("exclusiveMinimum" = 0))]
    pub duration: f64,
    /// Generalised-α high-frequency spectral radius ρ∞ (1: no numerical damping) [-].
    #[schemars(range(min = 0, max = 1))]
    pub spectral_radius: f64,
    /// Modal damping ratio ζ on every elastic mode (0.02 = 2 % of critical) [-].
    #[schemars(range(min = 0))]
    pub damping_ratio: f64,
    /// 3D lift-slope correction of the strips by the vortex lattice.
    pub vlm_correction: bool,
}

impl Default for AnalysisOptions {
    fn default() -> Self {
        AnalysisOptions {
            step: 0.0025,
            duration: 1.5,
            spectral_radius: 0.9,
            damping_ratio: 0.02,
            vlm_correction: true,
        }
    }
}

/// How the aircraft is trimmed.
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct TrimSpec {
    /// The control variable (a `control_surface.variable` of the model) that trims the pitching
    /// moment; default: the first of the model's control variables in name order.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pitch_control: Option<String>,
}

impl TrimSpec {
    /// No pitch control named.
    pub fn is_default(&self) -> bool {
        self.pitch_control.is_none()
    }

    /// The trim options of this spec for a model with control variables `controls` (in name
    /// order); a name that is none of them is an error naming `$.trim.pitch_control`.
    pub fn options(&self, controls: &[String]) -> Result<TrimOptions, AnalysisError> {
        let pitch_control = match &self.pitch_control {
            None => 0,
            Some(name) => controls.iter().position(|c| c == name).ok_or_else(|| {
                AnalysisError::UnknownPitchControl {
                    name: name.clone(),
                    available: controls.to_vec(),
                }
            })?,
        };
        Ok(TrimOptions {
            pitch_control,
            ..TrimOptions::default()
        })
    }
}

/// The control variables of a model in name order (those of its control surfaces), as the
/// strips index them.
pub fn control_variables(model: &StickModel) -> Vec<String> {
    model
        .components
        .iter()
        .flat_map(|c| &c.lifting_surfaces)
        .filter_map(|s| s.control_surface.as_ref().map(|cs| cs.variable.clone()))
        .collect::<std::collections::BTreeSet<_>>()
        .into_iter()
        .collect()
}

/// The issue of a pitch trim variable that is none of `model`'s control variables, at
/// `$.trim.pitch_control` (the same check for analyses and studies).
pub fn pitch_control_issue(
    trim: &TrimSpec,
    model: &StickModel,
) -> Option<crate::model::ValidationIssue> {
    let controls = control_variables(model);
    match &trim.pitch_control {
        Some(name) if !controls.contains(name) => Some(crate::model::ValidationIssue {
            path: "$.trim.pitch_control".into(),
            code: "unknown_control_variable",
            expected: format!(
                "one of the model's control variables [{}]",
                controls.join(", ")
            ),
            found: format!("\"{name}\""),
        }),
        _ => None,
    }
}

/// One analysis request.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct AnalysisRequest {
    /// Format identifier: `flexloads/analysis/1`.
    #[schemars(extend("const" = ANALYSIS_SCHEMA))]
    pub schema: String,
    /// The stick model: a path (CLI) or stored model id (API), or the model inline.
    pub model: ModelSource,
    /// The flight condition of the trim and the gust encounter.
    pub flight: FlightSpec,
    /// The 1-cos gust.
    pub gust: GustSpec,
    /// The pitch trim variable; default: the model's first control variable in name order.
    #[serde(default, skip_serializing_if = "TrimSpec::is_default")]
    pub trim: TrimSpec,
    /// Which kinematics to run.
    #[serde(default)]
    pub kinematics: KinematicsChoice,
    /// Time integration and modelling options.
    #[serde(default)]
    pub options: AnalysisOptions,
}

/// Nonlinear increment Δ = M_NL − M_L of a station's peaks.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Increment {
    pub station: String,
    pub one_g: f64,
    pub max: f64,
    pub min: f64,
}

/// Result of an analysis request.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AnalysisResult {
    pub model: String,
    /// Altitude, density, every airspeed, dynamic pressure and the compressibility used.
    pub flight: FlightReport,
    /// The inputs' hashes and the code version, when the caller knows them (the CLI does).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub inputs: Option<Provenance>,
    pub runs: Vec<RunResult>,
    /// Present when both kinematics ran.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub nonlinear_increment: Vec<Increment>,
    pub assumptions: Vec<&'static str>,
    /// Unit of every numeric field with one outside `runs` (each run states its own), keyed by
    /// its path (`[]`: each element of an array).
    pub units: std::collections::BTreeMap<String, &'static str>,
}

/// Why an analysis failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum AnalysisError {
    /// The request itself is invalid ([`AnalysisRequest::issues`]).
    #[error("{} issue(s); first: {}", .0.len(), .0[0])]
    Invalid(Vec<crate::model::ValidationIssue>),
    #[error(transparent)]
    Model(#[from] AeroelasticError),
    #[error("$.gust: {0}")]
    Gust(#[from] GustError),
    #[error("$.flight: {0}")]
    Compressibility(#[from] CompressibilityError),
    #[error(
        "$.trim.pitch_control: \"{name}\" is not a control variable of the model; expected one \
         of [{}]", available.join(", ")
    )]
    UnknownPitchControl {
        name: String,
        available: Vec<String>,
    },
    #[error("trim ({kinematics:?}): {source}{}", divergence_note(.divergence))]
    Trim {
        kinematics: Kinematics,
        source: TrimError,
        /// The static divergence the flight point is past, when that explains the failure.
        divergence: Option<StaticDivergence>,
    },
    #[error("gust response ({kinematics:?}): {source}")]
    GustRun {
        kinematics: Kinematics,
        source: GustRunError,
    },
}

/// Runs a request whose model is already validated; returns the result and the full histories.
pub fn run_analysis(
    request: &AnalysisRequest,
    model: &ValidatedModel,
) -> Result<(AnalysisResult, Vec<GustResponse>), AnalysisError> {
    let issues = request.issues();
    if !issues.is_empty() {
        return Err(AnalysisError::Invalid(issues));
    }
    let o = &request.options;
    let flight = FlightPoint {
        density: request.flight.density,
        airspeed: request.flight.airspeed,
        load_factor: request.flight.load_factor,
        gravity: super::aeroelastic::STANDARD_GRAVITY,
    };
    let trim_options = request.trim.options(&control_variables(model.model()))?;
    let pg = request.flight.prandtl_glauert()?;
    let system =
        AeroelasticModel::compressible(model, flight, o.damping_ratio, o.vlm_correction, pg, None)?;
    let encounter = request.gust.encounter(flight.airspeed)?;
    let kinds: Vec<Kinematics> = match request.kinematics {
        KinematicsChoice::Linear => vec![Kinematics::Linear],
        KinematicsChoice::Nonlinear => vec![Kinematics::Nonlinear],
        KinematicsChoice::Both => vec![Kinematics::Linear, Kinematics::Nonlinear],
    };
    let options = GustRunOptions {
        step: o.step,
        duration: o.duration,
        spectral_radius: o.spectral_radius,
        ..GustRunOptions::default()
    };
    let mut runs = Vec::new();
    let mut histories = Vec::new();
    for kinematics in kinds {
        let t = trim(&system, kinematics, &trim_options).map_err(|source| AnalysisError::Trim {
            kinematics,
            divergence: divergence_behind(&system, &source),
            source,
        })?;
        let r = gust_response(model, &system, &t, encounter, &options)
            .map_err(|source| AnalysisError::GustRun { kinematics, source })?;
        runs.push(RunResult::new(&t.report, &r));
        histories.push(r);
    }
    let nonlinear_increment = match runs.as_slice() {
        [l, n] => l
            .stations
            .iter()
            .zip(&n.stations)
            .map(|(a, b)| Increment {
                station: a.station.clone(),
                one_g: b.one_g - a.one_g,
                max: b.max - a.max,
                min: b.min - a.min,
            })
            .collect(),
        _ => Vec::new(),
    };
    Ok((
        AnalysisResult {
            model: model.model().name.clone(),
            flight: request.flight.report(),
            inputs: None,
            runs,
            nonlinear_increment,
            assumptions: vec![
                "thrust equals drag: surge is held and no drag is modelled on the strips",
                match request.flight.compressibility_used() {
                    Compressibility::None => {
                        "unsteady strip theory (Wagner/Küssner lags, apparent mass) with vortex-lattice 3D lift slopes; incompressible"
                    }
                    Compressibility::PrandtlGlauert => {
                        "unsteady strip theory (Wagner/Küssner lags on the time scale β²s, incompressible apparent mass) with vortex-lattice 3D lift slopes; Prandtl–Glauert compressibility (Göthert's stretch on the lattice, 2π/β on uncorrected strips), subsonic to Mach 0.85"
                    }
                },
                "wing downwash at the tail: ε = (dε/dα)·ᾱ_w(t − l_t/V), dε/dα from the vortex lattice, on the tail strips as a flow angle (not in the stability analyses)",
                "linear runs: the nonlinear model linearised about the jig at the trimmed attitude and HTP setting",
                "Küssner lag states driven linearly by the gust velocity normal to the local relative wind",
            ],
            units: ["one_g", "max", "min"]
                .into_iter()
                .map(|f| (format!("nonlinear_increment[].{f}"), "N·m"))
                .chain(
                    super::flight_spec::FLIGHT_UNITS
                        .iter()
                        .map(|&(f, u)| (format!("flight.{f}"), u)),
                )
                .collect(),
        },
        histories,
    ))
}
