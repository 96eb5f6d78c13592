//! Shadow parameters by descriptor: read and set a [`ShadowSettings`]
//! field through its [`ShadowParam`], in the text its flag takes, so tools
//! (the viewer's panels) need no code per parameter.

use super::descriptor::{self as sd, ShadowParam};
use super::{MomentPrecision, ShadowFilter, ShadowSettings, ShadowWarp};
use crate::{Error, Result};

impl ShadowSettings {
    /// The parameters of the technique's parts, each once, in the order of
    /// its parts (splits, warp, filter).
    pub fn params(&self) -> Vec<&'static ShadowParam> {
        let mut out: Vec<&'static ShadowParam> = Vec::new();
        for d in sd::parts_of(&self.technique) {
            for &p in d.params {
                if !out.iter().any(|q| q.flag == p.flag) {
                    out.push(p);
                }
            }
        }
        // Every map has a resolution, whatever its filter lists.
        if !out.iter().any(|q| q.flag == sd::SHADOW_RES.flag) {
            out.insert(0, &sd::SHADOW_RES);
        }
        out
    }

    /// `p`'s value in the text its flag takes; `None` where the technique
    /// has no such parameter.
    pub fn param_value(&self, p: &ShadowParam) -> Option<String> {
        let t = &self.technique;
        Some(match p.flag {
            "shadow-res" => self.resolution.to_string(),
            "stabilize" => self.stabilize.to_string(),
            "debug-splits" => self.debug_splits.to_string(),
            "pcf-kernel" => match t.filter {
                ShadowFilter::Pcf { kernel } => kernel.to_string(),
                _ => return None,
            },
            "vsm-blur" | "bleed" => match t.filter {
                ShadowFilter::Vsm { blur, bleed } | ShadowFilter::Evsm { blur, bleed } => {
                    if p.flag == "bleed" {
                        bleed.to_string()
                    } else {
                        blur.to_string()
                    }
                }
                _ => return None,
            },
            "vsm-anisotropy" => self.vsm_anisotropy.to_string(),
            "moments" => match self.moment_precision {
                MomentPrecision::Auto => "auto",
                MomentPrecision::F32 => "f32",
                MomentPrecision::F16 => "f16",
            }
            .to_string(),
            "splits" => t.splits?.0.to_string(),
            "split-scheme" => t.splits?.1.to_string(),
            "split-blend" => self.split_blend.to_string(),
            "psm-near" => (t.warp == ShadowWarp::Psm).then(|| self.psm.near_ratio.to_string())?,
            _ => return None,
        })
    }

    /// Sets `p` from the text its flag takes, then checks the settings
    /// (`max_dim`: the device's largest texture side). On error the
    /// settings are unchanged.
    pub fn set_param(&mut self, p: &ShadowParam, value: &str, max_dim: u32) -> Result<()> {
        let mut s = *self;
        let bad = |why: String| Error::param(p.flag, why);
        let uint = || -> Result<u32> {
            value
                .trim()
                .parse::<u32>()
                .map_err(|_| bad(format!("'{value}' is not a whole number")))
        };
        let float = || -> Result<f32> {
            value
                .trim()
                .parse::<f32>()
                .map_err(|_| bad(format!("'{value}' is not a number")))
        };
        let flag = || -> Result<bool> {
            value
                .trim()
                .parse::<bool>()
                .map_err(|_| bad(format!("'{value}' is not true or false")))
        };
        let name = s.technique.name();
        let missing = || bad(format!("{name} has no such parameter"));
        match p.flag {
            "shadow-res" => s.resolution = uint()?,
            "stabilize" => s.stabilize = flag()?,
            "debug-splits" => s.debug_splits = flag()?,
            "pcf-kernel" => match &mut s.technique.filter {
                ShadowFilter::Pcf { kernel } => *kernel = uint()?,
                _ => return Err(missing()),
            },
            "vsm-blur" | "bleed" => match &mut s.technique.filter {
                ShadowFilter::Vsm { blur, bleed } | ShadowFilter::Evsm { blur, bleed } => {
                    if p.flag == "bleed" {
                        *bleed = float()?;
                    } else {
                        *blur = uint()?;
                    }
                }
                _ => return Err(missing()),
            },
            "vsm-anisotropy" => {
                s.vsm_anisotropy = u16::try_from(uint()?).map_err(|e| bad(e.to_string()))?
            }
            "moments" => s.moment_precision = value.trim().parse()?,
            "splits" | "split-scheme" => {
                let Some((n, scheme)) = &mut s.technique.splits else {
                    return Err(missing());
                };
                if p.flag == "splits" {
                    *n = uint()?;
                } else {
                    *scheme = value.parse()?;
                }
            }
            "split-blend" => s.split_blend = float()?,
            "psm-near" if s.technique.warp == ShadowWarp::Psm => s.psm.near_ratio = float()?,
            _ => return Err(missing()),
        }
        s.validate(max_dim)?;
        *self = s;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shadow::technique::NAMES;
    use crate::shadow::ShadowTechnique;

    fn every_settings() -> Vec<ShadowSettings> {
        let mut names: Vec<&str> = NAMES.to_vec();
        names.extend(["psm+pcf", "pssm+psm+vsm", "lispsm+evsm"]);
        names
            .into_iter()
            .filter_map(|n| ShadowTechnique::parse(n).unwrap())
            .map(ShadowSettings::new)
            .collect()
    }

    /// Every parameter a technique's descriptors list can be read and set
    /// back through its descriptor: a new parameter without a setter fails.
    #[test]
    fn every_listed_parameter_reads_and_sets() {
        for s in every_settings() {
            for p in s.params() {
                let v = s
                    .param_value(p)
                    .unwrap_or_else(|| panic!("{}: no value for --{}", s.technique.name(), p.flag));
                let mut t = s;
                t.set_param(p, &v, 16384)
                    .unwrap_or_else(|e| panic!("{}: --{} {v}: {e}", s.technique.name(), p.flag));
                assert_eq!(t.param_value(p).as_deref(), Some(v.as_str()));
            }
        }
    }

    #[test]
    fn set_param_changes_the_field_and_rejects_bad_values_unchanged() {
        let mut s = ShadowSettings::new(ShadowTechnique::parse("pssm+vsm").unwrap().unwrap());
        s.set_param(&sd::SPLITS, "4", 4096).unwrap();
        assert_eq!(s.technique.splits.unwrap().0, 4);
        s.set_param(&sd::BLEED, "0.4", 4096).unwrap();
        assert_eq!(s.param_value(&sd::BLEED).unwrap(), "0.4");
        let before = s;
        assert!(s.set_param(&sd::BLEED, "1.5", 4096).is_err());
        assert!(s.set_param(&sd::VSM_BLUR, "4", 4096).is_err());
        assert!(s.set_param(&sd::SHADOW_RES, "9000", 4096).is_err());
        assert!(s.set_param(&sd::PCF_KERNEL, "3", 4096).is_err());
        assert!(s.set_param(&sd::SPLITS, "two", 4096).is_err());
        assert_eq!(s, before);
    }
}
