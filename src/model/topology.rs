//! Resolved indices of a validated model: nodes, elements and links as flat arrays.
//!
//! Built once by validation so that the solvers never look a name up or meet a dangling
//! reference.

use nalgebra::Vector3;

/// A node with its owning component, flattened over the whole model.
#[derive(Debug, Clone, PartialEq)]
pub struct NodeEntry {
    pub component: usize,
    /// Index of the node within its component.
    pub local: usize,
    pub position: Vector3<f64>,
}

/// A beam element with its end nodes resolved to flat node indices.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ElementEntry {
    pub component: usize,
    /// Index of the element within its component.
    pub local: usize,
    pub nodes: [usize; 2],
}

/// A lumped mass resolved to its flat node index.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct MassEntry {
    pub component: usize,
    pub local: usize,
    pub node: usize,
}

/// A rigid link between flat node indices.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct LinkEntry {
    pub connection: usize,
    pub master: usize,
    pub slave: usize,
}

/// A monitoring station resolved to a flat element index and end (0 = A, 1 = B).
#[derive(Debug, Clone, PartialEq)]
pub struct StationEntry {
    pub name: String,
    pub element: usize,
    pub end: usize,
    /// The station's own axes as rows in model axes (validated orthonormal, right-handed).
    pub axes: Option<[[f64; 3]; 3]>,
}

/// Flat, index-resolved view of a stick model.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Topology {
    pub nodes: Vec<NodeEntry>,
    pub elements: Vec<ElementEntry>,
    pub masses: Vec<MassEntry>,
    pub links: Vec<LinkEntry>,
    /// Flat indices of clamped nodes (empty for a free model).
    pub clamped: Vec<usize>,
    pub stations: Vec<StationEntry>,
    /// First flat node index of each component (nodes are numbered component by component).
    pub component_node_start: Vec<usize>,
}

impl Topology {
    /// Flat index of node `local` of component `component`.
    pub fn node_index(&self, component: usize, local: usize) -> usize {
        self.component_node_start[component] + local
    }
}
