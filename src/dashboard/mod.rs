//! The web dashboard (DESIGN §10): plain HTML and ES modules embedded in the binary, served at
//! `/` and `/assets/…` on the same origin as `/v1`. The pages call `/v1` from the browser with
//! the tenant's API key, so they see what the API shows that tenant and nothing else.
//!
//! Must not: compute or read the store — it serves files; every number comes from `/v1`.

mod assets;

use axum::Router;

use crate::api::{AppState, ServeConfig, ServeError, serve_app};

/// The `/v1` routes with the dashboard's pages beside them.
pub fn router(state: AppState) -> Router {
    crate::api::router(state).merge(assets::routes())
}

/// `flexloads serve`: the API and the dashboard until a shutdown signal.
pub async fn serve(config: ServeConfig) -> Result<(), ServeError> {
    serve_app(config, router).await
}
