//! The `texmap` binary on bad input and on good input.
//!
//! Bad input: a non-zero exit code, exactly one line on stderr starting with
//! `error: ` (lines that the system's graphics stack prints are ignored, see
//! [`graphics_stack_noise`]), no "panicked", and the output untouched: no
//! file is created where none was, and an existing output file keeps its
//! bytes. Every bad case fails before a GPU is opened, so these run anywhere.
//!
//! Good input: `render`, `info --json`, `eval` and `gallery` need an
//! adapter; where `texmap info` exits with 2 (no adapter) they print one
//! "skipped" line and pass, or fail where `CI` or `TEXMAP_REQUIRE_GPU=1` is
//! set. `bake normal` runs on the CPU and always runs.
//!
//! Every run gets `XDG_RUNTIME_DIR` set to a private temporary directory:
//! without it Mesa's Vulkan/EGL loader prints
//! `error: XDG_RUNTIME_DIR is invalid or not set in the environment.` on
//! stderr, which would look like a second error line.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::OnceLock;
use texmap::scene::{HeightMap, RgbaImage};

mod common;

use common::{xdg_runtime_dir, TempDir};

const BIN: &str = env!("CARGO_BIN_EXE_texmap");

/// The bytes an existing output file holds before a failing run.
const SENTINEL: &[u8] = b"a good output file from an earlier run";

/// Runs `texmap args…` in `dir`.
fn texmap(dir: &Path, args: &[&str]) -> Output {
    Command::new(BIN)
        .args(args)
        .current_dir(dir)
        .env("XDG_RUNTIME_DIR", xdg_runtime_dir())
        .env_remove("RUST_LOG")
        .env_remove("RUST_BACKTRACE")
        .output()
        .expect("run texmap")
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

/// Lines the system's graphics stack (Mesa's loaders, the Vulkan loader)
/// may print on stderr by itself; none comes from texmap.
fn graphics_stack_noise(line: &str) -> bool {
    line.contains("XDG_RUNTIME_DIR")
        || line.starts_with("MESA")
        || line.starts_with("WARNING: lavapipe")
        || line.starts_with("libEGL")
        || line.starts_with("ZINK")
}

/// Every regular file and directory under `dir`, with the bytes of the files.
fn snapshot(dir: &Path) -> BTreeMap<PathBuf, Option<Vec<u8>>> {
    let mut out = BTreeMap::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            let rel = p.strip_prefix(dir).unwrap().to_path_buf();
            if p.is_dir() {
                out.insert(rel, None);
                stack.push(p);
            } else {
                out.insert(rel, Some(std::fs::read(&p).unwrap()));
            }
        }
    }
    out
}

/// Checks a failed run: exit code, one `error: ` line containing every one
/// of `needles`, no panic. Returns the error line.
fn assert_error(what: &str, out: &Output, code: i32, needles: &[&str]) -> String {
    let stderr = text(&out.stderr);
    assert!(!stderr.contains("panicked"), "{what}: panicked:\n{stderr}");
    assert_eq!(
        out.status.code(),
        Some(code),
        "{what}: exit code; stderr:\n{stderr}"
    );
    let lines: Vec<&str> = stderr
        .lines()
        .filter(|l| !graphics_stack_noise(l))
        .collect();
    assert_eq!(
        lines.len(),
        1,
        "{what}: want exactly one line on stderr, got:\n{stderr}"
    );
    let line = lines[0];
    assert!(line.starts_with("error: "), "{what}: {line}");
    assert!(line.len() > "error: ".len() + 5, "{what}: {line}");
    for n in needles {
        assert!(line.contains(n), "{what}: {line:?} lacks {n:?}");
    }
    assert!(
        text(&out.stdout).trim().is_empty(),
        "{what}: stdout not empty: {}",
        text(&out.stdout)
    );
    line.to_string()
}

/// A failing invocation: its arguments, its exit code and the words its
/// error line must hold.
struct Case<'a> {
    what: &'a str,
    args: Vec<String>,
    code: i32,
    needles: &'a [&'a str],
}

/// Runs a failing case twice in a fresh directory holding the case's
/// inputs (written by `setup`): once with no file at the output path `out`,
/// once with a sentinel there. Both times the directory must be exactly as
/// it was: nothing created, nothing changed, no temporary file left.
/// [`check_case`] for each (what, args, exit code, needles).
fn check_cases(
    cases: Vec<(&str, Vec<String>, i32, &[&str])>,
    out: Option<&str>,
    setup: &dyn Fn(&Path),
) {
    for (what, args, code, needles) in cases {
        check_case(
            &Case {
                what,
                args,
                code,
                needles,
            },
            out,
            setup,
        );
    }
}

fn check_case(c: &Case, out: Option<&str>, setup: &dyn Fn(&Path)) -> String {
    let mut line = String::new();
    for with_existing in [false, true] {
        let dir = TempDir::new("case");
        setup(&dir.0);
        if let (true, Some(out)) = (with_existing, out) {
            let p = dir.path(out);
            if p.parent().is_some_and(|p| p.is_dir()) && !p.exists() {
                std::fs::write(&p, SENTINEL).unwrap();
            }
        }
        let before = snapshot(&dir.0);
        let args: Vec<&str> = c.args.iter().map(|s| s.as_str()).collect();
        let o = texmap(&dir.0, &args);
        let what = format!("{} (existing output: {with_existing})", c.what);
        line = assert_error(&what, &o, c.code, c.needles);
        let after = snapshot(&dir.0);
        assert_eq!(
            before.keys().collect::<Vec<_>>(),
            after.keys().collect::<Vec<_>>(),
            "{what}: files created or removed"
        );
        assert!(before == after, "{what}: a file changed");
    }
    line
}

fn args(s: &[&str]) -> Vec<String> {
    s.iter().map(|s| s.to_string()).collect()
}

// ---------------------------------------------------------------------------
// Inputs.

/// A PNG of a small RGBA image.
fn png_bytes() -> Vec<u8> {
    let d = TempDir::new("png");
    let p = d.path("x.png");
    let (w, h) = (32u32, 24u32);
    let raw: Vec<u8> = (0..w * h)
        .flat_map(|i| [(i % w * 8) as u8, (i / w * 10) as u8, 77, 255])
        .collect();
    let img = RgbaImage::from_raw(w, h, raw).unwrap();
    texmap::image_io::save_png_atomic(&p, &img).unwrap();
    std::fs::read(&p).unwrap()
}

/// A 16-bit grey height PNG: a bump in the middle of a 48x32 map.
fn write_height_png(path: &Path) -> HeightMap {
    let h = HeightMap::from_fn(48, 32, |u, v| {
        let d2 = (u - 0.5).powi(2) + (v - 0.5).powi(2);
        (1.0 - d2 * 8.0).max(0.0)
    });
    texmap::image_io::save_height_map_png_atomic(path, &h).unwrap();
    h
}

/// An uncompressed scanline OpenEXR file with float channels B, G and R all
/// set to `f(x, y)` (written by hand: this crate does not depend on `image`).
fn exr_bytes(w: u32, h: u32, f: impl Fn(u32, u32) -> f32) -> Vec<u8> {
    fn attr(out: &mut Vec<u8>, name: &str, ty: &str, value: &[u8]) {
        out.extend_from_slice(name.as_bytes());
        out.push(0);
        out.extend_from_slice(ty.as_bytes());
        out.push(0);
        out.extend_from_slice(&(value.len() as i32).to_le_bytes());
        out.extend_from_slice(value);
    }
    let channels = ["B", "G", "R"];
    let mut out = vec![0x76, 0x2f, 0x31, 0x01, 2, 0, 0, 0];
    let mut chlist = Vec::new();
    for c in channels {
        chlist.extend_from_slice(c.as_bytes());
        chlist.push(0);
        chlist.extend_from_slice(&2i32.to_le_bytes()); // FLOAT
        chlist.extend_from_slice(&[0, 0, 0, 0]); // pLinear, reserved
        chlist.extend_from_slice(&1i32.to_le_bytes());
        chlist.extend_from_slice(&1i32.to_le_bytes());
    }
    chlist.push(0);
    attr(&mut out, "channels", "chlist", &chlist);
    attr(&mut out, "compression", "compression", &[0]);
    let window: Vec<u8> = [0i32, 0, w as i32 - 1, h as i32 - 1]
        .iter()
        .flat_map(|v| v.to_le_bytes())
        .collect();
    attr(&mut out, "dataWindow", "box2i", &window);
    attr(&mut out, "displayWindow", "box2i", &window);
    attr(&mut out, "lineOrder", "lineOrder", &[0]);
    attr(&mut out, "pixelAspectRatio", "float", &1f32.to_le_bytes());
    attr(&mut out, "screenWindowCenter", "v2f", &[0; 8]);
    attr(&mut out, "screenWindowWidth", "float", &1f32.to_le_bytes());
    out.push(0);
    let row_bytes = (w as usize) * 4 * channels.len();
    let table_start = out.len();
    let first_block = table_start + 8 * h as usize;
    for y in 0..h as usize {
        let at = first_block + y * (8 + row_bytes);
        out.extend_from_slice(&(at as u64).to_le_bytes());
    }
    for y in 0..h {
        out.extend_from_slice(&(y as i32).to_le_bytes());
        out.extend_from_slice(&(row_bytes as i32).to_le_bytes());
        for _ in channels {
            for x in 0..w {
                out.extend_from_slice(&f(x, y).to_le_bytes());
            }
        }
    }
    out
}

/// A one-triangle glTF: `tri.gltf` with its buffer in `tri.bin` (36 bytes of
/// positions, then three u16 indices). `edit` may change the JSON.
fn write_gltf(dir: &Path, indices: [u16; 3], edit: impl FnOnce(&mut serde_json::Value)) {
    let mut bin = Vec::new();
    for v in [0f32, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0] {
        bin.extend_from_slice(&v.to_le_bytes());
    }
    for i in indices {
        bin.extend_from_slice(&i.to_le_bytes());
    }
    bin.extend_from_slice(&[0, 0]);
    std::fs::write(dir.join("tri.bin"), &bin).unwrap();
    let mut doc = serde_json::json!({
        "asset": {"version": "2.0"},
        "buffers": [{"uri": "tri.bin", "byteLength": bin.len()}],
        "bufferViews": [
            {"buffer": 0, "byteOffset": 0, "byteLength": 36},
            {"buffer": 0, "byteOffset": 36, "byteLength": 6}
        ],
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
             "min": [0.0, 0.0, 0.0], "max": [1.0, 1.0, 0.0]},
            {"bufferView": 1, "componentType": 5123, "count": 3, "type": "SCALAR"}
        ],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
        "nodes": [{"mesh": 0}],
        "scenes": [{"nodes": [0]}],
        "scene": 0
    });
    edit(&mut doc);
    std::fs::write(
        dir.join("tri.gltf"),
        serde_json::to_vec_pretty(&doc).unwrap(),
    )
    .unwrap();
}

