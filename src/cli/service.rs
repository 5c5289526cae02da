//! `serve`, `worker`, `migrate` and `keys`: the service processes (DESIGN §9). They share the
//! database named by `--database-url` / `DATABASE_URL` (default: a SQLite file in the working
//! directory).

use std::net::SocketAddr;
use std::process::ExitCode;
use std::time::Duration;

use clap::{Args, Subcommand};
use flexloads::api::{ConnectionLimits, ServeConfig, ServiceLimits};
use flexloads::dashboard::serve;
use flexloads::jobs::{WorkerConfig, WorkerPool, default_threads};
use flexloads::store::{DEFAULT_DATABASE_URL, Store};

use super::CliError;

/// Where the store is.
#[derive(Debug, Args)]
pub struct DatabaseArgs {
    /// sqlite://FILE?mode=rwc or postgres://USER@HOST/DB.
    #[arg(long, env = "DATABASE_URL", default_value = DEFAULT_DATABASE_URL)]
    pub database_url: String,
}

/// The compute threads of a process.
#[derive(Debug, Args)]
pub struct WorkerArgs {
    /// Compute threads (default: the number of cores).
    #[arg(long, env = "FLEXLOADS_WORKERS")]
    pub workers: Option<usize>,
    /// Lease of a claimed run in seconds (renewed every third while it computes).
    #[arg(long, env = "FLEXLOADS_LEASE_SECONDS", default_value_t = 30.0)]
    pub lease_seconds: f64,
}

impl WorkerArgs {
    fn config(&self) -> Result<WorkerConfig, CliError> {
        let mut c = WorkerConfig::new(self.workers.unwrap_or_else(default_threads));
        if !(self.lease_seconds.is_finite() && self.lease_seconds >= 0.3) {
            return Err(CliError::Service(format!(
                "--lease-seconds must be at least 0.3, found {}",
                self.lease_seconds
            )));
        }
        c.lease = Duration::from_secs_f64(self.lease_seconds);
        Ok(c)
    }
}

#[derive(Debug, Args)]
pub struct ServeArgs {
    /// Address to listen on; any non-loopback address requires API keys.
    #[arg(long, env = "FLEXLOADS_BIND", default_value = "127.0.0.1:8080")]
    pub bind: SocketAddr,
    /// Require API keys on loopback too.
    #[arg(long, env = "FLEXLOADS_REQUIRE_KEYS")]
    pub require_keys: bool,
    /// Largest request body in bytes.
    #[arg(long, env = "FLEXLOADS_MAX_BODY_BYTES", default_value_t = 8 * 1024 * 1024)]
    pub max_body_bytes: usize,
    /// Seconds a connection may take to send a request head (idle keep-alive included).
    #[arg(long, env = "FLEXLOADS_HEADER_TIMEOUT_SECONDS", default_value_t = 10.0)]
    pub header_timeout_seconds: f64,
    /// Seconds a request may take to be answered, and a response write may wait on its reader.
    #[arg(
        long,
        env = "FLEXLOADS_REQUEST_TIMEOUT_SECONDS",
        default_value_t = 60.0
    )]
    pub request_timeout_seconds: f64,
    #[command(flatten)]
    pub database: DatabaseArgs,
    #[command(flatten)]
    pub worker: WorkerArgs,
}

impl ServeArgs {
    fn connections(&self) -> Result<ConnectionLimits, CliError> {
        let seconds = |name: &str, v: f64| {
            if v.is_finite() && (0.1..=86_400.0).contains(&v) {
                Ok(Duration::from_secs_f64(v))
            } else {
                Err(CliError::Service(format!(
                    "--{name} must be between 0.1 and 86400, found {v}"
                )))
            }
        };
        let request = seconds("request-timeout-seconds", self.request_timeout_seconds)?;
        Ok(ConnectionLimits {
            header_read: seconds("header-timeout-seconds", self.header_timeout_seconds)?,
            request,
            write_stall: request,
        })
    }
}

#[derive(Debug, Subcommand)]
pub enum KeysCommand {
    /// Create an API key for a tenant (created if new); prints the key once.
    Create {
        #[arg(long)]
        tenant: String,
        #[arg(long, default_value = "")]
        label: String,
        /// Bound on the tenant's queued and running runs.
        #[arg(long)]
        max_queued_runs: Option<i64>,
    },
    /// List keys (never their secrets).
    List,
    /// Revoke a key by id.
    Revoke { id: String },
}

