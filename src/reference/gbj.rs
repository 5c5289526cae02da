//! The reference aircraft "GBJ" (generic business jet) of `reference-aircraft.md`.
//!
//! The station tables below are copied verbatim from that file and are the single source of the
//! section data; geometry follows its stated rules (straight-tapered surfaces, elastic axis at
//! 40 % chord, section CG at 43 % chord, linear interpolation between stations).

use nalgebra::Vector3;

use super::{mirror, node_ref};
use crate::model::{
    AeroStation, Airfoil, BeamElement, Boundary, Component, ComponentKind, Connection,
    ConnectionKind, ControlSurface, ElementEnd, LiftingSurface, LumpedMass, MonitoringStation,
    Node, STICK_MODEL_SCHEMA, Section, StickModel, ThinWalledBox, UnitSystem,
};

/// One station row: η, y or s [m], chord [m], box a [m], box b [m], t [mm], EA [N],
/// EI1 out-of-plane [N·m²], EI2 in-plane [N·m²], GJ [N·m²], structural mass [kg/m],
/// non-structural mass [kg/m].
pub type StationRow = [f64; 12];

const ETA: usize = 0;
const CHORD: usize = 2;
const BOX_A: usize = 3;
const BOX_B: usize = 4;
const WALL_MM: usize = 5;
const EA: usize = 6;
const EI1: usize = 7;
const EI2: usize = 8;
const GJ: usize = 9;
const STRUCTURAL_MASS: usize = 10;
const NONSTRUCTURAL_MASS: usize = 11;

#[rustfmt::skip]
const WING: [StationRow; 11] = [
    [0.00, 0.00, 5.000, 2.250, 0.550, 9.00, 3.578e+09, 2.352e+08, 2.103e+09, 2.658e+08, 225.8, 426.0],
    [0.10, 1.45, 4.650, 2.093, 0.512, 8.35, 3.088e+09, 1.755e+08, 1.569e+09, 1.984e+08, 194.8, 370.4],
    [0.20, 2.90, 4.300, 1.935, 0.473, 7.70, 2.633e+09, 1.280e+08, 1.144e+09, 1.446e+08, 166.1, 318.7],
    [0.30, 4.35, 3.950, 1.778, 0.434, 7.05, 2.214e+09, 9.083e+07, 8.121e+08, 1.027e+08, 139.7, 270.8],
    [0.40, 5.80, 3.600, 1.620, 0.396, 6.40, 1.832e+09, 6.242e+07, 5.581e+08, 7.055e+07, 115.6, 226.9],
    [0.50, 7.25, 3.250, 1.463, 0.357, 5.75, 1.486e+09, 4.126e+07, 3.689e+08, 4.664e+07, 93.8, 186.8],
    [0.60, 8.70, 2.900, 1.305, 0.319, 5.10, 1.176e+09, 2.600e+07, 2.325e+08, 2.939e+07, 74.2, 150.6],
    [0.70, 10.15, 2.550, 1.148, 0.281, 4.45, 9.024e+08, 1.543e+07, 1.379e+08, 1.743e+07, 56.9, 118.3],
    [0.80, 11.60, 2.200, 0.990, 0.242, 3.80, 6.648e+08, 8.459e+06, 7.563e+07, 9.560e+06, 41.9, 89.9],
    [0.90, 13.05, 1.850, 0.833, 0.204, 3.15, 4.634e+08, 4.169e+06, 3.728e+07, 4.712e+06, 29.2, 65.3],
    [1.00, 14.50, 1.500, 0.675, 0.165, 2.50, 2.982e+08, 1.764e+06, 1.577e+07, 1.994e+06, 18.8, 44.6],
];

#[rustfmt::skip]
const VTP: [StationRow; 5] = [
    [0.00, 0.00, 4.200, 1.890, 0.420, 4.00, 1.312e+09, 5.085e+07, 5.326e+08, 5.892e+07, 82.8, 25.2],
    [0.25, 1.23, 3.850, 1.733, 0.385, 3.62, 1.090e+09, 3.549e+07, 3.718e+08, 4.113e+07, 68.8, 23.1],
    [0.50, 2.45, 3.500, 1.575, 0.350, 3.25, 8.884e+08, 2.391e+07, 2.504e+08, 2.770e+07, 56.1, 21.0],
    [0.75, 3.68, 3.150, 1.417, 0.315, 2.88, 7.073e+08, 1.542e+07, 1.615e+08, 1.787e+07, 44.6, 18.9],
    [1.00, 4.90, 2.800, 1.260, 0.280, 2.50, 5.467e+08, 9.416e+06, 9.863e+07, 1.091e+07, 34.5, 16.8],
];

