//! Shadow techniques as the command line names them, and their parameters.
//!
//! | technique | cost | artifacts | source |
//! |---|---|---|---|
//! | `basic` | 1 depth pass, 1 tap | aliasing (jagged edges) where texels are large on screen | Williams 1978 |
//! | `pcf` | 1 depth pass, k² bilinear compare taps | soft but uniform-width edges; kernel widens acne margins | Reeves et al. 1987 |
//! | `pssm` | one depth pass per split, 1 tap (`+pcf`: k² taps) | seams at split borders | Zhang et al. 2006 |
//! | `vsm` | moment pass, one prefilter pass (9 bilinear fetches for 5×5) and mips, 1 trilinear tap | light bleeding where occluders overlap | Donnelly & Lauritzen 2006 |
//! | `evsm` | as `vsm` with 4 moments | far less bleeding; overflow limits the exponents | Lauritzen & McCool 2008 |
//! | `lispsm` | as `basic`; the fit warps the map with a perspective in light space | texel density varies across the map; degenerates to `basic` when the view looks along the light | Wimmer et al. 2004 |
//! | `psm` | as `basic`; the map is drawn in the camera's post-perspective space | little gain for lights from behind; falls back to `basic` where the light's vanishing point nears the image | Stamminger & Drettakis 2002 |

use super::descriptor::{self as sd, ShadowDescriptor};
use super::filters::{self, FilterDescriptor, ShadowFilter};
use super::splits::SplitScheme;
use super::warps::{self, ShadowWarp, WarpDescriptor};
use crate::{Error, Result};

/// A shadow technique: a filter, optionally on parallel splits, optionally
/// warped.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShadowTechnique {
    pub filter: ShadowFilter,
    /// Parallel-split shadow maps (Zhang et al. 2006): the number of splits
    /// and the scheme that places them. `None` is a single map.
    pub splits: Option<(u32, SplitScheme)>,
    /// The projection of each (split's) map.
    pub warp: ShadowWarp,
}

/// Every technique's name with its default settings, in the order
/// galleries and reports list them, from the descriptors: `none`, each
/// filter, `pssm` with each filter, each warp, and `pssm` with each warp
/// that follows the sun. More combinations parse (`lispsm+pcf`,
/// `pssm+lispsm+vsm`, …).
pub fn names() -> Vec<String> {
    let mut v = vec!["none".to_string()];
    let plain = filters::ALL.iter().map(|f| f.name().to_string());
    v.extend(plain);
    let basic = filters::basic::BASIC.name();
    let split = sd::PSSM.about.name;
    v.push(split.to_string());
    let split_filters = filters::ALL.iter().filter(|f| f.name() != basic);
    v.extend(split_filters.map(|f| format!("{split}+{}", f.name())));
    let warps: Vec<&ShadowDescriptor> = warps::ALL.iter().map(|w| &w.part).collect();
    v.extend(warps.iter().map(|d| d.about.name.to_string()));
    let sun_warps = warps.iter().filter(|d| d.needs_directional_light);
    v.extend(sun_warps.map(|d| format!("{split}+{}", d.about.name)));
    v
}

/// Every part, in the order names are written: splits, every built-in
/// warp ([`warps::ALL`]), then every built-in filter
/// ([`filters::ALL`]).
pub fn parts() -> Vec<&'static ShadowDescriptor> {
    let warps = warps::ALL.iter().map(|w| &w.part);
    let filters = filters::ALL.iter().map(|f| &f.part);
    std::iter::once(&sd::PSSM)
        .chain(warps)
        .chain(filters)
        .collect()
}

/// The names the command line takes, for help and errors.
pub fn known_names() -> String {
    let filters: Vec<&str> = filters::ALL.iter().map(|f| f.name()).collect();
    let warps: Vec<String> = warps::ALL
        .iter()
        .map(|w| format!("{}+", w.name()))
        .collect();
    format!(
        "{}, and [{}+][{}] before {}",
        names().join(", "),
        sd::PSSM.about.name,
        warps.join("|"),
        filters.join(", ")
    )
}

impl ShadowTechnique {
    pub const BASIC: ShadowTechnique = ShadowTechnique {
        filter: ShadowFilter::new(&filters::basic::BASIC),
        splits: None,
        warp: ShadowWarp::NONE,
    };

    /// A filter on one orthographic map.
    pub const fn single(filter: ShadowFilter) -> ShadowTechnique {
        ShadowTechnique {
            filter,
            splits: None,
            warp: ShadowWarp::NONE,
        }
    }

    /// Parses `none`, or `[pssm+][warp+]filter` where the warp is one of
    /// the warp descriptors (`lispsm`, `psm`) and the filter one of
    /// [`filters::ALL`] (`basic` may be left out after a prefix): `pssm`,
    /// `pssm+pcf`, `lispsm`, `pssm+lispsm`, `lispsm+vsm`, … `None` means no
    /// shadows.
    pub fn parse(s: &str) -> Result<Option<ShadowTechnique>> {
        Self::parse_with(s, filters::ALL)
    }

