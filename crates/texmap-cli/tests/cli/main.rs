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

#[path = "../common/mod.rs"]
mod common;

mod bake;
mod bench;
mod eval;
mod eval_shadow;
mod gallery;
mod gl;
mod render;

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

/// [`assert_error`] for each failing (what, args, exit code, needle) run
/// in `dir`.
fn assert_errors(dir: &Path, cases: &[(&str, &[&str], i32, &str)]) {
    for &(what, args, code, needle) in cases {
        assert_error(what, &texmap(dir, args), code, &[needle]);
    }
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

/// A 16-bit grey height PNG: a bump in the middle of a 48x32 map.
fn write_height_png(path: &Path) -> HeightMap {
    let h = HeightMap::from_fn(48, 32, |u, v| {
        let d2 = (u - 0.5).powi(2) + (v - 0.5).powi(2);
        (1.0 - d2 * 8.0).max(0.0)
    });
    texmap::image_io::save_height_map_png_atomic(path, &h).unwrap();
    h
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
