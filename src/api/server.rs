//! Starting the service: connect the store (migrations applied), decide who may call (a
//! loopback server may run without keys; any other address requires them), start the worker
//! pool on plain threads, serve HTTP until SIGINT/SIGTERM. On the signal the pool stops
//! claiming and event streams end; open requests get [`HTTP_GRACE`], the runs in hand the
//! pool's grace, after which they are released to other workers; then the process exits.

use std::net::SocketAddr;
use std::sync::Arc;
use std::time::Duration;

use tokio::net::TcpListener;

use super::connections::{ConnectionLimits, request_deadline, serve_connections};
use super::{AppState, Metrics, ServiceLimits, router};
use crate::jobs::{WorkerConfig, WorkerPool};
use crate::store::{DEFAULT_MAX_QUEUED_RUNS, LOCAL_TENANT, Store, StoreError, redact};

/// How long open requests may take to finish once a shutdown signal has arrived.
pub const HTTP_GRACE: Duration = Duration::from_secs(5);

/// How to run the server.
#[derive(Debug, Clone)]
pub struct ServeConfig {
    pub bind: SocketAddr,
    pub database_url: String,
    /// Worker configuration; `threads == 0` serves the API only (remote workers compute).
    pub worker: WorkerConfig,
    /// Require an API key on every request even on loopback.
    pub require_keys: bool,
    pub limits: ServiceLimits,
    pub connections: ConnectionLimits,
}

/// Why the server did not start or stopped.
#[derive(Debug, thiserror::Error)]
pub enum ServeError {
    #[error(transparent)]
    Store(#[from] StoreError),
    #[error("binding {0}: {1}")]
    Bind(SocketAddr, std::io::Error),
    #[error(
        "binding {0} (not loopback) requires API keys and none is active: create one with `flexloads keys create --tenant NAME`"
    )]
    NoKeys(SocketAddr),
    #[error("server: {0}")]
    Io(#[from] std::io::Error),
}

/// Resolves on SIGINT or SIGTERM.
pub async fn shutdown_signal() {
    let ctrl_c = async {
        let _ = tokio::signal::ctrl_c().await;
    };
    #[cfg(unix)]
    let term = async {
        match tokio::signal::unix::signal(tokio::signal::unix::SignalKind::terminate()) {
            Ok(mut s) => {
                s.recv().await;
            }
            Err(_) => std::future::pending::<()>().await,
        }
    };
    #[cfg(not(unix))]
    let term = std::future::pending::<()>();
    tokio::select! {
        _ = ctrl_c => {},
        _ = term => {},
    }
}

/// Runs the service until a shutdown signal.
pub async fn serve(config: ServeConfig) -> Result<(), ServeError> {
    serve_app(config, router).await
}

/// Runs the service with the routes `app` builds on the shared state (the `/v1` router, or a
/// layer above `api` that adds its own routes to it) until a shutdown signal.
pub async fn serve_app(
    config: ServeConfig,
    app: fn(AppState) -> axum::Router,
) -> Result<(), ServeError> {
    let store = Store::connect(&config.database_url).await?;
    let loopback = config.bind.ip().is_loopback();
    let require_keys = config.require_keys || !loopback;
    if !loopback {
        let keys = store.list_keys().await?;
        if !keys.iter().any(|k| k.revoked_at.is_none()) {
            return Err(ServeError::NoKeys(config.bind));
        }
    }
    let anonymous = if require_keys {
        None
    } else {
        Some(
            store
                .ensure_tenant(LOCAL_TENANT, DEFAULT_MAX_QUEUED_RUNS)
                .await?,
        )
    };
    let listener = TcpListener::bind(config.bind)
        .await
        .map_err(|e| ServeError::Bind(config.bind, e))?;
    let addr = listener.local_addr()?;
    let pool = (config.worker.threads > 0).then(|| {
        WorkerPool::start(
            store.clone(),
            tokio::runtime::Handle::current(),
            config.worker.clone(),
        )
    });
    let (stopping, shutdown) = tokio::sync::watch::channel(false);
    let state = AppState {
        store: store.clone(),
        limits: config.limits,
        anonymous,
        metrics: Arc::new(Metrics::default()),
        workers: pool.as_ref().map(|p| p.stats.clone()),
        shutdown: shutdown.clone(),
    };
    tracing::info!(
        %addr,
        database = %redact(&config.database_url),
        keys = if require_keys { "required" } else { "optional (loopback)" },
        workers = config.worker.threads,
        "serving"
    );
    // The line scripts and tests wait for (the port may have been chosen by the OS).
    println!("flexloads listening on http://{addr}");
    let stop_claiming = pool.as_ref().map(|p| p.stop_claiming());
    let signalled = async move {
        shutdown_signal().await;
        tracing::info!("shutting down: no more claims, event streams end");
        if let Some(s) = &stop_claiming {
            s.stop();
        }
        let _ = stopping.send(true);
    };
    let app = app(state).layer(axum::middleware::from_fn_with_state(
        config.connections.request,
        request_deadline,
    ));
    let server = serve_connections(listener, app, config.connections, signalled);
    let mut signal = shutdown;
    let overdue = async move {
        let _ = signal.wait_for(|stopping| *stopping).await;
        tokio::time::sleep(HTTP_GRACE).await;
    };
    tokio::select! {
        () = server => {}
        _ = overdue => tracing::warn!("requests still open {HTTP_GRACE:?} after the signal; closed"),
    }
    if let Some(pool) = pool {
        let _ = tokio::task::spawn_blocking(move || pool.shutdown()).await;
    }
    // A request cut off by the grace may still hold a connection; the exit does not wait on it.
    let _ = tokio::time::timeout(Duration::from_secs(2), store.close()).await;
    Ok(())
}
