//! Whole-aircraft gust response of the GBJ: docs/validation.md W2 (symmetry) and W3 (linear limit
//! of the nonlinear run), on the paper gust of docs/reference-aircraft.md.

mod common;

use flexloads::aero::{GustDirection, GustEncounter, GustProfile, GustSign};
use flexloads::analysis::{
    AeroelasticModel, GustResponse, GustRunOptions, TrimOptions, TrimState, gust_response, trim,
};
use flexloads::model::ValidatedModel;
use flexloads::reference::gbj;
use flexloads::structure::Kinematics;

struct Setup {
    model: ValidatedModel,
    system: AeroelasticModel,
    trims: [TrimState; 2],
}

fn setup() -> Setup {
    let model = gbj(1).validate().expect("GBJ");
    let system = common::gbj_aeroelastic(&model, 1.0);
    let trims = [Kinematics::Linear, Kinematics::Nonlinear]
        .map(|k| trim(&system, k, &TrimOptions::default()).expect("trim"));
    Setup {
        model,
        system,
        trims,
    }
}

fn run(s: &Setup, k: usize, u_ds: f64, sign: GustSign, duration: f64) -> GustResponse {
    let profile = GustProfile::new(u_ds, 15.24, GustDirection::Vertical, sign).expect("gust");
    let gust = GustEncounter::new(profile, 140.0, -10.0).expect("encounter");
    let options = GustRunOptions {
        step: 0.005,
        duration,
        spectral_radius: 0.9,
        ..GustRunOptions::default()
    };
    gust_response(&s.model, &s.system, &s.trims[k], gust, &options).expect("gust run")
}

fn history<'a>(r: &'a GustResponse, name: &str) -> &'a [f64] {
    &r.stations
        .iter()
        .find(|h| h.name == name)
        .expect("station")
        .bending_moment
}

/// docs/validation.md W2: left and right wing root loads equal within 1e-9 relative for the
/// symmetric aircraft and a symmetric gust, linear and nonlinear.
#[test]
fn w2_left_and_right_root_loads_are_equal() {
    let s = setup();
    for k in 0..2 {
        let r = run(&s, k, 24.05, GustSign::Up, 0.6);
        let (right, left) = (
            history(&r, "wing_root_right"),
            history(&r, "wing_root_left"),
        );
        let scale = right.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
        let worst = right
            .iter()
            .zip(left)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        println!(
            "{:?}: worst left−right difference {worst:.3e} N·m of {scale:.4e}",
            r.kinematics
        );
        assert!(worst <= 1e-9 * scale, "{worst} vs {scale}");
    }
}

/// docs/validation.md W3: as U_ds → 0 the nonlinear incremental response equals the linear one, and
/// the nonlinear increment Δ grows like U_ds² (log–log slope 2 ± 0.1). Both runs must start from
/// the same equilibrium for a pure second-order Δ, so this uses the GBJ with untwisted symmetric
/// sections and no gravity (the trim is the jig, unloaded); on the 1-g GBJ the nonlinear run is
/// linearised about the deflected 1-g shape, which adds a term linear in U_ds (reported below).
#[test]
fn w3_linear_limit_of_the_nonlinear_gust_run() {
    let mut m = gbj(1);
    for c in &mut m.components {
        for surface in &mut c.lifting_surfaces {
            for st in &mut surface.stations {
                st.twist_deg = 0.0;
                st.airfoil.alpha_zero_deg = 0.0;
                st.airfoil.cm0 = 0.0;
            }
        }
    }
    let model = m.validate().expect("variant");
    let system = common::gbj_aeroelastic(&model, 0.0);
    let trims = [Kinematics::Linear, Kinematics::Nonlinear]
        .map(|k| trim(&system, k, &TrimOptions::default()).expect("trim"));
    let s = Setup {
        model,
        system,
        trims,
    };
    let mut points = Vec::new();
    for u in [0.375, 0.75, 1.5, 3.0] {
        let peak = |k: usize| {
            let r = run(&s, k, u, GustSign::Up, 0.6);
            let h = history(&r, "wing_root_right");
            h.iter().map(|m| m - h[0]).fold(f64::NEG_INFINITY, f64::max)
        };
        let (lin, non) = (peak(0), peak(1));
        println!(
            "U_ds {u:6.3}: linear {lin:.8e}, nonlinear {non:.8e}, Δ {:.4e} ({:.2e} of the peak)",
            non - lin,
            (non - lin) / lin
        );
        assert!(
            ((non - lin) / lin).abs() < 1e-3,
            "nonlinear increment differs from the linear one"
        );
        points.push((u, (non - lin).abs()));
    }
    for w in points.windows(2) {
        let slope = (w[1].1 / w[0].1).ln() / (w[1].0 / w[0].0).ln();
        println!(
            "log–log slope between U = {} and {}: {slope:.3}",
            w[0].0, w[1].0
        );
        assert!((slope - 2.0).abs() < 0.1, "slope {slope}");
    }
}