    /// [`ShadowTechnique::parse`] over the filters `filters` (a program's
    /// own filter among them).
    pub fn parse_with(
        s: &str,
        filters: &[&'static FilterDescriptor],
    ) -> Result<Option<ShadowTechnique>> {
        let parts: Vec<&str> = s.split('+').map(str::trim).collect();
        if parts == ["none"] {
            return Ok(None);
        }
        let mut rest = parts.as_slice();
        let mut t = ShadowTechnique::BASIC;
        if let [first, tail @ ..] = rest {
            if *first == sd::PSSM.about.name {
                t.splits = Some((3, SplitScheme::default()));
                rest = tail;
            }
        }
        if let [first, tail @ ..] = rest {
            if let Some(w) = WarpDescriptor::by_name(first) {
                t.warp = ShadowWarp::of(w);
                rest = tail;
            }
        }
        let prefixed = t.splits.is_some() || t.warp != ShadowWarp::NONE;
        let filter = |name: &str| filters.iter().copied().find(|d| d.name() == name);
        t.filter = match rest {
            [] if prefixed => ShadowFilter::new(&filters::basic::BASIC),
            [name] if filter(name).is_some() => {
                ShadowFilter::new(filter(name).expect("just found"))
            }
            _ => {
                return Err(Error::param(
                    "shadow technique",
                    format!("'{s}' is not one of {}", known_names()),
                ))
            }
        };
        Ok(Some(t))
    }

    /// The stable name, from the descriptors of its parts; a filter
    /// after a prefix is left out when it is `basic`.
    pub fn name(&self) -> String {
        let parts = self.parts();
        let n = parts.len();
        let basic = filters::basic::BASIC.name();
        parts
            .iter()
            .enumerate()
            .filter(|(i, d)| n == 1 || *i + 1 < n || d.about.name != basic)
            .map(|(_, d)| d.about.name)
            .collect::<Vec<_>>()
            .join("+")
    }

    /// Whether the technique follows a directional light only (splits and
    /// warps are built from the sun's direction and the view).
    pub fn needs_directional_light(&self) -> bool {
        self.parts().iter().any(|d| d.needs_directional_light)
    }

    /// The descriptors it is made of: splits, warp, filter.
    pub fn parts(&self) -> Vec<&'static ShadowDescriptor> {
        let mut v = Vec::new();
        if self.splits.is_some() {
            v.push(&sd::PSSM);
        }
        v.extend(self.warp.descriptor().map(|w| &w.part));
        v.push(&self.filter.descriptor().part);
        v
    }

    /// Its name with the filter's kernel (`pcf 5x5`), as reports label
    /// rows.
    pub fn label(&self) -> String {
        match self.filter.size() {
            Some(k) => format!("{} {k}x{k}", self.name()),
            None => self.name(),
        }
    }

    /// Number of layers of the shadow map array.
    pub fn layers(&self) -> u32 {
        self.splits.map(|(n, _)| n).unwrap_or(1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shadow::ShadowSettings;

    #[test]
    fn every_listed_name_parses_back_to_itself() {
        let names = names();
        assert!(names.len() >= 12, "{names:?}");
        for n in &names {
            match ShadowTechnique::parse(n).unwrap() {
                None => assert_eq!(n, "none"),
                Some(t) => assert_eq!(&t.name(), n),
            }
        }
    }

    #[test]
    fn names_parse_and_round_trip() {
        assert_eq!(ShadowTechnique::parse("none").unwrap(), None);
        for n in [
            "basic",
            "pcf",
            "pssm",
            "pssm+pcf",
            "vsm",
            "evsm",
            "pssm+vsm",
            "pssm+evsm",
            "lispsm",
            "pssm+lispsm",
            "lispsm+pcf",
            "pssm+lispsm+vsm",
            "psm",
            "psm+pcf",
            "psm+vsm",
            "psm+evsm",
            "pssm+psm",
        ] {
            assert_eq!(ShadowTechnique::parse(n).unwrap().unwrap().name(), n);
        }
        assert_eq!(
            ShadowTechnique::parse("pssm+basic")
                .unwrap()
                .unwrap()
                .name(),
            "pssm"
        );
        for bad in [
            "lispsm+pssm",
            "pcf+pssm",
            "pssm+pssm",
            "lispsm+lispsm",
            "lispsm+psm",
            "psm+lispsm",
            "psm+pssm",
            "pcf+vsm",
            "",
        ] {
            assert!(
                matches!(ShadowTechnique::parse(bad), Err(Error::InvalidParam { .. })),
                "{bad}"
            );
        }
        assert!(matches!(
            ShadowTechnique::parse("blur"),
            Err(Error::InvalidParam { .. })
        ));
    }

    #[test]
    fn budgets_match_the_issue_example() {
        let pssm = ShadowTechnique::parse("pssm").unwrap().unwrap();
        assert_eq!(ShadowSettings::with_budget(pssm, 2048).resolution, 1182);
        assert_eq!(
            ShadowSettings::with_budget(ShadowTechnique::BASIC, 2048).resolution,
            2048
        );
    }
}
