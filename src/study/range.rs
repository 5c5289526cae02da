//! One axis of a study with its range (DESIGN §8): a preset `{"parameter": "wing_stiffness", …}`
//! or a generic `{"name", "unit", "deltas", …}` (issue 16), then baseline, bounds, step and
//! finite-difference scheme. Read through one flat object so that a wrong or unknown field is
//! named by its JSON path and the fields a parameter may have are listed.

use std::borrow::Cow;

use schemars::{JsonSchema, Schema, SchemaGenerator, json_schema};
use serde::{Deserialize, Serialize};

use super::delta::DeltaTemplate;
use super::error::StudyError;
use super::parameter::{GenericParameter, Parameter, ParameterAxis};
use super::sensitivity::{Grid, Scheme};
use crate::analysis::Issues;
use crate::model::{ValidationIssue, coded};

/// Largest |(bound − baseline)/step| − integer accepted as "a whole number of steps".
pub const STEP_TOLERANCE: f64 = 1e-9;
/// Most grid points one parameter may expand into.
pub const MAX_POINTS_PER_PARAMETER: usize = 1001;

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

const FORMS: &str = "an entry is a preset (`parameter`) or a generic parameter (`name`, `unit` \
                     and `deltas`)";

impl TryFrom<RangeFields> for ParameterRange {
    type Error = String;

