//! `/v1/models`: upload (a stick model or Nastran bulk data; validated, canonicalised to SI,
//! stored once per content hash), validate-only, get, list, and the canonical document.

use axum::Json;
use axum::extract::State;
use axum::http::{StatusCode, header};
use axum::response::IntoResponse;
use serde::Deserialize;
use serde_json::{Value, json};

use super::AppState;
use super::error::{ApiError, ApiResult};
use super::extract::{Caller, Id, JsonText, QueryParams};
use super::nastran_upload::{NastranUpload, import_upload};
use crate::jobs::{SubmissionError, prepare_upload, validate_upload};
use crate::model::{StickModel, from_value, parse_json};
use crate::store::{ModelRow, Page};

/// Paging of a listing: `?limit=&offset=`.
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PageQuery {
    pub limit: Option<i64>,
    pub offset: Option<i64>,
}

impl PageQuery {
    pub fn page(&self, max: i64) -> ApiResult<Page> {
        super::extract::page(self.limit, self.offset, max)
    }
}

/// Runs CPU-bound work on the blocking pool.
pub async fn blocking<T: Send + 'static>(f: impl FnOnce() -> T + Send + 'static) -> ApiResult<T> {
    tokio::task::spawn_blocking(f)
        .await
        .map_err(|e| ApiError::internal(format!("preparation task failed: {e}")))
}

pub fn model_view(row: &ModelRow, with_summary: bool) -> Value {
    let mut v = json!({
        "id": row.id,
        "name": row.name,
        "content_hash": row.content_hash,
        "created_at": super::timestamp::rfc3339(row.created_at),
    });
    if with_summary {
        v["summary"] = serde_json::from_str(&row.summary).unwrap_or(Value::Null);
    }
    v
}

/// The model of an upload body: a stick-model document, or Nastran bulk data to import
/// (`"format": "nastran"`), with the import's warnings.
async fn uploaded(bytes: Vec<u8>) -> ApiResult<(StickModel, Vec<String>)> {
    let document = |issue| ApiError::from(SubmissionError::Document(issue));
    let value: Value = parse_json(&bytes).map_err(document)?;
    if value.get("format").is_none() {
        return Ok((from_value(&value).map_err(document)?, Vec::new()));
    }
    // The same reading as a stick-model document: JSON paths, the schema's words.
    let upload: NastranUpload = from_value(&value).map_err(document)?;
    blocking(move || import_upload(upload)).await?
}

pub async fn create(
    State(s): State<AppState>,
    Caller(tenant): Caller,
    JsonText(bytes): JsonText,
) -> ApiResult<impl IntoResponse> {
    let (model, warnings) = uploaded(bytes).await?;
    let row = store_model(&s, &tenant.id, model, "$").await?;
    let status = if row.1 {
        StatusCode::CREATED
    } else {
        StatusCode::OK
    };
    let location = format!("/v1/models/{}", row.0.id);
    let mut view = model_view(&row.0, true);
    if !warnings.is_empty() {
        view["import_warnings"] = json!(warnings);
    }
    Ok((status, [(header::LOCATION, location)], Json(view)))
}

/// Validates, canonicalises and stores `model` for `tenant`; (row, created). Issues are
/// located at `at`, the model's path in the request (`$` for an upload, `$.model` inline).
pub async fn store_model(
    s: &AppState,
    tenant: &str,
    model: StickModel,
    at: &'static str,
) -> ApiResult<(ModelRow, bool)> {
    let limits = s.limits.submission;
    let up = blocking(move || prepare_upload(model, &limits).map_err(|e| e.within(at))).await??;
    let summary = serde_json::to_string(&up.summary).unwrap_or_else(|_| "null".into());
    let stored = s
        .store
        .put_model(
            tenant,
            &up.name,
            &up.canonical.hash,
            &up.canonical.document,
            &summary,
        )
        .await?;
    Ok((stored.row, stored.created))
}

pub async fn validate(
    State(s): State<AppState>,
    Caller(_): Caller,
    JsonText(bytes): JsonText,
) -> ApiResult<Json<Value>> {
    let (model, warnings) = uploaded(bytes).await?;
    let limits = s.limits.submission;
    let (validated, summary) = blocking(move || validate_upload(model, &limits)).await??;
    let mut view = json!({
        "valid": true,
        "name": validated.model().name,
        "warnings": validated.warnings(),
        "summary": summary,
    });
    if !warnings.is_empty() {
        view["import_warnings"] = json!(warnings);
    }
    Ok(Json(view))
}

pub async fn get_one(
    State(s): State<AppState>,
    Caller(tenant): Caller,
    Id(id): Id,
) -> ApiResult<Json<Value>> {
    let row = s
        .store
        .model(&tenant.id, &id)
        .await?
        .ok_or_else(|| ApiError::not_found("model", &id))?;
    Ok(Json(model_view(&row, true)))
}

pub async fn document(
    State(s): State<AppState>,
    Caller(tenant): Caller,
    Id(id): Id,
) -> ApiResult<impl IntoResponse> {
    let row = s
        .store
        .model(&tenant.id, &id)
        .await?
        .ok_or_else(|| ApiError::not_found("model", &id))?;
    let doc = s
        .store
        .document(&row.content_hash)
        .await?
        .ok_or_else(|| ApiError::internal("the model's document is missing"))?;
    Ok(([(header::CONTENT_TYPE, "application/json")], doc))
}

pub async fn list(
    State(s): State<AppState>,
    Caller(tenant): Caller,
    QueryParams(q): QueryParams<PageQuery>,
) -> ApiResult<Json<Value>> {
    let page = q.page(s.limits.max_page)?;
    let (rows, total) = s.store.models(&tenant.id, page).await?;
    Ok(Json(json!({
        "items": rows.iter().map(|r| model_view(r, false)).collect::<Vec<_>>(),
        "total": total,
        "limit": page.limit,
        "offset": page.offset,
    })))
}
