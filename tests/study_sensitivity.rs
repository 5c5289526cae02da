//! Sensitivity studies (DESIGN §8, paper §II.A Eq. 1, §III Eq. 43/44, §V): the finite-difference
//! layer on analytic functions, Richardson estimate, prediction error / verdict / sub-range,
//! ranking, and the expansion of the paper's Table-1 study on the GBJ into shared analyses.

use std::collections::{BTreeMap, BTreeSet};
use std::sync::OnceLock;

use flexloads::analysis::{GustSense, ModelSource};
use flexloads::reference::gbj;
use flexloads::structure::Kinematics;
use flexloads::study::{
    Grid, Parameter, PeakPair, PeaksError, Scheme, StudyDefinition, StudyError, StudyPlan, Verdict,
    check_prediction, derivative, difference, evaluate, fnv1a_64, plan, rank,
};

const SCHEMES: [Scheme; 3] = [Scheme::Backward, Scheme::Forward, Scheme::Central];

fn grid(baseline: f64, step: f64, k_min: i64, k_max: i64) -> Grid {
    Grid {
        baseline,
        step,
        k_min,
        k_max,
    }
}

fn sample(g: &Grid, f: impl Fn(f64) -> f64) -> Vec<f64> {
    g.values().into_iter().map(f).collect()
}

fn zeta(scheme: Scheme, g: &Grid, f: &[f64]) -> f64 {
    derivative(scheme, g, f)
        .expect("grid reaches the scheme")
        .value
}

#[test]
fn linear_functions_are_exact_in_every_scheme() {
    let g = grid(0.3, 0.1, -4, 4);
    let f = sample(&g, |x| 2.5 * x - 1.0);
    for s in SCHEMES {
        let d = derivative(s, &g, &f).unwrap();
        assert!((d.value - 2.5).abs() < 1e-12, "{s:?}: {}", d.value);
        let r = d.richardson.expect("2h inside the grid");
        assert!(r.correction.abs() < 1e-11, "{s:?}: {r:?}");
        assert_eq!(r.order, s.order());
    }
}

#[test]
fn central_is_exact_for_quadratics_one_sided_are_not() {
    // f = 3x² − x + 2, f'(0.7) = 3.2, f'' = 6: one-sided error ∓ f''h/2 = ∓ 0.15 at h = 0.05.
    let g = grid(0.7, 0.05, -3, 3);
    let f = sample(&g, |x| 3.0 * x * x - x + 2.0);
    assert!((zeta(Scheme::Central, &g, &f) - 3.2).abs() < 1e-11);
    assert!((zeta(Scheme::Backward, &g, &f) - (3.2 - 0.15)).abs() < 1e-11);
    assert!((zeta(Scheme::Forward, &g, &f) - (3.2 + 0.15)).abs() < 1e-11);
    // Richardson removes the O(h) term of a quadratic exactly.
    for s in SCHEMES {
        let r = derivative(s, &g, &f).unwrap().richardson.unwrap();
        assert!((r.extrapolated - 3.2).abs() < 1e-10, "{s:?}: {r:?}");
    }
}

/// A function, x₀ and its exact derivative there.
type Case = (fn(f64) -> f64, f64, f64);

#[test]
fn truncation_error_has_the_order_of_the_scheme() {
    // sin at x₀ = 0.5 and exp at x₀ = 0.2, h = 0.1 → 0.05 → 0.025: ratio 2ᵖ.
    let cases: [Case; 2] = [(f64::sin, 0.5, 0.5f64.cos()), (f64::exp, 0.2, 0.2f64.exp())];
    for (f, x0, exact) in cases {
        for s in SCHEMES {
            let errors: Vec<f64> = [0.1, 0.05, 0.025]
                .iter()
                .map(|&h| {
                    let g = grid(x0, h, -2, 2);
                    (zeta(s, &g, &sample(&g, f)) - exact).abs()
                })
                .collect();
            let expected = 2f64.powi(s.order() as i32);
            for w in errors.windows(2) {
                let ratio = w[0] / w[1];
                assert!(
                    (ratio - expected).abs() < 0.06 * expected,
                    "{s:?} at x0 = {x0}: ratio {ratio}, expected {expected} ({errors:?})"
                );
            }
        }
    }
}