fn no_setup(_: &Path) {}

// ---------------------------------------------------------------------------
// Bad input: render.

/// `render` with `extra` flags, and defaults for the flags it does not give
/// (`--scene wall --surface bump --size 32x32 --out out.png`).
fn render_args(extra: &[&str]) -> Vec<String> {
    let mut a = args(&["render"]);
    for (flag, value) in [
        ("--scene", "wall"),
        ("--surface", "bump"),
        ("--size", "32x32"),
        ("--out", "out.png"),
    ] {
        if !extra
            .iter()
            .any(|e| e == &flag || e.starts_with(&format!("{flag}=")))
        {
            a.extend(args(&[flag, value]));
        }
    }
    a.extend(args(extra));
    a
}

#[test]
fn render_bad_input() {
    let cases: Vec<(&str, Vec<&str>, i32, &[&str])> = vec![
        (
            "missing scene file",
            vec!["--scene", "missing.gltf"],
            1,
            &["missing.gltf", "No such file"],
        ),
        (
            "missing .glb",
            vec!["--scene", "missing.glb"],
            1,
            &["missing.glb"],
        ),
        (
            "unknown scene name",
            vec!["--scene", "nosuch"],
            1,
            &[
                "unknown scene 'nosuch'",
                "wall",
                ".toml scene file",
                ".gltf/.glb",
            ],
        ),
        (
            "missing scene file (.toml)",
            vec!["--scene", "missing.toml"],
            1,
            &["missing.toml", "No such file"],
        ),
        (
            "--depth-map without --height",
            vec!["--depth-map"],
            1,
            &["--depth-map needs --height"],
        ),
        (
            "missing height map",
            vec!["--height", "missing.png"],
            1,
            &["missing.png", "No such file"],
        ),
        (
            "missing normal map",
            vec!["--normal-map", "missing.png"],
            1,
            &["missing.png", "No such file"],
        ),
        (
            "garbage colour map",
            vec!["--base-color", "garbage.png"],
            1,
            &["garbage.png", "Invalid PNG signature"],
        ),
        (
            "height map is a directory",
            vec!["--height", "sub", "--surface", "pom"],
            1,
            &["sub", "directory"],
        ),
        (
            "shadow resolution 0",
            vec!["--shadow-res", "0"],
            1,
            &["invalid shadow resolution: 0 must be in 16..=16384"],
        ),
        (
            "shadow resolution under the least side",
            vec!["--shadow-res", "15", "--shadow", "pcf"],
            1,
            &["invalid shadow resolution: 15 must be in 16..=16384"],
        ),
        (
            "shadow resolution too large with a shadow",
            vec!["--shadow-res", "20000", "--shadow", "basic"],
            1,
            &["invalid shadow resolution: 20000"],
        ),
        (
            "unknown technique",
            vec!["--surface", "shiny"],
            1,
            &["'shiny' is not one of", "bump"],
        ),
        ("unknown shadow", vec!["--shadow", "soft"], 1, &["'soft'"]),
        (
            "size 0x10",
            vec!["--size", "0x10"],
            2,
            &["--size", "at least 1"],
        ),
        (
            "size abc",
            vec!["--size", "abc"],
            2,
            &["--size", "'abc' is not WxH"],
        ),
        (
            "size 10x",
            vec!["--size", "10x"],
            2,
            &["--size", "'10x' is not WxH"],
        ),
        (
            "size huge",
            vec!["--size", "100000x10"],
            2,
            &["--size", "16384"],
        ),
        (
            "camera eye == target",
            vec!["--camera", "1,2,3:1,2,3"],
            2,
            &["--camera", "must differ"],
        ),
        (
            "camera format",
            vec!["--camera", "1,2,3"],
            2,
            &["--camera", "EX,EY,EZ:TX,TY,TZ"],
        ),
        (
            "camera not numbers",
            vec!["--camera", "a,b,c:0,0,0"],
            2,
            &["--camera"],
        ),
        (
            "camera negative eye and NaN target",
            vec!["--camera", "-1,2,3:NaN,0,0"],
            2,
            &["--camera", "finite"],
        ),
        (
            "zero light",
            vec!["--light", "0,0,0"],
            2,
            &["--light", "must not be zero"],
        ),
        (
            "light with two components",
            vec!["--light", "-1,-1"],
            2,
            &["--light", "X,Y,Z"],
        ),
        (
            "negative scale",
            vec!["--scale", "-1"],
            2,
            &["--scale", "'-1'", ">= 0"],
        ),
        (
            "negative scale with =",
            vec!["--scale=-0.5"],
            2,
            &["--scale", ">= 0"],
        ),
        ("infinite scale", vec!["--scale", "inf"], 2, &["--scale"]),
        ("msaa 3", vec!["--msaa", "3"], 1, &["msaa", "3", "1 or 4"]),
        ("msaa negative", vec!["--msaa", "-4"], 2, &["--msaa"]),
        (
            "sun elevation",
            vec!["--sun", "95,0"],
            2,
            &["--sun", "[0, 90]"],
        ),
        (
            "unknown backend",
            vec!["--backend", "metal"],
            2,
            &["--backend"],
        ),
        ("unknown flag", vec!["--fast"], 2, &["--fast"]),
        (
            "output dir missing",
            vec!["--out", "no-such-dir/out.png"],
            1,
            &["no-such-dir", "does not exist"],
        ),
        ("empty out path", vec!["--out", ""], 2, &["--out"]),
        (
            "spot light aimed at itself",
            vec!["--spot-light", "1,2,3:1,2,3:30"],
            2,
            &["--spot-light", "position and target must differ"],
        ),
        (
            "spot cone too wide",
            vec!["--spot-light", "0,5,0:0,0,0:120"],
            2,
            &["--spot-light", "(0, 90] degrees"],
        ),
        (
            "point light with a zero range",
            vec!["--point-light", "0,5,0:0"],
            2,
            &["--point-light", "range must be"],
        ),
        (
            "point light and sun together",
            vec!["--point-light", "0,5,0", "--light", "0,-1,0"],
            2,
            &["--point-light", "cannot be used with"],
        ),
        (
            "pssm with a point light",
            vec!["--point-light", "0,5,0", "--shadow", "pssm"],
            1,
            &["unsupported", "pssm with a point or spot light"],
        ),
        (
            "lispsm with a spot light",
            vec!["--spot-light", "0,5,0:0,0,-5:30", "--shadow", "lispsm"],
            1,
            &["unsupported", "lispsm with a point or spot light"],
        ),
        (
            "stabilised lispsm",
            vec!["--shadow", "pssm+lispsm", "--stabilize"],
            1,
            &["stabilize", "pssm+lispsm warps its maps"],
        ),
        (
            "bad vsm anisotropy",
            vec!["--shadow", "vsm", "--vsm-anisotropy", "3"],
            1,
            &["3 is not 1, 2, 4, 8 or 16"],
        ),
        (
            "split blend too wide",
            vec!["--shadow", "pssm", "--split-blend", "0.7"],
            1,
            &["0.7 is not in [0, 0.5]"],
        ),
        (
            "bad vsm blur",
            vec!["--shadow", "vsm", "--vsm-blur", "4"],
            1,
            &["4 is not 1, 3, 5, 7 or 9"],
        ),
        (
            "bad moment precision",
            vec!["--shadow", "vsm", "--moments", "f8"],
            1,
            &["'f8' is not auto, f32 or f16"],
        ),
        (
            "out path is a directory",
            vec!["--out", "sub"],
            1,
            &["sub", "is a directory"],
        ),
    ];
    for (what, extra, code, needles) in cases {
        let c = Case {
            what,
            args: render_args(&extra),
            code,
            needles,
        };
        check_case(&c, Some("out.png"), &|d: &Path| {
            std::fs::create_dir(d.join("sub")).unwrap();
            std::fs::write(d.join("garbage.png"), b"not an image").unwrap();
        });
    }
}

/// Scene files with one bad field each, written into the case's directory
/// as `bad.toml` (with a `good.png` beside it).
#[test]
fn render_bad_scene_files() {
    let cube = "[[object]]\nmesh = \"cube\"\n";
    let cases: Vec<(&str, String, &[&str])> = vec![
        (
            "TOML syntax",
            "[camera\neye = [1, 2, 3]\n".into(),
            &["bad.toml: line 1, column"],
        ),
        (
            "unknown field",
            format!("{cube}colour = [1, 0, 0]\n"),
            &["bad.toml: line 3", "unknown field `colour`"],
        ),
        (
            "undefined material",
            format!("{cube}[[object]]\nmesh = \"cube\"\nmaterial = \"brick\"\n"),
            &["bad.toml: object 2: material 'brick' is not defined"],
        ),
        (
            "spot cone too wide",
            format!("[[light]]\nkind = \"spot\"\nposition = [0, 2, 0]\ntarget = [0, 0, 0]\ncone_deg = 120\n{cube}"),
            &["bad.toml: light 1: cone_deg 120 must be in (0, 90]"],
        ),
        (
            "zero light direction",
            format!("[[light]]\nkind = \"directional\"\ndirection = [0, 0, 0]\n{cube}"),
            &["bad.toml: light 1: direction must not be zero"],
        ),
        (
            "eye on the target",
            format!("[camera]\neye = [1, 1, 1]\ntarget = [1, 1, 1]\n{cube}"),
            &["bad.toml: camera: eye and target must differ"],
        ),
        (
            "NaN size",
            "[[object]]\nmesh = \"cube\"\nsize = [1, nan, 1]\n".into(),
            &["bad.toml: object 1: size [1, NaN, 1] must hold finite numbers"],
        ),
        (
            "zero size",
            "[[object]]\nmesh = \"sphere\"\nsize = [0]\n".into(),
            &["bad.toml: object 1: size [0] must be > 0"],
        ),
        (
            "missing texture",
            format!("[[material]]\nname = \"m\"\nbase_color = \"nope.png\"\n{cube}"),
            &["bad.toml: material 1 ('m'): base_color: ", "nope.png", "(os error 2)"],
        ),
        (
            "unknown procedural",
            format!("[[material]]\nname = \"m\"\nprocedural = \"marble\"\n{cube}"),
            &["procedural 'marble' is not one of bricks"],
        ),
        (
            "no objects",
            "[[material]]\nname = \"m\"\nbase_color = \"good.png\"\n".into(),
            &["bad.toml: no [[object]]"],
        ),
    ];
    for (what, text, needles) in cases {
        let c = Case {
            what,
            args: render_args(&["--scene", "bad.toml"]),
            code: 1,
            needles,
        };
        check_case(&c, Some("out.png"), &|d: &Path| {
            std::fs::write(d.join("bad.toml"), &text).unwrap();
            write_height_png(&d.join("good.png"));
        });
    }
    // The evals read scene files through the same loader.
    for sub in [
        &["eval", "shadow", "--scene", "bad.toml"][..],
        &["eval", "aliasing", "--scene", "bad.toml"][..],
    ] {
        let c = Case {
            what: sub[1],
            args: args(sub),
            code: 1,
            needles: &["bad.toml: light 1: cone_deg 120 must be in (0, 90]"],
        };
        check_case(&c, None, &|d: &Path| {
            std::fs::write(
                d.join("bad.toml"),
                format!("[[light]]\nkind = \"spot\"\nposition = [0, 2, 0]\ntarget = [0, 0, 0]\ncone_deg = 120\n{cube}"),
            )
            .unwrap();
        });
    }
}

