//! Normal modes K·φ = ω²·M·φ of the linear structure.
//!
//! A free model's six rigid-body modes are built geometrically (translations, rotations about
//! the CG) and split off exactly: the elastic problem is solved in their M-orthogonal
//! complement (Householder reflections of M·R), so a mechanism shows up as a failed Cholesky
//! and never hides among near-zero eigenvalues. Massless DOFs (no rotary inertia) have infinite
//! frequency and are dropped.

use faer::linalg::triangular_solve::{
    solve_lower_triangular_in_place, solve_upper_triangular_in_place,
};
use faer::{Mat, Par, Side};

use super::StructureError;
use super::assembly::LinearStructure;
use super::constraints::NodeDofs;
use super::lanczos::{LanczosWork, lowest_elastic_modes, mat_vec};

/// Eigenvalues μ = 1/ω² below this fraction of the largest are massless DOFs (ω → ∞).
const MASSLESS_FRACTION: f64 = 1e-12;

/// Above this many DOFs a limited number of modes comes from shift-invert Lanczos
/// (`lanczos.rs`); the dense solution's n³ time and n² memory (131 s of CPU for 6 000 DOFs)
/// are kept for small structures and for the full spectrum the modal damping needs.
pub const DENSE_MODES_MAX_DOFS: usize = 1200;

/// Normal modes, rigid-body modes first, then elastic modes by ascending frequency.
#[derive(Debug, Clone)]
pub struct NormalModes {
    /// Number of leading rigid-body modes (6 for a free model, 0 when clamped).
    pub rigid_body_count: usize,
    /// Circular frequencies [rad/s]; rigid-body values are their (round-off) Rayleigh quotients.
    pub omega: Vec<f64>,
    /// Mass-normalised shapes in the reduced DOFs, one column per mode.
    pub shapes: Mat<f64>,
}

/// Options of the modal analysis.
#[derive(Debug, Clone, Copy, Default)]
pub struct ModalAnalysis {
    /// Keep at most this many modes (all finite modes if `None`).
    pub max_modes: Option<usize>,
}

impl ModalAnalysis {
    /// Solves the eigenproblem of a linear structure: dense up to [`DENSE_MODES_MAX_DOFS`] or
    /// when every mode is asked for, else the `max_modes` lowest by Lanczos.
    pub fn solve(&self, s: &LinearStructure) -> Result<NormalModes, StructureError> {
        match self.max_modes {
            Some(count) if s.dof_count() > DENSE_MODES_MAX_DOFS => {
                Ok(self.solve_lanczos(s, count)?.0)
            }
            _ => self.solve_dense(s),
        }
    }

    /// The `count` lowest modes (rigid-body modes included) by shift-invert Lanczos, with the
    /// work it took.
    pub fn solve_lanczos(
        &self,
        s: &LinearStructure,
        count: usize,
    ) -> Result<(NormalModes, LanczosWork), StructureError> {
        let n = s.dof_count();
        let free = s.dofs.nodes.iter().all(|d| !matches!(d, NodeDofs::Fixed));
        let (mut omega, rigid) = if free {
            let r = rigid_body_vectors(s);
            let product = |a: &faer::sparse::SparseColMat<usize, f64>| {
                let mut out = Mat::<f64>::zeros(n, 6);
                for j in 0..6 {
                    let column: Vec<f64> = (0..n).map(|i| r[(i, j)]).collect();
                    for (i, v) in mat_vec(a, &column).into_iter().enumerate() {
                        out[(i, j)] = v;
                    }
                }
                r.transpose() * &out
            };
            let (omega, shapes) = rigid_body_modes(&product(&s.stiffness), &product(&s.mass), &r)?;
            (omega, Some(shapes))
        } else {
            (Vec::new(), None)
        };
        let rigid_count = omega.len();
        let elastic = count.saturating_sub(rigid_count);
        let (omega2, elastic_shapes, work) = lowest_elastic_modes(s, rigid.as_ref(), elastic)?;
        omega.extend(omega2.iter().map(|w2| w2.sqrt()));
        let mut shapes = Mat::<f64>::zeros(n, omega.len());
        if let Some(r) = &rigid {
            shapes.subcols_mut(0, rigid_count).copy_from(r);
        }
        shapes
            .subcols_mut(rigid_count, omega2.len())
            .copy_from(&elastic_shapes);
        Ok((
            NormalModes {
                rigid_body_count: rigid_count,
                omega,
                shapes,
            },
            work,
        ))
    }

