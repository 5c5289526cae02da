//! Modal damping on the elastic modes of the reference configuration (DESIGN §4):
//! C = (M·Φ)·diag(2ζω)·(M·Φ)ᵀ, applied to the velocity with its rigid-body part removed, so that
//! rigid-body motion is never damped even far from the reference attitude.
//!
//! Stored exactly but compactly: M is block diagonal in the independent nodes, M_b = L_bᵀ·L_b
//! with L_b the rows √λ·vᵀ of the block's eigen-decomposition (massless directions dropped), so
//! C = Lᵀ·G·L with the dense core G = Ψ·diag(2ζω)·Ψᵀ, Ψ = L·Φ (r × r, r = rank M): one dense
//! product of the size of the massive DOFs per evaluation instead of two of n × modes.

use faer::Mat;
use nalgebra::{Matrix6, Vector3, Vector6};

use super::assembly::LinearStructure;
use super::mirror_subspace::SymmetricSubspace;
use super::modes::NormalModes;
use super::symmetry::MirrorMap;

/// Eigenvalues of a node's mass block below this fraction of its largest are massless.
const MASSLESS_FRACTION: f64 = 1e-13;

/// The factor L of the block-diagonal reduced mass, M = Lᵀ·L (r × n, r = rank M): per
/// independent node block the rows √λ·vᵀ of its eigen-decomposition, massless directions dropped.
#[derive(Debug, Clone)]
pub struct MassFactor {
    n: usize,
    /// Per independent node block: its rows of L (6 values each) and their first row in w = L·v.
    factors: Vec<(usize, Vec<[f64; 6]>)>,
    /// Rank of M (length of w).
    rank: usize,
}

impl MassFactor {
    fn new(blocks: &[Matrix6<f64>]) -> Self {
        let mut factors = Vec::with_capacity(blocks.len());
        let mut rank = 0;
        for m in blocks {
            let e = m.symmetric_eigen();
            let max = e.eigenvalues.amax();
            let mut order: Vec<usize> = (0..6)
                .filter(|&i| max > 0.0 && e.eigenvalues[i] > MASSLESS_FRACTION * max)
                .collect();
            order.sort_unstable();
            let rows: Vec<[f64; 6]> = order
                .iter()
                .map(|&i| {
                    let scale = e.eigenvalues[i].sqrt();
                    std::array::from_fn(|k| scale * e.eigenvectors[(k, i)])
                })
                .collect();
            factors.push((rank, rows));
            rank += factors.last().map_or(0, |f| f.1.len());
        }
        MassFactor {
            n: 6 * blocks.len(),
            factors,
            rank,
        }
    }

    /// r = rank M.
    pub fn rank(&self) -> usize {
        self.rank
    }

    /// w = L·v.
    pub fn apply(&self, v: &[f64]) -> Vec<f64> {
        let mut w = vec![0.0; self.rank];
        for (b, (first, rows)) in self.factors.iter().enumerate() {
            let vb = &v[6 * b..6 * b + 6];
            for (i, row) in rows.iter().enumerate() {
                w[first + i] = (0..6).map(|k| row[k] * vb[k]).sum();
            }
        }
        w
    }

    /// out += scale·Lᵀ·u.
    pub fn add_transpose(&self, u: &[f64], scale: f64, out: &mut [f64]) {
        for (b, (first, rows)) in self.factors.iter().enumerate() {
            for (i, row) in rows.iter().enumerate() {
                let value = scale * u[first + i];
                for k in 0..6 {
                    out[6 * b + k] += row[k] * value;
                }
            }
        }
    }

    /// Lᵀ as a dense n × r matrix.
    pub fn transpose_dense(&self) -> Mat<f64> {
        let mut lt = Mat::<f64>::zeros(self.n, self.rank);
        for (b, (first, rows)) in self.factors.iter().enumerate() {
            for (i, row) in rows.iter().enumerate() {
                for k in 0..6 {
                    lt[(6 * b + k, first + i)] = row[k];
                }
            }
        }
        lt
    }
}

/// Low-rank modal damping operator.
#[derive(Debug, Clone)]
pub struct ModalDamping {
    n: usize,
    /// 2ζᵢωᵢ of each damped mode.
    coefficients: Vec<f64>,
    /// M = LᵀL.
    mass: MassFactor,
    /// G = Ψ·diag(2ζω)·Ψᵀ (symmetrised), r × r.
    core: Mat<f64>,
    /// Remove the rigid-body part of the velocity first (free models).
    free: bool,
    /// 6×6 mass blocks of the independent nodes (the reduced M is block diagonal).
    blocks: Vec<Matrix6<f64>>,
    /// The damping in the symmetric half of the structure's DOF space, when set up.
    symmetric_half: Option<RestrictedDamping>,
}

