//! docs/validation.md S3 (Goland wing) and S4 (Patil–Hodges–Cesnik HALE wing): clamped natural
//! frequencies of the project's own lumped-mass beam model against the published values.

mod common;

use common::rel;
use flexloads::model::StickModel;
use flexloads::reference::{goland, hale};
use flexloads::structure::{Deformation, LinearStructure, ModalAnalysis, column, describe};

/// (ω, deformation, direction) of the first `count` modes.
fn modes(model: StickModel, count: usize) -> Vec<(f64, Deformation, Option<&'static str>)> {
    let v = model.validate().expect("valid");
    let s = LinearStructure::new(&v).expect("assembles");
    let m = ModalAnalysis {
        max_modes: Some(count),
    }
    .solve(&s)
    .expect("modes");
    assert_eq!(
        m.rigid_body_count, 0,
        "clamped wing has no rigid-body modes"
    );
    (0..m.omega.len())
        .map(|i| {
            let d = describe(&v, &s, None, &column(&m.shapes, i), false);
            (m.omega[i], d.deformation, d.direction)
        })
        .collect()
}

/// docs/validation.md S3: Goland wing, coupled bending–torsion, Euler–Bernoulli converged:
/// 48.16, 95.74, 243.9 rad/s within 1 %.
#[test]
fn s3_goland_wing_frequencies() {
    let reference = [48.16, 95.74, 243.9];
    let coarse = modes(goland(20), 3);
    let fine = modes(goland(80), 3);
    for (k, r) in reference.iter().enumerate() {
        let (e20, e80) = (rel(coarse[k].0, *r), rel(fine[k].0, *r));
        println!(
            "Goland mode {}: {:.3} rad/s (20 el), {:.3} rad/s (80 el), reference {r}; error {e80:.2e}",
            k + 1,
            coarse[k].0,
            fine[k].0
        );
        assert!(e80 < 0.01, "mode {}: {} vs {r}", k + 1, fine[k].0);
        assert!(e80 <= e20 + 1e-4, "mode {} not converging", k + 1);
    }
    // First mode is bending-dominated, second torsion-dominated (Goland 1945).
    assert_eq!(fine[0].1, Deformation::Bending);
    assert_eq!(fine[1].1, Deformation::Torsion);
}

/// docs/validation.md S4: HALE wing (Patil, Hodges & Cesnik 2001), uncoupled: 1st flap 2.243,
/// 2nd flap 14.06, 1st torsion 31.05, 1st edge 31.72 rad/s within 1 %.
#[test]
fn s4_hale_wing_frequencies() {
    let m = modes(hale(40), 6);
    let find = |deformation: Deformation, direction: Option<&str>, nth: usize| {
        m.iter()
            .filter(|x| x.1 == deformation && x.2 == direction)
            .nth(nth)
            .map(|x| x.0)
            .expect("mode present")
    };
    let cases = [
        (
            "1st flap",
            find(Deformation::Bending, Some("vertical"), 0),
            2.243,
        ),
        (
            "2nd flap",
            find(Deformation::Bending, Some("vertical"), 1),
            14.06,
        ),
        ("1st torsion", find(Deformation::Torsion, None, 0), 31.05),
        (
            "1st edge",
            find(Deformation::Bending, Some("fore_aft"), 0),
            31.72,
        ),
    ];
    for (name, omega, r) in cases {
        println!(
            "HALE {name}: {omega:.4} rad/s, reference {r}, error {:.2e}",
            rel(omega, r)
        );
        assert!(rel(omega, r) < 0.01, "{name}: {omega} vs {r}");
    }
}