#[test]
fn render_io_error_is_not_repeated() {
    let c = Case {
        what: "missing scene file",
        args: render_args(&["--scene", "missing.gltf"]),
        code: 1,
        needles: &["missing.gltf"],
    };
    let line = check_case(&c, Some("out.png"), &no_setup);
    assert_eq!(line.matches("os error 2").count(), 1, "{line}");
}

#[test]
fn negative_vector_components_reach_their_parser() {
    // `--light -0.4,…` and `--camera -1,…` are values, not flags: the run gets
    // past argument parsing and fails on the next bad input (the --msaa).
    let c = Case {
        what: "negative light and camera",
        args: render_args(&[
            "--light",
            "-0.4,-0.6,-0.7",
            "--camera",
            "-1,2,-3:0,0,0",
            "--msaa",
            "2",
        ]),
        code: 1,
        needles: &["invalid msaa"],
    };
    check_case(&c, Some("out.png"), &no_setup);
}

#[test]
fn render_bad_gltf_scenes() {
    let setup = |d: &Path| {
        write_gltf(d, [0, 1, 2], |_| {});
        std::fs::write(d.join("garbage.gltf"), b"{ this is not json").unwrap();
        std::fs::write(d.join("garbage.glb"), b"glTF\x02\0\0\0\xff\xff\xff\xffjunk").unwrap();
        std::fs::remove_file(d.join("tri.bin")).unwrap();
    };
    for (what, scene, needles) in [
        (
            "garbage .gltf",
            "garbage.gltf",
            &["garbage.gltf", "cannot parse"][..],
        ),
        ("garbage .glb", "garbage.glb", &["garbage.glb"][..]),
        ("missing .bin", "tri.gltf", &["tri.bin"][..]),
    ] {
        let c = Case {
            what,
            args: render_args(&["--scene", scene]),
            code: 1,
            needles,
        };
        check_case(&c, Some("out.png"), &setup);
    }
}

#[test]
fn bake_horizon_writes_six_maps_or_none() {
    let d = TempDir::new("bake-horizon");
    write_height_png(&d.path("h.png"));
    let o = texmap(
        &d.0,
        &[
            "bake", "horizon", "--in", "h.png", "--scale", "0.1", "--out", "rock",
        ],
    );
    assert!(o.status.success(), "{}", text(&o.stderr));
    for f in [
        "horizon0",
        "horizon1",
        "basis0",
        "basis1",
        "distance0",
        "distance1",
    ] {
        assert!(d.path(&format!("rock-{f}.png")).is_file(), "rock-{f}.png");
    }
    // Twice as fine, clamped at the border: maps of 96 × 64.
    let o = texmap(
        &d.0,
        &[
            "bake",
            "horizon",
            "--in",
            "h.png",
            "--scale",
            "0.1",
            "--upsample",
            "2",
            "--clamp",
            "--out",
            "fine",
        ],
    );
    assert!(o.status.success(), "{}", text(&o.stderr));
    for f in ["horizon0", "distance1"] {
        let img = image::open(d.path(&format!("fine-{f}.png"))).unwrap();
        assert_eq!((img.width(), img.height()), (96, 64), "fine-{f}.png");
    }
    let setup = |dir: &Path| {
        write_height_png(&dir.join("h.png"));
    };
    let horizon = |extra: &[&str]| {
        let mut a = args(&["bake", "horizon", "--in", "h.png", "--scale", "0.1"]);
        a.extend(args(extra));
        a
    };
    let cases: Vec<(&str, Vec<String>, i32, &[&str])> = vec![
        (
            "missing input",
            args(&[
                "bake", "horizon", "--in", "no.png", "--scale", "0.1", "--out", "p",
            ]),
            1,
            &["no.png"],
        ),
        (
            "scale 0",
            args(&[
                "bake", "horizon", "--in", "h.png", "--scale", "0", "--out", "p",
            ]),
            1,
            &["scale", "> 0"],
        ),
        (
            "6 directions",
            horizon(&["--directions", "6", "--out", "p"]),
            1,
            &["directions", "4 or 8"],
        ),
        (
            "upsample 3",
            horizon(&["--upsample", "3", "--out", "p"]),
            1,
            &["upsample", "1, 2 or 4"],
        ),
        (
            "output dir missing",
            horizon(&["--out", "nowhere/p"]),
            1,
            &["nowhere", "does not exist"],
        ),
    ];
    check_cases(cases, Some("p-horizon0.png"), &setup);
}

#[test]
fn bake_cone_writes_a_map_or_nothing() {
    let d = TempDir::new("bake-cone");
    write_height_png(&d.path("h.png"));
    let o = texmap(
        &d.0,
        &[
            "bake", "cone", "--in", "h.png", "--scale", "0.1", "--out", "c.png",
        ],
    );
    assert!(o.status.success(), "{}", text(&o.stderr));
    let img = texmap::image_io::load_rgba(&d.path("c.png")).unwrap();
    let h = texmap::image_io::load_height_map(&d.path("h.png"), Default::default()).unwrap();
    let (w, h) = (h.width, h.height);
    assert_eq!(img.dimensions(), (w, h));
    // Cones open somewhere, and none is wider than 4 × scale.
    let widest = img
        .pixels()
        .map(|p| texmap::bake::cone::ConeMap::decode(p.0).0)
        .fold(0.0, f32::max);
    assert!(widest > 0.0 && widest <= 0.4 + 1e-6, "widest cone {widest}");
    let setup = |dir: &Path| {
        write_height_png(&dir.join("h.png"));
    };
    let cases: Vec<(&str, Vec<String>, i32, &[&str])> = vec![
        (
            "missing input",
            args(&["bake", "cone", "--in", "no.png", "--out", "c.png"]),
            1,
            &["no.png"],
        ),
        (
            "scale 0",
            args(&[
                "bake", "cone", "--in", "h.png", "--scale", "0", "--out", "c.png",
            ]),
            1,
            &["scale", "> 0"],
        ),
        (
            "output dir missing",
            args(&["bake", "cone", "--in", "h.png", "--out", "nowhere/c.png"]),
            1,
            &["nowhere", "does not exist"],
        ),
    ];
    check_cases(cases, Some("c.png"), &setup);
}

#[test]
fn bake_max_mip_writes_the_hierarchy_or_nothing() {
    use texmap::bake::max_mip::MaxMip;
    let d = TempDir::new("bake-max-mip");
    write_height_png(&d.path("h.png"));
    let o = texmap(
        &d.0,
        &["bake", "max-mip", "--in", "h.png", "--out", "m.png"],
    );
    assert!(o.status.success(), "{}", text(&o.stderr));
    let img = texmap::image_io::load_rgba(&d.path("m.png")).unwrap();
    let h = texmap::image_io::load_height_map(&d.path("h.png"), Default::default()).unwrap();
    assert_eq!(img.dimensions(), MaxMip::atlas_size(h.width, h.height));
    // The top level's one cell is the map's highest texel, as a depth.
    let highest = h.values.iter().copied().fold(0.0, f32::max);
    let &(x, y) = MaxMip::placement(h.width, h.height).last().unwrap();
    let top = MaxMip::decode(img.get_pixel(x, y).0);
    assert!(
        ((1.0 - highest) - top).abs() <= 1.0 / 65535.0,
        "{top} against {highest}"
    );
    let setup = |dir: &Path| {
        write_height_png(&dir.join("h.png"));
    };
    let cases: Vec<(&str, Vec<String>, i32, &[&str])> = vec![
        (
            "missing input",
            args(&["bake", "max-mip", "--in", "no.png", "--out", "m.png"]),
            1,
            &["no.png"],
        ),
        (
            "output dir missing",
            args(&["bake", "max-mip", "--in", "h.png", "--out", "nowhere/m.png"]),
            1,
            &["nowhere", "does not exist"],
        ),
    ];
    check_cases(cases, Some("m.png"), &setup);
}

#[test]
fn bake_quadric_writes_the_fitted_quadrics() {
    let d = TempDir::new("bake-quadric");
    let o = texmap(
        &d.0,
        &["bake", "quadric", "--model", "sphere", "--out", "q.json"],
    );
    assert!(o.status.success(), "{}", text(&o.stderr));
    let doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.path("q.json")).unwrap()).unwrap();
    let mesh = &doc["meshes"][0];
    let quadrics = mesh["quadrics"].as_array().unwrap();
    assert_eq!(quadrics.len() as u64, mesh["vertices"].as_u64().unwrap());
    // The unit sphere bends by −1/(2R) = −0.5 away from its poles.
    let middle = &quadrics[quadrics.len() / 2];
    for c in 0..2 {
        let v = middle[c].as_f64().unwrap();
        assert!((v + 0.5).abs() < 0.01, "{v}");
    }
    let cases: Vec<(&str, Vec<String>, i32, &[&str])> = vec![
        (
            "missing model",
            args(&["bake", "quadric", "--model", "no.glb", "--out", "q.json"]),
            1,
            &["no.glb"],
        ),
        (
            "output dir missing",
            args(&[
                "bake",
                "quadric",
                "--model",
                "torus",
                "--out",
                "nowhere/q.json",
            ]),
            1,
            &["nowhere", "does not exist"],
        ),
    ];
    check_cases(cases, Some("q.json"), &no_setup);
}

