//! The very flexible aircraft "VFA" of `docs/reference-vfa.md`: SHARPy's simple HALE test
//! aircraft (Imperial College London, BSD-3-Clause) with its stiffness factor σ = 1.5 applied.
//!
//! A 32 m span wing of 1 m chord (inner 12 m flat, outer 4 m at 20° dihedral per side), a
//! 10 m fuselage beam with 50 kg at the wing root, and a T-tail (fin and all-moving HTP).

use nalgebra::Vector3;

use super::{mirror, node_ref};
use crate::model::{
    AeroStation, Airfoil, BeamElement, Boundary, Component, ComponentKind, Connection,
    ConnectionKind, ControlSurface, ElementEnd, LiftingSurface, LumpedMass, MonitoringStation,
    Node, STICK_MODEL_SCHEMA, Section, StickModel, UnitSystem,
};

/// Inner (flat) and outer (dihedral) wing lengths along the beam [m].
const WING_INNER_LENGTH: f64 = 12.0;
const WING_OUTER_LENGTH: f64 = 4.0;
const WING_OUTER_DIHEDRAL_DEG: f64 = 20.0;
const WING_CHORD: f64 = 1.0;
/// Elastic axis (and section mass centre) of the wing as a fraction of the chord.
const WING_ELASTIC_AXIS_FRACTION: f64 = 0.3;

const FUSELAGE_LENGTH: f64 = 10.0;
const FUSELAGE_ELEMENTS: usize = 10;
/// Lumped mass at the wing root node, no rotary inertia [kg].
const ROOT_MASS: f64 = 50.0;

const FIN_HEIGHT: f64 = 2.5;
const HTP_SEMI_SPAN: f64 = 2.5;
const TAIL_CHORD: f64 = 0.5;
/// Elastic axis of fin and HTP as a fraction of the chord.
const TAIL_ELASTIC_AXIS_FRACTION: f64 = 0.5;
const HTP_TRIM_VARIABLE: &str = "htp_incidence";

/// Uniform section with equal shear stiffness in both directions; `rotary` is the torsional
/// mass moment of inertia per length [kg·m²/m].
fn section(ea: f64, ga: f64, gj: f64, ei1: f64, ei2: f64, mass: f64, rotary: f64) -> Section {
    Section {
        ea,
        gj,
        ei1,
        ei2,
        ga1: Some(ga),
        ga2: Some(ga),
        structural_mass: mass,
        nonstructural_mass: 0.0,
        cg_offset: 0.0,
        torsional_inertia: rotary,
        thin_walled_box: None,
    }
}

/// Wing: EA, GA, GJ, EI₁ (out of plane), EI₂ (in plane), 0.75 kg/m, 0.075 kg·m²/m.
fn wing_section() -> Section {
    section(1.5e7, 1.5e5, 1.5e4, 3.0e4, 6.0e6, 0.75, 0.075)
}

fn fuselage_section() -> Section {
    section(1.5e8, 1.5e6, 1.5e5, 6.0e7, 6.0e7, 0.2, 0.08)
}

fn tail_section() -> Section {
    section(1.5e9, 1.5e7, 1.5e6, 6.0e8, 6.0e8, 0.3, 0.08)
}

fn symmetric_airfoil() -> Airfoil {
    Airfoil {
        cl_alpha: 2.0 * std::f64::consts::PI,
        alpha_zero_deg: 0.0,
        cm0: 0.0,
    }
}

/// A beam along the polyline of `points` (elastic axis), one aero station per node with the
/// leading edge `le_offset` from the node, `orientation(i)` the element's orientation vector.
struct SurfaceBeam<'a> {
    name: &'a str,
    kind: ComponentKind,
    points: Vec<Vector3<f64>>,
    orientations: Vec<[f64; 3]>,
    section: Section,
    lifting: Option<(f64, Vector3<f64>, Option<ControlSurface>)>,
}

impl SurfaceBeam<'_> {
    fn component(self) -> Component {
        let id = |i: usize| format!("n{i:03}");
        let nodes = self
            .points
            .iter()
            .enumerate()
            .map(|(i, p)| Node {
                id: id(i),
                position: (*p).into(),
            })
            .collect();
        let elements = self
            .orientations
            .iter()
            .enumerate()
            .map(|(i, &orientation)| BeamElement {
                id: format!("e{i:03}"),
                nodes: [id(i), id(i + 1)],
                orientation,
                section: self.section.clone(),
            })
            .collect();
        let lifting_surfaces = self
            .lifting
            .map(|(chord, le_offset, control_surface)| LiftingSurface {
                name: self.name.into(),
                stations: self
                    .points
                    .iter()
                    .map(|p| AeroStation {
                        leading_edge: (p + le_offset).into(),
                        chord,
                        twist_deg: 0.0,
                        airfoil: symmetric_airfoil(),
                    })
                    .collect(),
                control_surface,
            })
            .into_iter()
            .collect();
        Component {
            name: self.name.into(),
            kind: self.kind,
            nodes,
            elements,
            masses: Vec::new(),
            lifting_surfaces,
        }
    }
}

/// Points from `start` along `direction` (unit) over `length`, `n` equal elements, without the
/// first point.
fn line(start: Vector3<f64>, direction: Vector3<f64>, length: f64, n: usize) -> Vec<Vector3<f64>> {
    (1..=n)
        .map(|i| start + direction * (length * i as f64 / n as f64))
        .collect()
}

