//! `/v1/analyses`: one analysis request (`flexloads/analysis/1`, model by stored id or inline)
//! queued as one run per kinematics; status, results with the nonlinear increment, and time
//! histories by station.

use axum::Json;
use axum::extract::State;
use axum::http::{StatusCode, header};
use axum::response::IntoResponse;
use serde::Deserialize;
use serde_json::{Value, json};

use super::AppState;
use super::error::{ApiError, ApiResult};
use super::extract::{Caller, Id, JsonText, QueryParams, page};
use super::models::{blocking, store_model};
use super::timestamp::rfc3339;
use crate::analysis::{AnalysisRequest, ModelSource};
use crate::jobs::{analysis_runs, check_pitch_control, read_analysis};
use crate::model::StickModel;
use crate::store::{ModelRow, QuotaExceeded, RunRow, RunStatus, Store, Tenant, decode_series};

/// The stored model a request names (`"model": "<id>"`), or the inline model stored first.
pub async fn resolve_model(
    s: &AppState,
    tenant: &Tenant,
    source: ModelSource,
) -> ApiResult<ModelRow> {
    match source {
        ModelSource::Path(id) => s
            .store
            .model(&tenant.id, &id)
            .await?
            .ok_or_else(|| ApiError::not_found("model", &id).at("$.model")),
        ModelSource::Inline(model) => Ok(store_model(s, &tenant.id, *model, "$.model").await?.0),
    }
}

/// The canonical document of a stored model, parsed.
pub async fn stored_model(s: &AppState, row: &ModelRow) -> ApiResult<StickModel> {
    let document = s
        .store
        .document(&row.content_hash)
        .await?
        .ok_or_else(|| ApiError::internal("the model's document is missing"))?;
    blocking(move || StickModel::from_json_str(&document))
        .await?
        .map_err(|e| ApiError::internal(format!("stored model unreadable: {e}")))
}

pub fn quota_error(q: QuotaExceeded) -> ApiError {
    ApiError::new(
        StatusCode::TOO_MANY_REQUESTS,
        "quota_exceeded",
        format!(
            "this would leave {} runs queued or running; the tenant's bound is {}",
            q.active, q.limit
        ),
    )
}

pub async fn submit(
    State(s): State<AppState>,
    Caller(tenant): Caller,
    JsonText(body): JsonText,
) -> ApiResult<impl IntoResponse> {
    let request = blocking(move || read_analysis(&body)).await??;
    let row = resolve_model(&s, &tenant, request.model.clone()).await?;
    if request.trim.pitch_control.is_some() {
        let model = stored_model(&s, &row).await?;
        check_pitch_control(&request, &model)?;
    }
    let limits = s.limits.submission;
    let hash = row.content_hash.clone();
    let accepted = AnalysisRequest {
        model: ModelSource::Path(row.id.clone()),
        ..request
    };
    let r = accepted.clone();
    let runs = blocking(move || analysis_runs(&r, &hash, &limits)).await??;
    let new = crate::store::NewAnalysis {
        model_id: row.id.clone(),
        request: serde_json::to_string(&accepted).unwrap_or_default(),
        runs,
    };
    let id = s
        .store
        .create_analysis(&tenant, &new)
        .await?
        .map_err(quota_error)?;
    let view = analysis_view(&s.store, &tenant.id, &id).await?;
    Ok((
        StatusCode::ACCEPTED,
        [(header::LOCATION, format!("/v1/analyses/{id}"))],
        Json(view),
    ))
}

/// Status of a set of runs: failed if any failed, running if any is queued or running.
pub fn combined_status(runs: &[RunRow]) -> &'static str {
    if runs.iter().any(|r| r.status == RunStatus::Failed) {
        "failed"
    } else if runs.iter().any(|r| r.status == RunStatus::Cancelled) {
        "cancelled"
    } else if runs.iter().all(|r| r.status == RunStatus::Done) {
        "done"
    } else if runs.iter().any(|r| r.status == RunStatus::Running) {
        "running"
    } else {
        "queued"
    }
}

/// A run as the API shows it, with its parsed result when done.
pub fn run_view(r: &RunRow) -> Value {
    let mut v = json!({
        "run_id": r.id,
        "kinematics": r.kinematics,
        "status": r.status,
        "attempts": r.attempts,
        "created_at": rfc3339(r.created_at),
        "started_at": r.started_at.and_then(rfc3339),
        "finished_at": r.finished_at.and_then(rfc3339),
    });
    if let Some(e) = &r.error {
        v["error"] = json!(e);
    }
    if let Some(k) = r.error_kind {
        v["error_kind"] = json!(k);
    }
    if let Some(res) = &r.result {
        v["result"] = serde_json::from_str(res).unwrap_or(Value::Null);
    }
    v
}

async fn analysis_view(store: &Store, tenant: &str, id: &str) -> ApiResult<Value> {
    let a = store
        .analysis(tenant, id)
        .await?
        .ok_or_else(|| ApiError::not_found("analysis", id))?;
    let status = combined_status(&a.runs);
    let mut v = json!({
        "id": a.id,
        "model_id": a.model_id,
        "status": status,
        "created_at": rfc3339(a.created_at),
        "request": serde_json::from_str::<Value>(&a.request).unwrap_or(Value::Null),
        "runs": a.runs.iter().map(run_view).collect::<Vec<_>>(),
    });
    if let [l, n] = a.runs.as_slice()
        && let (Some(lr), Some(nr)) = (&l.result, &n.result)
    {
        v["nonlinear_increment"] = increment(lr, nr);
    }
    Ok(v)
}

