//! Leases on runs. A worker claims the oldest claimable run (PostgreSQL: `FOR UPDATE SKIP
//! LOCKED`, so any number of worker processes share the queue; SQLite serialises writers),
//! renews the lease of each run it is executing with the run's own token, writes the result
//! only while the token still matches, and releases a run it gives up. A run whose lease
//! expired is claimed again, so its result is stored exactly once.
//!
//! Lost workers: when a run is claimed after its lease expired, its previous worker is recorded
//! as lost (once per worker, in `worker_losses`). A run's `losses` counts the losses in a row
//! that happened while it was running with no other worker lost in between; at
//! `max_losses` the run is failed as one that kills its worker. A worker that dies for its own
//! reasons loses different runs each time, and any loss elsewhere restarts the count.

use sqlx::Row;

use super::{Backend, FailureKind, Store, StoreError, now_ms, random_hex};

/// Claims of one run after which it is failed whatever the reason (the bound of last resort,
/// River's and Oban's default attempt count).
pub const MAX_CLAIMS: i64 = 25;

/// A run a worker holds.
#[derive(Debug, Clone, PartialEq)]
pub struct ClaimedRun {
    pub id: i64,
    pub tenant_id: String,
    pub model_hash: String,
    pub spec: String,
    /// Proves the lease when the result is written.
    pub lease_token: String,
    pub attempts: i64,
}

/// What a claim found beside the run: the worker that had lost it, and its loss count.
struct Claimed {
    run: ClaimedRun,
    lost_owner: Option<String>,
    losses: i64,
    last_loss: Option<i64>,
}

impl Store {
    /// Claims the oldest claimable run (queued, or running with an expired lease) for `worker`
    /// with a lease of `lease_ms`. A run that has lost a lease is claimed only by a worker that
    /// holds no other run, so that the next loss, if any, is its own. A run whose worker loss
    /// is the `max_losses`-th in a row (or that was claimed [`MAX_CLAIMS`] times) is failed
    /// with the reason and the next run claimed instead.
    pub async fn claim_run(
        &self,
        worker: &str,
        lease_ms: i64,
        max_losses: i64,
    ) -> Result<Option<ClaimedRun>, StoreError> {
        loop {
            let Some(c) = self.claim_one(worker, lease_ms).await? else {
                return Ok(None);
            };
            let Some(lost) = c.lost_owner.filter(|w| w != worker) else {
                return Ok(Some(c.run));
            };
            let losses = self
                .count_loss(&c.run, &lost, c.losses, c.last_loss)
                .await?;
            let reason = if losses >= max_losses {
                format!(
                    "abandoned: the last {losses} workers that ran it were lost while running it, \
                     with no other worker lost in between (the latest {lost}): the run kills its \
                     worker"
                )
            } else if c.run.attempts > MAX_CLAIMS {
                format!(
                    "abandoned: claimed {} times, its lease expired each time",
                    c.run.attempts - 1
                )
            } else {
                return Ok(Some(c.run));
            };
            tracing::warn!(run = c.run.id, %reason, "run failed");
            self.fail_run(&c.run, FailureKind::WorkerLost, &reason)
                .await?;
        }
    }

    async fn claim_one(&self, worker: &str, lease_ms: i64) -> Result<Option<Claimed>, StoreError> {
        let lock = match self.backend() {
            Backend::Postgres => " FOR UPDATE SKIP LOCKED",
            Backend::Sqlite => "",
        };
        let sql = format!(
            "UPDATE runs SET status = 'running', lease_owner = $1, lease_token = $2, \
             lease_expires_at = $3, attempts = attempts + 1, started_at = $4, \
             lost_owner = CASE WHEN status = 'running' THEN lease_owner ELSE NULL END \
             WHERE id = (SELECT id FROM runs WHERE (status = 'queued' OR \
             (status = 'running' AND lease_expires_at < $4)) AND ((status = 'queued' AND \
             losses = 0) OR NOT EXISTS (SELECT 1 FROM runs h WHERE h.status = 'running' AND \
             h.lease_owner = $1 AND h.lease_expires_at >= $4)) \
             ORDER BY id LIMIT 1{lock}) \
             RETURNING id, tenant_id, model_hash, spec, lease_token, attempts, lost_owner, \
             losses, last_loss"
        );
        let now = now_ms();
        let row = sqlx::query(&sql)
            .bind(worker)
            .bind(random_hex(16)?)
            .bind(now + lease_ms)
            .bind(now)
            .fetch_optional(self.pool())
            .await?;
        let Some(r) = row else { return Ok(None) };
        Ok(Some(Claimed {
            run: ClaimedRun {
                id: r.try_get("id")?,
                tenant_id: r.try_get("tenant_id")?,
                model_hash: r.try_get("model_hash")?,
                spec: r.try_get("spec")?,
                lease_token: r.try_get("lease_token")?,
                attempts: r.try_get("attempts")?,
            },
            lost_owner: r.try_get("lost_owner")?,
            losses: r.try_get("losses")?,
            last_loss: r.try_get("last_loss")?,
        }))
    }

