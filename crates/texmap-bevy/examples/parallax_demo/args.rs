//! The demo's command line.

use crate::methods::Method;
use std::path::PathBuf;

pub const USAGE: &str = "\
usage: parallax_demo [--method NAME] [--size WxH] [--still] [--sphere] [--debug-uv]
                     [--no-depth-write] [--no-self-shadow]
                     [--frames N] [--screenshot PNG] [--textures DIR]
                     [--compare NAME,NAME,... [--rounds R] [--frames-per N]]

  --method NAME    the method drawn first (default bevy-relief); Space cycles
                   through bevy-relief, bevy-occlusion, cone, relief, pom,
                   horizon, qdm, relief-curved
  --size WxH       window size (default 1280x720)
  --still          no spin, the first camera view: what the scene file
                   examples/scenes/bevy-parallax.toml shows
  --sphere         a sphere in place of the spinning cube: relief-curved's
                   silhouettes show only on curved meshes
  --no-depth-write texmap's methods leave the polygon's depth (in the main
                   pass, the shadow maps and any prepass)
  --no-self-shadow texmap's methods without their self-shadows (Bevy's have
                   none)
  --debug-uv       texmap's methods write their UV offset as colour
                   (0.5 + 10 x offset), as `texmap render --debug-view uv-offset`
  --frames N       draw N frames once everything is ready, then exit
  --screenshot PNG save the last frame there (with --frames)
  --textures DIR   Bevy's cube_color.png, cube_normal.png and cube_depth.png
                   from DIR instead of texmap's procedural bricks
  --compare LIST   interleaved frame times: each method in turn, --rounds
                   rounds (default 5) of --frames-per frames (default 20),
                   printed on stdout; then exit";

#[derive(Clone, Debug)]
pub struct Args {
    pub method: Method,
    pub size: (u32, u32),
    pub still: bool,
    pub sphere: bool,
    pub debug_uv: bool,
    pub depth_write: bool,
    pub self_shadow: bool,
    pub frames: Option<u32>,
    pub screenshot: Option<PathBuf>,
    pub textures: Option<PathBuf>,
    pub compare: Vec<Method>,
    pub rounds: u32,
    pub frames_per: u32,
}

impl Args {
    pub fn parse(args: impl IntoIterator<Item = String>) -> Result<Args, String> {
        let mut a = Args {
            method: Method::BevyRelief,
            size: (1280, 720),
            still: false,
            sphere: false,
            debug_uv: false,
            depth_write: true,
            self_shadow: true,
            frames: None,
            screenshot: None,
            textures: None,
            compare: Vec::new(),
            rounds: 5,
            frames_per: 20,
        };
        let mut it = args.into_iter();
        while let Some(flag) = it.next() {
            let mut value = || it.next().ok_or(format!("{flag} needs a value"));
            match flag.as_str() {
                "--method" => a.method = Method::parse(&value()?)?,
                "--size" => a.size = size(&value()?)?,
                "--still" => a.still = true,
                "--sphere" => a.sphere = true,
                "--debug-uv" => a.debug_uv = true,
                "--no-depth-write" => a.depth_write = false,
                "--no-self-shadow" => a.self_shadow = false,
                "--frames" => a.frames = Some(count(&flag, &value()?)?),
                "--screenshot" => a.screenshot = Some(value()?.into()),
                "--textures" => a.textures = Some(value()?.into()),
                "--compare" => {
                    a.compare = value()?
                        .split(',')
                        .map(Method::parse)
                        .collect::<Result<_, _>>()?
                }
                "--rounds" => a.rounds = count(&flag, &value()?)?,
                "--frames-per" => a.frames_per = count(&flag, &value()?)?,
                "-h" | "--help" => return Err(USAGE.to_string()),
                other => return Err(format!("unknown argument '{other}' (see --help)")),
            }
        }
        if a.screenshot.is_some() && a.frames.is_none() {
            return Err("--screenshot needs --frames".into());
        }
        if a.debug_uv && a.method.technique().is_none() {
            return Err(format!(
                "--debug-uv shows texmap's methods, not {}",
                a.method.name()
            ));
        }
        Ok(a)
    }
}

fn count(flag: &str, s: &str) -> Result<u32, String> {
    match s.parse::<u32>() {
        Ok(n) if n > 0 => Ok(n),
        _ => Err(format!("{flag} takes a whole number above 0, not '{s}'")),
    }
}

fn size(s: &str) -> Result<(u32, u32), String> {
    let bad = || format!("--size takes WxH (such as 1280x720), not '{s}'");
    let (w, h) = s.split_once('x').ok_or_else(bad)?;
    match (w.parse::<u32>(), h.parse::<u32>()) {
        (Ok(w), Ok(h)) if (16..=8192).contains(&w) && (16..=8192).contains(&h) => Ok((w, h)),
        _ => Err(bad()),
    }
}