#[test]
fn richardson_estimate_is_close_to_the_true_error() {
    // The estimate misses the true error f'(x0) - zeta_h by O(h^(p+1)): relative O(h f'''/f'')
    // = 2 % for backward/forward on sin at 0.3 with h = 0.01, O(h^2) for central.
    for (f, x0, exact) in [
        (f64::exp as fn(f64) -> f64, 0.5, 0.5f64.exp()),
        (f64::sin, 0.3, 0.3f64.cos()),
    ] {
        for s in SCHEMES {
            let g = grid(x0, 0.01, -2, 2);
            let d = derivative(s, &g, &sample(&g, f)).unwrap();
            let r = d.richardson.unwrap();
            let truth = exact - d.value;
            let tolerance = if s == Scheme::Central { 1e-3 } else { 0.03 };
            assert!(
                (r.correction - truth).abs() < tolerance * truth.abs(),
                "{s:?}: estimate {} against true {truth}",
                r.correction
            );
            assert!((r.extrapolated - exact).abs() < tolerance * truth.abs());
        }
    }
    // Without the 2h point there is no estimate; without the h point no derivative.
    let g = grid(0.0, 0.1, -1, 1);
    let f = sample(&g, f64::exp);
    assert!(
        derivative(Scheme::Central, &g, &f)
            .unwrap()
            .richardson
            .is_none()
    );
    let left = grid(0.0, 0.1, -3, 0);
    assert!(derivative(Scheme::Forward, &left, &sample(&left, f64::exp)).is_none());
    assert!(difference(Scheme::Backward, &g, &f[..2], 1).is_none());
}

#[test]
fn linear_increment_is_adequate_over_the_whole_range() {
    let g = grid(0.0, 1.0, -5, 5);
    let delta = sample(&g, |x| 100.0 + 5.0 * x);
    let z = zeta(Scheme::Central, &g, &delta);
    let c = check_prediction(&g, &delta, z, -1000.0, 0.008).unwrap();
    assert_eq!(c.verdict, Verdict::Adequate);
    assert_eq!(c.adequate_k, [-5, 5]);
    assert_eq!(c.adequate_range, [-5.0, 5.0]);
    assert!(c.max_error < 1e-14);
    assert!((c.prediction[10] - 125.0).abs() < 1e-12);
}

#[test]
fn curved_increment_requires_reanalysis_with_the_right_sub_range() {
    // Central on Δ = x²: ζ = 0, error x²/100 ≤ 0.08 ⇔ |x| ≤ 2.83 → [−2, 2].
    let g = grid(0.0, 1.0, -5, 5);
    let delta = sample(&g, |x| x * x);
    let z = zeta(Scheme::Central, &g, &delta);
    assert_eq!(z, 0.0);
    let c = check_prediction(&g, &delta, z, 100.0, 0.08).unwrap();
    assert_eq!(c.verdict, Verdict::ReanalysisRequired);
    assert_eq!(c.adequate_k, [-2, 2]);
    assert!((c.max_error - 0.25).abs() < 1e-15);
    // Backward on the stiffness axis (1.0 down to 0.25 by 0.075), Δ = 50 (1 − x)²: with
    // k' = −k, Δ = 0.28125 k'², Δ̂ = 0.28125 k', error 0.0028125 (k'² − k') ≤ 0.008 ⇔ k' ≤ 2.
    let g = grid(1.0, 0.075, -10, 0);
    let delta = sample(&g, |x| 50.0 * (1.0 - x).powi(2));
    let z = zeta(Scheme::Backward, &g, &delta);
    assert!((z + 3.75).abs() < 1e-9);
    let c = check_prediction(&g, &delta, z, 100.0, 0.008).unwrap();
    assert_eq!(c.verdict, Verdict::ReanalysisRequired);
    assert_eq!(c.adequate_k, [-2, 0]);
    assert!((c.adequate_range[0] - 0.85).abs() < 1e-12 && c.adequate_range[1] == 1.0);
    assert!(c.error[9].abs() < 1e-12, "exact at x₀ − h by construction");
    // The sub-range is contiguous: a single bad point stops it even if farther points pass.
    let g = grid(0.0, 1.0, -3, 3);
    let delta = vec![0.0, 0.0, 0.0, 0.0, 0.0, 5.0, 0.0];
    let c = check_prediction(&g, &delta, 0.0, 100.0, 0.008).unwrap();
    assert_eq!(c.adequate_k, [-3, 1]);
    assert_eq!(c.verdict, Verdict::ReanalysisRequired);
}

