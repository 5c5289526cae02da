//! The stick model: exchange types, units, validation and resolved topology (DESIGN §3).
//!
//! Owns the input format and its rules. Knows nothing of elements, matrices or solvers.

mod control_chars;
mod document;
mod error;
pub mod nastran;
mod planform;
mod schema_words;
mod section;
mod si_conversion;
mod split;
mod stick;
mod topology;
pub mod unit_loads;
mod units;
mod validate;

pub use control_chars::CONTROL_CHARACTER;
pub use document::{MALFORMED_JSON, coded, from_value, parse_json, read_document};
pub use error::{ModelError, ValidationIssue};
pub use planform::Planform;
pub use schema_words::path_text;
pub use schema_words::{Step, describe_schema, describe_value, schema_at};
pub use section::BoxProperties;
pub use stick::*;
pub use topology::{ElementEntry, LinkEntry, MassEntry, NodeEntry, StationEntry, Topology};
pub use units::UnitSystem;
pub use validate::{ValidatedModel, json_path, parse_and_validate};
