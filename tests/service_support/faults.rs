//! What the fault tests share: a small study of the GBJ, worker processes with a short lease,
//! signals, and the end check — every run of the study stored exactly once.

use std::time::{Duration, Instant};

use serde_json::json;

use super::{Api, Process, example, query_i64, spawn};

/// The lease of the test workers [s]: short, so that a lost worker's run is claimed again soon.
pub const LEASE_SECONDS: &str = "2";

/// Uploads the GBJ and submits a one-parameter study (7 design points × 2 gusts × 2
/// kinematics = 28 runs); returns the study id and its run count.
pub fn submit_small_study(api: &Api) -> (String, i64) {
    let (s, model) = api.post("/v1/models", &example("gbj.json"));
    assert!(s == 201 || s == 200, "{model}");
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
    (id, total)
}

/// A `flexloads worker` process with one compute thread; its lease owner name.
pub fn worker(database_url: &str, host: &str) -> (Process, String) {
    let p = spawn(
        &[
            "worker",
            "--database-url",
            database_url,
            "--workers",
            "1",
            "--lease-seconds",
            LEASE_SECONDS,
        ],
        &[("HOSTNAME", host)],
        "started",
    );
    let name = p
        .first_line
        .split_whitespace()
        .nth(2)
        .expect("worker name")
        .to_string();
    (p, name)
}

/// Sends SIGTERM to `p`.
pub fn sigterm(p: &Process) {
    let ok = std::process::Command::new("kill")
        .args(["-TERM", &p.child.id().to_string()])
        .status()
        .expect("kill -TERM")
        .success();
    assert!(ok, "SIGTERM delivered");
}

/// Waits up to `limit` for `p` to exit; its exit status, or None if it still runs.
pub fn wait_exit(p: &mut Process, limit: Duration) -> Option<std::process::ExitStatus> {
    let start = Instant::now();
    while start.elapsed() < limit {
        if let Ok(Some(status)) = p.child.try_wait() {
            return Some(status);
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    None
}

/// Ids of the runs `owner` holds (running, its name on the lease).
pub fn runs_held_by(db: &str, owner: &str) -> Vec<i64> {
    query_i64(
        db,
        &format!("SELECT id FROM runs WHERE status = 'running' AND lease_owner = '{owner}'"),
    )
    .into_iter()
    .map(|r| r[0])
    .collect()
}

/// Runs in `status`.
pub fn count_runs(db: &str, status: &str) -> i64 {
    query_i64(
        db,
        &format!("SELECT COUNT(*) FROM runs WHERE status = '{status}'"),
    )[0][0]
}

/// The study is completed and every one of its runs is stored exactly once: one row per unique
/// analysis, each done with a result, each linked once to the study.
pub fn assert_stored_exactly_once(api: &Api, db: &str, study: &str, total: i64) {
    let done = api.wait_study(study, Duration::from_secs(300));
    assert_eq!(done["status"], "completed", "{done}");
    let rows = query_i64(
        db,
        "SELECT COUNT(*), COUNT(DISTINCT run_key), \
         SUM(CASE WHEN status = 'done' AND result IS NOT NULL AND histories IS NOT NULL \
         THEN 1 ELSE 0 END) FROM runs",
    );
    assert_eq!(rows[0], vec![total, total, total], "runs, keys, results");
    let links = query_i64(
        db,
        &format!(
            "SELECT COUNT(*), COUNT(DISTINCT run_id) FROM study_runs WHERE study_id = '{study}'"
        ),
    );
    assert_eq!(links[0], vec![total, total], "study links");
    let sens = api.ok(&format!("/v1/studies/{study}/sensitivities"));
    assert_eq!(sens["parameters"][0]["parameter"], "engine_mass");
}
