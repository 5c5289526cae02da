//! What a study monitors (issue 16, deliverable 2) and how results state their numbers
//! (deliverable 5): a GBJ study of the wing-root bending moment, torsion and the wing tip
//! deflection against the default study and against the analyses run one by one; the names a
//! monitor may use; the study's pitch trim variable; times on the step grid, the noise floor
//! and the inputs' hashes of a result.

use flexloads::analysis::{
    AnalysisRequest, GustResponse, KinematicsChoice, NOISE_FLOOR_RELATIVE, Quantity, run_analysis,
};
use flexloads::jobs::{run_study, study_results};
use flexloads::model::StickModel;
use flexloads::reference::gbj;
use flexloads::structure::Kinematics;
use flexloads::study::{StudyDefinition, StudyError, StudyPlan, StudyResults, plan};
use serde_json::{Value, json};

/// A small GBJ study: the wing stiffness at three values, one gust, a coarse step, a short run;
/// `extra` adds fields (`monitor`, `trim`).
fn study(extra: Value) -> StudyDefinition {
    let mut doc = json!({
        "schema": "flexloads/study/1",
        "model": "gbj.json",
        "parameters": [{ "parameter": "wing_stiffness", "baseline": 1.0, "lower": 0.85,
                         "upper": 1.0, "step": 0.075, "scheme": "backward" }],
        "flight": { "density": 1.225, "airspeed": 140.0, "load_factor": 1.0 },
        "gusts": [{ "u_ds": 24.05, "gradient": 15.24, "direction": "vertical", "sign": "up",
                    "front_x": -10.0 }],
        "options": { "step": 0.005, "duration": 0.8, "spectral_radius": 0.9,
                     "damping_ratio": 0.02, "vlm_correction": true }
    });
    if let (Some(d), Some(e)) = (doc.as_object_mut(), extra.as_object()) {
        d.extend(e.clone());
    }
    StudyDefinition::from_json(&doc.to_string()).unwrap_or_else(|e| panic!("{}: {e}", e.path()))
}

fn model() -> StickModel {
    gbj(2).validate().expect("GBJ validates").model().clone()
}

fn run(planned: &StudyPlan) -> StudyResults {
    let done = run_study(planned, 2, |_, _| {});
    study_results(planned, &done).unwrap_or_else(|e| panic!("study: {e}"))
}

/// Largest and smallest value of a history.
fn extremes(values: &[f64]) -> (f64, f64) {
    values
        .iter()
        .fold((f64::MIN, f64::MAX), |(hi, lo), &v| (hi.max(v), lo.min(v)))
}

fn close(a: f64, b: f64, what: &str) {
    eprintln!(
        "{what}: study {a:e}, analysis {b:e}, difference {:e}",
        a - b
    );
    assert!(
        (a - b).abs() <= 1e-9 * b.abs().max(1e-30),
        "{what}: study {a:e}, analysis {b:e}"
    );
}

/// Monitoring the wing-root bending moment, its torsion and the right wing tip's deflection
/// (with the pitch trim variable named, GBJ's only one): the bending results are the default
/// study's bit for bit (the same runs, the same key but for the named trim); the torsion and
/// tip peaks of every design point are the extremes of the histories that `run_analysis` gives
/// for the same request, read off its time series rather than through the result's peaks.
#[test]
fn bending_torsion_and_tip_deflection_are_monitored_each_with_its_own_results() {
    let m = model();
    let default = plan(&study(json!({})), &m).expect("plans");
    assert_eq!(default.monitors.len(), 1);
    assert_eq!(
        default.monitors[0].station.as_deref(),
        Some("wing_root_right")
    );
    assert_eq!(default.monitors[0].quantity, Quantity::BendingMoment);
    let monitored = plan(
        &study(json!({
            "trim": { "pitch_control": "htp_incidence" },
            "monitor": [
                { "station": "wing_root_right", "quantity": "bending_moment" },
                { "station": "wing_root_right", "quantity": "torsion" },
                { "tip": "wing_right_tip", "quantity": "tip_deflection" }
            ]
        })),
        &m,
    )
    .expect("plans");
    // Naming the trim variable is part of what identifies an analysis.
    assert_ne!(default.analyses[0].key, monitored.analyses[0].key);
    assert_eq!(
        monitored.request(0).trim.pitch_control.as_deref(),
        Some("htp_incidence")
    );

    let base = run(&default);
    let r = run(&monitored);
    assert_eq!(r.design_points, base.design_points, "bending peaks");
    assert_eq!(r.parameters, base.parameters, "bending sensitivities");
    assert_eq!(r.ranking, base.ranking);
    assert_eq!(r.further_monitors.len(), 2);
    assert_eq!(r.further_monitors[0].monitor.unit, "N·m");
    assert_eq!(r.further_monitors[1].monitor.unit, "m");
    assert_eq!(r.units["design_points[].positive.nonlinear"], "N·m");
    assert_eq!(
        r.units["further_monitors[1].design_points[].positive.nonlinear"],
        "m"
    );

    for a in 0..monitored.analyses.len() {
        let planned = &monitored.analyses[a];
        let dp = planned.design_point;
        let design = monitored.models[dp].clone().validate().expect("valid");
        let request: AnalysisRequest = monitored.request(a);
        assert!(matches!(
            request.kinematics,
            KinematicsChoice::Linear | KinematicsChoice::Nonlinear
        ));
        let (_, histories) = run_analysis(&request, &design).expect("analysis runs");
        let h: &GustResponse = &histories[0];
        let torsion = &h
            .stations
            .iter()
            .find(|s| s.name == "wing_root_right")
            .expect("station")
            .torsion;
        let tip = &h
            .tips
            .iter()
            .find(|t| t.name == "wing_right_tip")
            .expect("tip")
            .deflection;
        for (q, series) in [(0, torsion), (1, tip)] {
            let (hi, lo) = extremes(series);
            let peaks = &r.further_monitors[q].design_points[dp].gusts[0];
            let pair = match planned.kinematics {
                Kinematics::Linear => peaks.linear,
                Kinematics::Nonlinear => peaks.nonlinear,
            };
            close(pair.max, hi, &format!("analysis {a} monitor {q} max"));
            close(pair.min, lo, &format!("analysis {a} monitor {q} min"));
        }
    }
    // The torsion and tip sensitivities are finite and differ from the bending ones.
    for f in &r.further_monitors {
        let zeta = f.parameters[0].positive.zeta.value;
        assert!(zeta.is_finite(), "{}", f.monitor.label());
        assert_ne!(zeta, r.parameters[0].positive.zeta.value);
    }
}

