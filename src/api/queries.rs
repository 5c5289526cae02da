//! Dashboard queries: the tenant's runs filtered and paged, one run with its result and
//! histories, and the ranking of parameters aggregated over completed studies.

use std::collections::BTreeMap;

use axum::Json;
use axum::extract::State;
use serde::Deserialize;
use serde_json::{Value, json};

use super::AppState;
use super::analyses::{run_view, station_histories};
use super::error::{ApiError, ApiResult};
use super::extract::{Caller, Id, NoQuery, QueryParams, page, status_filter};
use crate::store::{RunRow, RunStatus};

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunsQuery {
    pub status: Option<String>,
    pub limit: Option<i64>,
    pub offset: Option<i64>,
}

pub async fn runs(
    State(s): State<AppState>,
    Caller(tenant): Caller,
    QueryParams(q): QueryParams<RunsQuery>,
) -> ApiResult<Json<Value>> {
    let page = page(q.limit, q.offset, s.limits.max_page)?;
    let status = status_filter(
        q.status.as_deref(),
        RunStatus::parse,
        "queued, running, done, failed or cancelled",
    )?;
    let (rows, total) = s.store.runs(&tenant.id, status, page).await?;
    let items: Vec<Value> = rows
        .iter()
        .map(|r| {
            let mut v = run_view(r);
            if let Some(o) = v.as_object_mut() {
                o.remove("result");
            }
            v
        })
        .collect();
    Ok(Json(json!({
        "items": items, "total": total, "limit": page.limit, "offset": page.offset,
    })))
}

async fn load_run(s: &AppState, tenant: &str, id: &str) -> ApiResult<RunRow> {
    let n: i64 = id.parse().map_err(|_| ApiError::not_found("run", id))?;
    s.store
        .run(tenant, n)
        .await?
        .ok_or_else(|| ApiError::not_found("run", id))
}

pub async fn run(
    State(s): State<AppState>,
    Caller(tenant): Caller,
    Id(id): Id,
) -> ApiResult<Json<Value>> {
    let r = load_run(&s, &tenant.id, &id).await?;
    let mut v = run_view(&r);
    v["spec"] = serde_json::from_str(&r.spec).unwrap_or(Value::Null);
    v["model_hash"] = json!(r.model_hash);
    Ok(Json(v))
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StationQuery {
    pub station: String,
}

pub async fn run_histories(
    State(s): State<AppState>,
    Caller(tenant): Caller,
    Id(id): Id,
    QueryParams(q): QueryParams<StationQuery>,
) -> ApiResult<Json<Value>> {
    let r = load_run(&s, &tenant.id, &id).await?;
    Ok(Json(
        station_histories(&s.store, &tenant.id, &r, &q.station).await?,
    ))
}

#[derive(Default)]
struct Tally {
    studies: u64,
    reanalysis: u64,
    max_error: f64,
    sum_error: f64,
}

/// Per parameter over the tenant's completed studies: how many studies, how often a nonlinear
/// re-analysis was required, the largest and mean prediction error; worst first.
pub async fn ranking(
    State(s): State<AppState>,
    Caller(tenant): Caller,
    QueryParams(NoQuery {}): QueryParams<NoQuery>,
) -> ApiResult<Json<Value>> {
    let studies = s.store.completed_study_results(&tenant.id).await?;
    let mut by: BTreeMap<String, Tally> = BTreeMap::new();
    for (_, _, results) in &studies {
        let Ok(doc) = serde_json::from_str::<Value>(results) else {
            continue;
        };
        for p in doc["results"]["parameters"]
            .as_array()
            .into_iter()
            .flatten()
        {
            let name = p["label"]
                .as_str()
                .or_else(|| p["parameter"].as_str())
                .unwrap_or("?")
                .to_string();
            let e = p["max_error"].as_f64().unwrap_or(0.0);
            let t = by.entry(name).or_default();
            t.studies += 1;
            t.reanalysis += u64::from(p["verdict"] == "nonlinear re-analysis required");
            t.max_error = t.max_error.max(e);
            t.sum_error += e;
        }
    }
    let mut rows: Vec<(String, Tally)> = by.into_iter().collect();
    rows.sort_by(|a, b| b.1.max_error.total_cmp(&a.1.max_error).then(a.0.cmp(&b.0)));
    let items: Vec<Value> = rows
        .iter()
        .enumerate()
        .map(|(i, (name, t))| {
            json!({
                "rank": i + 1,
                "parameter": name,
                "studies": t.studies,
                "reanalysis_required": t.reanalysis,
                "max_error": t.max_error,
                "mean_max_error": t.sum_error / t.studies.max(1) as f64,
            })
        })
        .collect();
    Ok(Json(json!({ "studies": studies.len(), "items": items })))
}
