//! Bad input and security against the real server (issue 7): malformed JSON, wrong types,
//! unknown fields, invalid model, invalid delta, huge body, unknown ids, another tenant's ids,
//! missing keys, the per-tenant bound on queued work — each a clear 4xx with the error shape of
//! the contract, and nothing stored. On SQLite and PostgreSQL.

mod service_support;

use serde_json::{Value, json};
use service_support::{Api, BIN, create_key, example, fresh_postgres, fresh_sqlite, serve};

fn error_of(v: &Value) -> (&str, Option<&str>) {
    (
        v["error"]["code"].as_str().unwrap_or("<no code>"),
        v["error"]["path"].as_str(),
    )
}

/// Nothing of `api`'s tenant is stored beyond `models` models.
fn assert_nothing_stored(api: &Api, models: i64) {
    assert_eq!(api.ok("/v1/models")["total"], models);
    assert_eq!(api.ok("/v1/studies")["total"], 0);
    assert_eq!(api.ok("/v1/analyses")["total"], 0);
    assert_eq!(api.ok("/v1/runs")["total"], 0);
}

fn bad_input(database_url: &str) {
    // Keys are created before the server starts; the server requires them.
    let alice = create_key(database_url, "alice", Some(50));
    let bob = create_key(database_url, "bob", None);
    let (_server, url) = serve(
        database_url,
        &[
            "--workers",
            "0",
            "--require-keys",
            "--max-body-bytes",
            "1000000",
        ],
    );
    let api = Api::new(&url, Some(&alice));
    let anonymous = Api::new(&url, None);
    let intruder = Api::new(&url, Some(&bob));
    let forged = Api::new(&url, Some("flx_0000_notakey"));

    // Without a valid key: 401.
    let (s, v) = anonymous.get("/v1/models");
    assert_eq!((s, error_of(&v).0), (401, "unauthorized"), "{v}");
    let (s, v) = forged.get("/v1/models");
    assert_eq!((s, error_of(&v).0), (401, "unauthorized"));
    assert_eq!(anonymous.ok("/health")["status"], "ok");

    // Malformed JSON: 400 with the position.
    let (s, v) = api.post_bytes("/v1/models", b"{\"schema\": \"flexloads/stick-model/1\",");
    assert_eq!((s, error_of(&v).0), (400, "malformed_json"), "{v}");
    // Wrong type: 422 naming the path.
    let mut gbj = example("gbj.json");
    gbj["components"][0]["nodes"][0]["position"] = json!("forward");
    let (s, v) = api.post("/v1/models", &gbj);
    assert_eq!(s, 422, "{v}");
    assert_eq!(
        error_of(&v),
        (
            "invalid_document",
            Some("$.components[0].nodes[0].position")
        )
    );
    // Unknown field.
    let mut gbj = example("gbj.json");
    gbj["components"][1]["colour"] = json!("red");
    let (s, v) = api.post("/v1/models", &gbj);
    assert_eq!(s, 422, "{v}");
    assert_eq!(
        error_of(&v),
        ("invalid_document", Some("$.components[1].colour"))
    );
    // A model that parses but is invalid: every issue with its path, code and expectation.
    let mut gbj = example("gbj.json");
    gbj["components"][1]["elements"][0]["section"]["ei1"] = json!(-1.0);
    let (s, v) = api.post("/v1/models", &gbj);
    assert_eq!(s, 422, "{v}");
    assert_eq!(error_of(&v).0, "invalid_model");
    let issue = &v["error"]["issues"][0];
    assert_eq!(issue["path"], "$.components[1].elements[0].section.ei1");
    assert!(issue["expected"].as_str().is_some_and(|e| !e.is_empty()));
    let (s, v) = api.post("/v1/models/validate", &gbj);
    assert_eq!((s, error_of(&v).0), (422, "invalid_model"));
    // Wrong media type, huge body, unknown route and method.
    let (s, v) = {
        let (s, t) = api.raw("POST", "/v1/models", Some(("text/plain", b"{}")));
        (s, serde_json::from_str::<Value>(&t).unwrap_or(Value::Null))
    };
    assert_eq!((s, error_of(&v).0), (415, "unsupported_media_type"));
    let huge = format!("{{\"schema\": \"{}\"}}", "x".repeat(1_200_000));
    let (s, v) = api.post_bytes("/v1/models", huge.as_bytes());
    assert_eq!((s, error_of(&v).0), (413, "body_too_large"), "{v}");
    let (s, v) = api.get("/v1/nothing/here");
    assert_eq!((s, error_of(&v).0), (404, "no_route"));
    let (s, v) = {
        let (s, t) = api.raw("POST", "/v1/runs", Some(("application/json", b"{}")));
        (s, serde_json::from_str::<Value>(&t).unwrap_or(Value::Null))
    };
    assert_eq!((s, error_of(&v).0), (405, "method_not_allowed"));
    // Bad query parameters.
    let (s, v) = api.get("/v1/models?limit=0");
    assert_eq!((s, error_of(&v).0), (400, "invalid_query"));
    let (s, v) = api.get("/v1/studies?status=sleeping");
    assert_eq!((s, error_of(&v).0), (400, "invalid_query"));
    let (s, v) = api.get("/v1/runs?colour=red");
    assert_eq!((s, error_of(&v).0), (400, "invalid_query"));
    assert_nothing_stored(&api, 0);

    // A valid model, then bad studies and analyses on it.
    let (s, model) = api.post("/v1/models", &example("gbj.json"));
    assert_eq!(s, 201);
    let model_id = model["id"].as_str().expect("id").to_string();
    let mut study = example("gbj-paper-study.json");
    study["model"] = json!(model_id);
    // Unknown model id, another tenant's model id: 404 at $.model.
    let mut s1 = study.clone();
    s1["model"] = json!("m_doesnotexist");
    let (s, v) = api.post("/v1/studies", &s1);
    assert_eq!((s, error_of(&v)), (404, ("not_found", Some("$.model"))));
    let (s, v) = intruder.post("/v1/studies", &study);
    assert_eq!(
        (s, error_of(&v)),
        (404, ("not_found", Some("$.model"))),
        "{v}"
    );
    // An invalid delta: removing more engine mass than there is makes the model invalid.
    let mut s2 = study.clone();
    s2["parameters"] = json!([{ "parameter": "engine_mass", "baseline": 0.0, "lower": -2.0, "upper": 0.0, "step": 1.0, "scheme": "backward" }]);
    let (s, v) = api.post("/v1/studies", &s2);
    assert_eq!(s, 422, "{v}");
    assert!(
        v["error"]["path"]
            .as_str()
            .is_some_and(|p| p.starts_with("$.parameters[0]")),
        "{v}"
    );
    // A bound that is not a whole number of steps.
    let mut s3 = study.clone();
    s3["parameters"][0]["step"] = json!(0.07);
    let (s, v) = api.post("/v1/studies", &s3);
    assert_eq!(s, 422, "{v}");
    assert_eq!(error_of(&v).1, Some("$.parameters[0].step"));
    // A negative airspeed and a non-positive time step.
    let mut s4 = study.clone();
    s4["flight"]["airspeed"] = json!(-1.0);
    let (s, v) = api.post("/v1/studies", &s4);
    assert_eq!(
        (s, error_of(&v)),
        (422, ("invalid_value", Some("$.flight.airspeed")))
    );
    let mut a = example("gbj-paper-gust.json");
    a["model"] = json!(model_id);
    a["options"]["step"] = json!(0.0);
    let (s, v) = api.post("/v1/analyses", &a);
    assert_eq!(
        (s, error_of(&v)),
        (422, ("invalid_value", Some("$.options.step")))
    );
    a["options"]["step"] = json!(1e-7);
    let (s, v) = api.post("/v1/analyses", &a);
    assert_eq!(
        (s, error_of(&v)),
        (422, ("too_large", Some("$.options.duration")))
    );
    a["options"]["step"] = json!(0.0025);
    a["kinematics"] = json!("quantum");
    let (s, v) = api.post("/v1/analyses", &a);
    assert_eq!(
        (s, error_of(&v)),
        (422, ("invalid_document", Some("$.kinematics")))
    );
    // A pitch trim variable the model does not have: 422 naming the model's variables.
    a["kinematics"] = json!("both");
    a["trim"] = json!({ "pitch_control": "elevator" });
    let (s, v) = api.post("/v1/analyses", &a);
    assert_eq!(
        (s, error_of(&v)),
        (422, ("invalid_value", Some("$.trim.pitch_control"))),
        "{v}"
    );
    assert!(
        v["error"]["message"]
            .as_str()
            .is_some_and(|m| m.contains("[htp_incidence]") && m.contains("\"elevator\"")),
        "{v}"
    );
    // The per-tenant bound: the paper study's 244 runs exceed alice's 50; nothing is stored.
    let (s, v) = api.post("/v1/studies", &study);
    assert_eq!((s, error_of(&v).0), (429, "quota_exceeded"), "{v}");
    assert_nothing_stored(&api, 1);

    // Unknown ids and another tenant's ids: 404, never another tenant's data.
    for path in [
        "/v1/models/m_nope",
        "/v1/models/m_nope/document",
        "/v1/studies/s_nope",
        "/v1/studies/s_nope/results",
        "/v1/analyses/a_nope",
        "/v1/runs/999999",
        "/v1/runs/notanumber",
    ] {
        let (s, v) = api.get(path);
        assert_eq!((s, error_of(&v).0), (404, "not_found"), "{path}: {v}");
    }
    let (s, _) = intruder.get(&format!("/v1/models/{model_id}"));
    assert_eq!(s, 404);
    let (s, _) = intruder.get(&format!("/v1/models/{model_id}/document"));
    assert_eq!(s, 404);
    assert_eq!(intruder.ok("/v1/models")["total"], 0);
    // A small study alice may queue (no workers run here): bob cannot see or cancel it.
    let mut small = study.clone();
    small["parameters"] = json!([{ "parameter": "engine_mass", "baseline": 0.0, "lower": -0.01, "upper": 0.01, "step": 0.01, "scheme": "central" }]);
    let (s, queued) = api.post("/v1/studies", &small);
    assert_eq!(s, 202, "{queued}");
    let sid = queued["id"].as_str().expect("id").to_string();
    assert_eq!(queued["total_runs"], 12);
    for path in [
        format!("/v1/studies/{sid}"),
        format!("/v1/studies/{sid}/runs"),
        format!("/v1/studies/{sid}/sensitivities"),
    ] {
        let (s, _) = intruder.get(&path);
        assert_eq!(s, 404, "{path}");
    }
    let (s, _) = intruder.post(&format!("/v1/studies/{sid}/cancel"), &json!({}));
    assert_eq!(s, 404);
    assert_eq!(intruder.ok("/v1/runs")["total"], 0);
    assert_eq!(intruder.ok("/v1/studies")["total"], 0);
    // Results of a running study: 409 not_ready. Cancel: the study and its queued runs.
    let (s, v) = api.get(&format!("/v1/studies/{sid}/results"));
    assert_eq!((s, error_of(&v).0), (409, "not_ready"));
    let (s, v) = api.post(&format!("/v1/studies/{sid}/cancel"), &json!({}));
    assert_eq!((s, v["status"].as_str()), (200, Some("cancelled")), "{v}");
    assert_eq!(v["progress"]["cancelled"], 12);
    let (s, v) = api.get(&format!("/v1/studies/{sid}/sensitivities"));
    assert_eq!((s, error_of(&v).0), (409, "no_results"));
    // Date and status filters of the listing.
    // Timestamps are RFC 3339 in UTC; a filter takes the same text or Unix milliseconds.
    let created = queued["created_at"]
        .as_str()
        .expect("created_at is RFC 3339 text");
    assert!(created.ends_with('Z') && created.contains('T'), "{created}");
    assert_eq!(api.ok(&format!("/v1/studies?since={created}"))["total"], 1);
    assert_eq!(api.ok("/v1/studies?since=0")["total"], 1);
    assert_eq!(api.ok(&format!("/v1/studies?until={created}"))["total"], 0);
    let (s, v) = api.get("/v1/studies?since=yesterday");
    assert_eq!((s, error_of(&v).0), (400, "invalid_query"), "{v}");
    assert_eq!(api.ok("/v1/studies?status=cancelled")["total"], 1);
    assert_eq!(api.ok("/v1/studies?status=running")["total"], 0);
    assert_eq!(api.ok("/v1/runs?status=cancelled")["total"], 12);
    // Submitting the cancelled study again queues its runs again.
    let (s, again) = api.post("/v1/studies", &small);
    assert_eq!(s, 202, "{again}");
    assert_eq!(again["progress"]["queued"], 12, "{again}");
    assert_eq!(api.ok("/v1/runs?status=cancelled")["total"], 0);

    for a in [&api, &anonymous, &intruder, &forged] {
        a.check_conformance();
    }
}

#[test]
fn sqlite_bad_input_and_tenants() {
    bad_input(&fresh_sqlite());
}

#[test]
fn postgres_bad_input_and_tenants() {
    bad_input(&fresh_postgres());
}

/// A server bound to a non-loopback address refuses to start without an API key.
#[test]
fn public_bind_requires_keys() {
    let out = std::process::Command::new(BIN)
        .args([
            "serve",
            "--bind",
            "0.0.0.0:0",
            "--workers",
            "0",
            "--database-url",
        ])
        .arg(fresh_sqlite())
        .output()
        .expect("serve");
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("requires API keys"), "{err}");
}
