//! Components of an imported deck: from the mapping document (`--components MAP.json`) or,
//! without one, inferred from CBAR connectivity and RBE2 links and typed by their geometry.

use std::collections::{BTreeMap, BTreeSet};

use super::import_error::ImportError;
pub use super::mapping::{ComponentMap, IdItem, MappedComponent};
use super::model::StructuralModel;
use crate::model::{Airfoil, ComponentKind};

/// A component as the conversion plans it.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Planned {
    pub name: String,
    pub kind: ComponentKind,
    /// Its grids that become nodes.
    pub grids: BTreeSet<i64>,
    /// CAERO1 items of the mapping with their JSON paths.
    pub caero: Vec<(String, IdItem)>,
    pub airfoil: Option<Airfoil>,
}

fn mapping(path: String, message: impl Into<String>) -> ImportError {
    ImportError::Mapping {
        path,
        message: message.into(),
    }
}

/// The components of `model` whose nodes are `nodes`: from `map`, or inferred.
pub(crate) fn plan(
    model: &StructuralModel,
    nodes: &BTreeSet<i64>,
    map: Option<&ComponentMap>,
) -> Result<Vec<Planned>, ImportError> {
    match map {
        Some(m) => from_map(model, nodes, m),
        None => infer(model, nodes),
    }
}

fn from_map(
    model: &StructuralModel,
    nodes: &BTreeSet<i64>,
    map: &ComponentMap,
) -> Result<Vec<Planned>, ImportError> {
    let mut names: BTreeMap<&str, usize> = BTreeMap::new();
    let mut owner: BTreeMap<i64, (usize, String)> = BTreeMap::new();
    let mut out = Vec::new();
    for (ci, c) in map.components.iter().enumerate() {
        let base = format!("$.components[{ci}]");
        if c.name.trim().is_empty() {
            return Err(mapping(
                format!("{base}.name"),
                "a non-empty component name",
            ));
        }
        if let Some(first) = names.insert(c.name.as_str(), ci) {
            return Err(mapping(
                format!("{base}.name"),
                format!(
                    "\"{}\" is already the name of $.components[{first}]",
                    c.name
                ),
            ));
        }
        let mut grids = BTreeSet::new();
        for (k, item) in c.grids.iter().enumerate() {
            let path = format!("{base}.grids[{k}]");
            let ids = item
                .select(model.grids.keys(), "GRID")
                .map_err(|m| mapping(path.clone(), m))?;
            for g in ids.into_iter().filter(|g| nodes.contains(g)) {
                claim(&mut owner, &mut grids, (ci, g), &path)?;
            }
        }
        for (k, item) in c.pbar.iter().enumerate() {
            let path = format!("{base}.pbar[{k}]");
            item.select(model.pbar.keys(), "PBAR")
                .map_err(|m| mapping(path.clone(), m))?;
            for bar in model.cbar.values().filter(|b| item.contains(b.pid)) {
                for g in [bar.ga, bar.gb] {
                    claim(&mut owner, &mut grids, (ci, g), &path)?;
                }
            }
        }
        let caero = c
            .caero
            .iter()
            .enumerate()
            .map(|(k, item)| (format!("{base}.caero[{k}]"), *item))
            .collect();
        out.push(Planned {
            name: c.name.clone(),
            kind: c.kind,
            grids,
            caero,
            airfoil: c.airfoil.clone(),
        });
    }
    let missing: Vec<i64> = nodes
        .iter()
        .filter(|g| !owner.contains_key(g))
        .copied()
        .collect();
    if let Some(first) = missing.first() {
        return Err(mapping(
            "$.components".into(),
            format!(
                "every grid used by a CBAR, CONM2, RBE2 or SPC in one component; GRID {first} \
                 (and {} more) is in none",
                missing.len() - 1
            ),
        ));
    }
    Ok(out)
}

