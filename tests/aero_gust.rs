//! Discrete 1-cos gusts: VALIDATION A5 (CS-25.341(a) design gust velocity) and A6 (gust
//! penetration), the profile's shape, and the paper gust of docs/reference-aircraft.md.

use flexloads::aero::gust::{GRADIENT_MAX, GRADIENT_MIN, check_gradient};
use flexloads::aero::{
    Alleviation, Cs25Gust, DesignWeights, GustDirection, GustEncounter, GustError, GustProfile,
    GustSign, cs25_gradients, design_gust_velocity, eas_to_tas, reference_gust_velocity,
};
use nalgebra::Vector3;

fn ok<T>(r: Result<T, GustError>) -> T {
    r.unwrap_or_else(|e| panic!("{e}"))
}

fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * b.abs().max(1e-300)
}

/// Weights of the A5 hand calculation.
const WEIGHTS: DesignWeights = DesignWeights {
    mtow: 40_000.0,
    mlw: 36_000.0,
    mzfw: 30_000.0,
    max_operating_altitude: 13_716.0,
};

/// VALIDATION A5: U_ds = U_ref F_g (H/106.68 m)^(1/6) against a hand calculation.
///
/// R₁ = 36 000/40 000 = 0.9, R₂ = 30 000/40 000 = 0.75; tan(π·0.9/4) = tan(0.706858) = 0.854081;
/// F_gm = √(0.75 · 0.854081) = √0.640561 = 0.800350; F_gz = 1 − 13 716/76 200 = 0.82;
/// F_g(0) = 0.5 (0.82 + 0.800350) = 0.810175.
/// F_g(4 572 m) = 0.810175 + 0.189825 · 4 572/13 716 = 0.873450;
/// F_g(10 000 m) = 0.810175 + 0.189825 · 10 000/13 716 = 0.948572.
/// U_ref: 17.07 (0 m), 13.41 (4 572 m), 13.41 − (13.41 − 6.36) · (10 000 − 4 572)/(18 288 − 4 572)
/// = 13.41 − 7.05 · 5 428/13 716 = 10.620017 (10 000 m).
/// (H/106.68)^(1/6): 9.14 m → 0.085677^(1/6) = 0.663963; 50 m → 0.468691^(1/6) = 0.881349;
/// 106.68 m → 1.
/// U_ds [m/s EAS] = U_ref · F_g · factor:
///   0 m:      17.07 · 0.810175 = 13.829689 → 9.182402, 12.188781, 13.829689
///   4 572 m:  13.41 · 0.873450 = 11.712966 → 7.776976, 10.323209, 11.712966
///   10 000 m: 10.620017 · 0.948572 = 10.073849 → 6.688663, 8.878575, 10.073849
#[test]
fn a5_cs25_design_gust_velocity() {
    assert!(close(ok(WEIGHTS.sea_level_alleviation()), 0.810175, 1e-6));
    let cases = [
        (0.0, 0.810175, 17.07, [9.182402, 12.188781, 13.829689]),
        (4572.0, 0.873450, 13.41, [7.776976, 10.323209, 11.712966]),
        (
            10_000.0,
            0.948572,
            10.620017,
            [6.688663, 8.878575, 10.073849],
        ),
    ];
    for (altitude, f_g, u_ref, expected) in cases {
        assert!(close(ok(WEIGHTS.alleviation(altitude)), f_g, 1e-6));
        assert!(close(
            ok(reference_gust_velocity(altitude, false)),
            u_ref,
            1e-7
        ));
        for (gradient, u_ds) in [9.14, 50.0, 106.68].into_iter().zip(expected) {
            let gust = Cs25Gust {
                altitude,
                gradient,
                alleviation: Alleviation::Weights(WEIGHTS),
                at_vd: false,
                density: 1.225,
            };
            let eas = ok(gust.u_ds_eas());
            println!("A5 h = {altitude:>7} m, H = {gradient:>6} m: U_ds = {eas:.6} m/s EAS");
            assert!(
                close(eas, u_ds, 1e-6),
                "h {altitude}, H {gradient}: {eas} vs {u_ds}"
            );
            // At V_D the reference velocity is halved.
            let vd = Cs25Gust {
                at_vd: true,
                ..gust
            };
            assert!(close(ok(vd.u_ds_eas()), 0.5 * u_ds, 1e-6));
        }
    }
    // F_g = 1 at and above Z_mo; U_ref constant above 18 288 m.
    assert_eq!(ok(WEIGHTS.alleviation(13_716.0)), 1.0);
    assert_eq!(ok(WEIGHTS.alleviation(15_000.0)), 1.0);
    assert!(close(
        ok(reference_gust_velocity(18_288.0, false)),
        6.36,
        1e-12
    ));
    assert!(close(
        ok(reference_gust_velocity(20_000.0, false)),
        6.36,
        1e-12
    ));
}

