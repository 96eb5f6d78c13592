//! `texmap bench`: frame cost pass by pass, alone or two configurations
//! interleaved, and the bakers' times ([`texmap::eval::bench`]).

use super::groups::{LightArgs, SceneArgs};
use super::GpuArgs;
use anyhow::{bail, Context, Result};
use glam::Vec3;
use indicatif::{ProgressBar, ProgressStyle};
use texmap::eval::bench::{BakeRow, Bench, BenchRow, Ratio};
use texmap::render::{GpuScene, RenderSettings, Renderer};
use texmap::scene::Scene;
use texmap::shadow::{ShadowSettings, ShadowTechnique};
use texmap::surface::{Param, ParamKind, ParamValue, Preset, SurfaceTechnique};

#[derive(clap::Args, Debug)]
pub struct BenchArgs {
    #[command(flatten)]
    pub scene: SceneArgs,
    /// Frame size.
    #[arg(long, default_value = "1920x1080", value_parser = crate::args::parse_size)]
    pub size: (u32, u32),
    /// Camera as EX,EY,EZ:TX,TY,TZ (eye:target) [default: the scene's own,
    /// else one that frames the scene]; with one scene (`--scene`, or
    /// `wall` under --surface, --shadow or --compare).
    #[arg(long, value_parser = crate::args::parse_camera)]
    pub camera: Option<(Vec3, Vec3)>,
    /// `--light`, `--point-light`, `--spot-light` (with one scene, as
    /// --camera), `--light-size` and `--light-radius`, as in `render`.
    #[command(flatten)]
    pub lights: LightArgs,
    /// Height scale in world units (overrides the materials'; the bakes
    /// follow it); with one scene, as --camera.
    #[arg(long, value_parser = crate::args::parse_scale)]
    pub scale: Option<f32>,
    /// Timed frames per configuration (after the warm-up).
    #[arg(long, default_value_t = 20, value_parser = clap::value_parser!(u32).range(1..=10000))]
    pub frames: u32,
    /// Untimed frames first (pipelines, shadow maps and targets are built).
    #[arg(long, default_value_t = 3)]
    pub warmup: u32,
    /// One surface technique (with --shadow and --preset: one configuration).
    #[arg(long)]
    pub surface: Option<String>,
    /// One shadow technique.
    #[arg(long)]
    pub shadow: Option<String>,
    /// `--preset` and every surface parameter flag of `render` (with them:
    /// one configuration).
    #[command(flatten)]
    pub params: super::SurfaceArgs,
    /// Every shadow parameter flag of `render`, set on each configuration
    /// whose shadow technique takes it; `--shadow-res` only where given.
    #[command(flatten)]
    pub shadow_params: super::ShadowArgs,
    /// Two configurations SURFACE[/SHADOW][@PRESET][,NAME=VALUE…] drawn
    /// alternately, frame by frame, with the per-round ratio of B to A.
    /// Parameter flags apply to both; `,NAME=VALUE` sets one of the surface
    /// technique's parameters, or else the shadow technique's, on that side
    /// alone (`cone,fade-distance=4`, `normal/vsm,moment-prefilter=compute`;
    /// switches take on or off); `depth-prepass=on` draws that side with
    /// the depth prepass (`--depth-prepass`), `off` without; `msaa=4` (or
    /// `1`) with that multisampling (`--msaa`).
    #[arg(long, num_args = 2, value_names = ["A", "B"])]
    pub compare: Option<Vec<String>>,
    /// Skip the bakers (run without flags, bench times them too).
    #[arg(long)]
    pub no_bakers: bool,
    /// Draw every configuration with the depth prepass (as `render
    /// --depth-prepass`).
    #[arg(long)]
    pub depth_prepass: bool,
    /// Multisampling of every configuration, 1 or 4 (`render` draws with 4
    /// by default); `--compare` takes it on one side as `msaa=4`.
    #[arg(long, default_value_t = 1, value_parser = crate::args::parse_msaa)]
    pub msaa: u32,
    /// Print one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    pub gpu: GpuArgs,
}

