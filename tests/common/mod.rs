//! Shared builders for the integration tests.
#![allow(dead_code)]

use flexloads::model::*;

/// A uniform section with the given stiffnesses and mass properties.
pub fn section(ea: f64, gj: f64, ei1: f64, ei2: f64, mass: f64, torsional_inertia: f64) -> Section {
    Section::stiffness(ea, gj, ei1, ei2).with_mass(mass, torsional_inertia)
}

/// A straight cantilever of `n` equal elements from the origin along `axis`, clamped at the
/// root node "n0", with orientation vector `v`.
pub fn cantilever(n: usize, length: f64, axis: [f64; 3], v: [f64; 3], sec: Section) -> StickModel {
    let nodes = (0..=n)
        .map(|i| {
            let s = length * i as f64 / n as f64;
            Node {
                id: format!("n{i}"),
                position: [axis[0] * s, axis[1] * s, axis[2] * s],
            }
        })
        .collect();
    let elements = (0..n)
        .map(|i| BeamElement {
            id: format!("e{i}"),
            nodes: [format!("n{i}"), format!("n{}", i + 1)],
            orientation: v,
            section: sec.clone(),
        })
        .collect();
    StickModel {
        schema: STICK_MODEL_SCHEMA.into(),
        name: "cantilever".into(),
        description: None,
        units: UnitSystem::Si,
        components: vec![Component {
            name: "beam".into(),
            kind: ComponentKind::Wing,
            nodes,
            elements,
            masses: vec![],
            lifting_surfaces: vec![],
        }],
        connections: vec![],
        boundary: Boundary::Clamped {
            nodes: vec![NodeRef {
                component: "beam".into(),
                node: "n0".into(),
            }],
        },
        monitoring_stations: vec![],
    }
}

/// Relative error.
pub fn rel(value: f64, reference: f64) -> f64 {
    ((value - reference) / reference).abs()
}

/// A rigid airfoil for 2D strip theory: one strip of unit span (y from 0 to 1) with its leading
/// edge at x = 0, carried by one stiff beam element along y at x = `beam_x`; lift slope 2π.
pub fn rigid_airfoil(chord: f64, beam_x: f64) -> ValidatedModel {
    let node = |id: &str, y: f64| Node {
        id: id.into(),
        position: [beam_x, y, 0.0],
    };
    let station = |y: f64| AeroStation {
        leading_edge: [0.0, y, 0.0],
        chord,
        twist_deg: 0.0,
        airfoil: Airfoil {
            cl_alpha: 2.0 * std::f64::consts::PI,
            alpha_zero_deg: 0.0,
            cm0: 0.0,
        },
    };
    StickModel {
        schema: STICK_MODEL_SCHEMA.into(),
        name: "rigid airfoil".into(),
        description: None,
        units: UnitSystem::Si,
        components: vec![Component {
            name: "wing".into(),
            kind: ComponentKind::Wing,
            nodes: vec![node("n0", 0.0), node("n1", 1.0)],
            elements: vec![BeamElement {
                id: "e0".into(),
                nodes: ["n0".into(), "n1".into()],
                orientation: [0.0, 0.0, 1.0],
                section: section(1e9, 1e7, 1e7, 1e8, 10.0, 1.0),
            }],
            masses: Vec::new(),
            lifting_surfaces: vec![LiftingSurface {
                name: "wing".into(),
                stations: vec![station(0.0), station(1.0)],
                control_surface: None,
            }],
        }],
        connections: Vec::new(),
        boundary: Boundary::Free,
        monitoring_stations: Vec::new(),
    }
    .validate()
    .expect("valid airfoil")
}

/// docs/reference-aircraft.md baseline flight: sea level ISA, 140 m/s TAS, at load factor n.
pub fn gbj_flight(load_factor: f64) -> flexloads::analysis::FlightPoint {
    flexloads::analysis::FlightPoint {
        density: 1.225,
        airspeed: 140.0,
        load_factor,
        gravity: 9.80665,
    }
}

/// The aeroelastic GBJ (2 % modal damping, vortex-lattice lift slopes) of a validated model.
pub fn gbj_aeroelastic(
    model: &ValidatedModel,
    load_factor: f64,
) -> flexloads::analysis::AeroelasticModel {
    flexloads::analysis::AeroelasticModel::new(model, gbj_flight(load_factor), 0.02, true)
        .expect("aeroelastic model")
}

/// GBJ with every beam `factor` times stiffer (EA, GJ, EI₁, EI₂), masses unchanged.
pub fn stiffened_gbj(factor: f64) -> ValidatedModel {
    let mut m = flexloads::reference::gbj(1);
    for c in &mut m.components {
        for e in &mut c.elements {
            let s = &mut e.section;
            s.ea *= factor;
            s.gj *= factor;
            s.ei1 *= factor;
            s.ei2 *= factor;
        }
    }
    m.validate().expect("stiffened GBJ")
}
