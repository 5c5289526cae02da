//! Why a deck cannot become a stick model: a card the reader or converter refuses, or a
//! components mapping that does not fit the deck.

use super::error::NastranError;

/// Why a deck cannot become a stick model.
#[derive(Debug, thiserror::Error)]
pub enum ImportError {
    /// A card that cannot be read or converted (file, line, card and why).
    #[error(transparent)]
    Nastran(#[from] NastranError),
    /// A mapping document that is malformed or inconsistent with the deck.
    #[error("components mapping {path}: {message}")]
    Mapping { path: String, message: String },
}
