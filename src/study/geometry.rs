//! Geometric design deltas of lifting surfaces (issue 16, `docs/design-deltas.md`): sweep and
//! dihedral changes as rigid rotations of a component about its root node, and size scaling
//! about the root with a stated law for the sections.
//!
//! A rotation R turns positions about the root r (p′ = r + R·(p − r)), beam orientation vectors
//! (v′ = R·v), lumped-mass offsets (o′ = R·o) and inertia tensors (J′ = R·J·Rᵀ). Under a
//! dihedral change leading edges turn like nodes; under a sweep change each station moves with
//! the beam point at its spanwise position, chords staying streamwise with their length (the
//! planform of the turned beam, root chord in place). A scale s maps
//! p′ = r + s·(p − r), chords c′ = s·c, and the sections by [`SizeLaw::exponents`].

use std::collections::BTreeSet;

use super::delta::{SizeExponents, SizeLaw};
use super::error::DeltaError;
use crate::model::{Component, StickModel};

/// Largest accepted change of sweep or dihedral [deg].
pub const MAX_ANGLE_DEG: f64 = 45.0;
/// Largest accepted geometric scale of a surface.
pub const MAX_SCALE: f64 = 10.0;
/// A component spans sideways when |Δy| of its root-to-tip line is at least this fraction of the
/// line's length (within 60° of the y axis).
const SIDEWAYS: f64 = 0.5;

/// The axis a rotation delta turns about.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Turn {
    /// About z: sweep, tip aft positive.
    Sweep,
    /// About x: dihedral, tip up positive.
    Dihedral,
}

impl Turn {
    fn kind(self) -> &'static str {
        match self {
            Turn::Sweep => "sweep",
            Turn::Dihedral => "dihedral",
        }
    }

    /// Rotation of a component on side `sign` (+1 right, −1 left) by `deg`: the right wing's tip
    /// goes aft under R_z(−Δ) and up under R_x(+Δ); the left one's under the mirror rotations.
    fn matrix(self, deg: f64, sign: f64) -> [[f64; 3]; 3] {
        let (s, c) = deg.to_radians().sin_cos();
        match self {
            Turn::Sweep => {
                let s = -sign * s;
                [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]
            }
            Turn::Dihedral => {
                let s = sign * s;
                [[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]]
            }
        }
    }
}

/// Turns each selected component (indices `selected`, in the order of the delta's list) about
/// its root; returns the mass moved [kg].
pub(super) fn rotate(
    m: &mut StickModel,
    delta: usize,
    selected: &[usize],
    angle_deg: f64,
    turn: Turn,
    warnings: &mut Vec<String>,
) -> Result<f64, DeltaError> {
    if !(angle_deg.is_finite() && angle_deg.abs() <= MAX_ANGLE_DEG) {
        return Err(DeltaError::InvalidValue {
            delta,
            field: "angle_deg",
            value: angle_deg,
            expected: "a finite angle change within ±45 [deg]",
        });
    }
    let mut sides = Vec::with_capacity(selected.len());
    for (index, &ci) in selected.iter().enumerate() {
        let c = &m.components[ci];
        surface(c, delta, index, turn.kind())?;
        let (root, tip) = root_and_tip(c);
        let d = sub(tip, root);
        let length = norm(d);
        if length == 0.0 || d[1].abs() < SIDEWAYS * length {
            return Err(DeltaError::NotSideways {
                delta,
                index,
                name: c.name.clone(),
                delta_kind: turn.kind(),
                found: format!(
                    "spans from its root by ({:.4}, {:.4}, {:.4}) m",
                    d[0], d[1], d[2]
                ),
            });
        }
        sides.push(d[1].signum());
    }
    let mut moved = 0.0;
    for (&ci, &sign) in selected.iter().zip(&sides) {
        if angle_deg == 0.0 {
            continue;
        }
        let r = turn.matrix(angle_deg, sign);
        let c = &mut m.components[ci];
        let (root, tip) = root_and_tip(c);
        let about = |p: &mut [f64; 3]| *p = add(root, mul(&r, sub(*p, root)));
        let before: Vec<[f64; 3]> = c.nodes.iter().map(|n| n.position).collect();
        for n in c.nodes.iter_mut().skip(1) {
            about(&mut n.position);
        }
        let moved_by: Vec<[f64; 3]> = c
            .nodes
            .iter()
            .zip(&before)
            .map(|(n, b)| sub(n.position, *b))
            .collect();
        for e in &mut c.elements {
            e.orientation = mul(&r, e.orientation);
        }
        for lm in &mut c.masses {
            lm.offset = mul(&r, lm.offset);
            lm.inertia = congruence(&r, &lm.inertia);
            moved += lm.mass;
        }
        for ls in &mut c.lifting_surfaces {
            for st in &mut ls.stations {
                match turn {
                    // x is the axis: the streamwise strips turn exactly with the beam.
                    Turn::Dihedral => about(&mut st.leading_edge),
                    Turn::Sweep => {
                        let d = beam_displacement(&before, &moved_by, root, tip, st.leading_edge);
                        st.leading_edge = add(st.leading_edge, d);
                    }
                }
            }
        }
    }
    if angle_deg != 0.0 {
        warn_links(m, delta, selected, turn.kind(), warnings);
    }
    Ok(moved)
}

