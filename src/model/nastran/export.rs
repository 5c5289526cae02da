//! A stick model as Nastran bulk data (`flexloads export nastran`): GRID, CBAR with PBAR/MAT1
//! (one MAT1 per PBAR: E·A, G·J, E·I, K·G·A, ρ·A and NSM carry the section), CONM2 (offset
//! and inertia in basic), RBE2, SPC1, and the aerodynamic and monitoring cards of
//! [`super::export_aero`] and [`super::export_stations`], plus the components mapping document
//! with what no card holds. `import_stick_model` with that mapping reads the same model back.

use std::collections::{BTreeMap, BTreeSet};

use super::bulk_writer::{Entry, Value};
pub use super::export_ids::ExportError;
use super::export_ids::{Ids, MAX_ID, comment, unsupported};
use super::mapping::{ComponentMap, IdItem, MappedComponent, SectionExtras};
use crate::model::{Section, StickModel, ValidatedModel};

/// Young's and shear modulus of the MAT1 of a section without a thin-walled box [Pa]: any
/// pair gives the same E·A, G·J, E·I; these make the PBAR areas those of an aluminium beam.
const NOMINAL_E: f64 = 7.0e10;
const NOMINAL_G: f64 = 2.7e10;
/// The bulk data and the mapping document that, read together, give the model back.
#[derive(Debug, Clone, PartialEq)]
pub struct Exported {
    /// Large-field bulk data (no executive or case control, no `BEGIN BULK`/`ENDDATA`), for
    /// `INCLUDE` in a Nastran run or for `flexloads import nastran`.
    pub bulk: String,
    /// The `--components` document of the import.
    pub mapping: ComponentMap,
}

/// Writes `model` (validated first, in SI) as bulk data and a mapping document.
pub fn export_stick_model(model: &StickModel) -> Result<Exported, ExportError> {
    let v = model.clone().validate()?;
    let m = v.model();
    let ids = number(&v)?;
    let mut cards: Vec<Entry> = Vec::new();
    let mut out = header(m);
    let mut mapping = ComponentMap {
        name: Some(m.name.clone()),
        description: m.description.clone(),
        ..ComponentMap::default()
    };
    let mut sections = Sections::default();
    let topo = v.topology();
    let mut flat_element = 0;
    for (ci, c) in m.components.iter().enumerate() {
        let start = topo.component_node_start[ci];
        let grid = |local: usize| ids.grid[start + local];
        let node_index: BTreeMap<&str, usize> = c
            .nodes
            .iter()
            .enumerate()
            .map(|(k, n)| (n.id.as_str(), k))
            .collect();
        let mut mc = MappedComponent {
            name: c.name.clone(),
            kind: c.kind,
            grids: IdItem::compress(&(0..c.nodes.len()).map(grid).collect::<Vec<_>>()),
            pbar: Vec::new(),
            caero: Vec::new(),
            airfoil: None,
            nodes: BTreeMap::new(),
            elements: BTreeMap::new(),
            masses: BTreeMap::new(),
            lifting_surfaces: Vec::new(),
        };
        let kind = serde_json::to_value(c.kind).unwrap_or_default();
        cards.push(comment(&format!(
            "component {} ({}): {} GRID, {} CBAR, {} CONM2",
            c.name,
            kind.as_str().unwrap_or_default(),
            c.nodes.len(),
            c.elements.len(),
            c.masses.len()
        )));
        for (k, n) in c.nodes.iter().enumerate() {
            let g = grid(k);
            if n.id != g.to_string() {
                mc.nodes.insert(g, n.id.clone());
            }
            let [x, y, z] = n.position;
            cards.push(Entry::new(
                "GRID",
                [g.into(), Value::Blank, x.into(), y.into(), z.into()],
            ));
        }
        for e in &c.elements {
            let eid = ids.cbar[flat_element];
            let [a, b] = topo.elements[flat_element].nodes;
            flat_element += 1;
            if e.id != eid.to_string() {
                mc.elements.insert(eid, e.id.clone());
            }
            let pid = sections.pid(&e.section);
            let [v1, v2, v3] = e.orientation;
            cards.push(Entry::new(
                "CBAR",
                [
                    eid.into(),
                    pid.into(),
                    ids.grid[a].into(),
                    ids.grid[b].into(),
                    v1.into(),
                    v2.into(),
                    v3.into(),
                ],
            ));
        }
        for (k, lm) in c.masses.iter().enumerate() {
            let eid = ids.conm2[ci][k];
            if lm.id != eid.to_string() {
                mc.masses.insert(eid, lm.id.clone());
            }
            let Some(&local) = node_index.get(lm.node.as_str()) else {
                return Err(unsupported(
                    format!("$.components[{ci}].masses[{k}].node"),
                    "a node of the component",
                ));
            };
            let g = grid(local);
            cards.push(conm2(eid, g, lm.mass, lm.offset, lm.inertia));
        }
        mapping.components.push(mc);
    }
    cards.push(comment("beam properties: one MAT1 per PBAR (MID = PID)"));
    for (pid, s) in sections.list.iter().enumerate() {
        let pid = pid as i64 + 1;
        cards.extend(pbar(pid, s));
        let extras = SectionExtras {
            cg_offset: s.cg_offset,
            torsional_inertia: s.torsional_inertia,
            thin_walled_box: s.thin_walled_box.clone(),
        };
        if !extras.is_empty() {
            mapping.sections.insert(pid, extras);
        }
    }
    let above = connections(&v, &ids, &mut cards, &mut mapping);
    clamps(&v, &ids, &mut cards);
    super::export_aero::write(&v, above, &mut cards, &mut mapping)?;
    super::export_stations::write(&v, &ids, &mut cards, &mut mapping)?;
    for c in &cards {
        c.write(&mut out);
    }
    Ok(Exported { bulk: out, mapping })
}

