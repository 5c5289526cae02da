//! Linear structure validation: docs/validation.md S1 (static cantilever) and S2 (cantilever
//! frequencies with lumped masses).

mod common;

use common::{cantilever, rel, section};
use flexloads::structure::{LinearStructure, ModalAnalysis, NodalLoad};
use nalgebra::Vector3;

fn tip_solution(
    model: flexloads::model::StickModel,
    force: Vector3<f64>,
    moment: Vector3<f64>,
) -> [f64; 6] {
    let v = model.validate().expect("valid cantilever");
    let s = LinearStructure::new(&v).expect("assembles");
    let tip = v.topology().nodes.len() - 1;
    let sol = s
        .solve_static(&[NodalLoad {
            node: tip,
            force,
            moment,
        }])
        .expect("solves");
    sol.nodes[tip]
}

/// docs/validation.md S1: δ = PL³/(3EI), θ = ML/EI, φ = TL/GJ, exact for the cubic element with
/// one element (1e-9 relative).
#[test]
fn s1_cantilever_tip_force_moment_torque_one_element() {
    let (l, ea, gj, ei1, ei2) = (3.7, 2.0e8, 3.0e5, 4.0e5, 9.0e6);
    // Beam along y with v = z: local y = global z (plane 1, ei1), local z = global x (ei2).
    let sec = section(ea, gj, ei1, ei2, 1.0, 0.1);
    let model = || cantilever(1, l, [0.0, 1.0, 0.0], [0.0, 0.0, 1.0], sec.clone());
    let (p, m, t) = (1234.0, 567.0, 89.0);
    // Tip force along z bends in plane 1.
    let u = tip_solution(model(), Vector3::new(0.0, 0.0, p), Vector3::zeros());
    assert!(rel(u[2], p * l.powi(3) / (3.0 * ei1)) < 1e-9, "δ1 {}", u[2]);
    // Tip force along x bends in plane 2.
    let u = tip_solution(model(), Vector3::new(p, 0.0, 0.0), Vector3::zeros());
    assert!(rel(u[0], p * l.powi(3) / (3.0 * ei2)) < 1e-9, "δ2 {}", u[0]);
    // Tip moment about global x (plane 1 bending): θ = ML/EI1.
    let u = tip_solution(model(), Vector3::zeros(), Vector3::new(m, 0.0, 0.0));
    assert!(rel(u[3], m * l / ei1) < 1e-9, "θ {}", u[3]);
    // Tip torque about the beam axis y: φ = TL/GJ.
    let u = tip_solution(model(), Vector3::zeros(), Vector3::new(0.0, t, 0.0));
    assert!(rel(u[4], t * l / gj) < 1e-9, "φ {}", u[4]);
    // Axial force: PL/EA.
    let u = tip_solution(model(), Vector3::new(0.0, p, 0.0), Vector3::zeros());
    assert!(rel(u[1], p * l / ea) < 1e-9, "axial {}", u[1]);
}

/// S1 for an arbitrarily oriented beam: the element is frame-invariant.
#[test]
fn s1_skew_cantilever_matches_the_aligned_one() {
    let (l, ei) = (2.0, 5.0e5);
    let sec = section(1e9, 4e5, ei, ei * 3.0, 1.0, 0.1);
    let axis = Vector3::new(0.3, 0.8, -0.2).normalize();
    let v = Vector3::new(0.0, 0.0, 1.0);
    let ez = axis.cross(&v).normalize();
    let ey = ez.cross(&axis);
    let p = 250.0;
    let model = cantilever(4, l, axis.into(), v.into(), sec);
    let u = tip_solution(model, ey * p, Vector3::zeros());
    let along_y = Vector3::new(u[0], u[1], u[2]).dot(&ey);
    assert!(
        rel(along_y, p * l.powi(3) / (3.0 * ei)) < 1e-9,
        "δ {along_y}"
    );
}

/// Timoshenko: δ = PL³/(3EI) + PL/(κGA) for a cantilever under tip shear.
#[test]
fn s1_timoshenko_adds_shear_deflection() {
    let (l, ei, ga) = (1.5, 2.0e6, 3.0e6);
    let mut sec = section(1e9, 1e6, ei, ei, 1.0, 0.1);
    sec.ga1 = Some(ga);
    sec.ga2 = Some(ga);
    let p = 1000.0;
    let u = tip_solution(
        cantilever(1, l, [0.0, 1.0, 0.0], [0.0, 0.0, 1.0], sec),
        Vector3::new(0.0, 0.0, p),
        Vector3::zeros(),
    );
    assert!(
        rel(u[2], p * l.powi(3) / (3.0 * ei) + p * l / ga) < 1e-9,
        "δ {}",
        u[2]
    );
}

