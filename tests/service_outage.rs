//! Database outages (issue 19, B, H and deliverable 2), PostgreSQL through a TCP proxy the test
//! cuts and restores (the machine's server is never stopped). During the outage requests and
//! `/health` answer 503 `store_unavailable` within the pool's acquire timeout; after it the
//! study completes with every run stored exactly once — no run stays `running` under a lease its
//! worker keeps renewing without executing it.

mod service_support;

use std::time::{Duration, Instant};

use service_support::faults::{
    LEASE_SECONDS, assert_stored_exactly_once, count_runs, runs_held_by, submit_small_study, worker,
};
use service_support::proxy::Proxy;
use service_support::{Api, fresh_postgres, query_i64, serve};

/// Length of the outage: the 60 s database stop of the acceptance. It exceeds every
/// timeout that decides what a worker does with the run in hand — the pool's acquire timeout
/// (3 s), the test lease (2 s, renewed every 0.67 s) and the default 30-s lease — so each lease
/// held at the cut expires and each result write during it fails.
const OUTAGE: Duration = Duration::from_secs(60);

#[test]
fn database_outage_longer_than_the_lease() {
    let db = fresh_postgres();
    let proxy = Proxy::start("127.0.0.1:5432".parse().expect("address"));
    let (_server, url) = serve(
        &proxy.url(&db),
        &["--workers", "2", "--lease-seconds", LEASE_SECONDS],
    );
    let api = Api::new(&url, None);
    let (id, total) = submit_small_study(&api);
    let start = Instant::now();
    while count_runs(&db, "done") < 2 || count_runs(&db, "running") == 0 {
        assert!(start.elapsed() < Duration::from_secs(300), "no progress");
        std::thread::sleep(Duration::from_millis(20));
    }

    proxy.cut();
    let cut = Instant::now();
    let (s, health) = api.get("/health");
    let health_wait = cut.elapsed();
    assert_eq!(s, 503, "{health}");
    assert_eq!(health["error"]["code"], "store_unavailable");
    assert!(
        health_wait < Duration::from_secs(2),
        "/health took {health_wait:?}"
    );
    let t = Instant::now();
    let (s, body) = api.get(&format!("/v1/studies/{id}"));
    let waited = t.elapsed();
    assert_eq!(s, 503, "{body}");
    assert_eq!(body["error"]["code"], "store_unavailable");
    assert!(waited < Duration::from_secs(5), "a request took {waited:?}");
    eprintln!(
        "outage: /health 503 after {health_wait:?}, GET /v1/studies/{{id}} 503 after {waited:?}"
    );
    // Throughout the outage the service keeps failing fast: no request piles up behind the pool.
    let mut slowest = health_wait;
    while cut.elapsed() + Duration::from_secs(5) < OUTAGE {
        std::thread::sleep(Duration::from_secs(5));
        let t = Instant::now();
        let (s, health) = api.get("/health");
        assert_eq!(s, 503, "{health}");
        slowest = slowest.max(t.elapsed());
    }
    assert!(slowest < Duration::from_secs(2), "/health took {slowest:?}");
    std::thread::sleep(OUTAGE.saturating_sub(cut.elapsed()));
    proxy.restore();

    let restored = Instant::now();
    assert_stored_exactly_once(&api, &db, &id, total);
    assert_eq!(count_runs(&db, "failed"), 0);
    assert_eq!(api.ok("/health")["status"], "ok");
    eprintln!(
        "outage of {OUTAGE:?} (/health 503 within {slowest:?} throughout): study complete {:?} \
         after the restore, {} claims for {total} runs",
        restored.elapsed(),
        query_i64(&db, "SELECT CAST(SUM(attempts) AS BIGINT) FROM runs")[0][0]
    );
    api.check_conformance();
}

/// A run whose lease names a worker that is not executing it (it gave the run up when its
/// result write failed) must expire: the worker's heartbeat renews only the runs in hand.
#[test]
fn heartbeat_renews_only_the_runs_in_hand() {
    let db = fresh_postgres();
    let (_server, url) = serve(&db, &["--workers", "0"]);
    let api = Api::new(&url, None);
    let (_w, name) = worker(&db, "renewer");
    let (id, total) = submit_small_study(&api);
    let given_up = query_i64(
        &db,
        &format!(
            "UPDATE runs SET status = 'running', lease_owner = '{name}', \
             lease_token = 'a-token-the-worker-no-longer-holds', attempts = 1, \
             lease_expires_at = CAST(EXTRACT(EPOCH FROM now()) * 1000 AS BIGINT) + 2000 \
             WHERE id = (SELECT MAX(id) FROM runs) AND status = 'queued' RETURNING id"
        ),
    );
    assert_eq!(given_up.len(), 1, "the last run was still queued");
    let given_up = given_up[0][0];
    let start = Instant::now();
    while count_runs(&db, "done") < total - 1 {
        assert!(start.elapsed() < Duration::from_secs(300), "runs stalled");
        std::thread::sleep(Duration::from_millis(100));
    }
    // The others are done; the given-up run's lease (2 s) is not renewed, so it is claimed
    // again and computed.
    let start = Instant::now();
    while count_runs(&db, "done") < total {
        assert!(
            start.elapsed() < Duration::from_secs(20),
            "run {given_up} is still {:?} under a lease its worker keeps renewing",
            runs_held_by(&db, &name)
        );
        std::thread::sleep(Duration::from_millis(100));
    }
    assert_stored_exactly_once(&api, &db, &id, total);
}