#[rustfmt::skip]
const HTP: [StationRow; 5] = [
    [0.00, 0.00, 2.600, 1.170, 0.234, 3.00, 5.981e+08, 7.278e+06, 9.097e+07, 8.649e+06, 37.7, 15.6],
    [0.25, 1.15, 2.225, 1.001, 0.200, 2.62, 4.479e+08, 3.991e+06, 4.989e+07, 4.743e+06, 28.3, 13.4],
    [0.50, 2.30, 1.850, 0.833, 0.167, 2.25, 3.192e+08, 1.966e+06, 2.458e+07, 2.337e+06, 20.1, 11.1],
    [0.75, 3.45, 1.475, 0.664, 0.133, 1.88, 2.121e+08, 8.305e+05, 1.038e+07, 9.869e+05, 13.4, 8.9],
    [1.00, 4.60, 1.100, 0.495, 0.099, 1.50, 1.265e+08, 2.756e+05, 3.445e+06, 3.275e+05, 8.0, 6.6],
];

#[rustfmt::skip]
const FUSELAGE_X: [f64; 16] = [0.0, 2.0, 4.0, 6.0, 8.0, 10.0, 12.0, 14.0, 16.0, 18.0, 20.0, 22.0, 24.0, 26.0, 28.0, 30.0];
#[rustfmt::skip]
const FUSELAGE_MASS: [f64; 16] = [320.0, 850.0, 1320.0, 1640.0, 1850.0, 1960.0, 2010.0, 2010.0, 1850.0, 1590.0, 1320.0, 1060.0, 900.0, 630.0, 420.0, 260.0];

/// Fuselage sections for 6 ≤ x ≤ 24 m; half these values outside.
const FUSELAGE_EA: f64 = 1.2e9;
const FUSELAGE_EI: f64 = 1.1e9;
const FUSELAGE_GJ: f64 = 8.4e8;
const FUSELAGE_STIFF_FROM: f64 = 6.0;
const FUSELAGE_STIFF_TO: f64 = 24.0;

const ENGINE_MASS: f64 = 1650.0;
const ENGINE_CG: [f64; 3] = [23.5, 2.3, 0.9];
const ENGINE_INERTIA: [f64; 3] = [150.0, 900.0, 900.0];

const YOUNGS_MODULUS: f64 = 71e9;
const SHEAR_MODULUS: f64 = 27e9;
/// Elastic axis position as a fraction of the chord from the leading edge.
const ELASTIC_AXIS_FRACTION: f64 = 0.4;
/// Section CG (43 % chord) aft of the elastic axis (40 % chord), as a fraction of the chord.
const CG_AFT_OF_EA: f64 = 0.03;
/// Radius of gyration of the section mass about its CG, as a fraction of the chord.
const GYRATION_FRACTION: f64 = 0.25;

const WING_SEMI_SPAN: f64 = 14.5;
const WING_ROOT_LE: [f64; 3] = [11.0, 0.0, -1.0];
const WING_LE_SWEEP_DEG: f64 = 30.0;
const WING_DIHEDRAL_DEG: f64 = 3.0;
const WING_CHORDS: [f64; 2] = [5.0, 1.5];
const WING_TWIST_DEG: [f64; 2] = [2.0, -1.0];
const WING_ALPHA_ZERO_DEG: f64 = -2.0;
const WING_CM0: f64 = -0.05;

const VTP_ROOT_LE: [f64; 3] = [25.4, 0.0, 1.3];
const VTP_TIP_LE: [f64; 3] = [29.4, 0.0, 6.2];
const VTP_CHORDS: [f64; 2] = [4.2, 2.8];

const HTP_ROOT_LE: [f64; 3] = [29.4, 0.0, 6.3];
const HTP_SEMI_SPAN: f64 = 4.6;
const HTP_LE_SWEEP_DEG: f64 = 32.0;
const HTP_CHORDS: [f64; 2] = [2.6, 1.1];
const HTP_TRIM_VARIABLE: &str = "htp_incidence";

/// Attachment fuselage nodes: wing root, fin root, engine pylons.
const WING_ATTACHMENT: &str = "x14";
const VTP_ATTACHMENT: &str = "x26";
const ENGINE_ATTACHMENT: &str = "x24";