    /// The dense generalised symmetric eigen-solution (every finite mode, then truncated).
    pub fn solve_dense(&self, s: &LinearStructure) -> Result<NormalModes, StructureError> {
        let n = s.dof_count();
        let k = s.stiffness.to_dense();
        let m = s.mass.to_dense();
        let free = s.dofs.nodes.iter().all(|d| !matches!(d, NodeDofs::Fixed));
        let (rigid_omega, rigid_shapes, reflectors) = if free {
            let r = rigid_body_vectors(s);
            let krr = r.transpose() * &k * &r;
            let mrr = r.transpose() * &m * &r;
            let (omega, shapes) = rigid_body_modes(&krr, &mrr, &r)?;
            let mut w = &m * &r;
            let reflectors = householder(&mut w);
            (omega, Some(shapes), reflectors)
        } else {
            (Vec::new(), None, Vec::new())
        };
        let nr = reflectors.len();
        let (mut kr, mut mr) = (k, m);
        for (j, v) in reflectors.iter().enumerate() {
            reflect_both_sides(&mut kr, j, v);
            reflect_both_sides(&mut mr, j, v);
        }
        let ne = n - nr;
        let k22 = kr.submatrix(nr, nr, ne, ne).to_owned();
        let m22 = mr.submatrix(nr, nr, ne, ne).to_owned();
        let llt = k22.llt(Side::Lower).map_err(|_| {
            StructureError::SingularStiffness(if free {
                "a zero-energy mechanism besides the six rigid-body modes".into()
            } else {
                "the clamped structure has a mechanism".into()
            })
        })?;
        let l = llt.L();
        // A = L⁻¹ M L⁻ᵀ, whose eigenvalues are μ = 1/ω².
        let mut x = m22;
        solve_lower_triangular_in_place(l, x.as_mut(), Par::Seq);
        let mut a = x.transpose().to_owned();
        solve_lower_triangular_in_place(l, a.as_mut(), Par::Seq);
        let a = Mat::from_fn(ne, ne, |i, j| 0.5 * (a[(i, j)] + a[(j, i)]));
        let evd = a
            .self_adjoint_eigen(Side::Lower)
            .map_err(|e| StructureError::Eigen(format!("{e:?}")))?;
        let mu = evd.S().column_vector();
        let u = evd.U();
        let mu_max = (0..ne).map(|i| mu[i]).fold(0.0_f64, f64::max);
        let mut order: Vec<usize> = (0..ne)
            .filter(|&i| mu[i] > MASSLESS_FRACTION * mu_max)
            .collect();
        order.sort_by(|&i, &j| mu[j].total_cmp(&mu[i]));
        if let Some(max) = self.max_modes {
            order.truncate(max.saturating_sub(rigid_omega.len()));
        }
        let mut omega = rigid_omega;
        let nm = omega.len() + order.len();
        let mut shapes = Mat::<f64>::zeros(n, nm);
        if let Some(rs) = &rigid_shapes {
            for j in 0..rs.ncols() {
                for i in 0..n {
                    shapes[(i, j)] = rs[(i, j)];
                }
            }
        }
        // y = L⁻ᵀ z, mass-normalised by 1/√μ, then back through the reflectors.
        let mut y = Mat::<f64>::from_fn(ne, order.len(), |i, c| u[(i, order[c])]);
        solve_upper_triangular_in_place(l.transpose(), y.as_mut(), Par::Seq);
        let first = omega.len();
        for (c, &i) in order.iter().enumerate() {
            omega.push((1.0 / mu[i]).sqrt());
            let scale = 1.0 / mu[i].sqrt();
            let mut full = vec![0.0; n];
            for r in 0..ne {
                full[nr + r] = y[(r, c)] * scale;
            }
            for (j, v) in reflectors.iter().enumerate().rev() {
                reflect_vector(&mut full, j, v);
            }
            for (r, value) in full.into_iter().enumerate() {
                shapes[(r, first + c)] = value;
            }
        }
        Ok(NormalModes {
            rigid_body_count: first,
            omega,
            shapes,
        })
    }
}

