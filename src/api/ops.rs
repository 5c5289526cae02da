//! Operations: `/health`, `/metrics` (Prometheus text), the OpenAPI document, JSON answers for
//! unknown routes and methods, and the request counter.

use std::collections::BTreeMap;
use std::sync::Mutex;
use std::sync::atomic::Ordering;
use std::time::Instant;

use axum::Json;
use axum::extract::{MatchedPath, Request, State};
use axum::http::{StatusCode, header};
use axum::middleware::Next;
use axum::response::{IntoResponse, Response};
use serde_json::json;

use super::AppState;
use super::error::ApiError;

/// The contract, as served at `/v1/openapi.yaml`.
pub const OPENAPI: &str = include_str!("../../api/openapi.yaml");
/// The JSON Schemas the contract refers to (`$ref: analysis.schema.json`), served beside it;
/// `tests/contracts.rs` keeps the files equal to the ones the types generate.
const ANALYSIS_SCHEMA: &str = include_str!("../../api/analysis.schema.json");
const STUDY_SCHEMA: &str = include_str!("../../api/study.schema.json");
const STICK_MODEL_SCHEMA: &str = include_str!("../../api/stick-model.schema.json");

/// Request counters by (route, status) and their total latency.
pub struct Metrics {
    started: Instant,
    requests: Mutex<BTreeMap<(String, u16), (u64, f64)>>,
}

impl Default for Metrics {
    fn default() -> Self {
        Metrics {
            started: Instant::now(),
            requests: Mutex::new(BTreeMap::new()),
        }
    }
}

pub async fn count_requests(State(s): State<AppState>, req: Request, next: Next) -> Response {
    let route = req
        .extensions()
        .get::<MatchedPath>()
        .map_or_else(|| "unmatched".to_string(), |p| p.as_str().to_string());
    let start = Instant::now();
    let response = next.run(req).await;
    let status = response.status().as_u16();
    let mut m = match s.metrics.requests.lock() {
        Ok(m) => m,
        Err(p) => p.into_inner(),
    };
    let e = m.entry((route, status)).or_insert((0, 0.0));
    e.0 += 1;
    e.1 += start.elapsed().as_secs_f64();
    response
}

/// The longest `/health` waits for the database before it reports it down.
const HEALTH_PING: std::time::Duration = std::time::Duration::from_secs(1);

pub async fn health(State(s): State<AppState>) -> Response {
    match tokio::time::timeout(HEALTH_PING, s.store.ping()).await {
        Ok(Ok(())) => Json(json!({
            "status": "ok",
            "database": s.store.backend().name(),
            "workers": s.workers.as_ref().map(|_| "running"),
        }))
        .into_response(),
        _ => ApiError::new(
            StatusCode::SERVICE_UNAVAILABLE,
            "store_unavailable",
            "the database does not answer",
        )
        .into_response(),
    }
}

pub async fn metrics(State(s): State<AppState>) -> Response {
    use std::fmt::Write;
    let mut out = String::new();
    let _ = writeln!(
        out,
        "# HELP flexloads_uptime_seconds Time since the server started."
    );
    let _ = writeln!(out, "# TYPE flexloads_uptime_seconds gauge");
    let _ = writeln!(
        out,
        "flexloads_uptime_seconds {:.3}",
        s.metrics.started.elapsed().as_secs_f64()
    );
    let _ = writeln!(
        out,
        "# HELP flexloads_http_requests_total HTTP requests by route and status."
    );
    let _ = writeln!(out, "# TYPE flexloads_http_requests_total counter");
    let snapshot: Vec<((String, u16), (u64, f64))> = match s.metrics.requests.lock() {
        Ok(m) => m.iter().map(|(k, v)| (k.clone(), *v)).collect(),
        Err(p) => p
            .into_inner()
            .iter()
            .map(|(k, v)| (k.clone(), *v))
            .collect(),
    };
    for ((route, status), (n, _)) in &snapshot {
        let _ = writeln!(
            out,
            "flexloads_http_requests_total{{route=\"{route}\",status=\"{status}\"}} {n}"
        );
    }
    let _ = writeln!(
        out,
        "# HELP flexloads_http_request_seconds_sum Total handling time by route."
    );
    let _ = writeln!(out, "# TYPE flexloads_http_request_seconds_sum counter");
    for ((route, status), (_, t)) in &snapshot {
        let _ = writeln!(
            out,
            "flexloads_http_request_seconds_sum{{route=\"{route}\",status=\"{status}\"}} {t:.6}"
        );
    }
    if let Ok(counts) = s.store.run_status_counts().await {
        let _ = writeln!(
            out,
            "# HELP flexloads_runs Runs in the queue by status (all tenants)."
        );
        let _ = writeln!(out, "# TYPE flexloads_runs gauge");
        for (status, n) in counts {
            let _ = writeln!(out, "flexloads_runs{{status=\"{}\"}} {n}", status.as_str());
        }
    }
    if let Some(w) = &s.workers {
        let rows = [
            (
                "flexloads_worker_runs_completed_total",
                "counter",
                w.completed.load(Ordering::Relaxed) as f64,
            ),
            (
                "flexloads_worker_runs_failed_total",
                "counter",
                w.failed.load(Ordering::Relaxed) as f64,
            ),
            (
                "flexloads_worker_lost_leases_total",
                "counter",
                w.lost_leases.load(Ordering::Relaxed) as f64,
            ),
            (
                "flexloads_worker_busy_threads",
                "gauge",
                w.busy_threads.load(Ordering::Relaxed) as f64,
            ),
            (
                "flexloads_worker_compute_seconds_total",
                "counter",
                w.compute_ms.load(Ordering::Relaxed) as f64 / 1000.0,
            ),
            (
                "flexloads_worker_studies_finished_total",
                "counter",
                w.studies_finished.load(Ordering::Relaxed) as f64,
            ),
        ];
        for (name, kind, v) in rows {
            let _ = writeln!(out, "# TYPE {name} {kind}");
            let _ = writeln!(out, "{name} {v}");
        }
    }
    ([(header::CONTENT_TYPE, "text/plain; version=0.0.4")], out).into_response()
}

pub async fn openapi() -> Response {
    ([(header::CONTENT_TYPE, "application/yaml")], OPENAPI).into_response()
}

fn schema(text: &'static str) -> Response {
    ([(header::CONTENT_TYPE, "application/schema+json")], text).into_response()
}

pub async fn analysis_schema() -> Response {
    schema(ANALYSIS_SCHEMA)
}

pub async fn study_schema() -> Response {
    schema(STUDY_SCHEMA)
}

pub async fn stick_model_schema() -> Response {
    schema(STICK_MODEL_SCHEMA)
}

pub async fn not_found() -> ApiError {
    ApiError::new(
        StatusCode::NOT_FOUND,
        "no_route",
        "no such resource; see /v1/openapi.yaml",
    )
}

pub async fn method_not_allowed() -> ApiError {
    ApiError::new(
        StatusCode::METHOD_NOT_ALLOWED,
        "method_not_allowed",
        "this resource does not accept that method; see /v1/openapi.yaml",
    )
}
