//! The HTTP API under `/v1` (DESIGN §9; contract in `api/openapi.yaml`, served at
//! `/v1/openapi.yaml`). Handlers authenticate the caller, parse and bound the request, hand
//! CPU-bound preparation to `jobs` on blocking threads, and read or write the store. Long work
//! answers 202 with a resource to poll and a server-sent event stream of progress.
//!
//! Must not: do numerics (they belong to `analysis`/`study`, called through `jobs`).

mod analyses;
mod connections;
mod error;
mod extract;
mod models;
mod nastran_upload;
mod ops;
mod queries;
mod server;
mod studies;
mod timestamp;

use std::sync::Arc;

use axum::Router;
use axum::extract::DefaultBodyLimit;
use axum::routing::{get, post};

pub use connections::ConnectionLimits;
pub use error::{ApiError, ApiResult};
pub use ops::Metrics;
pub use server::{ServeConfig, ServeError, serve, serve_app, shutdown_signal};

use crate::jobs::{SubmissionLimits, WorkerStats};
use crate::store::{Store, Tenant};

/// Bounds on requests.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ServiceLimits {
    pub max_body_bytes: usize,
    pub max_page: i64,
    pub submission: SubmissionLimits,
}

impl Default for ServiceLimits {
    fn default() -> Self {
        ServiceLimits {
            max_body_bytes: 8 * 1024 * 1024,
            max_page: 500,
            submission: SubmissionLimits::default(),
        }
    }
}

/// What every handler shares.
#[derive(Clone)]
pub struct AppState {
    pub store: Store,
    pub limits: ServiceLimits,
    /// The tenant of requests without a key (loopback servers without required keys).
    pub anonymous: Option<Tenant>,
    pub metrics: Arc<Metrics>,
    pub workers: Option<Arc<WorkerStats>>,
    /// Turns true when the server begins to shut down; event streams end on it.
    pub shutdown: tokio::sync::watch::Receiver<bool>,
}

/// The `/v1` routes, `/health` and `/metrics`.
pub fn router(state: AppState) -> Router {
    let v1 = Router::new()
        .route("/openapi.yaml", get(ops::openapi))
        .route("/analysis.schema.json", get(ops::analysis_schema))
        .route("/study.schema.json", get(ops::study_schema))
        .route("/stick-model.schema.json", get(ops::stick_model_schema))
        .route("/models", post(models::create).get(models::list))
        .route("/models/validate", post(models::validate))
        .route("/models/{id}", get(models::get_one))
        .route("/models/{id}/document", get(models::document))
        .route("/analyses", post(analyses::submit).get(analyses::list))
        .route("/analyses/{id}", get(analyses::get_one))
        .route("/analyses/{id}/histories", get(analyses::histories))
        .route("/studies", post(studies::submit).get(studies::list))
        .route("/studies/{id}", get(studies::get_one))
        .route("/studies/{id}/events", get(studies::events))
        .route("/studies/{id}/runs", get(studies::runs))
        .route("/studies/{id}/results", get(studies::results))
        .route("/studies/{id}/sensitivities", get(studies::sensitivities))
        .route("/studies/{id}/cancel", post(studies::cancel))
        .route("/runs", get(queries::runs))
        .route("/runs/{id}", get(queries::run))
        .route("/runs/{id}/histories", get(queries::run_histories))
        .route("/aggregates/ranking", get(queries::ranking));
    let limit = state.limits.max_body_bytes;
    Router::new()
        .nest("/v1", v1)
        .route("/health", get(ops::health))
        .route("/metrics", get(ops::metrics))
        .fallback(ops::not_found)
        .method_not_allowed_fallback(ops::method_not_allowed)
        .layer(axum::middleware::from_fn_with_state(
            state.clone(),
            ops::count_requests,
        ))
        .layer(DefaultBodyLimit::max(limit))
        .with_state(state)
}
