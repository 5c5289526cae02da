//! Unit tests of `nonlinear.rs`: tangents against finite differences, typed failures.

use super::*;
use crate::model::*;

/// A bent, twisted cantilever with a rigidly linked offset store carrying a mass.
fn structure() -> NonlinearStructure {
    let sec = Section {
        nonstructural_mass: 1.0,
        cg_offset: 0.07,
        ..Section::stiffness(5e6, 2e4, 3e4, 6e4).with_mass(2.0, 0.02)
    };
    let nodes = (0..=4)
        .map(|i| Node {
            id: format!("n{i}"),
            position: [0.15 * i as f64, 0.3 * i as f64, 0.02 * i as f64],
        })
        .collect();
    let elements = (0..4)
        .map(|i| BeamElement {
            id: format!("e{i}"),
            nodes: [format!("n{i}"), format!("n{}", i + 1)],
            orientation: [0.0, 0.1, 1.0],
            section: sec.clone(),
        })
        .collect();
    let m = StickModel {
        schema: STICK_MODEL_SCHEMA.into(),
        name: "t".into(),
        description: None,
        units: UnitSystem::Si,
        components: vec![
            Component {
                name: "w".into(),
                kind: ComponentKind::Wing,
                nodes,
                elements,
                masses: vec![],
                lifting_surfaces: vec![],
            },
            Component {
                name: "store".into(),
                kind: ComponentKind::Engine,
                nodes: vec![Node {
                    id: "p".into(),
                    position: [0.5, 1.3, -0.3],
                }],
                elements: vec![],
                masses: vec![LumpedMass {
                    id: "m".into(),
                    node: "p".into(),
                    mass: 30.0,
                    offset: [0.1, 0.0, 0.05],
                    inertia: [[2.0, 0.0, 0.0], [0.0, 3.0, 0.0], [0.0, 0.0, 4.0]],
                }],
                lifting_surfaces: vec![],
            },
        ],
        connections: vec![Connection {
            name: "pylon".into(),
            kind: ConnectionKind::Rigid,
            master: NodeRef {
                component: "w".into(),
                node: "n4".into(),
            },
            slave: NodeRef {
                component: "store".into(),
                node: "p".into(),
            },
        }],
        boundary: Boundary::Clamped {
            nodes: vec![NodeRef {
                component: "w".into(),
                node: "n0".into(),
            }],
        },
        monitoring_stations: vec![],
    };
    NonlinearStructure::new(LinearStructure::new(&m.validate().expect("valid")).expect("structure"))
        .expect("pattern")
}

fn loads() -> LoadCase {
    LoadCase {
        dead: vec![NodalLoad {
            node: 3,
            force: Vector3::new(10.0, -20.0, 300.0),
            moment: Vector3::new(5.0, 0.0, -7.0),
        }],
        follower: vec![
            NodalLoad {
                node: 4,
                force: Vector3::new(0.0, 40.0, 150.0),
                moment: Vector3::new(30.0, -10.0, 0.0),
            },
            NodalLoad {
                node: 5,
                force: Vector3::new(-60.0, 0.0, 90.0),
                moment: Vector3::new(0.0, 12.0, 8.0),
            },
        ],
        gravity: Some(Vector3::new(0.0, 0.0, -9.81)),
    }
}

/// The assembled tangent is the derivative of the residual along spatial spins, with dead,
/// follower and gravity loads on offset bodies and a rigid link under large rotation.
#[test]
fn assembled_tangent_matches_finite_differences() {
    let s = structure();
    let mut config = Configuration::reference(&s.linear);
    let n = s.dof_count();
    let mut dq: Vec<f64> = (0..n)
        .map(|i| 0.05 * ((i * 7 % 11) as f64 - 5.0) / 5.0)
        .collect();
    for (i, d) in dq.iter_mut().enumerate() {
        if i % 6 >= 3 {
            *d *= 8.0; // rotations of several tenths of a radian
        }
    }
    config.update(&s.linear, &dq);
    let loads = loads();
    let lin = s.linearise(&config, &loads, 1.0, true);
    let k = s.pattern().matrix(lin.tangent.expect("tangent")).to_dense();
    let eps = 1e-7;
    let mut worst: f64 = 0.0;
    for j in 0..n {
        let mut r = [Vec::new(), Vec::new()];
        for (side, sign) in [(0, 1.0), (1, -1.0)] {
            let mut c = config.clone();
            let mut d = vec![0.0; n];
            d[j] = sign * eps;
            c.update(&s.linear, &d);
            r[side] = s.linearise(&c, &loads, 1.0, false).residual;
        }
        for i in 0..n {
            let fd = (r[0][i] - r[1][i]) / (2.0 * eps);
            worst = worst.max((fd - k[(i, j)]).abs() / (1.0 + k.norm_max()));
        }
    }
    assert!(
        worst < 1e-7,
        "worst tangent error relative to ‖K‖: {worst:e}"
    );
}

/// Newton converges quadratically to the equilibrium under follower loads and gravity.
#[test]
fn follower_loads_converge() {
    let s = structure();
    let eq = s
        .solve_static(&loads(), &NewtonOptions::default())
        .expect("converges");
    assert!(
        eq.iterations <= 8 * eq.increments,
        "{} iterations in {} increments",
        eq.iterations,
        eq.increments
    );
}

/// A free model has no static equilibrium: a typed error, never a panic or NaN.
#[test]
fn unsupported_model_fails_with_a_stated_reason() {
    let v = crate::reference::hale(4);
    let mut free = v.clone();
    free.boundary = Boundary::Free;
    let s = NonlinearStructure::new(
        LinearStructure::new(&free.validate().expect("valid")).expect("structure"),
    )
    .expect("pattern");
    let tip = s.linear.positions.len() - 1;
    let case = LoadCase {
        dead: vec![NodalLoad {
            node: tip,
            force: Vector3::new(0.0, 0.0, 10.0),
            moment: Vector3::zeros(),
        }],
        ..Default::default()
    };
    let err = s
        .solve_static(&case, &NewtonOptions::default())
        .expect_err("no support");
    assert_eq!(err.reason, FailureReason::SingularTangent);
    assert_eq!(err.reached, Reached::LoadFactor(0.0));
}

/// A load far past what the iteration budget can follow stops with MaxIterations and the
/// last load factor it reached.
#[test]
fn exhausted_iterations_report_the_last_converged_load() {
    let s = structure();
    let case = LoadCase {
        dead: vec![NodalLoad {
            node: 4,
            force: Vector3::new(0.0, 0.0, 1e9),
            moment: Vector3::zeros(),
        }],
        ..Default::default()
    };
    let options = NewtonOptions {
        max_iterations: 3,
        initial_step: 1.0,
        min_step: 0.25,
        ..Default::default()
    };
    let err = s
        .solve_static(&case, &options)
        .expect_err("cannot converge in 3 iterations");
    assert!(
        matches!(
            err.reason,
            FailureReason::MaxIterations | FailureReason::NotFinite
        ),
        "{err}"
    );
    assert!(matches!(err.reached, Reached::LoadFactor(l) if l < 1.0));
}
