//! The methods the demo cycles through: Bevy's own parallax mapping and
//! texmap's techniques.

use bevy::pbr::ParallaxMappingMethod;
use texmap_bevy::Technique;

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Method {
    /// Bevy's relief mapping, its demo's default (4 binary steps).
    BevyRelief,
    /// Bevy's parallax occlusion mapping.
    BevyOcclusion,
    Texmap(Technique),
}

impl Method {
    pub fn all() -> Vec<Method> {
        let mut all = vec![Method::BevyRelief, Method::BevyOcclusion];
        all.extend(Technique::ALL.iter().map(|&t| Method::Texmap(t)));
        all
    }

    pub fn name(self) -> &'static str {
        match self {
            Method::BevyRelief => "bevy-relief",
            Method::BevyOcclusion => "bevy-occlusion",
            Method::Texmap(t) => t.name(),
        }
    }

    pub fn parse(s: &str) -> Result<Method, String> {
        Method::all()
            .into_iter()
            .find(|m| m.name() == s)
            .ok_or_else(|| {
                let names: Vec<&str> = Method::all().iter().map(|m| m.name()).collect();
                format!("unknown method '{s}' (one of {})", names.join(", "))
            })
    }

    /// Bevy's method, for Bevy's own methods.
    pub fn bevy(self) -> Option<ParallaxMappingMethod> {
        match self {
            Method::BevyRelief => Some(ParallaxMappingMethod::Relief { max_steps: 4 }),
            Method::BevyOcclusion => Some(ParallaxMappingMethod::Occlusion),
            Method::Texmap(_) => None,
        }
    }

    pub fn technique(self) -> Option<Technique> {
        match self {
            Method::Texmap(t) => Some(t),
            _ => None,
        }
    }

    /// The next method, for the Space key.
    pub fn next(self) -> Method {
        let all = Method::all();
        let i = all.iter().position(|&m| m == self).unwrap_or(0);
        all[(i + 1) % all.len()]
    }
}
