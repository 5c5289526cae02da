//! The mirror-symmetric half of the DOF space of a structure symmetric about the x–z plane.
//!
//! Under a symmetric load a mirror-symmetric linear system keeps a symmetric solution, so its
//! Newton corrections solve S_s·δ_s = Qᵀ·b in the symmetric subspace and δ = Q·δ_s, with
//! Q (n × n_s) orthonormal: a mirror pair of node blocks (b, b′) gives the DOF k the column
//! (e_bk + s_k·e_b′k)/√2, a centre-line block keeps the DOFs the mirror leaves unchanged
//! (s_k = +1: u_x, u_z, θ_y) and holds the others at zero (s = mirror signs of
//! [`super::symmetry`]). This is the classical symmetric half model of a symmetric gust,
//! taken exactly from the full model's matrices: S_s = Qᵀ·S·Q has half the unknowns.
//!
//! The reduced space keeps six DOFs per representative block, so block-diagonal masses stay
//! block diagonal; the held centre-line DOFs get a unit diagonal and a zero right-hand side.

use faer::sparse::linalg::solvers::{Lu, SymbolicLu};
use faer::sparse::{SparseColMat, SymbolicSparseColMat, Triplet};
use nalgebra::Matrix6;

use super::assembly::LinearStructure;
use super::symmetry::{MIRROR_SIGNS, MirrorMap};

/// An operator counts as mirror-symmetric when |A_ij − s_i·s_j·A_i′j′| stays below this
/// fraction of max|A| (round-off of the assembly; the aerodynamic tangents of mirrored strips
/// agree to about 1e-14 of it).
const SYMMETRY_TOLERANCE: f64 = 1e-10;

/// The symmetric subspace Q of a mirror-symmetric structure and the reduced sparse pattern
/// of Qᵀ·A·Q for the structure's tangent pattern.
#[derive(Debug, Clone)]
pub struct SymmetricSubspace {
    /// Per full DOF: its reduced DOF and the coefficient Q_iI, `None` when held at zero.
    rows: Vec<Option<(usize, f64)>>,
    /// Per full DOF block: its representative (reduced) block.
    representative: Vec<usize>,
    /// Reduced DOF count n_s (six per representative block).
    reduced: usize,
    /// Per full CSC entry: the reduced CSC entry it adds to and Q_iI·Q_jJ.
    scatter: Vec<Option<(usize, f64)>>,
    /// Per full CSC entry: the CSC entry of its mirror image (i′, j′) and s_i·s_j.
    mirror_entry: Vec<usize>,
    entry_signs: Vec<f64>,
    /// Reduced CSC entries of the unit diagonal of the held DOFs.
    held: Vec<usize>,
    /// Reduced pattern and its symbolic LU (computed once).
    pattern: SymbolicSparseColMat<usize>,
    symbolic_lu: SymbolicLu<usize>,
}

impl SymmetricSubspace {
    /// The subspace of a structure whose independent node blocks are mirror images of each
    /// other, for matrices of the full `pattern`; `None` for an asymmetric structure.
    pub fn new(
        s: &LinearStructure,
        map: &MirrorMap,
        pattern: &SymbolicSparseColMat<usize>,
    ) -> Option<Self> {
        let image_block = map.block_images(s)?;
        let blocks = image_block.len();
        let n = 6 * blocks;
        let mut representative = vec![0; blocks];
        let mut count = 0;
        for b in 0..blocks {
            if image_block[b] >= b {
                representative[b] = count;
                count += 1;
            }
        }
        for b in 0..blocks {
            if image_block[b] < b {
                representative[b] = representative[image_block[b]];
            }
        }
        let half = std::f64::consts::FRAC_1_SQRT_2;
        let mut rows = vec![None; n];
        let mut image = vec![0; n];
        let mut held_dofs = Vec::new();
        for b in 0..blocks {
            let (partner, rep) = (image_block[b], representative[b]);
            for (k, &sign) in MIRROR_SIGNS.iter().enumerate() {
                let (i, reduced) = (6 * b + k, 6 * rep + k);
                image[i] = 6 * partner + k;
                rows[i] = match partner.cmp(&b) {
                    std::cmp::Ordering::Equal if sign > 0.0 => Some((reduced, 1.0)),
                    std::cmp::Ordering::Equal => {
                        held_dofs.push(reduced);
                        None
                    }
                    std::cmp::Ordering::Greater => Some((reduced, half)),
                    std::cmp::Ordering::Less => Some((reduced, sign * half)),
                };
            }
        }
        let reduced = 6 * count;
        let col_ptr = pattern.col_ptr();
        let row_idx = pattern.row_idx();
        let entry = |i: usize, j: usize| {
            let rows_j = &row_idx[col_ptr[j]..col_ptr[j + 1]];
            rows_j.binary_search(&i).ok().map(|p| col_ptr[j] + p)
        };
        let mut triplets: Vec<Triplet<usize, usize, f64>> = Vec::new();
        let mut mirror_entry = Vec::with_capacity(row_idx.len());
        let mut entry_signs = Vec::with_capacity(row_idx.len());
        for j in 0..n {
            for &i in &row_idx[col_ptr[j]..col_ptr[j + 1]] {
                mirror_entry.push(entry(image[i], image[j])?);
                entry_signs.push(MIRROR_SIGNS[i % 6] * MIRROR_SIGNS[j % 6]);
                if let (Some((ri, _)), Some((rj, _))) = (rows[i], rows[j]) {
                    triplets.push(Triplet::new(ri, rj, 0.0));
                }
            }
        }
        triplets.extend(held_dofs.iter().map(|&d| Triplet::new(d, d, 0.0)));
        let m = SparseColMat::try_new_from_triplets(reduced, reduced, &triplets).ok()?;
        let reduced_pattern = m.symbolic().to_owned().ok()?;
        let (rc, rr) = (reduced_pattern.col_ptr(), reduced_pattern.row_idx());
        let reduced_entry = |i: usize, j: usize| {
            let rows_j = &rr[rc[j]..rc[j + 1]];
            rows_j.binary_search(&i).ok().map(|p| rc[j] + p)
        };
        let mut scatter = Vec::with_capacity(row_idx.len());
        for j in 0..n {
            for &i in &row_idx[col_ptr[j]..col_ptr[j + 1]] {
                scatter.push(match (rows[i], rows[j]) {
                    (Some((ri, qi)), Some((rj, qj))) => Some((reduced_entry(ri, rj)?, qi * qj)),
                    _ => None,
                });
            }
        }
        let held = held_dofs
            .iter()
            .map(|&d| reduced_entry(d, d))
            .collect::<Option<_>>()?;
        let symbolic_lu = SymbolicLu::try_new(reduced_pattern.as_ref()).ok()?;
        Some(SymmetricSubspace {
            rows,
            representative,
            reduced,
            scatter,
            mirror_entry,
            entry_signs,
            held,
            pattern: reduced_pattern,
            symbolic_lu,
        })
    }

