//! Aeroelastic stability (docs/validation.md F1, F2, F3): eigenvalues of the aeroelastic system
//! linearised about an equilibrium, with Jones–Wagner lag states, swept over speed.

mod common;

use std::time::Instant;

use common::rel;
use flexloads::analysis::{
    FlutterError, FlutterOptions, NonlinearFlutterOptions, StaticDeflection, flutter_sweep,
    nonlinear_flutter,
};
use flexloads::model::Boundary;
use flexloads::reference::{goland, hale};

/// HALE density of VALIDATION F2/F3 (20 km) [kg/m³].
const HALE_DENSITY: f64 = 0.0889;

/// docs/validation.md F1: Goland wing (S3 data), sea level, 2D strip theory (a = 2π, no 3D
/// correction). Goland (1945): ≈ 137.2 m/s, ≈ 70.7 rad/s; independent Jones–Wagner state-space
/// strip computation with 24 elements: 137.4 m/s, 69.4 rad/s; within 4 %. With the 3D
/// (vortex-lattice) lift-slope correction the speed rises — reported.
#[test]
fn f1_goland_wing_flutter() {
    let model = goland(24).validate().expect("Goland wing");
    let options = FlutterOptions::new(1.225, 20.0, 300.0, 57);
    let t = Instant::now();
    let r = flutter_sweep(&model, &options).expect("sweep");
    let (v, w) = (
        r.flutter_speed().expect("flutter"),
        r.flutter_frequency().expect("frequency"),
    );
    println!(
        "F1 2D: flutter {v:.2} m/s at {w:.2} rad/s (mode {}), divergence {:?} m/s ({:?})",
        r.flutter.map_or(0, |f| f.mode),
        r.divergence_speed(),
        t.elapsed()
    );
    for (value, reference, what) in [
        (v, 137.2, "Goland speed"),
        (w, 70.7, "Goland frequency"),
        (v, 137.4, "strip speed"),
        (w, 69.4, "strip frequency"),
    ] {
        assert!(
            rel(value, reference) < 0.04,
            "{what}: {value} vs {reference}"
        );
    }
    // Bending–torsion flutter: the first torsion mode (S3: 95.7 rad/s) goes unstable.
    assert_eq!(r.flutter.map(|f| f.mode), Some(1));
    assert!(!r.flutter.is_some_and(|f| f.below_sweep));

    // 3D lift-slope correction: with the root as a reflection plane (the semi-span and its
    // image, aspect ratio 6.67) and for the isolated semi-span.
    for reflection in [true, false] {
        let options = FlutterOptions {
            vlm: true,
            vlm_reflection: reflection,
            ..options.clone()
        };
        let r3 = flutter_sweep(&model, &options).expect("sweep");
        let v3 = r3.flutter_speed().expect("flutter with the 3D correction");
        println!(
            "F1 3D (reflection {reflection}): flutter {v3:.2} m/s at {:.2} rad/s \
             (lifting line quoted by VALIDATION: 141 m/s)",
            r3.flutter_frequency().unwrap_or(0.0)
        );
        assert!(r3.vlm_corrected);
        assert!(
            v3 > v,
            "3D correction must raise the flutter speed: {v3} vs {v}"
        );
    }
}