/// The free-flying VFA with `elements_per_4m` beam elements per 4 m of wing (at least one):
/// 3n inner and n outer elements per wing side, n elements on the fin and on each HTP side.
/// n = 4 gives the 16 elements per side the reference asks for; n = 2 the source's 8.
pub fn vfa(elements_per_4m: usize) -> StickModel {
    let n = elements_per_4m.max(1);
    let dihedral = WING_OUTER_DIHEDRAL_DEG.to_radians();
    let outer = Vector3::new(0.0, dihedral.cos(), dihedral.sin());

    let mut wing_points = vec![Vector3::zeros()];
    wing_points.extend(line(
        Vector3::zeros(),
        Vector3::y(),
        WING_INNER_LENGTH,
        3 * n,
    ));
    let kink = wing_points[3 * n];
    wing_points.extend(line(kink, outer, WING_OUTER_LENGTH, n));
    let mut wing_orientations = vec![[0.0, 0.0, 1.0]; 3 * n];
    wing_orientations.extend(vec![[0.0, -dihedral.sin(), dihedral.cos()]; n]);
    let wing_right = SurfaceBeam {
        name: "wing_right",
        kind: ComponentKind::Wing,
        points: wing_points,
        orientations: wing_orientations,
        section: wing_section(),
        lifting: Some((
            WING_CHORD,
            Vector3::new(-WING_ELASTIC_AXIS_FRACTION * WING_CHORD, 0.0, 0.0),
            None,
        )),
    }
    .component();
    let wing_left = mirror(&wing_right, "wing_left");

    let tail_le = Vector3::new(-TAIL_ELASTIC_AXIS_FRACTION * TAIL_CHORD, 0.0, 0.0);
    let fin_root = Vector3::new(FUSELAGE_LENGTH, 0.0, 0.0);
    let mut fin_points = vec![fin_root];
    fin_points.extend(line(fin_root, Vector3::z(), FIN_HEIGHT, n));
    let fin_tip = fin_root + Vector3::z() * FIN_HEIGHT;
    let vtp = SurfaceBeam {
        name: "vtp",
        kind: ComponentKind::VerticalTail,
        points: fin_points,
        orientations: vec![[0.0, 1.0, 0.0]; n],
        section: tail_section(),
        lifting: Some((TAIL_CHORD, tail_le, None)),
    }
    .component();

    let mut htp_points = vec![fin_tip];
    htp_points.extend(line(fin_tip, Vector3::y(), HTP_SEMI_SPAN, n));
    let htp_right = SurfaceBeam {
        name: "htp_right",
        kind: ComponentKind::HorizontalTail,
        points: htp_points,
        orientations: vec![[0.0, 0.0, 1.0]; n],
        section: tail_section(),
        lifting: Some((
            TAIL_CHORD,
            tail_le,
            Some(ControlSurface {
                chord_fraction: 1.0,
                variable: HTP_TRIM_VARIABLE.into(),
            }),
        )),
    }
    .component();
    let htp_left = mirror(&htp_right, "htp_left");

    let mut fuselage_points = vec![Vector3::zeros()];
    fuselage_points.extend(line(
        Vector3::zeros(),
        Vector3::x(),
        FUSELAGE_LENGTH,
        FUSELAGE_ELEMENTS,
    ));
    let mut fuselage = SurfaceBeam {
        name: "fuselage",
        kind: ComponentKind::Fuselage,
        points: fuselage_points,
        orientations: vec![[0.0, 0.0, 1.0]; FUSELAGE_ELEMENTS],
        section: fuselage_section(),
        lifting: None,
    }
    .component();
    fuselage.masses.push(LumpedMass {
        id: "m_root".into(),
        node: "n000".into(),
        mass: ROOT_MASS,
        offset: [0.0; 3],
        inertia: [[0.0; 3]; 3],
    });
    let fuselage_tail = format!("n{FUSELAGE_ELEMENTS:03}");
    let fin_tip_node = format!("n{n:03}");

    #[rustfmt::skip]
    let links = [
        ("wing_right_attachment", "fuselage", "n000", "wing_right"),
        ("wing_left_attachment", "fuselage", "n000", "wing_left"),
        ("vtp_attachment", "fuselage", fuselage_tail.as_str(), "vtp"),
        ("htp_right_attachment", "vtp", fin_tip_node.as_str(), "htp_right"),
        ("htp_left_attachment", "vtp", fin_tip_node.as_str(), "htp_left"),
    ];
    let connections = links
        .into_iter()
        .map(|(name, master, master_node, slave)| Connection {
            name: name.into(),
            kind: ConnectionKind::Rigid,
            master: node_ref(master, master_node),
            slave: node_ref(slave, "n000"),
        })
        .collect();

    let station = |name: &str, component: &str, element: usize| MonitoringStation {
        name: name.into(),
        component: component.into(),
        element: format!("e{element:03}"),
        end: ElementEnd::A,
        axes: None,
    };
    let monitoring_stations = vec![
        station("wing_root_right", "wing_right", 0),
        station("wing_kink_right", "wing_right", 3 * n),
        station("wing_root_left", "wing_left", 0),
        station("wing_kink_left", "wing_left", 3 * n),
        station("htp_root_right", "htp_right", 0),
        station("htp_root_left", "htp_left", 0),
        station("vtp_root", "vtp", 0),
    ];

    StickModel {
        schema: STICK_MODEL_SCHEMA.into(),
        name: "VFA very flexible aircraft".into(),
        description: Some(format!(
            "Reference aircraft VFA of docs/reference-vfa.md (SHARPy simple HALE, sigma = 1.5), \
             generated by `flexloads generate vfa --elements-per-4m {n}`"
        )),
        units: UnitSystem::Si,
        components: vec![fuselage, wing_right, wing_left, vtp, htp_right, htp_left],
        connections,
        boundary: Boundary::Free,
        monitoring_stations,
    }
}
