//! What a study monitors (issue 16, deliverable 2): one or several quantities — a section load
//! at a monitoring station (bending, in-plane bending, torsion, shear; Fx … Mz in a station's
//! own axes) or the deflection of a lifting-surface tip — each with its own sensitivities,
//! errors, verdicts and ranking. Without `monitor` a study monitors the out-of-plane bending
//! moment at the wing root, as before.
//! Sign conventions and axes are those of the analysis results ([`crate::analysis::Quantity`]).

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use crate::analysis::Quantity;
use crate::model::{StickModel, ValidationIssue};

/// One monitored quantity as a study names it.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct MonitorSpec {
    /// The monitoring station (a `monitoring_stations[].name` of the model) of a section load;
    /// required for every quantity but `tip_deflection`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub station: Option<String>,
    /// The lifting-surface tip of a `tip_deflection`: `{component}_tip`, with `_right` or
    /// `_left` when the wing or tail component spans both sides (the `tips[].tip` names of an
    /// analysis result).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tip: Option<String>,
    /// The quantity monitored there.
    pub quantity: Quantity,
}

/// A monitored quantity resolved against the model.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Monitor {
    /// The station of a section load.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub station: Option<String>,
    /// The tip of a tip deflection.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tip: Option<String>,
    pub quantity: Quantity,
    /// SI unit of its values.
    pub unit: String,
}

impl Monitor {
    fn new(spec: &MonitorSpec) -> Monitor {
        Monitor {
            station: spec.station.clone(),
            tip: spec.tip.clone(),
            quantity: spec.quantity,
            unit: spec.quantity.unit().into(),
        }
    }

    /// The station or tip name.
    pub fn location(&self) -> &str {
        self.station
            .as_deref()
            .or(self.tip.as_deref())
            .unwrap_or_default()
    }

    /// `wing_root_right torsion` — for titles, file names and messages.
    pub fn label(&self) -> String {
        format!("{} {}", self.location(), self.quantity.name())
    }
}

/// The wing-root station of a model's station names: `wing_root_right` if present, else the
/// first station whose name starts with `wing_root`, else the first station.
pub fn root_station(names: &[String]) -> Option<String> {
    names
        .iter()
        .find(|n| *n == "wing_root_right")
        .or_else(|| names.iter().find(|n| n.starts_with("wing_root")))
        .or_else(|| names.first())
        .cloned()
}

/// What `monitor` may hold that needs no model: at least one entry, a station for a load and a
/// tip for a tip deflection (not both), no entry twice.
pub fn monitor_issues(monitor: Option<&[MonitorSpec]>) -> Vec<ValidationIssue> {
    let Some(specs) = monitor else {
        return Vec::new();
    };
    let mut out = Vec::new();
    if specs.is_empty() {
        out.push(ValidationIssue {
            path: "$.monitor".into(),
            code: "empty_list",
            expected: "at least one monitored quantity (omit `monitor` for the wing-root \
                       bending moment)"
                .into(),
            found: "an empty list".into(),
        });
    }
    for (i, s) in specs.iter().enumerate() {
        let path = format!("$.monitor[{i}]");
        let q = s.quantity.name();
        let (needed, other, given, extra) = if s.quantity.at_station() {
            ("station", "tip", &s.station, &s.tip)
        } else {
            ("tip", "station", &s.tip, &s.station)
        };
        if given.is_none() {
            out.push(ValidationIssue {
                path: format!("{path}.{needed}"),
                code: "missing_field",
                expected: format!("the {needed} whose {q} is monitored"),
                found: "no value".into(),
            });
        }
        if let Some(x) = extra {
            out.push(ValidationIssue {
                path: format!("{path}.{other}"),
                code: "invalid_value",
                expected: format!("no {other} for a {q} (it is monitored at a {needed})"),
                found: format!("\"{x}\""),
            });
        }
        if let Some(j) = specs[..i].iter().position(|t| t == s) {
            out.push(ValidationIssue {
                path,
                code: "duplicate_monitor",
                expected: "each monitored quantity once".into(),
                found: format!("the quantity of $.monitor[{j}] again"),
            });
        }
    }
    out
}

/// The monitored quantities of a study about `model`: `monitor` with every name checked against
/// the model's stations and its lifting-surface tips (`tips`, computed only when a tip is
/// named), or the wing-root bending moment when `monitor` is absent.
pub fn resolve_monitors(
    monitor: Option<&[MonitorSpec]>,
    model: &StickModel,
    tips: impl FnOnce() -> Vec<String>,
) -> Result<Vec<Monitor>, Vec<ValidationIssue>> {
    let stations: Vec<String> = model
        .monitoring_stations
        .iter()
        .map(|s| s.name.clone())
        .collect();
    let Some(specs) = monitor else {
        return match root_station(&stations) {
            Some(station) => Ok(vec![Monitor::new(&MonitorSpec {
                station: Some(station),
                tip: None,
                quantity: Quantity::BendingMoment,
            })]),
            None => Err(vec![ValidationIssue {
                path: "$.model.monitoring_stations".into(),
                code: "empty_list",
                expected: "a monitoring station (a study monitors the wing-root bending \
                           moment unless `monitor` names another quantity)"
                    .into(),
                found: "no monitoring stations".into(),
            }]),
        };
    };
    let tip_names = if specs.iter().any(|s| s.tip.is_some()) {
        tips()
    } else {
        Vec::new()
    };
    let mut issues = Vec::new();
    for (i, s) in specs.iter().enumerate() {
        if let Some(name) = &s.station
            && !stations.contains(name)
        {
            issues.push(unknown(
                i,
                "station",
                name,
                "monitoring stations",
                &stations,
            ));
        }
        if let Some(station) = &s.station
            && s.quantity.in_station_axes()
            && model
                .monitoring_stations
                .iter()
                .any(|m| &m.name == station && m.axes.is_none())
        {
            issues.push(ValidationIssue {
                path: format!("$.monitor[{i}].quantity"),
                code: "invalid_value",
                expected: format!(
                    "a load in the element axes (bending_moment, in_plane_moment, torsion, \
                     shear): station \"{station}\" has no axes of its own"
                ),
                found: format!("\"{}\"", s.quantity.name()),
            });
        }
        if let Some(name) = &s.tip
            && !tip_names.contains(name)
        {
            issues.push(unknown(i, "tip", name, "lifting-surface tips", &tip_names));
        }
    }
    if issues.is_empty() {
        Ok(specs.iter().map(Monitor::new).collect())
    } else {
        Err(issues)
    }
}

fn unknown(i: usize, field: &str, name: &str, what: &str, names: &[String]) -> ValidationIssue {
    ValidationIssue {
        path: format!("$.monitor[{i}].{field}"),
        code: if field == "station" {
            "unknown_station"
        } else {
            "unknown_tip"
        },
        expected: format!("one of the model's {what} [{}]", names.join(", ")),
        found: format!("\"{name}\""),
    }
}