/// The GBJ station tables exactly as printed in `reference-aircraft.md`: wing, VTP and HTP.
pub fn gbj_station_tables() -> [(&'static str, &'static [StationRow]); 3] {
    [("wing", &WING), ("vtp", &VTP), ("htp", &HTP)]
}

/// The GBJ fuselage lumped-mass table as printed: node x [m] and mass [kg].
pub fn gbj_fuselage_masses() -> (&'static [f64; 16], &'static [f64; 16]) {
    (&FUSELAGE_X, &FUSELAGE_MASS)
}

/// The complete free-flying GBJ stick model, each station-table interval of the wing, VTP and
/// HTP divided into `elements_per_interval` equal elements (at least one).
pub fn gbj(elements_per_interval: usize) -> StickModel {
    let n = elements_per_interval.max(1);
    let wing_right = lifting_component(&wing_spec(), n);
    let wing_left = mirror(&wing_right, "wing_left");
    let vtp = lifting_component(&vtp_spec(), n);
    let htp_right = lifting_component(&htp_spec(), n);
    let htp_left = mirror(&htp_right, "htp_left");
    let engine_right = engine();
    let engine_left = mirror(&engine_right, "engine_left");

    let vtp_tip = vtp.nodes.last().map_or("", |node| node.id.as_str());
    #[rustfmt::skip]
    let links = [
        ("wing_right_attachment", "fuselage", WING_ATTACHMENT, "wing_right", "n000"),
        ("wing_left_attachment", "fuselage", WING_ATTACHMENT, "wing_left", "n000"),
        ("vtp_attachment", "fuselage", VTP_ATTACHMENT, "vtp", "n000"),
        ("htp_right_attachment", "vtp", vtp_tip, "htp_right", "n000"),
        ("htp_left_attachment", "vtp", vtp_tip, "htp_left", "n000"),
        ("engine_right_pylon", "fuselage", ENGINE_ATTACHMENT, "engine_right", "cg"),
        ("engine_left_pylon", "fuselage", ENGINE_ATTACHMENT, "engine_left", "cg"),
    ];
    let connections = links
        .into_iter()
        .map(
            |(name, master, master_node, slave, slave_node)| Connection {
                name: name.into(),
                kind: ConnectionKind::Rigid,
                master: node_ref(master, master_node),
                slave: node_ref(slave, slave_node),
            },
        )
        .collect();

    let mut monitoring_stations = Vec::new();
    for side in ["right", "left"] {
        let wing = format!("wing_{side}");
        for (label, interval) in [("root", 1), ("eta30", 3), ("eta50", 5), ("eta70", 7)] {
            monitoring_stations.push(station(
                &format!("wing_{label}_{side}"),
                &wing,
                interval * n,
            ));
        }
        monitoring_stations.push(station(
            &format!("htp_root_{side}"),
            &format!("htp_{side}"),
            0,
        ));
    }
    monitoring_stations.push(station("vtp_root", "vtp", 0));

    StickModel {
        schema: STICK_MODEL_SCHEMA.into(),
        name: "GBJ generic business jet".into(),
        description: Some(format!(
            "Reference aircraft GBJ of reference-aircraft.md, generated by `flexloads generate gbj \
             --elements-per-interval {n}` from its station tables"
        )),
        units: UnitSystem::Si,
        components: vec![
            fuselage(),
            wing_right,
            wing_left,
            vtp,
            htp_right,
            htp_left,
            engine_right,
            engine_left,
        ],
        connections,
        boundary: Boundary::Free,
        monitoring_stations,
    }
}

/// A straight-tapered lifting surface: everything linear in η between root and tip.
struct LiftingSpec {
    name: &'static str,
    kind: ComponentKind,
    table: &'static [StationRow],
    root_le: Vector3<f64>,
    tip_le: Vector3<f64>,
    chords: [f64; 2],
    twist_deg: [f64; 2],
    orientation: [f64; 3],
    airfoil: Airfoil,
    control_surface: Option<ControlSurface>,
}

impl LiftingSpec {
    fn leading_edge(&self, eta: f64) -> Vector3<f64> {
        self.root_le + (self.tip_le - self.root_le) * eta
    }
    fn chord(&self, eta: f64) -> f64 {
        lerp(self.chords[0], self.chords[1], eta)
    }
    fn elastic_axis(&self, eta: f64) -> Vector3<f64> {
        self.leading_edge(eta) + Vector3::x() * (ELASTIC_AXIS_FRACTION * self.chord(eta))
    }
}

