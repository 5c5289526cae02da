//! The reference aircraft GBJ (docs/reference-aircraft.md) through the linear structural core:
//! mass properties, planform, rigid-body and elastic modes, mirror symmetry.

mod common;

use common::rel;
use flexloads::analysis::ModelSummary;
use flexloads::model::StickModel;
use flexloads::reference::gbj;
use flexloads::structure::{Deformation, Symmetry};

fn summary(elements_per_interval: usize, modes: usize) -> ModelSummary {
    let v = gbj(elements_per_interval)
        .validate()
        .expect("GBJ validates");
    ModelSummary::compute(&v, modes).expect("summary")
}

/// docs/reference-aircraft.md "Totals": mass ≈ 34 000 kg (±1 %), CG ≈ 28 % of the MAC (MAC 3.564 m,
/// leading edge at x = 14.434 m; within 0.1 m), wing area 94.25 m², span 29.0 m.
#[test]
fn gbj_mass_cg_and_planform_match_the_reference_totals() {
    let s = summary(1, 7);
    println!(
        "mass {:.1} kg, CG {:?}, CG/MAC {:?}",
        s.mass, s.cg, s.cg_fraction_of_mac
    );
    assert!(rel(s.mass, 34_000.0) < 0.01, "mass {}", s.mass);
    let wing = s.wing.expect("GBJ has a wing");
    assert!(rel(wing.area, 94.25) < 1e-6, "area {}", wing.area);
    assert!(rel(wing.span, 29.0) < 1e-9, "span {}", wing.span);
    assert!(rel(wing.mac, 3.564) < 2e-4, "MAC {}", wing.mac);
    assert!(
        (wing.mac_leading_edge_x - 14.434).abs() < 1e-3,
        "MAC LE {}",
        wing.mac_leading_edge_x
    );
    let implied_cg_x = 14.434 + 0.28 * 3.564;
    assert!(
        (s.cg[0] - implied_cg_x).abs() < 0.1,
        "CG x {} vs {implied_cg_x}",
        s.cg[0]
    );
    assert!(
        s.cg[1].abs() < 1e-9,
        "symmetric aircraft: CG on the centre line, y = {}",
        s.cg[1]
    );
    // Inertia about the CG of a symmetric aircraft: Ixy = Iyz = 0, all principal moments positive.
    let j = s.inertia_about_cg;
    assert!(j[0][1].abs() < 1e-6 * j[0][0] && j[1][2].abs() < 1e-6 * j[0][0]);
    assert!(j[0][0] > 0.0 && j[1][1] > 0.0 && j[2][2] > 0.0);
}

/// Free-free aircraft: exactly 6 modes below 1e-3 rad/s, every other mode positive, and every
/// mode of the symmetric aircraft symmetric or antisymmetric (mirror correlation > 0.99).
#[test]
fn gbj_free_free_modes_are_six_rigid_then_elastic_and_all_classified() {
    for refinement in [1, 2] {
        let s = summary(refinement, usize::MAX);
        let below: Vec<f64> = s
            .modes
            .iter()
            .map(|m| m.omega)
            .filter(|w| *w < 1e-3)
            .collect();
        assert_eq!(
            below.len(),
            6,
            "refinement {refinement}: modes below 1e-3 rad/s: {below:?}"
        );
        assert_eq!(s.rigid_body_modes, 6);
        let elastic = &s.modes[6..];
        assert!(
            elastic.len() > 100,
            "elastic modes found: {}",
            elastic.len()
        );
        assert!(
            elastic.iter().all(|m| m.omega > 1.0),
            "an elastic mode near zero: {:?}",
            elastic.first()
        );
        for m in &s.modes {
            let c = m
                .description
                .mirror_correlation
                .expect("GBJ is mirror symmetric");
            assert!(
                c.abs() > 0.99,
                "mode {} ({:.3} rad/s) correlation {c}",
                m.index,
                m.omega
            );
            assert_ne!(m.description.symmetry, Symmetry::Unclassified);
        }
        let first_sym_wing = elastic
            .iter()
            .find(|m| {
                m.description.component.starts_with("wing")
                    && m.description.deformation == Deformation::Bending
                    && m.description.direction == Some("vertical")
                    && m.description.symmetry == Symmetry::Symmetric
            })
            .expect("a symmetric wing bending mode");
        println!(
            "refinement {refinement}: first symmetric wing bending {:.4} rad/s = {:.4} Hz ({} modes)",
            first_sym_wing.omega,
            first_sym_wing.frequency_hz,
            s.modes.len()
        );
    }
}

/// The first symmetric wing-bending frequency converges with mesh refinement.
#[test]
fn gbj_first_wing_bending_converges_with_refinement() {
    let f = |n| summary(n, 7).modes[6].omega;
    let (w1, w2, w4) = (f(1), f(2), f(4));
    println!(
        "first elastic mode: {w1:.4}, {w2:.4}, {w4:.4} rad/s at 1, 2, 4 elements per interval"
    );
    assert!(
        (w4 - w2).abs() < (w2 - w1).abs(),
        "not converging: {w1} {w2} {w4}"
    );
    assert!(rel(w2, w4) < 0.01);
}

/// Rigid-body motion of the whole model leaves the elastic spectrum unchanged (DESIGN §4: the
/// element is frame-invariant); translating the aircraft is a pure relabelling.
#[test]
fn gbj_frequencies_are_invariant_under_translation() {
    let base = summary(1, 20);
    let mut moved: StickModel = gbj(1);
    for c in &mut moved.components {
        for n in &mut c.nodes {
            n.position[0] += 100.0;
            n.position[2] -= 7.0;
        }
        for s in &mut c.lifting_surfaces {
            for st in &mut s.stations {
                st.leading_edge[0] += 100.0;
                st.leading_edge[2] -= 7.0;
            }
        }
    }
    let moved = ModelSummary::compute(&moved.validate().expect("valid"), 20).expect("summary");
    for (a, b) in base.modes.iter().zip(&moved.modes).skip(6) {
        assert!(rel(b.omega, a.omega) < 1e-9, "{} vs {}", a.omega, b.omega);
    }
}

/// issue 4: the summary reports the aircraft's C_Lα (vortex lattice, wing reference area), the
/// spanwise lift-slope distribution and dε/dα at the tail.
#[test]
fn gbj_summary_reports_the_steady_aerodynamics() {
    let s = summary(1, 7);
    let a = s.aerodynamics.expect("GBJ has a wing");
    println!(
        "C_Lα {:.4} /rad, dε/dα {:?}",
        a.cl_alpha, a.downwash_gradient_at_tail
    );
    // A swept wing of aspect ratio 8.9 plus a T-tail: lifting-line estimates give 4.5–5.5 /rad.
    assert!(a.cl_alpha > 4.5 && a.cl_alpha < 5.5, "{}", a.cl_alpha);
    let d = a.downwash_gradient_at_tail.expect("T-tail");
    assert!(d > 0.1 && d < 0.5, "{d}");
    let right: Vec<_> = a.wing_lift_slope.iter().filter(|w| w.y > 0.0).collect();
    let left: Vec<_> = a.wing_lift_slope.iter().filter(|w| w.y < 0.0).collect();
    assert_eq!(right.len(), left.len());
    for r in &right {
        let mirror = left
            .iter()
            .find(|l| (l.y + r.y).abs() < 1e-9)
            .expect("mirror strip");
        assert!(rel(mirror.cl_alpha, r.cl_alpha) < 1e-9);
        assert!(r.ratio_to_2pi > 0.3 && r.ratio_to_2pi < 1.0);
    }
}
