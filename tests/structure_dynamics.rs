//! Structural dynamics with the implicit generalised-α integrator: step response of the linear
//! model, docs/validation.md N6 (energy of undamped nonlinear free vibration), and the free-free
//! GBJ falling under gravity in linear and nonlinear kinematics.

mod common;

use common::{cantilever, rel, section};
use flexloads::model::ValidatedModel;
use flexloads::reference::gbj;
use flexloads::structure::{
    Configuration, GeneralizedAlpha, Kinematics, LinearStructure, LoadCase, LoadHistory,
    ModalAnalysis, ModalDamping, ModalModel, NewtonOptions, NodalLoad, NonlinearStructure,
    TransientOptions, TransientSolver,
};
use nalgebra::Vector3;

const EI: f64 = 1.0e4;

fn beam(elements: usize, ea: f64) -> (ValidatedModel, NonlinearStructure) {
    let sec = section(ea, 1e4, EI, EI, 1.0, 0.01);
    let v = cantilever(elements, 1.0, [1.0, 0.0, 0.0], [0.0, 0.0, 1.0], sec)
        .validate()
        .expect("valid");
    let s = NonlinearStructure::new(LinearStructure::new(&v).expect("assembles")).expect("pattern");
    (v, s)
}

/// An undamped cantilever whose tip mass dominates, under a suddenly applied tip load, peaks at
/// twice the static deflection (single-degree-of-freedom dynamic amplification 2; within 1 %).
#[test]
fn suddenly_applied_tip_load_doubles_the_static_deflection() {
    let mut model = cantilever(
        20,
        1.0,
        [1.0, 0.0, 0.0],
        [0.0, 0.0, 1.0],
        section(1e9, 1e4, EI, EI, 1.0, 0.01),
    );
    model.components[0]
        .masses
        .push(flexloads::model::LumpedMass {
            id: "tip".into(),
            node: "n20".into(),
            mass: 20.0,
            offset: [0.0; 3],
            inertia: [[0.0; 3]; 3],
        });
    let v = model.validate().expect("valid");
    let s = NonlinearStructure::new(LinearStructure::new(&v).expect("assembles")).expect("pattern");
    let tip = v.topology().nodes.len() - 1;
    let p = 1e-3 * EI;
    let case = LoadCase {
        dead: vec![NodalLoad {
            node: tip,
            force: Vector3::new(0.0, 0.0, p),
            moment: Vector3::zeros(),
        }],
        ..Default::default()
    };
    let static_tip = s.linear.solve_static(&case.dead).expect("static").nodes[tip][2];
    let modes = ModalAnalysis::default().solve(&s.linear).expect("modes");
    let period = 2.0 * std::f64::consts::PI / modes.omega[0];
    let mut options = TransientOptions::new(period / 200.0, Kinematics::Linear);
    options.scheme = GeneralizedAlpha::from_spectral_radius(1.0);
    let solver = TransientSolver::new(&s, None, options);
    let step = |_t: f64| 1.0;
    let mut loads = LoadHistory {
        case: &case,
        amplitude: &step,
    };
    let mut state = solver.initial_state(Configuration::reference(&s.linear), &mut loads);
    let mut peak: f64 = 0.0;
    while state.time < 1.2 * period {
        state = solver.step(&state, &mut loads).expect("step").0;
        peak = peak.max(state.configuration.nodes[tip].x.z);
    }
    println!(
        "static tip {static_tip:.6e}, dynamic peak {peak:.6e}, ratio {:.5}",
        peak / static_tip
    );
    assert!(
        rel(peak / static_tip, 2.0) < 0.01,
        "ratio {}",
        peak / static_tip
    );
}

