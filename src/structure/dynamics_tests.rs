//! Unit tests of `dynamics.rs`: tangents against finite differences, typed failures.

use super::*;
use crate::model::*;
use crate::structure::assembly::LinearStructure;
use crate::structure::nonlinear::LoadCase;
use crate::structure::statics::NodalLoad;
use crate::structure::transient::{ExternalLoads, LoadHistory};

fn structure() -> NonlinearStructure {
    let sec = Section {
        nonstructural_mass: 0.0,
        cg_offset: 0.05,
        ..Section::stiffness(1e7, 1e4, 1e4, 1e4).with_mass(1.0, 0.01)
    };
    let n = 4;
    let nodes = (0..=n)
        .map(|i| Node {
            id: format!("n{i}"),
            position: [0.1 * i as f64, 0.25 * i as f64, 0.0],
        })
        .collect();
    let elements = (0..n)
        .map(|i| BeamElement {
            id: format!("e{i}"),
            nodes: [format!("n{i}"), format!("n{}", i + 1)],
            orientation: [0.0, 0.0, 1.0],
            section: sec.clone(),
        })
        .collect();
    let m = StickModel {
        schema: STICK_MODEL_SCHEMA.into(),
        name: "t".into(),
        description: None,
        units: UnitSystem::Si,
        components: vec![Component {
            name: "w".into(),
            kind: ComponentKind::Wing,
            nodes,
            elements,
            masses: vec![LumpedMass {
                id: "m".into(),
                node: "n4".into(),
                mass: 2.0,
                offset: [0.1, -0.05, 0.2],
                inertia: [[0.3, 0.0, 0.01], [0.0, 0.2, 0.0], [0.01, 0.0, 0.4]],
            }],
            lifting_surfaces: vec![],
        }],
        connections: vec![],
        boundary: Boundary::Clamped {
            nodes: vec![NodeRef {
                component: "w".into(),
                node: "n0".into(),
            }],
        },
        monitoring_stations: vec![],
    };
    let v = m.validate().expect("valid");
    NonlinearStructure::new(LinearStructure::new(&v).expect("structure")).expect("pattern")
}

#[test]
fn dynamic_tangent_matches_finite_differences() {
    let s = structure();
    let tip = 4;
    let case = LoadCase {
        dead: vec![NodalLoad {
            node: tip,
            force: Vector3::new(0.0, 0.0, 3e3),
            moment: Vector3::new(200.0, 0.0, 0.0),
        }],
        ..Default::default()
    };
    let one = |_t: f64| 1.0;
    let mut loads = LoadHistory {
        case: &case,
        amplitude: &one,
    };
    let options = TransientOptions::new(1e-3, Kinematics::Nonlinear);
    let solver = TransientSolver::new(&s, None, options);
    let mut state = solver.initial_state(Configuration::reference(&s.linear), &mut loads);
    for (i, v) in state.velocity.iter_mut().enumerate() {
        *v = 0.3 * ((i * 5 % 7) as f64 - 3.0);
    }
    // An iterate of the next step, away from equilibrium.
    let (h, sc) = (options.step, options.scheme);
    let beta_p = (1.0 - sc.alpha_m) / (h * h * sc.beta * (1.0 - sc.alpha_f));
    let gamma_p = sc.gamma / (h * sc.beta);
    let n = s.dof_count();
    let mut theta: Vec<f64> = (0..n)
        .map(|i| h * state.velocity[i] + 0.01 * ((i * 7 % 5) as f64 - 2.0) * h)
        .collect();
    let mut next = state.clone();
    next.time += h;
    solver.place(&state, &theta, &mut next);
    solver.kinematic_update(&state, &theta, &mut next);
    let lambdas = solver.rotation_jacobians(&state, &theta);
    let ext = ExternalLoads {
        case: case.clone(),
        lambda: 1.0,
        tangent: Vec::new(),
    };
    let t = solver
        .residual(&next, &ext, Some((beta_p, gamma_p, &lambdas)), None)
        .tangent;
    let k = s.pattern().matrix(t.expect("tangent")).to_dense();
    let eps = 1e-7;
    let mut worst: f64 = 0.0;
    for j in 0..n {
        let mut r = [Vec::new(), Vec::new()];
        for (side, sign) in [(0, 1.0), (1, -1.0)] {
            let mut trial = next.clone();
            let mut th = theta.clone();
            let mut d = vec![0.0; n];
            d[j] = sign * eps;
            solver.correct(&state, &d, &mut trial, &mut th);
            solver.kinematic_update(&state, &th, &mut trial);
            r[side] = solver.residual(&trial, &ext, None, None).r;
        }
        for i in 0..n {
            let fd = (r[0][i] - r[1][i]) / (2.0 * eps);
            let e = (fd - k[(i, j)]).abs() / (1.0 + k[(i, j)].abs().max(fd.abs()));
            if e > 1e-4 {
                eprintln!("({i}, {j}): analytic {:e} fd {fd:e}", k[(i, j)]);
            }
            worst = worst.max(e);
        }
    }
    theta.clear();
    assert!(worst < 1e-4, "worst relative tangent error {worst:e}");
    let mut state = solver.initial_state(Configuration::reference(&s.linear), &mut loads);
    for _ in 0..20 {
        let (next, report) = solver.step(&state, &mut loads).expect("step converges");
        assert!(report.iterations <= 6, "{report:?}");
        state = next;
    }
}