#[test]
fn eval_surface_bad_angles_and_light_elevations() {
    let cases: Vec<(&str, Vec<String>, i32, &[&str])> = vec![
        (
            "angle 90",
            args(&["eval", "surface", "--angles", "30,90"]),
            1,
            &["angles", "'90'", "[0, 89]"],
        ),
        (
            "elevation 0",
            args(&["eval", "surface", "--light-elevations", "0,30"]),
            1,
            &["light elevations", "'0'", "(0, 90]"],
        ),
        (
            "elevation 91",
            args(&["eval", "surface", "--light-elevations", "91"]),
            1,
            &["light elevations", "'91'"],
        ),
        (
            "elevation not a number",
            args(&["eval", "surface", "--light-elevations", "low"]),
            1,
            &["light elevations", "'low'"],
        ),
        (
            "unknown procedural height",
            args(&["eval", "surface", "--height", "procedural:nope"]),
            1,
            &["procedural 'nope' has no height map", "bricks"],
        ),
        (
            "procedural without a height",
            args(&["eval", "surface", "--height", "procedural:checker"]),
            1,
            &["procedural 'checker' has no height map"],
        ),
        (
            "procedural size out of range",
            args(&["eval", "surface", "--height", "procedural:bricks:9999"]),
            1,
            &["size '9999'", "4..=2048"],
        ),
        (
            "reference subdivision without a height map",
            args(&["eval", "surface", "--reference-subdivision", "4"]),
            1,
            &["--reference-subdivision need --height"],
        ),
        (
            "reference subdivision out of range",
            args(&[
                "eval",
                "surface",
                "--height",
                "procedural:spikes",
                "--reference-subdivision",
                "9",
            ]),
            2,
            &["--reference-subdivision", "1..=8"],
        ),
        (
            "procedural as a depth map",
            args(&[
                "eval",
                "surface",
                "--height",
                "procedural:bricks",
                "--depth-map",
            ]),
            1,
            &["--depth-map applies to height map files"],
        ),
    ];
    for (what, a, code, needles) in cases {
        let c = Case {
            what,
            args: a,
            code,
            needles,
        };
        check_case(&c, None, &no_setup);
    }
}

// ---------------------------------------------------------------------------
// Bad input: bake normal.

fn bake_args(input: &str, extra: &[&str]) -> Vec<String> {
    let mut a = args(&["bake", "normal", "--in", input]);
    if !extra.contains(&"--scale") {
        a.extend(args(&["--scale", "1"]));
    }
    a.extend(args(extra));
    if !extra.contains(&"--out") {
        a.extend(args(&["--out", "out.png"]));
    }
    a
}

#[test]
fn bake_bad_input() {
    let png = png_bytes();
    let setup = move |d: &Path| {
        std::fs::write(d.join("garbage.txt"), b"plain text, no image\n").unwrap();
        std::fs::write(
            d.join("garbage.png"),
            b"this is not an image, only some text\n",
        )
        .unwrap();
        std::fs::write(
            d.join("random.bin"),
            (0..4096u32)
                .map(|i| (i * 7919 % 251) as u8)
                .collect::<Vec<_>>(),
        )
        .unwrap();
        std::fs::write(d.join("truncated.png"), &png[..png.len() / 2]).unwrap();
        std::fs::write(d.join("header-only.png"), &png[..33]).unwrap();
        std::fs::write(d.join("empty.png"), b"").unwrap();
        std::fs::write(
            d.join("nan.exr"),
            exr_bytes(4, 3, |x, y| if (x, y) == (2, 1) { f32::NAN } else { 0.5 }),
        )
        .unwrap();
        std::fs::write(
            d.join("inf.exr"),
            exr_bytes(4, 3, |x, _| if x == 0 { f32::INFINITY } else { 0.5 }),
        )
        .unwrap();
        write_height_png(&d.join("good.png"));
        std::fs::create_dir(d.join("sub")).unwrap();
    };
    // (what, --in, more flags, exit code, words of the error)
    type BakeCase<'a> = (&'a str, &'a str, Vec<&'a str>, i32, &'a [&'a str]);
    let cases: Vec<BakeCase> = vec![
        (
            "missing file",
            "missing.png",
            vec![],
            1,
            &["missing.png", "No such file"],
        ),
        (
            "garbage file named .png",
            "garbage.png",
            vec![],
            1,
            &["garbage.png", "Invalid PNG signature"],
        ),
        (
            "garbage file",
            "garbage.txt",
            vec![],
            1,
            &["garbage.txt", "unrecognised image format"],
        ),
        ("random bytes", "random.bin", vec![], 1, &["random.bin"]),
        (
            "truncated PNG",
            "truncated.png",
            vec![],
            1,
            &["truncated.png", "truncated or corrupt"],
        ),
        (
            "PNG header only",
            "header-only.png",
            vec![],
            1,
            &["header-only.png"],
        ),
        ("empty file", "empty.png", vec![], 1, &["empty.png"]),
        (
            "float EXR with NaN",
            "nan.exr",
            vec![],
            1,
            &["nan.exr", "1 NaN or infinite texel"],
        ),
        (
            "float EXR with inf",
            "inf.exr",
            vec![],
            1,
            &["inf.exr", "3 NaN or infinite texels"],
        ),
        (
            "input is a directory",
            "sub",
            vec![],
            1,
            &["sub", "directory"],
        ),
        (
            "scale 0",
            "good.png",
            vec!["--scale", "0"],
            1,
            &["scale", "> 0"],
        ),
        (
            "negative scale",
            "good.png",
            vec!["--scale", "-2"],
            2,
            &["--scale", "'-2'"],
        ),
        (
            "scale NaN",
            "good.png",
            vec!["--scale", "NaN"],
            2,
            &["--scale"],
        ),
        (
            "scale missing",
            "good.png",
            vec!["--scale"],
            2,
            &["--scale"],
        ),
        (
            "output dir missing",
            "good.png",
            vec!["--out", "nowhere/n.png"],
            1,
            &["nowhere", "does not exist"],
        ),
        (
            "empty out path",
            "good.png",
            vec!["--out", ""],
            2,
            &["--out"],
        ),
        (
            "out path is a directory",
            "good.png",
            vec!["--out", "sub"],
            1,
            &["sub", "is a directory"],
        ),
    ];
    for (what, input, extra, code, needles) in cases {
        let c = Case {
            what,
            args: bake_args(input, &extra),
            code,
            needles,
        };
        check_case(&c, Some("out.png"), &setup);
    }
}

// ---------------------------------------------------------------------------
// Bad input: eval tangents.

fn eval_args(model: &str, extra: &[&str]) -> Vec<String> {
    let mut a = args(&["eval", "tangents", "--model", model, "--size", "32"]);
    a.extend(args(extra));
    a
}

#[test]
fn eval_tangents_bad_input() {
    type Setup = Box<dyn Fn(&Path)>;
    let cases: Vec<(&str, Vec<String>, &[&str], Setup)> = vec![
        (
            "missing model",
            eval_args("missing.gltf", &[]),
            &["missing.gltf", "No such file"],
            Box::new(no_setup),
        ),
        (
            "garbage .gltf",
            eval_args("g.gltf", &[]),
            &["g.gltf", "cannot parse"],
            Box::new(|d| std::fs::write(d.join("g.gltf"), b"\x00\x01garbage{{").unwrap()),
        ),
        (
            "garbage .glb",
            eval_args("g.glb", &[]),
            &["g.glb", "cannot parse"],
            Box::new(|d| std::fs::write(d.join("g.glb"), b"glTF\x02\0\0\0\x10\0\0\0\0\0").unwrap()),
        ),
        (
            "empty .gltf",
            eval_args("e.gltf", &[]),
            &["e.gltf"],
            Box::new(|d| std::fs::write(d.join("e.gltf"), b"").unwrap()),
        ),
        (
            "valid JSON that is not glTF",
            eval_args("tri.gltf", &[]),
            &["tri.gltf"],
            Box::new(|d| std::fs::write(d.join("tri.gltf"), b"[1, 2, 3]").unwrap()),
        ),
        (
            "missing .bin",
            eval_args("tri.gltf", &[]),
            &["tri.gltf", "buffer 0", "tri.bin"],
            Box::new(|d| {
                write_gltf(d, [0, 1, 2], |_| {});
                std::fs::remove_file(d.join("tri.bin")).unwrap();
            }),
        ),
        (
            ".bin shorter than declared",
            eval_args("tri.gltf", &[]),
            &["tri.gltf", "buffer 0"],
            Box::new(|d| {
                write_gltf(d, [0, 1, 2], |_| {});
                std::fs::write(d.join("tri.bin"), [0u8; 10]).unwrap();
            }),
        ),
        (
            "out-of-range indices",
            eval_args("tri.gltf", &[]),
            &["tri.gltf", "index 7 out of range for 3 vertices"],
            Box::new(|d| write_gltf(d, [0, 1, 7], |_| {})),
        ),
        (
            "accessor past its buffer view",
            eval_args("tri.gltf", &[]),
            &["tri.gltf", "accessor 0"],
            Box::new(|d| write_gltf(d, [0, 1, 2], |doc| doc["accessors"][0]["count"] = 4.into())),
        ),
        (
            "missing accessor",
            eval_args("tri.gltf", &[]),
            &["tri.gltf", "invalid glTF"],
            Box::new(|d| {
                write_gltf(d, [0, 1, 2], |doc| {
                    doc["meshes"][0]["primitives"][0]["attributes"]["POSITION"] = 9.into()
                })
            }),
        ),
        (
            "unsupported required extension",
            eval_args("tri.gltf", &[]),
            &[
                "tri.gltf",
                "unsupported required extension KHR_draco_mesh_compression",
            ],
            Box::new(|d| {
                write_gltf(d, [0, 1, 2], |doc| {
                    doc["extensionsUsed"] = serde_json::json!(["KHR_draco_mesh_compression"]);
                    doc["extensionsRequired"] = serde_json::json!(["KHR_draco_mesh_compression"]);
                })
            }),
        ),
        (
            "missing model, negative light",
            eval_args("missing.glb", &["--light", "-1,-1,0"]),
            &["missing.glb"],
            Box::new(no_setup),
        ),
        (
            "zero light",
            eval_args("tri.gltf", &["--light", "0,0,0"]),
            &["--light", "must not be zero"],
            Box::new(|d| write_gltf(d, [0, 1, 2], |_| {})),
        ),
        (
            "output dir missing",
            eval_args("tri.gltf", &["--out", "nowhere/r.png"]),
            &["nowhere", "does not exist"],
            Box::new(|d| write_gltf(d, [0, 1, 2], |_| {})),
        ),
        (
            "out path is a directory",
            eval_args("tri.gltf", &["--out", "sub"]),
            &["sub", "is a directory"],
            Box::new(|d| {
                write_gltf(d, [0, 1, 2], |_| {});
                std::fs::create_dir(d.join("sub")).unwrap();
            }),
        ),
    ];
    for (what, a, needles, setup) in cases {
        let code = if a.iter().any(|a| a == "0,0,0") { 2 } else { 1 };
        let c = Case {
            what,
            args: a,
            code,
            needles,
        };
        check_case(&c, Some("r.png"), &*setup);
    }
}

#[test]
fn no_subcommand_and_help() {
    let d = TempDir::new("help");
    let o = texmap(&d.0, &[]);
    assert_error("no subcommand", &o, 2, &["texmap --help"]);
    let o = texmap(&d.0, &["frobnicate"]);
    assert_error("unknown subcommand", &o, 2, &["frobnicate"]);
    let o = texmap(&d.0, &["--help"]);
    assert!(o.status.success());
    assert!(text(&o.stdout).contains("render"));
}

// ---------------------------------------------------------------------------
// Good input.

