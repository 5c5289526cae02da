//! Single analyses submitted through the API: the request as accepted and its runs (one per
//! kinematics), shared with identical runs of the same tenant.

use sqlx::Row;

use super::runs::{NewRun, RUN_COLUMNS, enqueue, run_of};
use super::studies::{QuotaExceeded, over_quota};
use super::{Page, RunRow, Store, StoreError, Tenant, now_ms, random_id};

/// An analysis to create.
#[derive(Debug, Clone, PartialEq)]
pub struct NewAnalysis {
    pub model_id: String,
    /// JSON text of the request as accepted.
    pub request: String,
    pub runs: Vec<NewRun>,
}

/// A stored analysis and its runs in order.
#[derive(Debug, Clone, PartialEq)]
pub struct AnalysisRow {
    pub id: String,
    pub model_id: String,
    pub request: String,
    pub created_at: i64,
    pub runs: Vec<RunRow>,
}

impl Store {
    /// Creates the analysis and enqueues its runs in one transaction (nothing stored if the
    /// tenant's bound on active runs would be exceeded).
    pub async fn create_analysis(
        &self,
        tenant: &Tenant,
        analysis: &NewAnalysis,
    ) -> Result<Result<String, QuotaExceeded>, StoreError> {
        let mut tx = self.pool().begin().await?;
        let id = random_id("a_")?;
        sqlx::query(
            "INSERT INTO analyses (id, tenant_id, model_id, request, created_at) VALUES ($1, $2, $3, $4, $5)",
        )
        .bind(&id)
        .bind(&tenant.id)
        .bind(&analysis.model_id)
        .bind(&analysis.request)
        .bind(now_ms())
        .execute(&mut *tx)
        .await?;
        for (position, run) in analysis.runs.iter().enumerate() {
            let (run_id, _) = enqueue(&mut tx, &tenant.id, run).await?;
            sqlx::query(
                "INSERT INTO analysis_runs (analysis_id, position, run_id) VALUES ($1, $2, $3)",
            )
            .bind(&id)
            .bind(position as i64)
            .bind(run_id)
            .execute(&mut *tx)
            .await?;
        }
        if let Some(q) = over_quota(&mut tx, tenant).await? {
            tx.rollback().await?;
            return Ok(Err(q));
        }
        tx.commit().await?;
        Ok(Ok(id))
    }

    /// Analysis `id` of `tenant` with its runs.
    pub async fn analysis(
        &self,
        tenant: &str,
        id: &str,
    ) -> Result<Option<AnalysisRow>, StoreError> {
        let Some(row) = sqlx::query(
            "SELECT id, model_id, request, created_at FROM analyses WHERE tenant_id = $1 AND id = $2",
        )
        .bind(tenant)
        .bind(id)
        .fetch_optional(self.pool())
        .await?
        else {
            return Ok(None);
        };
        // One query for the runs, in position order (the column names are the runs table's).
        let rows = sqlx::query(&format!(
            "SELECT {} FROM analysis_runs a JOIN runs r ON r.id = a.run_id \
             WHERE a.analysis_id = $1 AND r.tenant_id = $2 ORDER BY a.position",
            RUN_COLUMNS
                .split(", ")
                .map(|c| format!("r.{c}"))
                .collect::<Vec<_>>()
                .join(", ")
        ))
        .bind(id)
        .bind(tenant)
        .fetch_all(self.pool())
        .await?;
        let runs = rows.iter().map(run_of).collect::<Result<Vec<_>, _>>()?;
        Ok(Some(AnalysisRow {
            id: row.try_get(0)?,
            model_id: row.try_get(1)?,
            request: row.try_get(2)?,
            created_at: row.try_get(3)?,
            runs,
        }))
    }

    /// A page of `tenant`'s analyses (ids, newest first) and the total.
    pub async fn analyses(
        &self,
        tenant: &str,
        model_id: Option<&str>,
        page: Page,
    ) -> Result<(Vec<String>, i64), StoreError> {
        let rows = sqlx::query(
            "SELECT id FROM analyses WHERE tenant_id = $1 AND (CAST($2 AS TEXT) IS NULL OR model_id = $2) \
             ORDER BY created_at DESC, id LIMIT $3 OFFSET $4",
        )
        .bind(tenant)
        .bind(model_id)
        .bind(page.limit)
        .bind(page.offset)
        .fetch_all(self.pool())
        .await?;
        let total: i64 = sqlx::query(
            "SELECT COUNT(*) FROM analyses WHERE tenant_id = $1 AND (CAST($2 AS TEXT) IS NULL OR model_id = $2)",
        )
        .bind(tenant)
        .bind(model_id)
        .fetch_one(self.pool())
        .await?
        .try_get(0)?;
        let ids = rows
            .iter()
            .map(|r| r.try_get(0))
            .collect::<Result<_, sqlx::Error>>()?;
        Ok((ids, total))
    }
}
