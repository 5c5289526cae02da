//! The Nastran form of a model upload: `{"format": "nastran", "files": {name: text}, "main",
//! "extra", "mass", "components", "ignore", "name", "split"}` — the CLI's `flexloads import
//! nastran` over files sent in the body. `INCLUDE`s resolve among `files` only, never on the
//! server's disk; errors are 422 with the file, line and card in the message and the JSON path
//! of the file (or of the mapping's field) in `path`.

use std::collections::BTreeMap;

use axum::http::StatusCode;
use schemars::JsonSchema;
use serde::Deserialize;

use super::error::ApiError;
use crate::model::StickModel;
use crate::model::nastran::mapping::ComponentMap;
use crate::model::nastran::stick::{ImportError, ImportOptions, import_stick_model};
use crate::model::nastran::{BulkDeck, NastranError, ReadOptions, read_bulk_files};

/// Most elements a beam may be split into by an upload.
const MAX_SPLIT: usize = 64;

/// The only format besides a stick-model document.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, JsonSchema)]
#[serde(rename_all = "lowercase")]
pub enum UploadFormat {
    Nastran,
}

/// Bulk data to import as a stick model.
#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct NastranUpload {
    pub format: UploadFormat,
    /// Every file by the name `INCLUDE`s use (paths relative to each other).
    pub files: BTreeMap<String, String>,
    /// The deck to read first (its `INCLUDE`s pull in others).
    pub main: String,
    /// Further decks merged after `main` (aerodynamic, monitoring), in this order.
    #[serde(default)]
    pub extra: Vec<String>,
    /// Decks of CONM2 cards added to the masses (a mass case).
    #[serde(default)]
    pub mass: Vec<String>,
    /// The components mapping document (as `--components`).
    #[serde(default)]
    pub components: Option<ComponentMap>,
    /// Card names to skip knowingly.
    #[serde(default)]
    pub ignore: Vec<String>,
    /// Model name (default: the mapping's, else "Nastran import").
    #[serde(default)]
    pub name: Option<String>,
    /// Elements per beam (as `--split`).
    #[serde(default)]
    pub split: Option<usize>,
}

fn invalid(path: String, message: String) -> ApiError {
    ApiError::new(StatusCode::UNPROCESSABLE_ENTITY, "invalid_nastran", message).at(path)
}

fn file_path(name: &str) -> String {
    format!("$.files.{name}")
}

fn nastran_error(e: &NastranError, fallback: &str) -> ApiError {
    let file = e
        .source_line()
        .map_or_else(|| fallback.to_string(), |at| at.file.display().to_string());
    invalid(file_path(&file), e.to_string())
}

/// The stick model of an upload and the import's warnings (CPU-bound: run it off the async
/// threads).
pub fn import_upload(u: NastranUpload) -> Result<(StickModel, Vec<String>), ApiError> {
    let UploadFormat::Nastran = u.format;
    let options = u
        .ignore
        .iter()
        .fold(ReadOptions::default(), |o, name| o.ignore(name));
    let read = |name: &str, field: String| -> Result<BulkDeck, ApiError> {
        if !u.files.contains_key(name) {
            return Err(invalid(
                field,
                format!("\"{name}\": the name of one of the files in $.files"),
            ));
        }
        read_bulk_files(&u.files, name, &options).map_err(|e| nastran_error(&e, name))
    };
    let mut deck = read(&u.main, "$.main".into())?;
    for (k, name) in u.extra.iter().enumerate() {
        deck.append(read(name, format!("$.extra[{k}]"))?);
    }
    for (k, name) in u.mass.iter().enumerate() {
        let d = read(name, format!("$.mass[{k}]"))?;
        if let Some(c) = d.cards.iter().find(|c| c.name != "CONM2") {
            return Err(invalid(
                file_path(&c.origin.file.display().to_string()),
                format!(
                    "{}: {}: a mass deck ($.mass[{k}]) holds CONM2 cards only",
                    c.origin,
                    c.label()
                ),
            ));
        }
        deck.append(d);
    }
    let name = u
        .name
        .clone()
        .or_else(|| u.components.as_ref().and_then(|m| m.name.clone()));
    let options = ImportOptions {
        name,
        components: u.components.clone(),
    };
    let imported = import_stick_model(&deck, &options).map_err(|e| match &e {
        ImportError::Nastran(n) => nastran_error(n, &u.main),
        ImportError::Mapping { path, message } => {
            let at = format!("$.components{}", path.strip_prefix('$').unwrap_or(path));
            invalid(at.clone(), format!("{at}: {message}"))
        }
    })?;
    let mut model = imported.model;
    match u.split {
        None | Some(1) => {}
        Some(n) if (2..=MAX_SPLIT).contains(&n) => {
            model = model
                .split_beams(n)
                .map_err(|e| invalid("$.split".into(), e.to_string()))?;
        }
        Some(n) => {
            return Err(invalid(
                "$.split".into(),
                format!("$.split: expected 1 … {MAX_SPLIT} elements per beam, found {n}"),
            ));
        }
    }
    let mut warnings: Vec<String> = deck
        .ignored
        .iter()
        .map(|(card, n)| format!("skipped (ignore): {n} {card} card(s)"))
        .collect();
    warnings.extend(imported.warnings.iter().map(|w| w.to_string()));
    Ok((model, warnings))
}