#[test]
fn ranking_is_by_max_error_then_peak_change() {
    let order = rank(&[
        (0.001, 0.01),
        (0.05, 0.02),
        (0.001, 0.03),
        (0.01, 0.0),
        (f64::NAN, 0.0),
    ]);
    assert_eq!(order, vec![4, 1, 3, 2, 0]);
}

// --- the paper study on the GBJ -----------------------------------------------------------

fn example() -> StudyDefinition {
    StudyDefinition::from_json(include_str!("../examples/gbj-paper-study.json")).expect("study")
}

fn gbj_plan() -> &'static StudyPlan {
    static PLAN: OnceLock<StudyPlan> = OnceLock::new();
    PLAN.get_or_init(|| plan(&example(), &gbj(2)).unwrap_or_else(|e| panic!("plan: {e}")))
}

#[test]
fn example_is_the_table_1_study_in_si() {
    let s = example();
    assert_eq!(s.model, ModelSource::Path("gbj.json".into()));
    assert_eq!(
        (s.flight.density, s.flight.airspeed, s.flight.load_factor),
        (1.225, 140.0, 1.0)
    );
    assert_eq!(s.gusts.len(), 2);
    for (g, sign) in s.gusts.iter().zip([GustSense::Up, GustSense::Down]) {
        assert_eq!(
            (g.u_ds, g.gradient, g.front_x, g.sign),
            (24.05, 15.24, -10.0, sign)
        );
    }
    assert_eq!(s.allowable_error, 0.008);
    assert_eq!(s.options.step, 0.0025);
    assert!((s.options.duration - (10.0 / 140.0 + 1.5)).abs() < 1e-15);
    let table = [
        (
            Parameter::WingStiffness,
            1.0,
            0.25,
            1.0,
            0.075,
            Scheme::Backward,
        ),
        (
            Parameter::WingPosition,
            0.0,
            -0.127,
            0.127,
            0.0254,
            Scheme::Central,
        ),
        (
            Parameter::TailPosition,
            0.0,
            -0.254,
            0.254,
            0.0508,
            Scheme::Central,
        ),
        (
            Parameter::EnginePositionX,
            0.0,
            -0.127,
            0.127,
            0.0254,
            Scheme::Central,
        ),
        (
            Parameter::EnginePositionY,
            0.0,
            -0.127,
            0.127,
            0.0254,
            Scheme::Central,
        ),
        (
            Parameter::EngineMass,
            0.0,
            -0.05,
            0.05,
            0.01,
            Scheme::Central,
        ),
    ];
    assert_eq!(s.parameters.len(), table.len());
    for (p, (kind, base, lo, hi, step, scheme)) in s.parameters.iter().zip(table) {
        assert_eq!(
            (
                p.parameter.preset(),
                p.baseline,
                p.lower,
                p.upper,
                p.step,
                p.scheme
            ),
            (Some(kind), base, lo, hi, step, scheme)
        );
        assert_eq!(p.baseline, kind.baseline());
    }
    let back = StudyDefinition::from_json(&serde_json::to_string(&s).unwrap()).unwrap();
    assert_eq!(back, s);
    assert!(
        StudyDefinition::json_schema()
            .to_string()
            .contains("allowable_error")
    );
}