    /// Reduced DOF count n_s.
    pub fn reduced_len(&self) -> usize {
        self.reduced
    }

    /// Whether the matrix with these full-pattern values commutes with the mirror:
    /// A_ij = s_i·s_j·A_i′j′ on every entry, to round-off.
    pub fn is_symmetric(&self, values: &[f64]) -> bool {
        let scale = values.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        let tolerance = SYMMETRY_TOLERANCE * scale;
        values
            .iter()
            .zip(&self.mirror_entry)
            .zip(&self.entry_signs)
            .all(|((&a, &p), &sign)| (a - sign * values[p]).abs() <= tolerance)
    }

    /// Sparse LU of Qᵀ·A·Q for full-pattern values of A (check [`Self::is_symmetric`] first);
    /// `None` if the reduced matrix is singular.
    pub fn factorize(&self, values: &[f64]) -> Option<Lu<usize, f64>> {
        let mut reduced = vec![0.0; self.pattern.row_idx().len()];
        for (&a, target) in values.iter().zip(&self.scatter) {
            if let Some((p, q)) = *target {
                reduced[p] += q * a;
            }
        }
        for &p in &self.held {
            reduced[p] = 1.0;
        }
        let m = SparseColMat::new(self.pattern.clone(), reduced);
        Lu::try_new_with_symbolic(self.symbolic_lu.clone(), m.as_ref()).ok()
    }

    /// b_s = Qᵀ·b, with ‖b − Q·Qᵀ·b‖ (the part of b the subspace cannot represent).
    pub fn restrict(&self, b: &[f64]) -> (Vec<f64>, f64) {
        let mut out = vec![0.0; self.reduced];
        for (&v, row) in b.iter().zip(&self.rows) {
            if let Some((i, q)) = *row {
                out[i] += q * v;
            }
        }
        let mut outside = 0.0;
        for (i, row) in self.rows.iter().enumerate() {
            let kept = row.map_or(0.0, |(r, q)| q * out[r]);
            outside += (b[i] - kept).powi(2);
        }
        (out, outside.sqrt())
    }

    /// v ← Q·Qᵀ·v: the symmetric part of a full vector.
    pub fn project(&self, v: &mut [f64]) {
        let (reduced, _) = self.restrict(v);
        v.copy_from_slice(&self.expand(&reduced));
    }

    /// x = Q·x_s.
    pub fn expand(&self, x: &[f64]) -> Vec<f64> {
        self.rows
            .iter()
            .map(|row| row.map_or(0.0, |(i, q)| q * x[i]))
            .collect()
    }

    /// The 6×6 blocks of Qᵀ·M·Q for a block-diagonal M given by its full blocks:
    /// (M_b + S·M_b′·S)/2 for a pair, Π·M_b·Π on the centre line (Π keeps s_k = +1).
    pub fn restrict_blocks(&self, blocks: &[Matrix6<f64>]) -> Vec<Matrix6<f64>> {
        let mut out = vec![Matrix6::zeros(); self.reduced / 6];
        for (b, m) in blocks.iter().enumerate() {
            let rep = self.representative[b];
            let q = |k: usize| self.rows[6 * b + k].map_or(0.0, |(_, q)| q);
            for j in 0..6 {
                for i in 0..6 {
                    out[rep][(i, j)] += q(i) * m[(i, j)] * q(j);
                }
            }
        }
        out
    }
}
