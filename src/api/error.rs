//! The one error shape of the API: `{"error": {"code", "message", "path"?, "issues"?}}` with a
//! 4xx status for every caller mistake and 5xx only for the service's own failures.

use axum::Json;
use axum::http::StatusCode;
use axum::response::{IntoResponse, Response};
use serde::Serialize;

use crate::jobs::SubmissionError;
use crate::model::ValidationIssue;
use crate::store::StoreError;

/// An error response.
#[derive(Debug, Clone, PartialEq)]
pub struct ApiError {
    pub status: StatusCode,
    pub code: &'static str,
    pub message: String,
    pub path: Option<String>,
    pub issues: Vec<ValidationIssue>,
}

#[derive(Serialize)]
struct Body<'a> {
    error: Inner<'a>,
}

#[derive(Serialize)]
struct Inner<'a> {
    code: &'a str,
    message: &'a str,
    #[serde(skip_serializing_if = "Option::is_none")]
    path: Option<&'a str>,
    #[serde(skip_serializing_if = "<[_]>::is_empty")]
    issues: &'a [ValidationIssue],
}

impl ApiError {
    pub fn new(status: StatusCode, code: &'static str, message: impl Into<String>) -> ApiError {
        ApiError {
            status,
            code,
            message: message.into(),
            path: None,
            issues: Vec::new(),
        }
    }

    pub fn at(mut self, path: impl Into<String>) -> ApiError {
        self.path = Some(path.into());
        self
    }

    pub fn not_found(what: &str, id: &str) -> ApiError {
        ApiError::new(
            StatusCode::NOT_FOUND,
            "not_found",
            format!("no {what} {id:?} for this tenant"),
        )
    }

    pub fn bad_request(code: &'static str, message: impl Into<String>) -> ApiError {
        ApiError::new(StatusCode::BAD_REQUEST, code, message)
    }

    pub fn internal(message: impl Into<String>) -> ApiError {
        ApiError::new(StatusCode::INTERNAL_SERVER_ERROR, "internal", message)
    }
}

impl IntoResponse for ApiError {
    fn into_response(self) -> Response {
        let body = Body {
            error: Inner {
                code: self.code,
                message: &self.message,
                path: self.path.as_deref(),
                issues: &self.issues,
            },
        };
        (self.status, Json(body)).into_response()
    }
}

impl From<StoreError> for ApiError {
    fn from(e: StoreError) -> ApiError {
        tracing::error!("store: {e}");
        ApiError::new(
            StatusCode::SERVICE_UNAVAILABLE,
            "store_unavailable",
            "the result store failed; retry later",
        )
    }
}

impl From<SubmissionError> for ApiError {
    /// 400 for a text that is not JSON, 422 for everything else; the code and issues are the
    /// ones the CLI prints for the same document.
    fn from(e: SubmissionError) -> ApiError {
        let code = e.code();
        let issues = e.issues();
        let status = if code == crate::model::MALFORMED_JSON {
            StatusCode::BAD_REQUEST
        } else if matches!(e, SubmissionError::Encoding(_)) {
            StatusCode::INTERNAL_SERVER_ERROR
        } else {
            StatusCode::UNPROCESSABLE_ENTITY
        };
        ApiError {
            status,
            code,
            message: e.to_string(),
            path: issues.first().map(|i| i.path.clone()),
            issues,
        }
    }
}

/// Result of a handler.
pub type ApiResult<T> = Result<T, ApiError>;
