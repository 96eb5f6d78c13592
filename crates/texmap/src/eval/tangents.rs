//! Tangent-space conformance on Khronos NormalTangentTest-style models.
//!
//! The model holds rows of test cells: real hemispherical geometry beside
//! flat quads whose normal maps encode the same hemisphere, in several
//! orientations (mirrored U, mirrored V). Rendered straight on under a
//! directional light from the upper left, every normal-mapped cell must shade
//! like its row's geometry cell. Cells are found in the render itself: the
//! geometry cells are where the interpolated vertex normal leaves the view
//! axis, the normal-mapped cells where only the shading normal does.

use crate::gpu::GpuContext;
use crate::render::{GpuScene, RenderSettings, Renderer};
use crate::scene::{Camera, Light, Scene};
use crate::surface::SurfaceTechnique;
use crate::{Error, Result};
use glam::Vec3;

/// One normal-mapped cell compared with its row's geometry cell.
#[derive(Clone, Debug, serde::Serialize)]
pub struct CellResult {
    /// Row, counted from the top (0-based).
    pub row: usize,
    /// Cell within the row, counted from the left over all cells (0-based).
    pub cell: usize,
    /// The geometry cell it is compared with.
    pub reference_cell: usize,
    /// Mean absolute difference of the shaded sRGB colour over the
    /// hemisphere's footprint, channels in [0, 1].
    pub mean_abs_diff: f64,
    /// Pixels compared.
    pub pixels: usize,
}

/// Settings of the tangent evaluation.
#[derive(Clone, Debug)]
pub struct TangentEval {
    /// Square render size in pixels.
    pub size: u32,
    pub flip_normal_y: bool,
    /// Direction the light travels (world space).
    pub light_direction: Vec3,
}

impl Default for TangentEval {
    fn default() -> Self {
        TangentEval {
            size: 768,
            flip_normal_y: false,
            light_direction: Vec3::new(1.0, -1.0, -1.2),
        }
    }
}

/// The render and the per-cell results.
pub struct TangentReport {
    pub image: image::RgbaImage,
    pub cells: Vec<CellResult>,
    pub geometry_cells: usize,
}

impl TangentReport {
    pub fn max_diff(&self) -> f64 {
        self.cells
            .iter()
            .map(|c| c.mean_abs_diff)
            .fold(0.0, f64::max)
    }
}

#[derive(Clone, Debug)]
struct Blob {
    geometry: bool,
    pixels: Vec<(u32, u32)>,
    centroid: (f64, f64),
    bbox: (u32, u32, u32, u32),
}

impl Blob {
    fn height(&self) -> u32 {
        self.bbox.3 - self.bbox.1 + 1
    }
}

/// Renders `scene` straight on with `normal` mapping and compares cells.
pub fn evaluate(ctx: &GpuContext, scene: &Scene, settings: &TangentEval) -> Result<TangentReport> {
    let bounds = scene.bounds();
    if bounds.is_empty() {
        return Err(Error::param("model", "has no geometry"));
    }
    let mut renderer = Renderer::new(ctx);
    let gpu = GpuScene::upload(ctx, &renderer, scene)?;
    // A narrow field of view from far away: close to orthographic, so that
    // every cell is seen at the same angle.
    let c = bounds.center();
    let radius = (bounds.extent().truncate().length() * 0.5).max(1e-3);
    let fov = 10f32.to_radians();
    let dist = radius / (fov * 0.5).tan() * 1.05;
    let eye = Vec3::new(c.x, c.y, bounds.max.z + dist);
    let camera = Camera {
        fov_y: fov,
        ..Camera::look_at(eye, Vec3::new(c.x, c.y, c.z))
    }
    .with_depth_range(dist * 0.5, dist * 2.0 + bounds.extent().z);
    let mut rs = RenderSettings::new(
        settings.size,
        settings.size,
        SurfaceTechnique::NORMAL,
        camera,
    );
    rs.lights = vec![Light::sun(settings.light_direction, 0.75)];
    rs.ambient = Vec3::splat(0.05);
    rs.aux = true;
    rs.flip_normal_y = settings.flip_normal_y;
    let out = renderer.render(ctx, &gpu, &rs)?;
    let aux = out.aux.expect("aux requested");
    let (w, h) = (aux.width, aux.height);

    // Classify pixels: 1 = geometry bump, 2 = normal-mapped bump.
    let mut class = vec![0u8; (w * h) as usize];
    for (i, n) in aux.normals.iter().enumerate() {
        if !aux.covered(i) {
            continue;
        }
        let vertex_z = n[3].abs();
        let shading_z = Vec3::new(n[0], n[1], n[2]).normalize_or_zero().z.abs();
        if vertex_z < 0.995 {
            class[i] = 1;
        } else if shading_z < 0.995 {
            class[i] = 2;
        }
    }
    let blobs = find_blobs(&class, w, h);
    if blobs.is_empty() {
        return Err(Error::param(
            "model",
            "no test cells found (expected hemispheres and normal-mapped quads facing +Z)",
        ));
    }
    let rows = group_rows(&blobs);
    let mut cells = Vec::new();
    let mut geometry_cells = 0;
    for (row_index, row) in rows.iter().enumerate() {
        for (cell_index, &b) in row.iter().enumerate() {
            let blob = &blobs[b];
            if blob.geometry {
                geometry_cells += 1;
                continue;
            }
            // The row's geometry cell nearest to the left (else nearest).
            let reference = row
                .iter()
                .enumerate()
                .filter(|(_, &g)| blobs[g].geometry)
                .min_by(|(_, &a), (_, &b2)| {
                    let score = |g: usize| {
                        let dx = blob.centroid.0 - blobs[g].centroid.0;
                        if dx > 0.0 {
                            dx
                        } else {
                            1e6 - dx
                        }
                    };
                    score(a).total_cmp(&score(b2))
                });
            let Some((ref_index, &g)) = reference else {
                continue;
            };
            let (diff, pixels) = compare(&out.color, &blobs[g], blob);
            cells.push(CellResult {
                row: row_index,
                cell: cell_index,
                reference_cell: ref_index,
                mean_abs_diff: diff,
                pixels,
            });
        }
    }
    if cells.is_empty() {
        return Err(Error::param(
            "model",
            "no normal-mapped cell has a geometry cell in its row",
        ));
    }
    Ok(TangentReport {
        image: out.color,
        cells,
        geometry_cells,
    })
}