/// One configuration to time.
struct Config {
    scene: String,
    surface: SurfaceTechnique,
    shadow: Option<ShadowSettings>,
    preset: Option<Preset>,
    /// Parameters given by flags (replacing the preset's).
    params: Option<texmap::surface::SurfaceParams>,
    /// This side's own parameter settings in `--compare` (`,NAME=VALUE`),
    /// set over the flags: the surface technique's, then the shadow's.
    settings: Vec<(&'static Param, ParamValue)>,
    shadow_settings: Vec<(&'static texmap::shadow::param::ShadowParam, String)>,
    /// Replaces the scene's lights (city's point and spot lights, or the
    /// flags' light), with the label the shadow column gives it.
    light: Option<(String, texmap::scene::Light)>,
    /// `depth-prepass=on|off` on this side of `--compare`.
    depth_prepass: Option<bool>,
    /// `msaa=N` on this side of `--compare`.
    msaa: Option<u32>,
}

impl Config {
    fn new(scene: &str, surface: SurfaceTechnique) -> Self {
        Config {
            scene: scene.into(),
            surface,
            shadow: None,
            preset: None,
            params: None,
            settings: Vec::new(),
            shadow_settings: Vec::new(),
            light: None,
            depth_prepass: None,
            msaa: None,
        }
    }

    fn settings(&self, scene: &Scene, a: &BenchArgs) -> Result<RenderSettings> {
        let (w, h) = a.size;
        let camera = crate::args::pick_camera(scene, a.camera, w as f32 / h as f32);
        let mut s = RenderSettings::new(w, h, self.surface, camera);
        s.lights = match &self.light {
            Some((_, l)) => vec![a.lights.sized(*l)],
            None => a.lights.lights(scene),
        };
        s.ambient = scene.ambient;
        s.height_scale = a.scale;
        // Every technique gets the same texel budget, as in `eval shadow`:
        // one map of the configured side, or layers that share its texels.
        s.shadow = self.shadow;
        if let (Some(sh), Some(light)) = (s.shadow.as_mut(), s.lights.first()) {
            sh.share_budget(sh.resolution, light);
        }
        if let Some(p) = self.preset {
            s.surface = p.params();
        }
        if let Some(p) = self.params {
            s.surface = p;
        }
        s.msaa = self.msaa.unwrap_or(a.msaa);
        if let Some(on) = self.depth_prepass {
            s.depth_prepass = on;
        }
        Ok(s)
    }

    fn shadow_name(&self) -> String {
        let name = self
            .shadow
            .map_or("none".to_string(), |s| s.technique.name());
        match &self.light {
            Some((label, _)) => format!("{name} ({label})"),
            None => name,
        }
    }
}

fn shadow(name: &str) -> Result<Option<ShadowSettings>> {
    Ok(ShadowTechnique::parse(name)?.map(ShadowSettings::new))
}

/// `SURFACE[/SHADOW][@PRESET][,NAME=VALUE…]`.
fn parse_config(spec: &str, scene: &str) -> Result<Config> {
    let mut parts = spec.split(',');
    let spec = parts.next().unwrap_or_default();
    let (rest, preset_name) = match spec.split_once('@') {
        Some((r, p)) => (r, Some(p)),
        None => (spec, None),
    };
    let (surface, shadow_name) = match rest.split_once('/') {
        Some((s, sh)) => (s, Some(sh)),
        None => (rest, None),
    };
    let mut c = Config::new(scene, surface.parse::<SurfaceTechnique>()?);
    c.shadow = shadow_name.map(shadow).transpose()?.flatten();
    c.preset = preset_name.map(str::parse::<Preset>).transpose()?;
    for setting in parts {
        if let Some(value) = setting.strip_prefix(MSAA) {
            let n = crate::args::parse_msaa(value).map_err(|e| {
                anyhow::anyhow!("invalid arguments: --compare setting '{setting}': {e}")
            })?;
            c.msaa = Some(n);
            continue;
        }
        if let Some(value) = setting.strip_prefix(DEPTH_PREPASS) {
            c.depth_prepass = Some(match value {
                "on" | "true" => true,
                "off" | "false" => false,
                _ => bail!("invalid arguments: --compare setting '{setting}': expected on or off"),
            });
            continue;
        }
        match shadow_setting(c.shadow.as_ref(), c.surface, setting) {
            Some(p) => {
                let value = setting.split_once('=').map_or("", |(_, v)| v);
                c.shadow_settings.push((p, value.to_string()));
            }
            None => c.settings.push(parse_setting(c.surface, setting)?),
        }
    }
    Ok(c)
}

/// `--depth-prepass`, where a side does not say otherwise.
fn flag_prepass(c: &mut Config, a: &BenchArgs) {
    if a.depth_prepass {
        c.depth_prepass = c.depth_prepass.or(Some(true));
    }
}

/// The renderer's own `--compare` setting, before its value.
const DEPTH_PREPASS: &str = "depth-prepass=";

/// The renderer's multisampling as a `--compare` setting, before its value.
const MSAA: &str = "msaa=";

/// The shadow parameter `NAME=VALUE` sets, where `shadow` takes one of
/// that name and `surface` does not.
fn shadow_setting(
    shadow: Option<&ShadowSettings>,
    surface: SurfaceTechnique,
    setting: &str,
) -> Option<&'static texmap::shadow::param::ShadowParam> {
    let (name, _) = setting.split_once('=')?;
    if surface.params().iter().any(|p| p.name == name) {
        return None;
    }
    shadow?.params().into_iter().find(|p| p.flag == name)
}

/// Sets each side's own shadow parameters, over the flags.
fn apply_shadow_settings(c: &mut Config) -> Result<()> {
    let Some(s) = c.shadow.as_mut() else {
        return Ok(());
    };
    for (p, value) in &c.shadow_settings {
        s.set_param(p, value, u32::MAX).map_err(|e| {
            anyhow::anyhow!(
                "invalid arguments: --compare setting '{}={value}': {e}",
                p.flag
            )
        })?;
    }
    Ok(())
}

/// `NAME=VALUE` for one of `surface`'s parameters (a switch takes `on` or
/// `off`).
fn parse_setting(surface: SurfaceTechnique, s: &str) -> Result<(&'static Param, ParamValue)> {
    let bad = |why: String| anyhow::anyhow!("invalid arguments: --compare setting '{s}': {why}");
    let (name, value) = s
        .split_once('=')
        .ok_or_else(|| bad("expected NAME=VALUE".into()))?;
    let param = surface
        .params()
        .iter()
        .copied()
        .find(|p| p.name == name)
        .ok_or_else(|| {
            let names: Vec<&str> = surface.params().iter().map(|p| p.name).collect();
            bad(format!(
                "{} takes no parameter '{name}' (it takes {})",
                surface.name(),
                if names.is_empty() {
                    "none".to_string()
                } else {
                    names.join(", ")
                }
            ))
        })?;
    let v = match param.kind {
        ParamKind::U32 { .. } => value.parse().map(ParamValue::U32).ok(),
        ParamKind::F32 { .. } => value.parse().map(ParamValue::F32).ok(),
        ParamKind::Bool => match value {
            "on" | "true" => Some(ParamValue::Bool(true)),
            "off" | "false" => Some(ParamValue::Bool(false)),
            _ => None,
        },
    }
    .ok_or_else(|| bad(format!("'{value}' is not a {:?} value", param.kind)))?;
    param.check(v).map_err(bad)?;
    Ok((param, v))
}

/// The preset column: the preset's name, and the side's own settings.
fn preset_label(c: &Config) -> String {
    let mut label = c.preset.map_or("default", |p| p.name()).to_string();
    for (p, v) in &c.settings {
        label.push_str(&format!(", {}={v}", p.name));
    }
    for (p, v) in &c.shadow_settings {
        label.push_str(&format!(", {}={v}", p.flag));
    }
    if let Some(n) = c.msaa {
        label.push_str(&format!(", {MSAA}{n}"));
    }
    if let Some(on) = c.depth_prepass {
        label.push_str(&format!(
            ", {DEPTH_PREPASS}{}",
            if on { "on" } else { "off" }
        ));
    }
    label
}

/// Every technique at its defaults, and those with parameters at each
/// preset too, on `scene`.
fn surface_sweep(scene: &str) -> Vec<Config> {
    let mut v = Vec::new();
    for &t in SurfaceTechnique::ALL {
        v.push(Config::new(scene, t));
        if !t.params().is_empty() {
            for &p in Preset::ALL {
                v.push(Config {
                    preset: Some(p),
                    ..Config::new(scene, t)
                });
            }
        }
    }
    v
}

/// Every shadow technique on city, flat, under its sun; those that take
/// them under its point and spot lights; and the gallery's wall row:
/// relief under every shadow technique.
fn shadow_sweep() -> Result<Vec<Config>> {
    let mut v = Vec::new();
    for name in &texmap::shadow::technique::names() {
        let Some(sh) = shadow(name)? else { continue };
        v.push(Config {
            shadow: Some(sh),
            ..Config::new("city", SurfaceTechnique::FLAT)
        });
    }
    for (light_name, light) in texmap::scene::builtin::city_punctual_lights() {
        for name in &texmap::shadow::technique::names() {
            let Some(sh) = shadow(name)? else { continue };
            if sh.technique.needs_directional_light() {
                continue;
            }
            v.push(Config {
                shadow: Some(sh),
                light: Some((format!("{light_name} light"), light)),
                ..Config::new("city", SurfaceTechnique::FLAT)
            });
        }
    }
    for name in &texmap::shadow::technique::names() {
        v.push(Config {
            shadow: shadow(name)?,
            ..Config::new("wall", SurfaceTechnique::RELIEF)
        });
    }
    Ok(v)
}

/// The flags' light, if any, with its label in the shadow column.
fn given_light(a: &BenchArgs) -> Option<(String, texmap::scene::Light)> {
    use texmap::scene::Light;
    let light = a.lights.given()?;
    let label = match light {
        Light::Directional { .. } => "sun from --light",
        Light::Point { .. } => "point light",
        Light::Spot { .. } => "spot light",
    };
    Some((label.to_string(), light))
}

/// Gives `c` the flags' light, and refuses a split or a warp under a point
/// or spot light, as `render` does.
fn light_config(c: &mut Config, a: &BenchArgs) -> Result<()> {
    if let Some(l) = given_light(a) {
        c.light = Some(l);
    }
    let punctual = c
        .light
        .as_ref()
        .is_some_and(|(_, l)| l.position().is_some());
    if let Some(t) = c
        .shadow
        .map(|s| s.technique)
        .filter(|t| punctual && t.needs_directional_light())
    {
        bail!("unsupported: {} with a point or spot light (splits and warps follow a directional light; use {})", t.name(), texmap::shadow::filters::names_prose());
    }
    Ok(())
}

/// The scene `name`, with `--scale` over its materials' height scales.
fn load(a: &BenchArgs, name: &str) -> Result<Scene> {
    let mut scene = crate::args::load_scene(name, &a.scene.params())?;
    // `--scale` is checked finite and non-negative as it is parsed.
    scene.apply_overrides(&texmap::scene::TextureOverrides {
        height_scale: a.scale,
        ..Default::default()
    });
    Ok(scene)
}

/// The configurations the flags ask for.
fn configs(a: &BenchArgs) -> Result<Vec<Config>> {
    let scene = a.scene.scene.as_deref();
    if a.surface.is_some() || a.shadow.is_some() || !a.params.is_empty() {
        let mut c = Config::new(
            scene.unwrap_or(SceneArgs::DEFAULT),
            a.surface
                .as_deref()
                .map(str::parse::<SurfaceTechnique>)
                .transpose()?
                .unwrap_or(SurfaceTechnique::FLAT),
        );
        c.shadow = a.shadow.as_deref().map(shadow).transpose()?.flatten();
        c.preset = a
            .params
            .preset
            .as_deref()
            .map(str::parse::<Preset>)
            .transpose()?;
        c.params = Some(a.params.params()?);
        return Ok(vec![c]);
    }
    if let Some(name) = scene {
        return Ok(surface_sweep(name));
    }
    if a.camera.is_some() || a.lights.given().is_some() || a.scale.is_some() {
        bail!("invalid arguments: --camera, --light, --point-light, --spot-light and --scale need --scene (bench without it times several scenes)");
    }
    let mut v = surface_sweep("wall");
    v.extend(surface_sweep("shapes"));
    v.extend(shadow_sweep()?);
    Ok(v)
}

fn bar(len: u64) -> ProgressBar {
    let bar = ProgressBar::new(len);
    bar.set_style(
        ProgressStyle::with_template("{msg:40} [{bar:30}] {pos}/{len} {elapsed}")
            .expect("valid template"),
    );
    bar
}

pub fn run(a: BenchArgs) -> Result<()> {
    let ctx = crate::args::open_gpu(a.gpu.backend)?;
    if let Some(pair) = &a.compare {
        return run_compare(&a, &ctx, pair);
    }
    let mut configs = configs(&a)?;
    for c in &mut configs {
        flag_prepass(c, &a);
        light_config(c, &a)?;
    }
    let mut shadows: Vec<&mut Option<ShadowSettings>> =
        configs.iter_mut().map(|c| &mut c.shadow).collect();
    a.shadow_params.apply_to(&mut shadows)?;
    let bakers = !a.no_bakers
        && a.scene.scene.is_none()
        && a.surface.is_none()
        && a.shadow.is_none()
        && a.params.is_empty();
    let bar = bar(configs.len() as u64 * u64::from(a.frames) + if bakers { 6 } else { 0 });
    let mut rows: Vec<BenchRow> = Vec::new();
    let mut by_scene: Vec<(String, Vec<&Config>)> = Vec::new();
    for c in &configs {
        match by_scene.iter_mut().find(|(n, _)| *n == c.scene) {
            Some((_, v)) => v.push(c),
            None => by_scene.push((c.scene.clone(), vec![c])),
        }
    }
    for (name, group) in by_scene {
        let mut scene = load(&a, &name)?;
        for c in &group {
            super::bake::bake_for(&mut scene, c.surface)?;
        }
        let scene = &scene;
        let renderer = Renderer::new(&ctx);
        let gpu = GpuScene::upload(&ctx, &renderer, scene)?;
        let mut bench = Bench::new(&ctx, renderer, &gpu);
        for c in group {
            let s = c.settings(scene, &a)?;
            let label = format!("{} {} / {}", scene.name, c.surface.name(), c.shadow_name());
            bar.set_message(label.clone());
            let samples = bench
                .measure(&s, a.warmup, a.frames, || bar.inc(1))
                .with_context(|| label.clone())?;
            rows.push(samples.row(
                &scene.name,
                c.surface.name(),
                &c.shadow_name(),
                c.preset.map_or("default", |p| p.name()),
            ));
        }
    }
    let bakes = if bakers { bake_rows(&bar)? } else { Vec::new() };
    bar.finish_and_clear();
    if let Some(r) = rows
        .first()
        .filter(|r| r.timing != texmap::eval::bench::TIMING_GPU)
    {
        eprintln!(
            "note: this adapter has no timestamp queries; frame times are {}",
            r.timing
        );
    }
    if a.json {
        let mut extra = serde_json::Map::new();
        extra.insert("size".into(), serde_json::json!([a.size.0, a.size.1]));
        if bakers {
            extra.insert("bakers".into(), serde_json::to_value(&bakes)?);
            let speedup = texmap::eval::bench::horizon_speedup(&bakes);
            extra.insert("horizon_speedup".into(), serde_json::json!(speedup));
        }
        super::print_json_with(&ctx.summary, serde_json::to_value(&rows)?, extra);
    } else {
        print!("{}", table(&rows));
        if bakers {
            print!("\n{}", bake_table(&bakes));
        }
    }
    Ok(())
}

fn run_compare(a: &BenchArgs, ctx: &texmap::gpu::GpuContext, pair: &[String]) -> Result<()> {
    if a.surface.is_some() || a.shadow.is_some() || a.params.preset.is_some() {
        anyhow::bail!(
            "invalid arguments: --compare takes SURFACE[/SHADOW][@PRESET][,NAME=VALUE…] pairs in place of --surface, --shadow and --preset"
        );
    }
    let name = a.scene.scene.as_deref().unwrap_or(SceneArgs::DEFAULT);
    let (mut ca, mut cb) = (parse_config(&pair[0], name)?, parse_config(&pair[1], name)?);
    a.shadow_params
        .apply_to(&mut [&mut ca.shadow, &mut cb.shadow])?;
    // Parameter flags apply to both sides, over each one's preset.
    for c in [&mut ca, &mut cb] {
        flag_prepass(c, a);
        light_config(c, a)?;
        apply_shadow_settings(c)?;
        let base = c.preset.map_or_else(Default::default, |p| p.params());
        let mut params = a.params.over(base)?;
        for (p, v) in &c.settings {
            (p.set)(&mut params, *v);
        }
        c.params = Some(params);
    }
    let mut scene = load(a, name)?;
    super::bake::bake_for(&mut scene, ca.surface)?;
    super::bake::bake_for(&mut scene, cb.surface)?;
    let renderer = Renderer::new(ctx);
    let gpu = GpuScene::upload(ctx, &renderer, &scene)?;
    let mut bench = Bench::new(ctx, renderer, &gpu);
    let (sa, sb) = (ca.settings(&scene, a)?, cb.settings(&scene, a)?);
    let bar = bar(u64::from(a.frames));
    bar.set_message(format!("{} against {}", pair[1], pair[0]));
    let (ra, rb, ratios) = bench.compare((&sa, &sb), a.warmup, a.frames, || bar.inc(1))?;
    bar.finish_and_clear();
    let rows = vec![
        ra.row(
            &scene.name,
            ca.surface.name(),
            &ca.shadow_name(),
            &preset_label(&ca),
        ),
        rb.row(
            &scene.name,
            cb.surface.name(),
            &cb.shadow_name(),
            &preset_label(&cb),
        ),
    ];
    let ratio = Ratio::of(&ratios);
    let passes = texmap::eval::bench::pass_ratios(&ra, &rb);
    if a.json {
        let mut extra = serde_json::Map::new();
        extra.insert("size".into(), serde_json::json!([a.size.0, a.size.1]));
        extra.insert("ratio".into(), serde_json::to_value(&ratio)?);
        extra.insert("pass_ratios".into(), serde_json::to_value(&passes)?);
        super::print_json_with(&ctx.summary, serde_json::to_value(&rows)?, extra);
    } else {
        print!("{}", table(&rows));
        println!(
            "\n{} / {}: {:.3} (p10 {:.3}, p90 {:.3}) over {} interleaved rounds",
            pair[1], pair[0], ratio.median, ratio.p10, ratio.p90, ratio.rounds
        );
        for (pass, r) in &passes {
            println!(
                "  {pass} pass: {:.3} (p10 {:.3}, p90 {:.3})",
                r.median, r.p10, r.p90
            );
        }
    }
    Ok(())
}

fn bake_rows(bar: &ProgressBar) -> Result<Vec<BakeRow>> {
    Ok(texmap::eval::bench::bakers(|m| {
        bar.set_message(m.to_string());
        bar.inc(1);
    })?)
}

/// The rows as a Markdown table.
fn table(rows: &[BenchRow]) -> String {
    let mut t = String::from("| scene | surface | shadow | preset | shadow ms | moments ms | main ms | total ms | p10–p90 ms | CPU ms | wall ms | caster tris | frames |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    let pass = |r: &BenchRow, p: &str| {
        r.pass_ms
            .get(p)
            .map_or("—".to_string(), |v| format!("{v:.2}"))
    };
    for r in rows {
        t.push_str(&format!(
            "| {} | {} | {} | {} | {} | {} | {} | {:.2} | {:.2}–{:.2} | {:.2} | {:.2} | {} | {} |\n",
            r.scene,
            r.surface,
            r.shadow,
            r.preset,
            pass(r, "shadow"),
            pass(r, "moments"),
            pass(r, "main"),
            r.total_ms,
            r.p10_ms,
            r.p90_ms,
            r.cpu_ms,
            r.wall_ms,
            r.caster_triangles,
            r.frames
        ));
    }
    // Bimodal times: both clusters, which the medians above hide.
    for r in rows {
        for (pass, m) in &r.modes {
            t.push_str(&format!(
                "\nTwo modes in {} / {} / {}, {pass}: {:.2} ms ({:.0}% of frames) and {:.2} ms ({:.0}%).\n",
                r.scene,
                r.surface,
                r.shadow,
                m.low_ms,
                100.0 * (1.0 - m.high_share),
                m.high_ms,
                100.0 * m.high_share
            ));
        }
    }
    t
}

fn bake_table(rows: &[BakeRow]) -> String {
    let mut t =
        String::from("| baker | input | ms (median of 3) | M texels/s |\n|---|---|---|---|\n");
    for r in rows {
        let rate = r
            .texels_per_s
            .map_or("—".to_string(), |v| format!("{:.3}", v / 1e6));
        t.push_str(&format!(
            "| {} | {} | {:.1} | {rate} |\n",
            r.baker, r.input, r.ms
        ));
    }
    if let Some(x) = texmap::eval::bench::horizon_speedup(rows) {
        t.push_str(&format!(
            "\nhorizon at 2048²: {x:.0}× the naive march's texels a second\n"
        ));
    }
    t
}