fn claim(
    owner: &mut BTreeMap<i64, (usize, String)>,
    grids: &mut BTreeSet<i64>,
    (ci, g): (usize, i64),
    path: &str,
) -> Result<(), ImportError> {
    match owner.get(&g) {
        Some((c, _)) if *c == ci => Ok(()),
        Some((_, first)) => Err(mapping(
            path.to_string(),
            format!("GRID {g} is already in a component ({first})"),
        )),
        None => {
            owner.insert(g, (ci, path.to_string()));
            grids.insert(g);
            Ok(())
        }
    }
}

struct UnionFind(BTreeMap<i64, i64>);

impl UnionFind {
    fn find(&mut self, g: i64) -> i64 {
        let mut r = g;
        while let Some(&p) = self.0.get(&r) {
            if p == r {
                break;
            }
            r = p;
        }
        self.0.insert(g, r);
        r
    }
    fn union(&mut self, a: i64, b: i64) {
        let (ra, rb) = (self.find(a), self.find(b));
        if ra != rb {
            self.0.insert(ra.max(rb), ra.min(rb));
        }
    }
}

/// Groups: grids joined by CBARs; grids without beams joined by RBE2s (a rigid fuselage);
/// RBE2-dependent grids of a beam grid join it (rib points) unless they carry CONM2s (engines).
fn infer(model: &StructuralModel, nodes: &BTreeSet<i64>) -> Result<Vec<Planned>, ImportError> {
    let beam: BTreeSet<i64> = model.cbar.values().flat_map(|b| [b.ga, b.gb]).collect();
    let massive: BTreeSet<i64> = model.conm2.values().map(|m| m.g).collect();
    let mut uf = UnionFind(nodes.iter().map(|&g| (g, g)).collect());
    for b in model.cbar.values() {
        uf.union(b.ga, b.gb);
    }
    let mut pods = BTreeSet::new();
    let mut tied = BTreeSet::new();
    for r in model.rbe2.values() {
        let free: Vec<i64> = r.gm.iter().copied().filter(|g| !beam.contains(g)).collect();
        tied.extend(r.gm.iter().copied().chain([r.gn]));
        if !beam.contains(&r.gn) {
            free.iter().for_each(|&g| uf.union(r.gn, g));
        } else if free.iter().any(|g| massive.contains(g)) {
            free.windows(2).for_each(|w| uf.union(w[0], w[1]));
            pods.extend(free);
        } else {
            free.iter().for_each(|&g| uf.union(r.gn, g));
        }
    }
    for m in model.conm2.values() {
        if !beam.contains(&m.g) && !tied.contains(&m.g) {
            return Err(ImportError::Nastran(super::NastranError::Card {
                at: m.origin.clone(),
                card: format!("{} {}", m.card, m.eid),
                message: format!(
                    "its GRID {} is connected to nothing (no CBAR, CBEAM, RBE2 or RBAR uses it)",
                    m.g
                ),
            }));
        }
    }
    let mut groups: BTreeMap<i64, BTreeSet<i64>> = BTreeMap::new();
    for &g in nodes {
        groups.entry(uf.find(g)).or_default().insert(g);
    }
    let position = |g: &i64| model.grid_position(*g).unwrap_or([0.0; 3]);
    let stats: Vec<Group> = groups
        .into_values()
        .map(|grids| {
            let beam_grids: Vec<i64> = grids.iter().copied().filter(|g| beam.contains(g)).collect();
            let has_beam = !beam_grids.is_empty();
            let shape: Vec<[f64; 3]> = if has_beam {
                beam_grids.iter().map(position).collect()
            } else {
                grids.iter().map(position).collect()
            };
            let pod = !has_beam && grids.iter().any(|g| pods.contains(g));
            Group::new(grids, &shape, has_beam, pod)
        })
        .collect();
    let extent = stats.iter().fold(0.0f64, |e, g| {
        e.max(g.size.iter().fold(0.0, |a, b| a.max(*b)))
    });
    Ok(name_groups(classify(stats), extent))
}

struct Group {
    grids: BTreeSet<i64>,
    size: [f64; 3],
    centre: [f64; 3],
    has_beam: bool,
    pod: bool,
    kind: ComponentKind,
}

