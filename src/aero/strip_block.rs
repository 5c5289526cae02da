//! One strip's linearised loads: the block `out = reference + B·y` of the first-order expansion
//! of its strip loads and lag rates about the expansion point, and the layout of its inputs y and
//! outputs (documented in [`super::linear`]).

use nalgebra::{SMatrix, SVector};

/// Inputs of a strip block.
pub const COLS: usize = 44;
/// Outputs of a strip block.
pub const ROWS: usize = 27;
/// First input column of each group.
pub const COL_DISPLACEMENT: usize = 0;
pub const COL_VELOCITY: usize = 12;
pub const COL_ACCELERATION: usize = 24;
pub const COL_LAG: usize = 36;
pub const COL_GUST: usize = 40;
pub const COL_CONTROL: usize = 43;
/// First output row of each group.
pub const ROW_LOADS: usize = 0;
pub const ROW_LAG: usize = 12;
pub const ROW_FORCE: usize = 16;
pub const ROW_MOMENT: usize = 19;
pub const ROW_CIRCULATORY: usize = 22;
pub const ROW_GUST_LIFT: usize = 23;
pub const ROW_APPARENT: usize = 24;
pub const ROW_INCIDENCE: usize = 25;
pub const ROW_GUST_ANGLE: usize = 26;

/// The linearised loads of one strip.
#[derive(Debug, Clone, PartialEq)]
pub struct StripBlock {
    /// Flat node indices of ends A and B.
    pub nodes: [usize; 2],
    /// Control variable of the strip, if any (column [`COL_CONTROL`]).
    pub control: Option<usize>,
    /// ∂out/∂y (layout in the module documentation).
    pub matrix: SMatrix<f64, ROWS, COLS>,
    /// Outputs at the expansion point.
    pub reference: SVector<f64, ROWS>,
    /// Lag states at the expansion point.
    pub reference_lag: [f64; 4],
    /// Control deflection at the expansion point.
    pub reference_control: f64,
    /// Airspeed seen by the strip at the expansion point (the free stream) [m/s].
    pub reference_airspeed: f64,
}
