//! Request extractors with the API's error shape: JSON bodies read as one document each (the
//! issue of a malformed, mistyped or unknown field with its JSON path, in the CLI's words),
//! and the caller's tenant from its API key.

use axum::extract::{FromRequest, FromRequestParts, Request};
use axum::http::StatusCode;
use axum::http::request::Parts;
use serde::de::DeserializeOwned;

use super::AppState;
use super::error::ApiError;
use crate::store::Tenant;

/// The bytes of a body declared `Content-Type: application/json` (read by the handler with
/// [`crate::jobs::read_analysis`] or [`crate::jobs::read_study`], as the CLI reads a file).
pub struct JsonText(pub Vec<u8>);

impl FromRequest<AppState> for JsonText {
    type Rejection = ApiError;

    async fn from_request(req: Request, state: &AppState) -> Result<Self, ApiError> {
        let json = req
            .headers()
            .get(axum::http::header::CONTENT_TYPE)
            .and_then(|v| v.to_str().ok())
            .is_some_and(is_json_media_type);
        if !json {
            return Err(ApiError::new(
                StatusCode::UNSUPPORTED_MEDIA_TYPE,
                "unsupported_media_type",
                "expected a body with Content-Type: application/json",
            ));
        }
        read_body(req, state.limits.max_body_bytes)
            .await
            .map(JsonText)
    }
}

/// Whether a Content-Type value is the media type `application/json` (RFC 9110 §8.3.1: type
/// and subtype case-insensitive, optional whitespace, parameters such as `charset` allowed).
pub fn is_json_media_type(value: &str) -> bool {
    let essence = value.split(';').next().unwrap_or("").trim();
    essence.eq_ignore_ascii_case("application/json")
}

/// Reads at most `limit` bytes of the body. A larger body answers 413 — after reading (and
/// discarding) up to 4 × `limit`, so that the client, still sending, receives the answer
/// instead of a reset connection.
async fn read_body(req: Request, limit: usize) -> Result<Vec<u8>, ApiError> {
    use futures_util::StreamExt;
    let mut stream = req.into_body().into_data_stream();
    let mut body = Vec::new();
    let mut total = 0usize;
    while let Some(chunk) = stream.next().await {
        let chunk = chunk.map_err(|e| ApiError::bad_request("unreadable_body", e.to_string()))?;
        total = total.saturating_add(chunk.len());
        if total <= limit {
            body.extend_from_slice(&chunk);
        } else if total > limit.saturating_mul(4) {
            break;
        }
    }
    if total > limit {
        return Err(ApiError::new(
            StatusCode::PAYLOAD_TOO_LARGE,
            "body_too_large",
            format!("the request body exceeds {limit} bytes"),
        ));
    }
    Ok(body)
}

/// The tenant a request acts for.
pub struct Caller(pub Tenant);

impl FromRequestParts<AppState> for Caller {
    type Rejection = ApiError;

    async fn from_request_parts(parts: &mut Parts, state: &AppState) -> Result<Self, ApiError> {
        let header = parts
            .headers
            .get(axum::http::header::AUTHORIZATION)
            .map(|v| v.to_str().unwrap_or(""));
        match header {
            Some(h) => {
                let key = h.strip_prefix("Bearer ").unwrap_or("").trim();
                if key.is_empty() {
                    return Err(unauthorized("expected Authorization: Bearer <API key>"));
                }
                match state.store.tenant_for_key(key).await? {
                    Some(t) => Ok(Caller(t)),
                    None => Err(unauthorized("unknown or revoked API key")),
                }
            }
            None => match &state.anonymous {
                Some(t) => Ok(Caller(t.clone())),
                None => Err(unauthorized(
                    "this server requires an API key: Authorization: Bearer <key>",
                )),
            },
        }
    }
}

fn unauthorized(message: &str) -> ApiError {
    ApiError::new(StatusCode::UNAUTHORIZED, "unauthorized", message)
}

/// Query parameters of type `T` (unknown or mistyped parameters, or a control character in
/// one, are a 400 naming them).
pub struct QueryParams<T>(pub T);

impl<T: DeserializeOwned, S: Send + Sync> FromRequestParts<S> for QueryParams<T> {
    type Rejection = ApiError;

