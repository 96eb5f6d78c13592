//! Whole-frame GPU cost of shadow techniques on `city`, side by side.
//!
//! `cargo run --release --example shadow_cost -- [WxH] [ROUNDS] [TECHNIQUE...]`
//! (default: 1920x1080, 9 rounds, pcf with a 7×7 kernel against vsm 5×5).

use texmap::eval::shadow::{compare_cost, ShadowEval};
use texmap::gpu::{BackendChoice, GpuContext};
use texmap::scene::{BuiltinParams, BuiltinScene};
use texmap::shadow::{filters, ShadowFilter, ShadowTechnique};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (w, h) = match args.first().and_then(|s| s.split_once('x')) {
        Some((w, h)) => (w.parse()?, h.parse()?),
        None => (1920, 1080),
    };
    let rounds = args.get(1).map(|r| r.parse()).transpose()?.unwrap_or(9);
    let mut techniques = Vec::new();
    for name in args.iter().skip(2) {
        techniques.extend(ShadowTechnique::parse(name)?);
    }
    if techniques.is_empty() {
        techniques = vec![
            ShadowTechnique {
                filter: ShadowFilter::new(&filters::pcf::PCF).with(&filters::pcf::KERNEL, 7u32),
                splits: None,
                ..ShadowTechnique::BASIC
            },
            ShadowTechnique::parse("vsm")?.expect("vsm casts shadows"),
        ];
    }
    let ctx = GpuContext::new(BackendChoice::Auto)?;
    let city = BuiltinScene::City.build(&BuiltinParams::default());
    let settings = ShadowEval {
        width: w,
        height: h,
        techniques,
        ..Default::default()
    };
    let camera = city.camera.expect("city has a camera");
    match compare_cost(&ctx, &city, camera, city.lights[0], &settings, rounds)? {
        Some(rows) => {
            for r in rows {
                let shadow = r
                    .shadow_ms
                    .map(|s| format!("{s:8.1}"))
                    .unwrap_or("       -".into());
                println!(
                    "{:<16} frame {:8.1} ms  shadows {shadow} ms  {:5.2}x",
                    r.technique, r.gpu_ms, r.ratio_to_first
                );
            }
        }
        None => println!("{}: no timestamp queries", ctx.summary),
    }
    Ok(())
}
