//! Nastran bulk data: a reader that turns small-, large- and free-field entries (with their
//! continuations, comments and `INCLUDE`s) into cards with exact source positions, and a typed
//! layer for the structural cards (GRID, CORD1R/CORD2R, CONM2, CONM1, CBAR, CBEAM, PBAR,
//! PBARL, PBEAM, MAT1, RBE2, RBAR) with the lumped mass properties.
//! Source: MSC Nastran Quick Reference Guide, "Bulk Data Entries", "INCLUDE" and each entry.
//!
//! The reader keeps every card; which ones a later stage supports is for that stage to say.

mod aero;
mod aero_cards;
mod bar_ends;
mod beam_cards;
mod bulk_writer;
mod card;
mod cards;
pub mod components;
mod conm1;
mod coord;
mod deck;
mod error;
pub mod export;
mod export_aero;
mod export_ids;
mod export_stations;
mod field;
mod import_error;
mod include;
mod line;
mod mapped_surfaces;
pub mod mapping;
mod mass;
mod members;
mod model;
mod monitoring;
mod names;
mod panels;
mod pbarl;
mod rbar;
pub mod stick;
mod surfaces;

pub use card::{Card, FieldSpan};
pub use cards::{BarOrientation, Cbar, Components, Conm2, Grid, Mat1, Pbar, Rbe2};
pub use conm1::rigid_body as conm1_rigid_body;
pub use coord::{CoordDef, Cord1r, Cord2r, Frame};
pub use deck::{BulkDeck, ReadOptions, read_bulk, read_bulk_files, read_bulk_str, read_bulk_with};
pub use error::{FieldError, NastranError, SourceLine, Warning};
pub use export::{ExportError, Exported, export_stick_model};
pub use field::{Field, parse_int, parse_real};
pub use mass::{MassProperties, PlacedMass, conm2_mass};
pub use model::StructuralModel;
pub use pbarl::{SHAPES as PBARL_SHAPES, SectionConstants, section_constants};
