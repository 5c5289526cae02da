//! Geometrically nonlinear statics of the co-rotational beam: docs/validation.md N1–N5.

mod common;

use common::{cantilever, rel, section};
use flexloads::model::{StickModel, ValidatedModel};
use flexloads::structure::{
    Configuration, LinearStructure, LoadCase, NewtonOptions, NodalLoad, NonlinearStructure,
    element_local_forces, exp_map, log_map,
};
use nalgebra::Vector3;

const L: f64 = 1.0;
const EI: f64 = 1.0e4;

/// A slender cantilever along +x (v = +z), so tip load along +z bends it in plane 1.
fn elastica(elements: usize) -> (ValidatedModel, NonlinearStructure) {
    let sec = section(1e9, 1e4, EI, EI, 1.0, 0.01);
    let v = cantilever(elements, L, [1.0, 0.0, 0.0], [0.0, 0.0, 1.0], sec)
        .validate()
        .expect("valid");
    let s = NonlinearStructure::new(LinearStructure::new(&v).expect("assembles")).expect("pattern");
    (v, s)
}

fn tip_load(node: usize, force: Vector3<f64>, moment: Vector3<f64>) -> LoadCase {
    LoadCase {
        dead: vec![NodalLoad {
            node,
            force,
            moment,
        }],
        ..Default::default()
    }
}

/// docs/validation.md N1: cantilever elastica under a dead vertical tip load, k = PL²/EI
/// (Mattiasson 1981 / Bisshopp & Drucker): w/L, (L−u)/L and tip rotation within 0.5 % at 20
/// elements.
#[test]
fn n1_elastica_dead_tip_load() {
    let cases = [
        (1.0, 0.30172, 0.05643, 26.434),
        (2.0, 0.49346, 0.16064, 44.791),
        (5.0, 0.71379, 0.38763, 69.635),
        (10.0, 0.81061, 0.55500, 81.949),
    ];
    let (v, s) = elastica(20);
    let tip = v.topology().nodes.len() - 1;
    for (k, w_ref, short_ref, rot_ref) in cases {
        let loads = tip_load(
            tip,
            Vector3::new(0.0, 0.0, k * EI / (L * L)),
            Vector3::zeros(),
        );
        let eq = s
            .solve_static(&loads, &NewtonOptions::default())
            .expect("converges");
        let n = eq.configuration.nodes[tip];
        let w = n.x.z / L;
        let shortening = (L - n.x.x) / L;
        let rotation = log_map(&n.r).norm().to_degrees();
        println!(
            "k={k}: w/L {w:.5} ({w_ref}), (L−u)/L {shortening:.5} ({short_ref}), θ {rotation:.3}° ({rot_ref}); {} increments, {} iterations",
            eq.increments, eq.iterations
        );
        assert!(rel(w, w_ref) < 0.005, "k={k} w/L {w}");
        assert!(
            rel(shortening, short_ref) < 0.005,
            "k={k} shortening {shortening}"
        );
        assert!(rel(rotation, rot_ref) < 0.005, "k={k} rotation {rotation}");
    }
}

/// docs/validation.md N2: a tip moment M = 2πEI/L rolls the cantilever into a full circle (tip back
/// at the root within 1e-3·L at 20+ elements); M = πEI/L gives a half circle, tip at height 2L/π.
#[test]
fn n2_roll_up_under_tip_moment() {
    let (v, s) = elastica(20);
    let tip = v.topology().nodes.len() - 1;
    let options = NewtonOptions {
        initial_step: 0.05,
        ..Default::default()
    };
    // Moment about −y bends the +x beam towards +z.
    let half = s
        .solve_static(
            &tip_load(
                tip,
                Vector3::zeros(),
                Vector3::new(0.0, -std::f64::consts::PI * EI / L, 0.0),
            ),
            &options,
        )
        .expect("half circle");
    let x = half.configuration.nodes[tip].x;
    println!(
        "half circle tip {x:?}, expected (0, 0, {})",
        2.0 * L / std::f64::consts::PI
    );
    assert!(x.x.abs() < 1e-3 * L && (x.z - 2.0 * L / std::f64::consts::PI).abs() < 1e-3 * L);
    let full = s
        .solve_static(
            &tip_load(
                tip,
                Vector3::zeros(),
                Vector3::new(0.0, -2.0 * std::f64::consts::PI * EI / L, 0.0),
            ),
            &options,
        )
        .expect("full circle");
    let x = full.configuration.nodes[tip].x;
    println!(
        "full circle tip {x:?}; {} increments, {} iterations",
        full.increments, full.iterations
    );
    assert!(x.norm() < 1e-3 * L, "tip {x:?}");
}

