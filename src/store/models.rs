//! Stored models: the canonical SI document once per content hash, and per tenant a model row
//! pointing at it (uploading the same model twice returns the same row).

use sqlx::Row;

use super::{Page, Store, StoreError, now_ms, random_id};

/// A tenant's model (without its document).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ModelRow {
    pub id: String,
    pub name: String,
    pub content_hash: String,
    /// JSON text of the model summary computed on upload.
    #[serde(skip)]
    pub summary: String,
    pub created_at: i64,
}

/// The outcome of storing a model.
#[derive(Debug, Clone, PartialEq)]
pub struct StoredModel {
    pub row: ModelRow,
    /// False when the tenant already had this model.
    pub created: bool,
}

fn model_of(r: &sqlx::any::AnyRow) -> Result<ModelRow, sqlx::Error> {
    Ok(ModelRow {
        id: r.try_get("id")?,
        name: r.try_get("name")?,
        content_hash: r.try_get("hash")?,
        summary: r.try_get("summary")?,
        created_at: r.try_get("created_at")?,
    })
}

/// Stores a canonical document under its content hash; a no-op when it is there.
const INSERT_DOCUMENT: &str = "INSERT INTO model_documents (hash, document, bytes) \
     VALUES ($1, $2, $3) ON CONFLICT (hash) DO NOTHING";

impl Store {
    /// Stores a canonical document under its content hash (no-op when present).
    pub async fn ensure_document(&self, hash: &str, document: &str) -> Result<(), StoreError> {
        sqlx::query(INSERT_DOCUMENT)
            .bind(hash)
            .bind(document)
            .bind(document.len() as i64)
            .execute(self.pool())
            .await?;
        Ok(())
    }

    /// The canonical document with content hash `hash`.
    pub async fn document(&self, hash: &str) -> Result<Option<String>, StoreError> {
        let row = sqlx::query("SELECT document FROM model_documents WHERE hash = $1")
            .bind(hash)
            .fetch_optional(self.pool())
            .await?;
        Ok(row.map(|r| r.try_get(0)).transpose()?)
    }

    /// Stores `document` (canonical, hash `hash`) as a model of `tenant`, in one transaction:
    /// a failed model row leaves no document behind.
    pub async fn put_model(
        &self,
        tenant: &str,
        name: &str,
        hash: &str,
        document: &str,
        summary: &str,
    ) -> Result<StoredModel, StoreError> {
        let mut tx = self.pool().begin().await?;
        sqlx::query(INSERT_DOCUMENT)
            .bind(hash)
            .bind(document)
            .bind(document.len() as i64)
            .execute(&mut *tx)
            .await?;
        let inserted = sqlx::query(
            "INSERT INTO models (id, tenant_id, hash, name, summary, created_at) \
             VALUES ($1, $2, $3, $4, $5, $6) ON CONFLICT (tenant_id, hash) DO NOTHING",
        )
        .bind(random_id("m_")?)
        .bind(tenant)
        .bind(hash)
        .bind(name)
        .bind(summary)
        .bind(now_ms())
        .execute(&mut *tx)
        .await?
        .rows_affected()
            == 1;
        let row = sqlx::query(
            "SELECT id, name, hash, summary, created_at FROM models WHERE tenant_id = $1 AND hash = $2",
        )
        .bind(tenant)
        .bind(hash)
        .fetch_one(&mut *tx)
        .await?;
        tx.commit().await?;
        Ok(StoredModel {
            row: model_of(&row)?,
            created: inserted,
        })
    }

    /// Model `id` of `tenant` (another tenant's id is not found).
    pub async fn model(&self, tenant: &str, id: &str) -> Result<Option<ModelRow>, StoreError> {
        let row = sqlx::query(
            "SELECT id, name, hash, summary, created_at FROM models WHERE tenant_id = $1 AND id = $2",
        )
        .bind(tenant)
        .bind(id)
        .fetch_optional(self.pool())
        .await?;
        Ok(row.as_ref().map(model_of).transpose()?)
    }

    /// A page of `tenant`'s models, newest first, and the total count.
    pub async fn models(
        &self,
        tenant: &str,
        page: Page,
    ) -> Result<(Vec<ModelRow>, i64), StoreError> {
        let rows = sqlx::query(
            "SELECT id, name, hash, summary, created_at FROM models WHERE tenant_id = $1 \
             ORDER BY created_at DESC, id LIMIT $2 OFFSET $3",
        )
        .bind(tenant)
        .bind(page.limit)
        .bind(page.offset)
        .fetch_all(self.pool())
        .await?;
        let total: i64 = sqlx::query("SELECT COUNT(*) FROM models WHERE tenant_id = $1")
            .bind(tenant)
            .fetch_one(self.pool())
            .await?
            .try_get(0)?;
        let models = rows.iter().map(model_of).collect::<Result<_, _>>()?;
        Ok((models, total))
    }
}
