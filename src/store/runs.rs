//! The run queue. A run is one unique analysis of a tenant (content key `run_key`), enqueued
//! once and read back here; `leases.rs` hands runs to workers.

use sqlx::AnyConnection;
use sqlx::Row;

use super::{FailureKind, Page, Store, StoreError, now_ms};

/// Where a run is in its life.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RunStatus {
    Queued,
    Running,
    Done,
    Failed,
    Cancelled,
}

impl RunStatus {
    pub const ALL: [RunStatus; 5] = [
        RunStatus::Queued,
        RunStatus::Running,
        RunStatus::Done,
        RunStatus::Failed,
        RunStatus::Cancelled,
    ];

    pub fn as_str(self) -> &'static str {
        match self {
            RunStatus::Queued => "queued",
            RunStatus::Running => "running",
            RunStatus::Done => "done",
            RunStatus::Failed => "failed",
            RunStatus::Cancelled => "cancelled",
        }
    }

    pub fn parse(s: &str) -> Option<RunStatus> {
        RunStatus::ALL.into_iter().find(|r| r.as_str() == s)
    }

    /// Done, failed or cancelled: nothing more will happen to it.
    pub fn is_terminal(self) -> bool {
        matches!(
            self,
            RunStatus::Done | RunStatus::Failed | RunStatus::Cancelled
        )
    }
}

fn status_of(s: &str) -> Result<RunStatus, StoreError> {
    RunStatus::parse(s).ok_or_else(|| StoreError::Corrupt(format!("run status {s:?}")))
}

/// The stored kind of a failure; `None` for a run that has not failed.
pub(super) fn kind_of(s: Option<String>) -> Result<Option<FailureKind>, StoreError> {
    s.map(|s| {
        FailureKind::parse(&s).ok_or_else(|| StoreError::Corrupt(format!("failure kind {s:?}")))
    })
    .transpose()
}

/// A run to enqueue.
#[derive(Debug, Clone, PartialEq)]
pub struct NewRun {
    pub key: String,
    pub model_hash: String,
    /// JSON text of the run specification (read by the worker).
    pub spec: String,
    pub kinematics: String,
}

/// A run as read back.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct RunRow {
    pub id: i64,
    pub status: RunStatus,
    pub kinematics: String,
    pub model_hash: String,
    #[serde(skip)]
    pub spec: String,
    #[serde(skip)]
    pub result: Option<String>,
    pub error: Option<String>,
    /// The kind of failure of a failed run.
    pub error_kind: Option<FailureKind>,
    pub attempts: i64,
    pub created_at: i64,
    pub started_at: Option<i64>,
    pub finished_at: Option<i64>,
}

pub(super) const RUN_COLUMNS: &str = "id, status, kinematics, model_hash, spec, result, error, error_kind, attempts, created_at, started_at, finished_at";

pub(super) fn run_of(r: &sqlx::any::AnyRow) -> Result<RunRow, StoreError> {
    let status: String = r.try_get("status")?;
    Ok(RunRow {
        id: r.try_get("id")?,
        status: status_of(&status)?,
        kinematics: r.try_get("kinematics")?,
        model_hash: r.try_get("model_hash")?,
        spec: r.try_get("spec")?,
        result: r.try_get("result")?,
        error: r.try_get("error")?,
        error_kind: kind_of(r.try_get("error_kind")?)?,
        attempts: r.try_get("attempts")?,
        created_at: r.try_get("created_at")?,
        started_at: r.try_get("started_at")?,
        finished_at: r.try_get("finished_at")?,
    })
}

