//! Which casters one shadow map draws. Each split, cube face or warped map
//! pays for its own casters only, not for the whole scene once per layer.
//!
//! Two tests, each exact for what it drops:
//! - **The map's clip volume.** A box whose eight corners all lie beyond one
//!   plane of it (x = ±w, y = ±w, z = 0, z = w) lies wholly beyond it, for
//!   any projective matrix, so the rasteriser would have clipped all of
//!   it. The depth passes clip at near and far (no depth clamp).
//! - **The receivers' sweep toward a directional light.** Every pixel that
//!   reads split i lies in the view slice between its cuts, inside some
//!   object's box: in the focus body of the splits (the parts of the
//!   objects' boxes inside the slice, Wimmer et al. 2004). A caster can
//!   shadow it only if it lies on the way from it to the light, the body
//!   swept along the light's direction. In the plane across the light that
//!   sweep is the convex hull of the body's corners; a caster box that a
//!   separating axis keeps farther than the filter's reach from that hull
//!   writes no texel any receiver reads (the technique's receiver-side
//!   view of caster culling in Bittner et al. 2011's terms). Filters whose
//!   prefilter or mips reach across the map keep the clip test alone.
//!
//! Cost: eight corner transforms a cluster and layer, and a few dot
//! products per hull edge for the sweep.

use super::focus::view_body;
use super::plan::{MapPlan, ShadowView};
use super::settings::ShadowSettings;
use crate::scene::{Aabb, Light};
use glam::{Mat4, Vec2, Vec3, Vec4};
use std::ops::Range;

/// Draws layer `layer`'s casters of the given sides into a depth or moment
/// pass.
pub type DrawLayer<'a> = dyn Fn(&mut wgpu::RenderPass<'_>, u32, CasterSides) + 'a;

/// Draws the casters of the given sides that a [`CasterCull`] keeps into a
/// depth or moment pass; returns the triangles drawn.
pub type DrawCasters<'a> = dyn Fn(&mut wgpu::RenderPass<'_>, &CasterCull, CasterSides) -> u64 + 'a;

/// Which meshes a caster draw takes. A depth or moment pass may draw the
/// closed ones ([`crate::scene::closed`]) apart, with their back faces
/// culled, where that leaves the map as it was.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CasterSides {
    /// Every mesh.
    All,
    /// The meshes that are not closed.
    Open,
    /// The closed meshes.
    Closed,
}

impl CasterSides {
    /// Whether a mesh that is `closed` or not is drawn.
    pub fn takes(self, closed: bool) -> bool {
        match self {
            CasterSides::All => true,
            CasterSides::Open => !closed,
            CasterSides::Closed => closed,
        }
    }
}

/// Draws one layer's casters into `pass`: with `one_sided`, the closed
/// meshes with it and the rest with `two_sided`, else every mesh with
/// `two_sided`.
pub fn draw_layer_sides(
    pass: &mut wgpu::RenderPass<'_>,
    (two_sided, one_sided): (&wgpu::RenderPipeline, Option<&wgpu::RenderPipeline>),
    layer: u32,
    draw: &DrawLayer<'_>,
) {
    pass.set_pipeline(two_sided);
    if let Some(one_sided) = one_sided {
        draw(pass, layer, CasterSides::Open);
        pass.set_pipeline(one_sided);
        draw(pass, layer, CasterSides::Closed);
    } else {
        draw(pass, layer, CasterSides::All);
    }
}

/// Texels of slack on the sweep's reach: the receiver's own texel and the
/// rasteriser's half texel around a caster's edge, rounded up.
const SWEEP_SLACK_TEXELS: f32 = 2.0;

/// One map's caster test.
#[derive(Clone, Debug)]
pub struct CasterCull {
    /// The map's world → clip matrix.
    pub world_to_clip: Mat4,
    /// How far casters may move from their geometry, world units: relief
    /// casters are pushed along their normals by up to the height scale.
    pub pad: f32,
    /// The receivers' sweep toward a directional light, where it applies.
    pub sweep: Option<Sweep>,
}

/// A view slice swept toward a directional light, seen along the light.
#[derive(Clone, Debug)]
pub struct Sweep {
    /// Two unit axes across the light's direction.
    across: [Vec3; 2],
    /// The slice's corners on those axes: their convex hull,
    /// counter-clockwise.
    hull: Vec<Vec2>,
    /// How far from the hull a caster still counts, world units.
    reach: f32,
}

/// The caster test of each layer of `plan`, made for `settings` and `view`.
pub fn layer_culls(
    plan: &MapPlan,
    settings: &ShadowSettings,
    view: &ShadowView<'_>,
) -> Vec<CasterCull> {
    plan.frusta
        .iter()
        .enumerate()
        .map(|(i, f)| CasterCull {
            world_to_clip: f.world_to_clip,
            pad: view.caster_pad,
            sweep: sweep(plan, settings, view, i, f.texel_world_size),
        })
        .collect()
}

