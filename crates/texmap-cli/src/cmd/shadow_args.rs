//! The shadow parameter flags, generated from the shadow descriptors
//! (`texmap::shadow::descriptor` and each filter's module): a new filter's
//! parameter gets its flag, help and range check without code here.

use super::groups::ShadowResArgs;
use clap::{Arg, ArgAction, ArgMatches, Args, Command, FromArgMatches};
use texmap::shadow::descriptor::{self as sd, ShadowDescriptor};
use texmap::shadow::param::{ShadowParam, ShadowParamKind};
use texmap::shadow::{ShadowSettings, ShadowTechnique};

/// Shadow-map parameters; unset flags keep the technique's defaults.
#[derive(Clone, Debug)]
pub struct ShadowArgs {
    pub res: ShadowResArgs,
    /// Whether `--shadow-res` was given (not its default).
    res_given: bool,
    pub params: ShadowParamArgs,
}

/// Every shadow parameter's flag but `--shadow-res` (whose meaning differs
/// between commands: one map's side, or the evaluations' texel budget).
#[derive(Clone, Debug, Default)]
pub struct ShadowParamArgs {
    /// The flags given, with their text, in the order of the descriptors.
    pub values: Vec<(&'static ShadowParam, String)>,
}

/// Every parameter of every part, each once, but the resolution (its own
/// flag group, whose meaning differs between commands).
fn all_params() -> Vec<&'static ShadowParam> {
    let mut out: Vec<&'static ShadowParam> = Vec::new();
    for d in texmap::shadow::technique::parts() {
        for &p in d.params {
            if p.flag != sd::SHADOW_RES.flag && !out.iter().any(|q| q.flag == p.flag) {
                out.push(p);
            }
        }
    }
    out
}

/// The parts that take `p`, for the error when a technique lacks it.
fn parts_with(p: &ShadowParam) -> Vec<&'static str> {
    let has = |d: &&ShadowDescriptor| d.params.iter().any(|q| q.flag == p.flag);
    texmap::shadow::technique::parts()
        .into_iter()
        .filter(has)
        .map(|d| d.about.name)
        .collect()
}

/// A shadow flag's help, from its descriptor.
pub fn help(p: &ShadowParam) -> String {
    let doc = p.doc.trim_end_matches('.');
    match (p.range().as_str(), p.kind) {
        (_, ShadowParamKind::Bool) => format!("{doc}."),
        ("", _) => format!("{doc} (default {}).", p.default),
        (range, _) => format!("{doc}: {range} (default {}).", p.default),
    }
}

fn arg_for(p: &'static ShadowParam) -> Arg {
    let arg = Arg::new(p.flag).long(p.flag).help(help(p));
    match p.kind {
        ShadowParamKind::Bool => arg.action(ArgAction::SetTrue),
        ShadowParamKind::Number { .. } => arg.value_name("X").allow_negative_numbers(true),
        ShadowParamKind::Words { .. } => arg.value_name("NAME"),
        _ => arg.value_name("N"),
    }
}

impl Args for ShadowParamArgs {
    fn augment_args(mut cmd: Command) -> Command {
        for p in all_params() {
            cmd = cmd.arg(arg_for(p));
        }
        cmd
    }

    fn augment_args_for_update(cmd: Command) -> Command {
        Self::augment_args(cmd)
    }
}

impl FromArgMatches for ShadowParamArgs {
    fn from_arg_matches(m: &ArgMatches) -> Result<Self, clap::Error> {
        let mut s = ShadowParamArgs::default();
        s.update_from_arg_matches(m)?;
        Ok(s)
    }

    fn update_from_arg_matches(&mut self, m: &ArgMatches) -> Result<(), clap::Error> {
        for p in all_params() {
            let value = match p.kind {
                ShadowParamKind::Bool => m.get_flag(p.flag).then(|| "true".to_string()),
                _ => m.get_one::<String>(p.flag).cloned(),
            };
            if let Some(v) = value {
                self.values.retain(|(q, _)| q.flag != p.flag);
                self.values.push((p, v));
            }
        }
        Ok(())
    }
}

impl Args for ShadowArgs {
    fn augment_args(cmd: Command) -> Command {
        ShadowParamArgs::augment_args(ShadowResArgs::augment_args(cmd))
    }

    fn augment_args_for_update(cmd: Command) -> Command {
        Self::augment_args(cmd)
    }
}

