//! Reading a delta from JSON in one pass, in any key order, so that every error carries the
//! JSON path of its field (`.offset[0]`, `.kind`): a field's type follows from its name alone,
//! and the fields a `kind` allows are checked as soon as it is known.

use std::fmt;
use std::marker::PhantomData;

use serde::de::{self, DeserializeSeed, MapAccess, Visitor};
use serde::{Deserialize, Deserializer};

use super::{DesignDelta, SectionProperty, SizeLaw};

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
enum Kind {
    WingStiffness,
    Translate,
    TranslateSymmetric,
    ScaleMass,
    MoveMass,
    ScaleSection,
    Sweep,
    Dihedral,
    ScaleSurface,
    MakeRigid,
}

impl Kind {
    fn fields(self) -> &'static [&'static str] {
        match self {
            Kind::WingStiffness => &["kind", "components", "normalised_i11"],
            Kind::Translate | Kind::TranslateSymmetric => &["kind", "components", "offset"],
            Kind::ScaleMass => &["kind", "component", "mass", "factor"],
            Kind::MoveMass => &["kind", "component", "mass", "offset"],
            Kind::ScaleSection => &["kind", "components", "property", "factor", "span_range"],
            Kind::Sweep | Kind::Dihedral => &["kind", "components", "angle_deg"],
            Kind::ScaleSurface => &["kind", "components", "factor", "section_law"],
            Kind::MakeRigid => &["kind", "components", "rigid"],
        }
    }
}

const ALL: &[&str] = &[
    "kind",
    "components",
    "component",
    "mass",
    "normalised_i11",
    "offset",
    "factor",
    "property",
    "span_range",
    "angle_deg",
    "section_law",
    "rigid",
];

/// A field name, accepted if the delta's kind (when already read) has it.
struct Key(Option<Kind>);

impl<'de> DeserializeSeed<'de> for Key {
    type Value = &'static str;

    fn deserialize<D: Deserializer<'de>>(self, d: D) -> Result<Self::Value, D::Error> {
        d.deserialize_identifier(self)
    }
}

impl<'de> Visitor<'de> for Key {
    type Value = &'static str;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("a field name of a design delta")
    }

    fn visit_str<E: de::Error>(self, v: &str) -> Result<Self::Value, E> {
        let allowed = self.0.map_or(ALL, Kind::fields);
        allowed
            .iter()
            .find(|f| **f == v)
            .copied()
            .ok_or_else(|| E::unknown_field(v, allowed))
    }
}

/// The fields of a delta as read, before its kind decides which it needs.
struct Fields<N> {
    kind: Option<Kind>,
    components: Option<Vec<String>>,
    component: Option<String>,
    mass: Option<String>,
    normalised_i11: Option<N>,
    offset: Option<[N; 3]>,
    factor: Option<N>,
    property: Option<SectionProperty>,
    span_range: Option<[N; 2]>,
    angle_deg: Option<N>,
    section_law: Option<SizeLaw>,
    rigid: Option<N>,
}

fn set<T, E: de::Error>(slot: &mut Option<T>, name: &'static str, value: T) -> Result<(), E> {
    if slot.is_some() {
        return Err(E::duplicate_field(name));
    }
    *slot = Some(value);
    Ok(())
}

fn need<T, E: de::Error>(slot: Option<T>, name: &'static str) -> Result<T, E> {
    slot.ok_or_else(|| E::missing_field(name))
}