fn header(m: &StickModel) -> String {
    let mut out = String::new();
    for line in [
        format!(
            "stick model \"{}\" written by flexloads export nastran",
            m.name
        ),
        "large-field bulk data in SI units (m, kg, s, N); no executive or case control".into(),
        "node, element and mass names, component kinds, section CG offsets, torsional".into(),
        "inertia and boxes, airfoils and twist are in the components mapping document".into(),
        "written beside this file: flexloads import nastran THIS --components MAPPING".into(),
    ] {
        out.push_str(&format!("$ {line}\n"));
    }
    out
}

fn blank_if_zero(x: f64) -> Value {
    if x == 0.0 { Value::Blank } else { x.into() }
}

/// CONM2 in CID 0: offset from the grid and the inertia about the mass's CG, both in basic;
/// I21, I31, I32 are minus the products of inertia (QRG, CONM2).
fn conm2(eid: i64, g: i64, mass: f64, offset: [f64; 3], j: [[f64; 3]; 3]) -> Entry {
    let mut f = vec![eid.into(), g.into(), Value::Blank, mass.into()];
    f.extend(offset.map(blank_if_zero));
    f.push(Value::Blank);
    f.extend([j[0][0], -j[1][0], j[1][1], -j[2][0], -j[2][1], j[2][2]].map(blank_if_zero));
    Entry::new("CONM2", f)
}

/// The distinct sections in order of first use.
#[derive(Default)]
struct Sections {
    list: Vec<Section>,
}

impl Sections {
    fn pid(&mut self, s: &Section) -> i64 {
        let k = match self.list.iter().position(|x| x == s) {
            Some(k) => k,
            None => {
                self.list.push(s.clone());
                self.list.len() - 1
            }
        };
        k as i64 + 1
    }
}