/// Layer `i`'s sweep, where the light is directional, the receivers are the
/// view's and the filter's reach is finite.
fn sweep(
    plan: &MapPlan,
    settings: &ShadowSettings,
    view: &ShadowView<'_>,
    i: usize,
    texel: f32,
) -> Option<Sweep> {
    let Light::Directional { direction, .. } = *view.light else {
        return None;
    };
    let filter = settings.technique.filter;
    let texels = (filter.descriptor().reach)(&filter)
        + settings.bias.normal_offset.abs()
        + SWEEP_SLACK_TEXELS;
    let reach = texels * texel + view.caster_pad;
    if !view.receivers_in_view || !reach.is_finite() || plan.cuts.len() < i + 2 {
        return None;
    }
    // With split blending, the end of slice i − 1 reads layer i too.
    let blended = settings.split_blend > 0.0 && i > 0;
    let near = plan.cuts[if blended { i - 1 } else { i }];
    // The receivers: the parts of the objects' boxes inside the slice.
    let body = view_body(
        view.camera,
        view.aspect,
        (near, plan.cuts[i + 1]),
        view.bounds,
        view.objects,
    );
    let d = direction.normalize_or_zero();
    let (a, b) = d.any_orthonormal_pair();
    if d == Vec3::ZERO || body.is_empty() || body.iter().any(|c| !c.is_finite()) {
        return None;
    }
    let hull = convex_hull(
        body.iter()
            .map(|c| Vec2::new(a.dot(*c), b.dot(*c)))
            .collect(),
    );
    (hull.len() >= 3).then_some(Sweep {
        across: [a, b],
        hull,
        reach,
    })
}

/// The convex hull of `points`, counter-clockwise (Andrew's monotone chain).
fn convex_hull(mut points: Vec<Vec2>) -> Vec<Vec2> {
    points.sort_by(|p, q| p.x.total_cmp(&q.x).then(p.y.total_cmp(&q.y)));
    points.dedup();
    if points.len() < 3 {
        return points;
    }
    let cross = |o: Vec2, a: Vec2, b: Vec2| (a - o).perp_dot(b - o);
    let mut hull: Vec<Vec2> = Vec::with_capacity(2 * points.len());
    for pass in [false, true] {
        let start = hull.len();
        let ordered: Box<dyn Iterator<Item = &Vec2>> = match pass {
            false => Box::new(points.iter()),
            true => Box::new(points.iter().rev()),
        };
        for &p in ordered {
            while hull.len() >= start + 2
                && cross(hull[hull.len() - 2], hull[hull.len() - 1], p) <= 0.0
            {
                hull.pop();
            }
            hull.push(p);
        }
        hull.pop();
    }
    hull
}

impl Sweep {
    /// Whether the box with `corners` may come within reach of the hull:
    /// no separating axis among the hull's edge normals and the two axes.
    fn reaches(&self, corners: &[Vec3; 8]) -> bool {
        let [a, b] = self.across;
        let points = corners.map(|c| Vec2::new(a.dot(c), b.dot(c)));
        let n = self.hull.len();
        let edges = (0..n).map(|k| {
            let e = self.hull[(k + 1) % n] - self.hull[k];
            Vec2::new(e.y, -e.x).normalize_or_zero()
        });
        let separated = |axis: Vec2| {
            let span = |ps: &mut dyn Iterator<Item = f32>| {
                ps.fold((f32::INFINITY, f32::NEG_INFINITY), |(lo, hi), v| {
                    (lo.min(v), hi.max(v))
                })
            };
            let (blo, bhi) = span(&mut points.iter().map(|p| p.dot(axis)));
            let (hlo, hhi) = span(&mut self.hull.iter().map(|p| p.dot(axis)));
            blo > hhi + self.reach || bhi < hlo - self.reach
        };
        !edges.chain([Vec2::X, Vec2::Y]).any(separated)
    }
}

impl CasterCull {
    /// Keeps everything (a pass that is not a shadow map's).
    pub const ALL: CasterCull = CasterCull {
        world_to_clip: Mat4::ZERO,
        pad: f32::INFINITY,
        sweep: None,
    };

