//! Monitoring stations as MONPNT1 at the station's node with an AECOMP of SET1 grids: the grids
//! on the station's side of the cut (its end node and everything joined to it by beams and
//! connections without crossing the element), whose integrated loads about that node are the
//! section loads at that end of the element (QRG, MONPNT1, AECOMP, SET1); a station's own axes
//! as a CORD2R named by the MONPNT1's CD.

use std::collections::{BTreeMap, BTreeSet, VecDeque};

use super::bulk_writer::{Entry, Value, as_written, is_name};
use super::coord::Frame;
use super::export_ids::{ExportError, Ids, comment, unsupported};
use super::mapping::ComponentMap;
use crate::model::{StationAxes, ValidatedModel};

/// Runs of consecutive grid IDs at least this long are written as `THRU`.
const THRU_RUN: usize = 3;

/// Writes MONPNT1, AECOMP and SET1 (set IDs from 1) for every monitoring station.
pub(crate) fn write(
    v: &ValidatedModel,
    ids: &Ids,
    cards: &mut Vec<Entry>,
    mapping: &mut ComponentMap,
) -> Result<(), ExportError> {
    let topo = v.topology();
    if topo.stations.is_empty() {
        return Ok(());
    }
    cards.push(comment(
        "monitoring stations: MONPNT1 at the cut, AECOMP of the grids on its side",
    ));
    let mut joined: Vec<Vec<(usize, Option<usize>)>> = vec![Vec::new(); topo.nodes.len()];
    for (k, e) in topo.elements.iter().enumerate() {
        joined[e.nodes[0]].push((e.nodes[1], Some(k)));
        joined[e.nodes[1]].push((e.nodes[0], Some(k)));
    }
    for l in &topo.links {
        joined[l.master].push((l.slave, None));
        joined[l.slave].push((l.master, None));
    }
    let mut names: BTreeSet<String> = BTreeSet::new();
    let mut sid = 0;
    // Coordinate systems after the control-surface hinges' (CIDs 1 … n, one per surface).
    let mut cid = v
        .model()
        .components
        .iter()
        .flat_map(|c| &c.lifting_surfaces)
        .filter(|s| s.control_surface.is_some())
        .count() as i64;
    for (k, st) in topo.stations.iter().enumerate() {
        let path = format!("$.monitoring_stations[{k}]");
        let e = topo.elements[st.element];
        let (at, other) = (e.nodes[st.end], e.nodes[1 - st.end]);
        let side = reach(&joined, at, st.element);
        if side.contains(&other) {
            return Err(unsupported(
                path,
                "an element that is no bridge of the structure: beams and connections join its \
                 two ends another way, so no set of grids on one side names the cut (MONPNT1)",
            ));
        }
        let mut name = st.name.clone();
        let mut n = k + 1;
        while !is_name(&name) || names.contains(&name.to_uppercase()) {
            name = format!("MP{n}");
            n += 1;
        }
        names.insert(name.to_uppercase());
        if name != st.name {
            mapping
                .monitoring_stations
                .insert(name.clone(), st.name.clone());
        }
        let grids: Vec<i64> = {
            let mut g: Vec<i64> = side.iter().map(|n| ids.grid[*n]).collect();
            g.sort_unstable();
            g
        };
        let p = topo.nodes[at].position;
        let mut f: Vec<Value> = vec![Value::Text(name.clone())];
        f.resize(8, Value::Blank);
        f.extend([
            Value::Int(123456),
            Value::Text(name.clone()),
            Value::Blank,
            p.x.into(),
            p.y.into(),
            p.z.into(),
        ]);
        if let Some(axes) = &v.model().monitoring_stations[k].axes {
            cid += 1;
            cards.push(station_frame(cid, axes));
            f.push(Value::Int(cid));
        }
        cards.push(Entry::new("MONPNT1", f));
        let sets = sets(&grids, &mut sid);
        let mut f = vec![Value::Text(name), Value::Text("SET1".into())];
        f.extend(sets.iter().map(|s| s.fields[0].clone()));
        cards.push(Entry::new("AECOMP", f));
        cards.extend(sets);
    }
    Ok(())
}

/// The CORD2R of a station's axes (MONPNT1 CD): origin at the basic origin, B on its z axis, C
/// on its x axis, written as the values that read back to axes that write the same values
/// again (so that deck → model → deck is the same text).
fn station_frame(cid: i64, axes: &StationAxes) -> Entry {
    let mut z = axes.z.map(as_written);
    let mut x = axes.x.map(as_written);
    for _ in 0..8 {
        let Some(read) = Frame::from_points([0.0; 3], z, x) else {
            break;
        };
        let (z_again, x_again) = (read.axes[2].map(as_written), read.axes[0].map(as_written));
        if (z_again, x_again) == (z, x) {
            break;
        }
        (z, x) = (z_again, x_again);
    }
    let mut f: Vec<Value> = vec![Value::Int(cid), Value::Blank];
    f.extend([0.0; 3].into_iter().chain(z).chain(x).map(Value::Real));
    Entry::new("CORD2R", f)
}

/// The nodes joined to `start` without crossing element `cut`.
fn reach(joined: &[Vec<(usize, Option<usize>)>], start: usize, cut: usize) -> BTreeSet<usize> {
    let mut seen = BTreeSet::from([start]);
    let mut queue = VecDeque::from([start]);
    while let Some(n) = queue.pop_front() {
        for &(m, via) in &joined[n] {
            if via != Some(cut) && seen.insert(m) {
                queue.push_back(m);
            }
        }
    }
    seen
}

/// SET1 cards of sorted `grids`: each long run as `first THRU last`, the rest listed.
fn sets(grids: &[i64], sid: &mut i64) -> Vec<Entry> {
    let mut out = Vec::new();
    let mut single: Vec<Value> = Vec::new();
    let mut runs: BTreeMap<usize, (i64, i64)> = BTreeMap::new();
    let mut k = 0;
    while k < grids.len() {
        let mut end = k;
        while end + 1 < grids.len() && grids[end + 1] == grids[end] + 1 {
            end += 1;
        }
        if end + 1 - k >= THRU_RUN {
            runs.insert(k, (grids[k], grids[end]));
        } else {
            single.extend(grids[k..=end].iter().map(|g| Value::Int(*g)));
        }
        k = end + 1;
    }
    for (first, last) in runs.into_values() {
        *sid += 1;
        out.push(Entry::new(
            "SET1",
            [
                Value::Int(*sid),
                Value::Int(first),
                Value::Text("THRU".into()),
                Value::Int(last),
            ],
        ));
    }
    if !single.is_empty() {
        *sid += 1;
        let mut f = vec![Value::Int(*sid)];
        f.extend(single);
        out.push(Entry::new("SET1", f));
    }
    out
}