impl FromArgMatches for ShadowArgs {
    fn from_arg_matches(m: &ArgMatches) -> Result<Self, clap::Error> {
        let mut s = ShadowArgs {
            res: ShadowResArgs::from_arg_matches(m)?,
            res_given: false,
            params: ShadowParamArgs::default(),
        };
        s.update_from_arg_matches(m)?;
        Ok(s)
    }

    fn update_from_arg_matches(&mut self, m: &ArgMatches) -> Result<(), clap::Error> {
        self.res.update_from_arg_matches(m)?;
        self.res_given |=
            m.value_source("shadow_res") == Some(clap::parser::ValueSource::CommandLine);
        self.params.update_from_arg_matches(m)
    }
}

impl ShadowArgs {
    /// The settings for `--shadow NAME`, or `None` for `none`: each flag
    /// given is set through its descriptor (`ShadowSettings::set_param`).
    pub fn settings(&self, name: &str) -> anyhow::Result<Option<ShadowSettings>> {
        let Some(t) = ShadowTechnique::parse(name)? else {
            return Ok(None);
        };
        let mut s = ShadowSettings::new(t);
        s.resolution = self.res.resolution()?;
        let has = s.params();
        for (p, value) in &self.params.values {
            if !has.iter().any(|q| q.flag == p.flag) {
                anyhow::bail!(
                    "invalid arguments: --{} needs {}",
                    p.flag,
                    parts_with(p).join(" or ")
                );
            }
            // The adapter's size limit is checked when rendering.
            s.set_param(p, value, u32::MAX)?;
        }
        s.validate(u32::MAX)?;
        Ok(Some(s))
    }
}

impl ShadowArgs {
    /// Sets each flag given on every one of `settings` whose technique
    /// takes it, and `--shadow-res` where it was given (`bench`, where two
    /// configurations share the flags); a flag that none of them takes is
    /// an error.
    pub fn apply_to(&self, settings: &mut [&mut Option<ShadowSettings>]) -> anyhow::Result<()> {
        for (p, value) in &self.params.values {
            let mut used = false;
            for s in settings.iter_mut().filter_map(|s| s.as_mut()) {
                if s.params().iter().any(|q| q.flag == p.flag) {
                    s.set_param(p, value, u32::MAX)?;
                    used = true;
                }
            }
            if !used {
                anyhow::bail!(
                    "invalid arguments: --{} needs {}",
                    p.flag,
                    parts_with(p).join(" or ")
                );
            }
        }
        if self.res_given {
            let res = self.res.resolution()?;
            for s in settings.iter_mut().filter_map(|s| s.as_mut()) {
                s.resolution = res;
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(args: &[&str]) -> ShadowArgs {
        let cmd = ShadowArgs::augment_args(Command::new("t"));
        let m = cmd.try_get_matches_from(args).unwrap();
        ShadowArgs::from_arg_matches(&m).unwrap()
    }

    #[test]
    fn flags_set_their_parameters_and_refuse_techniques_without_them() {
        let a = parse(&["t", "--pcf-kernel", "7", "--stabilize"]);
        let s = a.settings("pcf").unwrap().unwrap();
        assert_eq!(s.technique.filter.size(), Some(7));
        assert!(s.stabilize);
        let e = a.settings("vsm").unwrap_err().to_string();
        assert!(e.contains("--pcf-kernel needs pcf"), "{e}");
        let bad = parse(&["t", "--bleed", "2"]);
        assert!(bad.settings("vsm").is_err());
        assert!(parse(&["t"]).settings("none").unwrap().is_none());
    }

    #[test]
    fn apply_to_sets_the_techniques_that_take_a_flag_and_refuses_when_none_does() {
        let a = parse(&["t", "--pcf-kernel", "7"]);
        let technique = |n| {
            Some(ShadowSettings::new(
                ShadowTechnique::parse(n).unwrap().unwrap(),
            ))
        };
        let (mut pcf, mut vsm) = (technique("pcf"), technique("vsm"));
        a.apply_to(&mut [&mut pcf, &mut vsm]).unwrap();
        assert_eq!(pcf.unwrap().technique.filter.size(), Some(7));
        assert_eq!(vsm.unwrap().technique.filter.size(), Some(5));
        assert_eq!(pcf.unwrap().resolution, 2048);
        let e = a.apply_to(&mut [&mut vsm]).unwrap_err().to_string();
        assert!(e.contains("--pcf-kernel needs pcf"), "{e}");
        let res = parse(&["t", "--shadow-res", "512"]);
        res.apply_to(&mut [&mut vsm]).unwrap();
        assert_eq!(vsm.unwrap().resolution, 512);
    }
}