    /// Records `lost` as a lost worker and the loss on `run`; the run's losses in a row.
    async fn count_loss(
        &self,
        run: &ClaimedRun,
        lost: &str,
        losses: i64,
        last_loss: Option<i64>,
    ) -> Result<i64, StoreError> {
        sqlx::query(
            "INSERT INTO worker_losses (worker, detected_at) VALUES ($1, $2) \
             ON CONFLICT (worker) DO NOTHING",
        )
        .bind(lost)
        .bind(now_ms())
        .execute(self.pool())
        .await?;
        let loss: i64 = sqlx::query("SELECT id FROM worker_losses WHERE worker = $1")
            .bind(lost)
            .fetch_one(self.pool())
            .await?
            .try_get(0)?;
        let in_a_row = match last_loss {
            Some(last) if last < loss => {
                let between: i64 =
                    sqlx::query("SELECT COUNT(*) FROM worker_losses WHERE id > $1 AND id < $2")
                        .bind(last)
                        .bind(loss)
                        .fetch_one(self.pool())
                        .await?
                        .try_get(0)?;
                between == 0
            }
            _ => false,
        };
        let losses = if in_a_row { losses + 1 } else { 1 };
        sqlx::query(
            "UPDATE runs SET losses = $1, last_loss = $2 WHERE id = $3 AND lease_token = $4",
        )
        .bind(losses)
        .bind(loss)
        .bind(run.id)
        .bind(&run.lease_token)
        .execute(self.pool())
        .await?;
        Ok(losses)
    }

    /// Extends the lease of a run its worker is executing; false if the lease was lost.
    pub async fn renew_lease(&self, run: &ClaimedRun, lease_ms: i64) -> Result<bool, StoreError> {
        let r = sqlx::query(
            "UPDATE runs SET lease_expires_at = $1 \
             WHERE id = $2 AND lease_token = $3 AND status = 'running'",
        )
        .bind(now_ms() + lease_ms)
        .bind(run.id)
        .bind(&run.lease_token)
        .execute(self.pool())
        .await?;
        Ok(r.rows_affected() == 1)
    }

    /// Puts a held run back in the queue (its worker gives it up, or stops) without counting a
    /// loss; false if the lease was already lost.
    pub async fn release_run(&self, run: &ClaimedRun) -> Result<bool, StoreError> {
        let r = sqlx::query(
            "UPDATE runs SET status = 'queued', lease_owner = NULL, lease_token = NULL, \
             lease_expires_at = NULL WHERE id = $1 AND lease_token = $2 AND status = 'running'",
        )
        .bind(run.id)
        .bind(&run.lease_token)
        .execute(self.pool())
        .await?;
        Ok(r.rows_affected() == 1)
    }

    /// Stores the result of a held run; false (nothing written) if the lease was lost.
    pub async fn complete_run(
        &self,
        run: &ClaimedRun,
        result: &str,
        histories: &[u8],
    ) -> Result<bool, StoreError> {
        let r = sqlx::query(
            "UPDATE runs SET status = 'done', result = $1, histories = $2, finished_at = $3, \
             lease_owner = NULL, lease_expires_at = NULL \
             WHERE id = $4 AND lease_token = $5 AND status = 'running'",
        )
        .bind(result)
        .bind(histories)
        .bind(now_ms())
        .bind(run.id)
        .bind(&run.lease_token)
        .execute(self.pool())
        .await?;
        Ok(r.rows_affected() == 1)
    }

    /// Marks a held run failed with its `kind` and `reason`; false if the lease was lost.
    pub async fn fail_run(
        &self,
        run: &ClaimedRun,
        kind: FailureKind,
        reason: &str,
    ) -> Result<bool, StoreError> {
        let r = sqlx::query(
            "UPDATE runs SET status = 'failed', error = $1, error_kind = $2, finished_at = $3, \
             lease_owner = NULL, lease_expires_at = NULL \
             WHERE id = $4 AND lease_token = $5 AND status = 'running'",
        )
        .bind(reason)
        .bind(kind.as_str())
        .bind(now_ms())
        .bind(run.id)
        .bind(&run.lease_token)
        .execute(self.pool())
        .await?;
        Ok(r.rows_affected() == 1)
    }
}
