//! The dashboard's files, compiled into the binary (no build step, no files read at run time).

use axum::Router;
use axum::extract::Path;
use axum::http::{StatusCode, header};
use axum::response::{IntoResponse, Response};
use axum::routing::get;

use crate::api::ApiError;

/// Name, media type and contents of every file under `/assets/`.
const FILES: &[(&str, &str, &str)] = &[
    ("app.js", JS, include_str!("assets/app.js")),
    ("api.js", JS, include_str!("assets/api.js")),
    ("chart.js", JS, include_str!("assets/chart.js")),
    ("format.js", JS, include_str!("assets/format.js")),
    ("models.js", JS, include_str!("assets/models.js")),
    ("planform.js", JS, include_str!("assets/planform.js")),
    ("analyses.js", JS, include_str!("assets/analyses.js")),
    ("studies.js", JS, include_str!("assets/studies.js")),
    (
        "study_figures.js",
        JS,
        include_str!("assets/study_figures.js"),
    ),
    ("runs.js", JS, include_str!("assets/runs.js")),
    ("ranking.js", JS, include_str!("assets/ranking.js")),
    (
        "style.css",
        "text/css; charset=utf-8",
        include_str!("assets/style.css"),
    ),
];

const JS: &str = "text/javascript; charset=utf-8";
const INDEX: &str = include_str!("assets/index.html");

/// `/` and `/assets/{name}`.
pub fn routes() -> Router {
    Router::new()
        .route("/", get(index))
        .route("/assets/{name}", get(asset))
}

async fn index() -> Response {
    file("text/html; charset=utf-8", INDEX)
}

async fn asset(Path(name): Path<String>) -> Response {
    match FILES.iter().find(|(n, _, _)| *n == name) {
        Some((_, media, body)) => file(media, body),
        // The API's error shape, as for any unknown path.
        None => ApiError::new(
            StatusCode::NOT_FOUND,
            "not_found",
            format!("no dashboard file {name:?}"),
        )
        .into_response(),
    }
}

/// A file the browser revalidates on every load (a new binary serves new pages at once).
fn file(media: &'static str, body: &'static str) -> Response {
    (
        [
            (header::CONTENT_TYPE, media),
            (header::CACHE_CONTROL, "no-cache"),
            (header::X_CONTENT_TYPE_OPTIONS, "nosniff"),
        ],
        body,
    )
        .into_response()
}

#[cfg(test)]
mod tests {
    use super::FILES;

    /// Every file of `assets/` is served, and every module a page imports is one of them.
    #[test]
    fn every_asset_is_served_and_every_import_resolves() {
        let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/src/dashboard/assets");
        let served: Vec<&str> = FILES.iter().map(|(n, _, _)| *n).collect();
        for entry in std::fs::read_dir(dir).expect("assets folder") {
            let path = entry.expect("entry").path();
            let name = path
                .file_name()
                .and_then(|n| n.to_str())
                .unwrap_or_default();
            if path.is_file() && name != "index.html" {
                assert!(served.contains(&name), "{name} is not in FILES");
            }
        }
        for (name, _, text) in FILES {
            for line in text.lines().filter(|l| l.starts_with("import ")) {
                let target = line
                    .split("from \"./")
                    .nth(1)
                    .and_then(|t| t.split('"').next())
                    .unwrap_or_else(|| panic!("{name}: an import not from ./: {line}"));
                assert!(
                    served.contains(&target),
                    "{name} imports {target}, not served"
                );
            }
        }
    }
}
