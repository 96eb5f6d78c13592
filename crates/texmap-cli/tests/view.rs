//! `texmap view` in a virtual X server (`xvfb-run`): scripted runs save a
//! screenshot of what a user sees, which is compared with `render`'s image
//! of the same settings. Without `xvfb-run` the window tests print one
//! "skipped" line, or fail where `CI` or `TEXMAP_REQUIRE_GPU=1` is set
//! (`.ci/run` installs it). Without a display the viewer exits with 2.

use std::path::Path;
use std::process::{Command, Output};
use texmap::scene::RgbaImage;

mod common;

use common::{xdg_runtime_dir, TempDir};

const BIN: &str = env!("CARGO_BIN_EXE_texmap");

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

fn run(mut cmd: Command) -> Output {
    cmd.env("XDG_RUNTIME_DIR", xdg_runtime_dir())
        .env_remove("RUST_LOG")
        .output()
        .expect("run")
}

/// `texmap args…` in a virtual X server; panics on a non-zero exit.
fn in_xvfb(args: &[&str]) -> Output {
    let mut cmd = Command::new("xvfb-run");
    cmd.args(["-a", "-s", "-screen 0 1024x768x24", BIN])
        .args(args);
    let out = run(cmd);
    assert!(
        out.status.success(),
        "texmap {}: {:?}\n{}",
        args.join(" "),
        out.status,
        text(&out.stderr)
    );
    out
}

fn texmap(args: &[&str]) -> Output {
    let mut cmd = Command::new(BIN);
    cmd.args(args);
    let out = run(cmd);
    assert!(
        out.status.success(),
        "texmap {}: {}",
        args.join(" "),
        text(&out.stderr)
    );
    out
}

fn load(p: &Path) -> RgbaImage {
    texmap::image_io::load_rgba(p).unwrap_or_else(|e| panic!("{e}"))
}

fn crop(img: &RgbaImage, x: u32, y: u32, w: u32, h: u32) -> RgbaImage {
    image::imageops::crop_imm(img, x, y, w, h).to_image()
}

/// The split screen's halves of a W×H image at the default divider (the
/// middle), 4 pixels clear of it on each side.
fn left(img: &RgbaImage) -> RgbaImage {
    crop(img, 0, 0, W / 2 - 4, H)
}

fn right(img: &RgbaImage) -> RgbaImage {
    crop(img, W / 2 + 4, 0, W - W / 2 - 4, H)
}

fn flip(a: &RgbaImage, b: &RgbaImage) -> f32 {
    texmap::reference::flip(a, b).unwrap().mean
}

/// Mean absolute difference of the RGB channels, 0–255.
fn mean_abs_diff(a: &RgbaImage, b: &RgbaImage) -> f64 {
    assert_eq!(a.dimensions(), b.dimensions());
    let sum: u64 = a
        .pixels()
        .zip(b.pixels())
        .map(|(p, q)| (0..3).map(|c| p[c].abs_diff(q[c]) as u64).sum::<u64>())
        .sum();
    sum as f64 / (a.width() * a.height() * 3) as f64
}

/// Whether the window tests can run: `xvfb-run` is installed and an
/// adapter opens (else one "skipped" line, or a failure in CI).
fn have_window(what: &str) -> bool {
    let xvfb = Command::new("xvfb-run").arg("--help").output().is_ok();
    if !xvfb {
        texmap::gpu::require::no_adapter(what, "xvfb-run is not installed");
        return false;
    }
    let info = run({
        let mut c = Command::new(BIN);
        c.arg("info");
        c
    });
    if info.status.code() == Some(2) {
        texmap::gpu::require::no_adapter(what, "texmap info exits with 2");
        return false;
    }
    true
}

const W: u32 = 320;
const H: u32 = 240;

