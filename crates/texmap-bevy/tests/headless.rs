//! texmap-bevy in Bevy, on lavapipe, under a virtual X server (`xvfb-run`):
//! the parallax demo's scripted runs. Without `xvfb-run` these tests print
//! one line and pass, unless TEXMAP_REQUIRE_GPU=1 (as in CI), where they
//! fail.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// target/<profile>/examples/parallax_demo, beside this test's deps/.
fn demo() -> PathBuf {
    let exe = std::env::current_exe().unwrap();
    let profile_dir = exe.parent().unwrap().parent().unwrap();
    profile_dir.join("examples").join("parallax_demo")
}

/// texmap's command line, for its own render of the scene file:
/// TEXMAP_BIN, else the main workspace's debug or release build.
fn texmap_bin() -> PathBuf {
    if let Some(p) = std::env::var_os("TEXMAP_BIN") {
        return p.into();
    }
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    for profile in ["debug", "release"] {
        let p = root.join("target").join(profile).join("texmap");
        if p.is_file() {
            return p;
        }
    }
    panic!("no texmap binary: build it (cargo build -p texmap-cli) or set TEXMAP_BIN");
}

/// Whether the window tests can run; panics where they must.
fn can_run() -> bool {
    let have = Command::new("xvfb-run").arg("--help").output().is_ok();
    if !have {
        if std::env::var("TEXMAP_REQUIRE_GPU").as_deref() == Ok("1") {
            panic!("xvfb-run is missing and TEXMAP_REQUIRE_GPU=1");
        }
        eprintln!("skipping: xvfb-run is not installed");
    }
    have
}

