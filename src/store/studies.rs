//! Studies: the definition as submitted, the links to their runs (one per unique analysis of
//! the plan), progress, and the results written once when the last run has finished.

use sqlx::Row;

use super::runs::{NewRun, RunStatus, enqueue};
use super::{FailureKind, Page, Store, StoreError, now_ms, random_id};

/// Where a study is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum StudyStatus {
    Running,
    Completed,
    Failed,
    Cancelled,
}

impl StudyStatus {
    pub const ALL: [StudyStatus; 4] = [
        StudyStatus::Running,
        StudyStatus::Completed,
        StudyStatus::Failed,
        StudyStatus::Cancelled,
    ];

    pub fn as_str(self) -> &'static str {
        match self {
            StudyStatus::Running => "running",
            StudyStatus::Completed => "completed",
            StudyStatus::Failed => "failed",
            StudyStatus::Cancelled => "cancelled",
        }
    }

    pub fn parse(s: &str) -> Option<StudyStatus> {
        StudyStatus::ALL.into_iter().find(|r| r.as_str() == s)
    }
}

/// A study to create with its runs.
#[derive(Debug, Clone, PartialEq)]
pub struct NewStudy {
    pub model_id: String,
    pub name: String,
    /// JSON text of the definition as accepted.
    pub definition: String,
    /// JSON array of the parameter names (for filtering).
    pub parameters: String,
    /// Analysis index of the plan and its run.
    pub runs: Vec<(i64, NewRun)>,
    /// Analyses shared inside the study (the plan's count).
    pub shared_in_plan: i64,
}

/// A stored study.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct StudyRow {
    pub id: String,
    pub model_id: String,
    pub name: String,
    pub status: StudyStatus,
    pub total_runs: i64,
    /// Analyses computed once for several design points or reused from earlier work.
    pub shared_runs: i64,
    pub created_at: i64,
    pub finished_at: Option<i64>,
    #[serde(skip)]
    pub definition: String,
    #[serde(skip)]
    pub parameters: String,
    #[serde(skip)]
    pub results: Option<String>,
    pub error: Option<String>,
}

/// Counts of a study's runs by status.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize)]
pub struct StudyProgress {
    pub total: i64,
    pub queued: i64,
    pub running: i64,
    pub done: i64,
    pub failed: i64,
    pub cancelled: i64,
}

impl StudyProgress {
    /// Every run has finished one way or another.
    pub fn finished(&self) -> bool {
        self.queued == 0 && self.running == 0
    }
}

/// One run of a study as the finishing step reads it.
#[derive(Debug, Clone, PartialEq)]
pub struct StudyRunState {
    pub analysis_index: i64,
    pub run_id: i64,
    pub status: RunStatus,
    pub result: Option<String>,
    pub error: Option<String>,
    pub error_kind: Option<FailureKind>,
}

/// Filters of a study listing.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct StudyFilter {
    pub status: Option<StudyStatus>,
    pub model_id: Option<String>,
    /// A parameter name the study varies.
    pub parameter: Option<String>,
    /// Created at or after [ms].
    pub since: Option<i64>,
    /// Created before [ms].
    pub until: Option<i64>,
}

const STUDY_COLUMNS: &str = "id, model_id, name, status, total_runs, shared_runs, created_at, finished_at, definition, parameters, results, error";

fn study_of(r: &sqlx::any::AnyRow) -> Result<StudyRow, StoreError> {
    let status: String = r.try_get("status")?;
    Ok(StudyRow {
        id: r.try_get("id")?,
        model_id: r.try_get("model_id")?,
        name: r.try_get("name")?,
        status: StudyStatus::parse(&status)
            .ok_or_else(|| StoreError::Corrupt(format!("study status {status:?}")))?,
        total_runs: r.try_get("total_runs")?,
        shared_runs: r.try_get("shared_runs")?,
        created_at: r.try_get("created_at")?,
        finished_at: r.try_get("finished_at")?,
        definition: r.try_get("definition")?,
        parameters: r.try_get("parameters")?,
        results: r.try_get("results")?,
        error: r.try_get("error")?,
    })
}

