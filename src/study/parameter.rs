//! What a study axis varies (DESIGN §8, issue 16): a generic parameter — a name, a unit and
//! deltas whose numeric fields are linear maps of the value x — or one of the paper's Table 1
//! presets, which expand into the generic form so that one code path evaluates both.

use std::borrow::Cow;

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use super::delta::{DeltaTemplate, DesignDelta};
use super::linear::Linear;
use crate::model::StickModel;

/// Component names of the DESIGN §3 convention (those of the reference aircraft GBJ), which
/// the presets act on.
pub mod names {
    pub const WING_RIGHT: &str = "wing_right";
    pub const WING_LEFT: &str = "wing_left";
    pub const VTP: &str = "vtp";
    pub const HTP_RIGHT: &str = "htp_right";
    pub const HTP_LEFT: &str = "htp_left";
    pub const ENGINE_RIGHT: &str = "engine_right";
    pub const ENGINE_LEFT: &str = "engine_left";
}

/// The design parameters of the paper's Table 1 (DESIGN §8), each mapping a value on its study
/// axis to deltas on a model with the conventional component names.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Parameter {
    /// Î₁₁ of both wings (all components of kind `wing`); baseline 1.
    WingStiffness,
    /// Δx of both wings relative to the fuselage attachment [m]; baseline 0.
    WingPosition,
    /// Δx of the tail assembly (VTP + both HTP halves) [m]; baseline 0.
    TailPosition,
    /// Δx of both engines [m]; baseline 0.
    EnginePositionX,
    /// Δy of the engines, outboard positive, symmetric [m]; baseline 0.
    EnginePositionY,
    /// Relative change ΔM/M of both engines' mass (0.05 = +5 %); baseline 0.
    EngineMass,
}

impl Parameter {
    /// The name in JSON, results and figures.
    pub fn name(self) -> &'static str {
        match self {
            Parameter::WingStiffness => "wing_stiffness",
            Parameter::WingPosition => "wing_position",
            Parameter::TailPosition => "tail_position",
            Parameter::EnginePositionX => "engine_position_x",
            Parameter::EnginePositionY => "engine_position_y",
            Parameter::EngineMass => "engine_mass",
        }
    }

    /// Unit of the value.
    pub fn unit(self) -> &'static str {
        match self {
            Parameter::WingStiffness => "-",
            Parameter::EngineMass => "kg/kg",
            _ => "m",
        }
    }

    /// Value of the parameter on the unchanged model.
    pub fn baseline(self) -> f64 {
        match self {
            Parameter::WingStiffness => 1.0,
            _ => 0.0,
        }
    }

    /// The preset's deltas as linear maps of the value x.
    pub fn template(self) -> Vec<DeltaTemplate> {
        use names::*;
        let list = |names: &[&str]| names.iter().map(|s| s.to_string()).collect();
        let zero = Linear::constant(0.0);
        let x = Linear::value();
        match self {
            Parameter::WingStiffness => vec![DesignDelta::WingStiffness {
                components: Vec::new(),
                normalised_i11: x,
            }],
            Parameter::WingPosition => vec![DesignDelta::Translate {
                components: list(&[WING_RIGHT, WING_LEFT]),
                offset: [x, zero, zero],
            }],
            Parameter::TailPosition => vec![DesignDelta::Translate {
                components: list(&[VTP, HTP_RIGHT, HTP_LEFT]),
                offset: [x, zero, zero],
            }],
            Parameter::EnginePositionX => vec![DesignDelta::Translate {
                components: list(&[ENGINE_RIGHT, ENGINE_LEFT]),
                offset: [x, zero, zero],
            }],
            Parameter::EnginePositionY => vec![DesignDelta::TranslateSymmetric {
                components: [ENGINE_RIGHT.into(), ENGINE_LEFT.into()],
                offset: [zero, x, zero],
            }],
            Parameter::EngineMass => [ENGINE_RIGHT, ENGINE_LEFT]
                .into_iter()
                .map(|c| DesignDelta::ScaleMass {
                    component: c.into(),
                    mass: None,
                    factor: Linear { a: 1.0, b: 1.0 },
                })
                .collect(),
        }
    }

    /// The generic parameter the preset expands into.
    pub fn generic(self) -> GenericParameter {
        GenericParameter {
            name: self.name().into(),
            unit: self.unit().into(),
            deltas: self.template(),
        }
    }

    /// The deltas that set the parameter to `value`; at the baseline value they leave the
    /// model bit-identical.
    pub fn deltas(self, value: f64) -> Vec<DesignDelta> {
        self.generic().deltas(value)
    }
}