/// EAS → TAS with √(ρ₀/ρ), ρ₀ = 1.225 kg/m³: at 10 000 m ISA (ρ = 0.412706) U_ds × 1.722851.
#[test]
fn eas_to_tas_at_altitude() {
    let gust = Cs25Gust {
        altitude: 10_000.0,
        gradient: 106.68,
        alleviation: Alleviation::Factor(1.0),
        at_vd: false,
        density: 0.412706,
    };
    let tas = ok(gust.u_ds_tas());
    assert!(close(tas, 10.620017 * (1.225f64 / 0.412706).sqrt(), 1e-6));
    assert!(close(ok(eas_to_tas(10.0, 1.225)), 10.0, 1e-15));
    let profile = ok(gust.profile(GustDirection::Vertical, GustSign::Up));
    assert!(close(profile.u_ds(), tas, 1e-15));
}

/// The reference aircraft's CS-25 sweep: U_ref 17.07, F_g = 1, 10 gradients from 30 to 350 ft.
#[test]
fn cs25_gradient_sweep() {
    let h = cs25_gradients(10);
    assert_eq!(h.len(), 10);
    assert_eq!((h[0], h[9]), (GRADIENT_MIN, GRADIENT_MAX));
    assert!(close(GRADIENT_MIN, 9.144, 1e-15) && close(GRADIENT_MAX, 106.68, 1e-15));
    for w in h.windows(2) {
        assert!(close(w[1] - w[0], (106.68 - 9.144) / 9.0, 1e-12));
    }
    assert!(cs25_gradients(0).is_empty());
    assert_eq!(cs25_gradients(1), vec![GRADIENT_MAX]);
    for &gradient in &h {
        let u = ok(design_gust_velocity(17.07, 1.0, gradient));
        println!("CS-25 sweep H = {gradient:.3} m: U_ds = {u:.4} m/s EAS");
    }
    assert!(close(
        ok(design_gust_velocity(17.07, 1.0, 106.68)),
        17.07,
        1e-15
    ));
}

/// A6: a strip at x sees the gust delayed by exactly (x − x_front)/V.
#[test]
fn a6_gust_penetration_delay() {
    let v = 140.0;
    let front = -10.0;
    let profile = ok(GustProfile::new(
        24.05,
        15.24,
        GustDirection::Vertical,
        GustSign::Up,
    ));
    let encounter = ok(GustEncounter::new(profile, v, front));
    let nose = 0.0;
    for x in [-10.0, 0.0, 13.0, 18.7, 31.1] {
        let delay = (x - front) / v;
        assert!((encounter.delay(x) - delay).abs() < 1e-15);
        for k in 0..=300 {
            let t = 0.005 * k as f64;
            // The same penetration as the front-most point had `delay` earlier…
            let seen = encounter.velocity(x, t);
            let at_front = encounter.velocity(front, t - delay);
            assert!((seen - at_front).abs() <= 1e-12, "x {x}, t {t}");
            // …and the profile at s = V t − (x − x_front).
            assert!((seen - profile.velocity(v * t - (x - front))).abs() <= 1e-12);
            let rate = encounter.velocity_rate(x, t);
            assert!((rate - encounter.velocity_rate(front, t - delay)).abs() <= 1e-9);
            // Relative to the nose, the strip is delayed by (x − x_nose)/V.
            let nose_delay = (x - nose) / v;
            assert!((seen - encounter.velocity(nose, t - nose_delay)).abs() <= 1e-12);
        }
    }
    // The tail (x = 31) is hit later than the wing (x = 13): zero just before its own delay.
    let t = encounter.delay(31.0) - 1e-6;
    assert_eq!(encounter.velocity(31.0, t), 0.0);
    assert!(encounter.velocity(13.0, t) > 0.0);
    assert!(close(encounter.duration(), 30.48 / v, 1e-15));
}