/// The modal-reduced linear model and the full linear model agree within 0.5 % on the tip
/// response of a uniform cantilever to a suddenly applied load when enough modes are kept, and
/// the convergence report shows the peak settling as modes are added.
#[test]
fn modal_reduction_converges_to_the_full_linear_response() {
    let (v, s) = beam(20, 1e9);
    let tip = v.topology().nodes.len() - 1;
    let p = 1e-3 * EI;
    let case = LoadCase {
        dead: vec![NodalLoad {
            node: tip,
            force: Vector3::new(0.0, 0.0, p),
            moment: Vector3::zeros(),
        }],
        ..Default::default()
    };
    let modes = ModalAnalysis::default().solve(&s.linear).expect("modes");
    let damping = ModalDamping::new(&s.linear, &modes, 0.02);
    let period = 2.0 * std::f64::consts::PI / modes.omega[0];
    let (h, duration) = (period / 200.0, 1.5 * period);
    let solver = TransientSolver::new(
        &s,
        Some(&damping),
        TransientOptions::new(h, Kinematics::Linear),
    );
    let step = |_t: f64| 1.0;
    let mut loads = LoadHistory {
        case: &case,
        amplitude: &step,
    };
    let mut state = solver.initial_state(Configuration::reference(&s.linear), &mut loads);
    let mut full = vec![0.0];
    while state.time < duration - 1e-12 {
        state = solver.step(&state, &mut loads).expect("step").0;
        full.push(state.configuration.nodes[tip].x.z);
    }
    let f = s.linear.load_vector(&case.dead);
    let force = |_t: f64| f.clone();
    let dof = s.linear.dofs.node_map(tip).expect("free tip").0 + 2;
    let march = flexloads::structure::ModalMarch {
        duration,
        step: h,
        scheme: TransientOptions::new(h, Kinematics::Linear).scheme,
    };
    let report = flexloads::structure::modal_convergence(
        &modes,
        &[2, 4, 8, 16, 30],
        0.02,
        &force,
        dof,
        march,
    );
    println!(
        "modal convergence of the tip peak: {:?}, last change {:.2e}",
        report.peaks, report.last_change
    );
    assert!(report.last_change < 1e-3);
    let modal = ModalModel::new(&modes, 30, 0.02).respond(&force, &[dof], march);
    let peak = full.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    let worst = full
        .iter()
        .zip(&modal.values)
        .map(|(a, b)| (a - b[0]).abs())
        .fold(0.0, f64::max);
    println!(
        "full peak {peak:.6e}, worst modal−full difference {worst:.3e} ({:.3} % of the peak)",
        100.0 * worst / peak
    );
    assert!(worst < 0.005 * peak);
}

/// docs/validation.md N6: releasing the N1 k = 2 state, the undamped nonlinear free vibration
/// conserves total energy within 0.5 % over 10 periods with the non-dissipative setting ρ∞ = 1.
#[test]
fn n6_nonlinear_free_vibration_conserves_energy() {
    let (v, s) = beam(20, 1e7);
    let tip = v.topology().nodes.len() - 1;
    let case = LoadCase {
        dead: vec![NodalLoad {
            node: tip,
            force: Vector3::new(0.0, 0.0, 2.0 * EI),
            moment: Vector3::zeros(),
        }],
        ..Default::default()
    };
    let eq = s
        .solve_static(&case, &NewtonOptions::default())
        .expect("k = 2 state");
    let none = LoadCase::default();
    let zero = |_t: f64| 0.0;
    let mut loads = LoadHistory {
        case: &none,
        amplitude: &zero,
    };
    let omega1 = 1.8751_f64.powi(2) * EI.sqrt();
    let period = 2.0 * std::f64::consts::PI / omega1;
    let mut options = TransientOptions::new(period / 100.0, Kinematics::Nonlinear);
    options.scheme = GeneralizedAlpha::from_spectral_radius(1.0);
    let solver = TransientSolver::new(&s, None, options);
    let mut state = solver.initial_state(eq.configuration, &mut loads);
    let e0 = solver.kinetic_energy(&state) + solver.strain_energy(&state);
    let (mut worst, mut min_tip, mut iterations) = (0.0_f64, f64::INFINITY, 0);
    while state.time < 10.0 * period {
        let (next, report) = solver.step(&state, &mut loads).expect("step");
        state = next;
        iterations += report.iterations;
        min_tip = min_tip.min(state.configuration.nodes[tip].x.z);
        let e = solver.kinetic_energy(&state) + solver.strain_energy(&state);
        worst = worst.max(rel(e, e0));
    }
    println!(
        "E0 {e0:.6}, worst relative energy drift {worst:.3e}, lowest tip z {min_tip:.4}, {iterations} Newton iterations"
    );
    assert!(
        min_tip < -0.3,
        "the released beam swings through: lowest tip z {min_tip}"
    );
    assert!(worst < 0.005, "energy drift {worst}");
}

