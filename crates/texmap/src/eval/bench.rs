//! `texmap bench`: what a frame costs, pass by pass.
//!
//! A configuration is drawn `warmup` times (pipelines, shadow maps and
//! moment targets are built then), then `frames` times. Each frame is
//! recorded, submitted and waited for on its own; the GPU time of each pass
//! comes from timestamp queries ([`Renderer::pass_times`]): `shadow` (depth
//! or moment rasterising), `moments` (their blur and mips) and `main`.
//! Beside them: the CPU time to record and submit, and the wall time from
//! recording to the GPU's finish. Where the adapter has no timestamps the
//! frame's time is that wall time, and [`BenchRow::timing`] says so.
//!
//! [`compare`] runs two configurations alternately, frame by frame, so a
//! shared, noisy machine slows both alike, and reports the per-round ratio
//! with its spread: the only way the cost figures in docs/figures.md are
//! measured.

use crate::gpu::GpuContext;
use crate::render::{GpuScene, RenderSettings, Renderer};
use crate::Result;
use std::collections::BTreeMap;
use std::time::Instant;

/// How frame times were taken.
pub const TIMING_GPU: &str = "gpu-timestamps";
/// See [`TIMING_GPU`]: wall time around a submitted frame.
pub const TIMING_WALL: &str = "wall-clock (no timestamp queries)";

/// One configuration's figures over its timed frames.
#[derive(Clone, Debug, serde::Serialize)]
pub struct BenchRow {
    pub scene: String,
    pub surface: String,
    pub shadow: String,
    pub preset: String,
    /// Median GPU ms of each pass (`shadow`, `moments`, `main`).
    pub pass_ms: BTreeMap<String, f64>,
    /// Median frame time (GPU, or wall where [`BenchRow::timing`] says so).
    pub total_ms: f64,
    pub p10_ms: f64,
    pub p90_ms: f64,
    pub frames: u32,
    /// Median CPU time to record and submit a frame.
    pub cpu_ms: f64,
    /// Median wall time from recording to the GPU's finish.
    pub wall_ms: f64,
    pub timing: &'static str,
    /// Triangles the shadow maps drew in the last frame, over all their
    /// layers (each layer draws only the casters it can use).
    pub caster_triangles: u64,
    /// Passes (and `total`) whose times fall into two clusters, where a
    /// median would average one away ([`Modes::of`]).
    pub modes: BTreeMap<String, Modes>,
}

/// Two clusters of one pass's frame times.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Modes {
    /// Median of the faster cluster, ms.
    pub low_ms: f64,
    /// Median of the slower cluster, ms.
    pub high_ms: f64,
    /// Share of frames in the slower cluster.
    pub high_share: f64,
}

impl Modes {
    /// The two clusters of `v`, where its widest gap between sorted
    /// neighbours leaves at least [`MODE_MIN_SHARE`] of the samples on each
    /// side and the slower cluster's median is at least [`MODE_RATIO`]
    /// times the faster one's; `None` for one cluster.
    pub fn of(v: &[f64]) -> Option<Modes> {
        let mut s: Vec<f64> = v.iter().copied().filter(|x| x.is_finite()).collect();
        s.sort_by(f64::total_cmp);
        let n = s.len();
        let least = ((n as f64 * MODE_MIN_SHARE).ceil() as usize).max(2);
        if n < 2 * least {
            return None;
        }
        // The widest gap with enough samples on each side.
        let cut =
            (least..=n - least).max_by(|&i, &j| (s[i] - s[i - 1]).total_cmp(&(s[j] - s[j - 1])))?;
        let median = |x: &[f64]| x[x.len() / 2];
        let (low, high) = (median(&s[..cut]), median(&s[cut..]));
        (high >= MODE_RATIO * low && low > 0.0).then_some(Modes {
            low_ms: low,
            high_ms: high,
            high_share: (n - cut) as f64 / n as f64,
        })
    }
}

/// Least share of frames a cluster of [`Modes`] holds.
pub const MODE_MIN_SHARE: f64 = 0.2;
/// Least ratio of the two clusters' medians that [`Modes`] reports.
pub const MODE_RATIO: f64 = 1.3;

