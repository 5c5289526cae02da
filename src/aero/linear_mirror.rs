//! Mirror pairs of the linear strip blocks about the aircraft x–z plane. On a mirror-symmetric
//! state (vertical gust, symmetric motion, lags and controls) the image strip's inputs are the
//! mirror of its partner's, y′ = P_in·y, so its outputs are out′ = P_out·out: one strip of each
//! pair is evaluated and the other mirrored. A pair is accepted only when its blocks satisfy
//! B′ = P_out·B·P_in and ref′ = P_out·ref, so the identity is checked, not assumed. The scalars
//! (lag states, incidences, lifts, control) keep their sign in P: a pair whose normals mirror
//! into each other's opposite (twin fins) fails the check and is evaluated in full. Strips on
//! the plane (a fin) are their own image and always evaluated; their scalars are odd under the
//! mirror (a side-slip angle), which is why they are not checked against P.

use nalgebra::{SVector, Vector3, Vector6};

use super::strip_block::{
    COL_ACCELERATION, COL_CONTROL, COL_DISPLACEMENT, COL_GUST, COL_LAG, COL_VELOCITY, COLS,
    ROW_FORCE, ROW_LAG, ROW_LOADS, ROW_MOMENT, ROWS, StripBlock,
};
use super::strips::AeroStrips;

/// Mirror signs of a node block: translations (x, −y, z), rotations as pseudo-vectors
/// (−x, y, −z); of a vector (x, −y, z) and of a pseudo-vector (−x, y, −z).
const NODE: [f64; 6] = [1.0, -1.0, 1.0, -1.0, 1.0, -1.0];
const VECTOR: [f64; 3] = [1.0, -1.0, 1.0];
const PSEUDO: [f64; 3] = [-1.0, 1.0, -1.0];

/// Relative tolerance of the geometric pairing of leading edges (of the model size, as the
/// structure's node mirror map).
const PAIRING_TOLERANCE: f64 = 1e-6;

/// Relative tolerance of the block check (of the block's largest entry).
const TOLERANCE: f64 = 1e-9;

/// The mirror image of every strip (itself for a strip on the plane of symmetry).
#[derive(Debug, Clone, PartialEq)]
pub struct StripMirror {
    image: Vec<usize>,
}

impl StripMirror {
    /// Pairs each strip with the one whose leading edge is its mirror point, then checks the
    /// blocks; `None` unless every strip has an image that passes.
    pub(crate) fn of(strips: &AeroStrips, blocks: &[StripBlock]) -> Option<Self> {
        let list = strips.strips();
        let extent = list
            .iter()
            .map(|s| s.leading_edge.norm())
            .fold(1.0, f64::max);
        let tol = PAIRING_TOLERANCE * extent;
        let image: Vec<usize> = list
            .iter()
            .map(|s| {
                let target = s.leading_edge.component_mul(&Vector3::from(VECTOR));
                (0..list.len()).find(|&j| (list[j].leading_edge - target).norm() <= tol)
            })
            .collect::<Option<_>>()?;
        let paired = image.iter().enumerate().all(|(k, &i)| image[i] == k);
        let (p_in, p_out) = (input_signs(), output_signs());
        // A strip on the plane of symmetry is evaluated itself, so only pairs are checked.
        let mirrored = image
            .iter()
            .enumerate()
            .all(|(k, &i)| i == k || is_mirror(&blocks[k], &blocks[i], &p_in, &p_out));
        (paired && mirrored).then_some(StripMirror { image })
    }

    /// The image of strip `k`.
    pub fn image(&self, k: usize) -> usize {
        self.image[k]
    }

    /// Whether strip `k` is evaluated on a symmetric state: it is on the plane of symmetry or
    /// the first of its pair.
    pub fn is_representative(&self, k: usize) -> bool {
        self.image[k] >= k
    }
}

/// The mirror image of a node load [F; M].
pub fn mirror_node_load(f: &Vector6<f64>) -> Vector6<f64> {
    f.component_mul(&Vector6::from(NODE))
}

fn input_signs() -> SVector<f64, COLS> {
    let mut p = SVector::<f64, COLS>::repeat(1.0);
    for col in [COL_DISPLACEMENT, COL_VELOCITY, COL_ACCELERATION] {
        for i in 0..12 {
            p[col + i] = NODE[i % 6];
        }
    }
    for i in 0..3 {
        p[COL_GUST + i] = VECTOR[i];
    }
    // Lag states and the control deflection are scalars.
    const { assert!(COL_LAG + 4 == COL_GUST && COL_GUST + 3 == COL_CONTROL) };
    p
}

