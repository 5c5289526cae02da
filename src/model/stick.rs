//! The stick-model exchange format `flexloads/stick-model/1` (DESIGN §3).
//!
//! These are the types a design tool sends: components owning nodes, beams, lumped masses and
//! lifting surfaces, plus the rigid connections between components. They carry no derived state;
//! [`crate::model::validate`] turns them into a [`crate::model::ValidatedModel`].

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use super::units::UnitSystem;

/// Schema identifier every stick-model document must carry.
pub const STICK_MODEL_SCHEMA: &str = "flexloads/stick-model/1";

/// A whole aircraft (or wind-tunnel wing) as beams, masses and lifting surfaces.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct StickModel {
    /// Format identifier: `flexloads/stick-model/1`.
    #[schemars(extend("const" = STICK_MODEL_SCHEMA))]
    pub schema: String,
    /// Name of the aircraft or wing (shown in results and figures).
    pub name: String,
    /// Free text: origin, variant, licence.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub description: Option<String>,
    /// Consistent unit system of every dimensional value in the document; the units in
    /// brackets in these descriptions are those of `si`.
    #[serde(default)]
    pub units: UnitSystem,
    /// The parts of the aircraft, each with its own nodes, beams, masses and surfaces.
    #[schemars(length(min = 1))]
    pub components: Vec<Component>,
    /// Rigid links between nodes of different components.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub connections: Vec<Connection>,
    /// How the model is supported: free flying (default) or clamped.
    #[serde(default)]
    pub boundary: Boundary,
    /// Where section loads are recovered (wing roots, spanwise stations…).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub monitoring_stations: Vec<MonitoringStation>,
}

/// What a component is; design deltas and the model summary use it to find wings and tails.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum ComponentKind {
    /// Fuselage beam.
    Fuselage,
    /// One wing half (the wing-stiffness preset acts on every component of this kind).
    Wing,
    /// One horizontal-tail half.
    HorizontalTail,
    /// Vertical tail.
    VerticalTail,
    /// Engine and pylon.
    Engine,
    /// Anything else (stores, booms, test rigs).
    Other,
}

/// A named part of the aircraft owning its nodes, beams, masses and lifting surfaces.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Component {
    /// Unique name in the model; design deltas and connections refer to it.
    #[schemars(length(min = 1))]
    pub name: String,
    /// What the component is.
    pub kind: ComponentKind,
    /// Structural grid points of the component.
    #[serde(default)]
    pub nodes: Vec<Node>,
    /// Beams between the component's nodes.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub elements: Vec<BeamElement>,
    /// Concentrated masses on the component's nodes.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub masses: Vec<LumpedMass>,
    /// Aerodynamic surfaces carried by the component's beam.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub lifting_surfaces: Vec<LiftingSurface>,
}

/// A structural grid point (like a Nastran GRID in the basic system).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Node {
    /// Unique within its component.
    pub id: String,
    /// Position in aircraft axes (x aft, y right, z up), each coordinate within 100 km of the
    /// origin [m].
    pub position: [f64; 3],
}

/// A two-node beam along the elastic axis with a constant section.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct BeamElement {
    /// Unique within its component.
    pub id: String,
    /// End A and end B; local x runs from A to B.
    pub nodes: [String; 2],
    /// Orientation vector **v** (like CBAR's): defines plane 1 (local x–y). For lifting
    /// surfaces it is the surface normal, so `ei1` is the out-of-plane stiffness. Not parallel
    /// to the element; any length but zero [-].
    pub orientation: [f64; 3],
    /// The constant section properties of the element.
    pub section: Section,
}

