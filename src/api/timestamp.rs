//! Instants at the API boundary: the store keeps Unix milliseconds, the API shows RFC 3339 in
//! UTC with millisecond precision (`2026-12-22T03:45:12.345Z`); a filter takes either form.

use time::OffsetDateTime;
use time::format_description::well_known::Rfc3339;

use super::error::ApiError;

/// RFC 3339 text of a stored instant; `None` (JSON null) for one outside years 1–9999, which
/// the server never writes.
pub fn rfc3339(unix_ms: i64) -> Option<String> {
    let at = OffsetDateTime::from_unix_timestamp_nanos(i128::from(unix_ms) * 1_000_000).ok()?;
    at.format(&Rfc3339).ok()
}

/// A `?since=` / `?until=` value: RFC 3339 (any offset) or Unix milliseconds.
pub fn instant_filter(value: Option<&str>, name: &str) -> Result<Option<i64>, ApiError> {
    let Some(text) = value else {
        return Ok(None);
    };
    let refused = || {
        ApiError::bad_request(
            "invalid_query",
            format!("{name} must be an RFC 3339 date-time (e.g. 2026-12-22T03:45:12Z) or Unix milliseconds, found {text:?}"),
        )
        .at(format!("?{name}"))
    };
    if let Ok(ms) = text.parse::<i64>() {
        return Ok(Some(ms));
    }
    let at = OffsetDateTime::parse(text, &Rfc3339).map_err(|_| refused())?;
    i64::try_from(at.unix_timestamp_nanos().div_euclid(1_000_000))
        .map(Some)
        .map_err(|_| refused())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn milliseconds_round_trip_through_rfc3339() {
        for ms in [0_i64, 1, 999, 1_766_374_512_345, -1_000] {
            let text = rfc3339(ms).expect("in range");
            assert_eq!(
                instant_filter(Some(&text), "since").ok(),
                Some(Some(ms)),
                "{text}"
            );
        }
        assert_eq!(
            rfc3339(1_766_374_512_345).as_deref(),
            Some("2025-12-22T03:35:12.345Z")
        );
        assert_eq!(rfc3339(0).as_deref(), Some("1970-01-01T00:00:00Z"));
    }

    #[test]
    fn filters_take_offsets_and_milliseconds_and_name_what_they_refuse() {
        assert_eq!(
            instant_filter(Some("2025-12-22T04:35:12.345+01:00"), "since").ok(),
            Some(Some(1_766_374_512_345))
        );
        assert_eq!(instant_filter(Some("42"), "until").ok(), Some(Some(42)));
        assert_eq!(instant_filter(None, "until").ok(), Some(None));
        let e = instant_filter(Some("yesterday"), "since").expect_err("refused");
        assert!(format!("{e:?}").contains("RFC 3339"), "{e:?}");
    }
}