/// The shape: peak U_ds at s = H, zero outside [0, 2H], C¹ at both ends, the time derivative
/// against a finite difference, up/down and vertical/lateral.
#[test]
fn profile_shape() {
    let (u, h) = (24.05, 15.24);
    let up = ok(GustProfile::new(
        u,
        h,
        GustDirection::Vertical,
        GustSign::Up,
    ));
    assert!(close(up.velocity(h), u, 1e-15));
    for s in [-1e3, -1e-9, 2.0 * h + 1e-9, 2.0 * h + 5.0] {
        assert_eq!(up.velocity(s), 0.0);
        assert_eq!(up.slope(s), 0.0);
    }
    assert!(up.velocity(0.0).abs() < 1e-15 && up.velocity(2.0 * h).abs() < 1e-13);
    // C¹: value and slope tend to zero from inside at both ends.
    for (edge, inside) in [(0.0, 1e-7), (2.0 * h, 2.0 * h - 1e-7)] {
        assert!(up.velocity(inside).abs() < 1e-12, "edge {edge}");
        assert!(up.slope(inside).abs() < 1e-6, "edge {edge}");
        assert!(up.slope(edge).abs() < 1e-12, "edge {edge}");
    }
    // Every sample below the peak; symmetric about s = H; slope against central differences.
    for k in 1..100 {
        let s = 2.0 * h * k as f64 / 100.0;
        assert!(up.velocity(s) <= u && up.velocity(s) >= 0.0);
        assert!((up.velocity(s) - up.velocity(2.0 * h - s)).abs() < 1e-12);
        let d = 1e-5;
        let fd = (up.velocity(s + d) - up.velocity(s - d)) / (2.0 * d);
        assert!((up.slope(s) - fd).abs() < 1e-7, "s {s}");
    }
    let encounter = ok(GustEncounter::new(up, 140.0, -10.0));
    for k in 0..50 {
        let t = 0.004 * k as f64;
        let d = 1e-7;
        let fd = (encounter.velocity(20.0, t + d) - encounter.velocity(20.0, t - d)) / (2.0 * d);
        assert!(
            (encounter.velocity_rate(20.0, t) - fd).abs() < 1e-4 * 140.0,
            "t {t}"
        );
    }
    let down = ok(GustProfile::new(
        u,
        h,
        GustDirection::Vertical,
        GustSign::Down,
    ));
    let lateral = ok(GustProfile::new(u, h, GustDirection::Lateral, GustSign::Up));
    assert_eq!(down.velocity(7.0), -up.velocity(7.0));
    assert_eq!(down.slope(7.0), -up.slope(7.0));
    assert_eq!(up.velocity_vector(h), Vector3::new(0.0, 0.0, u));
    assert_eq!(lateral.velocity_vector(h), Vector3::new(0.0, u, 0.0));
}

