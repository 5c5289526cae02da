//! Trim of the free-flying GBJ (docs/validation.md W1): lift = n·W within 1e-6 relative and the
//! pitching moment about the CG within 1e-6·W·c̄, linear and nonlinear.

mod common;

use flexloads::analysis::{AeroelasticModel, TrimOptions, trim};
use flexloads::reference::gbj;
use flexloads::structure::Kinematics;

fn gbj_model() -> AeroelasticModel {
    let v = gbj(1).validate().expect("GBJ");
    // docs/reference-aircraft.md baseline flight: sea level, 140 m/s TAS, n = 1.
    common::gbj_aeroelastic(&v, 1.0)
}

/// docs/validation.md W1.
#[test]
fn w1_gbj_trims_in_level_flight_linear_and_nonlinear() {
    let system = gbj_model();
    let mac = 3.564;
    for kinematics in [Kinematics::Linear, Kinematics::Nonlinear] {
        let t = trim(&system, kinematics, &TrimOptions::default()).expect("trims");
        let r = &t.report;
        println!("{kinematics:?}: {r:?}");
        assert!(
            ((r.lift - r.weight) / r.weight).abs() < 1e-6,
            "lift {} vs weight {}",
            r.lift,
            r.weight
        );
        assert!(
            r.pitching_moment_about_cg.abs() < 1e-6 * r.weight * mac,
            "moment {}",
            r.pitching_moment_about_cg
        );
        assert!(
            r.residual_reactions
                .iter()
                .all(|x| x.abs() < 1e-6 * r.weight),
            "{:?}",
            r.residual_reactions
        );
        assert!(r.angle_of_attack_deg > -5.0 && r.angle_of_attack_deg < 10.0);
    }
}

/// The GBJ paper gust (docs/reference-aircraft.md): U_ds = 24.05 m/s, 2H = 30.48 m, front 10 m
/// ahead of the nose, 1.5 s after the nose enters; linear and nonlinear, up and down.
#[test]
fn gbj_paper_gust_linear_and_nonlinear() {
    use flexloads::aero::{GustDirection, GustEncounter, GustProfile, GustSign};
    use flexloads::analysis::{GustRunOptions, gust_response};
    let v = gbj(1).validate().expect("GBJ");
    let system = gbj_model();
    let options = GustRunOptions {
        step: 0.005,
        duration: 10.0 / 140.0 + 1.5,
        spectral_radius: 0.9,
        ..GustRunOptions::default()
    };
    for kinematics in [Kinematics::Linear, Kinematics::Nonlinear] {
        let t = trim(&system, kinematics, &TrimOptions::default()).expect("trims");
        for sign in [GustSign::Up, GustSign::Down] {
            let profile =
                GustProfile::new(24.05, 15.24, GustDirection::Vertical, sign).expect("gust");
            let gust = GustEncounter::new(profile, 140.0, -10.0).expect("encounter");
            let r = gust_response(&v, &system, &t, gust, &options).expect("runs");
            let right = r
                .peaks
                .iter()
                .find(|p| p.name == "wing_root_right")
                .expect("station");
            let left = r
                .peaks
                .iter()
                .find(|p| p.name == "wing_root_left")
                .expect("station");
            println!(
                "{kinematics:?} {sign:?}: 1-g {:.4e}, max {:.4e} at {:.3} s, min {:.4e} at {:.3} s; left max {:.4e}; {:?}",
                right.one_g,
                right.max.value,
                right.max.time,
                right.min.value,
                right.min.time,
                left.max.value,
                r.diagnostics
            );
            assert!(
                right.one_g > 0.0,
                "1-g root bending moment bends the tip up"
            );
        }
    }
}

/// A very flexible wing far from its jig: GBJ at Î₁₁ = 0.25 pulling n = 3 (tip ≈ 3.5 m, a
/// third of the semi-span). Newton from the jig does not reach this equilibrium in one go; the
/// load-factor continuation does, and the trim still meets W1's tolerances.
#[test]
fn very_flexible_wing_trims_at_three_g_by_continuation() {
    use flexloads::study::{Parameter, apply};
    let applied = apply(&gbj(1), &Parameter::WingStiffness.deltas(0.25)).expect("delta applies");
    let v = applied.model.validate().expect("valid");
    let system = common::gbj_aeroelastic(&v, 3.0);
    let t = trim(&system, Kinematics::Nonlinear, &TrimOptions::default()).expect("trims");
    let r = &t.report;
    println!("{r:?}");
    assert!(((r.lift - r.weight) / r.weight).abs() < 1e-6, "{r:?}");
    assert!(
        r.pitching_moment_about_cg.abs() < 1e-6 * r.weight * 3.564,
        "{r:?}"
    );
    assert!(
        r.angle_of_attack_deg > 5.0 && r.angle_of_attack_deg < 20.0,
        "{r:?}"
    );
}
