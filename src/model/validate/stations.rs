//! Checks of the monitoring stations: unique names, an element of a named component, and own
//! axes (if given) that are a right-handed orthonormal frame.

use std::collections::{BTreeMap, BTreeSet};

use nalgebra::Vector3;

use super::super::stick::{ElementEnd, StationAxes, StickModel};
use super::super::topology::{StationEntry, Topology};
use super::Validator;

/// Largest accepted departure of a station axis from unit length, and of the cosine between
/// two axes from zero: a frame written to about seven digits passes.
const AXES_TOLERANCE: f64 = 1e-6;

impl Validator {
    /// Resolves every station to its flat element index and end.
    pub(super) fn monitoring_stations(
        &mut self,
        m: &StickModel,
        names: &BTreeMap<&str, usize>,
        topo: &mut Topology,
    ) {
        let mut station_names = BTreeSet::new();
        for (i, s) in m.monitoring_stations.iter().enumerate() {
            let path = format!("$.monitoring_stations[{i}]");
            if !station_names.insert(s.name.as_str()) {
                self.error(
                    format!("{path}.name"),
                    "duplicate_station",
                    "a unique station name",
                    format!("\"{}\" again", s.name),
                );
            }
            let Some(&ci) = names.get(s.component.as_str()) else {
                self.error(
                    format!("{path}.component"),
                    "unknown_component",
                    "the name of a component of this model",
                    format!("\"{}\"", s.component),
                );
                continue;
            };
            let axes = match &s.axes {
                Some(a) => self.station_axes(&format!("{path}.axes"), a),
                None => None,
            };
            match topo.elements.iter().position(|e| {
                e.component == ci && m.components[ci].elements[e.local].id == s.element
            }) {
                Some(e) => topo.stations.push(StationEntry {
                    name: s.name.clone(),
                    element: e,
                    end: match s.end {
                        ElementEnd::A => 0,
                        ElementEnd::B => 1,
                    },
                    axes,
                }),
                None => self.error(
                    format!("{path}.element"),
                    "unknown_element",
                    &format!("an element of component \"{}\"", s.component),
                    format!("\"{}\"", s.element),
                ),
            }
        }
    }

    /// The rows of a station's frame if its axes are finite unit vectors, mutually orthogonal
    /// and right-handed (z = x × y).
    fn station_axes(&mut self, path: &str, a: &StationAxes) -> Option<[[f64; 3]; 3]> {
        let named = [("x", a.x), ("y", a.y), ("z", a.z)];
        let mut ok = true;
        for (name, v) in named {
            ok &= self.finite_vec(format!("{path}.{name}"), &v);
        }
        if !ok {
            return None;
        }
        let [x, y, z] = named.map(|(_, v)| Vector3::from(v));
        for (name, v) in [("x", x), ("y", y), ("z", z)] {
            let length = v.norm();
            if (length - 1.0).abs() > AXES_TOLERANCE {
                self.error(
                    format!("{path}.{name}"),
                    "axis_not_unit",
                    &format!("a unit vector (length within {AXES_TOLERANCE:e} of 1)"),
                    format!("length {length}"),
                );
                ok = false;
            }
        }
        for (first, u, name, v) in [("x", x, "y", y), ("x", x, "z", z), ("y", y, "z", z)] {
            let cosine = u.dot(&v);
            if cosine.abs() > AXES_TOLERANCE {
                self.error(
                    format!("{path}.{name}"),
                    "axes_not_orthogonal",
                    &format!(
                        "an axis orthogonal to {first} (|{first}·{name}| ≤ {AXES_TOLERANCE:e})"
                    ),
                    format!("{first}·{name} = {cosine}"),
                );
                ok = false;
            }
        }
        if ok && x.cross(&y).dot(&z) < 0.0 {
            self.error(
                format!("{path}.z"),
                "left_handed_axes",
                "z = x × y (a right-handed frame)",
                "z = −(x × y), a left-handed frame".into(),
            );
            ok = false;
        }
        ok.then(|| a.rows())
    }
}