/// The tenant's bound on queued work would be exceeded.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct QuotaExceeded {
    pub active: i64,
    pub limit: i64,
}

/// The tenant's active runs if they exceed its bound (checked inside the submitting
/// transaction, after its runs were enqueued).
pub(super) async fn over_quota(
    conn: &mut sqlx::AnyConnection,
    tenant: &super::Tenant,
) -> Result<Option<QuotaExceeded>, StoreError> {
    let active: i64 = sqlx::query(
        "SELECT COUNT(*) FROM runs WHERE tenant_id = $1 AND status IN ('queued', 'running')",
    )
    .bind(&tenant.id)
    .fetch_one(&mut *conn)
    .await?
    .try_get(0)?;
    Ok((active > tenant.max_queued_runs).then_some(QuotaExceeded {
        active,
        limit: tenant.max_queued_runs,
    }))
}

impl Store {
    /// Creates the study and enqueues its runs (reusing the tenant's identical runs) in one
    /// transaction; nothing is stored if the tenant's bound on active runs would be exceeded.
    pub async fn create_study(
        &self,
        tenant: &super::Tenant,
        study: &NewStudy,
    ) -> Result<Result<StudyRow, QuotaExceeded>, StoreError> {
        let mut tx = self.pool().begin().await?;
        let id = random_id("s_")?;
        let now = now_ms();
        let mut reused = 0i64;
        let mut links = Vec::with_capacity(study.runs.len());
        for (index, run) in &study.runs {
            let (run_id, created) = enqueue(&mut tx, &tenant.id, run).await?;
            reused += i64::from(!created);
            links.push((*index, run_id));
        }
        if let Some(q) = over_quota(&mut tx, tenant).await? {
            tx.rollback().await?;
            return Ok(Err(q));
        }
        sqlx::query(
            "INSERT INTO studies (id, tenant_id, model_id, name, definition, parameters, status, \
             total_runs, shared_runs, created_at) VALUES ($1, $2, $3, $4, $5, $6, 'running', $7, $8, $9)",
        )
        .bind(&id)
        .bind(&tenant.id)
        .bind(&study.model_id)
        .bind(&study.name)
        .bind(&study.definition)
        .bind(&study.parameters)
        .bind(links.len() as i64)
        .bind(study.shared_in_plan + reused)
        .bind(now)
        .execute(&mut *tx)
        .await?;
        for (index, run_id) in links {
            sqlx::query(
                "INSERT INTO study_runs (study_id, analysis_index, run_id) VALUES ($1, $2, $3)",
            )
            .bind(&id)
            .bind(index)
            .bind(run_id)
            .execute(&mut *tx)
            .await?;
        }
        tx.commit().await?;
        let row = self
            .study(&tenant.id, &id)
            .await?
            .ok_or_else(|| StoreError::Corrupt(format!("study {id} vanished")))?;
        Ok(Ok(row))
    }

    /// Study `id` of `tenant`.
    pub async fn study(&self, tenant: &str, id: &str) -> Result<Option<StudyRow>, StoreError> {
        let row = sqlx::query(&format!(
            "SELECT {STUDY_COLUMNS} FROM studies WHERE tenant_id = $1 AND id = $2"
        ))
        .bind(tenant)
        .bind(id)
        .fetch_optional(self.pool())
        .await?;
        row.as_ref().map(study_of).transpose()
    }