#[test]
fn view_without_a_display_exits_2_with_one_line() {
    let d = TempDir::new("nodisplay");
    let shot = d.path("shot.png");
    let mut cmd = Command::new(BIN);
    cmd.args(["view", "--scene", "wall", "--screenshot"])
        .arg(&shot)
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY");
    let out = run(cmd);
    assert_eq!(out.status.code(), Some(2), "{}", text(&out.stderr));
    let err = text(&out.stderr);
    let lines: Vec<&str> = err
        .lines()
        .filter(|l| !l.contains("XDG_RUNTIME_DIR") && !l.starts_with("MESA"))
        .collect();
    assert_eq!(lines.len(), 1, "{err}");
    assert!(lines[0].starts_with("error: no display"), "{err}");
    assert!(
        lines[0].contains("render") && lines[0].contains("gallery"),
        "{err}"
    );
    assert!(!err.contains("panicked"));
    assert!(!shot.exists());
}

/// The 3D view matches `render`'s image (FLIP ≤ 0.05); each panel shows up
/// over its region; the split screen draws each technique on its side.
#[test]
fn view_screenshots_match_render_and_show_the_ui() {
    if !have_window("view_screenshots_match_render_and_show_the_ui") {
        return;
    }
    let d = TempDir::new("shots");
    let size = format!("{W}x{H}");
    let common = |surface: &str| -> Vec<String> {
        [
            "--scene",
            "shapes",
            "--size",
            &size,
            "--surface",
            surface,
            "--shadow",
            "pcf",
            "--shadow-res",
            "1024",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect()
    };
    let render = |surface: &str, name: &str| -> RgbaImage {
        let out = d.path(name);
        let mut a = vec!["render".to_string()];
        a.extend(common(surface));
        a.extend(["--msaa", "1", "--out"].map(String::from));
        a.push(out.to_string_lossy().into());
        texmap(&a.iter().map(String::as_str).collect::<Vec<_>>());
        load(&out)
    };
    let view = |surface: &str, extra: &[&str], name: &str| -> RgbaImage {
        let out = d.path(name);
        let mut a = vec!["view".to_string()];
        a.extend(common(surface));
        a.extend(extra.iter().map(|s| s.to_string()));
        a.extend(["--frames", "3", "--screenshot"].map(String::from));
        a.push(out.to_string_lossy().into());
        let o = in_xvfb(&a.iter().map(String::as_str).collect::<Vec<_>>());
        assert!(
            text(&o.stderr).contains("view: 3 frames"),
            "{}",
            text(&o.stderr)
        );
        let img = load(&out);
        assert_eq!(img.dimensions(), (W, H), "the window's size");
        img
    };

    let pom = render("pom", "render-pom.png");
    let flat = render("flat", "render-flat.png");
    assert!(
        mean_abs_diff(&pom, &flat) > 1.0,
        "pom and flat must differ on shapes"
    );

    // The bare 3D view is render's image.
    let bare = view("pom", &["--panel", "none", "--no-overlay"], "bare.png");
    let f = flip(&bare, &pom);
    assert!(f <= 0.05, "bare view against render: FLIP {f:.4}");

    // Panels: their region differs from the bare view; the rest of the
    // 3D view (right of the panel, below the overlay and its shadow, which
    // reach y = 100) is still render's.
    let surface = view("pom", &["--panel", "surface"], "surface.png");
    let shadow = view("pom", &["--panel", "shadow"], "shadow.png");
    let panel = |img: &RgbaImage| crop(img, 0, 0, 200, H);
    for (name, img) in [("surface", &surface), ("shadow", &shadow)] {
        let d = mean_abs_diff(&panel(img), &panel(&bare));
        assert!(d > 8.0, "{name} panel not drawn: {d:.2}");
        let rest = |i: &RgbaImage| crop(i, 280, 100, W - 280, H - 100);
        let f = flip(&rest(img), &rest(&pom));
        assert!(f <= 0.05, "{name}: 3D view beside the panel: FLIP {f:.4}");
    }
    assert!(
        mean_abs_diff(&panel(&surface), &panel(&shadow)) > 2.0,
        "the surface and shadow panels look the same"
    );
    let overlay = mean_abs_diff(
        &crop(&surface, W - 100, 0, 100, 30),
        &crop(&pom, W - 100, 0, 100, 30),
    );
    assert!(overlay > 8.0, "no timings overlay: {overlay:.2}");

    // Split screen: pom on the left, flat on the right, a divider between.
    let split = view(
        "pom",
        &["--panel", "none", "--no-overlay", "--compare", "pom,flat"],
        "compare.png",
    );
    let (fl, fr) = (
        flip(&left(&split), &left(&pom)),
        flip(&right(&split), &right(&flat)),
    );
    assert!(
        fl <= 0.05 && fr <= 0.05,
        "compare halves against render: {fl:.4}, {fr:.4}"
    );
    let differ = mean_abs_diff(&right(&split), &right(&pom));
    assert!(
        differ > 1.0,
        "the right half shows pom, not flat: {differ:.2}"
    );
}

/// The live UV error in a scripted run: on `shapes`, pom's UVs lie within
/// a fraction of a texel of the displaced geometry's, flat's tens of
/// texels away; on a scene without a reference the line says so.
#[test]
fn live_uv_error_scores_the_view() {
    if !have_window("live_uv_error_scores_the_view") {
        return;
    }
    let d = TempDir::new("live-uv");
    let mean = |scene: &str, surface: &str| -> Option<f64> {
        let shot = d.path(&format!("{scene}-{surface}.png"));
        let shot = shot.to_string_lossy();
        let o = in_xvfb(&[
            "view",
            "--scene",
            scene,
            "--surface",
            surface,
            "--size",
            "320x240",
            "--live-uv-error",
            "--panel",
            "none",
            "--frames",
            "2",
            "--screenshot",
            &shot,
        ]);
        let err = text(&o.stderr);
        let line = err
            .lines()
            .find(|l| l.contains("UV"))
            .unwrap_or_else(|| panic!("no live UV line:\n{err}"));
        println!("{scene} {surface}: {line}");
        let m = line.split("mean ").nth(1)?;
        Some(m.split(',').next()?.trim().parse().expect("a number"))
    };
    let pom = mean("shapes", "pom").expect("shapes has a reference");
    let flat = mean("shapes", "flat").expect("shapes has a reference");
    assert!(pom < 0.5 && flat > 5.0, "pom {pom}, flat {flat} texels");
    assert_eq!(mean("city", "pom"), None, "city has no displaced reference");
}

/// `--versus-render` times `render`'s loop beside the viewer, round by
/// round, and splits both into phases that account for their frames.
#[test]
fn versus_render_reports_the_ratio_and_the_phases() {
    if !have_window("versus_render_reports_the_ratio_and_the_phases") {
        return;
    }
    let d = TempDir::new("versus");
    let shot = d.path("shot.png");
    let o = in_xvfb(&[
        "view",
        "--scene",
        "wall",
        "--surface",
        "pom",
        "--shadow",
        "pcf",
        "--size",
        "320x240",
        "--panel",
        "none",
        "--frames",
        "6",
        "--versus-render",
        "--screenshot",
        &shot.to_string_lossy(),
    ]);
    let err = text(&o.stderr);
    let find = |what: &str| {
        err.lines()
            .find(|l| l.contains(what))
            .unwrap_or_else(|| panic!("no line with {what:?}:\n{err}"))
    };
    // The number after `key` in `line`.
    let number = |line: &str, key: &str| -> f64 {
        let rest = line
            .split(key)
            .nth(1)
            .unwrap_or_else(|| panic!("{key:?} in {line}"));
        let n: String = rest
            .trim_start()
            .chars()
            .take_while(|c| c.is_ascii_digit() || matches!(c, '.' | '-' | '+'))
            .collect();
        n.parse().unwrap_or_else(|_| panic!("{key:?} in {line}"))
    };
    let ratio_line = find("frame rate over render's loop");
    assert!(ratio_line.contains("4 rounds"), "{ratio_line}");
    let ratio = number(ratio_line, "side by side:");
    assert!(ratio > 0.2 && ratio < 5.0, "{ratio_line}");

    let phases = find("= lead");
    let (view, render) = phases.split_once("; render").expect("two halves");
    let parts = ["lead", "+ GPU", "+ present", "+ other"].map(|k| number(view, k));
    let view_ms = number(view, "view: view");
    assert!(parts[..3].iter().all(|&p| p > 0.0), "{phases}");
    let sum: f64 = parts.iter().sum();
    assert!((sum - view_ms).abs() < 0.25 * view_ms, "{phases}");
    let render_parts = ["encode", "+ GPU", "+ readback"].map(|k| number(render, k));
    assert!(render_parts.iter().all(|&p| p > 0.0), "{phases}");
    let render_ms = number(&format!("render{render}"), "render");
    let sum: f64 = render_parts.iter().sum();
    assert!((sum - render_ms).abs() < 0.25 * render_ms, "{phases}");
    find("viewer minus render per round");
    assert!(shot.exists());
}

/// Resized, the window draws at its new size; minimised as an X11 window
/// manager does it (unmapped and marked `_NET_WM_STATE_HIDDEN`, with no
/// event for either), it stops drawing and uses no CPU; restored, it draws
/// again and finishes its frames.
#[test]
fn view_follows_resize_and_rests_while_minimised() {
    let what = "view_follows_resize_and_rests_while_minimised";
    if !have_window(what) {
        return;
    }
    let tools = ["xdotool", "xprop"].map(|t| Command::new(t).arg("-version").output().is_ok());
    if tools.contains(&false) {
        texmap::gpu::require::no_adapter(what, "xdotool or xprop (x11-utils) is not installed");
        return;
    }
    let d = TempDir::new("resize");
    let shot = d.path("shot.png");
    let script = format!(
        r#"
"$0" view --scene wall --surface normal --shadow pcf --size 320x240 --panel none \
    --frames 600 --screenshot "{shot}" &
pid=$!
ticks() {{ awk '{{print $14 + $15}}' /proc/$pid/stat; }}
wid=$(xdotool search --sync --onlyvisible --name "texmap view" | head -1)
xdotool windowsize "$wid" 400 300
sleep 0.5
a=$(ticks); sleep 1; b=$(ticks)
xprop -id "$wid" -f _NET_WM_STATE 32a -set _NET_WM_STATE _NET_WM_STATE_HIDDEN
xdotool windowunmap "$wid"
sleep 0.5
c=$(ticks); sleep 1.5; e=$(ticks)
xprop -id "$wid" -remove _NET_WM_STATE
xdotool windowmap "$wid"
echo "ticks shown $((b - a)) hidden $((e - c))"
wait $pid
"#,
        shot = shot.display()
    );
    let mut cmd = Command::new("xvfb-run");
    cmd.args([
        "-a",
        "-s",
        "-screen 0 1024x768x24",
        "sh",
        "-c",
        &script,
        BIN,
    ]);
    let out = run(cmd);
    let (stdout, stderr) = (text(&out.stdout), text(&out.stderr));
    assert!(out.status.success(), "{:?}\n{stdout}\n{stderr}", out.status);
    let line = stdout
        .lines()
        .find(|l| l.starts_with("ticks"))
        .unwrap_or_else(|| panic!("no ticks line:\n{stdout}\n{stderr}"));
    println!("{line}");
    let n: Vec<u64> = line
        .split_whitespace()
        .filter_map(|w| w.parse().ok())
        .collect();
    let [shown, hidden] = n[..] else {
        panic!("{line}")
    };
    // Clock ticks (1/100 s): drawing uses most of a core, resting none.
    assert!(shown >= 20, "shown for 1 s it drew on {shown} ticks");
    assert!(hidden <= 10, "minimised for 1.5 s it used {hidden} ticks");
    assert_eq!(load(&shot).dimensions(), (400, 300), "{stderr}");
}

/// A lost device (here destroyed before frame 3 through the viewer's test
/// hook) is replaced: a new device and surface, the scene uploaded again,
/// the same view drawn (FLIP ≤ 0.05 against `render`), the run finished.
#[test]
fn view_opens_a_new_device_when_the_old_one_is_lost() {
    if !have_window("view_opens_a_new_device_when_the_old_one_is_lost") {
        return;
    }
    let d = TempDir::new("lost");
    let (shot, reference) = (d.path("view.png"), d.path("render.png"));
    let common = [
        "--scene",
        "shapes",
        "--size",
        "320x240",
        "--surface",
        "pom",
        "--shadow",
        "pcf",
    ];
    let mut args = vec!["view"];
    args.extend(common);
    args.extend([
        "--panel",
        "none",
        "--no-overlay",
        "--frames",
        "6",
        "--screenshot",
    ]);
    let shot_arg = shot.to_string_lossy();
    args.push(&shot_arg);
    let mut cmd = Command::new("xvfb-run");
    cmd.args(["-a", "-s", "-screen 0 1024x768x24", BIN])
        .args(&args)
        .env("TEXMAP_VIEW_LOSE_DEVICE_AT", "3");
    let out = run(cmd);
    let err = text(&out.stderr);
    assert!(out.status.success(), "{:?}\n{err}", out.status);
    assert!(err.contains("device was lost; opened a new one"), "{err}");
    assert!(err.contains("view: 6 frames"), "{err}");

    let mut args = vec!["render"];
    args.extend(common);
    let ref_arg = reference.to_string_lossy();
    args.extend(["--msaa", "1", "--out", &ref_arg]);
    texmap(&args);
    // Below the notice that says so (top right).
    let below = |p: &Path| crop(&load(p), 0, 40, 320, 200);
    let f = flip(&below(&shot), &below(&reference));
    assert!(
        f <= 0.05,
        "the view after the new device against render: FLIP {f:.4}"
    );
}

/// `--bare-screenshot` saves the 3D view without the UI at `--bare-size`,
/// as the panel's button does: in compare mode both halves, joined at the
/// divider, each `render`'s image of its technique (FLIP ≤ 0.05).
#[test]
fn bare_screenshot_joins_the_halves_of_the_split_screen() {
    if !have_window("bare_screenshot_joins_the_halves_of_the_split_screen") {
        return;
    }
    let d = TempDir::new("bare");
    let (window, bare) = (d.path("window.png"), d.path("bare.png"));
    let common = [
        "--scene",
        "shapes",
        "--size",
        "400x300",
        "--shadow",
        "pcf",
        "--shadow-res",
        "1024",
    ];
    let (window_arg, bare_arg) = (window.to_string_lossy(), bare.to_string_lossy());
    let mut args = vec!["view", "--surface", "pom", "--compare", "pom,flat"];
    args.extend(common);
    args.extend(["--frames", "2", "--screenshot", &window_arg]);
    args.extend(["--bare-screenshot", &bare_arg, "--bare-size", "320x240"]);
    let o = in_xvfb(&args);
    assert!(text(&o.stderr).contains("bare.png"), "{}", text(&o.stderr));
    let bare = load(&bare);
    assert_eq!(bare.dimensions(), (W, H), "--bare-size, not the window's");

    let render = |surface: &str| {
        let out = d.path(&format!("render-{surface}.png"));
        let out_arg = out.to_string_lossy();
        let mut args = vec!["render", "--surface", surface, "--size", "320x240"];
        args.extend(&common[..2]);
        args.extend(&common[4..]);
        args.extend(["--msaa", "1", "--out", &out_arg]);
        texmap(&args);
        load(&out)
    };
    let (pom, flat) = (render("pom"), render("flat"));
    let (fl, fr) = (
        flip(&left(&bare), &left(&pom)),
        flip(&right(&bare), &right(&flat)),
    );
    assert!(
        fl <= 0.05 && fr <= 0.05,
        "left against pom {fl:.4}, right against flat {fr:.4}"
    );
    assert!(
        mean_abs_diff(&right(&bare), &right(&pom)) > 1.0,
        "the right half is flat's, not pom's"
    );
}