/// On the 1-g GBJ the nonlinear incremental peak approaches the linear one as U_ds → 0 up to the
/// effect of the 1-g deflection on the linearisation (first order in U_ds, small).
#[test]
fn gbj_one_g_incremental_response_tends_to_the_linear_one() {
    let s = setup();
    for u in [0.75, 3.0, 12.0] {
        let incr = |k: usize| {
            let r = run(&s, k, u, GustSign::Up, 0.6);
            let h = history(&r, "wing_root_right");
            h.iter().map(|m| m - h[0]).fold(f64::NEG_INFINITY, f64::max)
        };
        let (lin, non) = (incr(0), incr(1));
        println!(
            "U_ds {u:6.2}: linear increment {lin:.6e}, nonlinear {non:.6e}, relative Δ {:.3e}",
            (non - lin) / lin
        );
        assert!(((non - lin) / lin).abs() < 2e-3);
    }
}

/// A huge gust either runs to the end with finite loads or stops with a typed, stated reason —
/// never NaN in any output.
#[test]
fn huge_gust_ends_with_a_reason_or_finite_results() {
    let s = setup();
    for k in 0..2 {
        let profile =
            GustProfile::new(400.0, 15.24, GustDirection::Vertical, GustSign::Up).expect("gust");
        let gust = GustEncounter::new(profile, 140.0, -10.0).expect("encounter");
        let options = GustRunOptions {
            step: 0.005,
            duration: 0.6,
            spectral_radius: 0.9,
            ..GustRunOptions::default()
        };
        match gust_response(&s.model, &s.system, &s.trims[k], gust, &options) {
            Ok(r) => {
                let finite = r.stations.iter().all(|h| {
                    h.bending_moment
                        .iter()
                        .chain(&h.torsion)
                        .chain(&h.shear)
                        .all(|v| v.is_finite())
                });
                println!(
                    "{:?}: ran, peak {:?}",
                    r.kinematics,
                    r.peaks.first().map(|p| p.max)
                );
                assert!(finite, "non-finite output");
            }
            Err(e) => {
                println!("stopped: {e}");
                assert!(!e.to_string().is_empty());
            }
        }
    }
}

