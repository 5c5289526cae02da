//! Fault tolerance of the queue under worker crashes (issue 19, deliverable 2): PostgreSQL, an
//! API-only server and three one-thread worker processes, killed with SIGKILL twenty times
//! during one study, each time while it holds a run, and restarted at once under a new name.
//! Every orphaned run is claimed again when its lease expires; none is failed as a run that
//! kills its worker (the losses fall on different runs), the study completes, and every run is
//! stored exactly once.

mod service_support;

use std::time::{Duration, Instant};

use service_support::faults::{
    assert_stored_exactly_once, count_runs, runs_held_by, submit_small_study, worker,
};
use service_support::{Api, fresh_postgres, query_i64, serve};

#[test]
fn twenty_worker_kills_lose_no_run() {
    const KILLS: usize = 20;
    let db = fresh_postgres();
    let (_server, url) = serve(&db, &["--workers", "0"]);
    let api = Api::new(&url, None);
    let (id, total) = submit_small_study(&api);
    let hosts = ["alpha", "beta", "gamma"];
    let mut workers: Vec<_> = hosts.iter().map(|h| worker(&db, h)).collect();

    // Round robin over the workers: kill the next one that holds a run, restart it.
    let mut orphaned = Vec::new();
    let start = Instant::now();
    let mut next = 0;
    while orphaned.len() < KILLS {
        assert!(
            api.ok(&format!("/v1/studies/{id}"))["status"] == "running",
            "the study ended after {} kills; it must outlast {KILLS}",
            orphaned.len()
        );
        assert!(
            start.elapsed() < Duration::from_secs(300),
            "{} kills in 300 s",
            orphaned.len()
        );
        let i = next % workers.len();
        let held = runs_held_by(&db, &workers[i].1);
        if held.is_empty() {
            next += 1;
            std::thread::sleep(Duration::from_millis(20));
            continue;
        }
        let (mut p, name) = std::mem::replace(&mut workers[i], worker(&db, hosts[i]));
        p.child.kill().expect("SIGKILL");
        let _ = p.child.wait();
        // Count the kill only if the run was still in the dead worker's hands.
        orphaned.extend(runs_held_by(&db, &name));
        next += 1;
        std::thread::sleep(Duration::from_millis(300));
    }
    let killing = start.elapsed();
    assert_stored_exactly_once(&api, &db, &id, total);
    // Each orphaned run was claimed again after its lease expired.
    let claims = query_i64(&db, "SELECT CAST(SUM(attempts) AS BIGINT) FROM runs")[0][0];
    assert!(
        claims >= total + KILLS as i64,
        "{claims} claims for {total} runs and {KILLS} orphaned ones"
    );
    assert_eq!(count_runs(&db, "failed"), 0);
    let losses = query_i64(&db, "SELECT COUNT(*), COALESCE(MAX(losses), 0) FROM runs")[0][1];
    eprintln!(
        "{KILLS} kills in {:?}, study complete after {:?}: {claims} claims for {total} runs, \
         longest loss streak {losses}",
        killing,
        start.elapsed()
    );
    api.check_conformance();
}