/// Whether an adapter is there (`texmap info` does not exit with 2); prints
/// one "skipped" line for `what` when not (in CI a failure, see
/// [`texmap::gpu::require::no_adapter`]).
fn have_gpu(what: &str) -> bool {
    static GPU: OnceLock<bool> = OnceLock::new();
    let ok = *GPU.get_or_init(|| {
        let d = TempDir::new("info");
        let o = texmap(&d.0, &["info"]);
        match o.status.code() {
            Some(0) => true,
            Some(2) => false,
            other => panic!("texmap info: {other:?}\n{}", text(&o.stderr)),
        }
    });
    if !ok {
        texmap::gpu::require::no_adapter(what, "texmap info exits with 2");
    }
    ok
}

/// Width and height from a PNG's IHDR, after checking it decodes.
fn png_size(path: &Path) -> (u32, u32) {
    texmap::image_io::load_rgba(path)
        .unwrap_or_else(|e| panic!("{e}"))
        .dimensions()
}

#[test]
fn render_writes_a_png_of_the_asked_size() {
    if !have_gpu("render") {
        return;
    }
    let d = TempDir::new("render");
    std::fs::write(d.path("x.png"), SENTINEL).unwrap();
    let o = texmap(
        &d.0,
        &[
            "render",
            "--scene",
            "wall",
            "--surface",
            "bump",
            "--size",
            "64x48",
            "--out",
            "x.png",
        ],
    );
    assert!(o.status.success(), "{}", text(&o.stderr));
    assert!(!text(&o.stderr).contains("error"), "{}", text(&o.stderr));
    assert_eq!(png_size(&d.path("x.png")), (64, 48));
    // Only the output: no temporary file left beside it.
    assert_eq!(snapshot(&d.0).len(), 1);

    let o = texmap(
        &d.0,
        &[
            "render",
            "--scene",
            "wall",
            "--surface",
            "bump",
            "--size",
            "64x64",
            "--light",
            "-0.3,-0.6,-0.7",
            "--out",
            "x.png",
        ],
    );
    assert!(o.status.success(), "{}", text(&o.stderr));
    assert_eq!(png_size(&d.path("x.png")), (64, 64));
}

/// The shipped example scene file: its path from this crate.
fn example_scene() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/example.toml")
}

/// Share of pixels that differ from the top-left one (the background) and
/// the number of distinct colours: a blank or flat image has few of both.
fn coverage(path: &Path) -> (f64, usize) {
    let img = texmap::image_io::load_rgba(path).unwrap();
    let bg = img.get_pixel(0, 0).0;
    let differ = img.pixels().filter(|p| p.0 != bg).count();
    let mut colours: Vec<[u8; 4]> = img.pixels().map(|p| p.0).collect();
    colours.sort();
    colours.dedup();
    (differ as f64 / img.pixels().len() as f64, colours.len())
}

#[test]
fn render_scene_file_and_texture_flags() {
    if !have_gpu("render --scene <file>.toml") {
        return;
    }
    let d = TempDir::new("render-toml");
    let scene = example_scene();
    let o = texmap(
        &d.0,
        &[
            "render",
            "--scene",
            scene.to_str().unwrap(),
            "--surface",
            "pom",
            "--shadow",
            "pcf",
            "--size",
            "96x64",
            "--out",
            "x.png",
        ],
    );
    assert!(o.status.success(), "{}", text(&o.stderr));
    assert_eq!(png_size(&d.path("x.png")), (96, 64));
    let (share, colours) = coverage(&d.path("x.png"));
    assert!(share > 0.4 && colours > 200, "{share} {colours}");

    // A depth map for the wall: pom gets the new relief, and normal mapping
    // a normal map baked from it, which changes the image.
    write_height_png(&d.path("h.png"));
    let wall = |extra: &[&str], out: &str| {
        let mut a = vec!["render", "--scene", "wall", "--size", "64x64", "--out", out];
        a.extend_from_slice(extra);
        let o = texmap(&d.0, &a);
        assert!(o.status.success(), "{a:?}: {}", text(&o.stderr));
        texmap::image_io::load_rgba(&d.path(out)).unwrap()
    };
    let pom = wall(
        &["--height", "h.png", "--depth-map", "--surface", "pom"],
        "pom.png",
    );
    assert!(coverage(&d.path("pom.png")).0 > 0.4);
    let own = wall(&["--surface", "pom"], "own.png");
    assert_ne!(pom, own, "--height did not change the relief");
    let baked = wall(
        &["--height", "h.png", "--depth-map", "--surface", "normal"],
        "n1.png",
    );
    assert_ne!(baked, wall(&["--surface", "normal"], "n0.png"));
    // A normal map given beside the height map is used instead of a bake.
    let up = RgbaImage::from_raw(8, 8, [128, 128, 255, 255].repeat(64)).unwrap();
    texmap::image_io::save_png_atomic(&d.path("up.png"), &up).unwrap();
    let given = wall(
        &[
            "--height",
            "h.png",
            "--normal-map",
            "up.png",
            "--surface",
            "normal",
        ],
        "n2.png",
    );
    assert_ne!(given, baked);
    let colour = wall(&["--base-color", "h.png", "--surface", "flat"], "c.png");
    assert_ne!(colour, wall(&["--surface", "flat"], "c0.png"));
}

#[test]
fn bake_normal_writes_a_normal_map() {
    let d = TempDir::new("bake");
    let h = write_height_png(&d.path("h.png"));
    std::fs::write(d.path("n.png"), SENTINEL).unwrap();
    let o = texmap(
        &d.0,
        &[
            "bake", "normal", "--in", "h.png", "--scale", "0.5", "--out", "n.png",
        ],
    );
    assert!(o.status.success(), "{}", text(&o.stderr));
    let stderr = text(&o.stderr);
    assert!(stderr.contains("wrote n.png (48x32"), "{stderr}");
    let n = texmap::image_io::load_rgba(&d.path("n.png")).unwrap();
    assert_eq!(n.dimensions(), (h.width, h.height));
    // The same as the library's bake of the decoded map; the bump's left
    // flank faces -u (red below 128), its right flank +u.
    let decoded = texmap::image_io::load_height_map(
        &d.path("h.png"),
        texmap::scene::HeightConvention::Height,
    )
    .unwrap();
    assert_eq!(
        n,
        texmap::bake::normal::height_to_normal_map(&decoded, 0.5, None)
    );
    assert!(n.get_pixel(18, 16).0[0] < 110, "{:?}", n.get_pixel(18, 16));
    assert!(n.get_pixel(30, 16).0[0] > 146, "{:?}", n.get_pixel(30, 16));
    assert_eq!(snapshot(&d.0).len(), 2);

    // A depth map, and a float EXR height map, also bake.
    let o = texmap(
        &d.0,
        &[
            "bake",
            "normal",
            "--in",
            "h.png",
            "--depth-map",
            "--scale",
            "0.5",
            "--out",
            "d.png",
        ],
    );
    assert!(o.status.success(), "{}", text(&o.stderr));
    let dn = texmap::image_io::load_rgba(&d.path("d.png")).unwrap();
    assert!(dn.get_pixel(18, 16).0[0] > 146);
    std::fs::write(d.path("h.exr"), exr_bytes(8, 4, |x, _| x as f32 / 8.0)).unwrap();
    let o = texmap(
        &d.0,
        &[
            "bake", "normal", "--in", "h.exr", "--scale", "1", "--out", "e.png",
        ],
    );
    assert!(o.status.success(), "{}", text(&o.stderr));
    assert_eq!(png_size(&d.path("e.png")), (8, 4));
}

#[test]
fn info_json_is_one_object() {
    if !have_gpu("info --json") {
        return;
    }
    let d = TempDir::new("info-json");
    let o = texmap(&d.0, &["info", "--json"]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout)
        .unwrap_or_else(|e| panic!("stdout is not one JSON value: {e}\n{}", text(&o.stdout)));
    let obj = v.as_object().expect("a JSON object");
    assert!(obj["adapter"].is_string(), "{v}");
    assert!(obj["results"].is_array(), "{v}");
    let techniques = &obj["results"][0]["techniques"];
    assert!(techniques.as_array().is_some_and(|t| !t.is_empty()), "{v}");
}

/// Shadow rows of `eval shadow … --json`.
fn shadow_rows(d: &TempDir, extra: &[&str]) -> (Vec<serde_json::Value>, String) {
    let mut a = vec!["eval", "shadow", "--repeats", "1", "--json"];
    a.extend_from_slice(extra);
    let o = texmap(&d.0, &a);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("one JSON object");
    (
        v["results"].as_array().expect("results").clone(),
        text(&o.stderr),
    )
}

/// The shadow evaluations take every shadow parameter's flag, generated
/// from the descriptors, and set it on the techniques that take it; a flag
/// none of the techniques measured takes is refused in one line.
#[test]
fn shadow_evals_take_the_generated_parameter_flags() {
    if !have_gpu("eval shadow parameter flags") {
        return;
    }
    let d = TempDir::new("eval-flags");
    let small = ["--scene", "city", "--size", "96x54", "--shadow-res", "256"];
    let (rows, _) = shadow_rows(
        &d,
        &[
            &small[..],
            &["--techniques", "pcf,pssm+vsm", "--pcf-kernel", "3"],
        ]
        .concat(),
    );
    let names: Vec<&str> = rows
        .iter()
        .map(|r| r["technique"].as_str().unwrap())
        .collect();
    assert_eq!(names, ["pcf 3x3", "pssm+vsm 5x5"], "{rows:?}");
    let (split_rows, _) = shadow_rows(
        &d,
        &[&small[..], &["--techniques", "pssm", "--splits", "2"]].concat(),
    );
    assert_eq!(split_rows[0]["layers"], 2, "{split_rows:?}");
    // Two splits share the 256² budget: 181² each, not three splits' 147².
    assert_eq!(split_rows[0]["resolution"], 181, "{split_rows:?}");
    let refused = [
        (
            vec!["eval", "shadow", "--techniques", "pcf", "--bleed", "0.3"],
            "bleed",
        ),
        (
            vec!["eval", "aliasing", "--techniques", "basic", "--splits", "2"],
            "splits",
        ),
        (
            vec!["eval", "stability", "--techniques", "pcf", "--stabilize"],
            "stabilize",
        ),
    ];
    for (args, needle) in refused {
        let o = texmap(&d.0, &[&args[..], &small[..]].concat());
        assert_error(&args.join(" "), &o, 1, &[needle]);
    }
    let o = texmap(
        &d.0,
        &[
            "eval",
            "aliasing",
            "--techniques",
            "pssm",
            "--splits",
            "2",
            "--depths",
            "4",
            "--json",
        ],
    );
    assert!(o.status.success(), "{}", text(&o.stderr));
}

