//! Reference models generated from published tables: the reference aircraft "GBJ"
//! (`reference-aircraft.md`) and the Goland and HALE wings of VALIDATION S3/S4.
//!
//! Generators are pure functions of the mesh density; their output with the default density is
//! shipped under `examples/` and checked against them by `tests/reference_models.rs`.

mod gbj;
mod goland;
mod hale;
mod vfa;

pub use gbj::{gbj, gbj_fuselage_masses, gbj_station_tables};
pub use goland::goland;
pub use hale::hale;
pub use vfa::vfa;

use crate::model::{
    AeroStation, Airfoil, BeamElement, Boundary, Component, ComponentKind, LiftingSurface, Node,
    NodeRef, STICK_MODEL_SCHEMA, Section, StickModel, UnitSystem,
};

/// A straight, untwisted, uniform wind-tunnel wing along +y from the origin, clamped at the root.
struct UniformWing<'a> {
    name: &'a str,
    description: &'a str,
    semi_span: f64,
    chord: f64,
    /// Chordwise position of the elastic axis (the beam line x = 0) as a fraction of the chord.
    elastic_axis_fraction: f64,
    section: Section,
}

impl UniformWing<'_> {
    /// Beam of `elements` equal elements (at least one) with one aero station per node.
    fn model(&self, elements: usize) -> StickModel {
        let n = elements.max(1);
        let y = |i: usize| self.semi_span * i as f64 / n as f64;
        let nodes = (0..=n)
            .map(|i| Node {
                id: format!("n{i:03}"),
                position: [0.0, y(i), 0.0],
            })
            .collect();
        let beams = (0..n)
            .map(|i| BeamElement {
                id: format!("e{i:03}"),
                nodes: [format!("n{i:03}"), format!("n{:03}", i + 1)],
                orientation: [0.0, 0.0, 1.0],
                section: self.section.clone(),
            })
            .collect();
        let stations = (0..=n)
            .map(|i| AeroStation {
                leading_edge: [-self.elastic_axis_fraction * self.chord, y(i), 0.0],
                chord: self.chord,
                twist_deg: 0.0,
                airfoil: Airfoil {
                    cl_alpha: 2.0 * std::f64::consts::PI,
                    alpha_zero_deg: 0.0,
                    cm0: 0.0,
                },
            })
            .collect();
        StickModel {
            schema: STICK_MODEL_SCHEMA.into(),
            name: self.name.into(),
            description: Some(self.description.into()),
            units: UnitSystem::Si,
            components: vec![Component {
                name: "wing".into(),
                kind: ComponentKind::Wing,
                nodes,
                elements: beams,
                masses: Vec::new(),
                lifting_surfaces: vec![LiftingSurface {
                    name: "wing".into(),
                    stations,
                    control_surface: None,
                }],
            }],
            connections: Vec::new(),
            boundary: Boundary::Clamped {
                nodes: vec![NodeRef {
                    component: "wing".into(),
                    node: "n000".into(),
                }],
            },
            monitoring_stations: Vec::new(),
        }
    }
}

/// Mirror image of a component in the x–z plane (y → −y); ids and ordering unchanged.
pub(crate) fn mirror(c: &Component, name: &str) -> Component {
    let mut m = c.clone();
    m.name = name.into();
    for node in &mut m.nodes {
        node.position = mirror_point(node.position);
    }
    for element in &mut m.elements {
        element.orientation = mirror_point(element.orientation);
    }
    for mass in &mut m.masses {
        mass.offset = mirror_point(mass.offset);
        for (r, row) in mass.inertia.iter_mut().enumerate() {
            for (col, value) in row.iter_mut().enumerate() {
                if (r == 1) != (col == 1) {
                    *value = 0.0 - *value;
                }
            }
        }
    }
    for surface in &mut m.lifting_surfaces {
        surface.name = name.into();
        for station in &mut surface.stations {
            station.leading_edge = mirror_point(station.leading_edge);
        }
    }
    m
}

/// `0.0 - y` rather than `-y` so that points on the centre line keep y = +0.
fn mirror_point([x, y, z]: [f64; 3]) -> [f64; 3] {
    [x, 0.0 - y, z]
}

pub(crate) fn node_ref(component: &str, node: &str) -> NodeRef {
    NodeRef {
        component: component.into(),
        node: node.into(),
    }
}