    async fn from_request_parts(parts: &mut Parts, _: &S) -> Result<Self, ApiError> {
        for pair in parts.uri.query().unwrap_or("").split('&') {
            let (key, value) = pair.split_once('=').unwrap_or((pair, ""));
            let name = percent_decode(key);
            if percent_decode(value).chars().any(char::is_control)
                || name.chars().any(char::is_control)
            {
                let shown: String = name.chars().filter(|c| !c.is_control()).collect();
                return Err(ApiError::bad_request(
                    "invalid_query",
                    format!("query parameter {shown:?} holds a control character"),
                )
                .at(format!("?{shown}")));
            }
        }
        axum::extract::Query::<T>::try_from_uri(&parts.uri)
            .map(|q| QueryParams(q.0))
            .map_err(|e| ApiError::bad_request("invalid_query", e.body_text()).at("?"))
    }
}

/// A query without parameters: any parameter is a 400 naming it.
#[derive(Debug, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NoQuery {}

/// The `{id}` of a path: a 400 in the API's error shape when it is not UTF-8 after
/// percent-decoding or holds a control character (no id the service issues has one).
pub struct Id(pub String);

impl<S: Send + Sync> FromRequestParts<S> for Id {
    type Rejection = ApiError;

    async fn from_request_parts(parts: &mut Parts, state: &S) -> Result<Self, ApiError> {
        let axum::extract::Path(id) =
            axum::extract::Path::<String>::from_request_parts(parts, state)
                .await
                .map_err(|e| ApiError::bad_request("invalid_path", e.body_text()).at("id"))?;
        if id.chars().any(char::is_control) {
            return Err(ApiError::bad_request(
                "invalid_path",
                "the id in the path holds a control character",
            )
            .at("id"));
        }
        Ok(Id(id))
    }
}

/// `application/x-www-form-urlencoded` decoding (`+` is a space, `%XX` a byte), lossy UTF-8.
fn percent_decode(s: &str) -> String {
    let bytes = s.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        let hex = |b: u8| (b as char).to_digit(16);
        match bytes[i] {
            b'+' => out.push(b' '),
            b'%' => {
                match (
                    bytes.get(i + 1).and_then(|&b| hex(b)),
                    bytes.get(i + 2).and_then(|&b| hex(b)),
                ) {
                    (Some(h), Some(l)) => {
                        out.push((h * 16 + l) as u8);
                        i += 2;
                    }
                    _ => out.push(b'%'),
                }
            }
            b => out.push(b),
        }
        i += 1;
    }
    String::from_utf8_lossy(&out).into_owned()
}

/// The page of `?limit=&offset=` (default 50 from 0; limit in 1..=max).
pub fn page(
    limit: Option<i64>,
    offset: Option<i64>,
    max: i64,
) -> Result<crate::store::Page, ApiError> {
    let limit = limit.unwrap_or(50);
    let offset = offset.unwrap_or(0);
    if !(1..=max).contains(&limit) {
        return Err(ApiError::bad_request(
            "invalid_query",
            format!("limit must be in 1..={max}, found {limit}"),
        )
        .at("?limit"));
    }
    if offset < 0 {
        return Err(ApiError::bad_request("invalid_query", "offset must be ≥ 0").at("?offset"));
    }
    Ok(crate::store::Page { limit, offset })
}

/// A `?status=` filter parsed by `parse`; `allowed` lists the accepted values for the message.
pub fn status_filter<T>(
    value: Option<&str>,
    parse: fn(&str) -> Option<T>,
    allowed: &str,
) -> Result<Option<T>, ApiError> {
    value
        .map(|x| {
            parse(x).ok_or_else(|| {
                ApiError::bad_request(
                    "invalid_query",
                    format!("status must be {allowed}, found {x:?}"),
                )
                .at("?status")
            })
        })
        .transpose()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn json_media_type_is_parsed_not_prefix_matched() {
        for yes in [
            "application/json",
            "APPLICATION/JSON",
            "Application/Json; charset=utf-8",
            " application/json ;charset=UTF-8",
        ] {
            assert!(is_json_media_type(yes), "{yes}");
        }
        for no in [
            "application/jsonx",
            "application/json-patch+json",
            "text/json",
            "application/",
            "",
        ] {
            assert!(!is_json_media_type(no), "{no}");
        }
    }

    #[test]
    fn query_values_are_percent_decoded() {
        assert_eq!(percent_decode("a%00b"), "a\0b");
        assert_eq!(percent_decode("a+b%2"), "a b%2");
        assert_eq!(percent_decode("%e2%82%ac"), "€");
    }
}