/// PBAR and its MAT1: A = EA/E, I = EI/E, J = GJ/G, K = KGA/(G·A), ρ = m/A (E and G of the
/// box if the section has one).
fn pbar(pid: i64, s: &Section) -> [Entry; 2] {
    let (e, g) = s
        .thin_walled_box
        .as_ref()
        .map_or((NOMINAL_E, NOMINAL_G), |b| {
            (b.youngs_modulus, b.shear_modulus)
        });
    let a = s.ea / e;
    let shear = |ga: Option<f64>| ga.map_or(Value::Blank, |ga| (ga / (g * a)).into());
    let mut f: Vec<Value> = vec![
        pid.into(),
        pid.into(),
        a.into(),
        (s.ei1 / e).into(),
        (s.ei2 / e).into(),
        (s.gj / g).into(),
        blank_if_zero(s.nonstructural_mass),
    ];
    f.resize(16, Value::Blank);
    f.push(shear(s.ga1));
    f.push(shear(s.ga2));
    let mat1 = Entry::new(
        "MAT1",
        [
            pid.into(),
            e.into(),
            g.into(),
            Value::Blank,
            blank_if_zero(s.structural_mass / a),
        ],
    );
    [Entry::new("PBAR", f), mat1]
}

/// GRID, CBAR and CONM2 IDs: the model's own where every id is a canonical integer below 10⁸,
/// unique and increasing within its component; else numbered per component in blocks.
fn number(v: &ValidatedModel) -> Result<Ids, ExportError> {
    let m = v.model();
    let n = m.components.len() as i64;
    let counts = m
        .components
        .iter()
        .flat_map(|c| [c.nodes.len(), c.elements.len(), c.masses.len()])
        .max()
        .unwrap_or(0) as i64;
    let mut block = 1000;
    while block <= counts {
        block *= 10;
    }
    let nodes: Vec<Vec<&str>> = m
        .components
        .iter()
        .map(|c| c.nodes.iter().map(|x| x.id.as_str()).collect())
        .collect();
    let grid: Vec<i64> = match own_ids(&nodes) {
        Some(ids) => ids.concat(),
        None => sequential(&nodes, block, 1),
    };
    let mut elements: Vec<Vec<&str>> = m
        .components
        .iter()
        .map(|c| c.elements.iter().map(|x| x.id.as_str()).collect())
        .collect();
    let masses: Vec<Vec<&str>> = m
        .components
        .iter()
        .map(|c| c.masses.iter().map(|x| x.id.as_str()).collect())
        .collect();
    elements.extend(masses.iter().cloned());
    let (cbar, conm2) = match own_ids(&elements) {
        Some(mut ids) => {
            let conm2 = ids.split_off(m.components.len());
            (ids.concat(), conm2)
        }
        None => {
            let cbar = sequential(&elements[..m.components.len()], block, 1);
            let conm2 = masses
                .iter()
                .enumerate()
                .map(|(ci, list)| {
                    (0..list.len())
                        .map(|k| (n + ci as i64 + 1) * block + k as i64 + 1)
                        .collect()
                })
                .collect();
            (cbar, conm2)
        }
    };
    let largest = grid
        .iter()
        .chain(&cbar)
        .chain(conm2.iter().flatten())
        .copied()
        .max()
        .unwrap_or(0);
    if largest > MAX_ID {
        return Err(unsupported(
            "$.components".into(),
            format!(
                "more nodes, elements or masses than Nastran IDs below 10⁸ can number ({largest})"
            ),
        ));
    }
    Ok(Ids {
        grid,
        cbar,
        conm2,
        above: (largest / block + 1) * block,
    })
}

/// The ids as integers if each is the canonical decimal of an integer in 1…10⁸ − 1, all are
/// distinct and each group increases.
fn own_ids(groups: &[Vec<&str>]) -> Option<Vec<Vec<i64>>> {
    let mut seen = BTreeSet::new();
    let mut out = Vec::with_capacity(groups.len());
    for g in groups {
        let mut ids = Vec::with_capacity(g.len());
        for s in g {
            let i: i64 = s.parse().ok()?;
            if !(1..=MAX_ID).contains(&i) || i.to_string() != *s || !seen.insert(i) {
                return None;
            }
            if ids.last().is_some_and(|last| *last >= i) {
                return None;
            }
            ids.push(i);
        }
        out.push(ids);
    }
    Some(out)
}

