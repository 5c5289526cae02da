//! One axis of a study with its range (DESIGN §8): a preset `{"parameter": "wing_stiffness", …}`
//! or a generic `{"name", "unit", "deltas", …}` (issue 16), then baseline, bounds, step and
//! finite-difference scheme. Read through one flat object so that a wrong or unknown field is
//! named by its JSON path and the fields a parameter may have are listed.

use std::borrow::Cow;

use schemars::{JsonSchema, Schema, SchemaGenerator, json_schema};
use serde::{Deserialize, Serialize};

use super::definition::{MAX_POINTS_PER_PARAMETER, STEP_TOLERANCE, StudyError, invalid, require};
use super::delta::DeltaTemplate;
use super::parameter::{GenericParameter, Parameter, ParameterAxis};
use super::sensitivity::{Grid, Scheme};

/// Longest generic parameter name.
pub const MAX_NAME_LENGTH: usize = 64;

/// One design parameter and its range. Values are x_k = baseline + k·step for integers k with
/// lower ≤ x_k ≤ upper; (upper − baseline)/step and (baseline − lower)/step must be whole
/// numbers within [`STEP_TOLERANCE`], so the grid hits both bounds (up to the last bits of
/// baseline + k·step, which is used as computed: nothing is clipped or snapped).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "RangeFields", into = "RangeFields")]
pub struct ParameterRange {
    pub parameter: ParameterAxis,
    /// Free text naming the entry in results (e.g. two ranges of the same parameter).
    pub label: Option<String>,
    /// x₀, the value on the baseline design (the parameter's own baseline shares the analysis
    /// of the unchanged model with every other parameter).
    pub baseline: f64,
    pub lower: f64,
    pub upper: f64,
    /// Grid spacing h > 0, also the finite-difference step.
    pub step: f64,
    pub scheme: Scheme,
}

/// The JSON object of a range, preset and generic fields together.
#[derive(Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct RangeFields {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    parameter: Option<Parameter>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    name: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    unit: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    deltas: Option<Vec<DeltaTemplate>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    label: Option<String>,
    baseline: f64,
    lower: f64,
    upper: f64,
    step: f64,
    scheme: Scheme,
}

const FORMS: &str = "a preset {\"parameter\": one of wing_stiffness, wing_position, \
                     tail_position, engine_position_x, engine_position_y, engine_mass} or a \
                     generic parameter {\"name\", \"unit\", \"deltas\"}";

impl TryFrom<RangeFields> for ParameterRange {
    type Error = String;

    fn try_from(f: RangeFields) -> Result<Self, String> {
        let parameter = match (f.parameter, f.name, f.unit, f.deltas) {
            (Some(p), None, None, None) => ParameterAxis::Preset(p),
            (Some(_), ..) => {
                return Err(format!(
                    "`parameter` (a preset) with `name`, `unit` or `deltas` (a generic \
                     parameter): expected {FORMS}"
                ));
            }
            (None, Some(name), Some(unit), Some(deltas)) => {
                ParameterAxis::Generic(GenericParameter { name, unit, deltas })
            }
            (None, None, None, None) => {
                return Err(format!(
                    "missing field `parameter` or `name`: expected {FORMS}"
                ));
            }
            (None, name, unit, deltas) => {
                let missing: Vec<&str> = [
                    ("`name`", name.is_none()),
                    ("`unit`", unit.is_none()),
                    ("`deltas`", deltas.is_none()),
                ]
                .into_iter()
                .filter_map(|(n, absent)| absent.then_some(n))
                .collect();
                return Err(format!(
                    "missing field{} {} of a generic parameter {{\"name\", \"unit\", \"deltas\"}}",
                    if missing.len() > 1 { "s" } else { "" },
                    missing.join(" and ")
                ));
            }
        };
        Ok(ParameterRange {
            parameter,
            label: f.label,
            baseline: f.baseline,
            lower: f.lower,
            upper: f.upper,
            step: f.step,
            scheme: f.scheme,
        })
    }
}

impl From<ParameterRange> for RangeFields {
    fn from(r: ParameterRange) -> Self {
        let (parameter, name, unit, deltas) = match r.parameter {
            ParameterAxis::Preset(p) => (Some(p), None, None, None),
            ParameterAxis::Generic(g) => (None, Some(g.name), Some(g.unit), Some(g.deltas)),
        };
        RangeFields {
            parameter,
            name,
            unit,
            deltas,
            label: r.label,
            baseline: r.baseline,
            lower: r.lower,
            upper: r.upper,
            step: r.step,
            scheme: r.scheme,
        }
    }
}

/// A Table 1 preset on its range.
#[allow(dead_code)]
#[derive(JsonSchema)]
#[serde(deny_unknown_fields)]
struct PresetRange {
    parameter: Parameter,
    #[serde(flatten)]
    range: RangeSchema,
}