fn issues(e: StudyError) -> Vec<(String, String, String)> {
    e.issues()
        .into_iter()
        .map(|i| (i.path, i.code.to_string(), i.expected))
        .collect()
}

/// Unknown names are refused at their JSON path with the names the model has; a quantity
/// given the wrong kind of location is refused before the model is read.
#[test]
fn monitor_names_and_trim_variable_are_checked_against_the_model() {
    let m = model();
    let e = plan(
        &study(json!({
            "trim": { "pitch_control": "elevator" },
            "monitor": [
                { "station": "wing_root_right", "quantity": "shear" },
                { "station": "WR01", "quantity": "bending_moment" },
                { "tip": "wing_tip", "quantity": "tip_deflection" }
            ]
        })),
        &m,
    )
    .expect_err("refused");
    let found = issues(e);
    assert_eq!(found.len(), 3, "{found:?}");
    assert_eq!(found[0].0, "$.trim.pitch_control");
    assert_eq!(found[0].1, "unknown_control_variable");
    assert!(found[0].2.contains("htp_incidence"), "{found:?}");
    assert_eq!(found[1].0, "$.monitor[1].station");
    assert_eq!(found[1].1, "unknown_station");
    assert!(found[1].2.contains("wing_root_right") && found[1].2.contains("vtp_root"));
    assert_eq!(found[2].0, "$.monitor[2].tip");
    assert_eq!(found[2].1, "unknown_tip");
    assert!(
        found[2].2.contains("wing_right_tip") && found[2].2.contains("htp_left_tip"),
        "{found:?}"
    );

    let wrong = study(json!({
        "monitor": [
            { "tip": "wing_right_tip", "quantity": "torsion" },
            { "station": "vtp_root", "quantity": "bending_moment" },
            { "station": "vtp_root", "quantity": "bending_moment" }
        ]
    }));
    let paths: Vec<String> = wrong.issues().into_iter().map(|i| i.path).collect();
    assert_eq!(
        paths,
        ["$.monitor[0].station", "$.monitor[0].tip", "$.monitor[2]"]
    );
    let empty = study(json!({ "monitor": [] }));
    assert_eq!(empty.issues()[0].path, "$.monitor");
}

/// Times of a result are multiples of the step as decimals (n/200 for h = 0.005 s is the
/// double nearest to n·0.005); a fin-root load under a symmetric gust, round-off of the order
/// of 1e-13 of the wing root's, is reported as zero below the stated floor, 1e-8 of the
/// largest moment of the run; the wing root's values are the histories' own.
#[test]
fn result_times_lie_on_the_step_grid_and_round_off_loads_read_zero() {
    let m = model();
    let planned = plan(&study(json!({})), &m).expect("plans");
    let design = planned.models[0].clone().validate().expect("valid");
    let mut request = planned.request(0);
    request.kinematics = KinematicsChoice::Both;
    let (result, histories) = run_analysis(&request, &design).expect("runs");
    assert_eq!(result.units["nonlinear_increment[].max"], "N·m");
    for (run, h) in result.runs.iter().zip(&histories) {
        for (i, t) in h.times.iter().enumerate() {
            assert_eq!(*t, i as f64 / 200.0, "time {i}");
        }
        let largest = h
            .stations
            .iter()
            .flat_map(|s| [&s.bending_moment, &s.in_plane_moment, &s.torsion])
            .flat_map(|v| v.iter())
            .fold(0.0_f64, |a, v| a.max(v.abs()));
        let floor = run.noise_floor.moment;
        assert_eq!(floor, NOISE_FLOOR_RELATIVE * largest);
        let fin = h
            .stations
            .iter()
            .find(|s| s.name == "vtp_root")
            .expect("fin");
        let (hi, lo) = extremes(&fin.bending_moment);
        assert!(
            hi.abs() < floor && lo.abs() < floor,
            "{hi:e} {lo:e} {floor:e}"
        );
        let reported = run
            .stations
            .iter()
            .find(|s| s.station == "vtp_root")
            .expect("fin");
        assert_eq!(
            (reported.one_g, reported.max, reported.min),
            (0.0, 0.0, 0.0)
        );
        let root = h
            .stations
            .iter()
            .find(|s| s.name == "wing_root_right")
            .expect("root");
        let (hi, lo) = extremes(&root.bending_moment);
        let reported = run
            .stations
            .iter()
            .find(|s| s.station == "wing_root_right")
            .expect("root");
        assert_eq!((reported.max, reported.min), (hi, lo));
        let t = reported.max_time;
        assert_eq!(t, (t * 200.0).round() / 200.0);
        assert_eq!(run.units["stations[].max"], "N·m");
        assert_eq!(run.units["stations[].shear.max"], "N");
        assert_eq!(run.units["tips[].max_time"], "s");
    }
}
