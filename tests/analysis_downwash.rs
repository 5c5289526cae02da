//! The wing's downwash at the horizontal tail (DESIGN §5, `src/aero/downwash.rs`):
//! ε = (dε/dα)·ᾱ_w(t − τ). Its steady value at trim against an independent evaluation of the
//! rigid wing's angle, the trim setting it costs, and its wake-transit delay in a gust.

mod common;

use flexloads::aero::{GustDirection, GustEncounter, GustProfile, GustSign};
use flexloads::analysis::{AeroelasticModel, GustRunOptions, TrimOptions, gust_response, trim};
use flexloads::model::ComponentKind;
use flexloads::reference::gbj;
use flexloads::structure::Kinematics;
use nalgebra::Vector3;

/// The same aircraft without the wing–tail coupling.
fn without_downwash(system: &AeroelasticModel) -> AeroelasticModel {
    AeroelasticModel {
        aero: system.aero.clone().with_downwash(None),
        ..system.clone()
    }
}

/// The lift-slope-weighted effective angle of the rigid wing at angle of attack α, evaluated
/// here from the strip geometry: per strip atan(u·n / u·c) + twist − α₀ with u = (cos α, 0,
/// sin α) the free stream in the jig axes.
fn rigid_wing_angle(system: &AeroelasticModel, alpha: f64) -> f64 {
    let u = Vector3::new(alpha.cos(), 0.0, alpha.sin());
    let (mut sum, mut weight) = (0.0, 0.0);
    for s in system.aero.strips().strips() {
        if s.kind != ComponentKind::Wing {
            continue;
        }
        let w = s.lift_slope() * s.area;
        sum += w * (u.dot(&s.normal).atan2(u.dot(&s.chordwise)) + s.twist - s.alpha_zero);
        weight += w;
    }
    sum / weight
}

/// A 1000× stiffer GBJ: the trimmed downwash is the VLM gradient times the wing's effective
/// angle (to the sub-millimetre deflection), the tail strips feel it as −ε through their gust
/// channel, and the HTP incidence rises by ε at an unchanged angle of attack — the tail must
/// make the same lift at the same wing lift.
#[test]
fn trimmed_downwash_is_the_gradient_times_the_wing_angle() {
    let v = common::stiffened_gbj(1000.0);
    let system = common::gbj_aeroelastic(&v, 1.0);
    let d = system.aero.downwash().expect("GBJ has a wing and an HTP");
    assert!(
        d.gradient > 0.05 && d.gradient < 0.8,
        "dε/dα = {}",
        d.gradient
    );
    for kinematics in [Kinematics::Linear, Kinematics::Nonlinear] {
        let t = trim(&system, kinematics, &TrimOptions::default()).expect("trims");
        let r = &t.report;
        let alpha = r.angle_of_attack_deg.to_radians();
        let epsilon = r.tail_downwash_deg.expect("downwash reported").to_radians();
        let expected = d.gradient * rigid_wing_angle(&system, alpha);
        println!(
            "{kinematics:?}: dε/dα {:.4}, ε {:.5}° (expected {:.5}°), α {:.4}°, δ {:.4}°",
            d.gradient,
            epsilon.to_degrees(),
            expected.to_degrees(),
            r.angle_of_attack_deg,
            r.controls_deg[0].1
        );
        assert!(
            common::rel(epsilon, expected) < 1e-3,
            "ε {epsilon} vs {expected}"
        );
        // The tail strips' Küssner states hold the downwash as a (negative) flow angle.
        for (k, s) in system.aero.strips().strips().iter().enumerate() {
            if s.kind == ComponentKind::HorizontalTail {
                let g = &t.lag[4 * k + 2..4 * k + 4];
                assert!(
                    common::rel(-g[0], epsilon) < 0.03 && g[0] == g[1],
                    "tail strip {k}: Küssner lags {g:?} against ε {epsilon}"
                );
            }
        }
        let plain = trim(
            &without_downwash(&system),
            kinematics,
            &TrimOptions::default(),
        )
        .expect("trims without downwash");
        let shift = (r.controls_deg[0].1 - plain.report.controls_deg[0].1).to_radians();
        let alpha_change = r.angle_of_attack_deg - plain.report.angle_of_attack_deg;
        println!(
            "  without downwash δ {:.4}°: shift {:.5}° against ε {:.5}°, Δα {alpha_change:.2e}°",
            plain.report.controls_deg[0].1,
            shift.to_degrees(),
            epsilon.to_degrees()
        );
        assert!(plain.report.tail_downwash_deg.is_none());
        assert!(
            common::rel(shift, epsilon) < 0.03,
            "setting shift {shift} vs ε {epsilon}"
        );
        assert!(alpha_change.abs() < 1e-3, "α moved by {alpha_change}°");
    }
}