/// Mean absolute sRGB difference between the geometry blob's footprint and
/// the same footprint moved onto the normal-mapped cell's centroid.
fn compare(img: &image::RgbaImage, geometry: &Blob, mapped: &Blob) -> (f64, usize) {
    let dx = mapped.centroid.0 - geometry.centroid.0;
    let dy = mapped.centroid.1 - geometry.centroid.1;
    let (mut sum, mut n) = (0.0, 0usize);
    for &(x, y) in &geometry.pixels {
        let mx = (x as f64 + dx).round() as i64;
        let my = (y as f64 + dy).round() as i64;
        if mx < 0 || my < 0 || mx >= img.width() as i64 || my >= img.height() as i64 {
            continue;
        }
        let a = img.get_pixel(x, y).0;
        let b = img.get_pixel(mx as u32, my as u32).0;
        for c in 0..3 {
            sum += (a[c] as f64 - b[c] as f64).abs() / 255.0;
        }
        n += 1;
    }
    (
        if n > 0 {
            sum / (3 * n) as f64
        } else {
            f64::INFINITY
        },
        n,
    )
}

/// Connected components (4-neighbour) of non-zero classes; components much
/// smaller than the typical one (rims, labels, noise) are dropped.
fn find_blobs(class: &[u8], w: u32, h: u32) -> Vec<Blob> {
    let mut seen = vec![false; class.len()];
    let mut blobs = Vec::new();
    for start in 0..class.len() {
        if class[start] == 0 || seen[start] {
            continue;
        }
        let mut stack = vec![start];
        seen[start] = true;
        let mut pixels = Vec::new();
        let mut geometry_votes = 0usize;
        while let Some(i) = stack.pop() {
            let (x, y) = ((i as u32) % w, (i as u32) / w);
            pixels.push((x, y));
            if class[i] == 1 {
                geometry_votes += 1;
            }
            let mut push = |j: usize| {
                if class[j] != 0 && !seen[j] {
                    seen[j] = true;
                    stack.push(j);
                }
            };
            if x > 0 {
                push(i - 1);
            }
            if x + 1 < w {
                push(i + 1);
            }
            if y > 0 {
                push(i - w as usize);
            }
            if y + 1 < h {
                push(i + w as usize);
            }
        }
        let n = pixels.len() as f64;
        let cx = pixels.iter().map(|p| p.0 as f64).sum::<f64>() / n;
        let cy = pixels.iter().map(|p| p.1 as f64).sum::<f64>() / n;
        let bbox = pixels.iter().fold((u32::MAX, u32::MAX, 0, 0), |b, p| {
            (b.0.min(p.0), b.1.min(p.1), b.2.max(p.0), b.3.max(p.1))
        });
        blobs.push(Blob {
            geometry: geometry_votes * 2 > pixels.len(),
            pixels,
            centroid: (cx, cy),
            bbox,
        });
    }
    let mut sizes: Vec<usize> = blobs.iter().map(|b| b.pixels.len()).collect();
    sizes.sort_unstable();
    let largest = sizes.last().copied().unwrap_or(0);
    blobs.retain(|b| b.pixels.len() * 4 >= largest);
    blobs
}

/// Groups blobs into rows by centroid height, each row sorted left to right.
fn group_rows(blobs: &[Blob]) -> Vec<Vec<usize>> {
    let mut order: Vec<usize> = (0..blobs.len()).collect();
    order.sort_by(|&a, &b| blobs[a].centroid.1.total_cmp(&blobs[b].centroid.1));
    let mut heights: Vec<u32> = blobs.iter().map(Blob::height).collect();
    heights.sort_unstable();
    let gap = heights[heights.len() / 2] as f64 * 0.5;
    let mut rows: Vec<Vec<usize>> = Vec::new();
    let mut last_y = f64::NEG_INFINITY;
    for i in order {
        let y = blobs[i].centroid.1;
        if y - last_y > gap || rows.is_empty() {
            rows.push(Vec::new());
        }
        rows.last_mut().unwrap().push(i);
        last_y = y;
    }
    for row in &mut rows {
        row.sort_by(|&a, &b| blobs[a].centroid.0.total_cmp(&blobs[b].centroid.0));
    }
    rows
}
