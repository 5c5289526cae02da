//! Stability of the trimmed free aircraft (DESIGN §7): eigenvalues of the GBJ linearised about
//! its n = 1 trim over a speed sweep — flight-mechanics roots (short period, Dutch roll,
//! neutral roots), flutter of a softened wing against the clamped-wing result, typed failures.

mod common;

use std::time::Instant;

use flexloads::aero::{AeroState, NodeMotion};
use flexloads::analysis::{
    AeroelasticModel, FlightPoint, FlutterError, FlutterOptions, FreeFlutterOptions,
    FreeStabilityResult, TrimError, TrimOptions, flutter_sweep, free_flutter_sweep,
};
use flexloads::model::{Boundary, NodeRef, StickModel, ValidatedModel};
use flexloads::reference::gbj;
use flexloads::structure::Kinematics;
use flexloads::study::{DesignDelta, SectionProperty, apply};
use nalgebra::{Matrix3, Vector3};

/// docs/reference-aircraft.md baseline flight speed [m/s] (sea level ISA).
const DESIGN_SPEED: f64 = 140.0;
const SEA_LEVEL: f64 = 1.225;

/// EI₁, EI₂ and GJ of `components` multiplied by `factor` (the study layer's section scaling).
fn scaled(model: &StickModel, components: &[&str], factor: f64) -> StickModel {
    let components: Vec<String> = components.iter().map(|c| c.to_string()).collect();
    let deltas: Vec<DesignDelta> = [
        SectionProperty::Ei1,
        SectionProperty::Ei2,
        SectionProperty::Gj,
    ]
    .into_iter()
    .map(|property| DesignDelta::ScaleSection {
        components: components.clone(),
        property,
        factor,
    })
    .collect();
    apply(model, &deltas).expect("deltas").model
}

/// GBJ sweep settings: 3D lift slopes, 20 elastic modes, 2 % structural damping
/// (docs/reference-aircraft.md).
fn options(from: f64, to: f64, points: usize) -> FlutterOptions {
    FlutterOptions {
        vlm: true,
        modes: 20,
        structural_damping: 0.02,
        ..FlutterOptions::new(SEA_LEVEL, from, to, points)
    }
}

fn sweep(model: &ValidatedModel, f: FlutterOptions, kinematics: Kinematics) -> FreeStabilityResult {
    let t = Instant::now();
    let r = free_flutter_sweep(
        model,
        &FreeFlutterOptions {
            kinematics,
            ..FreeFlutterOptions::new(f)
        },
    )
    .expect("free-aircraft sweep");
    println!("{kinematics:?} sweep: {:?}", t.elapsed());
    r
}

/// No NaN anywhere in a result.
fn all_finite(r: &FreeStabilityResult) -> bool {
    let json = serde_json::to_value(r).expect("serialises");
    fn walk(v: &serde_json::Value) -> bool {
        match v {
            serde_json::Value::Null => false,
            serde_json::Value::Array(a) => a.iter().all(walk),
            serde_json::Value::Object(o) => o
                .iter()
                .all(|(k, v)| walk(v) || (v.is_null() && is_optional(k))),
            _ => true,
        }
    }
    fn is_optional(key: &str) -> bool {
        [
            "flutter",
            "divergence",
            "rigid_body_flutter",
            "static_instability",
            "short_period",
            "dutch_roll",
        ]
        .contains(&key)
    }
    walk(&json)
}