#[test]
fn gbj_study_expands_into_shared_design_points_and_analyses() {
    let p = gbj_plan();
    let sizes: Vec<usize> = p.parameters.iter().map(|q| q.grid.len()).collect();
    assert_eq!(sizes, vec![11; 6]);
    let stiffness = &p.parameters[0].grid;
    assert_eq!((stiffness.k_min, stiffness.k_max), (-10, 0));
    assert!((stiffness.value(-10) - 0.25).abs() < 1e-15 && stiffness.value(0) == 1.0);
    for q in &p.parameters[1..] {
        assert_eq!((q.grid.k_min, q.grid.k_max), (-5, 5));
    }
    assert_eq!(p.requested_design_points, 66);
    assert_eq!(p.design_points.len(), 1 + 10 + 5 * 10);
    assert_eq!(p.models.len(), 61);
    assert_eq!(p.analyses.len(), 61 * 2 * 2);
    assert_eq!(p.requested_analyses, 66 * 2 * 2);
    assert_eq!(p.shared_count, 20);
    // The baseline is one design point shared by every parameter.
    let base = p.parameters[0].design_points[10];
    for q in &p.parameters {
        assert_eq!(q.design_points[q.grid.index(0).unwrap()], base);
    }
    assert_eq!(p.design_points[base].members.len(), 6);
    assert!(
        p.design_points
            .iter()
            .enumerate()
            .all(|(i, d)| i == base || d.members.len() == 1)
    );
    // Keys: unique per analysis, deterministic, FNV-1a-64 of the canonical document.
    let keys: BTreeSet<&str> = p.analyses.iter().map(|a| a.key.as_str()).collect();
    assert_eq!(keys.len(), p.analyses.len());
    for a in [0, 1, 2, 3, 100, 243] {
        let doc = p.canonical_json(a);
        assert_eq!(
            p.analyses[a].key,
            format!("{:016x}", fnv1a_64(doc.as_bytes()))
        );
        assert!(serde_json::from_str::<serde_json::Value>(&doc).is_ok());
    }
    // Every mapping entry points at an analysis of that design point, gust and kinematics.
    for (dp, row) in p.mapping.iter().enumerate() {
        for (g, pair) in row.iter().enumerate() {
            for (slot, k) in [Kinematics::Linear, Kinematics::Nonlinear]
                .into_iter()
                .enumerate()
            {
                let a = &p.analyses[pair[slot]];
                assert_eq!((a.design_point, a.gust, a.kinematics), (dp, g, k));
                assert_eq!(p.analysis(dp, g, k), pair[slot]);
            }
        }
    }
    // A request of the plan reproduces its analysis.
    let r = p.request(p.analysis(base, 1, Kinematics::Nonlinear));
    assert_eq!(r.gust.sign, GustSense::Down);
    assert!(
        serde_json::to_string(p)
            .unwrap()
            .contains("\"shared_count\":20")
    );
}