/// Beam section properties (DESIGN §3). Stiffnesses are products (E·A, G·J, E·I).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Section {
    /// Axial stiffness E·A [N].
    #[schemars(extend("exclusiveMinimum" = 0))]
    pub ea: f64,
    /// Torsional stiffness G·J [N·m²].
    #[schemars(extend("exclusiveMinimum" = 0))]
    pub gj: f64,
    /// Bending stiffness in plane 1 (deflection along local y; out-of-plane for surfaces) [N·m²].
    #[schemars(extend("exclusiveMinimum" = 0))]
    pub ei1: f64,
    /// Bending stiffness in plane 2 (deflection along local z; in-plane for surfaces) [N·m²].
    #[schemars(extend("exclusiveMinimum" = 0))]
    pub ei2: f64,
    /// Transverse shear stiffness k·G·A for deflection along local y; Timoshenko if given [N].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(extend("exclusiveMinimum" = 0))]
    pub ga1: Option<f64>,
    /// Transverse shear stiffness k·G·A for deflection along local z; Timoshenko if given [N].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(extend("exclusiveMinimum" = 0))]
    pub ga2: Option<f64>,
    /// Structural mass per length; scales with the box area under a stiffness delta [kg/m].
    #[serde(default)]
    #[schemars(range(min = 0))]
    pub structural_mass: f64,
    /// Non-structural mass per length (fuel, systems); does not scale [kg/m].
    #[serde(default)]
    #[schemars(range(min = 0))]
    pub nonstructural_mass: f64,
    /// Chordwise offset of the section centre of gravity from the elastic axis, in the section
    /// plane and positive towards the trailing edge (aft) [m].
    #[serde(default)]
    pub cg_offset: f64,
    /// Torsional mass moment of inertia per length about the section's CG line [kg·m²/m].
    #[serde(default)]
    #[schemars(range(min = 0))]
    pub torsional_inertia: f64,
    /// Optional thin-walled box the stiffness parameterisation acts on (paper Eq. 2–6).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub thin_walled_box: Option<ThinWalledBox>,
}

impl Section {
    /// A massless Euler–Bernoulli section with the given stiffnesses.
    pub fn stiffness(ea: f64, gj: f64, ei1: f64, ei2: f64) -> Section {
        Section {
            ea,
            gj,
            ei1,
            ei2,
            ga1: None,
            ga2: None,
            structural_mass: 0.0,
            nonstructural_mass: 0.0,
            cg_offset: 0.0,
            torsional_inertia: 0.0,
            thin_walled_box: None,
        }
    }

    /// The same section with structural mass per length and torsional inertia per length.
    pub fn with_mass(self, structural_mass: f64, torsional_inertia: f64) -> Section {
        Section {
            structural_mass,
            torsional_inertia,
            ..self
        }
    }
}

/// Thin-walled rectangular box: width a (chordwise), height b (out of plane), wall t.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ThinWalledBox {
    /// Chordwise width a [m].
    #[schemars(extend("exclusiveMinimum" = 0))]
    pub width: f64,
    /// Out-of-plane height b, the dimension a stiffness delta scales [m].
    #[schemars(extend("exclusiveMinimum" = 0))]
    pub height: f64,
    /// Wall thickness t [m].
    #[schemars(extend("exclusiveMinimum" = 0))]
    pub wall: f64,
    /// Young's modulus E of the wall material [Pa].
    #[schemars(extend("exclusiveMinimum" = 0))]
    pub youngs_modulus: f64,
    /// Shear modulus G of the wall material [Pa].
    #[schemars(extend("exclusiveMinimum" = 0))]
    pub shear_modulus: f64,
}

/// A concentrated mass (like CONM2) attached to a node.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct LumpedMass {
    /// Unique within its component; mass deltas refer to it.
    pub id: String,
    /// Node of the same component it is attached to.
    pub node: String,
    /// Mass [kg].
    #[schemars(extend("exclusiveMinimum" = 0))]
    pub mass: f64,
    /// Offset of its CG from the node, aircraft axes [m].
    #[serde(default)]
    pub offset: [f64; 3],
    /// Inertia tensor about its own CG in aircraft axes, symmetric and positive semi-definite
    /// (rows of three) [kg·m²].
    #[serde(default)]
    pub inertia: [[f64; 3]; 3],
}

/// A node of a named component.
#[derive(Debug, Clone, PartialEq, Eq, Hash, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct NodeRef {
    /// Name of the component.
    pub component: String,
    /// Id of a node of that component.
    pub node: String,
}

/// Kind of connection between components.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum ConnectionKind {
    /// All six DOFs of the slave follow the master rigidly (RBE2/RBAR); eliminated by a
    /// master–slave transformation.
    #[default]
    Rigid,
}

/// A link from a node of one component to a node of another (wing attachment, pylon, tail).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Connection {
    /// Name of the link (e.g. `wing_right_attachment`).
    pub name: String,
    /// How the slave follows the master.
    #[serde(default)]
    pub kind: ConnectionKind,
    /// Independent node (usually on the component held fixed by a position delta).
    pub master: NodeRef,
    /// Dependent node, eliminated from the equations.
    pub slave: NodeRef,
}