/// The trimmed GBJ at its design speed, linearised about the deformed 1-g trim (nonlinear
/// option, whose load-rotation terms carry the trim loads): every root stable except two neutral
/// ones — the flight-path angle (at constant speed a climb angle needs no extra lift) and the
/// heading (a yaw with the velocity turning along has no sideslip) — and a short period and a
/// Dutch roll in the range of a business jet. The spiral root (bank angle tilting the trim lift)
/// is slow, real and here stable.
#[test]
fn trimmed_gbj_is_stable_at_its_design_speed() {
    let model = gbj(1).validate().expect("GBJ");
    let r = sweep(
        &model,
        options(DESIGN_SPEED, 150.0, 2),
        Kinematics::Nonlinear,
    );
    assert!(all_finite(&r));
    let p = &r.points[0];
    println!("{p:?}");
    assert!(p.stable, "unstable at {} m/s", p.speed);
    assert_eq!(p.neutral_roots, 2);
    let sp = p.short_period.expect("an oscillatory short period");
    let dr = p.dutch_roll.expect("an oscillatory Dutch roll");
    println!(
        "short period {:.3} rad/s, ζ {:.3}; Dutch roll {:.3} rad/s, ζ {:.3}",
        sp.natural_frequency, sp.damping_ratio, dr.natural_frequency, dr.damping_ratio
    );
    // MIL-F-8785C level 1, category B (cruise): short-period damping 0.30 ≤ ζ ≤ 2.0 and Dutch
    // roll ζ ≥ 0.08; ω_n of a transport's short period is 1–5 rad/s. The GBJ has no fuselage
    // lift or downwash lag at the tail, so it need not meet the handling criteria: the test
    // checks the physical range (stable, oscillatory, frequency 1–5 rad/s) only.
    assert!((1.0..5.0).contains(&sp.natural_frequency));
    assert!(sp.damping_ratio > 0.1 && sp.damping_ratio < 1.0);
    assert!(sp.rigid_fraction > 0.95);
    assert!((0.3..5.0).contains(&dr.natural_frequency) && dr.damping_ratio > 0.0);
    // The short period stiffens with speed (ω_n ∝ V for a rigid aircraft at constant density).
    let sp2 = r.points[1].short_period.expect("short period");
    let ratio = sp2.natural_frequency / sp.natural_frequency;
    assert!(
        ratio > 1.0 && ratio < 150.0 / DESIGN_SPEED * 1.01,
        "{ratio}"
    );

    // The linear (jig) linearisation: the same short period, no flutter, no divergence. Its
    // load-rotation terms carry the untrimmed jig loads instead of the trim loads, so the slow
    // flight-path, heading and spiral roots are not neutral there (|λ| ~ 0.01–0.2 /s) and may
    // be reported as a static instability; they are flight mechanics, not aeroelasticity.
    let l = sweep(&model, options(DESIGN_SPEED, 150.0, 2), Kinematics::Linear);
    assert!(all_finite(&l));
    let lsp = l.points[0].short_period.expect("short period");
    println!(
        "linear: {lsp:?}; static instability {:?}",
        l.static_instability
    );
    assert!(common::rel(lsp.natural_frequency, sp.natural_frequency) < 0.02);
    assert!(common::rel(lsp.damping_ratio, sp.damping_ratio) < 0.05);
    assert!(l.flutter.is_none() && l.rigid_body_flutter.is_none() && l.divergence.is_none());
}

