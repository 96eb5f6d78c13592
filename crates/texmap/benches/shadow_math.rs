//! The CPU side of shadow mapping: split distances, focus bodies, the
//! fitted matrices of every warp for one frame, and the BVH the ray-traced
//! reference casts into, all on `city` (400+ buildings and pillars).
//!
//! `cargo bench -p texmap --bench shadow_math`

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use glam::Vec3;
use std::hint::black_box;
use texmap::reference::raytrace::Bvh;
use texmap::scene::{BuiltinParams, BuiltinScene};
use texmap::shadow::plan::plan_maps;
use texmap::shadow::{split_distances, ShadowSettings, ShadowTechnique, SplitScheme};

fn splits(c: &mut Criterion) {
    c.bench_function("split distances: 8 practical splits", |b| {
        b.iter(|| {
            split_distances(
                black_box(0.1),
                black_box(2000.0),
                8,
                SplitScheme::Practical { lambda: 0.5 },
            )
            .unwrap()
        })
    });
}

/// One frame's maps (focus bodies, caster regions, fits) per technique.
fn plans(c: &mut Criterion) {
    let city = BuiltinScene::City.build(&BuiltinParams::default());
    let camera = city.camera.unwrap();
    let (bounds, objects) = (city.bounds(), city.instance_bounds());
    let light = city.lights[0];
    let mut g = c.benchmark_group("plan_maps on city");
    for name in ["basic", "pssm", "lispsm", "pssm+lispsm", "psm", "pssm+psm"] {
        let t = ShadowTechnique::parse(name).unwrap().unwrap();
        let s = ShadowSettings::with_budget(t, 2048);
        g.bench_function(BenchmarkId::from_parameter(name), |b| {
            b.iter(|| {
                plan_maps(
                    black_box(&s),
                    &camera,
                    16.0 / 9.0,
                    &bounds,
                    &objects,
                    &light,
                )
                .unwrap()
            })
        });
    }
    g.finish();
}

/// The `bvh` crate (0.13) over the same triangles, with the same two-sided
/// triangle test, for comparison with ours.
mod crate_bvh {
    use bvh::aabb::{Aabb, Bounded};
    use bvh::bounding_hierarchy::BHShape;
    use glam::Vec3;
    use nalgebra::{Point3, Vector3};

    pub struct Tri {
        pub v: [Vec3; 3],
        node: usize,
    }

    impl Tri {
        pub fn new(v: [Vec3; 3]) -> Self {
            Tri { v, node: 0 }
        }
    }

    impl Bounded<f32, 3> for Tri {
        fn aabb(&self) -> Aabb<f32, 3> {
            let lo = self.v[0].min(self.v[1]).min(self.v[2]);
            let hi = self.v[0].max(self.v[1]).max(self.v[2]);
            Aabb::with_bounds(Point3::new(lo.x, lo.y, lo.z), Point3::new(hi.x, hi.y, hi.z))
        }
    }

    impl BHShape<f32, 3> for Tri {
        fn set_bh_node_index(&mut self, i: usize) {
            self.node = i;
        }
        fn bh_node_index(&self) -> usize {
            self.node
        }
    }

    /// Möller–Trumbore, two-sided: the ray parameter of the hit.
    pub fn hit(o: Vec3, d: Vec3, [a, b, c]: [Vec3; 3]) -> Option<f32> {
        let (e1, e2) = (b - a, c - a);
        let p = d.cross(e2);
        let det = e1.dot(p);
        if det.abs() < 1e-12 {
            return None;
        }
        let inv = 1.0 / det;
        let s = o - a;
        let u = s.dot(p) * inv;
        let q = s.cross(e1);
        let v = d.dot(q) * inv;
        let t = e2.dot(q) * inv;
        (u >= 0.0 && v >= 0.0 && u + v <= 1.0 && t > 0.0).then_some(t)
    }

    pub fn ray(o: Vec3, d: Vec3) -> bvh::ray::Ray<f32, 3> {
        bvh::ray::Ray::new(Point3::new(o.x, o.y, o.z), Vector3::new(d.x, d.y, d.z))
    }