/// `eval shadow --soft` scores against the area-light reference: rows gain
/// `visibility_mae` and `penumbra_mae`, a sun without a size is 1.5°
/// across, and bad sizes and sample counts are refused in one line.
#[test]
fn eval_shadow_soft_scores_against_an_area_light() {
    if !have_gpu("eval shadow --soft") {
        return;
    }
    let d = TempDir::new("eval-soft");
    let small = ["--scene", "city", "--size", "96x54", "--shadow-res", "256"];
    let (rows, stderr) = shadow_rows(
        &d,
        &[
            &small[..],
            &[
                "--techniques",
                "basic,pcf",
                "--soft",
                "--reference-samples",
                "16",
            ],
        ]
        .concat(),
    );
    assert!(stderr.contains("16 rays a pixel"), "{stderr}");
    for r in &rows {
        let v = r["visibility_mae"].as_f64().expect("visibility_mae");
        assert!(v > 0.0 && v < 0.5, "{r}");
        assert!(r["penumbra_mae"].as_f64().is_some_and(|p| p > 0.0), "{r}");
    }
    let (hard, _) = shadow_rows(&d, &[&small[..], &["--techniques", "basic"]].concat());
    assert!(hard[0].get("visibility_mae").is_none(), "{hard:?}");
    for (args, needle) in [
        (vec!["--reference-samples", "16"], "--soft"),
        (
            vec!["--soft", "--reference-samples", "2000"],
            "reference-samples",
        ),
        (vec!["--soft", "--light-size", "30"], "light-size"),
        (vec!["--soft", "--point-light", "0,5,0"], "--light-radius"),
    ] {
        let o = texmap(
            &d.0,
            &[&["eval", "shadow"][..], &small[..], &args[..]].concat(),
        );
        let code = o.status.code();
        assert!(code == Some(1) || code == Some(2), "{args:?}: {code:?}");
        assert_error(&args.join(" "), &o, code.unwrap(), &[needle]);
    }
}

#[test]
fn eval_shadow_flags_views_that_measure_nothing() {
    if !have_gpu("eval shadow vacuous views") {
        return;
    }
    let d = TempDir::new("vacuous");
    // A lone sphere shadows none of the pixels facing its sun.
    let (rows, stderr) = shadow_rows(&d, &["--scene", "sphere", "--size", "96x54"]);
    assert!(rows.iter().all(|r| r["vacuous"] == true), "{rows:?}");
    let warnings: Vec<&str> = stderr
        .lines()
        .filter(|l| l.starts_with("warning:"))
        .collect();
    assert_eq!(warnings.len(), 1, "{stderr}");
    assert!(
        warnings[0].contains("--camera") && warnings[0].contains("--light"),
        "{stderr}"
    );
    let o = texmap(
        &d.0,
        &[
            "eval",
            "shadow",
            "--scene",
            "sphere",
            "--size",
            "96x54",
            "--repeats",
            "1",
        ],
    );
    let table = text(&o.stdout);
    let basic = table
        .lines()
        .find(|l| l.starts_with("| sphere | basic |"))
        .expect("basic row");
    // Misclassified, its interval, false lit, false shadow, bleeding.
    assert_eq!(basic.matches("| — ").count(), 5, "{table}");
    // City's default view is not vacuous, and says nothing.
    let (rows, stderr) = shadow_rows(
        &d,
        &["--scene", "city", "--size", "96x54", "--shadow-res", "256"],
    );
    assert!(rows.iter().all(|r| r["vacuous"] == false), "{rows:?}");
    assert!(!stderr.contains("warning:"), "{stderr}");
}

#[test]
fn eval_shadow_default_views_are_never_vacuous() {
    if !have_gpu("eval shadow default views") {
        return;
    }
    let d = TempDir::new("default-views");
    let (rows, stderr) = shadow_rows(&d, &[]);
    assert!(!stderr.contains("warning:"), "{stderr}");
    for r in &rows {
        let shadowed = r["reference_shadowed_pct"].as_f64().unwrap();
        assert_eq!(r["vacuous"], false, "{r}");
        // The truck town's view is held to 10% of either, as city is.
        assert!((10.0..=90.0).contains(&shadowed), "{r}");
    }
    let town = rows
        .iter()
        .filter(|r| r["scene"] == "town_model_jpg")
        .count();
    if texmap::assets::dir("the truck town's eval shadow rows").is_some() {
        assert!(
            town > 0,
            "the truck town is a default scene with TEXMAP_ASSETS"
        );
    }
}