/// Quasi-steady rigid-body derivatives of the strips (central differences of the linear strip
/// loads on rigid motions of the jig about the CG): ∂(F_z, M_y)/∂(θ, ẇ, q).
fn rigid_derivatives(system: &AeroelasticModel, cg: Vector3<f64>) -> [[f64; 3]; 2] {
    let aero = &system.aero;
    let jig = aero.strips().jig_positions().to_vec();
    let controls = vec![0.0; aero.strips().controls().len()];
    let loads = |theta: f64, w: f64, q: f64| -> [f64; 2] {
        let (s, c) = theta.sin_cos();
        let r = Matrix3::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c);
        let omega = Vector3::new(0.0, q, 0.0);
        let nodes: Vec<NodeMotion> = jig
            .iter()
            .map(|x| {
                let d = r * (x - cg);
                NodeMotion {
                    x: cg + d,
                    r,
                    v: Vector3::new(0.0, 0.0, w) + omega.cross(&d),
                    omega,
                }
            })
            .collect();
        let probe = AeroState {
            nodes: &nodes,
            accelerations: None,
            lag: &[],
            gust: &[],
            controls: &controls,
            rotation_vectors: None,
        };
        let lag = aero
            .steady_lag_states(Kinematics::Linear, &probe)
            .expect("lags");
        let out = aero
            .evaluate(Kinematics::Linear, &AeroState { lag: &lag, ..probe })
            .expect("loads");
        let (mut fz, mut my) = (0.0, 0.0);
        for (f, x) in out.nodal.iter().zip(&jig) {
            let force = Vector3::new(f[0], f[1], f[2]);
            fz += force.z;
            my += (x - cg).cross(&force).y + f[4];
        }
        [fz, my]
    };
    let (h_theta, h_w, h_q) = (1e-5, 1e-3, 1e-4);
    let d =
        |a: [f64; 2], b: [f64; 2], h: f64| [(a[0] - b[0]) / (2.0 * h), (a[1] - b[1]) / (2.0 * h)];
    let t = d(loads(h_theta, 0.0, 0.0), loads(-h_theta, 0.0, 0.0), h_theta);
    let w = d(loads(0.0, h_w, 0.0), loads(0.0, -h_w, 0.0), h_w);
    let q = d(loads(0.0, 0.0, h_q), loads(0.0, 0.0, -h_q), h_q);
    [[t[0], w[0], q[0]], [t[1], w[1], q[1]]]
}

/// The short period of a stiffened GBJ (EI, GJ of every beam ×100: first elastic mode ≈ 40×
/// the short-period frequency) against the classical short-period approximation built from the
/// aircraft's own quasi-steady derivatives (Nelson, *Flight Stability and Automatic Control*,
/// 2nd ed., §4.4; z up here): with α = θ − ẇ/V,
/// ω_n² = −M_α/I_yy − Z_α M_q/(m V I_yy), 2ζω_n = Z_α/(m V) − M_q/I_yy (Z_q and M_α̇ neglected).
/// The full solution keeps the Wagner lift lag: at the short period's reduced frequency
/// k = ω c̄/(2V) ≈ 0.04 the lift deficiency is C(k) ≈ 0.92 − 0.13i (R.T. Jones's
/// approximation), so each aerodynamic derivative may change by up to |1 − C| ≈ 0.15 in
/// magnitude and phase: ω_n (a square root of a stiffness) by up to ~8 %, ζ (a damping over
/// √stiffness, and sensitive to the phase) by up to ~25 %. Apparent mass and Z_q add ~1 %.
/// Both the linear (jig) and the nonlinear (trim) linearisation are checked.
#[test]
fn stiff_gbj_short_period_matches_the_classical_approximation() {
    let all = [
        "fuselage",
        "wing_right",
        "wing_left",
        "vtp",
        "htp_right",
        "htp_left",
    ];
    let stiff = scaled(&gbj(1), &all, 100.0).validate().expect("valid");
    let solutions: Vec<_> = [Kinematics::Linear, Kinematics::Nonlinear]
        .into_iter()
        .map(|k| {
            let r = sweep(&stiff, options(DESIGN_SPEED, 150.0, 2), k);
            let sp = r.points[0].short_period.expect("short period");
            println!(
                "{k:?}: first elastic mode {:.1} rad/s; short period {:.4} rad/s, ζ {:.4}",
                r.sweep.mode_frequencies[0], sp.natural_frequency, sp.damping_ratio
            );
            assert!(r.sweep.mode_frequencies[0] > 20.0 * sp.natural_frequency);
            sp
        })
        .collect();

    let flight = FlightPoint {
        density: SEA_LEVEL,
        airspeed: DESIGN_SPEED,
        load_factor: 1.0,
        gravity: 9.80665,
    };
    let system = AeroelasticModel::new(&stiff, flight, 0.0, true).expect("aeroelastic");
    let mp = system.structure.linear.mass_properties();
    let [[z_alpha, z_w, _z_q], [m_alpha, m_w, m_q]] = rigid_derivatives(&system, mp.cg);
    // Strip theory: the plunge velocity is an incidence −ẇ/V (the lift of a pitch rotation and
    // of a plunge velocity agree exactly). The classical M_α is the moment of the incidence,
    // −V·M_w; the moment of a rotation about the jig CG, M_θ, differs by the reference lift
    // times the vertical lever arms (load rotation), which linear kinematics leave out.
    assert!(common::rel(z_w, -z_alpha / DESIGN_SPEED) < 1e-9);
    let m_theta = m_alpha;
    let m_alpha = -DESIGN_SPEED * m_w;
    println!("M_θ {m_theta:.5e}, M_α = −V·M_w {m_alpha:.5e} N·m");
    assert!(common::rel(m_theta, m_alpha) < 0.03);
    let (m, iyy, v) = (mp.mass, mp.inertia[(1, 1)], DESIGN_SPEED);
    let omega2 = -m_alpha / iyy - z_alpha * m_q / (m * v * iyy);
    assert!(omega2 > 0.0, "statically unstable: M_α = {m_alpha}");
    let omega = omega2.sqrt();
    let zeta = (z_alpha / (m * v) - m_q / iyy) / (2.0 * omega);
    // Static margin, for the record: −C_mα/C_Lα = −M_α/(Z_α c̄).
    println!(
        "classical: ω_n {omega:.4} rad/s, ζ {zeta:.4} (Z_α {z_alpha:.4e} N, M_α {m_alpha:.4e} N·m, \
         M_q {m_q:.4e} N·m·s; static margin {:.3} c̄)",
        -m_alpha / (z_alpha * 3.564)
    );
    for sp in solutions {
        assert!(
            common::rel(sp.natural_frequency, omega) < 0.08,
            "ω_n {} vs {omega}",
            sp.natural_frequency
        );
        assert!(
            common::rel(sp.damping_ratio, zeta) < 0.25,
            "ζ {} vs {zeta}",
            sp.damping_ratio
        );
    }
}