/// A generic parameter on its range.
#[allow(dead_code)]
#[derive(JsonSchema)]
#[serde(deny_unknown_fields)]
struct GenericRange {
    /// Names the axis in results, CSV and figures: letters, digits, `_` and `-`.
    name: String,
    /// Unit of the value x (free text, e.g. `m`, `kg/kg`).
    unit: String,
    /// Applied in order at every value x; numeric fields are constants or {"a", "b"}: a + b·x.
    deltas: Vec<DeltaTemplate>,
    #[serde(flatten)]
    range: RangeSchema,
}

#[allow(dead_code)]
#[derive(JsonSchema)]
struct RangeSchema {
    /// Free text naming the entry in results.
    #[serde(default)]
    label: Option<String>,
    /// x₀, the value on the baseline design.
    baseline: f64,
    lower: f64,
    upper: f64,
    /// Grid spacing h > 0, also the finite-difference step.
    step: f64,
    scheme: Scheme,
}

impl JsonSchema for ParameterRange {
    fn schema_name() -> Cow<'static, str> {
        "ParameterRange".into()
    }

    fn json_schema(g: &mut SchemaGenerator) -> Schema {
        let preset = g.subschema_for::<PresetRange>();
        let generic = g.subschema_for::<GenericRange>();
        json_schema!({
            "description": "One design parameter and its range: x_k = baseline + k·step within \
                            [lower, upper]; a Table 1 preset or a generic parameter.",
            "oneOf": [preset, generic]
        })
    }
}

impl ParameterRange {
    /// Checks a generic parameter's name and deltas; `path` is the entry's JSON path.
    fn check_axis(&self, path: &str) -> Result<(), StudyError> {
        let ParameterAxis::Generic(g) = &self.parameter else {
            return Ok(());
        };
        let valid = |c: char| c.is_alphanumeric() || c == '_' || c == '-';
        if g.name.is_empty()
            || g.name.chars().count() > MAX_NAME_LENGTH
            || !g.name.chars().all(valid)
        {
            return Err(invalid(
                format!("{path}.name"),
                format!("\"{}\"", g.name),
                &format!("1 to {MAX_NAME_LENGTH} letters, digits, `_` or `-`"),
            ));
        }
        if g.deltas.is_empty() {
            return Err(invalid(
                format!("{path}.deltas"),
                "[]",
                "at least one delta",
            ));
        }
        Ok(())
    }

    /// The grid of this range; `path` is the entry's JSON path (`$.parameters[2]`).
    pub fn grid(&self, path: &str) -> Result<Grid, StudyError> {
        self.check_axis(path)?;
        for (name, v) in [
            ("baseline", self.baseline),
            ("lower", self.lower),
            ("upper", self.upper),
            ("step", self.step),
        ] {
            require(
                v.is_finite(),
                &format!("{path}.{name}"),
                v,
                "a finite number",
            )?;
        }
        require(
            self.step > 0.0,
            &format!("{path}.step"),
            self.step,
            "a positive step",
        )?;
        require(
            self.lower <= self.baseline,
            &format!("{path}.lower"),
            self.lower,
            "lower ≤ baseline",
        )?;
        require(
            self.upper >= self.baseline,
            &format!("{path}.upper"),
            self.upper,
            "upper ≥ baseline",
        )?;
        let steps = |bound: &'static str, distance: f64| {
            let q = distance / self.step;
            let n = q.round();
            if (q - n).abs() > STEP_TOLERANCE {
                Err(StudyError::NotMultipleOfStep {
                    path: format!("{path}.step"),
                    bound,
                    quotient: q,
                })
            } else if n > MAX_POINTS_PER_PARAMETER as f64 {
                Err(invalid(
                    format!("{path}.step"),
                    self.step,
                    &format!("at most {MAX_POINTS_PER_PARAMETER} grid points"),
                ))
            } else {
                Ok(n as i64)
            }
        };
        let grid = Grid {
            baseline: self.baseline,
            step: self.step,
            k_min: -steps("lower", self.baseline - self.lower)?,
            k_max: steps("upper", self.upper - self.baseline)?,
        };
        if grid.len() > MAX_POINTS_PER_PARAMETER {
            return Err(invalid(
                format!("{path}.step"),
                self.step,
                &format!("at most {MAX_POINTS_PER_PARAMETER} grid points"),
            ));
        }
        let (need_lo, need_hi) = self.scheme.reach(1);
        for (need, have, side) in [
            (need_lo, grid.k_min, "minus"),
            (need_hi, grid.k_max, "plus"),
        ] {
            if need != 0 && need.abs() > have.abs() {
                return Err(StudyError::SchemeOutOfRange {
                    path: format!("{path}.scheme"),
                    scheme: self.scheme,
                    side,
                });
            }
        }
        Ok(grid)
    }
}