#[test]
fn identical_analyses_share_keys_and_different_ones_do_not() {
    // One cheap parameter (wing position, central, ±1 step): 3 design points × 2 gusts × 2
    // kinematics, nothing shared.
    let mut s = example();
    s.parameters.truncate(2);
    s.parameters.remove(0);
    s.parameters[0].lower = -0.0254;
    s.parameters[0].upper = 0.0254;
    let model = gbj(1);
    let a = plan(&s, &model).unwrap();
    assert_eq!(a.design_points.len(), 3);
    assert_eq!(a.analyses.len(), 3 * 2 * 2);
    assert_eq!(a.requested_analyses, 3 * 2 * 2);
    assert_eq!(a.shared_count, 0);
    // The same gust listed twice asks for the same analyses twice: refused at its path.
    let mut twice = s.clone();
    twice.gusts.push(twice.gusts[0]);
    let e = plan(&twice, &model).unwrap_err();
    assert_eq!(
        (e.path(), e.issues()[0].code),
        ("$.gusts[2]", "duplicate_entry")
    );
    // A second parameter (engine x, also ±1 step) shares the baseline: its two kinematics under
    // both gusts are computed once for both parameters.
    let mut two = example();
    two.parameters = vec![two.parameters[1].clone(), two.parameters[3].clone()];
    for p in &mut two.parameters {
        (p.lower, p.upper) = (-0.0254, 0.0254);
    }
    let t = plan(&two, &model).unwrap();
    assert_eq!(t.requested_analyses, 6 * 2 * 2);
    assert_eq!(t.analyses.len(), 5 * 2 * 2);
    assert_eq!(t.shared_count, 2 * 2);
    // Re-planning gives the same keys; any change of flight, gust or options changes them.
    let b = plan(&s, &model).unwrap();
    assert_eq!(a.analyses, b.analyses);
    let keys = |p: &StudyPlan| {
        p.analyses
            .iter()
            .map(|x| x.key.clone())
            .collect::<BTreeSet<_>>()
    };
    let mut changed = s.clone();
    changed.options.duration += 0.1;
    assert!(keys(&a).is_disjoint(&keys(&plan(&changed, &model).unwrap())));
    let mut changed = s.clone();
    changed.flight.airspeed = 150.0;
    assert!(keys(&a).is_disjoint(&keys(&plan(&changed, &model).unwrap())));
    let mut changed = s.clone();
    changed.gusts[1].u_ds = 20.0;
    let c = plan(&changed, &model).unwrap();
    assert_eq!(
        keys(&a).intersection(&keys(&c)).count(),
        3 * 2,
        "only the up-gust analyses stay"
    );
    // A different mesh is a different model.
    assert!(keys(&a).is_disjoint(&keys(&plan(&s, &gbj(2)).unwrap())));
}

#[test]
fn bad_definitions_are_typed_errors_naming_their_json_path() {
    let model = gbj(1);
    let mut s = example();
    s.parameters[2].step = 0.05; // 0.254 / 0.05 = 5.08 steps
    let e = plan(&s, &model).unwrap_err();
    let codes: Vec<&str> = e.issues().iter().map(|i| i.code).collect();
    assert_eq!(codes, ["not_multiple_of_step"; 2], "{e}");
    assert_eq!(e.path(), "$.parameters[2].step");
    assert!(e.to_string().contains("$.parameters[2].step"));

    let mut s = example();
    s.parameters[0].lower = 1.0; // backward needs x₀ − h
    let e = plan(&s, &model).unwrap_err();
    assert_eq!(e.issues()[0].code, "scheme_out_of_range", "{e}");
    assert_eq!(e.path(), "$.parameters[0].scheme");

    let mut s = example();
    s.schema = "flexloads/study/0".into();
    assert_eq!(plan(&s, &model).unwrap_err().path(), "$.schema");
    let mut s = example();
    s.gusts.clear();
    assert_eq!(plan(&s, &model).unwrap_err().path(), "$.gusts");
    let mut s = example();
    s.gusts[1].gradient = -1.0;
    assert_eq!(plan(&s, &model).unwrap_err().path(), "$.gusts[1].gradient");
    let mut s = example();
    s.parameters[0].lower = -0.5; // Î₁₁ ≤ 0 cannot be applied
    s.parameters[0].step = 0.5;
    let e = plan(&s, &model).unwrap_err();
    assert!(matches!(e, StudyError::Delta { .. }), "{e}");
    assert_eq!(e.path(), "$.parameters[0]");

    let text = include_str!("../examples/gbj-paper-study.json").replace(
        "\"scheme\": \"backward\"",
        "\"scheme\": \"backward\", \"stepp\": 1",
    );
    let e = StudyDefinition::from_json(&text).unwrap_err();
    assert!(e.path().starts_with("$.parameters[0]"), "{e}");
}