/// Flutter of the GBJ with a wing softened to 10 % of its EI₁, EI₂ and GJ, free and clamped at
/// the wing-attachment fuselage node. Theory (e.g. Bisplinghoff, Ashley & Halfman,
/// *Aeroelasticity*, §9 on body freedom): a symmetric wing flutter whose frequency lies far above
/// the short period (here ≈ 5×) is barely changed by the freedom of the fuselage, whose mass and
/// pitch inertia are large against the wing's generalised mass, so the free symmetric flutter
/// speed must be within 2 % of the clamped one. Antisymmetric modes couple with roll, whose
/// inertia is mostly the wings' own, so that flutter (a rigid-dominated lateral root here) may
/// differ more; it is reported, and must lie within 10 %.
#[test]
fn soft_wing_flutter_free_and_clamped() {
    let soft = scaled(&gbj(1), &["wing_right", "wing_left"], 0.1);
    let free = soft.clone().validate().expect("valid");
    let mut clamped = soft;
    clamped.boundary = Boundary::Clamped {
        nodes: vec![NodeRef {
            component: "fuselage".into(),
            node: "x14".into(),
        }],
    };
    let clamped = clamped.validate().expect("valid");
    // From 80 m/s: at 60 m/s the trim needs a 25° strip incidence, beyond attached flow
    // (TrimError::BeyondAttachedFlow); the flutter speed is near 150 m/s either way.
    let f = options(80.0, 240.0, 17);
    let c = flutter_sweep(&clamped, &f).expect("clamped sweep");
    let (vc, wc) = (
        c.flutter_speed().expect("clamped flutter"),
        c.flutter_frequency().expect("frequency"),
    );
    let r = sweep(&free, f, Kinematics::Linear);
    assert!(all_finite(&r));
    let flutter = r.flutter.expect("free elastic flutter");
    println!("clamped: {vc:.2} m/s at {wc:.2} rad/s; free: {flutter:?}");
    println!("rigid-dominated flutter: {:?}", r.rigid_body_flutter);
    assert!(!flutter.below_sweep);
    // Symmetric: all of the little rigid motion of the root is heave and pitch.
    assert!(flutter.rigid_fraction < 0.5);
    assert!(flutter.longitudinal_fraction > 0.99 * flutter.rigid_fraction);
    assert!(
        common::rel(flutter.speed, vc) < 0.02,
        "{} vs {vc}",
        flutter.speed
    );
    assert!(common::rel(flutter.frequency, wc) < 0.15);
    let lateral = r.rigid_body_flutter.expect("antisymmetric flutter");
    assert!(lateral.longitudinal_fraction < 0.01 * lateral.rigid_fraction);
    assert!(common::rel(lateral.speed, vc) < 0.10);
    // Short period stable and oscillatory up to flutter.
    for p in r
        .points
        .iter()
        .filter(|p| p.speed < flutter.speed.min(lateral.speed))
    {
        let sp = p.short_period.expect("short period");
        assert!(sp.damping_ratio > 0.1, "{} m/s: {sp:?}", p.speed);
    }
}