/// Group k (from 0) numbered `(k + first)·block + 1, + 2, …`.
fn sequential(groups: &[Vec<&str>], block: i64, first: i64) -> Vec<i64> {
    groups
        .iter()
        .enumerate()
        .flat_map(|(k, g)| (0..g.len()).map(move |i| (k as i64 + first) * block + i as i64 + 1))
        .collect()
}

/// A run of connections written as one RBE2.
struct Rbe2Group {
    /// The EID the connections' names give (`rbe2_<EID>_<GM>`), if they all do.
    own: Option<i64>,
    master: i64,
    slaves: Vec<i64>,
    first: usize,
}

/// RBE2s: consecutive connections named `rbe2_<EID>_<GM>` with one master become one RBE2
/// with that EID (as the import names them); every other connection is its own RBE2, named in
/// the mapping. Returns the first ID above every element ID.
fn connections(
    v: &ValidatedModel,
    ids: &Ids,
    cards: &mut Vec<Entry>,
    mapping: &mut ComponentMap,
) -> i64 {
    let m = v.model();
    if m.connections.is_empty() {
        return ids.above;
    }
    cards.push(comment("connections: RBE2, all six DOFs"));
    let taken: BTreeSet<i64> = ids
        .cbar
        .iter()
        .chain(ids.conm2.iter().flatten())
        .copied()
        .collect();
    let mut groups: Vec<Rbe2Group> = Vec::new();
    for link in &v.topology().links {
        let name = &m.connections[link.connection].name;
        let (gn, gm) = (ids.grid[link.master], ids.grid[link.slave]);
        let own = name
            .strip_prefix("rbe2_")
            .and_then(|r| r.split_once('_'))
            .and_then(|(e, _)| e.parse::<i64>().ok())
            .filter(|e| {
                (1..=MAX_ID).contains(e) && !taken.contains(e) && *name == format!("rbe2_{e}_{gm}")
            });
        if let Some(g) = groups.last_mut()
            && own.is_some()
            && g.own == own
            && g.master == gn
        {
            g.slaves.push(gm);
            continue;
        }
        groups.push(Rbe2Group {
            own,
            master: gn,
            slaves: vec![gm],
            first: link.connection,
        });
    }
    let mut uses: BTreeMap<i64, usize> = BTreeMap::new();
    for e in groups.iter().filter_map(|g| g.own) {
        *uses.entry(e).or_insert(0) += 1;
    }
    for g in &mut groups {
        if g.own.is_some_and(|e| uses[&e] > 1) {
            g.own = None;
        }
    }
    let kept: BTreeSet<i64> = groups.iter().filter_map(|g| g.own).collect();
    let mut next = ids.above;
    for g in groups {
        let eid = match g.own {
            Some(e) => e,
            None => {
                while kept.contains(&next) {
                    next += 1;
                }
                next += 1;
                mapping
                    .connections
                    .insert(next - 1, m.connections[g.first].name.clone());
                next - 1
            }
        };
        let mut f: Vec<Value> = vec![eid.into(), g.master.into(), Value::Int(123456)];
        f.extend(g.slaves.into_iter().map(Value::Int));
        cards.push(Entry::new("RBE2", f));
    }
    next.max(kept.last().map_or(0, |e| e + 1))
}

/// SPC1 of the clamped nodes, all six DOFs, set 1.
fn clamps(v: &ValidatedModel, ids: &Ids, cards: &mut Vec<Entry>) {
    let clamped = &v.topology().clamped;
    if clamped.is_empty() {
        return;
    }
    cards.push(comment("boundary: clamped nodes"));
    let mut f: Vec<Value> = vec![Value::Int(1), Value::Int(123456)];
    f.extend(clamped.iter().map(|&k| Value::Int(ids.grid[k])));
    cards.push(Entry::new("SPC1", f));
}