    fn try_from(f: RangeFields) -> Result<Self, String> {
        let parameter = match (f.parameter, f.name, f.unit, f.deltas) {
            (Some(p), None, None, None) => ParameterAxis::Preset(p),
            (Some(_), ..) => {
                return Err(coded(
                    "mixed_parameter_forms",
                    "`parameter` (a preset) together with `name`, `unit` or `deltas` (a generic \
                     parameter)",
                ));
            }
            (None, Some(name), Some(unit), Some(deltas)) => {
                ParameterAxis::Generic(GenericParameter { name, unit, deltas })
            }
            (None, None, None, None) => {
                return Err(coded(
                    "missing_parameter_form",
                    format!("neither `parameter` nor `name`, `unit` and `deltas`: {FORMS}"),
                ));
            }
            (None, name, unit, _) => {
                let missing = if name.is_none() {
                    "name"
                } else if unit.is_none() {
                    "unit"
                } else {
                    "deltas"
                };
                return Err(format!("missing field `{missing}`"));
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
    /// One of the paper's Table 1 parameters, acting on GBJ's component names.
    parameter: Parameter,
    #[serde(flatten)]
    range: RangeSchema,
}

/// A generic parameter on its range.
#[allow(dead_code)]
#[derive(JsonSchema)]
#[serde(deny_unknown_fields)]
struct GenericRange {
    /// Names the axis in results, CSV and figures: ASCII letters, digits, `_` and `-`.
    #[schemars(length(min = 1, max = 64), regex(pattern = r"^[A-Za-z0-9_-]+$"))]
    name: String,
    /// Unit of the value x (free text, e.g. `m`, `kg/kg`).
    unit: String,
    /// Applied in order at every value x; numeric fields are constants or {"a", "b"}: a + b·x.
    #[schemars(length(min = 1))]
    deltas: Vec<DeltaTemplate>,
    #[serde(flatten)]
    range: RangeSchema,
}

#[allow(dead_code)]
#[derive(JsonSchema)]
struct RangeSchema {
    /// Free text naming the entry in results (e.g. two ranges of the same parameter).
    #[serde(default)]
    label: Option<String>,
    /// x₀, the value on the baseline design, in the parameter's unit.
    baseline: f64,
    /// Smallest value x, ≤ baseline and a whole number of steps below it, in the parameter's
    /// unit.
    lower: f64,
    /// Largest value x, ≥ baseline and a whole number of steps above it, in the parameter's
    /// unit.
    upper: f64,
    /// Grid spacing h, also the finite-difference step, in the parameter's unit.
    #[schemars(extend("exclusiveMinimum" = 0))]
    step: f64,
    /// Finite-difference scheme of ζ at the baseline.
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
    /// Every problem of the entry at `path` (`$.parameters[2]`), all at once.
    pub fn issues(&self, path: &str) -> Vec<ValidationIssue> {
        self.checked_grid(path).err().unwrap_or_default()
    }

    /// The grid of this range; `path` is the entry's JSON path (`$.parameters[2]`).
    pub fn grid(&self, path: &str) -> Result<Grid, StudyError> {
        self.checked_grid(path)
            .map_err(|issues| StudyError::Invalid { issues })
    }

    /// The grid, or every issue of the entry: first those of single fields, then (if there
    /// are none) whole steps to the bounds and the points the scheme needs.
    fn checked_grid(&self, path: &str) -> Result<Grid, Vec<ValidationIssue>> {
        let mut i = Issues::new(path);
        if let ParameterAxis::Generic(g) = &self.parameter {
            let valid = |c: char| c.is_ascii_alphanumeric() || c == '_' || c == '-';
            if g.name.is_empty()
                || g.name.chars().count() > MAX_NAME_LENGTH
                || !g.name.chars().all(valid)
            {
                i.push(
                    ".name",
                    "invalid_name",
                    &format!("1 to {MAX_NAME_LENGTH} ASCII letters, digits, `_` or `-`"),
                    format!("\"{}\"", g.name),
                );
            }
            if g.deltas.is_empty() {
                i.push(".deltas", "empty_list", "at least one delta", "[]".into());
            }
        }
        for (name, v) in [
            ("baseline", self.baseline),
            ("lower", self.lower),
            ("upper", self.upper),
        ] {
            i.number(&format!(".{name}"), v, true, "a finite number");
        }
        i.number(".step", self.step, self.step > 0.0, "a step > 0");
        if self.lower.is_finite() && self.baseline.is_finite() && self.lower > self.baseline {
            i.push(
                ".lower",
                "bounds_order",
                "lower ≤ baseline",
                format!("{} > baseline {}", self.lower, self.baseline),
            );
        }
        if self.upper.is_finite() && self.baseline.is_finite() && self.upper < self.baseline {
            i.push(
                ".upper",
                "bounds_order",
                "upper ≥ baseline",
                format!("{} < baseline {}", self.upper, self.baseline),
            );
        }
        if !i.list.is_empty() {
            return Err(i.list);
        }
        let mut k = [0.0f64; 2];
        for (slot, bound, distance) in [
            (0, "lower", self.baseline - self.lower),
            (1, "upper", self.upper - self.baseline),
        ] {
            let q = distance / self.step;
            let n = q.round();
            if (q - n).abs() > STEP_TOLERANCE {
                i.push(
                    ".step",
                    "not_multiple_of_step",
                    &format!(
                        "a step that divides |{bound} − baseline| into a whole number of steps \
                         (within {STEP_TOLERANCE:e})"
                    ),
                    format!("|{bound} − baseline|/step = {}", q.abs()),
                );
            } else {
                k[slot] = n.abs();
            }
        }
        let points = k[0] + k[1] + 1.0;
        if i.list.is_empty() && points > MAX_POINTS_PER_PARAMETER as f64 {
            i.push(
                ".step",
                "too_many_points",
                &format!("at most {MAX_POINTS_PER_PARAMETER} grid points"),
                format!("{points} points for step {}", self.step),
            );
        }
        if !i.list.is_empty() {
            return Err(i.list);
        }
        let grid = Grid {
            baseline: self.baseline,
            step: self.step,
            // Whole numbers below MAX_POINTS_PER_PARAMETER: exact as integers.
            k_min: -(k[0] as i64),
            k_max: k[1] as i64,
        };
        let (need_lo, need_hi) = self.scheme.reach(1);
        for (need, have, side) in [
            (need_lo, grid.k_min, "minus"),
            (need_hi, grid.k_max, "plus"),
        ] {
            if need != 0 && need.abs() > have.abs() {
                let scheme = format!("{:?}", self.scheme).to_lowercase();
                i.push(
                    ".scheme",
                    "scheme_out_of_range",
                    &format!("a range with the grid point at baseline {side} one step that the {scheme} scheme needs"),
                    format!("the {scheme} scheme on a range without it"),
                );
            }
        }
        if i.list.is_empty() {
            Ok(grid)
        } else {
            Err(i.list)
        }
    }
}