/// What [`measure`] and [`compare`] report of a configuration, before the
/// caller names it.
#[derive(Clone, Debug, Default)]
pub struct Samples {
    pub total: Vec<f64>,
    pub passes: BTreeMap<&'static str, Vec<f64>>,
    pub cpu: Vec<f64>,
    pub wall: Vec<f64>,
    pub gpu_timed: bool,
    /// [`BenchRow::caster_triangles`].
    pub caster_triangles: u64,
}

impl Samples {
    /// The row of these samples, named.
    pub fn row(&self, scene: &str, surface: &str, shadow: &str, preset: &str) -> BenchRow {
        let pct = |v: &[f64], p: f64| percentile(v, p).unwrap_or(0.0);
        BenchRow {
            scene: scene.into(),
            surface: surface.into(),
            shadow: shadow.into(),
            preset: preset.into(),
            pass_ms: self
                .passes
                .iter()
                .map(|(k, v)| (k.to_string(), pct(v, 0.5)))
                .collect(),
            total_ms: pct(&self.total, 0.5),
            p10_ms: pct(&self.total, 0.1),
            p90_ms: pct(&self.total, 0.9),
            frames: self.total.len() as u32,
            cpu_ms: pct(&self.cpu, 0.5),
            wall_ms: pct(&self.wall, 0.5),
            timing: if self.gpu_timed {
                TIMING_GPU
            } else {
                TIMING_WALL
            },
            caster_triangles: self.caster_triangles,
            modes: self
                .passes
                .iter()
                .map(|(k, v)| (*k, v.as_slice()))
                .chain([("total", self.total.as_slice())])
                .filter_map(|(k, v)| Some((k.to_string(), Modes::of(v)?)))
                .collect(),
        }
    }
}

/// The `p` quantile (0..1, nearest rank) of `v`; `None` when empty.
pub fn percentile(v: &[f64], p: f64) -> Option<f64> {
    let mut s: Vec<f64> = v.iter().copied().filter(|x| x.is_finite()).collect();
    if s.is_empty() {
        return None;
    }
    s.sort_by(f64::total_cmp);
    let i = ((s.len() - 1) as f64 * p.clamp(0.0, 1.0)).round() as usize;
    Some(s[i])
}

/// A frame drawer: the renderer, scene and an offscreen target.
pub struct Bench<'a> {
    ctx: &'a GpuContext,
    renderer: Renderer,
    scene: &'a GpuScene,
    target: Option<(u32, u32, wgpu::Texture)>,
}

const FORMAT: wgpu::TextureFormat = crate::render::COLOR_FORMAT;

impl<'a> Bench<'a> {
    pub fn new(ctx: &'a GpuContext, renderer: Renderer, scene: &'a GpuScene) -> Self {
        Bench {
            ctx,
            renderer,
            scene,
            target: None,
        }
    }

    fn view(&mut self, w: u32, h: u32) -> wgpu::TextureView {
        if !matches!(&self.target, Some((tw, th, _)) if *tw == w && *th == h) {
            let t = crate::gpu::objects::texture_2d(
                self.ctx,
                &crate::gpu::objects::Texture2d {
                    label: "bench target",
                    size: (w, h),
                    mips: 1,
                    samples: 1,
                    format: FORMAT,
                    usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
                },
            );
            self.target = Some((w, h, t));
        }
        let (_, _, t) = self.target.as_ref().expect("just made");
        t.create_view(&Default::default())
    }

