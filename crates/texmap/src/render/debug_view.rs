//! Debug views: the forward pass draws one quantity of the technique or
//! the shadow map in place of the shaded colour. `render --debug-view` and
//! the viewer's debug menu list these.

use crate::{Error, Result};

/// What the forward pass draws in place of the shaded colour.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum DebugView {
    /// The shaded image.
    #[default]
    Off,
    /// The shading normal, world space, as 0.5 + 0.5 · n.
    Normals,
    /// The UV offset of the parallax techniques: red and green are the u
    /// and v offset, 0.5 for none, ±0.05 UV at the ends.
    UvOffset,
    /// Height-map reads per pixel, as a heat map from 0 (blue) to 64 (red).
    HeightReads,
    /// The technique's self-shadow term for the first light (white: lit).
    SelfShadow,
    /// The colour of the shadow map's split (layer) each pixel reads.
    Splits,
    /// The shadow map's texel edges projected on the receivers; where
    /// texels are under 4 pixels wide, the edges of the smallest 2^k-texel
    /// blocks that are not (yellow for single texels, toward cyan as k
    /// grows).
    TexelGrid,
    /// Perspective aliasing: a projected shadow-map texel's width over the
    /// pixel's (Stamminger & Drettakis 2002, dp/ds), log₂ as a heat map:
    /// green 1, blue ≤ 1/8 (oversampled), red ≥ 8 (undersampled).
    Aliasing,
}

impl DebugView {
    pub const ALL: [DebugView; 8] = [
        DebugView::Off,
        DebugView::Normals,
        DebugView::UvOffset,
        DebugView::HeightReads,
        DebugView::SelfShadow,
        DebugView::Splits,
        DebugView::TexelGrid,
        DebugView::Aliasing,
    ];

    pub fn name(self) -> &'static str {
        match self {
            DebugView::Off => "off",
            DebugView::Normals => "normals",
            DebugView::UvOffset => "uv-offset",
            DebugView::HeightReads => "height-reads",
            DebugView::SelfShadow => "self-shadow",
            DebugView::Splits => "splits",
            DebugView::TexelGrid => "texel-grid",
            DebugView::Aliasing => "aliasing",
        }
    }

    /// One line for menus and `--help`.
    pub fn doc(self) -> &'static str {
        match self {
            DebugView::Off => "the shaded image",
            DebugView::Normals => "shading normals (world space)",
            DebugView::UvOffset => "parallax UV offset (red: u, green: v; ±0.05 UV)",
            DebugView::HeightReads => "height reads per pixel (blue 0 … red 64)",
            DebugView::SelfShadow => "self-shadow term of the first light",
            DebugView::Splits => "shadow-map split per pixel",
            DebugView::TexelGrid => {
                "shadow-map texel edges on the receivers (2^k-texel blocks where texels are small)"
            }
            DebugView::Aliasing => "shadow texel / pixel width, log2 (blue 1/8, green 1, red 8)",
        }
    }

    /// The value the forward shader's `frame.debug_view` switches on.
    pub(crate) fn id(self) -> u32 {
        DebugView::ALL.iter().position(|&v| v == self).unwrap_or(0) as u32
    }
}

impl std::fmt::Display for DebugView {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for DebugView {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        DebugView::ALL
            .into_iter()
            .find(|v| v.name() == s)
            .ok_or_else(|| {
                let names: Vec<&str> = DebugView::ALL.iter().map(|v| v.name()).collect();
                Error::param(
                    "debug view",
                    format!("'{s}' is not one of {}", names.join(", ")),
                )
            })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_and_ids_are_distinct() {
        for (i, v) in DebugView::ALL.into_iter().enumerate() {
            assert_eq!(v.name().parse::<DebugView>().unwrap(), v);
            assert_eq!(v.id(), i as u32);
        }
        assert!("nope".parse::<DebugView>().is_err());
    }
}
