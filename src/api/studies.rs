//! `/v1/studies`: a sensitivity study (`flexloads/study/1`, `"model"` the id of a stored model
//! or the model inline) expanded into runs shared with the tenant's identical runs; progress
//! (also as server-sent events), the runs, results, sensitivities with verdicts, cancel.

use std::convert::Infallible;
use std::time::Duration;

use axum::Json;
use axum::extract::State;
use axum::http::{StatusCode, header};
use axum::response::IntoResponse;
use axum::response::sse::{Event, KeepAlive, Sse};
use futures_util::stream::{self, Stream};
use serde::Deserialize;
use serde_json::{Value, json};

use super::AppState;
use super::analyses::{quota_error, resolve_model, stored_model};
use super::error::{ApiError, ApiResult};
use super::extract::{Caller, Id, JsonText, QueryParams, page, status_filter};
use super::models::blocking;
use super::timestamp::{instant_filter, rfc3339};
use crate::analysis::ModelSource;
use crate::jobs::{read_study, study_runs};
use crate::store::{NewStudy, Store, StudyFilter, StudyRow, StudyStatus};
use crate::study::StudyDefinition;

pub async fn submit(
    State(s): State<AppState>,
    Caller(tenant): Caller,
    JsonText(body): JsonText,
) -> ApiResult<impl IntoResponse> {
    let definition = blocking(move || read_study(&body)).await??;
    let row = resolve_model(&s, &tenant, definition.model.clone()).await?;
    let model = stored_model(&s, &row).await?;
    let accepted = StudyDefinition {
        model: ModelSource::Path(row.id.clone()),
        ..definition
    };
    let limits = s.limits.submission;
    let d = accepted.clone();
    let planned = blocking(move || study_runs(&d, &model, &limits)).await??;
    for doc in &planned.documents {
        s.store.ensure_document(&doc.hash, &doc.document).await?;
    }
    let new = NewStudy {
        model_id: row.id.clone(),
        name: row.name.clone(),
        definition: serde_json::to_string(&accepted).unwrap_or_default(),
        parameters: serde_json::to_string(&planned.parameters).unwrap_or_default(),
        runs: planned.runs,
        shared_in_plan: planned.shared_in_plan,
    };
    let study = s
        .store
        .create_study(&tenant, &new)
        .await?
        .map_err(quota_error)?;
    let view = study_view(&s.store, &study).await?;
    Ok((
        StatusCode::ACCEPTED,
        [(header::LOCATION, format!("/v1/studies/{}", study.id))],
        Json(view),
    ))
}

async fn study_view(store: &Store, study: &StudyRow) -> ApiResult<Value> {
    let progress = store.study_progress(&study.id).await?;
    let mut v = json!({
        "id": study.id,
        "model_id": study.model_id,
        "name": study.name,
        "status": study.status,
        "parameters": serde_json::from_str::<Value>(&study.parameters).unwrap_or(Value::Null),
        "total_runs": study.total_runs,
        "shared_runs": study.shared_runs,
        "created_at": rfc3339(study.created_at),
        "finished_at": study.finished_at.and_then(rfc3339),
        "progress": progress,
    });
    if let Some(e) = &study.error {
        v["error"] = json!(e);
    }
    Ok(v)
}

async fn load(s: &AppState, tenant: &str, id: &str) -> ApiResult<StudyRow> {
    s.store
        .study(tenant, id)
        .await?
        .ok_or_else(|| ApiError::not_found("study", id))
}