fn cantilever_frequencies(n: usize) -> Vec<f64> {
    let (l, ei, gj, m, ip) = (10.0, 2.0e5, 1.0e5, 5.0, 0.4);
    // In-plane bending and axial pushed far away so that flap bending and torsion are the lowest.
    let sec = section(1e12, gj, ei, ei * 1e6, m, ip);
    let v = cantilever(n, l, [0.0, 1.0, 0.0], [0.0, 0.0, 1.0], sec)
        .validate()
        .expect("valid");
    let s = LinearStructure::new(&v).expect("assembles");
    ModalAnalysis::default().solve(&s).expect("modes").omega
}

fn nearest(values: &[f64], target: f64) -> f64 {
    *values
        .iter()
        .min_by(|a, b| (*a - target).abs().total_cmp(&(*b - target).abs()))
        .expect("modes")
}

/// docs/validation.md S2: ω_n = (β_nL)²√(EI/(mL⁴)), β_nL = 1.8751, 4.6941, 7.8548, and torsion
/// (2n−1)(π/2)√(GJ/(I_p L²)): modes 1–2 within 1 %, mode 3 within 2 % at 20 elements,
/// converging with refinement.
#[test]
fn s2_cantilever_frequencies_lumped_mass() {
    let (l, ei, gj, m, ip) = (10.0_f64, 2.0e5, 1.0e5, 5.0_f64, 0.4_f64);
    let bending: Vec<f64> = [1.8751_f64, 4.6941, 7.8548]
        .iter()
        .map(|b| b * b * (ei / (m * l.powi(4))).sqrt())
        .collect();
    let torsion: Vec<f64> = (1..=3)
        .map(|n| (2 * n - 1) as f64 * std::f64::consts::FRAC_PI_2 * (gj / (ip * l * l)).sqrt())
        .collect();
    let w20 = cantilever_frequencies(20);
    let w40 = cantilever_frequencies(40);
    let tolerances = [0.01, 0.01, 0.02];
    for (k, reference) in bending.iter().chain(&torsion).enumerate() {
        let e20 = rel(nearest(&w20, *reference), *reference);
        let e40 = rel(nearest(&w40, *reference), *reference);
        println!(
            "mode {k}: reference {reference:.4} rad/s, error 20 el {e20:.2e}, 40 el {e40:.2e}"
        );
        assert!(e20 < tolerances[k % 3], "mode {k}: {e20}");
        assert!(e40 < e20, "mode {k} does not converge: {e20} → {e40}");
    }
}

/// Rigid links are eliminated exactly (master–slave, no penalty): a force applied at a node
/// rigidly offset from the tip equals that force plus its moment r × F applied at the tip.
#[test]
fn rigid_link_transfers_force_and_moment_exactly() {
    use flexloads::model::{Component, ComponentKind, Connection, ConnectionKind, Node, NodeRef};
    let sec = section(1e8, 2e5, 3e5, 4e6, 2.0, 0.1);
    let offset = Vector3::new(0.7, 0.2, -0.4);
    let force = Vector3::new(30.0, -12.0, 80.0);
    let plain = cantilever(5, 4.0, [0.0, 1.0, 0.0], [0.0, 0.0, 1.0], sec.clone());
    let mut linked = plain.clone();
    let tip = [0.0, 4.0, 0.0];
    linked.components.push(Component {
        name: "store".into(),
        kind: ComponentKind::Other,
        nodes: vec![Node {
            id: "p".into(),
            position: [tip[0] + offset.x, tip[1] + offset.y, tip[2] + offset.z],
        }],
        elements: vec![],
        masses: vec![],
        lifting_surfaces: vec![],
    });
    linked.connections.push(Connection {
        name: "pylon".into(),
        kind: ConnectionKind::Rigid,
        master: NodeRef {
            component: "beam".into(),
            node: "n5".into(),
        },
        slave: NodeRef {
            component: "store".into(),
            node: "p".into(),
        },
    });
    let direct = tip_solution(plain, force, offset.cross(&force));
    let v = linked.validate().expect("valid");
    let s = LinearStructure::new(&v).expect("assembles");
    let store = v.topology().nodes.len() - 1;
    let sol = s
        .solve_static(&[NodalLoad {
            node: store,
            force,
            moment: Vector3::zeros(),
        }])
        .expect("solves");
    let beam_tip = store - 1;
    for i in 0..6 {
        assert!(
            (sol.nodes[beam_tip][i] - direct[i]).abs()
                <= 1e-12 * direct.iter().fold(0.0_f64, |a, b| a.max(b.abs())),
            "dof {i}"
        );
    }
    // The slave follows the master rigidly: u_p = u_tip + θ_tip × r.
    let u_tip = Vector3::new(direct[0], direct[1], direct[2]);
    let th = Vector3::new(direct[3], direct[4], direct[5]);
    let expected = u_tip + th.cross(&offset);
    for i in 0..3 {
        assert!((sol.nodes[store][i] - expected[i]).abs() < 1e-12 * expected.norm());
    }
}
