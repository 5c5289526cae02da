//! Checks of the references between components: clamped nodes and rigid connections, each
//! named by component and node and resolved to a flat node index.

use std::collections::BTreeMap;

use super::super::stick::{Boundary, NodeRef, StickModel};
use super::super::topology::LinkEntry;
use super::Validator;

/// What a node reference resolves against: component index by name, node index by id per
/// component, first flat node index per component.
pub(super) struct References<'a> {
    pub names: &'a BTreeMap<&'a str, usize>,
    pub node_ids: &'a [BTreeMap<&'a str, usize>],
    pub node_start: &'a [usize],
}

impl References<'_> {
    /// The flat node index of `r`, or the code, expectation and finding of why it has none.
    fn resolve(&self, r: &NodeRef) -> Result<usize, (&'static str, String, String)> {
        let ci = *self.names.get(r.component.as_str()).ok_or_else(|| {
            (
                "unknown_component",
                "the name of a component of this model".to_string(),
                format!("\"{}\"", r.component),
            )
        })?;
        let ni = *self.node_ids[ci].get(r.node.as_str()).ok_or_else(|| {
            (
                "unknown_node",
                format!("a node of component \"{}\"", r.component),
                format!("\"{}\"", r.node),
            )
        })?;
        Ok(self.node_start[ci] + ni)
    }
}

impl Validator {
    fn resolve_or_report(&mut self, refs: &References, path: String, r: &NodeRef) -> Option<usize> {
        match refs.resolve(r) {
            Ok(i) => Some(i),
            Err((code, expected, found)) => {
                let field = if code == "unknown_component" {
                    "component"
                } else {
                    "node"
                };
                self.error(format!("{path}.{field}"), code, &expected, found);
                None
            }
        }
    }

    /// The flat indices of the clamped nodes (none for a free model).
    pub(super) fn boundary(&mut self, m: &StickModel, refs: &References) -> Vec<usize> {
        let mut clamped = Vec::new();
        if let Boundary::Clamped { nodes } = &m.boundary {
            if nodes.is_empty() {
                self.error(
                    "$.boundary.nodes".into(),
                    "no_clamped_nodes",
                    "at least one clamped node",
                    "an empty list".into(),
                );
            }
            for (i, r) in nodes.iter().enumerate() {
                if let Some(n) = self.resolve_or_report(refs, format!("$.boundary.nodes[{i}]"), r) {
                    clamped.push(n);
                }
            }
        }
        clamped
    }

    /// The rigid links: a master other than the slave, a slave of one connection only and not
    /// clamped.
    pub(super) fn connections(
        &mut self,
        m: &StickModel,
        refs: &References,
        clamped: &[usize],
    ) -> Vec<LinkEntry> {
        let mut links = Vec::new();
        let mut slave_of: BTreeMap<usize, usize> = BTreeMap::new();
        for (i, c) in m.connections.iter().enumerate() {
            let path = format!("$.connections[{i}]");
            let master = self.resolve_or_report(refs, format!("{path}.master"), &c.master);
            let slave = self.resolve_or_report(refs, format!("{path}.slave"), &c.slave);
            let (Some(master), Some(slave)) = (master, slave) else {
                continue;
            };
            if master == slave {
                self.error(
                    format!("{path}.slave"),
                    "self_connection",
                    "a node other than the master",
                    "the master node itself".into(),
                );
                continue;
            }
            if slave_of.insert(slave, i).is_some() {
                self.error(
                    format!("{path}.slave"),
                    "slave_twice",
                    "a node that is the slave of one connection only",
                    "a node already dependent on another connection".into(),
                );
                continue;
            }
            if clamped.contains(&slave) {
                self.error(
                    format!("{path}.slave"),
                    "clamped_slave",
                    "a free node (a clamped node cannot also follow a master)",
                    "a clamped node".into(),
                );
                continue;
            }
            links.push(LinkEntry {
                connection: i,
                master,
                slave,
            });
        }
        links
    }
}