pub async fn get_one(
    State(s): State<AppState>,
    Caller(tenant): Caller,
    Id(id): Id,
) -> ApiResult<Json<Value>> {
    let study = load(&s, &tenant.id, &id).await?;
    Ok(Json(study_view(&s.store, &study).await?))
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ListQuery {
    pub status: Option<String>,
    pub model_id: Option<String>,
    pub parameter: Option<String>,
    /// Created at or after: RFC 3339 or Unix ms.
    pub since: Option<String>,
    /// Created before: RFC 3339 or Unix ms.
    pub until: Option<String>,
    pub limit: Option<i64>,
    pub offset: Option<i64>,
}

pub async fn list(
    State(s): State<AppState>,
    Caller(tenant): Caller,
    QueryParams(q): QueryParams<ListQuery>,
) -> ApiResult<Json<Value>> {
    let page = page(q.limit, q.offset, s.limits.max_page)?;
    let status = status_filter(
        q.status.as_deref(),
        StudyStatus::parse,
        "running, completed, failed or cancelled",
    )?;
    let filter = StudyFilter {
        status,
        model_id: q.model_id,
        parameter: q.parameter,
        since: instant_filter(q.since.as_deref(), "since")?,
        until: instant_filter(q.until.as_deref(), "until")?,
    };
    let (rows, total) = s.store.studies(&tenant.id, &filter, page).await?;
    let mut items = Vec::with_capacity(rows.len());
    for r in &rows {
        items.push(study_view(&s.store, r).await?);
    }
    Ok(Json(json!({
        "items": items, "total": total, "limit": page.limit, "offset": page.offset,
    })))
}

/// Progress events every half second until the study ends (`event: progress`, then
/// `event: end`); the stream also ends when the server shuts down (a client reconnects).
pub async fn events(
    State(s): State<AppState>,
    Caller(tenant): Caller,
    Id(id): Id,
) -> ApiResult<Sse<impl Stream<Item = Result<Event, Infallible>>>> {
    load(&s, &tenant.id, &id).await?;
    let stream = stream::unfold(Some((s, tenant.id, id, true)), |state| async move {
        let (mut s, tenant, id, first) = state?;
        if !first {
            let pause = tokio::time::sleep(Duration::from_millis(500));
            tokio::select! {
                _ = pause => {}
                _ = s.shutdown.wait_for(|stopping| *stopping) => return None,
            }
        }
        if *s.shutdown.borrow() {
            return None;
        }
        let view = match s.store.study(&tenant, &id).await {
            Ok(Some(study)) => study_view(&s.store, &study).await.ok(),
            _ => None,
        };
        let Some(view) = view else {
            let e = Event::default()
                .event("error")
                .data(r#"{"code":"store_unavailable"}"#);
            return Some((Ok(e), None));
        };
        let done = view["status"] != "running";
        let event = Event::default()
            .event(if done { "end" } else { "progress" })
            .data(view.to_string());
        let next = if done {
            None
        } else {
            Some((s, tenant, id, false))
        };
        Some((Ok(event), next))
    });
    Ok(Sse::new(stream).keep_alive(KeepAlive::default()))
}

pub async fn runs(
    State(s): State<AppState>,
    Caller(tenant): Caller,
    Id(id): Id,
) -> ApiResult<Json<Value>> {
    let study = load(&s, &tenant.id, &id).await?;
    let runs = s.store.study_runs(&study.id).await?;
    Ok(Json(json!({
        "study_id": study.id,
        "items": runs.iter().map(|r| json!({
            "analysis_index": r.analysis_index,
            "run_id": r.run_id,
            "status": r.status,
            "error": r.error,
            "error_kind": r.error_kind,
        })).collect::<Vec<_>>(),
    })))
}

/// The stored results document of a completed study.
async fn completed(s: &AppState, tenant: &str, id: &str) -> ApiResult<Value> {
    let study = load(s, tenant, id).await?;
    match (study.status, &study.results) {
        (StudyStatus::Completed, Some(r)) => serde_json::from_str(r)
            .map_err(|e| ApiError::internal(format!("stored results unreadable: {e}"))),
        (StudyStatus::Running, _) => Err(ApiError::new(
            StatusCode::CONFLICT,
            "not_ready",
            "the study is still running; poll it or follow its events",
        )),
        (status, _) => Err(ApiError::new(
            StatusCode::CONFLICT,
            "no_results",
            format!(
                "the study is {}: {}",
                status.as_str(),
                study.error.as_deref().unwrap_or("no results")
            ),
        )),
    }
}

pub async fn results(
    State(s): State<AppState>,
    Caller(tenant): Caller,
    Id(id): Id,
) -> ApiResult<Json<Value>> {
    let mut doc = completed(&s, &tenant.id, &id).await?;
    doc["study_id"] = json!(id);
    Ok(Json(doc))
}

/// Per parameter ζ (positive and negative governing peaks), errors, adequate range and verdict,
/// and the ranking (paper Fig. 26): of the headline monitored quantity at the top level, of
/// each further one in `further_monitors`.
pub fn sensitivities_of(doc: &Value) -> Value {
    let r = &doc["results"];
    let mut v = json!({
        "station": doc["station"],
        "allowable_error": r["allowable_error"],
        "parameters": parameters_of(r),
        "ranking": r["ranking"],
    });
    if !r["monitor"].is_null() {
        v["monitor"] = r["monitor"].clone();
    }
    if let Some(further) = r["further_monitors"].as_array() {
        v["further_monitors"] = further
            .iter()
            .map(|m| {
                json!({
                    "monitor": m["monitor"],
                    "parameters": parameters_of(m),
                    "ranking": m["ranking"],
                })
            })
            .collect();
    }
    if !r["inputs"].is_null() {
        v["inputs"] = r["inputs"].clone();
    }
    // Results stored before monitors existed are about the wing-root bending moment.
    let unit = r["monitor"]["unit"].as_str().unwrap_or("N·m");
    v["units"] = sensitivity_units(unit);
    v
}

/// Units of the headline fields of a sensitivities view (`further_monitors[].monitor.unit` is
/// the quantity unit of each further one).
fn sensitivity_units(unit: &str) -> Value {
    let mut u = serde_json::Map::new();
    for side in ["positive", "negative"] {
        for z in ["zeta", "zeta_linear", "zeta_nonlinear"] {
            u.insert(
                format!("parameters[].{side}.{z}.value"),
                json!(format!("{unit}/(parameters[].unit)")),
            );
        }
        u.insert(format!("parameters[].{side}.max_error"), json!("-"));
    }
    u.insert(
        "parameters[].adequate_range[]".into(),
        json!("parameters[].unit"),
    );
    for f in [
        "parameters[].max_error",
        "parameters[].peak_change",
        "allowable_error",
    ] {
        u.insert(f.into(), json!("-"));
    }
    Value::Object(u)
}

fn parameters_of(r: &Value) -> Vec<Value> {
    let empty = Vec::new();
    r["parameters"]
        .as_array()
        .unwrap_or(&empty)
        .iter()
        .map(|p| {
            let side = |k: &str| {
                json!({
                    "zeta": p[k]["zeta"],
                    "zeta_linear": p[k]["zeta_linear"],
                    "zeta_nonlinear": p[k]["zeta_nonlinear"],
                    "max_error": p[k]["check"]["max_error"],
                })
            };
            json!({
                "parameter": p["parameter"],
                "unit": p["unit"],
                "label": p["label"],
                "scheme": p["scheme"],
                "positive": side("positive"),
                "negative": side("negative"),
                "max_error": p["max_error"],
                "peak_change": p["peak_change"],
                "adequate_range": p["adequate_range"],
                "verdict": p["verdict"],
            })
        })
        .collect()
}

pub async fn sensitivities(
    State(s): State<AppState>,
    Caller(tenant): Caller,
    Id(id): Id,
) -> ApiResult<Json<Value>> {
    let doc = completed(&s, &tenant.id, &id).await?;
    let mut v = sensitivities_of(&doc);
    v["study_id"] = json!(id);
    Ok(Json(v))
}

pub async fn cancel(
    State(s): State<AppState>,
    Caller(tenant): Caller,
    Id(id): Id,
) -> ApiResult<Json<Value>> {
    match s.store.cancel_study(&tenant.id, &id).await? {
        None => Err(ApiError::not_found("study", &id)),
        Some(_) => {
            let study = load(&s, &tenant.id, &id).await?;
            Ok(Json(study_view(&s.store, &study).await?))
        }
    }
}
