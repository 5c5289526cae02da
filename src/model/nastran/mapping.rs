//! The components mapping document (`--components MAP.json`): which grids, PBARs and CAERO1
//! panels form which named component, and the stick-model data Nastran has no card for (node,
//! element and mass names, section mass offsets and boxes, airfoils and twist, connection and
//! monitoring-station names). Every field but the components' names and kinds is optional;
//! `docs/nastran.md` describes the document.

use std::collections::BTreeMap;

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use super::import_error::ImportError;
use crate::model::{Airfoil, ComponentKind, ThinWalledBox};

/// The mapping document: which grids (and CAERO1 panels) form which named component.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ComponentMap {
    /// Model name (the CLI's `--name` wins).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub description: Option<String>,
    pub components: Vec<MappedComponent>,
    /// AESURF label → control variable, e.g. `"ELE-RIG": "elevator"`.
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub controls: BTreeMap<String, String>,
    /// PBAR ID → the section data a PBAR does not hold.
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub sections: BTreeMap<i64, SectionExtras>,
    /// RBE2 ID (with one dependent grid) → connection name (default `rbe2_<EID>_<GM>`).
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub connections: BTreeMap<i64, String>,
    /// MONPNT1 name → monitoring-station name (default: the MONPNT1 name as written).
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub monitoring_stations: BTreeMap<String, String>,
}

/// One component of the mapping document.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct MappedComponent {
    pub name: String,
    pub kind: ComponentKind,
    /// GRID IDs: single IDs or inclusive ranges `[first, last]`.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub grids: Vec<IdItem>,
    /// PBAR IDs: the grids of every CBAR with one of these properties join the component.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub pbar: Vec<IdItem>,
    /// CAERO1 IDs carried by this component (others go to the nearest beam).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub caero: Vec<IdItem>,
    /// Airfoil of its stations (default: c_lα = 2π, α₀ = 0, c_m0 = 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub airfoil: Option<Airfoil>,
    /// GRID ID → node id (default: the GRID ID).
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub nodes: BTreeMap<i64, String>,
    /// CBAR ID → element id (default: the CBAR ID).
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub elements: BTreeMap<i64, String>,
    /// CONM2 ID → lumped-mass id (default: the CONM2 ID).
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub masses: BTreeMap<i64, String>,
    /// Lifting surfaces spelt out panel by panel. When any component lists them, every CAERO1
    /// of the deck must be in one, and the stations are exactly the panels' span divisions.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub lifting_surfaces: Vec<MappedSurface>,
}

/// A lifting surface as a chain of CAERO1 panels from root to tip.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct MappedSurface {
    pub name: String,
    /// CAERO1 IDs, root to tip; each panel's P1–X12 edge is on the root side and its P4–X43
    /// edge is where the next panel starts.
    pub caero: Vec<i64>,
    /// Twist and airfoil per station (one per span division, root to tip); empty: zero twist
    /// and the component's airfoil everywhere.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub stations: Vec<MappedStation>,
}

/// What a CAERO1 edge does not say about a station.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct MappedStation {
    #[serde(default)]
    pub twist_deg: f64,
    /// Default: the component's airfoil.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub airfoil: Option<Airfoil>,
}

/// Section data without a PBAR/MAT1 field.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SectionExtras {
    /// Chordwise offset of the section CG from the beam axis [m] (the stick model's).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub cg_offset: f64,
    /// Torsional mass moment of inertia per length about the section's CG line [kg·m²/m].
    #[serde(default, skip_serializing_if = "is_zero")]
    pub torsional_inertia: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub thin_walled_box: Option<ThinWalledBox>,
}

fn is_zero(x: &f64) -> bool {
    *x == 0.0
}

impl SectionExtras {
    /// True when the section has nothing beyond its PBAR.
    pub fn is_empty(&self) -> bool {
        self == &SectionExtras::default()
    }
}

/// An ID or an inclusive range of IDs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(untagged)]
pub enum IdItem {
    One(i64),
    Range([i64; 2]),
}

impl IdItem {
    /// True if `id` is this ID or lies in this range.
    pub fn contains(self, id: i64) -> bool {
        match self {
            IdItem::One(i) => i == id,
            IdItem::Range([a, b]) => (a..=b).contains(&id),
        }
    }

    /// The IDs of `ids` this item selects; an error message if it selects none or is reversed.
    pub(crate) fn select<'a>(
        self,
        ids: impl Iterator<Item = &'a i64>,
        what: &str,
    ) -> Result<Vec<i64>, String> {
        if let IdItem::Range([a, b]) = self
            && a > b
        {
            return Err(format!(
                "a range [first, last] with first ≤ last, not [{a}, {b}]"
            ));
        }
        let out: Vec<i64> = ids.copied().filter(|&i| self.contains(i)).collect();
        if out.is_empty() {
            return Err(match self {
                IdItem::One(i) => format!("no {what} {i} in the deck"),
                IdItem::Range([a, b]) => format!("no {what} with an ID in [{a}, {b}]"),
            });
        }
        Ok(out)
    }

    /// Sorted IDs as items: runs of consecutive IDs as ranges, others alone.
    pub fn compress(ids: &[i64]) -> Vec<IdItem> {
        let mut out = Vec::new();
        let mut k = 0;
        while k < ids.len() {
            let mut end = k;
            while end + 1 < ids.len() && ids[end + 1] == ids[end] + 1 {
                end += 1;
            }
            out.push(if end > k {
                IdItem::Range([ids[k], ids[end]])
            } else {
                IdItem::One(ids[k])
            });
            k = end + 1;
        }
        out
    }
}

impl ComponentMap {
    /// Parses a mapping document, naming the JSON path of any malformed or unknown field.
    pub fn from_json_str(text: &str) -> Result<ComponentMap, ImportError> {
        crate::model::read_document::<ComponentMap>(text.as_bytes()).map_err(|issue| {
            ImportError::Mapping {
                path: issue.path.clone(),
                message: format!(
                    "expected {}, found {} [{}]",
                    issue.expected, issue.found, issue.code
                ),
            }
        })
    }

    /// True when the lifting surfaces are spelt out (some component lists them).
    pub fn maps_surfaces(&self) -> bool {
        self.components
            .iter()
            .any(|c| !c.lifting_surfaces.is_empty())
    }
}