fn output_signs() -> SVector<f64, ROWS> {
    let mut p = SVector::<f64, ROWS>::repeat(1.0);
    for i in 0..12 {
        p[ROW_LOADS + i] = NODE[i % 6];
    }
    for i in 0..3 {
        p[ROW_FORCE + i] = VECTOR[i];
        p[ROW_MOMENT + i] = PSEUDO[i];
    }
    // Lag rates and the scalar outputs (lifts, angles) keep their sign.
    const { assert!(ROW_LAG + 4 == ROW_FORCE) };
    p
}

/// B′ = P_out·B·P_in and ref′ = P_out·ref to the tolerance, with the same control variable and
/// expansion point.
fn is_mirror(
    b: &StripBlock,
    image: &StripBlock,
    p_in: &SVector<f64, COLS>,
    p_out: &SVector<f64, ROWS>,
) -> bool {
    let scale = b
        .matrix
        .amax()
        .max(b.reference.amax())
        .max(f64::MIN_POSITIVE);
    let tol = TOLERANCE * scale;
    let matrix = (0..ROWS).all(|i| {
        (0..COLS)
            .all(|j| (image.matrix[(i, j)] - p_out[i] * p_in[j] * b.matrix[(i, j)]).abs() <= tol)
    });
    let reference =
        (0..ROWS).all(|i| (image.reference[i] - p_out[i] * b.reference[i]).abs() <= tol);
    matrix
        && reference
        && b.control == image.control
        && close(&b.reference_lag, &image.reference_lag)
        && close(&[b.reference_control], &[image.reference_control])
        && close(&[b.reference_airspeed], &[image.reference_airspeed])
}

fn close(a: &[f64], b: &[f64]) -> bool {
    a.iter()
        .zip(b)
        .all(|(x, y)| (x - y).abs() <= TOLERANCE * x.abs().max(y.abs()).max(1.0))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::aero::linear::LinearAero;
    use crate::aero::{AeroOptions, FlightCondition};

    fn gbj_operator() -> (AeroStrips, LinearAero) {
        let model = crate::reference::gbj(1).validate().expect("GBJ");
        let strips = AeroStrips::from_model(&model).expect("strips");
        let flight = FlightCondition {
            density: 1.225,
            airspeed: 140.0,
            attitude: 0.03,
        };
        let controls = vec![0.01; strips.controls().len()];
        let linear = LinearAero::new(&strips, &flight, &AeroOptions::default(), &controls);
        (strips, linear)
    }

    /// GBJ's wing and HTP strips pair across the plane of symmetry and its fin strips, on the
    /// plane, are their own images; every pair's blocks pass the mirror check.
    #[test]
    fn gbj_strips_pair_with_their_mirror_images() {
        let (strips, linear) = gbj_operator();
        let mirror = linear
            .mirror()
            .expect("GBJ's strip operator is mirror-symmetric");
        let list = strips.strips();
        let mut on_plane = 0;
        for (k, s) in list.iter().enumerate() {
            let i = mirror.image(k);
            assert_eq!(mirror.image(i), k);
            let p = list[i].leading_edge;
            assert!((p - s.leading_edge.component_mul(&Vector3::from(VECTOR))).norm() < 1e-9);
            if i == k {
                on_plane += 1;
                assert!(s.leading_edge.y.abs() < 1e-9, "strip {k} off the plane");
            }
        }
        assert!(
            on_plane > 0 && on_plane < list.len() / 2,
            "{on_plane} of {}",
            list.len()
        );
    }

    /// A strip whose block is not the mirror of its image's (one derivative changed by 1e-6 of
    /// the block) leaves the operator without mirror pairs.
    #[test]
    fn an_asymmetric_block_is_not_paired() {
        let (strips, linear) = gbj_operator();
        let mut blocks = linear.blocks().to_vec();
        let k = (0..blocks.len())
            .find(|&k| linear.mirror().is_some_and(|m| m.image(k) != k))
            .expect("a paired strip");
        let scale = blocks[k].matrix.amax();
        blocks[k].matrix[(ROW_LOADS + 2, COL_VELOCITY + 2)] += 1e-6 * scale;
        assert!(StripMirror::of(&strips, &blocks).is_none());
        assert!(StripMirror::of(&strips, linear.blocks()).is_some());
    }
}