/// Inserts the run unless the tenant already has one with its key; returns (id, created).
pub(super) async fn enqueue(
    conn: &mut AnyConnection,
    tenant: &str,
    run: &NewRun,
) -> Result<(i64, bool), StoreError> {
    let created = sqlx::query(
        "INSERT INTO runs (tenant_id, run_key, model_hash, spec, kinematics, status, created_at) \
         VALUES ($1, $2, $3, $4, $5, 'queued', $6) ON CONFLICT (tenant_id, run_key) DO NOTHING",
    )
    .bind(tenant)
    .bind(&run.key)
    .bind(&run.model_hash)
    .bind(&run.spec)
    .bind(&run.kinematics)
    .bind(now_ms())
    .execute(&mut *conn)
    .await?
    .rows_affected()
        == 1;
    if !created {
        // A run cancelled with its study, or abandoned by dying workers, is wanted again;
        // a run that failed in the solver would fail again and keeps its stated reason.
        sqlx::query(
            "UPDATE runs SET status = 'queued', attempts = 0, error = NULL, error_kind = NULL, \
             finished_at = NULL, \
             lease_owner = NULL, lease_token = NULL, lease_expires_at = NULL, lost_owner = NULL, \
             losses = 0, last_loss = NULL \
             WHERE tenant_id = $1 AND run_key = $2 \
             AND (status = 'cancelled' OR (status = 'failed' AND error_kind = 'worker_lost'))",
        )
        .bind(tenant)
        .bind(&run.key)
        .execute(&mut *conn)
        .await?;
    }
    let id: i64 = sqlx::query("SELECT id FROM runs WHERE tenant_id = $1 AND run_key = $2")
        .bind(tenant)
        .bind(&run.key)
        .fetch_one(&mut *conn)
        .await?
        .try_get(0)?;
    Ok((id, created))
}

impl Store {
    /// Run `id` of `tenant`.
    pub async fn run(&self, tenant: &str, id: i64) -> Result<Option<RunRow>, StoreError> {
        let row = sqlx::query(&format!(
            "SELECT {RUN_COLUMNS} FROM runs WHERE tenant_id = $1 AND id = $2"
        ))
        .bind(tenant)
        .bind(id)
        .fetch_optional(self.pool())
        .await?;
        row.as_ref().map(run_of).transpose()
    }

    /// The encoded time histories of run `id` of `tenant`.
    pub async fn run_histories(
        &self,
        tenant: &str,
        id: i64,
    ) -> Result<Option<Vec<u8>>, StoreError> {
        let row = sqlx::query("SELECT histories FROM runs WHERE tenant_id = $1 AND id = $2")
            .bind(tenant)
            .bind(id)
            .fetch_optional(self.pool())
            .await?;
        Ok(row
            .map(|r| r.try_get::<Option<Vec<u8>>, _>(0))
            .transpose()?
            .flatten())
    }

    /// Queued and running runs of `tenant` (the quantity the per-tenant bound limits).
    pub async fn active_runs(&self, tenant: &str) -> Result<i64, StoreError> {
        Ok(sqlx::query(
            "SELECT COUNT(*) FROM runs WHERE tenant_id = $1 AND status IN ('queued', 'running')",
        )
        .bind(tenant)
        .fetch_one(self.pool())
        .await?
        .try_get(0)?)
    }

    /// A page of `tenant`'s runs, newest first, optionally of one status, and the total.
    pub async fn runs(
        &self,
        tenant: &str,
        status: Option<RunStatus>,
        page: Page,
    ) -> Result<(Vec<RunRow>, i64), StoreError> {
        let status = status.map(RunStatus::as_str);
        let rows = sqlx::query(&format!(
            "SELECT {RUN_COLUMNS} FROM runs WHERE tenant_id = $1 AND (CAST($2 AS TEXT) IS NULL OR status = $2) \
             ORDER BY id DESC LIMIT $3 OFFSET $4"
        ))
        .bind(tenant)
        .bind(status)
        .bind(page.limit)
        .bind(page.offset)
        .fetch_all(self.pool())
        .await?;
        let total: i64 = sqlx::query(
            "SELECT COUNT(*) FROM runs WHERE tenant_id = $1 AND (CAST($2 AS TEXT) IS NULL OR status = $2)",
        )
        .bind(tenant)
        .bind(status)
        .fetch_one(self.pool())
        .await?
        .try_get(0)?;
        Ok((rows.iter().map(run_of).collect::<Result<_, _>>()?, total))
    }

    /// Number of runs in each status, over all tenants (metrics).
    pub async fn run_status_counts(&self) -> Result<Vec<(RunStatus, i64)>, StoreError> {
        let rows = sqlx::query("SELECT status, COUNT(*) FROM runs GROUP BY status ORDER BY status")
            .fetch_all(self.pool())
            .await?;
        rows.iter()
            .map(|r| {
                let s: String = r.try_get(0)?;
                Ok((status_of(&s)?, r.try_get(1)?))
            })
            .collect()
    }
}
