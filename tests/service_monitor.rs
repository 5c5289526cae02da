//! A study's monitored quantities and pitch trim variable through the real server (issue 16,
//! deliverables 2 and 5): the API accepts `monitor` and `trim`, its sensitivities for every
//! quantity are those the CLI's runner computes in process from the same definition, and its
//! results and run results echo the model's content hash, the request's hash and the code
//! version, as `flexloads run` does for the same analysis.

mod service_support;

use std::process::Command;
use std::time::Duration;

use flexloads::jobs::{
    CanonicalModel, plan_study, read_study, run_study, study_provenance, study_results,
};
use flexloads::model::StickModel;
use serde_json::{Value, json};
use service_support::{Api, BIN, ROOT, example, fresh_sqlite, serve};

/// Three wing stiffnesses, one gust, a coarse step and a short run; three monitored quantities.
fn definition(model: Value) -> Value {
    json!({
        "schema": "flexloads/study/1",
        "model": model,
        "parameters": [{ "parameter": "wing_stiffness", "baseline": 1.0, "lower": 0.85,
                         "upper": 1.0, "step": 0.075, "scheme": "backward" }],
        "flight": { "density": 1.225, "airspeed": 140.0, "load_factor": 1.0 },
        "trim": { "pitch_control": "htp_incidence" },
        "gusts": [{ "u_ds": 24.05, "gradient": 15.24, "direction": "vertical", "sign": "up",
                    "front_x": -10.0 }],
        "monitor": [
            { "station": "wing_root_right", "quantity": "bending_moment" },
            { "station": "wing_root_left", "quantity": "torsion" },
            { "tip": "htp_right_tip", "quantity": "tip_deflection" }
        ],
        "options": { "step": 0.005, "duration": 0.6, "spectral_radius": 0.9,
                     "damping_ratio": 0.02, "vlm_correction": true }
    })
}

fn number(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

#[test]
fn monitored_quantities_and_trim_through_the_api_equal_the_cli_runner() {
    let (_server, url) = serve(&fresh_sqlite(), &["--workers", "2"]);
    let api = Api::new(&url, None);
    let (status, model) = api.post("/v1/models", &example("gbj.json"));
    assert_eq!(status, 201, "{model}");
    let model_id = model["id"].as_str().expect("id").to_string();

    let (status, submitted) = api.post("/v1/studies", &definition(json!(model_id)));
    assert_eq!(status, 202, "{submitted}");
    let id = submitted["id"].as_str().expect("study id").to_string();
    let done = api.wait_study(&id, Duration::from_secs(1200));
    assert_eq!(done["status"], "completed", "{done}");
    let results = api.ok(&format!("/v1/studies/{id}/results"));
    let sens = api.ok(&format!("/v1/studies/{id}/sensitivities"));

    // The same definition with the model inline, planned and run in process.
    let inline = definition(example("gbj.json")).to_string();
    let study = read_study(inline.as_bytes()).expect("reads");
    let baseline = StickModel::from_json_str(&example("gbj.json").to_string())
        .and_then(StickModel::validate)
        .expect("GBJ validates");
    let planned = plan_study(&study, baseline.model()).expect("plans");
    let local = study_results(&planned, &run_study(&planned, 2, |_, _| {})).expect("runs");
    let local = serde_json::to_value(&local).expect("serialises");

    let r = &results["results"];
    assert_eq!(r["monitor"]["station"], "wing_root_right");
    assert_eq!(r["monitor"]["unit"], "N·m");
    let further = r["further_monitors"].as_array().expect("further monitors");
    assert_eq!(further.len(), 2);
    assert_eq!(further[0]["monitor"]["quantity"], "torsion");
    assert_eq!(further[1]["monitor"]["tip"], "htp_right_tip");
    assert_eq!(further[1]["monitor"]["unit"], "m");
    // Every ζ, error and verdict of every quantity: the stored results are the in-process ones
    // (the numbers pass through the runs' JSON, which round-trips doubles exactly).
    for (api_q, local_q) in std::iter::once((r, &local)).chain(
        further
            .iter()
            .zip(local["further_monitors"].as_array().expect("local")),
    ) {
        assert_eq!(api_q["monitor"], local_q["monitor"]);
        assert_eq!(api_q["design_points"], local_q["design_points"]);
        assert_eq!(api_q["parameters"], local_q["parameters"]);
        assert_eq!(api_q["ranking"], local_q["ranking"]);
    }
    assert_eq!(sens["monitor"], r["monitor"]);
    assert_eq!(
        sens["further_monitors"][0]["ranking"],
        further[0]["ranking"]
    );
    assert_eq!(
        sens["units"]["parameters[].positive.zeta.value"],
        "N·m/(parameters[].unit)"
    );
    // The tip's ζ is about metres: far below the bending moment's N·m.
    let zeta = |q: &Value| number(&q["parameters"][0]["positive"]["zeta"]["value"]);
    assert!(
        zeta(&further[1]).abs() < 1e-3 * zeta(r).abs(),
        "{}",
        zeta(&further[1])
    );

    // Provenance: the stored model's content hash, the definition's hash with the model by
    // hash, the same from the CLI's path.
    let hash = model["content_hash"].as_str().expect("content hash");
    assert_eq!(
        hash,
        CanonicalModel::of(baseline.model()).expect("encodes").hash
    );
    assert_eq!(r["inputs"]["model_hash"], hash);
    assert_eq!(
        r["inputs"]["request_hash"],
        study_provenance(&study, hash)
            .expect("encodes")
            .request_hash
            .as_str()
    );
    assert!(
        r["inputs"]["code_version"]
            .as_str()
            .is_some_and(|v| v.starts_with(env!("CARGO_PKG_VERSION"))),
        "{}",
        r["inputs"]
    );

    // A run of the study echoes its run key, and `flexloads run` of the same analysis gives
    // the same hashes and peaks.
    let runs = api.ok(&format!("/v1/studies/{id}/runs"));
    let run_id = runs["items"][0]["run_id"].as_i64().expect("run id");
    let run = api.ok(&format!("/v1/runs/{run_id}"));
    let stored = &run["result"];
    assert_eq!(stored["inputs"]["model_hash"], run["model_hash"]);
    assert_eq!(stored["units"]["stations[].torsion.max"], "N·m");
    let request = planned.request(0);
    let dir = std::env::temp_dir().join(format!("flexloads-monitor-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let file = dir.join("analysis.json");
    std::fs::write(&file, serde_json::to_string(&request).expect("request")).expect("write");
    let out = Command::new(BIN)
        .arg("run")
        .arg(&file)
        .current_dir(ROOT)
        .output()
        .expect("runs flexloads");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let cli: Value = serde_json::from_slice(&out.stdout).expect("JSON");
    let cli_run = &cli["runs"][0];
    assert_eq!(
        cli_run["inputs"]["request_hash"],
        stored["inputs"]["request_hash"]
    );
    assert_eq!(
        cli_run["inputs"]["model_hash"],
        stored["inputs"]["model_hash"]
    );
    assert_eq!(cli_run["stations"], stored["stations"]);
    assert_eq!(cli["inputs"]["model_hash"], stored["inputs"]["model_hash"]);
    let _ = std::fs::remove_dir_all(&dir);

    let checked = api.check_conformance();
    assert!(checked > 5, "{checked} exchanges checked");
}
