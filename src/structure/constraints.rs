//! Elimination of rigid links and clamps: every node's six DOFs expressed in the independent
//! DOFs by a master–slave transformation u_node = B·q_master (no penalty springs).
//!
//! For a slave at r from its master: u_s = u_m − [r]×θ_m, θ_s = θ_m; chains compose.

use std::collections::BTreeMap;

use nalgebra::{Matrix6, Vector3};

use crate::model::Topology;

/// How one node's six DOFs follow the independent DOFs.
#[derive(Debug, Clone, PartialEq)]
pub enum NodeDofs {
    /// The node owns six independent DOFs starting at this reduced index.
    Independent(usize),
    /// The node follows an independent node rigidly: u = B·q[first..first+6].
    Slave { first: usize, b: Box<Matrix6<f64>> },
    /// Fixed (clamped, or rigidly linked to a clamped node).
    Fixed,
}

/// Map from every model node to the reduced (independent, unconstrained) DOFs.
#[derive(Debug, Clone, PartialEq)]
pub struct DofMap {
    pub nodes: Vec<NodeDofs>,
    /// Number of reduced DOFs.
    pub len: usize,
    /// For each reduced node block (index/6), the model node that owns it.
    pub owners: Vec<usize>,
}

/// Rigid-link transformation for a slave at offset r from its master.
pub fn rigid_link(r: &Vector3<f64>) -> Matrix6<f64> {
    let mut b = Matrix6::identity();
    b.fixed_view_mut::<3, 3>(0, 3)
        .copy_from(&(-r.cross_matrix()));
    b
}

/// The link transformation of a node: [`rigid_link`] of a slave's offset, the identity for
/// an independent node (`None`).
pub fn link_matrix(offset: Option<Vector3<f64>>) -> Matrix6<f64> {
    offset.map_or(Matrix6::identity(), |r| rigid_link(&r))
}

impl DofMap {
    /// Builds the map of a validated topology (links acyclic, each slave linked once).
    pub fn new(topo: &Topology) -> DofMap {
        let master_of: BTreeMap<usize, usize> =
            topo.links.iter().map(|l| (l.slave, l.master)).collect();
        let n = topo.nodes.len();
        let mut nodes = vec![NodeDofs::Fixed; n];
        let mut owners = Vec::new();
        let mut len = 0;
        for (i, slot) in nodes.iter_mut().enumerate() {
            if master_of.contains_key(&i) || topo.clamped.contains(&i) {
                continue;
            }
            *slot = NodeDofs::Independent(len);
            owners.push(i);
            len += 6;
        }
        for &slave in master_of.keys() {
            let mut b = Matrix6::identity();
            let mut at = slave;
            while let Some(&m) = master_of.get(&at) {
                b *= rigid_link(&(topo.nodes[at].position - topo.nodes[m].position));
                at = m;
            }
            nodes[slave] = match nodes[at] {
                NodeDofs::Independent(first) => NodeDofs::Slave {
                    first,
                    b: Box::new(b),
                },
                _ => NodeDofs::Fixed,
            };
        }
        DofMap { nodes, len, owners }
    }

    /// First reduced index and transformation of a node, `None` if fixed.
    pub fn node_map(&self, node: usize) -> Option<(usize, Matrix6<f64>)> {
        match &self.nodes[node] {
            NodeDofs::Independent(first) => Some((*first, Matrix6::identity())),
            NodeDofs::Slave { first, b } => Some((*first, **b)),
            NodeDofs::Fixed => None,
        }
    }

    /// The six DOFs of a node (translations, rotations) from a reduced vector.
    pub fn node_displacement(&self, node: usize, q: &[f64]) -> [f64; 6] {
        match self.node_map(node) {
            Some((first, b)) => {
                let qn = nalgebra::Vector6::from_column_slice(&q[first..first + 6]);
                (b * qn).into()
            }
            None => [0.0; 6],
        }
    }
}
