//! Baking at load: the maps a technique needs ([`crate::surface::BakedMap`])
//! that a material lacks are baked from its height field before drawing, so
//! `render --surface horizon --height my.png` needs no separate bake step.
//!
//! A bake that took over [`CACHE_AFTER`] is kept on disk in [`cache_dir`],
//! keyed by a hash of the heights, the scale and the baker's name and
//! version, and read back the next time instead of baked again.

use super::{Baker, SurfaceTechnique};
use crate::bake::normal::Progress;
use crate::maps::{HeightMap, RgbaImage};
use crate::scene::Scene;
use crate::Result;
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::{Duration, Instant};

/// Bakes that take longer than this are cached: a 512² brick's horizon
/// or cone maps (0.3 s each on 2 cores) are, so that the gallery's stages
/// bake them once.
pub const CACHE_AFTER: Duration = Duration::from_millis(200);

/// Where bakes are cached: `TEXMAP_CACHE_DIR`, else `$XDG_CACHE_HOME/texmap`,
/// else `$HOME/.cache/texmap`; `None` when none is set.
pub fn cache_dir() -> Option<PathBuf> {
    let var = |k: &str| {
        std::env::var_os(k)
            .filter(|v| !v.is_empty())
            .map(PathBuf::from)
    };
    var("TEXMAP_CACHE_DIR")
        .or_else(|| var("XDG_CACHE_HOME").map(|d| d.join("texmap")))
        .or_else(|| var("HOME").map(|d| d.join(".cache").join("texmap")))
}

/// What [`bake_missing`] did for one material and baker.
#[derive(Clone, Debug, PartialEq)]
pub struct BakeReport {
    pub material: String,
    pub baker: &'static str,
    /// Read from the disk cache, or shared with an earlier material of the
    /// same call, rather than baked.
    pub cached: bool,
    pub seconds: f64,
}

/// Bakes, for every material, the maps `technique` needs and the material
/// lacks, reading and writing the cache in `cache` (none when `None`).
/// Materials with the same heights and scale share one bake (and so one
/// GPU texture). `progress(baker, done, total)` follows each bake.
pub fn bake_missing(
    scene: &mut Scene,
    technique: SurfaceTechnique,
    cache: Option<&Path>,
    progress: &(dyn Fn(&str, u64, u64) + Sync),
) -> Result<Vec<BakeReport>> {
    let mut reports = Vec::new();
    let mut done: HashMap<u64, Vec<(&'static str, Arc<RgbaImage>)>> = HashMap::new();
    for i in 0..scene.materials.len() {
        for baker in missing_bakers(scene, i, technique) {
            let start = Instant::now();
            let (heights, scale) = bake_input(scene, i);
            let key = cache_key(baker, &heights.values, heights.width, heights.height, scale);
            let cached = match done.get(&key) {
                Some(_) => true,
                None => {
                    let names = family(technique, baker);
                    let each = |done: u64, total: u64| progress(baker.name, done, total);
                    let (maps, cached) = bake_cached(baker, &heights, scale, &names, cache, &each)?;
                    let shared = maps
                        .into_iter()
                        .map(|(n, img)| (n, Arc::new(img)))
                        .collect();
                    done.insert(key, shared);
                    cached
                }
            };
            let m = &mut scene.materials[i];
            for (name, img) in &done[&key] {
                m.baked
                    .entry(name.to_string())
                    .or_insert_with(|| img.clone());
            }
            reports.push(BakeReport {
                material: m.name.clone(),
                baker: baker.name,
                cached,
                seconds: start.elapsed().as_secs_f64(),
            });
        }
    }
    Ok(reports)
}

/// The maps `names` of `baker`'s family for `heights` (white = high) at
/// `scale` (the height of 1.0 in map widths): read from the cache in
/// `cache` when every one is there, else baked, and written to it when the
/// bake took longer than a moment. Returns the maps and whether they came
/// from the cache. `progress(done, total)` follows a bake.
pub fn bake_cached(
    baker: &Baker,
    heights: &HeightMap,
    scale: f32,
    names: &[&'static str],
    cache: Option<&Path>,
    progress: &(dyn Fn(u64, u64) + Sync),
) -> Result<(Vec<(&'static str, RgbaImage)>, bool)> {
    let start = Instant::now();
    let key = cache_key(baker, &heights.values, heights.width, heights.height, scale);
    if let Some(maps) = cache.and_then(|d| read_cached(d, baker, key, names)) {
        return Ok((maps, true));
    }
    let maps = (baker.bake)(heights, scale, Some(progress as Progress))?;
    if let (Some(dir), true) = (cache, start.elapsed() > CACHE_AFTER) {
        write_cache(dir, baker, key, &maps);
    }
    Ok((maps, false))
}

/// Material `i`'s heights (white = high) and their scale in map widths:
/// its height scale over [`Scene::world_per_uv`], as for
/// [`Scene::bake_normal_map`]. A material without a height map is flat: a
/// one-texel field.
fn bake_input(scene: &Scene, i: usize) -> (HeightMap, f32) {
    let m = &scene.materials[i];
    let heights = match &m.height_map {
        Some(h) => h.to_heights(m.height_convention),
        None => HeightMap::new(1, 1, vec![0.0]),
    };
    let scale = (m.height_scale / scene.world_per_uv(i).unwrap_or(1.0)).max(0.0);
    (heights, if scale.is_finite() { scale } else { 0.0 })
}

/// The bakers of the maps `technique` needs that material `i` lacks, each
/// once.
fn missing_bakers(scene: &Scene, i: usize, technique: SurfaceTechnique) -> Vec<&'static Baker> {
    let m = &scene.materials[i];
    let mut bakers: Vec<&'static Baker> = Vec::new();
    for map in technique.descriptor().needs.baked_maps {
        if let (false, Some(b)) = (m.baked.contains_key(map.name), map.baker) {
            if !bakers.contains(&b) {
                bakers.push(b);
            }
        }
    }
    bakers
}

/// The maps of `technique` that `baker` makes.
fn family(technique: SurfaceTechnique, baker: &Baker) -> Vec<&'static str> {
    technique
        .descriptor()
        .needs
        .baked_maps
        .iter()
        .filter(|m| m.baker == Some(baker))
        .map(|m| m.name)
        .collect()
}

/// FNV-1a over the baker, the scale and the heights' bits.
fn cache_key(baker: &Baker, values: &[f32], width: u32, height: u32, scale: f32) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    let mut eat = |bytes: &[u8]| {
        for &b in bytes {
            h ^= u64::from(b);
            h = h.wrapping_mul(0x0100_0000_01b3);
        }
    };
    eat(baker.name.as_bytes());
    eat(&baker.version.to_le_bytes());
    eat(&width.to_le_bytes());
    eat(&height.to_le_bytes());
    eat(&scale.to_bits().to_le_bytes());
    for v in values {
        eat(&v.to_bits().to_le_bytes());
    }
    h
}