/// issue 5: the GBJ paper gust at the baseline wing and at Î₁₁ = 0.25 (box height scaled, paper
/// Eq. 2–6). Softening the wing lowers the peaks strongly (passive alleviation); the nonlinear
/// increment grows, absolutely and relative to the peak, at the down-gust negative peak and at
/// both rebound peaks (up-gust minimum, down-gust maximum). At the up-gust positive peak Δ
/// changes sign (−0.1 % → +0.09 %: the static stiffening of the bent wing, NL above L, overtakes
/// the dynamic reduction) with about the same magnitude; relative to the peak it still grows
/// there, and the largest instantaneous difference of the two histories at least doubles in
/// both gusts.
#[test]
fn softer_wing_increases_the_nonlinear_increment() {
    use flexloads::study::{Parameter, apply};
    let mut deltas = Vec::new();
    for i11 in [1.0, 0.25] {
        let applied = apply(&gbj(2), &Parameter::WingStiffness.deltas(i11)).expect("delta applies");
        let model = applied.model.validate().expect("valid");
        let system = common::gbj_aeroelastic(&model, 1.0);
        let trims = [Kinematics::Linear, Kinematics::Nonlinear]
            .map(|k| trim(&system, k, &TrimOptions::default()).expect("trim"));
        let s = Setup {
            model,
            system,
            trims,
        };
        // Per gust: (|Δ|, |Δ|/|peak|) of the maximum, then of the minimum.
        let mut row = Vec::new();
        let mut apart = Vec::new();
        for sign in [GustSign::Up, GustSign::Down] {
            let runs = [0, 1].map(|k| run(&s, k, 24.05, sign, 10.0 / 140.0 + 1.5));
            // The largest instantaneous difference of the two root bending histories.
            let (hl, hn) = (
                history(&runs[0], "wing_root_right"),
                history(&runs[1], "wing_root_right"),
            );
            apart.push(
                hl.iter()
                    .zip(hn)
                    .map(|(a, b)| (b - a).abs())
                    .fold(0.0, f64::max),
            );
            let [l, n] = runs.map(|r| {
                r.peaks
                    .iter()
                    .find(|p| p.name == "wing_root_right")
                    .expect("station")
                    .clone()
            });
            for (what, peak_l, peak_n) in [
                ("max", l.max.value, n.max.value),
                ("min", l.min.value, n.min.value),
            ] {
                println!(
                    "Î11 {i11}: {sign:?} gust {what}: 1-g L {:.4e} NL {:.4e}; peak L {peak_l:.5e} NL {peak_n:.5e}; Δ {:+.4e} ({:+.3} %)",
                    l.one_g,
                    n.one_g,
                    peak_n - peak_l,
                    100.0 * (peak_n - peak_l) / peak_l.abs()
                );
                row.push(((peak_n - peak_l).abs(), ((peak_n - peak_l) / peak_l).abs()));
            }
        }
        println!(
            "Î11 {i11}: max_t |M_NL − M_L| up {:.4e}, down {:.4e}",
            apart[0], apart[1]
        );
        deltas.push((row, apart));
    }
    let (stiff, soft) = (&deltas[0], &deltas[1]);
    // Rows: up max, up min, down max, down min.
    for (peak, name) in [
        (1, "up-gust minimum"),
        (2, "down-gust maximum"),
        (3, "down-gust minimum"),
    ] {
        assert!(
            soft.0[peak].0 > stiff.0[peak].0 && soft.0[peak].1 > stiff.0[peak].1,
            "{name}: |Δ| grows as the wing softens: {deltas:?}"
        );
    }
    // Relative to its peak, Δ grows at the up-gust maximum too.
    assert!(soft.0[0].1 > stiff.0[0].1, "up-gust maximum: {deltas:?}");
    // Along the whole history the two runs part further on the softer wing (paper gust:
    // 1.0e4 → 3.1e4 N·m up, 5.9e3 → 1.9e4 N·m down at h = 2.5 ms).
    for (gust, name) in [(0, "up"), (1, "down")] {
        assert!(
            soft.1[gust] > 2.0 * stiff.1[gust],
            "{name} gust: the histories part more on the softer wing: {deltas:?}"
        );
    }
}

/// DESIGN §7 / issue 5 deliverable 3: tip deflections and rigid-body motion. An up gust lifts
/// the aircraft and, the tail meeting it later, pitches it nose down; the wing tips bend up
/// with the root bending moment (peaks at the same instant), symmetrically; the 1-g shape is
/// the same linearly and nonlinearly at these small static deflections (< 0.5 % apart).
#[test]
fn tip_deflection_and_rigid_body_motion_follow_the_gust() {
    let s = setup();
    let max = |v: &[f64]| v.iter().copied().fold(f64::MIN, f64::max);
    let min = |v: &[f64]| v.iter().copied().fold(f64::MAX, f64::min);
    let mut one_g = Vec::new();
    for k in [0, 1] {
        let r = run(&s, k, 24.05, GustSign::Up, 10.0 / 140.0 + 1.0);
        let tip = |name: &str| {
            r.tips
                .iter()
                .find(|t| t.name == name)
                .unwrap_or_else(|| panic!("{name} in {:?}", r.tips.iter().map(|t| &t.name)))
                .deflection
                .clone()
        };
        let (right, left) = (tip("wing_right_tip"), tip("wing_left_tip"));
        let rb = &r.rigid_body;
        println!(
            "{:?}: tip 1-g {:.3} m, max {:.3} m; plunge max {:.3} m; pitch min {:.3}°",
            r.kinematics,
            right[0],
            max(&right),
            max(&rb.plunge),
            min(&rb.pitch).to_degrees()
        );
        assert!(right[0] > 0.05 && max(&right) > 2.0 * right[0], "{right:?}");
        for (a, b) in right.iter().zip(&left) {
            assert!((a - b).abs() <= 1e-6 * right[0].abs(), "{a} vs {b}");
        }
        assert_eq!(rb.plunge[0], 0.0);
        assert!(max(&rb.plunge) > 0.3, "lifted: {}", max(&rb.plunge));
        assert!(min(&rb.pitch) < -0.005, "nose down: {}", min(&rb.pitch));
        assert!(rb.roll.iter().all(|x| x.abs() < 1e-9), "no roll");
        let bending = history(&r, "wing_root_right");
        let at = |v: &[f64]| (0..v.len()).max_by(|&a, &b| v[a].total_cmp(&v[b]));
        let (i_tip, i_rbm) = (at(&right).expect("samples"), at(bending).expect("samples"));
        assert!(
            (r.times[i_tip] - r.times[i_rbm]).abs() <= 0.02,
            "tip peak at {} s, RBM peak at {} s",
            r.times[i_tip],
            r.times[i_rbm]
        );
        one_g.push(right[0]);
    }
    assert!(((one_g[1] - one_g[0]) / one_g[0]).abs() < 5e-3, "{one_g:?}");
}