/// The six geometric rigid-body motions (x, y, z translations; rotations about the CG).
fn rigid_body_vectors(s: &LinearStructure) -> Mat<f64> {
    let cg = s.mass_properties().cg;
    let mut r = Mat::<f64>::zeros(s.dof_count(), 6);
    for (block, &node) in s.dofs.owners.iter().enumerate() {
        let first = 6 * block;
        let d = s.positions[node] - cg;
        for j in 0..3 {
            r[(first + j, j)] = 1.0;
            let mut axis = nalgebra::Vector3::zeros();
            axis[j] = 1.0;
            let u = axis.cross(&d);
            for i in 0..3 {
                r[(first + i, 3 + j)] = u[i];
            }
            r[(first + 3 + j, 3 + j)] = 1.0;
        }
    }
    r
}

/// Rigid-body modes as M-orthonormal combinations of R diagonalising Rᵀ·K·R.
/// `krr` = Rᵀ·K·R and `mrr` = Rᵀ·M·R.
fn rigid_body_modes(
    krr: &Mat<f64>,
    mrr: &Mat<f64>,
    r: &Mat<f64>,
) -> Result<(Vec<f64>, Mat<f64>), StructureError> {
    let llt = mrr
        .llt(Side::Lower)
        .map_err(|_| StructureError::SingularRigidBodyMass)?;
    let l = llt.L();
    let mut x = krr.clone();
    solve_lower_triangular_in_place(l, x.as_mut(), Par::Seq);
    let mut a = x.transpose().to_owned();
    solve_lower_triangular_in_place(l, a.as_mut(), Par::Seq);
    let a = Mat::from_fn(6, 6, |i, j| 0.5 * (a[(i, j)] + a[(j, i)]));
    let evd = a
        .self_adjoint_eigen(Side::Lower)
        .map_err(|e| StructureError::Eigen(format!("{e:?}")))?;
    let mut z = evd.U().to_owned();
    solve_upper_triangular_in_place(l.transpose(), z.as_mut(), Par::Seq);
    let lam = evd.S().column_vector();
    let omega = (0..6).map(|i| lam[i].abs().sqrt()).collect();
    Ok((omega, r * &z))
}

/// Householder QR of the n×p matrix `w` in place; returns unit reflector vectors v_j acting on
/// rows j.. (H_j = I − 2 v vᵀ), so that H_p⋯H_1·w is upper triangular.
fn householder(w: &mut Mat<f64>) -> Vec<Vec<f64>> {
    let (n, p) = (w.nrows(), w.ncols());
    let mut out = Vec::with_capacity(p);
    for j in 0..p {
        let norm = (j..n).map(|i| w[(i, j)] * w[(i, j)]).sum::<f64>().sqrt();
        let alpha = if w[(j, j)] > 0.0 { -norm } else { norm };
        let mut v: Vec<f64> = (j..n).map(|i| w[(i, j)]).collect();
        v[0] -= alpha;
        let vn = v.iter().map(|x| x * x).sum::<f64>().sqrt();
        if vn > 0.0 {
            v.iter_mut().for_each(|x| *x /= vn);
        }
        for c in j..p {
            let dot: f64 = (j..n).map(|i| v[i - j] * w[(i, c)]).sum();
            for i in j..n {
                w[(i, c)] -= 2.0 * v[i - j] * dot;
            }
        }
        out.push(v);
    }
    out
}

/// A ← H·A·H for the reflector acting on rows/columns j..
fn reflect_both_sides(a: &mut Mat<f64>, j: usize, v: &[f64]) {
    let n = a.nrows();
    for c in 0..n {
        let dot: f64 = (j..n).map(|i| v[i - j] * a[(i, c)]).sum();
        for i in j..n {
            a[(i, c)] -= 2.0 * v[i - j] * dot;
        }
    }
    for r in 0..n {
        let dot: f64 = (j..n).map(|i| a[(r, i)] * v[i - j]).sum();
        for i in j..n {
            a[(r, i)] -= 2.0 * dot * v[i - j];
        }
    }
}

fn reflect_vector(x: &mut [f64], j: usize, v: &[f64]) {
    let dot: f64 = v.iter().zip(&x[j..]).map(|(a, b)| a * b).sum();
    for (xi, vi) in x[j..].iter_mut().zip(v) {
        *xi -= 2.0 * dot * vi;
    }
}