fn cache_file(dir: &Path, baker: &Baker, key: u64, map: &str) -> PathBuf {
    dir.join(format!(
        "{}-v{}-{key:016x}-{map}.png",
        baker.name, baker.version
    ))
}

/// The cached maps `names` of `key`, if every one of them reads back.
fn read_cached(
    dir: &Path,
    baker: &Baker,
    key: u64,
    names: &[&'static str],
) -> Option<Vec<(&'static str, RgbaImage)>> {
    names
        .iter()
        .map(|&name| {
            let img = image::open(cache_file(dir, baker, key, name)).ok()?;
            Some((name, img.into_rgba8()))
        })
        .collect()
}

/// Writes the maps; a cache that cannot be written is only a slower next
/// run, so failures are logged, not returned.
fn write_cache(dir: &Path, baker: &Baker, key: u64, maps: &[(&'static str, RgbaImage)]) {
    let write = || -> Result<()> {
        crate::image_io::ensure_dir(dir)?;
        for (name, img) in maps {
            crate::image_io::save_png_atomic(&cache_file(dir, baker, key, name), img)?;
        }
        Ok(())
    };
    if let Err(e) = write() {
        log::warn!("bake cache {}: {e}", dir.display());
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::{BuiltinParams, BuiltinScene};

    fn wall() -> Scene {
        BuiltinScene::Wall.build(&BuiltinParams {
            texture_size: 32,
            ..BuiltinParams::default()
        })
    }

    fn names(scene: &Scene) -> Vec<String> {
        scene.materials[0].baked.keys().cloned().collect()
    }

    #[test]
    fn missing_maps_are_baked_once_and_then_left_alone() {
        let mut scene = wall();
        let first =
            bake_missing(&mut scene, SurfaceTechnique::HORIZON, None, &|_, _, _| {}).unwrap();
        assert!(!first.is_empty() && first.iter().all(|r| r.baker == "horizon"));
        assert_eq!(
            names(&scene),
            [
                "horizon_a",
                "horizon_b",
                "horizon_basis_a",
                "horizon_basis_b",
                "horizon_dist_a",
                "horizon_dist_b"
            ]
        );
        let again =
            bake_missing(&mut scene, SurfaceTechnique::HORIZON, None, &|_, _, _| {}).unwrap();
        assert!(again.is_empty(), "{again:?}");
        // Techniques that read no baked map bake nothing.
        let mut plain = wall();
        assert!(
            bake_missing(&mut plain, SurfaceTechnique::POM, None, &|_, _, _| {})
                .unwrap()
                .is_empty()
        );
    }

    #[test]
    fn a_cached_bake_is_read_back_instead_of_baked() {
        let dir = std::env::temp_dir().join(format!("texmap-bake-cache-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let mut baked = wall();
        bake_missing(&mut baked, SurfaceTechnique::HORIZON, None, &|_, _, _| {}).unwrap();
        // Store the bake as a slow one would be stored.
        let baker = crate::surface::horizon::HORIZON_A.baker.unwrap();
        let (heights, scale) = bake_input(&baked, 0);
        let key = cache_key(baker, &heights.values, heights.width, heights.height, scale);
        let maps: Vec<(&'static str, RgbaImage)> = family(SurfaceTechnique::HORIZON, baker)
            .into_iter()
            .map(|n| (n, (*baked.materials[0].baked[n]).clone()))
            .collect();
        write_cache(&dir, baker, key, &maps);
        let mut scene = wall();
        let reports = bake_missing(
            &mut scene,
            SurfaceTechnique::HORIZON,
            Some(&dir),
            &|_, _, _| {},
        )
        .unwrap();
        assert!(reports[0].cached, "{reports:?}");
        for (name, img) in &scene.materials[0].baked {
            assert_eq!(**img, *baked.materials[0].baked[name], "{name}");
        }
        // A different scale is a different bake.
        let mut taller = wall();
        taller.materials[0].height_scale *= 2.0;
        let reports = bake_missing(
            &mut taller,
            SurfaceTechnique::HORIZON,
            Some(&dir),
            &|_, _, _| {},
        )
        .unwrap();
        assert!(!reports[0].cached, "{reports:?}");
        let _ = std::fs::remove_dir_all(&dir);
    }
}