/// The free-free GBJ under gravity alone falls with acceleration g and carries no internal load
/// (wing root bending moment below 1e-6 of the 1-g value), in linear and nonlinear dynamics.
#[test]
fn gbj_falls_freely_without_internal_load() {
    let v = gbj(1).validate().expect("GBJ");
    let s = NonlinearStructure::new(LinearStructure::new(&v).expect("assembles")).expect("pattern");
    let modes = ModalAnalysis::default().solve(&s.linear).expect("modes");
    let damping = ModalDamping::new(&s.linear, &modes, 0.02);
    let g = 9.80665;
    let case = LoadCase {
        gravity: Some(Vector3::new(0.0, 0.0, -g)),
        ..Default::default()
    };
    let one = |_t: f64| 1.0;
    let mut loads = LoadHistory {
        case: &case,
        amplitude: &one,
    };
    let root = v
        .topology()
        .stations
        .iter()
        .find(|s| s.name == "wing_root_right")
        .expect("root station")
        .element;
    // 1-g scale: the wing root bending moment the right wing's own weight would cause if held at
    // the root (Σ m g |y − y_root|), a conservative lower bound of the flight 1-g moment.
    let root_y = s.linear.positions[v.topology().elements[root].nodes[0]].y;
    let wing = v
        .model()
        .components
        .iter()
        .position(|c| c.name == "wing_right")
        .expect("wing");
    let one_g: f64 = v
        .topology()
        .nodes
        .iter()
        .enumerate()
        .filter(|(_, n)| n.component == wing && n.position.y > root_y)
        .map(|(i, n)| s.linear.bodies[i].mass * g * (n.position.y - root_y))
        .sum();
    for kinematics in [Kinematics::Linear, Kinematics::Nonlinear] {
        let solver =
            TransientSolver::new(&s, Some(&damping), TransientOptions::new(0.01, kinematics));
        let mut state = solver.initial_state(Configuration::reference(&s.linear), &mut loads);
        let mut worst_moment: f64 = 0.0;
        while state.time < 1.0 - 1e-9 {
            state = solver.step(&state, &mut loads).expect("step").0;
            let c = &state.configuration;
            let res = s.elements[root].response(
                &c.nodes[s.linear.element_nodes[root][0]],
                &c.nodes[s.linear.element_nodes[root][1]],
            );
            let lf = res.local_force;
            worst_moment = worst_moment.max(lf.fixed_rows::<6>(1).amax());
        }
        let t = state.time;
        for (i, n) in state.configuration.nodes.iter().enumerate() {
            let expected = s.linear.positions[i] + Vector3::new(0.0, 0.0, -0.5 * g * t * t);
            assert!(
                (n.x - expected).norm() < 1e-9,
                "{kinematics:?}: node {i} at {:?}, expected {expected:?}",
                n.x
            );
        }
        println!(
            "{kinematics:?}: after {t:.2} s, worst root moment {worst_moment:.3e} N·m against a 1-g scale {one_g:.3e} N·m"
        );
        assert!(
            worst_moment < 1e-6 * one_g,
            "{kinematics:?}: root moment {worst_moment}"
        );
    }
}
