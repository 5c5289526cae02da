//! The current configuration of a structure under finite rotations: node positions and
//! rotation matrices, updated multiplicatively (R ← exp(Δθ̃)·R; DESIGN §4).

use nalgebra::{Matrix3, Matrix6, Vector3};

use super::assembly::LinearStructure;
use super::constraints::NodeDofs;
use super::corotational::NodeState;
use super::rotation::{exp_map, log_map, orthonormalize};

/// Positions and total rotations of every model node.
#[derive(Debug, Clone, PartialEq)]
pub struct Configuration {
    pub nodes: Vec<NodeState>,
}

impl Configuration {
    /// The undeformed reference configuration.
    pub fn reference(s: &LinearStructure) -> Self {
        Configuration {
            nodes: s
                .positions
                .iter()
                .map(|x| NodeState {
                    x: *x,
                    r: Matrix3::identity(),
                })
                .collect(),
        }
    }

    /// Applies a reduced increment: translations add, rotations compose as spatial spins;
    /// slaves then follow their masters rigidly, x_s = x_m + R_m·(X_s − X_m), R_s = R_m.
    pub fn update(&mut self, s: &LinearStructure, dq: &[f64]) {
        for (block, &node) in s.dofs.owners.iter().enumerate() {
            let d = &dq[6 * block..6 * block + 6];
            let n = &mut self.nodes[node];
            n.x += Vector3::new(d[0], d[1], d[2]);
            n.r = orthonormalize(&(exp_map(&Vector3::new(d[3], d[4], d[5])) * n.r));
        }
        self.follow_masters(s);
    }

    /// Places every slave node on its master.
    pub fn follow_masters(&mut self, s: &LinearStructure) {
        for (i, d) in s.dofs.nodes.iter().enumerate() {
            if let NodeDofs::Slave { first, .. } = d {
                let m = s.dofs.owners[first / 6];
                let (xm, rm) = (self.nodes[m].x, self.nodes[m].r);
                self.nodes[i] = NodeState {
                    x: xm + rm * (s.positions[i] - s.positions[m]),
                    r: rm,
                };
            }
        }
    }

    /// Places every slave node on its master to first order (linear kinematics: the masters'
    /// rotation matrices stay at the reference and their small rotations θ are additive):
    /// x_s = X_s + u_m + θ_m × (X_s − X_m), the rigid link u_s = u_m − [r]×θ_m of `DofMap`.
    pub fn follow_masters_linear(&mut self, s: &LinearStructure, rotations: &[Vector3<f64>]) {
        for (i, d) in s.dofs.nodes.iter().enumerate() {
            if let NodeDofs::Slave { first, .. } = d {
                let m = s.dofs.owners[first / 6];
                let offset = s.positions[i] - s.positions[m];
                let u = self.nodes[m].x - s.positions[m];
                self.nodes[i].x = s.positions[i] + u + rotations[first / 6].cross(&offset);
            }
        }
    }

    /// Current rigid-link transformation of a slave (δu_s = δu_m − [r]×δw_m, δw_s = δw_m) with
    /// r its current offset from the master, or the identity for an independent node.
    pub fn link(
        &self,
        s: &LinearStructure,
        node: usize,
    ) -> Option<(usize, Matrix6<f64>, Option<Vector3<f64>>)> {
        self.link_offset(s, node)
            .map(|(first, r)| (first, super::constraints::link_matrix(r), r))
    }

    /// The first independent DOF of a node and, for a slave, its current offset r from the
    /// master ([`Configuration::link`] without the matrix).
    pub fn link_offset(
        &self,
        s: &LinearStructure,
        node: usize,
    ) -> Option<(usize, Option<Vector3<f64>>)> {
        match &s.dofs.nodes[node] {
            NodeDofs::Independent(first) => Some((*first, None)),
            NodeDofs::Slave { first, .. } => {
                let m = s.dofs.owners[first / 6];
                Some((*first, Some(self.nodes[node].x - self.nodes[m].x)))
            }
            NodeDofs::Fixed => None,
        }
    }

    /// Displacement of a node: translation and rotation vector log(R).
    pub fn displacement(&self, s: &LinearStructure, node: usize) -> [f64; 6] {
        let n = &self.nodes[node];
        let u = n.x - s.positions[node];
        let t = log_map(&n.r);
        [u.x, u.y, u.z, t.x, t.y, t.z]
    }

    /// True when every position and rotation is finite.
    pub fn is_finite(&self) -> bool {
        self.nodes
            .iter()
            .all(|n| n.x.iter().chain(n.r.iter()).all(|v| v.is_finite()))
    }
}
