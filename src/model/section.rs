//! Thin-walled box section properties (paper Eq. 2–5; docs/reference-aircraft.md sizing rules).

use super::stick::ThinWalledBox;

/// Area and second moments of a thin-walled rectangular box (wall thickness ≪ a, b).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BoxProperties {
    /// A = 2t(a + b) [m²].
    pub area: f64,
    /// Out-of-plane I₁ = t b²(b + 3a)/6 [m⁴].
    pub i1: f64,
    /// In-plane I₂ = t a²(a + 3b)/6 [m⁴].
    pub i2: f64,
    /// Torsion constant J = 2t a² b²/(a + b) (Bredt) [m⁴].
    pub j: f64,
}

impl ThinWalledBox {
    /// Geometric properties of the box.
    pub fn properties(&self) -> BoxProperties {
        let (a, b, t) = (self.width, self.height, self.wall);
        BoxProperties {
            area: 2.0 * t * (a + b),
            i1: t * b * b * (b + 3.0 * a) / 6.0,
            i2: t * a * a * (a + 3.0 * b) / 6.0,
            j: 2.0 * t * a * a * b * b / (a + b),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gbj_wing_root_box_matches_the_table() {
        // docs/reference-aircraft.md, wing η = 0: a 2.250, b 0.550, t 9.00 mm → EA 3.578e9, EI1
        // 2.352e8, EI2 2.103e9, GJ 2.658e8, structural mass 1.6·ρ·A = 225.8 kg/m.
        let bx = ThinWalledBox {
            width: 2.25,
            height: 0.55,
            wall: 0.009,
            youngs_modulus: 71e9,
            shear_modulus: 27e9,
        };
        let p = bx.properties();
        let rel = |a: f64, b: f64| ((a - b) / b).abs();
        assert!(rel(71e9 * p.area, 3.578e9) < 1e-3);
        assert!(rel(71e9 * p.i1, 2.352e8) < 1e-3);
        assert!(rel(71e9 * p.i2, 2.103e9) < 1e-3);
        assert!(rel(27e9 * p.j, 2.658e8) < 1e-3);
        assert!(rel(1.6 * 2800.0 * p.area, 225.8) < 1e-3);
    }
}