    /// Draws one frame of `settings` and adds its times to `samples`.
    pub fn frame(&mut self, settings: &RenderSettings, samples: &mut Samples) -> Result<()> {
        let ctx = self.ctx;
        let s = RenderSettings {
            timing: true,
            ..settings.clone()
        };
        self.renderer.prepare(ctx, self.scene, &s, FORMAT)?;
        let view = self.view(s.width, s.height);
        let start = Instant::now();
        let mut enc = ctx
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("bench frame"),
            });
        let frame = self
            .renderer
            .encode(ctx, &mut enc, self.scene, &s, &view, FORMAT)?;
        ctx.queue.submit([enc.finish()]);
        let submitted = Instant::now();
        ctx.check()?;
        let done = Instant::now();
        let ms = |a: Instant, b: Instant| (b - a).as_secs_f64() * 1e3;
        samples.cpu.push(ms(start, submitted));
        samples.caster_triangles = frame
            .shadow
            .as_ref()
            .map_or(0, |i| i.caster_triangles.iter().sum());
        samples.wall.push(ms(start, done));
        // One timestamp readback: the passes' sum where there are passes.
        let passes = self.renderer.pass_times(ctx, &frame)?;
        let gpu = if passes.is_empty() {
            self.renderer.frame_times(ctx, &frame)?.0
        } else {
            Some(passes.iter().map(|p| p.1).sum())
        };
        match gpu {
            Some(total) => {
                samples.gpu_timed = true;
                samples.total.push(total);
                for (pass, v) in passes {
                    samples.passes.entry(pass).or_default().push(v);
                }
            }
            None => samples.total.push(ms(start, done)),
        }
        Ok(())
    }

    /// `warmup` untimed frames, then `frames` timed ones.
    pub fn measure(
        &mut self,
        settings: &RenderSettings,
        warmup: u32,
        frames: u32,
        mut progress: impl FnMut(),
    ) -> Result<Samples> {
        let mut discard = Samples::default();
        for _ in 0..warmup {
            self.frame(settings, &mut discard)?;
        }
        let mut samples = Samples::default();
        for _ in 0..frames.max(1) {
            self.frame(settings, &mut samples)?;
            progress();
        }
        Ok(samples)
    }

    /// `a` and `b` drawn alternately for `rounds` rounds after `warmup`
    /// rounds: each one's samples and the per-round ratios b / a.
    pub fn compare(
        &mut self,
        (a, b): (&RenderSettings, &RenderSettings),
        warmup: u32,
        rounds: u32,
        mut progress: impl FnMut(),
    ) -> Result<(Samples, Samples, Vec<f64>)> {
        let mut discard = Samples::default();
        for _ in 0..warmup {
            self.frame(a, &mut discard)?;
            self.frame(b, &mut discard)?;
        }
        let (mut sa, mut sb) = (Samples::default(), Samples::default());
        let mut ratios = Vec::new();
        for _ in 0..rounds.max(1) {
            self.frame(a, &mut sa)?;
            self.frame(b, &mut sb)?;
            let (ta, tb) = (sa.total.last(), sb.total.last());
            if let (Some(ta), Some(tb)) = (ta, tb) {
                ratios.push(tb / ta.max(1e-9));
            }
            progress();
        }
        Ok((sa, sb, ratios))
    }
}

/// The ratio of an interleaved comparison: its median and spread.
#[derive(Clone, Debug, serde::Serialize)]
pub struct Ratio {
    pub median: f64,
    pub p10: f64,
    pub p90: f64,
    pub rounds: u32,
}

impl Ratio {
    pub fn of(ratios: &[f64]) -> Ratio {
        let q = |p| percentile(ratios, p).unwrap_or(f64::NAN);
        Ratio {
            median: q(0.5),
            p10: q(0.1),
            p90: q(0.9),
            rounds: ratios.len() as u32,
        }
    }
}

/// Per-round ratios b / a of each pass both sides of a comparison timed in
/// every round ([`Bench::compare`] pushes one sample a pass a frame, so
/// sample i of each side is round i's); a pass one side lacks, or did not
/// time every round, has none.
pub fn pass_ratios(a: &Samples, b: &Samples) -> BTreeMap<&'static str, Ratio> {
    let mut out = BTreeMap::new();
    for (&pass, va) in &a.passes {
        let Some(vb) = b.passes.get(pass) else {
            continue;
        };
        if va.len() != a.total.len() || vb.len() != b.total.len() || va.len() != vb.len() {
            continue;
        }
        let ratios: Vec<f64> = va.iter().zip(vb).map(|(x, y)| y / x.max(1e-9)).collect();
        if !ratios.is_empty() {
            out.insert(pass, Ratio::of(&ratios));
        }
    }
    out
}

