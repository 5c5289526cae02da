//! Restarts of the API server (issue 19, D and deliverable 2), PostgreSQL: a server computing a
//! study with two clients following its event stream gets SIGTERM — it ends the streams, stops
//! claiming, finishes or releases the run in hand and exits within a bounded time; a second
//! server is then killed with SIGKILL mid-study; a third one completes the study, every run
//! stored exactly once.

mod service_support;

use std::io::{Read, Write};
use std::net::TcpStream;
use std::time::{Duration, Instant};

use service_support::faults::{
    LEASE_SECONDS, assert_stored_exactly_once, count_runs, sigterm, submit_small_study, wait_exit,
};
use service_support::{Api, fresh_postgres, query_i64, serve};

/// An open `GET /v1/studies/{id}/events` whose first event has arrived.
fn follow_events(base: &str, study: &str) -> TcpStream {
    let addr = base.trim_start_matches("http://");
    let mut s = TcpStream::connect(addr).expect("connect");
    s.set_read_timeout(Some(Duration::from_secs(10)))
        .expect("timeout");
    write!(
        s,
        "GET /v1/studies/{study}/events HTTP/1.1\r\nHost: {addr}\r\nAccept: text/event-stream\r\n\r\n"
    )
    .expect("write");
    let mut got = Vec::new();
    let mut buf = [0u8; 4096];
    while !String::from_utf8_lossy(&got).contains("event: progress") {
        let n = s.read(&mut buf).expect("first event");
        assert!(n > 0, "the stream ended before its first event");
        got.extend_from_slice(&buf[..n]);
    }
    s
}

/// Reads `s` to its end; true if it ended (EOF or reset) within `limit`.
fn ends_within(s: &mut TcpStream, limit: Duration) -> bool {
    s.set_read_timeout(Some(limit)).expect("timeout");
    let mut buf = [0u8; 4096];
    loop {
        match s.read(&mut buf) {
            Ok(0) => return true,
            Ok(_) => {}
            Err(e) => {
                return !matches!(
                    e.kind(),
                    std::io::ErrorKind::WouldBlock | std::io::ErrorKind::TimedOut
                );
            }
        }
    }
}

fn now_ms() -> i64 {
    std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_millis() as i64)
        .unwrap_or(0)
}

fn wait_for_done(db: &str, at_least: i64) {
    let start = Instant::now();
    while count_runs(db, "done") < at_least {
        assert!(start.elapsed() < Duration::from_secs(300), "runs stalled");
        std::thread::sleep(Duration::from_millis(50));
    }
}

#[test]
fn api_restarts_lose_no_run() {
    let db = fresh_postgres();
    let args = ["--workers", "1", "--lease-seconds", LEASE_SECONDS];
    let (mut first, url) = serve(&db, &args);
    let api = Api::new(&url, None);
    let (id, total) = submit_small_study(&api);
    wait_for_done(&db, 2);
    let mut streams = [follow_events(&url, &id), follow_events(&url, &id)];

    // SIGTERM with two event streams open: the server exits promptly and cleanly.
    let signalled = now_ms();
    let t = Instant::now();
    sigterm(&first);
    let status = wait_exit(&mut first, Duration::from_secs(20));
    assert!(
        status.is_some(),
        "serve still runs 20 s after SIGTERM with event streams open"
    );
    assert!(
        status.is_some_and(|s| s.success()),
        "exit status {status:?}"
    );
    let exited = t.elapsed();
    for s in &mut streams {
        assert!(ends_within(s, Duration::from_secs(2)), "the stream ended");
    }
    // Nothing is left to a lease expiry, and nothing was claimed after the signal.
    assert_eq!(
        count_runs(&db, "running"),
        0,
        "the run in hand was finished or released"
    );
    let late = query_i64(
        &db,
        &format!(
            "SELECT COUNT(*) FROM runs WHERE started_at > {}",
            signalled + 500
        ),
    )[0][0];
    assert_eq!(late, 0, "runs claimed after SIGTERM");
    assert!(exited < Duration::from_secs(15), "exited after {exited:?}");
    eprintln!("SIGTERM with 2 event streams open: exit after {exited:?}");

    // A second server is killed outright mid-study; a third one finishes it.
    let (mut second, _) = serve(&db, &args);
    let done = count_runs(&db, "done");
    wait_for_done(&db, done + 2);
    second.child.kill().expect("SIGKILL");
    let _ = second.child.wait();
    let (_third, url) = serve(&db, &args);
    let api = Api::new(&url, None);
    assert_stored_exactly_once(&api, &db, &id, total);
    assert_eq!(count_runs(&db, "failed"), 0);
    api.check_conformance();
}
