//! Mirror symmetry about the aircraft x–z plane and the classification of mode shapes.
//!
//! The mirror image of a displacement field takes node i to its mirror node i′ with
//! translations (ux, −uy, uz) and, rotations being pseudo-vectors, (−θx, θy, −θz).

use faer::Mat;
use nalgebra::{Vector3, Vector6};

use super::assembly::LinearStructure;
use super::modes::NormalModes;

/// Relative frequency difference under which modes form one (possibly mixed) cluster.
const CLUSTER_TOLERANCE: f64 = 1e-6;

/// Map from each node to its mirror-image node.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct MirrorMap {
    pub mirror: Vec<usize>,
}

/// Symmetry of one mode.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Symmetry {
    Symmetric,
    Antisymmetric,
    /// Mirror correlation between −0.99 and 0.99.
    Unclassified,
}

/// Mirror signs of the six DOFs of a block: (u_x, −u_y, u_z, −θ_x, θ_y, −θ_z).
pub(super) const MIRROR_SIGNS: [f64; 6] = [1.0, -1.0, 1.0, -1.0, 1.0, -1.0];

impl MirrorMap {
    /// The mirror map of a structure, if every node has a mirror node within `1e-6` of the
    /// model size (and the same lumped body, mirrored).
    pub fn of(s: &LinearStructure) -> Option<MirrorMap> {
        let extent = s
            .positions
            .iter()
            .map(|p| p.norm())
            .fold(0.0, f64::max)
            .max(1.0);
        let tol = 1e-6 * extent;
        let mut order: Vec<usize> = (0..s.positions.len()).collect();
        order.sort_by(|&a, &b| s.positions[a].x.total_cmp(&s.positions[b].x));
        let mut mirror = Vec::with_capacity(s.positions.len());
        for (i, p) in s.positions.iter().enumerate() {
            let target = Vector3::new(p.x, -p.y, p.z);
            let start = order.partition_point(|&j| s.positions[j].x < p.x - tol);
            let candidates: Vec<usize> = order[start..]
                .iter()
                .take_while(|&&j| s.positions[j].x <= p.x + tol)
                .copied()
                .filter(|&j| (s.positions[j] - target).norm() <= tol)
                .collect();
            // Coincident nodes (the two wing roots on the centre line) pair with each other.
            let found = candidates
                .iter()
                .copied()
                .find(|&j| j != i)
                .or(candidates.first().copied())?;
            mirror.push(found);
        }
        Some(MirrorMap { mirror })
    }

    /// Mass-weighted correlation of a reduced vector with its mirror image: +1 symmetric,
    /// −1 antisymmetric.
    pub fn correlation(&self, s: &LinearStructure, q: &[f64]) -> f64 {
        let (num, den) = self.forms(s, q, q);
        if den > 0.0 { num / den } else { 0.0 }
    }

    /// (Σ uᵢᵀ Mᵢ S u′ᵢ, Σ uᵢᵀ Mᵢ uᵢ) for fields a and b.
    fn forms(&self, s: &LinearStructure, a: &[f64], b: &[f64]) -> (f64, f64) {
        let mut num = 0.0;
        let mut den = 0.0;
        for (i, body) in s.bodies.iter().enumerate() {
            if body.mass == 0.0 && body.inertia.amax() == 0.0 {
                continue;
            }
            let m = body.mass_matrix();
            let ua = Vector6::from(s.dofs.node_displacement(i, a));
            let ub = Vector6::from(s.dofs.node_displacement(i, b));
            let ubm = Vector6::from(s.dofs.node_displacement(self.mirror[i], b));
            let mirrored = Vector6::from_fn(|k, _| MIRROR_SIGNS[k] * ubm[k]);
            num += (ua.transpose() * m * mirrored)[0];
            den += (ua.transpose() * m * ub)[0];
        }
        (num, den)
    }

    /// Rotates each cluster of (numerically) repeated frequencies so that its modes are
    /// eigenvectors of the mirror operator; the rigid-body modes form one cluster.
    pub fn separate_repeated_modes(&self, s: &LinearStructure, modes: &mut NormalModes) {
        let n = modes.omega.len();
        let mut start = 0;
        while start < n {
            let mut end = start + 1;
            if start < modes.rigid_body_count {
                end = modes.rigid_body_count;
            } else {
                while end < n
                    && (modes.omega[end] - modes.omega[start]).abs()
                        <= CLUSTER_TOLERANCE * modes.omega[start]
                {
                    end += 1;
                }
            }
            if end - start > 1 {
                self.rotate_cluster(s, modes, start, end);
            }
            start = end;
        }
    }