/// The HTP hangs on the fin by a rigid link (a slave node at its root). In a linear run the slave
/// follows its master by the linear link u_s = u_m + θ_m × r, as in the trim: the HTP root load
/// keeps its 1-g value until the gust arrives, and its gust peaks are the nonlinear run's to the
/// small geometric nonlinearity of a 0.1 m tail deflection. (Placing slaves with the masters'
/// reference rotation matrices instead once made the linear HTP root moment jump by 25 kN·m at
/// the first step and reach 5× the nonlinear minimum.)
#[test]
fn linear_slaves_follow_their_masters_to_first_order() {
    let s = setup();
    let [l, n] = [0, 1].map(|k| run(&s, k, 24.05, GustSign::Up, 0.8));
    let (hl, hn) = (history(&l, "htp_root_right"), history(&n, "htp_root_right"));
    let quiet = l
        .times
        .iter()
        .zip(hl)
        .filter(|(t, _)| **t < 0.15)
        .map(|(_, m)| (m - hl[0]).abs())
        .fold(0.0, f64::max);
    let extremes = |h: &[f64]| {
        (
            h.iter().copied().fold(f64::MIN, f64::max),
            h.iter().copied().fold(f64::MAX, f64::min),
        )
    };
    let ((lmax, lmin), (nmax, nmin)) = (extremes(hl), extremes(hn));
    println!(
        "HTP root: 1-g {:.0} N·m, drift before the gust {quiet:.2e}; max L {lmax:.0} NL {nmax:.0}, min L {lmin:.0} NL {nmin:.0}",
        hl[0]
    );
    assert!(
        quiet < 1e-6 * hl[0].abs(),
        "the linear HTP root load moved by {quiet} N·m at rest"
    );
    let scale = lmax.abs().max(lmin.abs());
    assert!(
        (lmax - nmax).abs() < 0.05 * scale && (lmin - nmin).abs() < 0.05 * scale,
        "linear {lmax}/{lmin} against nonlinear {nmax}/{nmin}"
    );
}

/// issue 19 E: past the flutter speed (GBJ at 600 m/s TAS, sea level) the linear gust response
/// grows without bound after the gust has passed; the run ends as a failure that says so, not
/// as a "result" of 1e20 N·m.
#[test]
fn past_the_flutter_speed_the_run_ends_unstable() {
    use flexloads::analysis::{AnalysisRequest, KinematicsChoice, run_analysis};
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/gbj-paper-gust.json");
    let text = std::fs::read_to_string(path).expect("example request");
    let mut request: AnalysisRequest = serde_json::from_str(&text).expect("parses");
    request.flight.airspeed = 600.0;
    request.kinematics = KinematicsChoice::Linear;
    request.options.duration = 1.0;
    let model = gbj(2).validate().expect("GBJ");
    match run_analysis(&request, &model) {
        Ok((result, _)) => panic!(
            "a run past flutter ended as a result: {:?}",
            result.runs.first().map(|r| &r.stations[0])
        ),
        Err(e) => {
            let message = e.to_string();
            println!("{message}");
            assert!(
                message.contains("unstable at this flight point"),
                "{message}"
            );
        }
    }
}