fn runtime() -> Result<tokio::runtime::Runtime, CliError> {
    tokio::runtime::Builder::new_multi_thread()
        .worker_threads(2)
        .enable_all()
        .build()
        .map_err(|e| CliError::Service(format!("async runtime: {e}")))
}

/// Logs to standard error at `RUST_LOG`'s level (error, warn, info, debug, trace; default info).
pub fn init_logging() {
    let level = std::env::var("RUST_LOG")
        .ok()
        .and_then(|l| l.parse::<tracing::Level>().ok())
        .unwrap_or(tracing::Level::INFO);
    let _ = tracing_subscriber::fmt()
        .with_max_level(level)
        .with_writer(std::io::stderr)
        .try_init();
}

fn service_error(e: impl std::fmt::Display) -> CliError {
    CliError::Service(e.to_string())
}

pub fn serve_command(args: &ServeArgs) -> Result<ExitCode, CliError> {
    init_logging();
    let config = ServeConfig {
        bind: args.bind,
        database_url: args.database.database_url.clone(),
        worker: args.worker.config()?,
        require_keys: args.require_keys,
        limits: ServiceLimits {
            max_body_bytes: args.max_body_bytes,
            ..ServiceLimits::default()
        },
        connections: args.connections()?,
    };
    runtime()?.block_on(serve(config)).map_err(service_error)?;
    Ok(ExitCode::SUCCESS)
}

pub fn worker_command(database: &DatabaseArgs, worker: &WorkerArgs) -> Result<ExitCode, CliError> {
    init_logging();
    let config = worker.config()?;
    if config.threads == 0 {
        return Err(CliError::Service(
            "a worker needs at least one thread".into(),
        ));
    }
    let rt = runtime()?;
    rt.block_on(async {
        let store = Store::connect(&database.database_url).await?;
        let pool = WorkerPool::start(store.clone(), tokio::runtime::Handle::current(), config);
        outln!("flexloads worker {} started", pool.config.name);
        flexloads::api::shutdown_signal().await;
        let _ = tokio::task::spawn_blocking(move || pool.shutdown()).await;
        store.close().await;
        Ok::<_, flexloads::store::StoreError>(())
    })
    .map_err(service_error)?;
    Ok(ExitCode::SUCCESS)
}

pub fn migrate_command(database: &DatabaseArgs) -> Result<ExitCode, CliError> {
    runtime()?
        .block_on(async {
            let store = Store::connect(&database.database_url).await?;
            outln!("database at the latest schema ({})", store.backend().name());
            store.close().await;
            Ok::<_, flexloads::store::StoreError>(())
        })
        .map_err(service_error)?;
    Ok(ExitCode::SUCCESS)
}

pub fn keys_command(database: &DatabaseArgs, command: &KeysCommand) -> Result<ExitCode, CliError> {
    runtime()?
        .block_on(async {
            let store = Store::connect(&database.database_url).await?;
            match command {
                KeysCommand::Create {
                    tenant,
                    label,
                    max_queued_runs,
                } => {
                    let key = store.create_key(tenant, label).await?;
                    if let Some(n) = max_queued_runs {
                        store.set_tenant_quota(tenant, *n).await?;
                    }
                    outln!("{}", serde_json::to_string_pretty(&key).unwrap_or_default());
                }
                KeysCommand::List => {
                    let keys = store.list_keys().await?;
                    outln!(
                        "{}",
                        serde_json::to_string_pretty(&keys).unwrap_or_default()
                    );
                }
                KeysCommand::Revoke { id } => {
                    if !store.revoke_key(id).await? {
                        return Ok(false);
                    }
                    outln!("revoked {id}");
                }
            }
            store.close().await;
            Ok::<_, flexloads::store::StoreError>(true)
        })
        .map_err(service_error)
        .map(|ok| {
            if ok {
                ExitCode::SUCCESS
            } else {
                eprintln!("flexloads: no active key with that id");
                ExitCode::from(1)
            }
        })
}