#[test]
fn eval_shadow_sun_sweep_tags_rows_with_their_azimuth() {
    if !have_gpu("eval shadow --sun-azimuths") {
        return;
    }
    let d = TempDir::new("sun-sweep");
    let o = texmap(
        &d.0,
        &[
            "eval",
            "shadow",
            "--scene",
            "city",
            "--sun-azimuths",
            "2",
            "--size",
            "96x54",
            "--shadow-res",
            "256",
            "--repeats",
            "1",
            "--json",
        ],
    );
    assert!(o.status.success(), "{}", text(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("one JSON object");
    let rows = v["results"].as_array().expect("results");
    let azimuths: Vec<f64> = rows
        .iter()
        .filter_map(|r| r["sun_azimuth_deg"].as_f64())
        .collect();
    assert_eq!(azimuths.len(), rows.len(), "{v}");
    assert!(
        azimuths.contains(&0.0) && azimuths.contains(&180.0),
        "{azimuths:?}"
    );
    let bad = texmap(
        &d.0,
        &["eval", "shadow", "--sun-azimuths", "3", "--light", "0,-1,0"],
    );
    assert_error("sweep with a fixed light", &bad, 2, &["--sun-azimuths"]);
}

/// `eval aliasing --setting fig22` reports Lloyd et al.'s normalised error
/// beside the analytic bounds, and refuses a scene, camera or light of its
/// own.
#[test]
fn eval_aliasing_fig22_reports_the_analytic_bounds() {
    let d = TempDir::new("aliasing-fig22");
    let o = texmap(&d.0, &["eval", "aliasing", "--setting", "fig22", "--json"]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("one JSON object");
    let b = &v["bounds"];
    assert!((b["uniform"].as_f64().unwrap() - 99.0).abs() < 1e-3, "{b}");
    assert!((b["lispsm"].as_f64().unwrap() - 9.9).abs() < 1e-3, "{b}");
    let max = |t: &str| {
        v["results"]
            .as_array()
            .unwrap()
            .iter()
            .find(|r| r["technique"] == t)
            .unwrap()["max_error"]
            .as_f64()
            .unwrap()
    };
    assert!((max("basic") / 99.0 - 1.0).abs() < 0.05, "{v}");
    assert!((max("lispsm") / 9.9 - 1.0).abs() < 0.25, "{v}");
    for (args, needle) in [
        (vec!["--scene", "city"], "--setting fig22"),
        (vec!["--camera", "0,1,5:0,0,0"], "--setting fig22"),
        (vec!["--light", "0,-1,0"], "--setting fig22"),
    ] {
        let mut a = vec!["eval", "aliasing", "--setting", "fig22"];
        a.extend(args);
        let o = texmap(&d.0, &a);
        assert_eq!(o.status.code(), Some(1), "{a:?}");
        let e = text(&o.stderr);
        assert!(
            e.contains(needle) && e.trim().lines().last().unwrap().starts_with("error:"),
            "{e}"
        );
    }
}

/// `eval aliasing` needs no GPU: its rows carry the contract's fields, the
/// curve runs from near to far, and bad input is one line.
#[test]
fn eval_aliasing_rows_carry_technique_errors_and_curve() {
    let d = TempDir::new("aliasing");
    let o = texmap(&d.0, &["eval", "aliasing", "--depths", "8", "--json"]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("one JSON object");
    assert!(v["adapter"].is_string(), "{v}");
    let rows = v["results"].as_array().expect("results");
    let names: Vec<&str> = rows
        .iter()
        .filter_map(|r| r["technique"].as_str())
        .collect();
    assert_eq!(names, ["basic", "psm", "pssm", "lispsm", "pssm+lispsm"]);
    for r in rows {
        let (max, mean) = (
            r["max_error"].as_f64().unwrap(),
            r["mean_error"].as_f64().unwrap(),
        );
        assert!(mean > 0.0 && mean <= max, "{r}");
        let curve = r["curve"].as_array().unwrap();
        assert!(curve.len() >= 2 && curve.len() <= 8, "{r}");
        let depths: Vec<f64> = curve.iter().map(|p| p[0].as_f64().unwrap()).collect();
        assert!(depths.windows(2).all(|w| w[0] < w[1]), "{depths:?}");
    }
    for (what, args, code, needle) in [
        (
            "no shadow",
            vec!["eval", "aliasing", "--techniques", "basic,none"],
            1,
            "none",
        ),
        (
            "one depth",
            vec!["eval", "aliasing", "--depths", "1"],
            2,
            "--depths",
        ),
        (
            "zero budget",
            vec!["eval", "aliasing", "--shadow-res", "0"],
            1,
            "shadow resolution",
        ),
        (
            "unknown scene",
            vec!["eval", "aliasing", "--scene", "moon"],
            1,
            "moon",
        ),
        (
            "pssm under a point light",
            vec!["eval", "aliasing", "--point-light", "0,5,0"],
            1,
            "pssm with a point or spot light",
        ),
    ] {
        assert_error(what, &texmap(&d.0, &args), code, &[needle]);
    }
}

/// `eval stability`: one JSON object whose rows carry the contract's
/// fields, a row per technique, stabilisation and motion (warped maps only
/// unstabilised), and bad input is one line.
#[test]
fn eval_stability_rows_carry_flicker_and_edge_shift() {
    let d = TempDir::new("stability");
    let o = texmap(
        &d.0,
        &[
            "eval",
            "stability",
            "--size",
            "160x90",
            "--frames",
            "3",
            "--techniques",
            "pssm,lispsm",
            "--shadow-res",
            "512",
            "--json",
        ],
    );
    assert!(o.status.success(), "{}", text(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("one JSON object");
    let rows = v["results"].as_array().expect("results");
    let keys: Vec<(String, bool, String)> = rows
        .iter()
        .map(|r| {
            assert!(r["flicker_pct"].as_f64().unwrap() >= 0.0, "{r}");
            assert!(r["edge_shift_px"].as_f64().unwrap() >= 0.0, "{r}");
            (
                r["technique"].as_str().unwrap().to_string(),
                r["stabilize"].as_bool().unwrap(),
                r["motion"].as_str().unwrap().to_string(),
            )
        })
        .collect();
    let want: Vec<(String, bool, String)> = ["dolly", "yaw"]
        .iter()
        .flat_map(|m| {
            [("pssm", false), ("pssm", true), ("lispsm", false)]
                .map(|(t, s)| (t.to_string(), s, m.to_string()))
        })
        .collect();
    assert_eq!(keys, want);
    for (what, args, code, needle) in [
        (
            "one frame",
            vec!["eval", "stability", "--frames", "1"],
            2,
            "--frames",
        ),
        (
            "zero step",
            vec!["eval", "stability", "--step", "0"],
            2,
            "--step",
        ),
        (
            "no shadow",
            vec!["eval", "stability", "--techniques", "none"],
            1,
            "none",
        ),
    ] {
        assert_error(what, &texmap(&d.0, &args), code, &[needle]);
    }
}

/// `bench --json --frames 2` at a small size: one JSON object with the
/// size, a row for every surface technique (and preset) and every shadow
/// technique, each with its passes and spread, and the bakers with the
/// horizon bake's speed-up over the naive march at 2048²; bad
/// input is one line.
#[test]
fn bench_json_is_complete_for_every_technique() {
    let d = TempDir::new("bench");
    let o = texmap(
        &d.0,
        &[
            "bench", "--size", "48x32", "--frames", "2", "--warmup", "0", "--json",
        ],
    );
    assert!(o.status.success(), "{}", text(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("one JSON object");
    assert!(v["adapter"].is_string(), "{v}");
    assert_eq!(v["size"], serde_json::json!([48, 32]));
    let rows = v["results"].as_array().expect("results");
    for r in rows {
        for key in ["scene", "surface", "shadow", "preset"] {
            assert!(r[key].is_string(), "{key} in {r}");
        }
        let (total, p10, p90) = (
            r["total_ms"].as_f64().unwrap(),
            r["p10_ms"].as_f64().unwrap(),
            r["p90_ms"].as_f64().unwrap(),
        );
        assert!(total > 0.0 && p10 <= total && total <= p90, "{r}");
        assert_eq!(r["frames"], 2, "{r}");
        assert!(r["pass_ms"]["main"].as_f64().unwrap() > 0.0, "{r}");
        let shadowed = r["shadow"] != "none";
        assert_eq!(r["pass_ms"].get("shadow").is_some(), shadowed, "{r}");
        // Every shadowed scene here has casters in view of its maps.
        assert_eq!(r["caster_triangles"].as_u64().unwrap() > 0, shadowed, "{r}");
    }
    let has = |key: &str, name: &str| rows.iter().any(|r| r[key] == name);
    for t in texmap::surface::SurfaceTechnique::ALL {
        assert!(has("surface", t.name()), "no row for {}", t.name());
    }
    for p in texmap::surface::Preset::ALL {
        assert!(has("preset", p.name()), "no row for preset {}", p.name());
    }
    for n in texmap::shadow::technique::names() {
        assert!(has("shadow", &n), "no row for shadow {n}");
    }
    assert!(rows.iter().any(|r| r["pass_ms"].get("moments").is_some()));
    let bakers: Vec<&str> = v["bakers"]
        .as_array()
        .expect("bakers")
        .iter()
        .map(|b| b["baker"].as_str().unwrap())
        .collect();
    assert_eq!(
        bakers,
        [
            "normal",
            "horizon",
            "horizon",
            "horizon naive march",
            "cone",
            "quadric"
        ]
    );
    let speedup = v["horizon_speedup"].as_f64().expect("horizon_speedup");
    assert!(speedup > 1.0, "{speedup}");
    let o = texmap(
        &d.0,
        &[
            "bench",
            "--size",
            "48x32",
            "--frames",
            "3",
            "--warmup",
            "0",
            "--compare",
            "pom",
            "relief/pcf",
            "--json",
        ],
    );
    assert!(o.status.success(), "{}", text(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("one JSON object");
    assert_eq!(v["results"].as_array().unwrap().len(), 2);
    assert_eq!(v["ratio"]["rounds"], 3);
    assert!(v["ratio"]["median"].as_f64().unwrap() > 0.0);
    // One side's own parameter settings, named in its row: the surface
    // technique's, and a shadow parameter.
    assert_eq!(
        compared_presets(&d.0, "cone", "cone,fade-distance=4,self-shadow=off"),
        ["default", "default, fade-distance=4, self-shadow=false"]
    );
    assert_eq!(
        compared_presets(&d.0, "normal/vsm", "normal/vsm,moment-prefilter=fragment"),
        ["default", "default, moment-prefilter=fragment"]
    );
    for (what, args, code, needle) in [
        ("zero frames", vec!["bench", "--frames", "0"], 2, "--frames"),
        (
            "one side",
            vec!["bench", "--compare", "pom"],
            2,
            "--compare",
        ),
        (
            "unknown preset",
            vec!["bench", "--surface", "pom", "--preset", "fast"],
            1,
            "fast",
        ),
        (
            "unknown surface",
            vec!["bench", "--surface", "wobble"],
            1,
            "wobble",
        ),
        (
            "compare and surface",
            vec!["bench", "--compare", "pom", "relief", "--surface", "pom"],
            1,
            "--compare",
        ),
        (
            "unknown setting",
            vec!["bench", "--compare", "pom", "normal,softness=1"],
            1,
            "normal takes no parameter 'softness'",
        ),
        (
            "setting out of range",
            vec!["bench", "--compare", "pom", "pom,max-steps=999"],
            1,
            "999 must be in 1..=256",
        ),
        (
            "setting without a value",
            vec!["bench", "--compare", "pom", "pom,max-steps"],
            1,
            "NAME=VALUE",
        ),
        (
            "shadow setting out of its words",
            vec![
                "bench",
                "--compare",
                "normal/vsm",
                "normal/vsm,moment-prefilter=sometimes",
            ],
            1,
            "sometimes",
        ),
    ] {
        assert_error(what, &texmap(&d.0, &args), code, &[needle]);
    }
}

/// The preset column of `bench --compare a b --json`'s two rows.
fn compared_presets(dir: &Path, a: &str, b: &str) -> Vec<String> {
    let args = [
        "bench",
        "--size",
        "48x32",
        "--frames",
        "2",
        "--warmup",
        "0",
        "--compare",
        a,
        b,
        "--json",
    ];
    let o = texmap(dir, &args);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("one JSON object");
    v["results"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r["preset"].as_str().unwrap().to_string())
        .collect()
}

/// The built-in scenes as the README lists them ("Built-in scenes
/// (`--scene`): `wall`, `shapes`, …; or any …").
fn readme_scenes() -> Vec<String> {
    let readme = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../README.md");
    let text = std::fs::read_to_string(&readme).unwrap();
    let at = text
        .find("Built-in scenes")
        .expect("README lists the built-in scenes");
    let para = &text[at..];
    let para = &para[..para.find("; or").or_else(|| para.find("\n\n")).unwrap()];
    let names: Vec<String> = para
        .split('`')
        .skip(3) // "Built-in scenes (", "--scene", "): "
        .step_by(2)
        .map(str::to_string)
        .collect();
    assert!(names.contains(&"wall".to_string()), "{names:?}");
    names
}

#[test]
fn gallery_writes_every_scene_and_technique() {
    if !have_gpu("gallery") {
        return;
    }
    let d = TempDir::new("gallery");
    let o = texmap(&d.0, &["info", "--json"]);
    let info: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let techniques: Vec<String> = info["results"][0]["techniques"]
        .as_array()
        .unwrap()
        .iter()
        .map(|t| t.as_str().unwrap().to_string())
        .collect();
    let scenes = readme_scenes();

    let o = texmap(&d.0, &["gallery", "--out", "g/new", "--size", "64x64"]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let g = d.path("g/new");
    let html = std::fs::read_to_string(g.join("index.html")).unwrap();
    let report = std::fs::read_to_string(g.join("report.md")).unwrap();
    assert!(report.starts_with("# texmap gallery report"), "{report}");
    // No shadow row it prints is vacuous (a dash in place of its scores).
    assert!(!report.contains("| — |"), "a vacuous row in the report");
    assert!(!text(&o.stderr).contains("vacuous"), "{}", text(&o.stderr));
    if texmap::assets::dir("the truck town's gallery rows").is_some() {
        assert!(
            report.contains("| town_model_jpg | pssm |"),
            "the truck town's shadow rows"
        );
    }
    let mut want = vec!["index.html".to_string(), "report.md".to_string()];
    // One PNG per scene and surface technique, each shown in the index.
    for s in &scenes {
        for t in &techniques {
            let file = format!("{s}-{t}.png");
            assert_eq!(png_size(&g.join(&file)), (64, 64), "{file}");
            assert!(
                html.contains(&format!("src=\"{file}\"")),
                "{file} not in index.html"
            );
            want.push(file);
        }
    }
    // Beside them only other images the index shows or links (shadow
    // renders and the aliasing charts, SVG and PNG), and no temporary file.
    // Every table of report.md is in index.html too, as HTML.
    let report = std::fs::read_to_string(g.join("report.md")).expect("report");
    let md_tables = report
        .lines()
        .filter(|l| l.trim_start().starts_with("|---"))
        .count();
    assert!(md_tables > 5, "{md_tables} tables in report.md");
    assert_eq!(
        html.matches("<table class=\"data sortable").count(),
        md_tables,
        "index.html lacks some of report.md's tables"
    );
    // The findings come first, each pick linked to a row of the page.
    let findings = report.find("## Findings").expect("findings in report.md");
    assert!(
        report[..findings].lines().all(|l| !l.starts_with("## ")),
        "the findings open report.md"
    );
    assert!(html.contains("class=\"pick\""), "no finding picks a row");
    for stem in ["aliasing", "aliasing-fig22"] {
        let chart = std::fs::read_to_string(g.join(format!("{stem}.svg"))).expect("chart");
        assert!(
            chart.starts_with("<svg") && chart.contains("<polyline"),
            "{chart}"
        );
        assert_eq!(
            png_size(&g.join(format!("{stem}.png"))),
            (1440, 800),
            "{stem}"
        );
    }
    // The soft-shadow section's reference and error maps, each shown.
    let soft: Vec<String> = std::fs::read_dir(g.join("soft"))
        .expect("the soft-shadow section")
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert!(soft.iter().any(|n| n == "poles-reference.png"), "{soft:?}");
    for name in &soft {
        assert!(
            html.contains(&format!("src=\"soft/{name}\"")),
            "soft/{name} not in index.html"
        );
    }
    for e in std::fs::read_dir(&g).unwrap() {
        let name = e.unwrap().file_name().to_string_lossy().into_owned();
        if want.contains(&name) || name == "soft" {
            continue;
        }
        assert!(
            name.ends_with(".png") || name.ends_with(".svg"),
            "unexpected {name}"
        );
        assert!(
            html.contains(&format!("src=\"{name}\"")) || html.contains(&format!("href=\"{name}\"")),
            "{name} not in index.html"
        );
    }
    check_index_in_chromium(&d.0, "g/new");
}

#[test]
fn gallery_bad_input() {
    let cases: Vec<(&str, Vec<String>, i32, &[&str])> = vec![
        (
            "bad size",
            args(&["gallery", "--out", "g", "--size", "0x0"]),
            2,
            &["--size"],
        ),
        (
            "out is a file",
            args(&["gallery", "--out", "file"]),
            1,
            &["file"],
        ),
    ];
    for (what, a, code, needles) in cases {
        let c = Case {
            what,
            args: a,
            code,
            needles,
        };
        check_case(&c, None, &|d: &Path| {
            std::fs::write(d.join("file"), SENTINEL).unwrap()
        });
    }
}

/// Every GPU command runs on the GL backend (llvmpipe where there is no
/// GPU): `render`, each `eval` subcommand and `gallery`, at small sizes.
/// `eval aliasing` takes no backend (it runs on the CPU); `eval tangents`
/// needs the Khronos model from TEXMAP_ASSETS and is left out without it.
#[test]
fn every_command_runs_on_gl() {
    if !have_gpu("every_command_runs_on_gl") {
        return;
    }
    let d = TempDir::new("gl");
    let o = texmap(&d.0, &["info", "--backend", "gl"]);
    match o.status.code() {
        Some(0) => {}
        Some(2) => {
            let why = "texmap info --backend gl exits with 2";
            return texmap::gpu::require::no_adapter("every_command_runs_on_gl", why);
        }
        other => panic!("texmap info --backend gl: {other:?}\n{}", text(&o.stderr)),
    }
    let run = |args: &[&str]| {
        let o = texmap(&d.0, args);
        assert!(
            o.status.success(),
            "texmap {}: {:?}\n{}",
            args.join(" "),
            o.status,
            text(&o.stderr)
        );
        o
    };
    let gl = ["--backend", "gl"];
    run(&[
        &["render", "--scene", "wall", "--surface", "relief"],
        &["--shadow", "pcf", "--size", "64x48", "--out", "r.png"][..],
        &gl,
    ]
    .concat());
    assert_eq!(png_size(&d.path("r.png")), (64, 48));
    let o = run(&[
        &["eval", "surface", "--size", "64", "--angles", "60"],
        &["--techniques", "parallax-limited,relief", "--json"][..],
        &gl,
    ]
    .concat());
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("one JSON object");
    assert!(
        v["adapter"].as_str().is_some_and(|a| a.contains("gl")),
        "{v}"
    );
    assert!(!v["results"].as_array().unwrap().is_empty(), "{v}");
    // A scene file's procedural material as the height field, reported
    // under its name and size.
    let o = run(&[
        &["eval", "surface", "--size", "64", "--angles", "60"],
        &["--height", "procedural:bricks:128", "--scale", "0.1"][..],
        &["--techniques", "cone", "--json"][..],
        &gl,
    ]
    .concat());
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("one JSON object");
    let rows = v["results"].as_array().unwrap();
    assert!(
        !rows.is_empty() && rows.iter().all(|r| r["height_field"] == "bricks-128"),
        "{v}"
    );
    let o = run(&[
        &["eval", "shadow", "--scene", "city", "--size", "96x54"],
        &["--shadow-res", "256", "--repeats", "1", "--json"][..],
        &gl,
    ]
    .concat());
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("one JSON object");
    assert!(!v["results"].as_array().unwrap().is_empty(), "{v}");
    run(&["eval", "aliasing", "--depths", "4"]);
    if let Some(dir) = texmap::assets::dir("eval tangents on GL") {
        let model = dir.join("khronos/NormalTangentTest/glTF/NormalTangentTest.gltf");
        let model = model.to_str().unwrap();
        run(&[
            &["eval", "tangents", "--model", model, "--size", "128"][..],
            &gl,
        ]
        .concat());
    }
    run(&[&["gallery", "--out", "g", "--size", "32x32"][..], &gl].concat());
    let report = std::fs::read_to_string(d.path("g/report.md")).unwrap();
    assert!(report.contains("(gl,"), "{report}");
}

/// A headless Chromium, when one is installed (`.ci/run` installs it where
/// it can): `chromium` or `chromium-browser`.
fn chromium() -> Option<&'static str> {
    ["chromium", "chromium-browser"].into_iter().find(|c| {
        Command::new(c)
            .arg("--version")
            .output()
            .is_ok_and(|o| o.status.success())
    })
}

/// Opens the gallery's `index.html` in headless Chromium, laid out in a
/// 1280×800 window, and reads from the laid-out page that: every image (the
/// renders and the charts) decodes; the findings start within the first
/// screen and each of their links finds its row; every chart is drawn at
/// least 600 px wide; and nothing but the image grids' own scrollers is
/// wider than the window. A screenshot of the page is more than a blank
/// page. Skipped in one line without Chromium.
fn check_index_in_chromium(parent: &Path, gallery: &str) {
    let Some(browser) = chromium() else {
        println!("skipped the Chromium check of index.html: chromium is not installed");
        return;
    };
    let probe = parent.join("probe.html");
    std::fs::write(
        &probe,
        format!(
            r#"<!doctype html><html><body style="margin:0"><iframe id="f" src="{gallery}/index.html" width="1280" height="800" style="border:0"></iframe>
<script>
document.getElementById("f").onload = function () {{
  var doc = this.contentDocument, win = this.contentWindow;
  var all = function (q) {{ return Array.prototype.slice.call(doc.querySelectorAll(q)); }};
  var imgs = all("img");
  var broken = imgs.filter(function (i) {{ return !(i.complete && i.naturalWidth > 0); }})
    .map(function (i) {{ return i.getAttribute("src"); }});
  var charts = all("figure.chart img");
  var narrow = charts.filter(function (i) {{ return i.getBoundingClientRect().width < 600; }})
    .map(function (i) {{ return i.getAttribute("src") + ":" + Math.round(i.getBoundingClientRect().width); }});
  var findings = doc.getElementById("findings");
  var top = findings ? Math.round(findings.getBoundingClientRect().top + win.scrollY) : -1;
  var picks = all("a.pick");
  var unlinked = picks.filter(function (a) {{ return !doc.getElementById(a.getAttribute("href").slice(1)); }})
    .map(function (a) {{ return a.getAttribute("href"); }});
  var wide = doc.documentElement.scrollWidth - doc.documentElement.clientWidth;
  var out = document.createElement("pre");
  out.textContent = "RESULT images=" + imgs.length + " charts=" + charts.length + " narrow=" + JSON.stringify(narrow)
    + " findings_top=" + top + " picks=" + picks.length + " unlinked=" + JSON.stringify(unlinked)
    + " overflow=" + wide + " broken=" + JSON.stringify(broken);
  document.body.appendChild(out);
}};
</script></body></html>"#
        ),
    )
    .unwrap();
    let flags = [
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--allow-file-access-from-files",
    ];
    let dom = Command::new(browser)
        .args(flags)
        .args(["--virtual-time-budget=20000", "--dump-dom"])
        .arg(format!("file://{}", probe.display()))
        .output()
        .expect("run chromium");
    let dom = text(&dom.stdout);
    let result = dom
        .lines()
        .find_map(|l| l.split("<pre>RESULT ").nth(1))
        .map(|r| r.split("</pre>").next().unwrap_or(r))
        .unwrap_or_else(|| panic!("the probe page did not report: {dom}"));
    let number = |key: &str| -> usize {
        result
            .split(key)
            .nth(1)
            .and_then(|r| r.split(' ').next())
            .and_then(|n| n.parse().ok())
            .unwrap_or(0)
    };
    let field = |key: &str| -> &str {
        result
            .split(key)
            .nth(1)
            .and_then(|r| r.split(' ').next())
            .unwrap_or("")
    };
    assert!(number("images=") > 20, "{result}");
    assert!(number("charts=") >= 4, "charts not shown: {result}");
    assert_eq!(field("narrow="), "[]", "charts under 600 px: {result}");
    let top: i64 = field("findings_top=").parse().unwrap_or(-1);
    assert!(
        (0..800).contains(&top),
        "findings not on the first screen: {result}"
    );
    assert!(number("picks=") >= 3, "{result}");
    assert_eq!(
        field("unlinked="),
        "[]",
        "findings linking no row: {result}"
    );
    assert_eq!(
        field("overflow="),
        "0",
        "the page is wider than the window: {result}"
    );
    assert!(result.ends_with("broken=[]"), "broken images: {result}");
    let shot = parent.join("index-screenshot.png");
    let o = Command::new(browser)
        .args(flags)
        .arg(format!("--screenshot={}", shot.display()))
        .args(["--window-size=1280,2400", "--virtual-time-budget=20000"])
        .arg(format!(
            "file://{}",
            parent.join(gallery).join("index.html").display()
        ))
        .output()
        .expect("run chromium");
    assert!(shot.exists(), "no screenshot: {}", text(&o.stderr));
    let img = texmap::image_io::load_rgba(&shot).unwrap();
    let mut colours: Vec<[u8; 3]> = img.pixels().map(|p| [p[0], p[1], p[2]]).collect();
    colours.sort();
    colours.dedup();
    assert!(
        colours.len() > 1000,
        "the page looks blank: {} colours",
        colours.len()
    );
}

/// A scene file without a sun, scored by `eval shadow` without `--light`:
/// a sun is picked from a ray-traced preview, said on stderr, and the view
/// it gives is not vacuous.
#[test]
fn eval_shadow_picks_a_sun_for_a_sunless_scene() {
    if !have_gpu("eval shadow's sun pick") {
        return;
    }
    let d = TempDir::new("sun-pick");
    let mut file = String::from(
        "[camera]\neye = [9.0, 6.0, 9.0]\ntarget = [0.0, 0.0, 0.0]\n\n[[material]]\nname = \"m\"\n\n[[object]]\nmesh = \"plane\"\nsize = [20.0, 20.0]\nmaterial = \"m\"\n",
    );
    for (x, z) in [(-3.0, -2.0), (0.0, 2.0), (3.0, -1.0)] {
        file.push_str(&format!(
            "\n[[object]]\nmesh = \"cube\"\nsize = [1.5, 3.0, 1.5]\ntranslation = [{x}, 1.5, {z}]\nmaterial = \"m\"\n"
        ));
    }
    std::fs::write(d.path("sunless.toml"), file).unwrap();
    let o = texmap(
        &d.0,
        &[
            "eval",
            "shadow",
            "--scene",
            "sunless.toml",
            "--techniques",
            "basic",
            "--size",
            "160x90",
            "--shadow-res",
            "512",
            "--repeats",
            "0",
            "--json",
        ],
    );
    let err = text(&o.stderr);
    assert!(o.status.success(), "{err}");
    assert!(
        err.contains("no sun given or in the scene; picked one"),
        "{err}"
    );
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("one JSON object");
    let row = &v["results"][0];
    assert_eq!(row["vacuous"], false, "{v}");
    let shadowed = row["reference_shadowed_pct"].as_f64().unwrap();
    assert!((5.0..=70.0).contains(&shadowed), "{v}");
}