/// docs/validation.md F2: HALE wing (S4 data), ρ = 0.0889 kg/m³, 2D strip theory. Patil et al.
/// (finite-state inflow): flutter 32.21 m/s at 22.61 rad/s, divergence 37.29 m/s; independent
/// Jones–Wagner strip computation: 32.66 m/s, 22.07 rad/s, divergence 37.15 m/s; within 3 %.
#[test]
fn f2_hale_wing_flutter_and_divergence() {
    let model = hale(32).validate().expect("HALE wing");
    let options = FlutterOptions::new(HALE_DENSITY, 2.0, 45.0, 44);
    let t = Instant::now();
    let r = flutter_sweep(&model, &options).expect("sweep");
    let v = r.flutter_speed().expect("flutter");
    let w = r.flutter_frequency().expect("frequency");
    let d = r.divergence_speed().expect("divergence");
    println!(
        "F2: flutter {v:.2} m/s at {w:.2} rad/s, divergence {d:.2} m/s ({:?})",
        t.elapsed()
    );
    for (value, reference, what) in [
        (v, 32.21, "Patil flutter speed"),
        (w, 22.61, "Patil flutter frequency"),
        (d, 37.29, "Patil divergence"),
        (v, 32.66, "strip flutter speed"),
        (w, 22.07, "strip flutter frequency"),
        (d, 37.15, "strip divergence"),
    ] {
        assert!(
            rel(value, reference) < 0.03,
            "{what}: {value} vs {reference}"
        );
    }
    // V–g data: every sweep point carries the tracked root of each mode; the first flap mode
    // (2.24 rad/s in vacuo) is aerodynamically damped, and nothing is unstable below flutter.
    assert_eq!(r.points.len(), options.speeds.len());
    for p in &r.points {
        assert_eq!(p.modes.len(), r.mode_frequencies.len());
        assert!(
            p.eigenvalues
                .iter()
                .all(|e| e.re.is_finite() && e.im >= 0.0)
        );
        if p.speed < v {
            assert!(
                p.modes.iter().all(|m| m.damping_ratio() > -1e-6),
                "unstable below flutter at {} m/s",
                p.speed
            );
        }
        assert_eq!(p.statically_stable, p.speed < d);
    }
    assert!(r.points[10].modes[0].damping_ratio() > 0.05);
}

/// The flutter speed has converged with the number of modes in the basis (F1, F2 models).
#[test]
fn flutter_speed_converges_with_the_mode_count() {
    for (model, density, from, to) in [
        (goland(24), 1.225, 100.0, 160.0),
        (hale(16), HALE_DENSITY, 20.0, 40.0),
    ] {
        let model = model.validate().expect("valid");
        let speeds: Vec<f64> = [6, 12, 24]
            .iter()
            .map(|&modes| {
                let options = FlutterOptions {
                    modes,
                    ..FlutterOptions::new(density, from, to, 13)
                };
                flutter_sweep(&model, &options)
                    .expect("sweep")
                    .flutter_speed()
                    .expect("flutter")
            })
            .collect();
        println!("flutter speed with 6, 12, 24 modes: {speeds:?}");
        assert!(rel(speeds[1], speeds[2]) < 1e-3, "{speeds:?}");
    }
}

/// docs/validation.md F3: HALE wing nonlinear flutter speed versus static tip displacement
/// (digitised literature curve, Patil, Hodges & Cesnik 2001): 0.005 m: 32.15; 0.80 m: 28.41;
/// 1.46 m: 23.41; 2.08 m: 23.01; 2.76 m: 20.31 m/s — the trend (falling ~35 % by 2.8 m)
/// reproduced, each point within 10 %. These digitised values are those AeroBeams.jl compares
/// with a dead vertical tip force at zero incidence and no gravity (SMWFlutterTipDispRange.jl),
/// so the deflection is produced the same way here; gravity off.
#[test]
fn f3_hale_nonlinear_flutter_versus_tip_deflection() {
    let model = hale(32).validate().expect("HALE wing");
    let flutter = FlutterOptions {
        tolerance: 1e-4,
        ..FlutterOptions::new(HALE_DENSITY, 14.0, 36.0, 12)
    };
    let options = NonlinearFlutterOptions::new(flutter);
    let reference = [
        (0.005, 32.15),
        (0.80, 28.41),
        (1.46, 23.41),
        (2.08, 23.01),
        (2.76, 20.31),
    ];
    let targets: Vec<f64> = reference.iter().map(|r| r.0).collect();
    let t = Instant::now();
    let curve = nonlinear_flutter(&model, &targets, &options).expect("curve");
    println!("F3 ({:?}):", t.elapsed());
    for (p, (d, v)) in curve.iter().zip(reference) {
        println!(
            "  tip {:.3} m: {:.2} m/s at {:.2} rad/s (tip force {:.2} N; reference {v} m/s, {:+.1} %)",
            p.tip_deflection,
            p.flutter_speed,
            p.frequency,
            p.load,
            100.0 * (p.flutter_speed - v) / v
        );
        assert!(rel(p.tip_deflection, d) < 1e-3);
        assert!(
            rel(p.flutter_speed, v) < 0.10,
            "{d} m: {} vs {v}",
            p.flutter_speed
        );
    }
    let drop = 1.0 - curve[4].flutter_speed / curve[0].flutter_speed;
    println!("  drop by 2.76 m: {:.1} % (reference 36.8 %)", 100.0 * drop);
    assert!(drop > 0.25, "{drop}");
    assert!(
        curve
            .windows(2)
            .take(3)
            .all(|w| w[1].flutter_speed < w[0].flutter_speed)
    );
}

