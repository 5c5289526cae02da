//! Classification of the roots of the trimmed free aircraft at one speed (DESIGN §7): each root
//! by the rigid-body share of its kinetic energy — neutral, elastic flutter or divergence,
//! rigid-body flutter or static instability, short period and Dutch roll.

use nalgebra::DMatrix;
use serde::Serialize;

use super::free_basis::{FreeBasis, RIGID_MOTIONS};
use super::system::{Analysis, SystemRoot};
use crate::analysis::trim::TrimReport;

/// A rigid-body-dominated root.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct BodyRoot {
    pub re: f64,
    pub im: f64,
    /// Undamped natural frequency |λ| [rad/s].
    pub natural_frequency: f64,
    /// −Re λ/|λ|.
    pub damping_ratio: f64,
    /// Share of the root's kinetic energy in the rigid-body freedoms of its group
    /// (longitudinal for the short period, lateral for the Dutch roll).
    pub rigid_fraction: f64,
}

/// The free-aircraft data at one sweep speed.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FreeSpeedPoint {
    /// [m/s]
    pub speed: f64,
    pub trim: TrimReport,
    pub short_period: Option<BodyRoot>,
    pub dutch_roll: Option<BodyRoot>,
    /// Roots with |λ| < 10⁻⁶ V/c̄ (flight-path angle, heading, bank angle).
    pub neutral_roots: usize,
    /// No non-neutral root has Re λ/|λ| above the damping tolerance (or Re > 0 when real).
    pub stable: bool,
}

/// Kinetic-energy shares of a root's modal velocity: (rigid, longitudinal rigid, lateral rigid).
fn energy_shares(root: &SystemRoot, mass: &DMatrix<f64>, elastic: usize) -> (f64, f64, f64) {
    let v = &root.shape;
    let energy = |idx: &dyn Fn(usize) -> bool| -> f64 {
        let mut e = 0.0;
        for i in (0..v.len()).filter(|&i| idx(i)) {
            for j in (0..v.len()).filter(|&j| idx(j)) {
                e += mass[(i, j)] * (v[i].0 * v[j].0 + v[i].1 * v[j].1);
            }
        }
        e.max(0.0)
    };
    let motion = |i: usize| RIGID_MOTIONS.get(i.wrapping_sub(elastic)).copied();
    let elastic_energy = energy(&|i| i < elastic);
    let lon = energy(&|i| motion(i).is_some_and(|r| r.longitudinal()));
    let lat = energy(&|i| motion(i).is_some_and(|r| !r.longitudinal()));
    let total = elastic_energy + lon + lat;
    if total > 0.0 {
        ((lon + lat) / total, lon / total, lat / total)
    } else {
        (0.0, 0.0, 0.0)
    }
}

/// One speed analysed: the sweep's view and the free-aircraft data.
#[derive(Clone)]
pub(super) struct SpeedAnalysis {
    pub analysis: Analysis,
    pub point: FreeSpeedPoint,
    /// Re/|λ| of the least damped rigid-dominated oscillatory root and that root's index.
    pub body_margin: f64,
    pub body_root: Option<usize>,
    /// Largest Re λ of the non-neutral rigid-dominated real roots [1/s].
    pub rigid_static: f64,
    /// (rigid, longitudinal rigid, lateral rigid) kinetic-energy shares of each root.
    pub shares: Vec<(f64, f64, f64)>,
}

/// Classifies the roots at one speed.
pub(super) fn classify(
    roots: Vec<SystemRoot>,
    basis: &FreeBasis,
    speed: f64,
    neutral: f64,
    damping_tolerance: f64,
    trim: TrimReport,
) -> SpeedAnalysis {
    let me = basis.elastic();
    let shares: Vec<(f64, f64, f64)> = roots
        .iter()
        .map(|r| energy_shares(r, &basis.structural.mass, me))
        .collect();
    let is_neutral = |r: &SystemRoot| r.modulus() < neutral;
    let (mut critical, mut margin) = (None, f64::NEG_INFINITY);
    let (mut body_margin, mut body_root) = (f64::NEG_INFINITY, None);
    let (mut sp, mut dr): (Option<BodyRoot>, Option<BodyRoot>) = (None, None);
    let mut neutral_roots = 0;
    let mut statically_stable = true;
    let mut rigid_static = f64::NEG_INFINITY;
    for (i, r) in roots.iter().enumerate() {
        if is_neutral(r) {
            neutral_roots += 1;
            continue;
        }
        let (rigid, lon, lat) = shares[i];
        if r.im == 0.0 {
            if rigid > 0.5 {
                rigid_static = rigid_static.max(r.re);
            } else {
                statically_stable &= r.re <= 0.0;
            }
            continue;
        }
        let g = r.re / r.modulus();
        if rigid <= 0.5 {
            if g > margin {
                (margin, critical) = (g, Some(i));
            }
        } else if g > body_margin {
            (body_margin, body_root) = (g, Some(i));
        }
        let body = |fraction: f64| BodyRoot {
            re: r.re,
            im: r.im,
            natural_frequency: r.modulus(),
            damping_ratio: -g,
            rigid_fraction: fraction,
        };
        for (share, slot) in [(lon, &mut sp), (lat, &mut dr)] {
            if share > 0.5 && slot.is_none_or(|b| share > b.rigid_fraction) {
                *slot = Some(body(share));
            }
        }
    }
    let stable = statically_stable
        && rigid_static <= 0.0
        && margin <= damping_tolerance
        && body_margin <= damping_tolerance;
    SpeedAnalysis {
        shares,
        analysis: Analysis {
            roots,
            critical,
            flutter_margin: margin,
            statically_stable,
        },
        point: FreeSpeedPoint {
            speed,
            trim,
            short_period: sp,
            dutch_roll: dr,
            neutral_roots,
            stable,
        },
        body_margin,
        body_root,
        rigid_static,
    }
}