/// A study axis defined by the user: deltas whose numeric fields are linear maps of x.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct GenericParameter {
    /// Names the axis in results, CSV and figures: letters, digits, `_` and `-`.
    pub name: String,
    /// Unit of the value x (free text, e.g. `m`, `kg/kg`).
    pub unit: String,
    /// Applied in order at every value x; should leave the model unchanged at the baseline.
    pub deltas: Vec<DeltaTemplate>,
}

impl GenericParameter {
    /// The deltas at value `x`.
    pub fn deltas(&self, x: f64) -> Vec<DesignDelta> {
        self.deltas.iter().map(|d| d.at(x)).collect()
    }
}

/// A preset of the paper's Table 1 or a generic parameter.
#[derive(Debug, Clone, PartialEq)]
pub enum ParameterAxis {
    Preset(Parameter),
    Generic(GenericParameter),
}

impl ParameterAxis {
    pub fn name(&self) -> &str {
        match self {
            ParameterAxis::Preset(p) => p.name(),
            ParameterAxis::Generic(g) => &g.name,
        }
    }

    pub fn unit(&self) -> &str {
        match self {
            ParameterAxis::Preset(p) => p.unit(),
            ParameterAxis::Generic(g) => &g.unit,
        }
    }

    /// The preset, if the axis is one.
    pub fn preset(&self) -> Option<Parameter> {
        match self {
            ParameterAxis::Preset(p) => Some(*p),
            ParameterAxis::Generic(_) => None,
        }
    }

    /// The generic form: a preset's expansion, or the parameter itself.
    pub fn generic(&self) -> Cow<'_, GenericParameter> {
        match self {
            ParameterAxis::Preset(p) => Cow::Owned(p.generic()),
            ParameterAxis::Generic(g) => Cow::Borrowed(g),
        }
    }
}

impl From<Parameter> for ParameterAxis {
    fn from(p: Parameter) -> Self {
        ParameterAxis::Preset(p)
    }
}

/// A name that the model does not have, located by JSON path.
#[derive(Debug, Clone, PartialEq)]
pub struct UnknownName {
    /// Path relative to the parameter entry: `.deltas[0].components[1]`, or `.parameter`.
    pub path: String,
    pub found: String,
    pub expected: String,
}

/// Checks that every component and lumped mass the axis names exists in `model`.
pub fn check_names(axis: &ParameterAxis, model: &StickModel) -> Result<(), UnknownName> {
    let generic = axis.generic();
    for (j, d) in generic.deltas.iter().enumerate() {
        for (field, name) in d.component_names() {
            if model.components.iter().any(|c| c.name == name) {
                continue;
            }
            let known: Vec<&str> = model.components.iter().map(|c| c.name.as_str()).collect();
            return Err(match axis {
                ParameterAxis::Preset(p) => UnknownName {
                    path: ".parameter".into(),
                    found: format!("\"{}\" (component \"{name}\" is absent)", p.name()),
                    expected: format!(
                        "a preset whose components the model has ({}), or a generic parameter \
                         naming the model's components: {}",
                        preset_components(*p).join(", "),
                        known.join(", ")
                    ),
                },
                ParameterAxis::Generic(_) => UnknownName {
                    path: format!(".deltas[{j}]{field}"),
                    found: format!("\"{name}\""),
                    expected: format!("a component of the model: {}", known.join(", ")),
                },
            });
        }
        if let Some((component, mass)) = d.mass_name() {
            let masses: Vec<&str> = model
                .components
                .iter()
                .filter(|c| c.name == component)
                .flat_map(|c| c.masses.iter().map(|m| m.id.as_str()))
                .collect();
            if !masses.contains(&mass) {
                let list = if masses.is_empty() {
                    "none".to_string()
                } else {
                    masses.join(", ")
                };
                return Err(UnknownName {
                    path: format!(".deltas[{j}].mass"),
                    found: format!("\"{mass}\""),
                    expected: format!("a lumped mass of component \"{component}\": {list}"),
                });
            }
        }
    }
    Ok(())
}

fn preset_components(p: Parameter) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    for d in p.template() {
        for (_, n) in d.component_names() {
            if !out.iter().any(|o| o == n) {
                out.push(n.to_string());
            }
        }
    }
    if out.is_empty() {
        out.push("components of kind wing".into());
    }
    out
}
