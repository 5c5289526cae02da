//! What every bulk-data writer shares: the range of Nastran IDs, the numbering of the
//! structure cards, the writer's error, and comment lines.

use super::bulk_writer::{Entry, Value};
use crate::model::ModelError;

/// Nastran IDs are below 10⁸ (QRG, GRID and element entries).
pub(crate) const MAX_ID: i64 = 99_999_999;

/// Why a model cannot be written.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ExportError {
    #[error(transparent)]
    Model(#[from] ModelError),
    /// Something the cards cannot express (JSON path of the model and why).
    #[error("{path}: {message}")]
    Unsupported { path: String, message: String },
}

pub(crate) fn unsupported(path: String, message: impl Into<String>) -> ExportError {
    ExportError::Unsupported {
        path,
        message: message.into(),
    }
}

/// The Nastran IDs of everything the structure cards number.
pub(crate) struct Ids {
    /// GRID ID per flat node.
    pub grid: Vec<i64>,
    /// CBAR ID per flat element.
    pub cbar: Vec<i64>,
    /// CONM2 ID per (component, local mass).
    pub conm2: Vec<Vec<i64>>,
    /// First ID above every GRID and element ID (aerodynamic boxes start there).
    pub above: i64,
}

/// A comment line (written through the card list so that it stays in place).
pub(crate) fn comment(text: &str) -> Entry {
    Entry {
        name: "$",
        fields: vec![Value::Text(text.to_string())],
    }
}
