//! The result store (DESIGN §9): models, runs (the work queue), studies, analyses, tenants and
//! API keys in SQLite (the embedded default, a file created on first start) or PostgreSQL
//! (`DATABASE_URL=postgres://…`), through sqlx's `Any` driver so both run the same queries.
//!
//! The store keeps documents as JSON text and time histories as compact blobs; it never parses
//! a model or runs a solver. Times are Unix milliseconds.

mod analyses;
mod failure_kind;
mod history_codec;
mod keys;
mod leases;
mod migrate;
mod models;
mod runs;
mod studies;

use std::time::{Duration, SystemTime, UNIX_EPOCH};

use sqlx::AnyPool;
use sqlx::any::AnyPoolOptions;

pub use analyses::{AnalysisRow, NewAnalysis};
pub use failure_kind::FailureKind;
pub use history_codec::{HistoryCodecError, SeriesSet, decode_series, encode_series};
pub use keys::{ApiKeyInfo, NewApiKey, Tenant};
pub use leases::{ClaimedRun, MAX_CLAIMS};
pub use models::{ModelRow, StoredModel};
pub use runs::{NewRun, RunRow, RunStatus};
pub use studies::{
    NewStudy, QuotaExceeded, StudyFilter, StudyProgress, StudyRow, StudyRunState, StudyStatus,
};

/// The default database: a SQLite file in the working directory, created on first start.
pub const DEFAULT_DATABASE_URL: &str = "sqlite://flexloads.db?mode=rwc";
/// Name of the tenant that unauthenticated loopback requests act as.
pub const LOCAL_TENANT: &str = "local";
/// Default bound on a tenant's queued and running runs.
pub const DEFAULT_MAX_QUEUED_RUNS: i64 = 5000;
/// How long a request waits for a database connection before it fails (503
/// `store_unavailable`): during an outage every call fails this fast instead of hanging.
pub const ACQUIRE_TIMEOUT: Duration = Duration::from_secs(3);

/// The SQL dialect behind the pool.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Backend {
    Sqlite,
    Postgres,
}

impl Backend {
    /// The dialect of a database URL.
    pub fn of_url(url: &str) -> Result<Backend, StoreError> {
        if url.starts_with("sqlite:") {
            Ok(Backend::Sqlite)
        } else if url.starts_with("postgres://") || url.starts_with("postgresql://") {
            Ok(Backend::Postgres)
        } else {
            Err(StoreError::UnsupportedUrl(redact(url)))
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Backend::Sqlite => "sqlite",
            Backend::Postgres => "postgres",
        }
    }
}

/// A failure of the store.
#[derive(Debug, thiserror::Error)]
pub enum StoreError {
    #[error("unsupported database URL {0:?}: expected sqlite:… or postgres://…")]
    UnsupportedUrl(String),
    #[error("database: {0}")]
    Database(#[from] sqlx::Error),
    #[error("migration: {0}")]
    Migrate(#[from] sqlx::migrate::MigrateError),
    #[error("stored data is corrupt: {0}")]
    Corrupt(String),
    #[error("the operating system's random source failed: {0}")]
    Random(String),
}

/// A connection pool with its dialect.
#[derive(Debug, Clone)]
pub struct Store {
    pool: AnyPool,
    backend: Backend,
}

impl Store {
    /// Connects to `url`, creating a SQLite file if needed, and applies the migrations.
    pub async fn connect(url: &str) -> Result<Store, StoreError> {
        let backend = Backend::of_url(url)?;
        sqlx::any::install_default_drivers();
        let pool = AnyPoolOptions::new()
            .max_connections(match backend {
                Backend::Sqlite => 4,
                Backend::Postgres => 8,
            })
            .acquire_timeout(ACQUIRE_TIMEOUT)
            .connect(url)
            .await?;
        if backend == Backend::Sqlite {
            // Readers do not block the writer; the journal mode is a property of the file.
            sqlx::query("PRAGMA journal_mode=WAL")
                .fetch_all(&pool)
                .await?;
        }
        let store = Store { pool, backend };
        migrate::apply(&store).await?;
        Ok(store)
    }

    pub fn backend(&self) -> Backend {
        self.backend
    }

    pub(crate) fn pool(&self) -> &AnyPool {
        &self.pool
    }

    /// Round trip to the database (health check).
    pub async fn ping(&self) -> Result<(), StoreError> {
        sqlx::query("SELECT 1").fetch_one(&self.pool).await?;
        Ok(())
    }

    pub async fn close(&self) {
        self.pool.close().await;
    }
}

/// Milliseconds since the Unix epoch.
pub fn now_ms() -> i64 {
    SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map(|d| i64::try_from(d.as_millis()).unwrap_or(i64::MAX))
        .unwrap_or(0)
}

/// `prefix` followed by 24 hexadecimal digits from the operating system's random source.
pub fn random_id(prefix: &str) -> Result<String, StoreError> {
    Ok(format!("{prefix}{}", random_hex(12)?))
}

/// `bytes` random bytes from the operating system as hexadecimal. API key secrets come from
/// here, so a failing source is an error, never a weaker substitute.
pub fn random_hex(bytes: usize) -> Result<String, StoreError> {
    let mut buf = vec![0u8; bytes];
    getrandom::fill(&mut buf).map_err(|e| StoreError::Random(e.to_string()))?;
    Ok(hex(&buf))
}

/// Lower-case hexadecimal of `bytes`.
pub fn hex(bytes: &[u8]) -> String {
    use std::fmt::Write;
    let mut s = String::with_capacity(bytes.len() * 2);
    for b in bytes {
        let _ = write!(s, "{b:02x}");
    }
    s
}

/// SHA-256 of `bytes` as hexadecimal.
pub fn sha256_hex(bytes: &[u8]) -> String {
    use sha2::Digest;
    hex(&sha2::Sha256::digest(bytes))
}

/// A database URL with its password removed, for messages.
pub fn redact(url: &str) -> String {
    match (url.find("://"), url.rfind('@')) {
        (Some(s), Some(at)) if at > s => {
            let creds = &url[s + 3..at];
            match creds.find(':') {
                Some(c) => format!("{}{}:***{}", &url[..s + 3], &creds[..c], &url[at..]),
                None => url.to_string(),
            }
        }
        _ => url.to_string(),
    }
}

/// A page of a listing.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Page {
    pub limit: i64,
    pub offset: i64,
}

impl Default for Page {
    fn default() -> Self {
        Page {
            limit: 50,
            offset: 0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn url_dialects_and_redaction() {
        assert_eq!(Backend::of_url("sqlite://x.db").ok(), Some(Backend::Sqlite));
        assert_eq!(
            Backend::of_url("postgres://u@h/db").ok(),
            Some(Backend::Postgres)
        );
        assert!(Backend::of_url("mysql://h/db").is_err());
        assert_eq!(redact("postgres://u:secret@h/db"), "postgres://u:***@h/db");
        assert_eq!(redact("postgres://u@h/db"), "postgres://u@h/db");
    }

    #[test]
    fn ids_are_random_and_hex() {
        let a = random_id("m_").unwrap();
        let b = random_id("m_").unwrap();
        assert_ne!(a, b);
        assert_eq!(a.len(), 26);
        assert!(a[2..].chars().all(|c| c.is_ascii_hexdigit()));
        assert_eq!(
            sha256_hex(b"abc"),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"
        );
    }
}