    /// A filtered page of `tenant`'s studies, newest first, and the total matching.
    pub async fn studies(
        &self,
        tenant: &str,
        filter: &StudyFilter,
        page: Page,
    ) -> Result<(Vec<StudyRow>, i64), StoreError> {
        let condition = "tenant_id = $1 AND (CAST($2 AS TEXT) IS NULL OR status = $2) \
             AND (CAST($3 AS TEXT) IS NULL OR model_id = $3) \
             AND (CAST($4 AS TEXT) IS NULL OR parameters LIKE $4) \
             AND (CAST($5 AS BIGINT) IS NULL OR created_at >= $5) \
             AND (CAST($6 AS BIGINT) IS NULL OR created_at < $6)";
        let parameter = filter.parameter.as_ref().map(|p| format!("%\"{p}\"%"));
        let status = filter.status.map(StudyStatus::as_str);
        let rows = sqlx::query(&format!(
            "SELECT {STUDY_COLUMNS} FROM studies WHERE {condition} \
             ORDER BY created_at DESC, id LIMIT $7 OFFSET $8"
        ))
        .bind(tenant)
        .bind(status)
        .bind(filter.model_id.as_deref())
        .bind(parameter.as_deref())
        .bind(filter.since)
        .bind(filter.until)
        .bind(page.limit)
        .bind(page.offset)
        .fetch_all(self.pool())
        .await?;
        let total: i64 = sqlx::query(&format!("SELECT COUNT(*) FROM studies WHERE {condition}"))
            .bind(tenant)
            .bind(status)
            .bind(filter.model_id.as_deref())
            .bind(parameter.as_deref())
            .bind(filter.since)
            .bind(filter.until)
            .fetch_one(self.pool())
            .await?
            .try_get(0)?;
        Ok((rows.iter().map(study_of).collect::<Result<_, _>>()?, total))
    }

    /// Counts of study `id`'s runs by status.
    pub async fn study_progress(&self, id: &str) -> Result<StudyProgress, StoreError> {
        let rows = sqlx::query(
            "SELECT r.status, COUNT(*) FROM study_runs s JOIN runs r ON r.id = s.run_id \
             WHERE s.study_id = $1 GROUP BY r.status",
        )
        .bind(id)
        .fetch_all(self.pool())
        .await?;
        let mut p = StudyProgress::default();
        for r in &rows {
            let s: String = r.try_get(0)?;
            let n: i64 = r.try_get(1)?;
            p.total += n;
            match RunStatus::parse(&s) {
                Some(RunStatus::Queued) => p.queued += n,
                Some(RunStatus::Running) => p.running += n,
                Some(RunStatus::Done) => p.done += n,
                Some(RunStatus::Failed) => p.failed += n,
                Some(RunStatus::Cancelled) => p.cancelled += n,
                None => return Err(StoreError::Corrupt(format!("run status {s:?}"))),
            }
        }
        Ok(p)
    }

    /// Every run of study `id` with its status and result, by analysis index.
    pub async fn study_runs(&self, id: &str) -> Result<Vec<StudyRunState>, StoreError> {
        let rows = sqlx::query(
            "SELECT s.analysis_index, r.id, r.status, r.result, r.error, r.error_kind FROM study_runs s \
             JOIN runs r ON r.id = s.run_id WHERE s.study_id = $1 ORDER BY s.analysis_index",
        )
        .bind(id)
        .fetch_all(self.pool())
        .await?;
        rows.iter()
            .map(|r| {
                let s: String = r.try_get(2)?;
                Ok(StudyRunState {
                    analysis_index: r.try_get(0)?,
                    run_id: r.try_get(1)?,
                    status: RunStatus::parse(&s)
                        .ok_or_else(|| StoreError::Corrupt(format!("run status {s:?}")))?,
                    result: r.try_get(3)?,
                    error: r.try_get(4)?,
                    error_kind: super::runs::kind_of(r.try_get(5)?)?,
                })
            })
            .collect()
    }

