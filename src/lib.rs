//! flexloads — gust-loads sensitivity of flexible aircraft, linear against geometrically
//! nonlinear. See ARCHITECTURE.md for the map of the crate.

pub mod aero;
pub mod analysis;
pub mod api;
pub mod dashboard;
pub mod jobs;
pub mod kinematics;
pub mod model;
pub mod reference;
pub mod store;
pub mod structure;
pub mod study;