/// How the model is supported.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Boundary {
    /// A free-flying aircraft: six rigid-body modes.
    #[default]
    Free,
    /// All six DOFs of the listed nodes fixed (cantilever in a wind tunnel).
    Clamped {
        /// The clamped nodes.
        #[schemars(length(min = 1))]
        nodes: Vec<NodeRef>,
    },
}

/// A lifting surface carried by its component's beam: a piecewise-linear planform through
/// spanwise stations; each interval between consecutive stations is one aerodynamic strip.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct LiftingSurface {
    /// Name of the surface (its tip names the tip deflection in results: `<name>_tip`).
    pub name: String,
    /// Ordered root to tip.
    #[schemars(length(min = 2))]
    pub stations: Vec<AeroStation>,
    /// A trailing-edge control or all-moving surface used as a trim variable.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub control_surface: Option<ControlSurface>,
}

/// One spanwise station of a lifting surface.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct AeroStation {
    /// Leading-edge point, aircraft axes [m].
    pub leading_edge: [f64; 3],
    /// Streamwise chord [m].
    #[schemars(extend("exclusiveMinimum" = 0))]
    pub chord: f64,
    /// Incidence relative to the fuselage x axis, nose up positive [deg].
    #[serde(default)]
    pub twist_deg: f64,
    /// Section aerodynamics at the station.
    pub airfoil: Airfoil,
}

/// Two-dimensional airfoil data of a station.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Airfoil {
    /// Section lift-curve slope, 2π for thin-airfoil theory [1/rad].
    #[schemars(extend("exclusiveMinimum" = 0))]
    pub cl_alpha: f64,
    /// Zero-lift angle of attack [deg].
    #[serde(default)]
    pub alpha_zero_deg: f64,
    /// Pitching-moment coefficient about the aerodynamic centre [-].
    #[serde(default)]
    pub cm0: f64,
}

/// A trailing-edge control surface, or (chord fraction 1) an all-moving surface.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ControlSurface {
    /// Fraction of the chord that moves; 1 means the whole surface rotates [-].
    #[schemars(extend("exclusiveMinimum" = 0), range(max = 1))]
    pub chord_fraction: f64,
    /// Name of the trim variable that drives it (e.g. `htp_incidence`).
    #[schemars(length(min = 1))]
    pub variable: String,
}

/// Which end of a beam element a monitoring station sits at.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum ElementEnd {
    /// The element's first node.
    A,
    /// The element's second node.
    B,
}

/// A section where internal loads are recovered: one end of one element.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct MonitoringStation {
    /// Unique name (e.g. `wing_root_right`); results and histories are keyed by it.
    pub name: String,
    /// Component of the element.
    pub component: String,
    /// Id of the element in that component.
    pub element: String,
    /// The end of the element where the loads are recovered.
    pub end: ElementEnd,
    /// The station's own axes (like MONPNT1's CD): the six load components Fx … Mz are also
    /// reported along them. Absent: only the element-axes loads.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub axes: Option<StationAxes>,
}

/// A right-handed orthonormal frame given by its three axes as unit vectors in the model's
/// axes (each within 1e-6 of unit length and of orthogonal to the others). In nonlinear runs
/// the frame turns with the station's element (it is fixed relative to the element's jig axes).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct StationAxes {
    /// The station's x axis [-].
    pub x: [f64; 3],
    /// The station's y axis [-].
    pub y: [f64; 3],
    /// The station's z axis, x × y [-].
    pub z: [f64; 3],
}

impl StationAxes {
    /// The axes as the rows of a rotation matrix: components along them = rows · vector.
    pub fn rows(&self) -> [[f64; 3]; 3] {
        [self.x, self.y, self.z]
    }
}

impl StickModel {
    /// The JSON Schema of the format, generated from these types (`api/stick-model.schema.json`).
    pub fn json_schema() -> serde_json::Value {
        let mut schema =
            serde_json::to_value(schemars::schema_for!(StickModel)).unwrap_or_default();
        if let Some(obj) = schema.as_object_mut() {
            obj.insert(
                "$id".into(),
                serde_json::Value::String(format!(
                    "https://flexloads.invalid/schema/{STICK_MODEL_SCHEMA}"
                )),
            );
        }
        schema
    }
}
