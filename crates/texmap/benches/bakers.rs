//! CPU bakers, fast against naive, on the same maps in the same run.
//! Throughput is in texels, so the per-texel speed-up is the ratio of the
//! two rates; the naive bakes run on a few rows of the same map, since a
//! whole 2048² naive horizon bake takes minutes.
//!
//! `cargo bench -p texmap --bench bakers`

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use std::hint::black_box;
use texmap::bake::{cone, horizon, normal, Edges};
use texmap::scene::HeightMap;

/// A tiling field with features at several scales, like a real height map.
fn terrain(n: u32) -> HeightMap {
    HeightMap::from_fn(n, n, |u, v| {
        let t = std::f32::consts::TAU;
        let a = (t * 3.0 * u).sin() * (t * 2.0 * v).cos() * 0.25;
        let b = (t * 17.0 * (u + 0.3 * v)).sin() * 0.1;
        let c = (t * 61.0 * u).cos() * (t * 59.0 * v).sin() * 0.05;
        0.5 + a + b + c
    })
}

const SCALE: f32 = 0.08;

fn horizon_bakes(c: &mut Criterion) {
    let n = 2048;
    let map = terrain(n);
    let mut g = c.benchmark_group(format!("horizon {n}² 8 directions"));
    g.sample_size(10);
    g.throughput(Throughput::Elements(u64::from(n * n)));
    g.bench_function("convex-hull sweep", |b| {
        b.iter(|| horizon::bake(black_box(&map), SCALE, 8, Edges::Wrap, None).unwrap())
    });
    // At least a row for each thread, so that both bakes use every core.
    let count = rayon::current_num_threads().max(4) as u32;
    let rows: Vec<u32> = (0..count).map(|i| i * n / count).collect();
    g.throughput(Throughput::Elements(u64::from(n) * rows.len() as u64));
    g.bench_function(
        BenchmarkId::new("naive march", format!("{count} rows")),
        |b| {
            b.iter(|| {
                horizon::bake_naive(black_box(&map), SCALE, 8, Edges::Wrap, Some(&rows)).unwrap()
            })
        },
    );
    g.finish();
}

fn cone_bakes(c: &mut Criterion) {
    let mut g = c.benchmark_group("cone");
    g.sample_size(10);
    let n = 512;
    let map = terrain(n);
    g.throughput(Throughput::Elements(u64::from(n * n)));
    g.bench_function(BenchmarkId::new("cell bounds", format!("{n}²")), |b| {
        b.iter(|| cone::bake(black_box(&map), SCALE, Edges::Wrap, None).unwrap())
    });
    let n = 64;
    let map = terrain(n);
    g.throughput(Throughput::Elements(u64::from(n * n)));
    g.bench_function(BenchmarkId::new("cell bounds", format!("{n}²")), |b| {
        b.iter(|| cone::bake(black_box(&map), SCALE, Edges::Wrap, None).unwrap())
    });
    let rows = [0u32, 32];
    g.throughput(Throughput::Elements(u64::from(n) * rows.len() as u64));
    g.bench_function(
        BenchmarkId::new("brute force", format!("{n}², 2 rows")),
        |b| {
            b.iter(|| {
                cone::bake_brute_force(black_box(&map), Edges::Wrap, 1, 0.25, Some(&rows)).unwrap()
            })
        },
    );
    g.finish();
}

fn normal_bake(c: &mut Criterion) {
    let n = 2048;
    let map = terrain(n);
    let mut g = c.benchmark_group(format!("normal {n}²"));
    g.sample_size(10);
    g.throughput(Throughput::Elements(u64::from(n * n)));
    g.bench_function("central differences", |b| {
        b.iter(|| normal::height_to_normal_map(black_box(&map), SCALE, None))
    });
    g.finish();
}

criterion_group!(bakers, horizon_bakes, cone_bakes, normal_bake);
criterion_main!(bakers);