impl Group {
    fn new(grids: BTreeSet<i64>, points: &[[f64; 3]], has_beam: bool, pod: bool) -> Group {
        let mut lo = [f64::INFINITY; 3];
        let mut hi = [f64::NEG_INFINITY; 3];
        let mut centre = [0.0; 3];
        for p in points {
            for k in 0..3 {
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
                centre[k] += p[k] / points.len() as f64;
            }
        }
        Group {
            grids,
            size: std::array::from_fn(|k| (hi[k] - lo[k]).max(0.0)),
            centre,
            has_beam,
            pod,
            kind: ComponentKind::Other,
        }
    }
}

/// Kinds by geometry: a beam line along x is a fuselage, a vertical one a vertical tail, the
/// lateral ones of the largest span wings and the smaller ones aft of them horizontal tails.
fn classify(mut groups: Vec<Group>) -> Vec<Group> {
    let lateral = |g: &Group| g.has_beam && g.size[1] >= g.size[0] && g.size[1] >= g.size[2];
    let widest = groups
        .iter()
        .filter(|g| lateral(g))
        .fold(0.0f64, |w, g| w.max(g.size[1]));
    let wings: Vec<f64> = groups
        .iter()
        .filter(|g| lateral(g) && g.size[1] >= 0.75 * widest)
        .map(|g| g.centre[0])
        .collect();
    let wing_x = wings.iter().sum::<f64>() / wings.len().max(1) as f64;
    for g in &mut groups {
        let [dx, dy, dz] = g.size;
        g.kind = if g.pod {
            ComponentKind::Engine
        } else if g.has_beam && dx >= dy && dx >= dz {
            ComponentKind::Fuselage
        } else if g.has_beam && dz > dy {
            ComponentKind::VerticalTail
        } else if lateral(g) && dy >= 0.75 * widest {
            ComponentKind::Wing
        } else if lateral(g) && g.centre[0] > wing_x {
            ComponentKind::HorizontalTail
        } else if !g.has_beam && g.grids.len() > 1 && dx >= dy && dx >= dz {
            ComponentKind::Fuselage
        } else {
            ComponentKind::Other
        };
    }
    groups
}

fn kind_name(kind: ComponentKind) -> &'static str {
    match kind {
        ComponentKind::Fuselage => "fuselage",
        ComponentKind::Wing => "wing",
        ComponentKind::HorizontalTail => "horizontal_tail",
        ComponentKind::VerticalTail => "vertical_tail",
        ComponentKind::Engine => "engine",
        ComponentKind::Other => "other",
    }
}

/// Names `kind[_right|_left]` (by the sign of the centroid's y), numbered when repeated, in
/// the order fuselage, wings, horizontal tails, vertical tails, engines, others.
fn name_groups(mut groups: Vec<Group>, extent: f64) -> Vec<Planned> {
    let side = |g: &Group| {
        let y = g.centre[1];
        if y > 1e-3 * extent {
            1
        } else if y < -1e-3 * extent {
            2
        } else {
            0
        }
    };
    let rank = |k: ComponentKind| match k {
        ComponentKind::Fuselage => 0,
        ComponentKind::Wing => 1,
        ComponentKind::HorizontalTail => 2,
        ComponentKind::VerticalTail => 3,
        ComponentKind::Engine => 4,
        ComponentKind::Other => 5,
    };
    groups.sort_by_key(|g| (rank(g.kind), side(g), g.grids.first().copied()));
    let mut used: BTreeMap<String, usize> = BTreeMap::new();
    groups
        .into_iter()
        .map(|g| {
            let suffix = ["", "_right", "_left"][side(&g)];
            let base = format!("{}{suffix}", kind_name(g.kind));
            let n = used.entry(base.clone()).or_insert(0);
            *n += 1;
            let name = if *n == 1 { base } else { format!("{base}_{n}") };
            Planned {
                name,
                kind: g.kind,
                grids: g.grids,
                caero: Vec::new(),
                airfoil: None,
            }
        })
        .collect()
}