/// Failures are typed and name the speed: a model without a pitch trim variable cannot trim;
/// a soft-wing GBJ at 40 m/s needs C_L ≈ 3.6, which the nonlinear trim cannot reach; a clamped
/// model is refused; bad options are refused.
#[test]
fn failures_are_typed() {
    let mut no_trim = gbj(1);
    for c in &mut no_trim.components {
        for s in &mut c.lifting_surfaces {
            s.control_surface = None;
        }
    }
    let no_trim = no_trim.validate().expect("valid");
    let o = FreeFlutterOptions::new(options(120.0, 160.0, 3));
    match free_flutter_sweep(&no_trim, &o) {
        Err(FlutterError::Trim {
            speed,
            source: TrimError::NoTrimVariable,
            divergence: None,
        }) => assert_eq!(speed, 120.0),
        other => panic!("expected a trim failure, got {other:?}"),
    }

    let soft = scaled(&gbj(1), &["wing_right", "wing_left"], 0.25)
        .validate()
        .expect("valid");
    let slow = FreeFlutterOptions {
        kinematics: Kinematics::Nonlinear,
        ..FreeFlutterOptions::new(options(40.0, 60.0, 2))
    };
    match free_flutter_sweep(&soft, &slow) {
        Err(FlutterError::Trim { speed, source, .. }) => {
            // At 40 m/s the soft GBJ needs α ≈ 44°: beyond attached flow, a stated reason.
            println!("{source}");
            assert_eq!(speed, 40.0);
            assert!(
                matches!(source, TrimError::BeyondAttachedFlow { .. }),
                "{source:?}"
            );
        }
        other => panic!("expected a trim failure, got {other:?}"),
    }

    // An iteration budget too small for the trim.
    let tight = FreeFlutterOptions {
        trim: TrimOptions {
            max_iterations: 1,
            ..TrimOptions::default()
        },
        ..FreeFlutterOptions::new(options(120.0, 160.0, 3))
    };
    let model = gbj(1).validate().expect("GBJ");
    assert!(matches!(
        free_flutter_sweep(&model, &tight),
        Err(FlutterError::Trim {
            source: TrimError::NotConverged { .. },
            ..
        })
    ));

    let mut clamped = gbj(1);
    clamped.boundary = Boundary::Clamped {
        nodes: vec![NodeRef {
            component: "fuselage".into(),
            node: "x14".into(),
        }],
    };
    let clamped = clamped.validate().expect("valid");
    assert!(matches!(
        free_flutter_sweep(&clamped, &FreeFlutterOptions::new(options(120.0, 160.0, 3))),
        Err(FlutterError::NotFree { .. })
    ));

    let mut nan = options(120.0, 160.0, 3);
    nan.speeds[1] = f64::NAN;
    assert!(matches!(
        free_flutter_sweep(&model, &FreeFlutterOptions::new(nan)),
        Err(FlutterError::BadOption { what: "speeds", .. })
    ));
}
