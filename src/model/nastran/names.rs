//! The names the mapping document gives to what Nastran numbers: nodes (GRID), elements (CBAR),
//! lumped masses (CONM2), connections (RBE2) and monitoring stations (MONPNT1). Without an entry
//! a thing is named by its ID as the deck writes it.

use std::collections::BTreeMap;

use super::components::Planned;
use super::import_error::ImportError;
use super::mapping::ComponentMap;
use super::model::StructuralModel;
use crate::model::MonitoringStation;

fn mapping(path: String, message: impl Into<String>) -> ImportError {
    ImportError::Mapping {
        path,
        message: message.into(),
    }
}

/// Name lookups, checked against the deck when built.
pub(crate) struct Names<'a> {
    map: Option<&'a ComponentMap>,
}

impl<'a> Names<'a> {
    /// Checks that every named GRID, CBAR and CONM2 belongs to the component that names it and
    /// that every named PBAR and RBE2 exists (an RBE2 named alone has one dependent grid).
    pub fn new(
        map: Option<&'a ComponentMap>,
        planned: &[Planned],
        model: &StructuralModel,
    ) -> Result<Names<'a>, ImportError> {
        let Some(m) = map else {
            return Ok(Names { map });
        };
        for (ci, c) in m.components.iter().enumerate() {
            let base = format!("$.components[{ci}]");
            let grids = &planned[ci].grids;
            if let Some(g) = c.nodes.keys().find(|g| !grids.contains(g)) {
                return Err(mapping(
                    format!("{base}.nodes.{g}"),
                    format!("GRID {g} is no node of component \"{}\"", c.name),
                ));
            }
            let cbar_in = |e: &i64| model.cbar.get(e).is_some_and(|b| grids.contains(&b.ga));
            if let Some(e) = c.elements.keys().find(|e| !cbar_in(e)) {
                return Err(mapping(
                    format!("{base}.elements.{e}"),
                    format!("the ID of a CBAR or CBEAM of component \"{}\"", c.name),
                ));
            }
            let conm2_in = |e: &i64| model.conm2.get(e).is_some_and(|m| grids.contains(&m.g));
            if let Some(e) = c.masses.keys().find(|e| !conm2_in(e)) {
                return Err(mapping(
                    format!("{base}.masses.{e}"),
                    format!("the ID of a CONM2 or CONM1 of component \"{}\"", c.name),
                ));
            }
        }
        if let Some(p) = m.sections.keys().find(|p| !model.pbar.contains_key(p)) {
            return Err(mapping(
                format!("$.sections.{p}"),
                "the ID of a PBAR, PBARL or PBEAM",
            ));
        }
        for eid in m.connections.keys() {
            let path = format!("$.connections.{eid}");
            match model.rbe2.get(eid) {
                None => return Err(mapping(path, "the ID of an RBE2 or RBAR")),
                Some(r) if r.gm.len() != 1 => {
                    return Err(mapping(
                        path,
                        format!(
                            "an RBE2 with one dependent grid (RBE2 {eid} has {}: each becomes a \
                             connection of its own)",
                            r.gm.len()
                        ),
                    ));
                }
                Some(_) => {}
            }
        }
        Ok(Names { map })
    }

    fn component(&self, ci: usize) -> Option<&super::mapping::MappedComponent> {
        self.map.and_then(|m| m.components.get(ci))
    }

    /// The node id of GRID `g` of component `ci`.
    pub fn node(&self, ci: usize, g: i64) -> String {
        self.component(ci)
            .and_then(|c| c.nodes.get(&g).cloned())
            .unwrap_or_else(|| g.to_string())
    }

    /// The element id of CBAR `eid` of component `ci`.
    pub fn element(&self, ci: usize, eid: i64) -> String {
        self.component(ci)
            .and_then(|c| c.elements.get(&eid).cloned())
            .unwrap_or_else(|| eid.to_string())
    }

    /// The lumped-mass id of CONM2 `eid` of component `ci`.
    pub fn mass(&self, ci: usize, eid: i64) -> String {
        self.component(ci)
            .and_then(|c| c.masses.get(&eid).cloned())
            .unwrap_or_else(|| eid.to_string())
    }

    /// The name of the connection RBE2 (or RBAR, `card`) `eid` makes of dependent grid `gm`.
    pub fn connection(&self, card: &str, eid: i64, gm: i64) -> String {
        self.map
            .and_then(|m| m.connections.get(&eid).cloned())
            .unwrap_or_else(|| format!("{}_{eid}_{gm}", card.to_lowercase()))
    }

    /// Renames the stations the mapping names (MONPNT1 names compared in any case); a mapped
    /// name no MONPNT1 carries is an error.
    pub fn station_names(&self, stations: &mut [MonitoringStation]) -> Result<(), ImportError> {
        let Some(m) = self.map else {
            return Ok(());
        };
        let mut by_name: BTreeMap<String, &String> = BTreeMap::new();
        for (k, v) in &m.monitoring_stations {
            by_name.insert(k.to_uppercase(), v);
        }
        for s in stations.iter_mut() {
            if let Some(v) = by_name.remove(&s.name.to_uppercase()) {
                s.name = v.clone();
            }
        }
        if let Some(k) = by_name.keys().next() {
            let written = m
                .monitoring_stations
                .keys()
                .find(|w| w.to_uppercase() == *k)
                .unwrap_or(k);
            return Err(mapping(
                format!("$.monitoring_stations.{written}"),
                "the name of a MONPNT1 of the deck",
            ));
        }
        Ok(())
    }
}
