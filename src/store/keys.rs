//! Tenants and API keys. A key is `flx_<id>_<secret>`; only its SHA-256 is stored (the secret
//! has 256 random bits, so a fast hash is the right tool: nothing to brute-force).

use sqlx::Row;

use super::{Store, StoreError, now_ms, random_hex, random_id, sha256_hex};

/// The owner of models, runs and studies.
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize)]
pub struct Tenant {
    pub id: String,
    pub name: String,
    pub max_queued_runs: i64,
}

/// A key as listed (never the secret).
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize)]
pub struct ApiKeyInfo {
    pub id: String,
    pub tenant: String,
    pub label: String,
    pub created_at: i64,
    pub revoked_at: Option<i64>,
}

/// A freshly created key: the secret is shown once.
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize)]
pub struct NewApiKey {
    pub info: ApiKeyInfo,
    pub key: String,
}

fn tenant_of(row: &sqlx::any::AnyRow) -> Result<Tenant, sqlx::Error> {
    Ok(Tenant {
        id: row.try_get("id")?,
        name: row.try_get("name")?,
        max_queued_runs: row.try_get("max_queued_runs")?,
    })
}

impl Store {
    /// The tenant called `name`, created with `max_queued_runs` if it does not exist.
    pub async fn ensure_tenant(
        &self,
        name: &str,
        max_queued_runs: i64,
    ) -> Result<Tenant, StoreError> {
        sqlx::query(
            "INSERT INTO tenants (id, name, max_queued_runs, created_at) VALUES ($1, $2, $3, $4) \
             ON CONFLICT (name) DO NOTHING",
        )
        .bind(random_id("t_")?)
        .bind(name)
        .bind(max_queued_runs)
        .bind(now_ms())
        .execute(self.pool())
        .await?;
        let row = sqlx::query("SELECT id, name, max_queued_runs FROM tenants WHERE name = $1")
            .bind(name)
            .fetch_one(self.pool())
            .await?;
        Ok(tenant_of(&row)?)
    }

    /// Sets a tenant's bound on queued work.
    pub async fn set_tenant_quota(
        &self,
        name: &str,
        max_queued_runs: i64,
    ) -> Result<bool, StoreError> {
        let r = sqlx::query("UPDATE tenants SET max_queued_runs = $1 WHERE name = $2")
            .bind(max_queued_runs)
            .bind(name)
            .execute(self.pool())
            .await?;
        Ok(r.rows_affected() == 1)
    }

    /// Creates a key for `tenant` (creating the tenant if needed).
    pub async fn create_key(&self, tenant: &str, label: &str) -> Result<NewApiKey, StoreError> {
        let t = self
            .ensure_tenant(tenant, super::DEFAULT_MAX_QUEUED_RUNS)
            .await?;
        let id = random_hex(8)?;
        let key = format!("flx_{id}_{}", random_hex(32)?);
        let created_at = now_ms();
        sqlx::query(
            "INSERT INTO api_keys (id, tenant_id, key_hash, label, created_at) VALUES ($1, $2, $3, $4, $5)",
        )
        .bind(&id)
        .bind(&t.id)
        .bind(sha256_hex(key.as_bytes()))
        .bind(label)
        .bind(created_at)
        .execute(self.pool())
        .await?;
        Ok(NewApiKey {
            info: ApiKeyInfo {
                id,
                tenant: t.name,
                label: label.to_string(),
                created_at,
                revoked_at: None,
            },
            key,
        })
    }

    /// Every key, newest first.
    pub async fn list_keys(&self) -> Result<Vec<ApiKeyInfo>, StoreError> {
        let rows = sqlx::query(
            "SELECT k.id, t.name, k.label, k.created_at, k.revoked_at FROM api_keys k \
             JOIN tenants t ON t.id = k.tenant_id ORDER BY k.created_at DESC, k.id",
        )
        .fetch_all(self.pool())
        .await?;
        rows.iter()
            .map(|r| {
                Ok(ApiKeyInfo {
                    id: r.try_get(0)?,
                    tenant: r.try_get(1)?,
                    label: r.try_get(2)?,
                    created_at: r.try_get(3)?,
                    revoked_at: r.try_get(4)?,
                })
            })
            .collect::<Result<_, sqlx::Error>>()
            .map_err(StoreError::from)
    }

    /// Revokes key `id`; false if no such active key.
    pub async fn revoke_key(&self, id: &str) -> Result<bool, StoreError> {
        let r =
            sqlx::query("UPDATE api_keys SET revoked_at = $1 WHERE id = $2 AND revoked_at IS NULL")
                .bind(now_ms())
                .bind(id)
                .execute(self.pool())
                .await?;
        Ok(r.rows_affected() == 1)
    }

    /// The tenant of an active key, if the key is known.
    pub async fn tenant_for_key(&self, key: &str) -> Result<Option<Tenant>, StoreError> {
        let row = sqlx::query(
            "SELECT t.id, t.name, t.max_queued_runs FROM api_keys k JOIN tenants t ON t.id = k.tenant_id \
             WHERE k.key_hash = $1 AND k.revoked_at IS NULL",
        )
        .bind(sha256_hex(key.as_bytes()))
        .fetch_optional(self.pool())
        .await?;
        Ok(row.as_ref().map(tenant_of).transpose()?)
    }
}