fn run_demo(args: &[&str]) -> Output {
    let out = Command::new("xvfb-run")
        .args(["-a", "-s", "-screen 0 1280x720x24"])
        .arg(demo())
        .args(args)
        .env("XDG_RUNTIME_DIR", std::env::temp_dir())
        .output()
        .expect("run xvfb-run");
    if !out.status.success() {
        panic!(
            "parallax_demo {args:?} failed ({}):\n{}",
            out.status,
            String::from_utf8_lossy(&out.stderr)
        );
    }
    out
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("texmap-bevy-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn bad_arguments_are_one_line_errors() {
    for args in [
        &["--method", "nope"][..],
        &["--size", "12"],
        &["--screenshot", "a.png"],
    ] {
        let out = Command::new(demo()).args(args).output().unwrap();
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: {err}");
        assert!(err.starts_with("parallax_demo: "), "{err}");
    }
}

/// Every method's pipelines compile (the demo exits non-zero on a pipeline
/// error: a texmap shader that no longer composes with Bevy's), and each
/// draws frames.
#[test]
fn every_method_draws_in_bevy() {
    if !can_run() {
        return;
    }
    let all = "bevy-relief,bevy-occlusion,cone,pom,relief,horizon,qdm,relief-curved";
    let out = run_demo(&[
        "--compare",
        all,
        "--rounds",
        "1",
        "--frames-per",
        "2",
        "--size",
        "320x180",
        "--still",
    ]);
    let table = String::from_utf8_lossy(&out.stdout);
    for m in all.split(',') {
        assert!(
            table.lines().any(|l| l.starts_with(&format!("{m} "))),
            "{m} missing from:\n{table}"
        );
    }
}

/// The demo's `--debug-uv` view of `method` in its still pose at 320×180,
/// with `extra` flags, saved at `png`.
fn uv_screenshot(method: &str, extra: &[&str], png: &Path) {
    let mut args = vec![
        "--method",
        method,
        "--still",
        "--debug-uv",
        "--frames",
        "3",
        "--size",
        "320x180",
        "--screenshot",
        png.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    run_demo(&args);
}

fn load(path: &Path) -> image::RgbaImage {
    image::open(path).unwrap().into_rgba8()
}

/// Share of pixels that show a UV offset of more than 0.004: the debug
/// view writes 0.5 + 10 × offset in linear red and green (blue 0.5), and
/// 0.5 is 188 in the sRGB image.
fn moved_share(img: &image::RgbaImage) -> f64 {
    let near = |v: u8, d: i32| (i32::from(v) - 188).abs() <= d;
    let moved = img
        .pixels()
        .filter(|p| near(p.0[2], 3) && !(near(p.0[0], 6) && near(p.0[1], 6)))
        .count();
    moved as f64 / f64::from(img.width() * img.height())
}

/// texmap's `cone` in Bevy moves the UVs as texmap's own renderer does on
/// the same scene file: both write the UV offset on the same geometry,
/// heights and camera, so the shading models, which differ, are not drawn.
/// Measured at 320×180: mean FLIP 0.0074, nearly all of it one-pixel
/// silhouettes (Bevy's infinite reverse-Z projection places vertices a
/// little otherwise). The bound, 0.009, sits below what texmap's own
/// `relief` (0.0100) and `pom` (0.0125) read against its `cone`: the
/// adapter must match texmap more closely than another technique does.
#[test]
fn cone_in_bevy_moves_uvs_as_texmap_does() {
    if !can_run() {
        return;
    }
    let dir = scratch("uv");
    let bevy_png = dir.join("bevy.png");
    let texmap_png = dir.join("texmap.png");
    uv_screenshot("cone", &[], &bevy_png);
    let scene =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/scenes/bevy-parallax.toml");
    let out = Command::new(texmap_bin())
        .args(["render", "--scene"])
        .arg(&scene)
        .args([
            "--surface",
            "cone",
            "--debug-view",
            "uv-offset",
            "--size",
            "320x180",
            "--out",
        ])
        .arg(&texmap_png)
        .env("XDG_RUNTIME_DIR", std::env::temp_dir())
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let (b, t) = (load(&bevy_png), load(&texmap_png));
    let (mb, mt) = (moved_share(&b), moved_share(&t));
    assert!(mt > 0.2, "texmap's render barely moves the UVs ({mt:.3})");
    assert!(
        (mb - mt).abs() < 0.05 * mt,
        "moved shares: Bevy {mb:.3}, texmap {mt:.3}"
    );
    let flip = texmap::reference::flip(&t, &b).unwrap();
    eprintln!(
        "cone UVs, Bevy against texmap: mean FLIP {:.4}, moved {mb:.3} and {mt:.3} of the pixels",
        flip.mean
    );
    let _ = flip.error_image.save(dir.join("flip.png"));
    assert!(
        flip.mean < 0.009,
        "mean FLIP {:.4} (images in {})",
        flip.mean,
        dir.display()
    );
}

/// The number of prepass pipelines (here the point light's shadow maps)
/// that run texmap's prepass shader and write the displaced depth, from
/// the demo's report on stderr.
fn displaced_prepasses(out: &Output) -> usize {
    let err = String::from_utf8_lossy(&out.stderr);
    let line = err
        .lines()
        .find(|l| l.contains("prepasses with displaced depth"))
        .unwrap_or_else(|| panic!("no pipeline report in:\n{err}"));
    let words: Vec<&str> = line.split_whitespace().collect();
    let at = words.iter().position(|w| *w == "prepasses").unwrap();
    words[at - 1].parse().unwrap()
}

/// With depth writes (the default) the shadow maps are drawn with texmap's
/// prepass shader, which marches from the light's view and writes the
/// displaced depth (the cubes' lit faces then shadow their own grooves
/// through Bevy's shadow maps); without them Bevy's own depth-only
/// pipeline draws the polygons. `pom`'s and `relief-curved`'s prepasses run
/// `relief` (`Technique::prepass_technique`).
#[test]
fn displaced_depth_reaches_bevys_shadow_maps() {
    if !can_run() {
        return;
    }
    let run = |method: &str, extra: &[&str]| {
        let mut args = vec![
            "--method", method, "--still", "--frames", "2", "--size", "160x90",
        ];
        args.extend_from_slice(extra);
        displaced_prepasses(&run_demo(&args))
    };
    for method in ["cone", "pom", "relief-curved"] {
        let with = run(method, &[]);
        assert!(
            with >= 1,
            "{method}: no shadow pipeline writes the displaced depth"
        );
    }
    assert_eq!(run("cone", &["--no-depth-write"]), 0);
}

/// Whether a pixel of the debug view shows no displaced surface: the
/// plane's and the bulb's flat grey (0.5, 188 in sRGB), or the clear colour.
fn unsurfaced(p: &image::Rgba<u8>) -> bool {
    let grey = p.0[..3].iter().all(|&v| (i32::from(v) - 188).abs() <= 3);
    grey || p.0[..3].iter().all(|&v| v < 60)
}

/// `relief-curved` on the demo's sphere drops the pixels whose rays leave
/// the relief, where `relief` on the same sphere draws them all: the
/// quadrics reach the shader and bend the rays (Oliveira & Policarpo
/// 2005). Measured at 320×180: 251 rim pixels gone around a sphere about
/// 42 pixels across (a ring of about 2 pixels, the 0.07 relief seen edge
/// on), none added.
#[test]
fn relief_curved_in_bevy_cuts_the_silhouette() {
    if !can_run() {
        return;
    }
    let dir = scratch("curved");
    let shot = |method: &str| {
        let png = dir.join(format!("{method}.png"));
        uv_screenshot(method, &["--sphere"], &png);
        load(&png)
    };
    let (curved, plain) = (shot("relief-curved"), shot("relief"));
    let pairs = || curved.pixels().zip(plain.pixels());
    let gone = pairs()
        .filter(|(c, p)| unsurfaced(c) && !unsurfaced(p))
        .count();
    let added = pairs()
        .filter(|(c, p)| !unsurfaced(c) && unsurfaced(p))
        .count();
    eprintln!("relief-curved against relief: {gone} pixels gone, {added} added");
    assert!(gone >= 120, "only {gone} silhouette pixels gone");
    assert!(added <= 5, "{added} pixels drawn outside relief's sphere");
}