    /// The nearest hit within t_max, nearest boxes first.
    pub fn closest(
        b: &bvh::bvh::Bvh<f32, 3>,
        tris: &[Tri],
        o: Vec3,
        d: Vec3,
        t_max: f32,
    ) -> Option<f32> {
        let r = ray(o, d);
        let mut best = t_max;
        let mut found = None;
        for tri in b.nearest_traverse_iterator(&r, tris) {
            if let Some(t) = hit(o, d, tri.v).filter(|t| *t < best) {
                best = t;
                found = Some(t);
            }
        }
        found
    }

    /// Whether anything lies on the segment o..o + d·t_max.
    pub fn any(b: &bvh::bvh::Bvh<f32, 3>, tris: &[Tri], o: Vec3, d: Vec3, t_max: f32) -> bool {
        let r = ray(o, d);
        b.traverse_iterator(&r, tris)
            .any(|tri| hit(o, d, tri.v).is_some_and(|t| t < t_max))
    }
}

/// The reference's BVH: its build, and camera rays plus shadow rays.
fn bvh(c: &mut Criterion) {
    let city = BuiltinScene::City.build(&BuiltinParams::default());
    let mut g = c.benchmark_group("bvh on city");
    g.sample_size(10);
    g.bench_function("build", |b| b.iter(|| Bvh::build(black_box(&city))));
    let bvh = Bvh::build(&city);
    // The same triangles in the `bvh` crate.
    let mut tris: Vec<crate_bvh::Tri> = (0..bvh.triangle_count() as u32)
        .map(|i| crate_bvh::Tri::new(bvh.triangle(i)))
        .collect();
    g.bench_function("build (bvh crate)", |b| {
        b.iter_batched_ref(
            || {
                (0..bvh.triangle_count() as u32)
                    .map(|i| crate_bvh::Tri::new(bvh.triangle(i)))
                    .collect::<Vec<_>>()
            },
            |t| bvh::bvh::Bvh::build(t),
            criterion::BatchSize::LargeInput,
        )
    });

    let camera = city.camera.unwrap();
    let light = city.lights[0];
    let clip_to_world = camera.world_to_clip(16.0 / 9.0).inverse();
    let rays: Vec<(Vec3, Vec3)> = (0..64 * 36)
        .map(|i| {
            let (x, y) = ((i % 64) as f32 / 63.0, (i / 64) as f32 / 35.0);
            let at =
                |z: f32| clip_to_world.project_point3(Vec3::new(x * 2.0 - 1.0, 1.0 - y * 2.0, z));
            let (near, far) = (at(0.0), at(1.0));
            (near, far - near)
        })
        .collect();
    g.throughput(Throughput::Elements(rays.len() as u64));
    g.bench_function("camera ray and shadow ray", |b| {
        b.iter(|| {
            rays.iter()
                .filter(|(o, d)| {
                    bvh.closest_hit(*o, *d, 1.0).is_some_and(|(t, tri)| {
                        let [p0, p1, p2] = bvh.triangle(tri);
                        let n = (p1 - p0).cross(p2 - p0).normalize_or_zero();
                        bvh.point_lit(*o + *d * t + n * 1e-3, n, &light)
                    })
                })
                .count()
        })
    });
    // The same rays through the `bvh` crate: nearest hit, then a shadow ray
    // toward the sun (any hit).
    let other = bvh::bvh::Bvh::build(&mut tris);
    let toward = match light {
        texmap::scene::Light::Directional { direction, .. } => -direction.normalize(),
        _ => Vec3::Y,
    };
    g.bench_function("camera ray and shadow ray (bvh crate)", |b| {
        b.iter(|| {
            rays.iter()
                .filter(|(o, d)| {
                    crate_bvh::closest(&other, &tris, *o, *d, 1.0).is_some_and(|t| {
                        let p = *o + *d * t;
                        !crate_bvh::any(&other, &tris, p + toward * 1e-3, toward, 1e4)
                    })
                })
                .count()
        })
    });
    g.finish();
}

criterion_group!(shadow_math, splits, plans, bvh);
criterion_main!(shadow_math);
