//! Flexible or rigid components (issue 16, `docs/design-deltas.md`): a rigid component's nodes
//! all follow one master node of it through the model's exact rigid links (master–slave
//! elimination u_s = u_m + θ_m × r, ARCHITECTURE "Rigid links are exact"), so no penalty
//! stiffness enters. Its beams stay: their mass is lumped at their nodes as before and their
//! lifting surfaces keep their strips; in rigid-body motion their strain, and so their
//! stiffness contribution, is zero.

use std::collections::BTreeSet;

use super::error::DeltaError;
use super::wing_box::element_lengths;
use crate::model::{Boundary, Component, Connection, ConnectionKind, NodeRef, StickModel};

/// Makes each selected component rigid at `rigid` = 1 (0 leaves it as it is); returns the
/// number of rigid links added and each component's master node.
pub(super) fn make_rigid(
    m: &mut StickModel,
    delta: usize,
    selected: &[usize],
    rigid: f64,
    warnings: &mut Vec<String>,
) -> Result<(usize, Vec<String>), DeltaError> {
    if rigid != 0.0 && rigid != 1.0 {
        return Err(DeltaError::InvalidValue {
            delta,
            field: "rigid",
            value: rigid,
            expected: "0 (flexible) or 1 (rigid), exactly",
        });
    }
    let mut masters = Vec::with_capacity(selected.len());
    let mut plans = Vec::with_capacity(selected.len());
    for (index, &ci) in selected.iter().enumerate() {
        let master = master_node(m, ci).map_err(|reason| DeltaError::CannotBeRigid {
            delta,
            index,
            name: m.components[ci].name.clone(),
            reason,
        })?;
        masters.push(m.components[ci].nodes[master].id.clone());
        plans.push((ci, master));
    }
    if rigid == 0.0 {
        return Ok((0, masters));
    }
    let mut names: BTreeSet<String> = m.connections.iter().map(|l| l.name.clone()).collect();
    let mut links = 0;
    for (ci, master) in plans {
        let c = &m.components[ci];
        if c.nodes.len() < 2 {
            warnings.push(format!(
                "delta {delta}: component \"{}\" has one node and is rigid already",
                c.name
            ));
        }
        for s in m
            .monitoring_stations
            .iter()
            .filter(|s| s.component == c.name)
        {
            warnings.push(format!(
                "delta {delta}: monitoring station \"{}\" is on rigid component \"{}\": its \
                 beam carries no strain, so its section loads read zero",
                s.name, c.name
            ));
        }
        let master_ref = NodeRef {
            component: c.name.clone(),
            node: c.nodes[master].id.clone(),
        };
        let mut new = Vec::with_capacity(c.nodes.len());
        for (k, n) in c.nodes.iter().enumerate() {
            if k == master {
                continue;
            }
            let mut name = format!("{}_rigid_{}", c.name, n.id);
            while names.contains(&name) {
                name.push('_');
            }
            names.insert(name.clone());
            new.push(Connection {
                name,
                kind: ConnectionKind::Rigid,
                master: master_ref.clone(),
                slave: NodeRef {
                    component: c.name.clone(),
                    node: n.id.clone(),
                },
            });
        }
        links += new.len();
        m.connections.extend(new);
    }
    Ok((links, masters))
}

/// The node of component `ci` every other node will follow: the one node that already follows
/// another (a connection's slave or a clamped node), else the node nearest the component's
/// centre of mass (of its nodes if it has no mass). Two dependent nodes cannot both follow it.
fn master_node(m: &StickModel, ci: usize) -> Result<usize, String> {
    let c = &m.components[ci];
    if c.nodes.is_empty() {
        return Err("it has no nodes".into());
    }
    let clamped: Vec<&NodeRef> = match &m.boundary {
        Boundary::Clamped { nodes } => nodes.iter().collect(),
        Boundary::Free => Vec::new(),
    };
    let dependent: Vec<usize> = c
        .nodes
        .iter()
        .enumerate()
        .filter(|(_, n)| {
            let is = |r: &NodeRef| r.component == c.name && r.node == n.id;
            m.connections.iter().any(|l| is(&l.slave)) || clamped.iter().any(|r| is(r))
        })
        .map(|(k, _)| k)
        .collect();
    match dependent.as_slice() {
        [] => Ok(nearest(c, centre(c))),
        [one] => Ok(*one),
        [a, b, ..] => Err(format!(
            "nodes \"{}\" and \"{}\" already follow other nodes (a connection's slave or a \
             clamp); one master node can carry one of them only",
            c.nodes[*a].id, c.nodes[*b].id
        )),
    }
}

/// Centre of mass of the component (distributed mass at element midpoints, lumped masses at
/// their CG), or the mean of its nodes if it has none.
fn centre(c: &Component) -> [f64; 3] {
    let at = |id: &str| c.nodes.iter().find(|n| n.id == id).map(|n| n.position);
    let mut sum = [0.0; 3];
    let mut total = 0.0;
    let mut add = |p: [f64; 3], w: f64| {
        for (s, x) in sum.iter_mut().zip(p) {
            *s += w * x;
        }
        total += w;
    };
    for (e, l) in c.elements.iter().zip(element_lengths(c)) {
        if let (Some(a), Some(b), Some(l)) = (at(&e.nodes[0]), at(&e.nodes[1]), l) {
            let w = (e.section.structural_mass + e.section.nonstructural_mass) * l;
            add([0, 1, 2].map(|i| 0.5 * (a[i] + b[i])), w);
        }
    }
    for lm in &c.masses {
        if let Some(p) = at(&lm.node) {
            add([0, 1, 2].map(|i| p[i] + lm.offset[i]), lm.mass);
        }
    }
    if total > 0.0 && total.is_finite() {
        return sum.map(|s| s / total);
    }
    let n = c.nodes.len() as f64;
    [0, 1, 2].map(|i| c.nodes.iter().map(|p| p.position[i]).sum::<f64>() / n)
}

/// Index of the node nearest `p` (the first of equals).
fn nearest(c: &Component, p: [f64; 3]) -> usize {
    let d2 = |q: [f64; 3]| (0..3).map(|i| (q[i] - p[i]).powi(2)).sum::<f64>();
    let mut best = 0;
    for (k, n) in c.nodes.iter().enumerate() {
        if d2(n.position) < d2(c.nodes[best].position) {
            best = k;
        }
    }
    best
}
