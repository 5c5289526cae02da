//! The six section loads of a monitoring station in its own axes (like MONPNT1 with CD ≠ 0):
//! force and moment exerted by the outboard part on the inboard part at the station's end of
//! its element, taken from the element's axes to the station's by v_s = S·Rᵀ·v_e (S: station
//! axes as rows, R: the element's jig frame as rows). In nonlinear runs v_e is in the
//! co-rotated element frame, so the station frame turns with its element.

use nalgebra::{Matrix3, Vector3};
use serde::Serialize;

/// The rotation from a station's element axes (jig) to the station's axes: S·Rᵀ.
pub fn element_to_station(
    station_rows: &[[f64; 3]; 3],
    element_rotation: &Matrix3<f64>,
) -> Matrix3<f64> {
    let s = Matrix3::from_fn(|i, j| station_rows[i][j]);
    s * element_rotation.transpose()
}

/// Fx, Fy, Fz, Mx, My, Mz in the station's axes from force and moment in element axes.
pub fn station_components(
    to_station: &Matrix3<f64>,
    force: &Vector3<f64>,
    moment: &Vector3<f64>,
) -> [f64; 6] {
    let f = to_station * force;
    let m = to_station * moment;
    [f.x, f.y, f.z, m.x, m.y, m.z]
}

/// The six loads of a station in its own axes over time [N, N·m].
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct StationAxesHistory {
    pub fx: Vec<f64>,
    pub fy: Vec<f64>,
    pub fz: Vec<f64>,
    pub mx: Vec<f64>,
    pub my: Vec<f64>,
    pub mz: Vec<f64>,
}

impl StationAxesHistory {
    /// Appends one instant's components (Fx … Mz).
    pub fn push(&mut self, c: [f64; 6]) {
        for (series, value) in self.series_mut().into_iter().zip(c) {
            series.push(value);
        }
    }

    /// The six series in the order Fx, Fy, Fz, Mx, My, Mz.
    pub fn series(&self) -> [&Vec<f64>; 6] {
        [&self.fx, &self.fy, &self.fz, &self.mx, &self.my, &self.mz]
    }

    fn series_mut(&mut self) -> [&mut Vec<f64>; 6] {
        [
            &mut self.fx,
            &mut self.fy,
            &mut self.fz,
            &mut self.mx,
            &mut self.my,
            &mut self.mz,
        ]
    }
}
