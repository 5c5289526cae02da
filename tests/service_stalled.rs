//! Stalled clients (issue 19, hardening): a connection that sends half a request head
//! (slowloris) or nothing, a request whose body never completes, and a client that never reads
//! its responses are each closed within the server's bounds, while other requests keep being
//! served. The bounds are shortened here (1 s head, 2 s request) so the test runs in seconds.

mod service_support;

use std::io::{ErrorKind, Read, Write};
use std::net::TcpStream;
use std::time::{Duration, Instant};

use service_support::{Api, fresh_sqlite, serve};

const HEADER_TIMEOUT: f64 = 1.0;
const REQUEST_TIMEOUT: f64 = 2.0;
/// Slack for scheduling on a loaded 2-core machine.
const SLACK: Duration = Duration::from_secs(3);

fn connect(url: &str) -> TcpStream {
    let addr = url.trim_start_matches("http://");
    let s = TcpStream::connect(addr).expect("connect");
    s.set_read_timeout(Some(Duration::from_secs(30)))
        .expect("read timeout");
    s
}

/// Reads until the server closes the connection; returns what it sent and when it closed.
fn read_until_closed(s: &mut TcpStream, since: Instant) -> (String, Duration) {
    let mut got = Vec::new();
    let mut buf = [0u8; 65536];
    loop {
        match s.read(&mut buf) {
            Ok(0) => break,
            Ok(n) => got.extend_from_slice(&buf[..n]),
            Err(e) if e.kind() == ErrorKind::ConnectionReset => break,
            Err(e) => panic!(
                "the server kept the connection open ({e}) after {:?}",
                since.elapsed()
            ),
        }
    }
    (String::from_utf8_lossy(&got).into_owned(), since.elapsed())
}

fn healthy_meanwhile(api: &Api, during: Duration) -> usize {
    let start = Instant::now();
    let mut served = 0;
    while start.elapsed() < during {
        let t = Instant::now();
        let (s, body) = api.get("/health");
        assert_eq!(s, 200, "{body}");
        assert!(
            t.elapsed() < Duration::from_secs(1),
            "/health took {:?}",
            t.elapsed()
        );
        served += 1;
        std::thread::sleep(Duration::from_millis(50));
    }
    served
}

fn stalled_server() -> (service_support::Process, String) {
    serve(
        &fresh_sqlite(),
        &[
            "--workers",
            "0",
            "--header-timeout-seconds",
            &HEADER_TIMEOUT.to_string(),
            "--request-timeout-seconds",
            &REQUEST_TIMEOUT.to_string(),
        ],
    )
}

#[test]
fn half_a_header_and_a_silent_connection_are_closed_within_the_header_timeout() {
    let (_server, url) = stalled_server();
    let api = Api::new(&url, None);
    let mut slowloris: Vec<TcpStream> = (0..20).map(|_| connect(&url)).collect();
    for s in &mut slowloris[..10] {
        s.write_all(b"GET /health HTTP/1.1\r\nHost: 127.0.0.1\r\nX-Slow: ")
            .expect("half a header");
    }
    let start = Instant::now();
    let served = healthy_meanwhile(&api, Duration::from_secs_f64(HEADER_TIMEOUT + 0.5));
    let bound = Duration::from_secs_f64(HEADER_TIMEOUT) + SLACK;
    for (i, s) in slowloris.iter_mut().enumerate() {
        let (answer, closed) = read_until_closed(s, start);
        assert!(closed < bound, "connection {i} closed after {closed:?}");
        assert!(
            !answer.contains("200 OK"),
            "connection {i} was answered: {answer}"
        );
    }
    eprintln!(
        "20 stalled connections closed within {:?}; {served} /health requests served meanwhile",
        start.elapsed()
    );
}

#[test]
fn a_body_that_never_completes_is_answered_503_within_the_request_timeout() {
    let (_server, url) = stalled_server();
    let api = Api::new(&url, None);
    let mut s = connect(&url);
    s.write_all(
        b"POST /v1/models/validate HTTP/1.1\r\nHost: 127.0.0.1\r\n\
          Content-Type: application/json\r\nContent-Length: 1000\r\n\r\n{\"nodes\": [",
    )
    .expect("head and part of a body");
    let start = Instant::now();
    let served = healthy_meanwhile(&api, Duration::from_secs_f64(REQUEST_TIMEOUT - 0.5));
    let mut buf = [0u8; 4096];
    let n = s.read(&mut buf).expect("an answer");
    let waited = start.elapsed();
    let answer = String::from_utf8_lossy(&buf[..n]);
    assert!(answer.starts_with("HTTP/1.1 503"), "{answer}");
    assert!(answer.contains("request_timeout"), "{answer}");
    assert!(
        waited < Duration::from_secs_f64(REQUEST_TIMEOUT) + SLACK,
        "answered after {waited:?}"
    );
    eprintln!("trickled body answered 503 after {waited:?}; {served} /health served meanwhile");
}

#[test]
fn a_client_that_never_reads_is_closed_within_the_write_stall_bound() {
    let (_server, url) = stalled_server();
    let api = Api::new(&url, None);
    let mut s = connect(&url);
    s.set_write_timeout(Some(Duration::from_secs(1)))
        .expect("write timeout");
    // Pipelined requests for the 40 kB contract, never read: the socket buffers fill and the
    // server's writes stall.
    let request = b"GET /v1/openapi.yaml HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n";
    let mut sent = 0usize;
    while sent < 4000 {
        match s.write_all(request) {
            Ok(()) => sent += 1,
            Err(_) => break,
        }
    }
    let start = Instant::now();
    let served = healthy_meanwhile(&api, Duration::from_secs_f64(REQUEST_TIMEOUT) + SLACK);
    let (answer, _) = read_until_closed(&mut s, start);
    let answered = answer.matches("HTTP/1.1 200").count();
    assert!(
        answered < sent,
        "all {sent} pipelined requests were answered: the stalled writes were not cut"
    );
    eprintln!(
        "never-reading client: {answered} of {sent} responses written before the server closed; \
         {served} /health served meanwhile"
    );
}
