//! A stick-model document in a consistent non-SI unit system ([`UnitSystem`]) converted to SI:
//! lengths by L, forces by F, masses by F/L (F·s²/L), and every section property by its
//! dimension in those.

use super::stick::StickModel;
use super::units::UnitSystem;

impl StickModel {
    /// Converts every dimensional value to SI and marks the document as SI. Angles (degrees)
    /// and dimensionless coefficients are unchanged.
    pub fn into_si(mut self) -> StickModel {
        let s = self.units.scales();
        if self.units == UnitSystem::Si {
            return self;
        }
        let l = s.length;
        let f = s.force;
        let mass = f / l; // F·s²/L
        let per_length = mass / l;
        for c in &mut self.components {
            for n in &mut c.nodes {
                n.position = n.position.map(|x| x * l);
            }
            for e in &mut c.elements {
                let sec = &mut e.section;
                sec.ea *= f;
                sec.gj *= f * l * l;
                sec.ei1 *= f * l * l;
                sec.ei2 *= f * l * l;
                sec.ga1 = sec.ga1.map(|v| v * f);
                sec.ga2 = sec.ga2.map(|v| v * f);
                sec.structural_mass *= per_length;
                sec.nonstructural_mass *= per_length;
                sec.cg_offset *= l;
                sec.torsional_inertia *= mass * l; // (M·L²)/L
                if let Some(b) = &mut sec.thin_walled_box {
                    b.width *= l;
                    b.height *= l;
                    b.wall *= l;
                    b.youngs_modulus *= f / (l * l);
                    b.shear_modulus *= f / (l * l);
                }
            }
            for m in &mut c.masses {
                m.mass *= mass;
                m.offset = m.offset.map(|x| x * l);
                m.inertia = m.inertia.map(|row| row.map(|x| x * mass * l * l));
            }
            for ls in &mut c.lifting_surfaces {
                for st in &mut ls.stations {
                    st.leading_edge = st.leading_edge.map(|x| x * l);
                    st.chord *= l;
                }
            }
        }
        self.units = UnitSystem::Si;
        self
    }
}