/// Scales each selected component about its root by `s` under `law`.
pub(super) fn scale(
    m: &mut StickModel,
    delta: usize,
    selected: &[usize],
    s: f64,
    law: SizeLaw,
    warnings: &mut Vec<String>,
) -> Result<(), DeltaError> {
    if !(s.is_finite() && s > 0.0 && s <= MAX_SCALE) {
        return Err(DeltaError::InvalidValue {
            delta,
            field: "factor",
            value: s,
            expected: "a geometric scale 0 < s ≤ 10",
        });
    }
    for (index, &ci) in selected.iter().enumerate() {
        surface(&m.components[ci], delta, index, "scale_surface")?;
    }
    if s == 1.0 {
        return Ok(());
    }
    let SizeExponents {
        area,
        second_moment,
        lumped_mass,
        lumped_inertia,
        length,
        wall,
    } = law.exponents();
    let pow = |k: i32| if k == 0 { 1.0 } else { s.powi(k) };
    let (fa, fi, fm, fj, fl, ft) = (
        pow(area),
        pow(second_moment),
        pow(lumped_mass),
        pow(lumped_inertia),
        pow(length),
        pow(wall),
    );
    for &ci in selected {
        let c = &mut m.components[ci];
        let (root, _) = root_and_tip(c);
        let about = |p: &mut [f64; 3]| *p = add(root, sub(*p, root).map(|x| s * x));
        for n in c.nodes.iter_mut().skip(1) {
            about(&mut n.position);
        }
        for ls in &mut c.lifting_surfaces {
            for st in &mut ls.stations {
                about(&mut st.leading_edge);
                st.chord *= s;
            }
        }
        for lm in &mut c.masses {
            lm.offset = lm.offset.map(|x| s * x);
            if law != SizeLaw::Held {
                lm.mass *= fm;
                lm.inertia = lm.inertia.map(|row| row.map(|x| x * fj));
            }
        }
        if law == SizeLaw::Held {
            continue;
        }
        for e in &mut c.elements {
            let q = &mut e.section;
            q.ea *= fa;
            q.ga1 = q.ga1.map(|g| g * fa);
            q.ga2 = q.ga2.map(|g| g * fa);
            q.structural_mass *= fa;
            q.nonstructural_mass *= fa;
            q.ei1 *= fi;
            q.ei2 *= fi;
            q.gj *= fi;
            q.torsional_inertia *= fi;
            q.cg_offset *= fl;
            if let Some(b) = &mut q.thin_walled_box {
                b.width *= fl;
                b.height *= fl;
                b.wall *= ft;
            }
        }
    }
    warn_links(m, delta, selected, "scale_surface", warnings);
    Ok(())
}