/// Δ = M_NL − M_L of every station's 1-g value and peaks.
fn increment(linear: &str, nonlinear: &str) -> Value {
    let parse = |s: &str| serde_json::from_str::<Value>(s).unwrap_or(Value::Null);
    let (l, n) = (parse(linear), parse(nonlinear));
    let empty = Vec::new();
    let ls = l["stations"].as_array().unwrap_or(&empty);
    let ns = n["stations"].as_array().unwrap_or(&empty);
    let d = |a: &Value, b: &Value, k: &str| match (a[k].as_f64(), b[k].as_f64()) {
        (Some(x), Some(y)) => json!(y - x),
        _ => Value::Null,
    };
    Value::Array(
        ls.iter()
            .zip(ns)
            .map(|(a, b)| {
                json!({
                    "station": a["station"],
                    "one_g": d(a, b, "one_g"),
                    "max": d(a, b, "max"),
                    "min": d(a, b, "min"),
                })
            })
            .collect(),
    )
}

pub async fn get_one(
    State(s): State<AppState>,
    Caller(tenant): Caller,
    Id(id): Id,
) -> ApiResult<Json<Value>> {
    Ok(Json(analysis_view(&s.store, &tenant.id, &id).await?))
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ListQuery {
    pub model_id: Option<String>,
    pub limit: Option<i64>,
    pub offset: Option<i64>,
}

pub async fn list(
    State(s): State<AppState>,
    Caller(tenant): Caller,
    QueryParams(q): QueryParams<ListQuery>,
) -> ApiResult<Json<Value>> {
    let page = page(q.limit, q.offset, s.limits.max_page)?;
    let (ids, total) = s
        .store
        .analyses(&tenant.id, q.model_id.as_deref(), page)
        .await?;
    let mut items = Vec::with_capacity(ids.len());
    for id in ids {
        let mut v = analysis_view(&s.store, &tenant.id, &id).await?;
        if let Some(runs) = v["runs"].as_array_mut() {
            for r in runs {
                if let Some(o) = r.as_object_mut() {
                    o.remove("result");
                }
            }
        }
        items.push(v);
    }
    Ok(Json(json!({
        "items": items, "total": total, "limit": page.limit, "offset": page.offset,
    })))
}

/// `?station=` (required) and `?kinematics=`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HistoryQuery {
    pub station: String,
    pub kinematics: Option<String>,
}

/// The series of `station` in one run's stored histories: a monitoring station's loads,
/// `rigid_body`'s states, a tip's deflection, or `tail_downwash`'s ε.
pub async fn station_histories(
    store: &Store,
    tenant: &str,
    run: &RunRow,
    station: &str,
) -> ApiResult<Value> {
    if run.status != RunStatus::Done {
        return Err(ApiError::new(
            StatusCode::CONFLICT,
            "not_ready",
            format!("run {} is {}", run.id, run.status.as_str()),
        ));
    }
    let blob = store
        .run_histories(tenant, run.id)
        .await?
        .ok_or_else(|| ApiError::internal("the run's histories are missing"))?;
    let set = decode_series(&blob)
        .map_err(|e| ApiError::internal(format!("stored histories unreadable: {e}")))?;
    let time = set.get("time").unwrap_or(&[]);
    let mut v = json!({
        "run_id": run.id,
        "kinematics": run.kinematics,
        "station": station,
        "time": time,
        "encoding": "float32",
    });
    let prefix = format!("{station}/");
    let mut found = false;
    for (name, values) in set.names.iter().zip(&set.series) {
        if let Some(q) = name.strip_prefix(&prefix) {
            v[q] = json!(values);
            found = true;
        }
    }
    if !found {
        return Err(ApiError::new(
            StatusCode::NOT_FOUND,
            "unknown_station",
            format!("the run has no monitoring station, tip or series group {station:?}"),
        )
        .at("?station"));
    }
    Ok(v)
}

pub async fn histories(
    State(s): State<AppState>,
    Caller(tenant): Caller,
    Id(id): Id,
    QueryParams(q): QueryParams<HistoryQuery>,
) -> ApiResult<Json<Value>> {
    let a = s
        .store
        .analysis(&tenant.id, &id)
        .await?
        .ok_or_else(|| ApiError::not_found("analysis", &id))?;
    let mut runs = Vec::new();
    for r in &a.runs {
        if q.kinematics.as_deref().is_some_and(|k| k != r.kinematics) {
            continue;
        }
        runs.push(station_histories(&s.store, &tenant.id, r, &q.station).await?);
    }
    if runs.is_empty() {
        return Err(ApiError::bad_request(
            "invalid_query",
            "kinematics must be linear or nonlinear and part of the analysis",
        )
        .at("?kinematics"));
    }
    Ok(Json(
        json!({ "analysis_id": a.id, "station": q.station, "runs": runs }),
    ))
}
