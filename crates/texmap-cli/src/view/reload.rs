//! Shader hot reload: the WGSL sources under `TEXMAP_SHADER_DIR` polled for
//! changes (`ShaderWatch`) and the renderers' shaders replaced.

use std::path::PathBuf;
use std::time::Instant;
use texmap::gpu::GpuContext;
use texmap::render::Renderer;

/// `TEXMAP_SHADER_DIR`: the WGSL sources polled for changes.
pub struct ShaderWatch {
    dir: PathBuf,
    stamp: Option<std::time::SystemTime>,
    checked: Instant,
}

impl ShaderWatch {
    /// The watch of `TEXMAP_SHADER_DIR` where it is set; `renderers` then
    /// read their shaders from there.
    pub fn from_env(renderers: &mut [Renderer]) -> Option<ShaderWatch> {
        std::env::var_os("TEXMAP_SHADER_DIR").map(|d| {
            let dir = PathBuf::from(d);
            for r in renderers {
                r.set_shader_dir(Some(dir.clone()));
            }
            ShaderWatch {
                stamp: ShaderWatch::newest(&dir),
                dir,
                checked: Instant::now(),
            }
        })
    }

    /// Points new `renderers` (a reopened device's) at the watched sources.
    pub fn apply(&self, renderers: &mut [Renderer]) {
        for r in renderers {
            r.set_shader_dir(Some(self.dir.clone()));
        }
    }

    /// Newest modification time of the `.wgsl` files under `dir`, at any
    /// depth (filters sit in `shadow/filters/`).
    fn newest(dir: &std::path::Path) -> Option<std::time::SystemTime> {
        let mut newest = None;
        for entry in std::fs::read_dir(dir).ok()?.flatten() {
            let path = entry.path();
            let t = if path.is_dir() {
                Self::newest(&path)
            } else if path.extension().is_some_and(|e| e == "wgsl") {
                entry.metadata().and_then(|m| m.modified()).ok()
            } else {
                None
            };
            newest = newest.max(t);
        }
        newest
    }

    /// Reloads the shaders of `renderers` when a file under the directory
    /// changed (checked twice a second): `None` when nothing was reloaded,
    /// else the number of shaders reloaded, or the compile error (the last
    /// good pipelines keep drawing).
    pub fn reload_if_changed(
        &mut self,
        renderers: &mut [Renderer],
        ctx: &GpuContext,
    ) -> Option<texmap::Result<usize>> {
        if self.checked.elapsed().as_secs_f32() < 0.5 {
            return None;
        }
        self.checked = Instant::now();
        let stamp = ShaderWatch::newest(&self.dir);
        if stamp == self.stamp {
            return None;
        }
        self.stamp = stamp;
        // Both halves' shaders are composed before either is replaced, so
        // an error leaves the two drawing the same last good shaders.
        let composed: texmap::Result<Vec<_>> =
            renderers.iter().map(|r| r.compose_reload()).collect();
        Some(composed.and_then(|reloads| {
            let mut n = 0;
            for (r, reload) in renderers.iter_mut().zip(reloads) {
                n += r.apply_reload(ctx, reload)?;
            }
            Ok(n)
        }))
    }
}