/// One baker's time.
#[derive(Clone, Debug, serde::Serialize)]
pub struct BakeRow {
    pub baker: &'static str,
    pub input: String,
    /// Median of three runs.
    pub ms: f64,
    /// Texels baked a second, for the bakers timed against each other.
    pub texels_per_s: Option<f64>,
}

/// Side of the map the horizon bake is timed on against the naive march.
pub const HORIZON_BENCH_SIDE: u32 = 2048;

/// The horizon bake's speed-up per texel over the naive march, on the
/// same [`HORIZON_BENCH_SIDE`]² map in the same run ([`bakers`]' rows).
pub fn horizon_speedup(rows: &[BakeRow]) -> Option<f64> {
    let field = format!("{}²", HORIZON_BENCH_SIDE);
    let rate = |b: &str| {
        rows.iter()
            .find(|r| r.baker == b && r.input.contains(&field))
            .and_then(|r| r.texels_per_s)
    };
    Some(rate("horizon")? / rate("horizon naive march")?)
}

/// One baker run, as [`bakers`] times it.
type BakeJob<'a> = Box<dyn Fn() -> Result<()> + 'a>;

/// The bakers timed: normal, horizon (8 directions) and relaxed cone maps
/// of the shapes height field at 512², the horizon bake at 2048² beside
/// the naive march on a few rows of that map (per texel, as
/// [`horizon_speedup`] compares them), and the per-vertex quadric fit of
/// the torus; each the median of three runs. `progress` gets each baker's
/// name as it starts.
pub fn bakers(mut progress: impl FnMut(&str)) -> Result<Vec<BakeRow>> {
    use crate::bake::{cone, horizon, normal, Edges};
    let n = 512;
    let height = crate::scene::procedural::shapes_height(n);
    let torus = crate::scene::BuiltinScene::Torus.build(&Default::default());
    let mesh = torus.instances[0].mesh.clone();
    let field = format!("shapes height {n}²");
    let scale = 0.08;
    // The size, fast and naive; the naive march on a few rows, at
    // least one for each thread, so that both use every core.
    let big = HORIZON_BENCH_SIDE;
    let large = crate::scene::procedural::shapes_height(big);
    let count = rayon::current_num_threads().max(4) as u32;
    let rows: Vec<u32> = (0..count).map(|i| i * big / count).collect();
    let large_field = format!("shapes height {big}²");
    let jobs: [(&'static str, String, u64, BakeJob<'_>); 6] = [
        (
            "normal",
            field.clone(),
            0,
            Box::new(|| {
                normal::height_to_normal_map(&height, scale, None);
                Ok(())
            }),
        ),
        (
            "horizon",
            format!("{field}, 8 directions"),
            u64::from(n * n),
            Box::new(|| horizon::bake(&height, scale, 8, Edges::Wrap, None).map(|_| ())),
        ),
        (
            "horizon",
            format!("{large_field}, 8 directions"),
            u64::from(big * big),
            Box::new(|| horizon::bake(&large, scale, 8, Edges::Wrap, None).map(|_| ())),
        ),
        (
            "horizon naive march",
            format!("{count} rows of {large_field}, 8 directions"),
            u64::from(big) * rows.len() as u64,
            Box::new(|| {
                horizon::bake_naive(&large, scale, 8, Edges::Wrap, Some(&rows)).map(|_| ())
            }),
        ),
        (
            "cone",
            field.clone(),
            0,
            Box::new(|| cone::bake(&height, scale, Edges::Wrap, None).map(|_| ())),
        ),
        (
            "quadric",
            format!("torus, {} vertices", mesh.positions.len()),
            0,
            Box::new(|| {
                crate::scene::curvature::fit(&mesh);
                Ok(())
            }),
        ),
    ];
    let mut out = Vec::new();
    for (baker, input, texels, job) in jobs {
        progress(baker);
        let mut v = Vec::new();
        for _ in 0..3 {
            let t = Instant::now();
            job()?;
            v.push(t.elapsed().as_secs_f64() * 1e3);
        }
        let ms = percentile(&v, 0.5).unwrap_or(0.0);
        out.push(BakeRow {
            baker,
            input,
            ms,
            texels_per_s: (texels > 0 && ms > 0.0).then(|| texels as f64 / (ms / 1e3)),
        });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pass_ratios_pair_rounds_and_skip_what_one_side_lacks() {
        let side = |passes: &[(&'static str, Vec<f64>)]| Samples {
            total: vec![1.0; 3],
            passes: passes.iter().cloned().collect(),
            ..Default::default()
        };
        let a = side(&[
            ("shadow", vec![2.0, 4.0, 8.0]),
            ("main", vec![10.0, 10.0, 10.0]),
            ("moments", vec![1.0, 1.0]),
        ]);
        let b = side(&[
            ("shadow", vec![3.0, 4.0, 4.0]),
            ("main", vec![10.0, 10.0, 10.0]),
            ("moments", vec![1.0, 1.0]),
        ]);
        let r = pass_ratios(&a, &b);
        assert_eq!(r.keys().copied().collect::<Vec<_>>(), ["main", "shadow"]);
        // Round by round 1.5, 1 and 0.5: the median pairs rounds, not
        // medians (those would give 4 / 4 = 1 here too, but p10 and p90 not).
        assert_eq!(r["shadow"].median, 1.0);
        assert_eq!((r["shadow"].p10, r["shadow"].p90), (0.5, 1.5));
        assert_eq!(r["shadow"].rounds, 3);
        assert_eq!(r["main"].median, 1.0);
        assert!(pass_ratios(&a, &side(&[])).is_empty());
    }

    #[test]
    fn percentiles_take_the_nearest_rank() {
        let v = [5.0, 1.0, 3.0, 2.0, 4.0, f64::NAN];
        assert_eq!(percentile(&v, 0.5), Some(3.0));
        assert_eq!(percentile(&v, 0.0), Some(1.0));
        assert_eq!(percentile(&v, 1.0), Some(5.0));
        assert_eq!(percentile(&v, 0.1), Some(1.0));
        assert_eq!(percentile(&[], 0.5), None);
        let r = Ratio::of(&[1.0, 2.0, 3.0]);
        assert_eq!((r.median, r.rounds), (2.0, 3));
    }

    #[test]
    fn rows_report_medians_and_spread() {
        let mut s = Samples {
            total: (1..=10).map(f64::from).collect(),
            gpu_timed: true,
            ..Default::default()
        };
        s.passes.insert("main", vec![2.0, 4.0, 6.0]);
        let r = s.row("wall", "pom", "none", "default");
        assert_eq!(
            (r.total_ms, r.p10_ms, r.p90_ms, r.frames),
            (6.0, 2.0, 9.0, 10)
        );
        assert_eq!(r.pass_ms["main"], 4.0);
        assert_eq!(r.timing, TIMING_GPU);
    }
}

#[cfg(test)]
mod mode_tests {
    use super::*;

    #[test]
    fn two_clusters_are_reported_and_one_is_not() {
        let mut v: Vec<f64> = (0..12).map(|i| 35.0 + 0.1 * i as f64).collect();
        v.extend((0..8).map(|i| 72.0 + 0.2 * i as f64));
        let m = Modes::of(&v).expect("two modes");
        assert!((m.low_ms - 35.6).abs() < 0.01, "{m:?}");
        assert!((m.high_ms - 72.8).abs() < 0.01, "{m:?}");
        assert!((m.high_share - 0.4).abs() < 1e-9, "{m:?}");
        let one: Vec<f64> = (0..20).map(|i| 35.0 + 0.5 * i as f64).collect();
        assert_eq!(Modes::of(&one), None);
        // A lone slow frame is an outlier, not a mode.
        let mut outlier = one.clone();
        outlier[0] = 90.0;
        assert_eq!(Modes::of(&outlier), None);
        assert_eq!(Modes::of(&[1.0, 2.0]), None);
    }
}
