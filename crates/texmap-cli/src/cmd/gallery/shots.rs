//! The gallery's image cells: one render per technique and scene.

use anyhow::Result;
use std::fmt::Write as _;
use std::path::Path;
use texmap::gpu::GpuContext;
use texmap::render::{GpuScene, RenderSettings, Renderer};
use texmap::scene::{BuiltinScene, Camera, Light, Scene};
use texmap::shadow::{ShadowSettings, ShadowTechnique};
use texmap::surface::SurfaceTechnique;

/// The gallery's render settings for `scene`: its lights and ambient, 4x MSAA.
pub(super) fn render_settings(
    scene: &Scene,
    (w, h): (u32, u32),
    technique: SurfaceTechnique,
    camera: Camera,
) -> RenderSettings {
    let mut s = RenderSettings::new(w, h, technique, camera);
    s.lights = scene.lights.clone();
    s.ambient = scene.ambient;
    s.msaa = 4;
    s
}

/// What every shadow image of the index needs.
pub(super) struct Shots<'a> {
    pub(super) ctx: &'a GpuContext,
    pub(super) renderer: &'a mut Renderer,
    pub(super) out: &'a Path,
    pub(super) size: (u32, u32),
    /// The stage's spinner, told each image's name.
    pub(super) bar: &'a indicatif::ProgressBar,
}

impl Shots<'_> {
    /// Renders `s` into `out/file` and appends its table cell to `html`.
    pub(super) fn cell(
        &mut self,
        gpu: &GpuScene,
        s: &RenderSettings,
        file: &str,
        html: &mut String,
    ) -> Result<()> {
        self.bar.set_message(format!("images: {file}"));
        let img = self.renderer.render(self.ctx, gpu, s)?.color;
        crate::args::save_png(&self.out.join(file), &img)?;
        let _ = write!(
            html,
            "<td><a href=\"{file}\"><img src=\"{file}\" alt=\"{file}\"></a></td>"
        );
        Ok(())
    }

    /// One scene under its sun: a cell per technique, then pssm's split
    /// colours.
    pub(super) fn sun_row(
        &mut self,
        scene: &Scene,
        kind: BuiltinScene,
        surface: SurfaceTechnique,
        html: &mut String,
    ) -> Result<()> {
        let gpu = GpuScene::upload(self.ctx, self.renderer, scene)?;
        let _ = write!(
            html,
            "<tr><th>{}<br><small>{}</small></th>",
            kind.name(),
            surface.name()
        );
        let mut names = shadow_names();
        let shadows = names.len();
        names.push("pssm".into());
        for (i, name) in names.iter().enumerate() {
            let debug = i == shadows;
            let mut s = render_settings(scene, self.size, surface, scene.camera.unwrap());
            s.shadow = ShadowTechnique::parse(name)?.map(|t| ShadowSettings {
                debug_splits: debug,
                ..ShadowSettings::new(t)
            });
            let file = format!(
                "shadow-{}-{}{}.png",
                kind.name(),
                name.replace('+', "-"),
                if debug { "-splits" } else { "" }
            );
            self.cell(&gpu, &s, &file, html)?;
        }
        html.push_str("</tr>");
        Ok(())
    }

    /// City under one point or spot light: a cell per technique that takes
    /// it.
    pub(super) fn punctual_row(
        &mut self,
        city: &Scene,
        city_gpu: &GpuScene,
        (light_name, light): (&str, Light),
        html: &mut String,
    ) -> Result<()> {
        let _ = write!(
            html,
            "<tr><th>city<br><small>{light_name} light</small></th>"
        );
        for name in &shadow_names() {
            let Some(t) = ShadowTechnique::parse(name)? else {
                html.push_str("<td></td>");
                continue;
            };
            if t.needs_directional_light() {
                html.push_str("<td><small>needs a directional light</small></td>");
                continue;
            }
            let camera = city.camera.unwrap();
            let mut s = render_settings(city, self.size, SurfaceTechnique::FLAT, camera);
            s.lights = vec![light];
            s.shadow = Some(ShadowSettings::new(t));
            let file = format!("shadow-city-{light_name}-{}.png", name.replace('+', "-"));
            self.cell(city_gpu, &s, &file, html)?;
        }
        html.push_str("<td></td></tr>");
        Ok(())
    }
}

/// Every shadow technique's name, from the descriptors.
pub(super) fn shadow_names() -> Vec<String> {
    texmap::shadow::technique::names()
}
