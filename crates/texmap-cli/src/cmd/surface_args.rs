//! The height-field parameter flags, generated from the parameter
//! descriptors of the surface techniques (`texmap::surface::params`): a new
//! parameter gets its flag, help and range check from its descriptor.

use clap::{Arg, ArgAction, ArgMatches, Command};
use texmap::surface::{Param, ParamKind, ParamValue, Preset, SurfaceParams, SurfaceTechnique};

/// Parameters of the height-field techniques; unset flags keep the preset's
/// (or the default's) value.
#[derive(Clone, Debug, Default)]
pub struct SurfaceArgs {
    /// Published settings: policarpo2005, tatarchuk2006 or bevy.
    pub preset: Option<String>,
    /// The flags given, in the order of the descriptors.
    values: Vec<(&'static Param, ParamValue)>,
}

/// The flag's id and name, kept for the process (clap wants 'static ids
/// when the command is built; lookups take any &str).
fn flag_name(p: &Param) -> &'static str {
    Box::leak(p.flag().into_boxed_str())
}

fn arg_for(p: &'static Param) -> Arg {
    let name = flag_name(p);
    let arg = Arg::new(name).long(name);
    let doc = p.doc.trim_end_matches('.');
    match (p.kind, p.default_value()) {
        (ParamKind::Bool, ParamValue::Bool(true)) => arg
            .action(ArgAction::SetTrue)
            .help(format!("Turn off (on by default): {doc}.")),
        (ParamKind::Bool, _) => arg.action(ArgAction::SetTrue).help(p.doc),
        (ParamKind::U32 { min, max }, d) => arg
            .value_parser(clap::value_parser!(u32))
            .value_name("N")
            .help(format!("{doc} ({min} to {max}; default {d}).")),
        (ParamKind::F32 { min, max }, d) => arg
            .value_parser(clap::value_parser!(f32))
            .value_name("X")
            .help(format!("{doc} ({min} to {max}; default {d}).")),
    }
}

impl clap::Args for SurfaceArgs {
    fn augment_args(cmd: Command) -> Command {
        let names: Vec<&str> = Preset::ALL.iter().map(|p| p.name()).collect();
        let mut cmd = cmd.arg(
            Arg::new("preset")
                .long("preset")
                .value_name("NAME")
                .help(format!("Published settings: {}", names.join(", "))),
        );
        for p in SurfaceTechnique::all_params() {
            cmd = cmd.arg(arg_for(p));
        }
        cmd
    }

    fn augment_args_for_update(cmd: Command) -> Command {
        Self::augment_args(cmd)
    }
}

impl clap::FromArgMatches for SurfaceArgs {
    fn from_arg_matches(m: &ArgMatches) -> Result<Self, clap::Error> {
        let mut s = SurfaceArgs::default();
        s.update_from_arg_matches(m)?;
        Ok(s)
    }

    fn update_from_arg_matches(&mut self, m: &ArgMatches) -> Result<(), clap::Error> {
        if let Some(p) = m.get_one::<String>("preset") {
            self.preset = Some(p.clone());
        }
        for p in SurfaceTechnique::all_params() {
            let flag = p.flag();
            let id = flag.as_str();
            let value = match (p.kind, p.default_value()) {
                (ParamKind::Bool, ParamValue::Bool(d)) => {
                    m.get_flag(id).then_some(ParamValue::Bool(!d))
                }
                (ParamKind::U32 { .. }, _) => m.get_one::<u32>(id).map(|v| ParamValue::U32(*v)),
                (ParamKind::F32 { .. }, _) => m.get_one::<f32>(id).map(|v| ParamValue::F32(*v)),
                _ => None,
            };
            if let Some(v) = value {
                self.values.retain(|(q, _)| q.name != p.name);
                self.values.push((p, v));
            }
        }
        Ok(())
    }
}

impl SurfaceArgs {
    /// Whether no preset and no parameter flag was given.
    pub fn is_empty(&self) -> bool {
        self.preset.is_none() && self.values.is_empty()
    }

    /// The preset's (or the default) parameters with the given flags on
    /// top, checked against the descriptors' ranges.
    pub fn params(&self) -> anyhow::Result<SurfaceParams> {
        let base = match &self.preset {
            Some(name) => name.parse::<Preset>()?.params(),
            None => SurfaceParams::default(),
        };
        self.over(base)
    }

    /// `base` with the given flags (not the preset) on top, checked.
    pub fn over(&self, mut p: SurfaceParams) -> anyhow::Result<SurfaceParams> {
        for (param, v) in &self.values {
            (param.set)(&mut p, *v);
        }
        p.validate()?;
        Ok(p)
    }
}