impl<N> Fields<N> {
    fn into_delta<E: de::Error>(self) -> Result<DesignDelta<N>, E> {
        let kind = need(self.kind, "kind")?;
        let allowed = kind.fields();
        for (name, present) in [
            ("components", self.components.is_some()),
            ("component", self.component.is_some()),
            ("mass", self.mass.is_some()),
            ("normalised_i11", self.normalised_i11.is_some()),
            ("offset", self.offset.is_some()),
            ("factor", self.factor.is_some()),
            ("property", self.property.is_some()),
            ("span_range", self.span_range.is_some()),
            ("angle_deg", self.angle_deg.is_some()),
            ("section_law", self.section_law.is_some()),
            ("rigid", self.rigid.is_some()),
        ] {
            if present && !allowed.contains(&name) {
                return Err(E::unknown_field(name, allowed));
            }
        }
        Ok(match kind {
            Kind::WingStiffness => DesignDelta::WingStiffness {
                components: self.components.unwrap_or_default(),
                normalised_i11: need(self.normalised_i11, "normalised_i11")?,
            },
            Kind::Translate => DesignDelta::Translate {
                components: need(self.components, "components")?,
                offset: need(self.offset, "offset")?,
            },
            Kind::TranslateSymmetric => {
                let list = need(self.components, "components")?;
                let n = list.len();
                DesignDelta::TranslateSymmetric {
                    components: list.try_into().map_err(|_| {
                        E::invalid_length(n, &"`components`: the right, then the left component")
                    })?,
                    offset: need(self.offset, "offset")?,
                }
            }
            Kind::ScaleMass => DesignDelta::ScaleMass {
                component: need(self.component, "component")?,
                mass: self.mass,
                factor: need(self.factor, "factor")?,
            },
            Kind::MoveMass => DesignDelta::MoveMass {
                component: need(self.component, "component")?,
                mass: need(self.mass, "mass")?,
                offset: need(self.offset, "offset")?,
            },
            Kind::ScaleSection => {
                let components = need(self.components, "components")?;
                let property = need(self.property, "property")?;
                let factor = need(self.factor, "factor")?;
                match self.span_range {
                    None => DesignDelta::ScaleSection {
                        components,
                        property,
                        factor,
                    },
                    Some(span_range) => DesignDelta::ScaleSectionSpan {
                        components,
                        property,
                        factor,
                        span_range,
                    },
                }
            }
            Kind::Sweep => DesignDelta::Sweep {
                components: need(self.components, "components")?,
                angle_deg: need(self.angle_deg, "angle_deg")?,
            },
            Kind::Dihedral => DesignDelta::Dihedral {
                components: need(self.components, "components")?,
                angle_deg: need(self.angle_deg, "angle_deg")?,
            },
            Kind::ScaleSurface => DesignDelta::ScaleSurface {
                components: need(self.components, "components")?,
                factor: need(self.factor, "factor")?,
                section_law: need(self.section_law, "section_law")?,
            },
            Kind::MakeRigid => DesignDelta::MakeRigid {
                components: need(self.components, "components")?,
                rigid: need(self.rigid, "rigid")?,
            },
        })
    }
}

struct DeltaVisitor<N>(PhantomData<N>);

impl<'de, N: Deserialize<'de>> Visitor<'de> for DeltaVisitor<N> {
    type Value = DesignDelta<N>;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str(
            "a design delta: an object with \"kind\" (wing_stiffness, translate, \
             translate_symmetric, scale_mass, move_mass, scale_section, sweep, dihedral, \
             scale_surface or make_rigid) and its fields",
        )
    }

    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Self::Value, A::Error> {
        let mut f = Fields {
            kind: None,
            components: None,
            component: None,
            mass: None,
            normalised_i11: None,
            offset: None,
            factor: None,
            property: None,
            span_range: None,
            angle_deg: None,
            section_law: None,
            rigid: None,
        };
        while let Some(key) = map.next_key_seed(Key(f.kind))? {
            match key {
                "kind" => set(&mut f.kind, key, map.next_value()?)?,
                "components" if f.kind == Some(Kind::TranslateSymmetric) => {
                    let pair: [String; 2] = map.next_value()?;
                    set(&mut f.components, key, pair.to_vec())?
                }
                "components" => set(&mut f.components, key, map.next_value()?)?,
                "component" => set(&mut f.component, key, map.next_value()?)?,
                "mass" => set(&mut f.mass, key, map.next_value()?)?,
                "normalised_i11" => set(&mut f.normalised_i11, key, map.next_value()?)?,
                "offset" => set(&mut f.offset, key, map.next_value()?)?,
                "factor" => set(&mut f.factor, key, map.next_value()?)?,
                "property" => set(&mut f.property, key, map.next_value()?)?,
                "span_range" => set(&mut f.span_range, key, map.next_value()?)?,
                "angle_deg" => set(&mut f.angle_deg, key, map.next_value()?)?,
                "section_law" => set(&mut f.section_law, key, map.next_value()?)?,
                "rigid" => set(&mut f.rigid, key, map.next_value()?)?,
                other => return Err(de::Error::unknown_field(other, ALL)),
            }
        }
        f.into_delta()
    }
}

impl<'de, N: Deserialize<'de>> Deserialize<'de> for DesignDelta<N> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_map(DeltaVisitor(PhantomData))
    }
}
