//! The symmetric half of the DOF space (structure::mirror_subspace): a vertical gust on the
//! mirror-symmetric GBJ solved there (linear strips: one of each mirror pair evaluated) gives
//! the full model's loads, and a lateral gust, whose loads are not symmetric, falls back to
//! full solves and still gives them.

mod common;

use flexloads::aero::{GustDirection, GustEncounter, GustProfile, GustSign};
use flexloads::analysis::{GustResponse, GustRunOptions, TrimOptions, gust_response, trim};
use flexloads::reference::gbj;
use flexloads::structure::Kinematics;

/// Every station's 1-g value and extremes of both runs, against the largest load of the run.
fn assert_same_loads(half: &GustResponse, full: &GustResponse, tolerance: f64) {
    let largest = full
        .peaks
        .iter()
        .flat_map(|p| [p.max.value.abs(), p.min.value.abs()])
        .fold(0.0, f64::max);
    let mut worst = 0.0_f64;
    for (a, b) in half.peaks.iter().zip(&full.peaks) {
        assert_eq!(a.name, b.name);
        worst = worst.max(
            (a.max.value - b.max.value)
                .abs()
                .max((a.min.value - b.min.value).abs()),
        );
        for (x, y) in [
            (a.one_g, b.one_g),
            (a.max.value, b.max.value),
            (a.min.value, b.min.value),
        ] {
            assert!(
                (x - y).abs() <= tolerance * largest,
                "{}: {x} (half) vs {y} (full), {} of the largest load",
                a.name,
                (x - y).abs() / largest
            );
        }
        // Stations the load does not reach (the fin root in a vertical gust) peak anywhere.
        if b.max.value.abs() > 1e-3 * largest {
            assert!((a.max.time - b.max.time).abs() < 1e-12, "{}", a.name);
        }
    }
    eprintln!(
        "worst peak difference {:.2e} of the largest load",
        worst / largest
    );
    assert_eq!(half.diagnostics.steps, full.diagnostics.steps);
}

fn runs(direction: GustDirection, kinematics: Kinematics) -> (GustResponse, GustResponse) {
    let model = gbj(1).validate().expect("GBJ");
    let system = common::gbj_aeroelastic(&model, 1.0);
    // The linear strips of the half evaluate one strip of each mirror pair.
    assert!(system.strips_mirror_the_structure());
    let t = trim(&system, kinematics, &TrimOptions::default()).expect("trim");
    let profile = GustProfile::new(24.05, 15.24, direction, GustSign::Up).expect("gust");
    let gust = GustEncounter::new(profile, 140.0, -10.0).expect("encounter");
    let options = |symmetric_subspace| GustRunOptions {
        step: 0.005,
        duration: 0.6,
        symmetric_subspace,
        ..GustRunOptions::default()
    };
    let run = |o: &GustRunOptions| gust_response(&model, &system, &t, gust, o).expect("run");
    (run(&options(true)), run(&options(false)))
}

/// The symmetric half of a symmetric gust is the full model's answer: the two differ only by
/// the round-off the full solve leaves in the antisymmetric half (2e-13 linear, 3e-12
/// nonlinear of the largest load on this machine; 1e-10 allowed).
#[test]
fn vertical_gust_in_the_symmetric_half_equals_the_full_model() {
    for kinematics in [Kinematics::Linear, Kinematics::Nonlinear] {
        let (half, full) = runs(GustDirection::Vertical, kinematics);
        assert!(half.diagnostics.symmetric_half, "{kinematics:?}");
        assert!(!full.diagnostics.symmetric_half, "{kinematics:?}");
        assert_same_loads(&half, &full, 1e-10);
    }
}

/// A lateral gust loads the aircraft asymmetrically from its first step: the run leaves the
/// symmetric half and is the full model's run.
#[test]
fn lateral_gust_leaves_the_symmetric_half() {
    let (half, full) = runs(GustDirection::Lateral, Kinematics::Linear);
    assert!(!half.diagnostics.symmetric_half);
    assert_same_loads(&half, &full, 1e-10);
    let fin = half
        .peaks
        .iter()
        .find(|p| p.name == "vtp_root")
        .expect("fin root station");
    let swing = (fin.max.value - fin.min.value).abs();
    eprintln!("fin root swing {swing} N·m");
    assert!(swing > 1e4, "the lateral gust bends the fin: {swing} N·m");
}
