//! Shared by the fuzz targets.

use std::collections::HashSet;
use std::path::PathBuf;
use std::sync::{Mutex, OnceLock};

/// A private scratch directory for this fuzzing process.
pub fn scratch() -> &'static PathBuf {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| {
        let d = std::env::temp_dir().join(format!("texmap-fuzz-{}", std::process::id()));
        std::fs::create_dir_all(&d).expect("scratch dir");
        d
    })
}

/// libfuzzer-sys's panic hook aborts on every panic, including the ones that
/// texmap catches on purpose (around the glTF validator and MikkTSpace).
/// Replace it with one that reports each caught panic's location once and
/// lets unwinding go on: a panic that escapes texmap still reaches
/// libfuzzer-sys's `catch_unwind`, which aborts, so it is still a crash.
pub fn report_caught_panics_once() {
    static SEEN: Mutex<Option<HashSet<String>>> = Mutex::new(None);
    std::panic::set_hook(Box::new(|info| {
        let at = info
            .location()
            .map(|l| format!("{}:{}", l.file(), l.line()))
            .unwrap_or_default();
        let mut seen = SEEN.lock().unwrap_or_else(|e| e.into_inner());
        if seen.get_or_insert_with(HashSet::new).insert(at.clone()) {
            eprintln!("texmap-fuzz: panic at {at}: {info}");
        }
    }));
}

/// An error's message must fit on one line.
pub fn assert_one_line(e: &texmap::Error) {
    let s = e.to_string();
    assert!(!s.contains('\n'), "multi-line error: {s:?}");
    assert!(!s.trim().is_empty(), "empty error message");
}

/// A one-triangle glTF with its buffer in a `data:` URI and one material.
#[allow(dead_code)] // used by some targets only
pub const TRIANGLE_GLTF: &str = r#"{"asset":{"version":"2.0"},
"buffers":[{"byteLength":36,"uri":"data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAA"}],
"bufferViews":[{"buffer":0,"byteLength":36}],
"accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[1,1,0]}],
"materials":[{"name":"red","pbrMetallicRoughness":{"baseColorFactor":[1,0,0,1]}}],
"meshes":[{"primitives":[{"attributes":{"POSITION":0},"material":0}]}],
"nodes":[{"mesh":0}],"scenes":[{"nodes":[0]}]}"#;