fn wing_spec() -> LiftingSpec {
    let dihedral = WING_DIHEDRAL_DEG.to_radians();
    let root_le = Vector3::from(WING_ROOT_LE);
    let span =
        Vector3::new(WING_LE_SWEEP_DEG.to_radians().tan(), 1.0, dihedral.tan()) * WING_SEMI_SPAN;
    LiftingSpec {
        name: "wing_right",
        kind: ComponentKind::Wing,
        table: &WING,
        root_le,
        tip_le: root_le + span,
        chords: WING_CHORDS,
        twist_deg: WING_TWIST_DEG,
        orientation: [0.0, -dihedral.sin(), dihedral.cos()],
        airfoil: Airfoil {
            cl_alpha: 2.0 * std::f64::consts::PI,
            alpha_zero_deg: WING_ALPHA_ZERO_DEG,
            cm0: WING_CM0,
        },
        control_surface: None,
    }
}

fn vtp_spec() -> LiftingSpec {
    LiftingSpec {
        name: "vtp",
        kind: ComponentKind::VerticalTail,
        table: &VTP,
        root_le: Vector3::from(VTP_ROOT_LE),
        tip_le: Vector3::from(VTP_TIP_LE),
        chords: VTP_CHORDS,
        twist_deg: [0.0, 0.0],
        orientation: [0.0, 1.0, 0.0],
        airfoil: symmetric_airfoil(),
        control_surface: None,
    }
}

fn htp_spec() -> LiftingSpec {
    let root_le = Vector3::from(HTP_ROOT_LE);
    let span = Vector3::new(HTP_LE_SWEEP_DEG.to_radians().tan(), 1.0, 0.0) * HTP_SEMI_SPAN;
    LiftingSpec {
        name: "htp_right",
        kind: ComponentKind::HorizontalTail,
        table: &HTP,
        root_le,
        tip_le: root_le + span,
        chords: HTP_CHORDS,
        twist_deg: [0.0, 0.0],
        orientation: [0.0, 0.0, 1.0],
        airfoil: symmetric_airfoil(),
        control_surface: Some(ControlSurface {
            chord_fraction: 1.0,
            variable: HTP_TRIM_VARIABLE.into(),
        }),
    }
}

fn symmetric_airfoil() -> Airfoil {
    Airfoil {
        cl_alpha: 2.0 * std::f64::consts::PI,
        alpha_zero_deg: 0.0,
        cm0: 0.0,
    }
}

/// Nodes on the elastic axis at the table stations and `n` equal η-subdivisions of each
/// interval; each element takes the table row interpolated at its midpoint η.
fn lifting_component(spec: &LiftingSpec, n: usize) -> Component {
    let mut etas = Vec::new();
    let mut rows = Vec::new();
    for pair in spec.table.windows(2) {
        let (lo, hi) = (&pair[0], &pair[1]);
        for k in 0..n {
            etas.push(lerp(lo[ETA], hi[ETA], k as f64 / n as f64));
            rows.push(lerp_row(lo, hi, (k as f64 + 0.5) / n as f64));
        }
    }
    if let Some(last) = spec.table.last() {
        etas.push(last[ETA]);
    }
    let nodes: Vec<Node> = etas
        .iter()
        .enumerate()
        .map(|(i, &eta)| Node {
            id: format!("n{i:03}"),
            position: spec.elastic_axis(eta).into(),
        })
        .collect();
    let elements = rows
        .iter()
        .enumerate()
        .map(|(i, row)| {
            let axis = Vector3::from(nodes[i + 1].position) - Vector3::from(nodes[i].position);
            BeamElement {
                id: format!("e{i:03}"),
                nodes: [nodes[i].id.clone(), nodes[i + 1].id.clone()],
                orientation: spec.orientation,
                section: box_section(row, axis.normalize()),
            }
        })
        .collect();
    let stations = etas
        .iter()
        .map(|&eta| AeroStation {
            leading_edge: spec.leading_edge(eta).into(),
            chord: spec.chord(eta),
            twist_deg: lerp(spec.twist_deg[0], spec.twist_deg[1], eta),
            airfoil: spec.airfoil.clone(),
        })
        .collect();
    Component {
        name: spec.name.into(),
        kind: spec.kind,
        nodes,
        elements,
        masses: Vec::new(),
        lifting_surfaces: vec![LiftingSurface {
            name: spec.name.into(),
            stations,
            control_surface: spec.control_surface.clone(),
        }],
    }
}