/// The same curve with the deflection produced by a root incidence instead (steady lift on the
/// wing): flutter still falls with the deflection.
#[test]
fn nonlinear_flutter_with_root_incidence() {
    let model = hale(16).validate().expect("HALE wing");
    let options = NonlinearFlutterOptions {
        deflection: StaticDeflection::RootIncidence,
        ..NonlinearFlutterOptions::new(FlutterOptions {
            tolerance: 1e-4,
            ..FlutterOptions::new(HALE_DENSITY, 14.0, 36.0, 12)
        })
    };
    let curve = nonlinear_flutter(&model, &[0.005, 1.0], &options).expect("curve");
    for p in &curve {
        println!(
            "root incidence: tip {:.3} m: {:.2} m/s at {:.2} rad/s, α_r {:.3}°",
            p.tip_deflection, p.flutter_speed, p.frequency, p.load
        );
    }
    assert!(rel(curve[0].flutter_speed, 32.66) < 0.01);
    assert!(curve[1].flutter_speed < 0.95 * curve[0].flutter_speed);
    assert!(curve[1].load > 0.0);
}

/// Unusable inputs give typed errors, never panics or NaN.
#[test]
fn invalid_inputs_are_typed_errors() {
    let model = hale(4).validate().expect("valid");
    let mut bad = FlutterOptions::new(HALE_DENSITY, 10.0, 40.0, 4);
    bad.speeds = vec![20.0, 10.0];
    assert!(matches!(
        flutter_sweep(&model, &bad),
        Err(FlutterError::BadOption { what: "speeds", .. })
    ));
    bad = FlutterOptions::new(-1.0, 10.0, 40.0, 4);
    assert!(matches!(
        flutter_sweep(&model, &bad),
        Err(FlutterError::BadOption {
            what: "density",
            ..
        })
    ));
    let mut free = hale(4);
    free.boundary = Boundary::Free;
    let free = free.validate().expect("valid free wing");
    let options = FlutterOptions::new(HALE_DENSITY, 10.0, 40.0, 4);
    assert!(matches!(
        flutter_sweep(&free, &options),
        Err(FlutterError::NotClamped)
    ));
    let mut bare = hale(4);
    bare.components[0].lifting_surfaces.clear();
    let bare = bare.validate().expect("valid bare beam");
    assert!(matches!(
        flutter_sweep(&bare, &options),
        Err(FlutterError::Aeroelastic(_))
    ));
    let nl = NonlinearFlutterOptions::new(options.clone());
    assert!(matches!(
        nonlinear_flutter(&model, &[-1.0], &nl),
        Err(FlutterError::BadOption { .. })
    ));
    // No flutter below 15 m/s: the scan reports it instead of inventing a speed.
    let low = NonlinearFlutterOptions::new(FlutterOptions::new(HALE_DENSITY, 5.0, 15.0, 3));
    assert!(matches!(
        nonlinear_flutter(&model, &[0.5], &low),
        Err(FlutterError::NoFlutter { .. })
    ));
    let r = flutter_sweep(&model, &FlutterOptions::new(HALE_DENSITY, 5.0, 15.0, 3))
        .expect("stable sweep");
    assert!(r.flutter.is_none() && r.divergence.is_none());
}