/// docs/validation.md N3: Bathe & Bolourchi (1979) 45° bend, radius 100, unit square section,
/// E = 1e7, ν = 0, 8 elements, tip load 600 normal to its plane: tip displacements 13.4 and
/// 23.5 in plane and 53.4 out of plane (Simo & Vu-Quoc 13.48, 23.48, 53.37), within 2 %.
#[test]
fn n3_bathe_bolourchi_45_degree_bend() {
    let (e, g) = (1.0e7, 0.5e7);
    // Section data of the benchmark as posed by Simo & Vu-Quoc (1986): A = 1, I₁ = I₂ = 1/12,
    // J = 1/6 (the polar moment, as in the original problem), G = E/2.
    let (a, i, j) = (1.0, 1.0 / 12.0, 1.0 / 6.0);
    let sec = section(e * a, g * j, e * i, e * i, 1.0, 0.01);
    let n = 8;
    let mut model: StickModel = cantilever(n, 1.0, [0.0, 1.0, 0.0], [0.0, 0.0, 1.0], sec);
    // Arc in the x–y plane, clamped end tangent along +y, centre at (100, 0, 0).
    for (k, node) in model.components[0].nodes.iter_mut().enumerate() {
        let phi = std::f64::consts::FRAC_PI_4 * k as f64 / n as f64;
        node.position = [100.0 * (1.0 - phi.cos()), 100.0 * phi.sin(), 0.0];
    }
    let v = model.validate().expect("valid");
    let s = NonlinearStructure::new(LinearStructure::new(&v).expect("assembles")).expect("pattern");
    let tip = n;
    let eq = s
        .solve_static(
            &tip_load(tip, Vector3::new(0.0, 0.0, 600.0), Vector3::zeros()),
            &NewtonOptions::default(),
        )
        .expect("converges");
    let u = eq.configuration.nodes[tip].x - s.linear.positions[tip];
    println!("tip displacement {u:?}; reference (−13.4, −23.5, 53.4)");
    assert!(
        rel(-u.x, 13.4) < 0.02 && rel(-u.y, 23.5) < 0.02 && rel(u.z, 53.4) < 0.02,
        "{u:?}"
    );
}

/// docs/validation.md N4: for loads 1e-6 of N1's the co-rotational solution equals the linear one
/// to 1e-6 relative.
#[test]
fn n4_small_load_limit_is_the_linear_solution() {
    let (v, s) = elastica(20);
    let tip = v.topology().nodes.len() - 1;
    let force = Vector3::new(0.0, 0.3, 1.0) * (1e-6 * EI / (L * L));
    let moment = Vector3::new(0.2, -0.1, 0.05) * 1e-6 * EI;
    let linear = s
        .linear
        .solve_static(&[NodalLoad {
            node: tip,
            force,
            moment,
        }])
        .expect("linear");
    let eq = s
        .solve_static(
            &tip_load(tip, force, moment),
            &NewtonOptions {
                initial_step: 1.0,
                ..Default::default()
            },
        )
        .expect("nonlinear");
    let scale = linear.q.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    for node in 0..v.topology().nodes.len() {
        let d = eq.configuration.displacement(&s.linear, node);
        for (k, (a, b)) in d.iter().zip(&linear.nodes[node]).enumerate() {
            assert!(
                (a - b).abs() <= 1e-6 * scale,
                "node {node} dof {k}: {a} vs {b}"
            );
        }
    }
}

/// docs/validation.md N5: translating and rotating a deformed model as a whole (any large rotation)
/// leaves every element's internal forces unchanged.
#[test]
fn n5_rigid_motion_leaves_internal_forces_unchanged() {
    let (v, s) = elastica(10);
    let tip = v.topology().nodes.len() - 1;
    let eq = s
        .solve_static(
            &tip_load(
                tip,
                Vector3::new(0.0, 1.5 * EI, 2.0 * EI),
                Vector3::new(0.3 * EI, 0.0, 0.0),
            ),
            &NewtonOptions::default(),
        )
        .expect("converges");
    let before = element_local_forces(&s, &eq.configuration);
    for rotation in [
        Vector3::new(2.5, -1.0, 0.3),
        Vector3::new(0.0, 3.0, 0.0),
        Vector3::new(-0.4, 0.9, 2.2),
    ] {
        let q = exp_map(&rotation);
        let t = Vector3::new(12.0, -4.0, 7.5);
        let moved = Configuration {
            nodes: eq
                .configuration
                .nodes
                .iter()
                .map(|n| flexloads::structure::NodeState {
                    x: q * n.x + t,
                    r: q * n.r,
                })
                .collect(),
        };
        let after = element_local_forces(&s, &moved);
        let scale = before.iter().map(|f| f.norm()).fold(0.0, f64::max);
        for (a, b) in before.iter().zip(&after) {
            assert!((a - b).norm() < 1e-8 * scale, "{a} vs {b}");
        }
    }
}