/// Section from a table row; `axis` is the unit element axis. The CG offset is the 3 %-chord
/// streamwise offset projected onto the section plane.
fn box_section(row: &StationRow, axis: Vector3<f64>) -> Section {
    let chord = row[CHORD];
    let x = Vector3::x();
    let in_plane = (x - axis * x.dot(&axis)).norm();
    let mass = row[STRUCTURAL_MASS] + row[NONSTRUCTURAL_MASS];
    let gyration = GYRATION_FRACTION * chord;
    Section {
        ea: row[EA],
        gj: row[GJ],
        ei1: row[EI1],
        ei2: row[EI2],
        ga1: None,
        ga2: None,
        structural_mass: row[STRUCTURAL_MASS],
        nonstructural_mass: row[NONSTRUCTURAL_MASS],
        cg_offset: CG_AFT_OF_EA * chord * in_plane,
        torsional_inertia: mass * gyration * gyration,
        thin_walled_box: Some(ThinWalledBox {
            width: row[BOX_A],
            height: row[BOX_B],
            wall: row[WALL_MM] / 1000.0,
            youngs_modulus: YOUNGS_MODULUS,
            shear_modulus: SHEAR_MODULUS,
        }),
    }
}

/// Fuselage beam through the table's mass nodes, massless sections, lumped masses at the nodes.
fn fuselage() -> Component {
    let id = |x: f64| format!("x{x:02.0}");
    let nodes = FUSELAGE_X
        .iter()
        .map(|&x| Node {
            id: id(x),
            position: [x, 0.0, 0.0],
        })
        .collect();
    let elements = FUSELAGE_X
        .windows(2)
        .enumerate()
        .map(|(i, pair)| {
            let mid = 0.5 * (pair[0] + pair[1]);
            let scale = if (FUSELAGE_STIFF_FROM..=FUSELAGE_STIFF_TO).contains(&mid) {
                1.0
            } else {
                0.5
            };
            BeamElement {
                id: format!("e{i:03}"),
                nodes: [id(pair[0]), id(pair[1])],
                orientation: [0.0, 0.0, 1.0],
                section: Section::stiffness(
                    scale * FUSELAGE_EA,
                    scale * FUSELAGE_GJ,
                    scale * FUSELAGE_EI,
                    scale * FUSELAGE_EI,
                ),
            }
        })
        .collect();
    let masses = FUSELAGE_X
        .iter()
        .zip(FUSELAGE_MASS)
        .map(|(&x, mass)| LumpedMass {
            id: format!("m_{}", id(x)),
            node: id(x),
            mass,
            offset: [0.0; 3],
            inertia: [[0.0; 3]; 3],
        })
        .collect();
    Component {
        name: "fuselage".into(),
        kind: ComponentKind::Fuselage,
        nodes,
        elements,
        masses,
        lifting_surfaces: Vec::new(),
    }
}

/// Right engine and nacelle as one lumped mass at its CG.
fn engine() -> Component {
    let [ixx, iyy, izz] = ENGINE_INERTIA;
    Component {
        name: "engine_right".into(),
        kind: ComponentKind::Engine,
        nodes: vec![Node {
            id: "cg".into(),
            position: ENGINE_CG,
        }],
        elements: Vec::new(),
        masses: vec![LumpedMass {
            id: "m_cg".into(),
            node: "cg".into(),
            mass: ENGINE_MASS,
            offset: [0.0; 3],
            inertia: [[ixx, 0.0, 0.0], [0.0, iyy, 0.0], [0.0, 0.0, izz]],
        }],
        lifting_surfaces: Vec::new(),
    }
}

fn station(name: &str, component: &str, element: usize) -> MonitoringStation {
    MonitoringStation {
        name: name.into(),
        component: component.into(),
        element: format!("e{element:03}"),
        end: ElementEnd::A,
        axes: None,
    }
}

fn lerp(a: f64, b: f64, t: f64) -> f64 {
    a + (b - a) * t
}

fn lerp_row(a: &StationRow, b: &StationRow, t: f64) -> StationRow {
    std::array::from_fn(|i| lerp(a[i], b[i], t))
}