/// Displacement of the beam at the spanwise position of point `p` under a sweep rotation: the
/// nodes' displacements interpolated linearly in η, the position along the root-to-tip line in
/// the y–z plane (chordwise x left out, so a station's whole streamwise chord has one η). A
/// station at the root (η ≤ 0) keeps its place: a root chord on the plane of symmetry stays
/// there, where a rigid turn about the root node would open a gap or an overlap with the mirror
/// wing's root (a vortex lattice with overlapping roots has a meaningless C_Lα).
fn beam_displacement(
    nodes: &[[f64; 3]],
    moved_by: &[[f64; 3]],
    root: [f64; 3],
    tip: [f64; 3],
    p: [f64; 3],
) -> [f64; 3] {
    let axis = [0.0, tip[1] - root[1], tip[2] - root[2]];
    let l2 = axis[1] * axis[1] + axis[2] * axis[2];
    let eta = |q: [f64; 3]| ((q[1] - root[1]) * axis[1] + (q[2] - root[2]) * axis[2]) / l2;
    let mut at: Vec<(f64, [f64; 3])> = nodes
        .iter()
        .zip(moved_by)
        .map(|(q, d)| (eta(*q), *d))
        .collect();
    at.sort_by(|a, b| a.0.total_cmp(&b.0));
    let e = eta(p);
    let (Some(first), Some(last)) = (at.first(), at.last()) else {
        return [0.0; 3];
    };
    if e <= first.0 {
        return first.1;
    }
    if e >= last.0 {
        return last.1;
    }
    for w in at.windows(2) {
        let ((e0, d0), (e1, d1)) = (w[0], w[1]);
        if e <= e1 && e1 > e0 {
            let t = (e - e0) / (e1 - e0);
            return [0, 1, 2].map(|i| d0[i] + t * (d1[i] - d0[i]));
        }
    }
    last.1
}

/// A component that has a lifting surface and nodes.
fn surface(
    c: &Component,
    delta: usize,
    index: usize,
    kind: &'static str,
) -> Result<(), DeltaError> {
    if c.lifting_surfaces.is_empty() || c.nodes.is_empty() {
        return Err(DeltaError::NotALiftingSurface {
            delta,
            index,
            name: c.name.clone(),
            delta_kind: kind,
        });
    }
    Ok(())
}

/// The component's first node (its root) and its farthest node from it (its tip).
pub(super) fn root_and_tip(c: &Component) -> ([f64; 3], [f64; 3]) {
    let root = c.nodes.first().map_or([0.0; 3], |n| n.position);
    let tip = c
        .nodes
        .iter()
        .map(|n| n.position)
        .max_by(|a, b| norm(sub(*a, root)).total_cmp(&norm(sub(*b, root))))
        .unwrap_or(root);
    (root, tip)
}

/// Warns about rigid links between a node of a moved component other than its root and a
/// component the delta does not move: their levers change (e.g. a T-tail's HTP on a scaled VTP).
fn warn_links(
    m: &StickModel,
    delta: usize,
    selected: &[usize],
    kind: &str,
    warnings: &mut Vec<String>,
) {
    let moved: BTreeSet<&str> = selected
        .iter()
        .map(|&ci| m.components[ci].name.as_str())
        .collect();
    let root_of = |name: &str| {
        m.components
            .iter()
            .find(|c| c.name == name)
            .and_then(|c| c.nodes.first())
            .map(|n| n.id.as_str())
    };
    for l in &m.connections {
        for (end, other) in [(&l.master, &l.slave), (&l.slave, &l.master)] {
            if moved.contains(end.component.as_str())
                && !moved.contains(other.component.as_str())
                && root_of(&end.component) != Some(end.node.as_str())
            {
                warnings.push(format!(
                    "delta {delta}: {kind} moves node \"{}\" of \"{}\" but not \"{}\", which \
                     connection \"{}\" links to it: the rigid link's lever changes (move that \
                     component with its own delta if it should follow)",
                    end.node, end.component, other.component, l.name
                ));
            }
        }
    }
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn add(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

fn norm(a: [f64; 3]) -> f64 {
    (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt()
}

fn mul(r: &[[f64; 3]; 3], v: [f64; 3]) -> [f64; 3] {
    r.map(|row| row[0] * v[0] + row[1] * v[1] + row[2] * v[2])
}

/// R·J·Rᵀ.
fn congruence(r: &[[f64; 3]; 3], j: &[[f64; 3]; 3]) -> [[f64; 3]; 3] {
    let mut out = [[0.0; 3]; 3];
    for (i, row) in out.iter_mut().enumerate() {
        for (k, x) in row.iter_mut().enumerate() {
            *x = (0..3)
                .flat_map(|a| (0..3).map(move |b| (a, b)))
                .map(|(a, b)| r[i][a] * j[a][b] * r[k][b])
                .sum();
        }
    }
    out
}
