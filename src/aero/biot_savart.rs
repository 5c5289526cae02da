//! Velocities induced by straight vortex segments of unit circulation (Biot–Savart), the kernels
//! of the vortex lattice ([`super::vlm`]).

use nalgebra::Vector3;

type V3 = Vector3<f64>;

const FOUR_PI: f64 = 4.0 * std::f64::consts::PI;
/// Vortex core: a segment induces nothing at points closer to its line than this fraction of
/// its (bound-leg) length, which also covers points on the line's extension.
const CORE: f64 = 1e-9;

/// Velocity at `p` induced by a horseshoe of unit circulation: trailing leg from +∞ (along
/// +x) to `a`, bound leg `a` → `b`, trailing leg `b` to +∞.
pub(super) fn horseshoe(p: V3, a: V3, b: V3) -> V3 {
    let core = CORE * (b - a).norm();
    segment(p, a, b) + semi_infinite(p, b, core) - semi_infinite(p, a, core)
}

/// Biot–Savart for a straight segment a → b of unit circulation (Katz & Plotkin Eq. 10.115).
fn segment(p: V3, a: V3, b: V3) -> V3 {
    let (r1, r2, r0) = (p - a, p - b, b - a);
    let c = r1.cross(&r2);
    let c2 = c.norm_squared();
    let l2 = r0.norm_squared();
    if c2 <= CORE * CORE * l2 * l2 {
        return V3::zeros();
    }
    c * (r0.dot(&(r1 / r1.norm() - r2 / r2.norm())) / (FOUR_PI * c2))
}

/// A vortex of unit circulation from `a` to infinity along +x:
/// v = (x̂ × r)/|x̂ × r|² (1 + x̂·r/|r|)/4π, r = p − a.
fn semi_infinite(p: V3, a: V3, core: f64) -> V3 {
    let r = p - a;
    let c = V3::x().cross(&r);
    let c2 = c.norm_squared();
    if c2 <= core * core {
        return V3::zeros();
    }
    c * ((1.0 + r.x / r.norm()) / (FOUR_PI * c2))
}