/// The paper gust of docs/reference-aircraft.md: U_ds = 24.05 m/s (78.9 ft/s), 2H = 30.48 m
/// (100 ft); the front starts 10 m ahead of the nose at 140 m/s.
#[test]
fn paper_gust() {
    let u: f64 = 78.9 * 0.3048;
    assert!((u - 24.05).abs() < 0.005);
    let profile = ok(GustProfile::new(
        24.05,
        30.48 / 2.0,
        GustDirection::Vertical,
        GustSign::Up,
    ));
    assert_eq!(profile.length(), 30.48);
    assert!(close(profile.velocity(15.24), 24.05, 1e-15));
    assert!(close(profile.velocity(7.62), 0.5 * 24.05, 1e-12));
    let encounter = ok(GustEncounter::new(profile, 140.0, -10.0));
    // The nose (x = 0) enters at t = 10/140 s and sees the peak 15.24/140 s later.
    assert!(close(encounter.delay(0.0), 10.0 / 140.0, 1e-15));
    let t_peak = (10.0 + 15.24) / 140.0;
    assert!(close(encounter.velocity(0.0, t_peak), 24.05, 1e-12));
    assert!(encounter.velocity_rate(0.0, t_peak).abs() < 1e-9);
}

#[test]
fn invalid_inputs_are_typed_errors() {
    let g = |u, h| GustProfile::new(u, h, GustDirection::Vertical, GustSign::Up).map(|_| ());
    assert!(matches!(g(-1.0, 10.0), Err(GustError::Negative { .. })));
    assert!(matches!(g(1.0, 0.0), Err(GustError::NotPositive { .. })));
    assert!(matches!(
        g(f64::NAN, 10.0),
        Err(GustError::NotFinite { .. })
    ));
    assert!(g(0.0, 10.0).is_ok());
    let profile = ok(GustProfile::new(
        1.0,
        10.0,
        GustDirection::Vertical,
        GustSign::Up,
    ));
    assert!(matches!(
        GustEncounter::new(profile, -5.0, 0.0),
        Err(GustError::NotPositive { .. })
    ));
    assert!(matches!(
        GustEncounter::new(profile, 100.0, f64::INFINITY),
        Err(GustError::NotFinite { .. })
    ));
    for h in [9.0, 107.0, 500.0] {
        assert_eq!(check_gradient(h), Err(GustError::GradientOutOfRange(h)));
    }
    for h in [9.14, 9.144, 106.68, 106.7] {
        assert_eq!(check_gradient(h), Ok(h));
    }
    assert!(matches!(
        design_gust_velocity(17.07, 1.2, 50.0),
        Err(GustError::AlleviationOutOfRange(_))
    ));
    assert!(matches!(
        design_gust_velocity(17.07, 1.0, 5.0),
        Err(GustError::GradientOutOfRange(_))
    ));
    let bad = |w: DesignWeights| w.sea_level_alleviation();
    assert!(matches!(
        bad(DesignWeights {
            mlw: -1.0,
            ..WEIGHTS
        }),
        Err(GustError::NotPositive { .. })
    ));
    assert!(matches!(
        bad(DesignWeights {
            mlw: 45_000.0,
            ..WEIGHTS
        }),
        Err(GustError::RatioOutOfRange { .. })
    ));
    assert!(matches!(
        bad(DesignWeights {
            mzfw: 41_000.0,
            ..WEIGHTS
        }),
        Err(GustError::RatioOutOfRange { .. })
    ));
    assert!(matches!(
        bad(DesignWeights {
            max_operating_altitude: 0.0,
            ..WEIGHTS
        }),
        Err(GustError::MaxOperatingAltitudeOutOfRange(_))
    ));
    assert!(matches!(
        reference_gust_velocity(f64::NAN, false),
        Err(GustError::NotFinite { .. })
    ));
    assert!(matches!(
        eas_to_tas(10.0, 0.0),
        Err(GustError::NotPositive { .. })
    ));
    let gust = Cs25Gust {
        altitude: 0.0,
        gradient: 200.0,
        alleviation: Alleviation::Factor(1.0),
        at_vd: false,
        density: 1.225,
    };
    assert!(matches!(
        gust.u_ds_tas(),
        Err(GustError::GradientOutOfRange(_))
    ));
}
