//! Fault tolerance of the queue (issue 7): PostgreSQL, an API-only server and two worker
//! processes; one worker is killed with SIGKILL while it holds a run. Its lease expires, the run
//! is claimed again, the study completes, and every run is stored exactly once.

mod service_support;

use std::time::{Duration, Instant};

use serde_json::json;
use service_support::{Api, example, fresh_postgres, query_i64, serve, spawn};

#[test]
fn killed_worker_loses_no_run() {
    let db = fresh_postgres();
    let (_server, url) = serve(&db, &["--workers", "0"]);
    let api = Api::new(&url, None);
    let worker = |name: &str| {
        spawn(
            &[
                "worker",
                "--database-url",
                &db,
                "--workers",
                "1",
                "--lease-seconds",
                "2",
            ],
            &[("HOSTNAME", name)],
            "started",
        )
    };
    let mut doomed = worker("doomed");
    let _survivor = worker("survivor");
    let doomed_name = doomed
        .first_line
        .split_whitespace()
        .nth(2)
        .expect("worker name")
        .to_string();
    assert!(doomed_name.starts_with("doomed-"), "{doomed_name}");

    let (s, model) = api.post("/v1/models", &example("gbj.json"));
    assert_eq!(s, 201);
    let mut study = example("gbj-paper-study.json");
    study["model"] = model["id"].clone();
    study["parameters"] = json!([
        { "parameter": "engine_mass", "baseline": 0.0, "lower": -0.03, "upper": 0.03, "step": 0.01, "scheme": "central" }
    ]);
    let (s, submitted) = api.post("/v1/studies", &study);
    assert_eq!(s, 202, "{submitted}");
    let id = submitted["id"].as_str().expect("id").to_string();
    let total = submitted["total_runs"].as_i64().expect("total");
    assert_eq!(total, 28);

    // Kill the doomed worker while it holds a run, after a few runs have completed.
    let held = format!(
        "SELECT COUNT(*) FROM runs WHERE status = 'running' AND lease_owner = '{doomed_name}'"
    );
    let start = Instant::now();
    loop {
        let done = query_i64(&db, "SELECT COUNT(*) FROM runs WHERE status = 'done'")[0][0];
        if done >= 4 && query_i64(&db, &held)[0][0] == 1 {
            break;
        }
        assert!(
            start.elapsed() < Duration::from_secs(600),
            "the doomed worker never held a run"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
    doomed.child.kill().expect("SIGKILL");
    let _ = doomed.child.wait();
    let orphaned = query_i64(
        &db,
        &format!("SELECT id FROM runs WHERE status = 'running' AND lease_owner = '{doomed_name}'"),
    );
    assert_eq!(orphaned.len(), 1, "the killed worker held one run");
    let orphan = orphaned[0][0];

    let done = api.wait_study(&id, Duration::from_secs(900));
    assert_eq!(done["status"], "completed", "{done}");
    // Every run exactly once: one row per unique analysis, each done with one result, the
    // orphaned run claimed a second time by the survivor.
    let rows = query_i64(
        &db,
        "SELECT COUNT(*), COUNT(DISTINCT run_key), \
         SUM(CASE WHEN status = 'done' AND result IS NOT NULL THEN 1 ELSE 0 END) FROM runs",
    );
    assert_eq!(rows[0], vec![total, total, total]);
    let attempts = query_i64(
        &db,
        &format!("SELECT attempts FROM runs WHERE id = {orphan}"),
    );
    assert_eq!(
        attempts[0][0], 2,
        "the orphaned run was claimed again after its lease expired"
    );
    let links = query_i64(
        &db,
        &format!("SELECT COUNT(*) FROM study_runs WHERE study_id = '{id}'"),
    );
    assert_eq!(links[0][0], total);
    let sens = api.ok(&format!("/v1/studies/{id}/sensitivities"));
    assert_eq!(sens["parameters"][0]["parameter"], "engine_mass");
    api.check_conformance();
}