impl ModalDamping {
    /// Damping ratio `ratio` on every elastic mode of `modes`; the shapes of a mirror-symmetric
    /// structure are first made exactly symmetric or antisymmetric, so that C commutes with
    /// the mirror to round-off (a symmetric gust then keeps a symmetric response).
    pub fn new(s: &LinearStructure, modes: &NormalModes, ratio: f64) -> Self {
        let n = s.dof_count();
        let symmetrised;
        let modes = match MirrorMap::of(s) {
            Some(mirror) => {
                let mut m = modes.clone();
                mirror.symmetrise_modes(s, &mut m);
                symmetrised = m;
                &symmetrised
            }
            None => modes,
        };
        let elastic: Vec<usize> = (modes.rigid_body_count..modes.omega.len()).collect();
        let coefficients: Vec<f64> = elastic
            .iter()
            .map(|&i| 2.0 * ratio * modes.omega[i])
            .collect();
        let blocks: Vec<Matrix6<f64>> = mass_blocks(s);
        let mass = MassFactor::new(&blocks);
        let rank = mass.rank;
        // Ψ·diag(√(2ζω)) column by column, then G = (ΨD½)(ΨD½)ᵀ.
        let mut psi = Mat::<f64>::zeros(rank, elastic.len());
        for (c, (&mode, &coef)) in elastic.iter().zip(&coefficients).enumerate() {
            let scale = coef.max(0.0).sqrt();
            let shape: Vec<f64> = (0..n).map(|i| modes.shapes[(i, mode)]).collect();
            for (i, w) in mass.apply(&shape).into_iter().enumerate() {
                psi[(i, c)] = w * scale;
            }
        }
        let g = &psi * psi.transpose();
        let core = Mat::from_fn(rank, rank, |i, j| 0.5 * (g[(i, j)] + g[(j, i)]));
        ModalDamping {
            n,
            coefficients,
            mass,
            core,
            free: modes.rigid_body_count > 0,
            blocks,
            symmetric_half: None,
        }
    }

    /// Keeps the damping restricted to the structure's symmetric subspace (model set-up, so
    /// that every symmetric run of the model shares it).
    pub fn with_symmetric_half(mut self, q: &SymmetricSubspace) -> Self {
        self.symmetric_half = Some(self.restricted(q));
        self
    }

    /// The damping restricted by [`ModalDamping::with_symmetric_half`].
    pub fn symmetric_half(&self) -> Option<&RestrictedDamping> {
        self.symmetric_half.as_ref()
    }

    /// Number of damped modes.
    pub fn mode_count(&self) -> usize {
        self.coefficients.len()
    }

    /// The mass factor L of C = Lᵀ·G·L.
    pub fn mass_factor(&self) -> &MassFactor {
        &self.mass
    }