    fn rotate_cluster(
        &self,
        s: &LinearStructure,
        modes: &mut NormalModes,
        start: usize,
        end: usize,
    ) {
        let k = end - start;
        let cols: Vec<Vec<f64>> = (start..end).map(|j| column(&modes.shapes, j)).collect();
        let c = Mat::from_fn(k, k, |a, b| self.forms(s, &cols[a], &cols[b]).0);
        let c = Mat::from_fn(k, k, |a, b| 0.5 * (c[(a, b)] + c[(b, a)]));
        let Ok(evd) = c.self_adjoint_eigen(faer::Side::Lower) else {
            return;
        };
        let v = evd.U();
        let rows = modes.shapes.nrows();
        for b in 0..k {
            let mut rotated = vec![0.0; rows];
            for (a, col) in cols.iter().enumerate() {
                let w = v[(a, b)];
                rotated.iter_mut().zip(col).for_each(|(x, c)| *x += c * w);
            }
            for (r, x) in rotated.into_iter().enumerate() {
                modes.shapes[(r, start + b)] = x;
            }
        }
        if start >= modes.rigid_body_count {
            return;
        }
        // Rigid-body Rayleigh quotients follow the rotated shapes.
        let kq: Vec<f64> = (start..end)
            .map(|j| {
                let q = column(&modes.shapes, j);
                let kqv = &s.stiffness * Mat::from_fn(rows, 1, |i, _| q[i]);
                (0..rows)
                    .map(|i| q[i] * kqv[(i, 0)])
                    .sum::<f64>()
                    .abs()
                    .sqrt()
            })
            .collect();
        modes.omega[start..end].copy_from_slice(&kq);
    }

    /// The mirror-image independent block of every independent node block, if every image is
    /// independent and the map pairs blocks (an involution).
    pub fn block_images(&self, s: &LinearStructure) -> Option<Vec<usize>> {
        let mut block_of_node = vec![None; s.positions.len()];
        for (b, &node) in s.dofs.owners.iter().enumerate() {
            block_of_node[node] = Some(b);
        }
        let image: Vec<usize> = s
            .dofs
            .owners
            .iter()
            .map(|&node| block_of_node[self.mirror[node]])
            .collect::<Option<_>>()?;
        (0..image.len())
            .all(|b| image[image[b]] == b)
            .then_some(image)
    }

    /// Makes every classified elastic mode exactly symmetric or antisymmetric, φ ← (φ ± P·φ)/2
    /// (P the mirror image of a reduced vector), after separating repeated frequencies: the
    /// eigen-solver leaves a mirror defect of about 1e-8 in the shapes, and an operator built
    /// from them (the modal damping) must commute with the mirror for a symmetric response to
    /// stay symmetric. Does nothing if an independent node's image is not independent.
    pub fn symmetrise_modes(&self, s: &LinearStructure, modes: &mut NormalModes) {
        let Some(image) = self.block_images(s) else {
            return;
        };
        self.separate_repeated_modes(s, modes);
        let n = modes.shapes.nrows();
        for j in modes.rigid_body_count..modes.omega.len() {
            let q = column(&modes.shapes, j);
            let sign = match Self::classify(self.correlation(s, &q)) {
                Symmetry::Symmetric => 1.0,
                Symmetry::Antisymmetric => -1.0,
                Symmetry::Unclassified => continue,
            };
            for i in 0..n {
                let mirrored = MIRROR_SIGNS[i % 6] * q[6 * image[i / 6] + i % 6];
                modes.shapes[(i, j)] = 0.5 * (q[i] + sign * mirrored);
            }
        }
    }

    /// Symmetry class from a correlation.
    pub fn classify(correlation: f64) -> Symmetry {
        if correlation > 0.99 {
            Symmetry::Symmetric
        } else if correlation < -0.99 {
            Symmetry::Antisymmetric
        } else {
            Symmetry::Unclassified
        }
    }
}

/// Column j of a matrix as a vector.
pub fn column(m: &Mat<f64>, j: usize) -> Vec<f64> {
    (0..m.nrows()).map(|i| m[(i, j)]).collect()
}