#[test]
fn cs25_sweep_expands_into_up_and_down_gusts() {
    let mut s = example();
    s.gusts.truncate(1);
    s.cs25_sweep =
        serde_json::from_str(r#"{"gradients": 3, "altitude": 0, "alleviation_factor": 1}"#)
            .unwrap();
    let gusts = s.expand_gusts().unwrap();
    assert_eq!(gusts.len(), 1 + 3 * 2);
    assert!(
        (gusts[1].spec.gradient - 9.144).abs() < 1e-12
            && (gusts[6].spec.gradient - 106.68).abs() < 1e-12
    );
    // U_ds = 17.07 (H/106.68)^(1/6) at sea level (EAS = TAS at ρ₀).
    assert!((gusts[5].spec.u_ds - 17.07).abs() < 1e-12);
    assert_eq!(
        (gusts[5].spec.sign, gusts[6].spec.sign),
        (GustSense::Up, GustSense::Down)
    );
}

// --- results from peaks --------------------------------------------------------------------

/// Synthetic peaks: M_L = M₀ + s_L (x − x₀), Δ = Δ₀ + s_Δ (x − x₀) + c_Δ (x − x₀)².
fn synthetic_peaks(p: &StudyPlan) -> BTreeMap<usize, PeakPair> {
    let mut peaks = BTreeMap::new();
    for (i, a) in p.analyses.iter().enumerate() {
        let m = p.design_points[a.design_point].members[0];
        let x0 = p.parameters[m.parameter].grid.baseline;
        let dx = m.value - x0;
        // (linear slope, increment slope, increment curvature) per parameter
        let (sl, sd, cd) = [
            (4.0e5, -2.0e5, 6.0e5),
            (1.0e5, 3.0e4, 1.0e5),
            (-2.0e4, 1.0e4, 1.0e5),
            (5.0e3, 2.0e3, 1.0e4),
            (1.0e3, 5.0e2, 1.0e3),
            (2.0e5, 4.0e4, 1.0e6),
        ][m.parameter];
        let (base_max, base_min, delta_max, delta_min) = if a.gust == 0 {
            (2.0e6, 4.0e5, 5.0e4, -1.0e4)
        } else {
            (1.6e6, -3.0e5, 1.0e4, -4.0e4)
        };
        let nl = a.kinematics == Kinematics::Nonlinear;
        let add = |base: f64, delta: f64| {
            base + sl * dx
                + if nl {
                    delta + sd * dx + cd * dx * dx
                } else {
                    0.0
                }
        };
        peaks.insert(
            i,
            PeakPair {
                max: add(base_max, delta_max),
                min: add(base_min, delta_min),
            },
        );
    }
    peaks
}

#[test]
fn results_from_peaks_give_sensitivities_verdicts_and_ranking() {
    let p = gbj_plan();
    let mut peaks = synthetic_peaks(p);
    let r = evaluate(p, &peaks).unwrap();
    assert_eq!(r.design_points.len(), 61);
    let base = &r.design_points[p.parameters[0].design_points[10]];
    assert_eq!(
        (base.positive.linear_gust, base.positive.nonlinear_gust),
        (0, 0)
    );
    assert_eq!(
        (base.negative.linear_gust, base.negative.nonlinear_gust),
        (1, 1)
    );
    assert!((base.positive.increment - 5.0e4).abs() < 1e-6);
    assert!((base.negative.increment + 4.0e4).abs() < 1e-6);
    // Central ζ is exact for the linear part and blind to the quadratic one; M_L, M_NL too.
    // Max error c_Δ x_max² / 3.4e5 (the negative normaliser is the smaller): tail
    // 6452/3.4e5 = 0.019 → re-analysis within |k| ≤ 3 (258 k² ≤ 2720); the others adequate.
    for (q, sd, cd) in r.parameters[1..]
        .iter()
        .zip([3.0e4, 1.0e4, 2.0e3, 5.0e2, 4.0e4])
        .zip([1e5, 1e5, 1e4, 1e3, 1e6])
        .map(|((q, s), c)| (q, s, c))
    {
        assert!(
            (q.positive.zeta.value - sd).abs() < 1e-6 * sd,
            "{:?}",
            q.parameter
        );
        assert!((q.negative.zeta.value - sd).abs() < 1e-6 * sd);
        let sl = q.positive.zeta_linear.value;
        assert!((q.positive.zeta_nonlinear.value - sl - sd).abs() < 1e-6 * sl.abs().max(sd));
        let edge = q.values[10];
        assert!(
            (q.max_error - cd * edge * edge / 3.4e5).abs() < 1e-9,
            "{:?}",
            q.parameter
        );
        let expected = if q.parameter == Parameter::TailPosition.name() {
            assert_eq!(q.negative.check.adequate_k, [-3, 3]);
            assert_eq!(q.positive.check.adequate_k, [-5, 5]);
            assert_eq!(q.adequate_range, [q.values[2], q.values[8]]);
            Verdict::ReanalysisRequired
        } else {
            assert_eq!(q.adequate_range, [q.values[0], q.values[10]]);
            Verdict::Adequate
        };
        assert_eq!(q.verdict, expected, "{:?}", q.parameter);
    }
    // Backward on the curved stiffness Δ: ζ = sd − cd·h, errors cd (x − x₀)² − cd·h·(x − x₀)…
    let st = &r.parameters[0];
    assert!((st.positive.zeta.value - (-2.0e5 - 6.0e5 * 0.075)).abs() < 1e-3);
    assert_eq!(st.verdict, Verdict::ReanalysisRequired);
    // … normalised by |M_NL(x₀)| of each sign: 2.05e6 positive, 3.4e5 negative; the error at
    // k' = −k is 6e5·0.075²·(k'² − k') = 3375 (k'² − k').
    let within = |n: f64| {
        (0..=10)
            .take_while(|&k: &i64| 3375.0 * (k * k - k) as f64 / n <= 0.008)
            .last()
            .unwrap()
    };
    assert_eq!(st.positive.check.adequate_k, [-within(2.05e6), 0]);
    assert_eq!(st.negative.check.adequate_k, [-within(3.4e5), 0]);
    assert!((st.adequate_range[0] - st.values[10 - within(3.4e5) as usize]).abs() < 1e-15);
    assert!((st.positive.normaliser - 2.05e6).abs() < 1e-6);
    let rich = st.positive.zeta.richardson.unwrap();
    assert!(
        (rich.extrapolated + 2.0e5).abs() < 1e-3,
        "Richardson removes the O(h) term"
    );
    // Ranking by max error (paper Fig. 26).
    let order: Vec<&str> = r.ranking.iter().map(|e| e.parameter.as_str()).collect();
    use Parameter::*;
    let expected = [
        WingStiffness,
        TailPosition,
        EngineMass,
        WingPosition,
        EnginePositionX,
        EnginePositionY,
    ];
    assert_eq!(order, expected.map(Parameter::name));
    assert_eq!(
        r.ranking.iter().map(|e| e.rank).collect::<Vec<_>>(),
        (1..=6).collect::<Vec<_>>()
    );
    // Peak change over the range: |s_L + s_Δ| x_max + c_Δ x_max² of the nonlinear peak.
    let wp = &r.parameters[1];
    let x = wp.values[10];
    let change = (1.3e5 * x + 1e5 * x * x) / 3.4e5;
    assert!(
        (wp.peak_change - change).abs() < 1e-9,
        "{} vs {change}",
        wp.peak_change
    );
    assert_eq!(r.parameters[0].per_gust.len(), 4);
    let json = serde_json::to_string(&r).unwrap();
    assert!(
        json.contains("nonlinear re-analysis required")
            && json.contains("local sensitivity adequate")
    );
    // Missing or invalid peaks are typed errors.
    peaks.remove(&7);
    assert_eq!(
        evaluate(p, &peaks).unwrap_err(),
        PeaksError::Missing { analysis: 7 }
    );
    peaks.insert(
        7,
        PeakPair {
            max: -1.0,
            min: 1.0,
        },
    );
    assert_eq!(
        evaluate(p, &peaks).unwrap_err(),
        PeaksError::Invalid { analysis: 7 }
    );
}