    /// The dense core G of C = Lᵀ·G·L (r × r).
    pub fn core(&self) -> faer::MatRef<'_, f64> {
        self.core.as_ref()
    }

    /// Damping force C·v_el for spatial block velocities `v` ([u̇; ω] per independent node) of
    /// a structure whose independent nodes are at `positions`. `project` removes the rigid-body
    /// part first; it is needed only away from the reference attitude (nonlinear kinematics), as
    /// the reference rigid-body modes are M-orthogonal to the damped ones.
    pub fn force(&self, positions: &[Vector3<f64>], v: &[f64], project: bool) -> Vec<f64> {
        let projected;
        let v_el = if self.free && project {
            projected = remove_rigid_velocity(&self.blocks, positions, v);
            &projected
        } else {
            v
        };
        core_product(&self.mass, &self.core, v_el)
    }

    /// The damping restricted to the symmetric subspace Q of a mirror-symmetric structure:
    /// Qᵀ·C·Q = L_sᵀ·G_s·L_s with L_s the factor of Qᵀ·M·Q and G_s = Uᵀ·G·U, where
    /// U = L·Q·L_s⁺ has orthonormal columns (L·Q = U·L_s, as (L·Q)ᵀ·(L·Q) = L_sᵀ·L_s).
    pub fn restricted(&self, q: &SymmetricSubspace) -> RestrictedDamping {
        let mass = MassFactor::new(&q.restrict_blocks(&self.blocks));
        let mut u = Mat::<f64>::zeros(self.mass.rank, mass.rank);
        let mut x = vec![0.0; q.reduced_len()];
        for (b, (first, rows)) in mass.factors.iter().enumerate() {
            for (i, row) in rows.iter().enumerate() {
                // The row is √λ·vᵀ, so its pseudo-inverse column v/√λ is row/λ.
                let lambda: f64 = row.iter().map(|v| v * v).sum();
                x.iter_mut().for_each(|v| *v = 0.0);
                for k in 0..6 {
                    x[6 * b + k] = row[k] / lambda;
                }
                for (r, v) in self.mass.apply(&q.expand(&x)).into_iter().enumerate() {
                    u[(r, first + i)] = v;
                }
            }
        }
        let g = u.transpose() * &self.core * &u;
        let core = Mat::from_fn(mass.rank, mass.rank, |i, j| 0.5 * (g[(i, j)] + g[(j, i)]));
        RestrictedDamping { mass, core }
    }

    /// Adds `scale`·C to a dense n × n matrix (column-major, `a[i + n·j]`).
    pub fn add_to_dense(&self, a: &mut [f64], scale: f64) {
        let n = self.n;
        let lt = self.mass.transpose_dense();
        let c = &lt * &self.core * lt.transpose();
        for j in 0..n {
            for i in 0..n {
                a[i + n * j] += scale * c[(i, j)];
            }
        }
    }
}

/// Lᵀ·G·L·v of a compact damping operator.
fn core_product(mass: &MassFactor, core: &Mat<f64>, v: &[f64]) -> Vec<f64> {
    let w = mass.apply(v);
    let w = faer::MatRef::from_column_major_slice(&w, mass.rank, 1);
    let mut u = Mat::<f64>::zeros(mass.rank, 1);
    faer::linalg::matmul::matmul(
        u.as_mut(),
        faer::Accum::Replace,
        core.as_ref(),
        w,
        1.0,
        faer::Par::Seq,
    );
    let mut out = vec![0.0; mass.n];
    let u: Vec<f64> = (0..mass.rank).map(|i| u[(i, 0)]).collect();
    mass.add_transpose(&u, 1.0, &mut out);
    out
}

/// The modal damping in the symmetric subspace Q of a mirror-symmetric structure:
/// Qᵀ·C·Q = L_sᵀ·G_s·L_s ([`ModalDamping::restricted`]).
#[derive(Debug, Clone)]
pub struct RestrictedDamping {
    pub mass: MassFactor,
    pub core: Mat<f64>,
}

impl RestrictedDamping {
    /// C·v = Q·(Qᵀ·C·Q)·Qᵀ·v for a symmetric v (C commutes with the mirror).
    pub fn force(&self, q: &SymmetricSubspace, v: &[f64]) -> Vec<f64> {
        let (reduced, _) = q.restrict(v);
        q.expand(&core_product(&self.mass, &self.core, &reduced))
    }
}

/// The 6×6 diagonal blocks of the reduced mass matrix (it is block diagonal: lumped bodies).
fn mass_blocks(s: &LinearStructure) -> Vec<Matrix6<f64>> {
    let m = &s.mass;
    let col_ptr = m.symbolic().col_ptr();
    let row_idx = m.symbolic().row_idx();
    let val = m.val();
    let mut blocks = vec![Matrix6::<f64>::zeros(); s.dof_count() / 6];
    for c in 0..m.ncols() {
        for p in col_ptr[c]..col_ptr[c + 1] {
            let r = row_idx[p];
            debug_assert_eq!(r / 6, c / 6, "the reduced mass matrix is block diagonal");
            if r / 6 == c / 6 {
                blocks[c / 6][(r % 6, c % 6)] += val[p];
            }
        }
    }
    blocks
}