/// GBJ paper gust (up, 1 g): ε stays at its trimmed value until the gust has reached the wing
/// and the wake has travelled on to the tail (t_wing + τ); then the wing's extra lift raises it.
/// Linear and nonlinear runs carry the same ε(t) to within a small part of its increment.
#[test]
fn gust_downwash_reaches_the_tail_one_wake_transit_later() {
    let model = gbj(2).validate().expect("GBJ");
    let system = common::gbj_aeroelastic(&model, 1.0);
    let d = system.aero.downwash().expect("coupling").clone();
    let flight = system.aero.flight();
    let tau = d.delay(flight);
    let front = -10.0;
    let wing_le = system
        .aero
        .strips()
        .strips()
        .iter()
        .filter(|s| s.kind == ComponentKind::Wing)
        .map(|s| {
            s.leading_edge
                .x
                .min(s.point(flexloads::aero::ChordPoint::LeadingEdge).x)
        })
        .fold(f64::INFINITY, f64::min);
    let airspeed = flight.airspeed;
    let t_wing = (wing_le - front) / airspeed;
    let profile =
        GustProfile::new(24.05, 15.24, GustDirection::Vertical, GustSign::Up).expect("gust");
    let gust = GustEncounter::new(profile, airspeed, front).expect("encounter");
    let options = GustRunOptions {
        step: 0.0025,
        duration: 0.6,
        spectral_radius: 0.9,
        ..GustRunOptions::default()
    };
    let mut histories = Vec::new();
    for kinematics in [Kinematics::Linear, Kinematics::Nonlinear] {
        let t = trim(&system, kinematics, &TrimOptions::default()).expect("trim");
        let r = gust_response(&model, &system, &t, gust, &options).expect("run");
        let eps = r.tail_downwash.clone();
        assert_eq!(eps.len(), r.times.len());
        let eps0 = eps[0];
        assert!(
            common::rel(eps0, t.report.tail_downwash_deg.expect("ε").to_radians()) < 1e-12,
            "the run starts from the trimmed downwash"
        );
        let quiet = r
            .times
            .iter()
            .zip(&eps)
            .filter(|(time, _)| **time < t_wing + tau - options.step)
            .map(|(_, e)| (e - eps0).abs())
            .fold(0.0, f64::max);
        let (peak_time, peak) = r
            .times
            .iter()
            .zip(&eps)
            .fold((0.0, eps0), |m, (t, e)| if *e > m.1 { (*t, *e) } else { m });
        println!(
            "{kinematics:?}: τ {tau:.4} s, gust at wing {t_wing:.4} s; ε₀ {:.4}°, before t_wing + τ within {quiet:.2e} rad, peak {:.4}° at {peak_time:.3} s",
            eps0.to_degrees(),
            peak.to_degrees()
        );
        assert!(tau > 0.05 && tau < 0.2, "wake transit {tau} s");
        assert!(
            quiet <= 1e-12,
            "ε changed by {quiet} before the wake arrived"
        );
        assert!(
            (peak - eps0).to_degrees() > 0.2 && peak_time > t_wing + tau,
            "the up gust raises the downwash after t_wing + τ"
        );
        histories.push(eps);
    }
    let increment = histories[0]
        .iter()
        .map(|e| (e - histories[0][0]).abs())
        .fold(0.0, f64::max);
    let apart = histories[0]
        .iter()
        .zip(&histories[1])
        .map(|(l, n)| ((l - histories[0][0]) - (n - histories[1][0])).abs())
        .fold(0.0, f64::max);
    println!(
        "linear and nonlinear ε increments differ by at most {apart:.2e} of {increment:.2e} rad"
    );
    assert!(apart < 0.05 * increment, "{apart} vs {increment}");
}
