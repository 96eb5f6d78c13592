//! The scene file's loader: its state, the checks every field goes
//! through (finite, ranged, colours) and how a whole file is built.

use super::limits::*;
use super::raw::RawScene;
use crate::scene::{HeightMap, RgbaImage, Scene};
use crate::{Error, Result};
use glam::Vec3;
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// What an entry is called in messages: "camera", "light 2", …
pub(super) type At<'a> = &'a str;

pub(super) fn one_line(s: &str) -> String {
    s.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// A number as the error messages print it.
pub(super) fn num(v: f64) -> String {
    format!("{}", v as f32)
}

pub(super) fn list(v: &[f64]) -> String {
    let parts: Vec<String> = v.iter().map(|&x| num(x)).collect();
    format!("[{}]", parts.join(", "))
}

pub(super) struct Loader<'a> {
    pub(super) path: &'a Path,
    pub(super) base: &'a Path,
    pub(super) images: HashMap<PathBuf, Arc<RgbaImage>>,
    pub(super) heights: HashMap<(PathBuf, bool), Arc<HeightMap>>,
}

impl Loader<'_> {
    pub(super) fn err(&self, at: At, reason: impl std::fmt::Display) -> Error {
        Error::scene_file(self.path, one_line(&format!("{at}: {reason}")))
    }

    /// A finite number.
    pub(super) fn finite(&self, at: At, field: &str, v: f64) -> Result<f32> {
        if v.is_finite() && v.abs() <= MAX_COORD as f64 {
            Ok(v as f32)
        } else {
            Err(self.err(
                at,
                format!(
                    "{field} {} must be a finite number of magnitude at most 1e6",
                    num(v)
                ),
            ))
        }
    }

    /// A finite number in `lo..=hi` (or `lo < v` when `open_low`).
    pub(super) fn ranged(
        &self,
        at: At,
        field: &str,
        v: f64,
        lo: f64,
        hi: f64,
        open_low: bool,
    ) -> Result<f32> {
        let ok = v.is_finite() && (if open_low { v > lo } else { v >= lo }) && v <= hi;
        if ok {
            return Ok(v as f32);
        }
        let range = match (open_low, hi) {
            (true, h) if h >= MAX_COORD as f64 => format!("> {}", num(lo)),
            (false, h) if h >= MAX_COORD as f64 => format!(">= {}", num(lo)),
            (true, _) => format!("in ({}, {}]", num(lo), num(hi)),
            (false, _) => format!("in [{}, {}]", num(lo), num(hi)),
        };
        let limit = if hi >= MAX_COORD as f64 {
            " and at most 1e6"
        } else {
            ""
        };
        Err(self.err(at, format!("{field} {} must be {range}{limit}", num(v))))
    }

    /// `n` finite numbers.
    pub(super) fn numbers(&self, at: At, field: &str, v: &[f64], n: usize) -> Result<Vec<f32>> {
        if v.len() != n {
            return Err(self.err(at, format!("{field} has {} numbers, not {n}", v.len())));
        }
        if v.iter()
            .any(|x| !x.is_finite() || x.abs() > MAX_COORD as f64)
        {
            return Err(self.err(
                at,
                format!(
                    "{field} {} must hold finite numbers of magnitude at most 1e6",
                    list(v)
                ),
            ));
        }
        Ok(v.iter().map(|&x| x as f32).collect())
    }

    pub(super) fn vec3(&self, at: At, field: &str, v: &[f64]) -> Result<Vec3> {
        Ok(Vec3::from_slice(&self.numbers(at, field, v, 3)?))
    }

    /// Numbers that must all be > 0 (sizes, scales).
    pub(super) fn positive(&self, at: At, field: &str, v: &[f64], n: usize) -> Result<Vec<f32>> {
        let out = self.numbers(at, field, v, n)?;
        if out.iter().any(|&x| x <= 0.0) {
            return Err(self.err(at, format!("{field} {} must be > 0", list(v))));
        }
        Ok(out)
    }

    /// A linear colour: 3 numbers >= 0 (at most `max`).
    pub(super) fn color(&self, at: At, field: &str, v: &[f64], max: f64) -> Result<Vec3> {
        let c = self.vec3(at, field, v)?;
        if c.min_element() < 0.0 || c.max_element() as f64 > max {
            let range = if max < MAX_COORD as f64 {
                format!("in [0, {}]", num(max))
            } else {
                ">= 0".to_string()
            };
            return Err(self.err(at, format!("{field} {} must be {range}", list(v))));
        }
        Ok(c)
    }

    pub(super) fn require<'v, T>(
        &self,
        at: At,
        field: &str,
        kind: &str,
        v: &'v Option<T>,
    ) -> Result<&'v T> {
        v.as_ref()
            .ok_or_else(|| self.err(at, format!("a {kind} needs {field}")))
    }

    pub(super) fn refuse<T>(&self, at: At, field: &str, kind: &str, v: &Option<T>) -> Result<()> {
        match v {
            Some(_) => Err(self.err(at, format!("{field} does not apply to a {kind}"))),
            None => Ok(()),
        }
    }

    pub(super) fn file(&self, p: &Path) -> PathBuf {
        self.base.join(p)
    }

    pub(super) fn build(mut self, raw: RawScene) -> Result<Scene> {
        let ambient = match &raw.ambient {
            Some(v) => self.color("ambient", "ambient", v, MAX_COORD as f64)?,
            None => Vec3::splat(DEFAULT_AMBIENT),
        };
        // Materials first: objects refer to them by name.
        let (mut materials, by_name) = self.materials(&raw)?;
        if raw.object.is_empty() {
            return Err(Error::scene_file(
                self.path,
                "no [[object]]: a scene needs at least one object",
            ));
        }
        let instances = self.objects(&raw, &by_name, &mut materials)?;
        let mut scene = Scene {
            name: raw.name.clone().unwrap_or_else(|| {
                self.path
                    .file_stem()
                    .map(|s| s.to_string_lossy().into_owned())
                    .unwrap_or_default()
            }),
            instances,
            materials,
            camera: None,
            lights: Vec::new(),
            ambient,
            shadow_light: true,
        };
        let bounds = scene.bounds();
        if let Some(c) = &raw.camera {
            scene.camera = Some(self.camera(c, &bounds)?);
        }
        self.lights(&raw, &mut scene)?;
        for i in 0..scene.materials.len() {
            if scene.materials[i].normal_texture.is_none()
                && scene.materials[i].height_map.is_some()
            {
                let n = scene.bake_normal_map(i).map(Arc::new);
                scene.materials[i].normal_texture = n;
            }
        }
        Ok(scene)
    }
}