    /// Whether a caster inside `bounds` (world space) can touch what the
    /// map's receivers read.
    pub fn keeps(&self, bounds: &Aabb) -> bool {
        if self.pad.is_infinite() || bounds.is_empty() {
            return self.pad.is_infinite();
        }
        let padded = Aabb {
            min: bounds.min - Vec3::splat(self.pad),
            max: bounds.max + Vec3::splat(self.pad),
        };
        let corners = padded.corners();
        let clip: [Vec4; 8] = corners.map(|c| self.world_to_clip * c.extend(1.0));
        let beyond = |f: &dyn Fn(&Vec4) -> bool| clip.iter().all(f);
        let clipped = beyond(&|c| c.x > c.w)
            || beyond(&|c| c.x < -c.w)
            || beyond(&|c| c.y > c.w)
            || beyond(&|c| c.y < -c.w)
            || beyond(&|c| c.z < 0.0)
            || beyond(&|c| c.z > c.w);
        !clipped && self.sweep.as_ref().is_none_or(|s| s.reaches(&corners))
    }

    /// The index ranges to draw of clusters `(first, count)` with world
    /// boxes `bounds`: the kept clusters, neighbours merged into one range.
    pub fn ranges(&self, clusters: impl Iterator<Item = ((u32, u32), Aabb)>) -> Vec<Range<u32>> {
        let mut out: Vec<Range<u32>> = Vec::new();
        for ((first, count), bounds) in clusters {
            if !self.keeps(&bounds) {
                continue;
            }
            match out.last_mut() {
                Some(r) if r.end == first => r.end = first + count,
                _ => out.push(first..first + count),
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn unit_ortho() -> CasterCull {
        // Light space = world; the map sees x, y in [-1, 1], depth z in
        // [-1, 1] mapped to [0, 1] (looking down −Z).
        let to_clip = Mat4::orthographic_rh(-1.0, 1.0, -1.0, 1.0, -1.0, 1.0);
        CasterCull {
            world_to_clip: to_clip,
            pad: 0.0,
            sweep: None,
        }
    }

    fn cube(at: Vec3, half: f32) -> Aabb {
        Aabb {
            min: at - Vec3::splat(half),
            max: at + Vec3::splat(half),
        }
    }

    #[test]
    fn boxes_beyond_a_plane_are_dropped_and_straddlers_kept() {
        let c = unit_ortho();
        assert!(c.keeps(&cube(Vec3::ZERO, 0.1)));
        assert!(c.keeps(&cube(Vec3::new(1.05, 0.0, 0.0), 0.1)));
        assert!(!c.keeps(&cube(Vec3::new(1.5, 0.0, 0.0), 0.1)));
        assert!(!c.keeps(&cube(Vec3::new(0.0, -1.5, 0.0), 0.1)));
        assert!(!c.keeps(&cube(Vec3::new(0.0, 0.0, 3.0), 0.1)));
        // A box past a corner but beside every single plane's inside
        // half-space is kept: the test never drops what it cannot prove.
        assert!(c.keeps(&cube(Vec3::new(1.0, 1.0, 0.0), 0.05)));
        let padded = CasterCull {
            pad: 0.5,
            ..c.clone()
        };
        assert!(padded.keeps(&cube(Vec3::new(1.5, 0.0, 0.0), 0.1)));
    }

    #[test]
    fn perspective_maps_drop_what_is_behind_the_light() {
        let to_clip = Mat4::perspective_rh(1.0, 1.0, 0.1, 50.0);
        let c = CasterCull {
            world_to_clip: to_clip,
            pad: 0.0,
            sweep: None,
        };
        assert!(c.keeps(&cube(Vec3::new(0.0, 0.0, -10.0), 1.0)));
        assert!(!c.keeps(&cube(Vec3::new(0.0, 0.0, 10.0), 1.0)));
        assert!(!c.keeps(&cube(Vec3::new(40.0, 0.0, -10.0), 1.0)));
        assert!(!c.keeps(&cube(Vec3::new(0.0, 0.0, -80.0), 1.0)));
    }

    #[test]
    fn kept_neighbours_merge_into_one_range() {
        let c = unit_ortho();
        let inside = cube(Vec3::ZERO, 0.1);
        let outside = cube(Vec3::X * 5.0, 0.1);
        let clusters = [
            ((0, 6), inside),
            ((6, 6), inside),
            ((12, 3), outside),
            ((15, 6), inside),
        ];
        assert_eq!(c.ranges(clusters.into_iter()), vec![0..12, 15..21]);
        assert_eq!(CasterCull::ALL.ranges(clusters.into_iter()), vec![0..21]);
    }
}

#[cfg(test)]
mod scene_tests {
    use super::*;
    use crate::scene::clusters::{cluster, world_box};
    use crate::scene::{BuiltinParams, BuiltinScene};
    use crate::shadow::plan::plan_maps;
    use crate::shadow::{ShadowSettings, ShadowTechnique};

    /// Triangles each layer of `technique` keeps on the city, and the
    /// scene's total.
    fn kept_on_city(technique: &str, sweep: bool) -> (Vec<u64>, u64) {
        let scene = BuiltinScene::City.build(&BuiltinParams::default());
        let t = ShadowTechnique::parse(technique).unwrap().unwrap();
        let settings = ShadowSettings::with_budget(t, 2048);
        let camera = scene.camera.unwrap();
        let plan = plan_maps(
            &settings,
            &camera,
            16.0 / 9.0,
            &scene.bounds(),
            &scene.instance_bounds(),
            &scene.lights[0],
        )
        .unwrap();
        let total = scene
            .instances
            .iter()
            .map(|i| i.mesh.indices.len() as u64 / 3)
            .sum();
        let view = ShadowView {
            camera: &camera,
            aspect: 16.0 / 9.0,
            bounds: &scene.bounds(),
            objects: &scene.instance_bounds(),
            light: &scene.lights[0],
            casters: Default::default(),
            caster_pad: 0.0,
            receivers_in_view: sweep,
        };
        let kept = layer_culls(&plan, &settings, &view)
            .iter()
            .map(|cull| {
                let mut n = 0;
                for inst in &scene.instances {
                    let c = cluster(&inst.mesh);
                    let boxes = c.clusters.iter().map(|k| {
                        (
                            (k.first, k.count),
                            world_box(&k.bounds, &inst.model_to_world),
                        )
                    });
                    n += cull
                        .ranges(boxes)
                        .iter()
                        .map(|r| r.len() as u64 / 3)
                        .sum::<u64>();
                }
                n
            })
            .collect();
        (kept, total)
    }

    #[test]
    fn splits_draw_little_more_than_one_map_does() {
        let (single, total) = kept_on_city("pcf", true);
        let (splits, _) = kept_on_city("pssm+pcf", true);
        let sum: u64 = splits.iter().sum();
        assert!(single[0] <= total);
        // Measured: 12388 against 11241; without the sweep, 21724.
        assert!(
            sum as f64 <= 1.2 * single[0] as f64,
            "{splits:?} against {single:?}"
        );
        let (clip_only, _) = kept_on_city("pssm+pcf", false);
        assert!(clip_only.iter().sum::<u64>() > sum, "{clip_only:?}");
    }

    #[test]
    fn every_caster_on_a_receivers_way_to_the_sun_is_kept() {
        let scene = BuiltinScene::City.build(&BuiltinParams::default());
        let t = ShadowTechnique::parse("pssm+pcf").unwrap().unwrap();
        let settings = ShadowSettings::with_budget(t, 2048);
        let camera = scene.camera.unwrap();
        let (aspect, bounds, objects) = (16.0 / 9.0, scene.bounds(), scene.instance_bounds());
        let light = scene.lights[0];
        let plan = plan_maps(&settings, &camera, aspect, &bounds, &objects, &light).unwrap();
        let view = ShadowView {
            camera: &camera,
            aspect,
            bounds: &bounds,
            objects: &objects,
            light: &light,
            casters: Default::default(),
            caster_pad: 0.0,
            receivers_in_view: true,
        };
        let culls = layer_culls(&plan, &settings, &view);
        let Light::Directional { direction, .. } = light else {
            panic!("the city has a sun")
        };
        let towards = -direction.normalize();
        let clip_to_world = camera.world_to_clip(aspect).inverse();
        let view = camera.world_to_view();
        let mut checked = 0;
        // Ground receivers under a grid of pixels, and points on their way
        // to the sun: a caster there must be drawn into their split.
        for (x, y) in (0..32).flat_map(|x| (0..18).map(move |y| (x, y))) {
            let ndc = glam::Vec2::new(x as f32 / 31.0 * 2.0 - 1.0, 1.0 - y as f32 / 17.0 * 2.0);
            let near = clip_to_world.project_point3(ndc.extend(0.0));
            let far = clip_to_world.project_point3(ndc.extend(1.0));
            let t = near.y / (near.y - far.y);
            if !(0.0..=1.0).contains(&t) {
                continue;
            }
            let receiver = near.lerp(far, t);
            let depth = -view.transform_point3(receiver).z;
            let Some(layer) = (0..culls.len()).find(|&i| depth <= plan.cuts[i + 1]) else {
                continue;
            };
            for step in [0.5, 3.0, 10.0, 30.0] {
                let p = receiver + towards * step;
                let caster = Aabb {
                    min: p - Vec3::splat(0.05),
                    max: p + Vec3::splat(0.05),
                };
                assert!(
                    culls[layer].keeps(&caster),
                    "split {layer} drops a caster {step} m above a receiver at {receiver}"
                );
                checked += 1;
            }
        }
        assert!(checked > 400, "{checked}");
    }
}
