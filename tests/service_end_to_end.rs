//! The service end to end (issue 7): the real server on a loopback port, on SQLite and on
//! PostgreSQL; upload the GBJ, submit the paper study (docs/reference-aircraft.md, Table 1), poll
//! to completion, read sensitivities, verdicts and a time history; a single analysis; the
//! dashboard queries; the design-tool client `examples/client.py`; and every response checked
//! against `api/openapi.yaml`.

mod service_support;

use std::time::Duration;

use serde_json::{Value, json};
use service_support::{Api, ROOT, example, fresh_postgres, fresh_sqlite, serve};

fn end_to_end(database_url: &str) {
    let (_server, url) = serve(database_url, &["--workers", "2"]);
    let api = Api::new(&url, None);

    let health = api.ok("/health");
    assert_eq!(health["status"], "ok");

    // Upload the reference aircraft; a second upload returns the same model.
    let gbj = example("gbj.json");
    let (status, model) = api.post("/v1/models", &gbj);
    assert_eq!(status, 201, "{model}");
    let model_id = model["id"].as_str().expect("id").to_string();
    assert!(model["summary"]["counts"]["nodes"].as_u64().unwrap_or(0) > 50);
    let (status, again) = api.post("/v1/models", &gbj);
    assert_eq!(status, 200);
    assert_eq!(again["id"], model["id"]);
    assert_eq!(api.ok("/v1/models")["total"], 1);

    // The paper study, by model id.
    let mut study = example("gbj-paper-study.json");
    study["model"] = json!(model_id);
    let (status, submitted) = api.post("/v1/studies", &study);
    assert_eq!(status, 202, "{submitted}");
    let study_id = submitted["id"].as_str().expect("study id").to_string();
    // 61 design points × 2 gusts × 2 kinematics; the baseline is shared by the six parameters
    // (the CLI's plan of the same file has 244 unique analyses).
    assert_eq!(submitted["total_runs"], 244);
    assert_eq!(submitted["progress"]["total"], 244);

    // A single analysis meanwhile: the paper gust up, linear and nonlinear.
    let mut analysis = example("gbj-paper-gust.json");
    analysis["model"] = json!(model_id);
    let (status, a) = api.post("/v1/analyses", &analysis);
    assert_eq!(status, 202, "{a}");
    let analysis_id = a["id"].as_str().expect("analysis id").to_string();

    // Progress also streams as server-sent events: the first event is the study's state.
    let event = service_support::first_event(&url, &format!("/v1/studies/{study_id}/events"));
    assert!(
        event.contains("event: progress") || event.contains("event: end"),
        "{event}"
    );
    assert!(event.contains(&study_id), "{event}");

    let done = api.wait_study(&study_id, Duration::from_secs(1800));
    assert_eq!(done["status"], "completed", "{done}");
    assert_eq!(done["progress"]["done"], 244);

    let sens = api.ok(&format!("/v1/studies/{study_id}/sensitivities"));
    assert_eq!(sens["station"], "wing_root_right");
    let params = sens["parameters"].as_array().expect("parameters");
    assert_eq!(params.len(), 6);
    for p in params {
        assert!(
            p["positive"]["zeta"]["value"]
                .as_f64()
                .is_some_and(f64::is_finite),
            "{p}"
        );
        assert!(
            p["max_error"]
                .as_f64()
                .is_some_and(|e| e.is_finite() && e >= 0.0)
        );
        let verdict = p["verdict"].as_str().unwrap_or("");
        assert!(
            verdict == "local sensitivity adequate" || verdict == "nonlinear re-analysis required"
        );
    }
    // VALIDATION W5 through the service (seed 003 §IV–VI trends): the wing stiffness ranks first,
    // its prediction error an order of magnitude above every other parameter's; tail position
    // and the engine parameters change the peak by < 1 % and pass; the wing position changes it
    // by about 1.4 %, almost linearly, and passes. Not reproduced: the paper's re-analysis
    // verdict for the wing stiffness at the 0.8 % allowable — its Δ (Nastran SOL 146 against
    // ASWING) carries aerodynamic-model differences that DESIGN §0 removes; the purely
    // geometric Δ of this service errs by about 0.4 % over Î₁₁ = 0.25 … 1. Every verdict must
    // agree with its error and the allowable.
    let ranking = sens["ranking"].as_array().expect("ranking");
    let number = |r: &Value, key: &str| r[key].as_f64().expect("a number");
    assert_eq!(ranking[0]["parameter"], "wing_stiffness");
    for r in &ranking[1..] {
        assert!(
            number(&ranking[0], "max_error") > 10.0 * number(r, "max_error"),
            "{r}"
        );
        assert_eq!(r["verdict"], "local sensitivity adequate", "{r}");
        let change = number(r, "peak_change");
        match r["parameter"].as_str() {
            Some("wing_position") => assert!(change > 0.01 && change < 0.02, "{r}"),
            _ => assert!(change < 0.01, "{r}"),
        }
    }
    for r in ranking {
        let adequate = number(r, "max_error") <= 0.008;
        assert_eq!(
            r["verdict"] == "local sensitivity adequate",
            adequate,
            "verdict against the 0.8 % allowable: {r}"
        );
    }
    let results = api.ok(&format!("/v1/studies/{study_id}/results"));
    assert_eq!(
        results["results"]["design_points"].as_array().map(Vec::len),
        Some(61)
    );

    // A time history of the study's baseline: analysis 0 is the unchanged model, paper gust up,
    // linear; its peak equals the stored peak (float32 storage of the history).
    let runs = api.ok(&format!("/v1/studies/{study_id}/runs"));
    let items = runs["items"].as_array().expect("runs");
    assert_eq!(items.len(), 244);
    assert!(items.iter().all(|r| r["status"] == "done"));
    let run_id = items[0]["run_id"].as_i64().expect("run id");
    let run = api.ok(&format!("/v1/runs/{run_id}"));
    let h = api.ok(&format!(
        "/v1/runs/{run_id}/histories?station=wing_root_right"
    ));
    let bm: Vec<f64> = h["bending_moment"]
        .as_array()
        .expect("bending moment")
        .iter()
        .filter_map(Value::as_f64)
        .collect();
    assert_eq!(bm.len(), h["time"].as_array().map_or(0, Vec::len));
    // The rigid-body states and a tip deflection of the same run, by series group.
    let rb = api.ok(&format!("/v1/runs/{run_id}/histories?station=rigid_body"));
    for q in [
        "plunge",
        "plunge_rate",
        "pitch",
        "pitch_rate",
        "roll",
        "yaw",
    ] {
        assert_eq!(rb[q].as_array().map(Vec::len), Some(bm.len()), "{q}");
    }
    let tip = api.ok(&format!(
        "/v1/runs/{run_id}/histories?station=wing_right_tip"
    ));
    let deflection = tip["deflection"].as_array().expect("tip deflection");
    assert!(
        deflection[0].as_f64().is_some_and(|d| d > 0.1),
        "1-g tip up"
    );
    // The wing's downwash at the tail: positive (the wing lifts) from the trimmed value on.
    let dw = api.ok(&format!(
        "/v1/runs/{run_id}/histories?station=tail_downwash"
    ));
    let epsilon = dw["epsilon"].as_array().expect("tail downwash");
    assert_eq!(epsilon.len(), bm.len());
    assert!(
        epsilon[0].as_f64().is_some_and(|e| e > 0.0 && e < 0.1),
        "trimmed downwash {:?}",
        epsilon[0]
    );
    // … and the stored tip peaks are those of that history.
    let tip_peak = &run["result"]["tips"][0];
    assert_eq!(tip_peak["tip"], "wing_right_tip");
    let deflection_max = deflection
        .iter()
        .filter_map(Value::as_f64)
        .fold(f64::MIN, f64::max);
    let stored_tip = tip_peak["max"].as_f64().expect("tip max");
    assert!(
        ((deflection_max - stored_tip) / stored_tip).abs() < 1e-6,
        "{deflection_max} vs {stored_tip}"
    );
    let stored_max = run["result"]["stations"][0]["max"].as_f64().expect("max");
    let history_max = bm.iter().cloned().fold(f64::MIN, f64::max);
    assert!(
        ((history_max - stored_max) / stored_max).abs() < 1e-6,
        "{history_max} vs {stored_max}"
    );

    // The single analysis: both runs done, Δ reported, histories of both kinematics.
    let a = loop {
        let a = api.ok(&format!("/v1/analyses/{analysis_id}"));
        if a["status"] != "queued" && a["status"] != "running" {
            break a;
        }
        std::thread::sleep(Duration::from_millis(300));
    };
    assert_eq!(a["status"], "done", "{a}");
    let inc = &a["nonlinear_increment"][0];
    assert_eq!(inc["station"], "wing_root_right");
    assert!(
        inc["max"]
            .as_f64()
            .is_some_and(|d| d.abs() < 0.05 * stored_max.abs())
    );
    let h = api.ok(&format!(
        "/v1/analyses/{analysis_id}/histories?station=wing_root_right"
    ));
    assert_eq!(h["runs"].as_array().map(Vec::len), Some(2));
    let (status, _) = api.get(&format!(
        "/v1/analyses/{analysis_id}/histories?station=nowhere"
    ));
    assert_eq!(status, 404);

    // Dashboard queries.
    let listed = api.ok("/v1/studies?status=completed&parameter=wing_stiffness");
    assert_eq!(listed["total"], 1);
    assert_eq!(
        api.ok("/v1/studies?parameter=no_such_parameter")["total"],
        0
    );
    assert_eq!(
        api.ok(&format!("/v1/studies?model_id={model_id}&limit=1"))["items"]
            .as_array()
            .map(Vec::len),
        Some(1)
    );
    assert!(
        api.ok("/v1/runs?status=done&limit=5")["total"]
            .as_i64()
            .unwrap_or(0)
            >= 244
    );
    let agg = api.ok("/v1/aggregates/ranking");
    assert_eq!(agg["studies"], 1);
    assert_eq!(agg["items"][0]["parameter"], "wing_stiffness");
    assert_eq!(api.ok("/v1/analyses")["total"], 1);
    let (s, metrics) = api.raw("GET", "/metrics", None);
    assert_eq!(s, 200);
    assert!(
        metrics.contains("flexloads_runs{status=\"done\"}"),
        "{metrics}"
    );
    assert!(metrics.contains("flexloads_worker_runs_completed_total"));
    let (s, yaml) = api.raw("GET", "/v1/openapi.yaml", None);
    assert_eq!(s, 200);
    assert!(yaml.starts_with("openapi: 3.1"));

    // The same study again shares every run: it completes without computing.
    let (status, again) = api.post("/v1/studies", &study);
    assert_eq!(status, 202);
    assert_eq!(again["shared_runs"].as_i64(), Some(20 + 244));
    let again = api.wait_study(again["id"].as_str().expect("id"), Duration::from_secs(60));
    assert_eq!(again["status"], "completed");

    // The design-tool client against the same server (its runs are shared too).
    let out = std::process::Command::new("python3")
        .arg(format!("{ROOT}/examples/client.py"))
        .args(["--url", &url, "--poll", "0.5"])
        .arg("--model")
        .arg(format!("{ROOT}/examples/gbj.json"))
        .arg("--study")
        .arg(format!("{ROOT}/examples/gbj-paper-study.json"))
        .output()
        .expect("python3 runs examples/client.py");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "client failed: {stdout}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(stdout.contains("already stored"), "{stdout}");
    for name in [
        "wing_stiffness",
        "wing_position",
        "tail_position",
        "engine_position_x",
        "engine_position_y",
        "engine_mass",
    ] {
        assert!(
            stdout.lines().any(|l| l.starts_with(name)),
            "{name} missing from\n{stdout}"
        );
    }
    assert!(stdout.contains("local sensitivity adequate"), "{stdout}");

    let checked = api.check_conformance();
    assert!(checked > 25, "{checked} exchanges checked");
}

#[test]
fn sqlite_paper_study_end_to_end() {
    end_to_end(&fresh_sqlite());
}

#[test]
fn postgres_paper_study_end_to_end() {
    end_to_end(&fresh_postgres());
}