    /// The running studies (id, tenant) that include run `run_id`.
    pub async fn open_studies_of_run(
        &self,
        run_id: i64,
    ) -> Result<Vec<(String, String)>, StoreError> {
        let rows = sqlx::query(
            "SELECT st.id, st.tenant_id FROM study_runs s JOIN studies st ON st.id = s.study_id \
             WHERE s.run_id = $1 AND st.status = 'running' ORDER BY st.id",
        )
        .bind(run_id)
        .fetch_all(self.pool())
        .await?;
        rows.iter()
            .map(|r| Ok((r.try_get(0)?, r.try_get(1)?)))
            .collect::<Result<_, sqlx::Error>>()
            .map_err(StoreError::from)
    }

    /// Every running study (id, tenant), oldest first.
    pub async fn open_studies(&self) -> Result<Vec<(String, String)>, StoreError> {
        let rows = sqlx::query(
            "SELECT id, tenant_id FROM studies WHERE status = 'running' ORDER BY created_at, id",
        )
        .fetch_all(self.pool())
        .await?;
        rows.iter()
            .map(|r| Ok((r.try_get(0)?, r.try_get(1)?)))
            .collect::<Result<_, sqlx::Error>>()
            .map_err(StoreError::from)
    }

    /// Writes a running study's outcome once; false if it was already finished or cancelled.
    pub async fn finish_study(
        &self,
        id: &str,
        status: StudyStatus,
        results: Option<&str>,
        error: Option<&str>,
    ) -> Result<bool, StoreError> {
        let r = sqlx::query(
            "UPDATE studies SET status = $1, results = $2, error = $3, finished_at = $4 \
             WHERE id = $5 AND status = 'running'",
        )
        .bind(status.as_str())
        .bind(results)
        .bind(error)
        .bind(now_ms())
        .bind(id)
        .execute(self.pool())
        .await?;
        Ok(r.rows_affected() == 1)
    }

    /// Cancels a running study of `tenant` and its queued runs that no other running study
    /// and no analysis needs. `None` if there is no such study; `Some(false)` if it had
    /// already finished.
    pub async fn cancel_study(&self, tenant: &str, id: &str) -> Result<Option<bool>, StoreError> {
        let Some(study) = self.study(tenant, id).await? else {
            return Ok(None);
        };
        if study.status != StudyStatus::Running {
            return Ok(Some(false));
        }
        let mut tx = self.pool().begin().await?;
        let changed = sqlx::query(
            "UPDATE studies SET status = 'cancelled', finished_at = $1 WHERE id = $2 AND status = 'running'",
        )
        .bind(now_ms())
        .bind(id)
        .execute(&mut *tx)
        .await?
        .rows_affected()
            == 1;
        sqlx::query(
            "UPDATE runs SET status = 'cancelled', finished_at = $1 WHERE status = 'queued' \
             AND id IN (SELECT run_id FROM study_runs WHERE study_id = $2) \
             AND id NOT IN (SELECT s.run_id FROM study_runs s JOIN studies st ON st.id = s.study_id \
                            WHERE st.status = 'running' AND st.id <> $2) \
             AND id NOT IN (SELECT run_id FROM analysis_runs)",
        )
        .bind(now_ms())
        .bind(id)
        .execute(&mut *tx)
        .await?;
        tx.commit().await?;
        Ok(Some(changed))
    }

    /// Results of `tenant`'s completed studies (id, name, results JSON), oldest first.
    pub async fn completed_study_results(
        &self,
        tenant: &str,
    ) -> Result<Vec<(String, String, String)>, StoreError> {
        let rows = sqlx::query(
            "SELECT id, name, results FROM studies WHERE tenant_id = $1 AND status = 'completed' \
             AND results IS NOT NULL ORDER BY created_at, id",
        )
        .bind(tenant)
        .fetch_all(self.pool())
        .await?;
        rows.iter()
            .map(|r| Ok((r.try_get(0)?, r.try_get(1)?, r.try_get(2)?)))
            .collect::<Result<_, sqlx::Error>>()
            .map_err(StoreError::from)
    }
}