/// v − P·v with P the M-orthogonal projection on the rigid-body velocity fields of the current
/// node positions (translations, rotations about the mean position). M is block diagonal in the
/// independent nodes (lumped bodies), so the projection is assembled block by block.
fn remove_rigid_velocity(
    blocks: &[Matrix6<f64>],
    positions: &[Vector3<f64>],
    v: &[f64],
) -> Vec<f64> {
    let centre = positions.iter().sum::<Vector3<f64>>() / positions.len().max(1) as f64;
    // Rigid fields at a block: [I, −[d]×; 0, I] with d = x − centre.
    let field = |b: usize| -> Matrix6<f64> {
        let mut f = Matrix6::identity();
        f.fixed_view_mut::<3, 3>(0, 3)
            .copy_from(&(-(positions[b] - centre).cross_matrix()));
        f
    };
    let mut gram = Matrix6::<f64>::zeros();
    let mut rhs = Vector6::<f64>::zeros();
    for (b, m) in blocks.iter().enumerate() {
        let r = field(b);
        let mr = m * r;
        gram += r.transpose() * mr;
        rhs += mr.transpose() * Vector6::from_column_slice(&v[6 * b..6 * b + 6]);
    }
    let Some(coef) = gram.lu().solve(&rhs) else {
        return v.to_vec();
    };
    let mut out = v.to_vec();
    for b in 0..blocks.len() {
        let u = field(b) * coef;
        for k in 0..6 {
            out[6 * b + k] -= u[k];
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::structure::ModalAnalysis;

    /// The compact form equals the defining product (M·Φ)·diag(2ζω)·(M·Φ)ᵀ·v, Φ the
    /// mirror-symmetrised shapes.
    #[test]
    fn compact_form_equals_the_modal_product() {
        let model = crate::reference::gbj(1).validate().expect("valid");
        let s = LinearStructure::new(&model).expect("structure");
        let mut modes = ModalAnalysis::default().solve(&s).expect("modes");
        let d = ModalDamping::new(&s, &modes, 0.02);
        MirrorMap::of(&s)
            .expect("GBJ is symmetric")
            .symmetrise_modes(&s, &mut modes);
        let n = s.dof_count();
        let v: Vec<f64> = (0..n)
            .map(|i| ((i * 37 % 101) as f64 / 50.0) - 1.0)
            .collect();
        let mphi = &s.mass * &modes.shapes;
        let mut expected = vec![0.0; n];
        for j in modes.rigid_body_count..modes.omega.len() {
            let c = 2.0 * 0.02 * modes.omega[j];
            let eta: f64 = (0..n).map(|i| mphi[(i, j)] * v[i]).sum();
            for (i, e) in expected.iter_mut().enumerate() {
                *e += mphi[(i, j)] * c * eta;
            }
        }
        let got = d.force(&[], &v, false);
        let scale = expected.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
        for (g, e) in got.iter().zip(&expected) {
            assert!((g - e).abs() <= 1e-11 * scale, "{g} vs {e}");
        }
        let mut dense = vec![0.0; n * n];
        d.add_to_dense(&mut dense, 1.0);
        for (i, e) in expected.iter().enumerate() {
            let row: f64 = (0..n).map(|j| dense[i + n * j] * v[j]).sum();
            assert!((row - e).abs() <= 1e-11 * scale, "{row} vs {e}");
        }
        assert_eq!(d.mode_count(), modes.omega.len() - modes.rigid_body_count);
    }

    /// With symmetrised shapes C commutes with the mirror: a symmetric velocity field gets a
    /// symmetric damping force (the eigen-solver's shapes left a part of 1.5e-8 outside), and
    /// the restricted operator Qᵀ·C·Q gives the same force.
    #[test]
    fn damping_commutes_with_the_mirror() {
        let model = crate::reference::gbj(1).validate().expect("valid");
        let s = LinearStructure::new(&model).expect("structure");
        let modes = ModalAnalysis::default().solve(&s).expect("modes");
        let d = ModalDamping::new(&s, &modes, 0.02);
        let structure = crate::structure::NonlinearStructure::new(s).expect("pattern");
        let q = structure.symmetric_subspace().expect("GBJ is symmetric");
        let reduced: Vec<f64> = (0..q.reduced_len())
            .map(|i| ((i * 37 % 101) as f64 / 50.0) - 1.0)
            .collect();
        let v = q.expand(&reduced);
        let full = d.force(&[], &v, false);
        let norm = full.iter().map(|x| x * x).sum::<f64>().sqrt();
        assert!(
            q.restrict(&full).1 <= 1e-12 * norm,
            "outside {}",
            q.restrict(&full).1
        );
        let restricted = d.restricted(q).force(q, &v);
        for (a, b) in restricted.iter().zip(&full) {
            assert!((a - b).abs() <= 1e-11 * norm, "{a} vs {b}");
        }
    }
}
