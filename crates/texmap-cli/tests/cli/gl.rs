//! Every GPU command on the GL backend.

use super::*;

/// Every GPU command runs on the GL backend (llvmpipe where there is no
/// GPU): `render`, each `eval` subcommand and `gallery`, at small sizes.
/// `eval aliasing` takes no backend (it runs on the CPU); `eval tangents`
/// needs the Khronos model from TEXMAP_ASSETS and is left out without it.
/// None of them may log an error from the driver.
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
        // The driver's own complaints (a label over GL_MAX_LABEL_LENGTH,
        // say) reach stderr through wgpu's log as `[ERROR ...]` lines.
        let stderr = text(&o.stderr);
        assert!(
            !stderr.contains("[ERROR"),
            "texmap {}: GL errors\n{stderr}",
            args.join(" ")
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

/// Without a Vulkan driver (the loader pointed at none), the default
/// backend falls back to GL and says so in one warning line: its images and
/// timings are GL's, not lavapipe's.
#[test]
fn the_fallback_to_gl_is_said() {
    if !have_gpu("the_fallback_to_gl_is_said") {
        return;
    }
    let d = TempDir::new("gl-fallback");
    let o = Command::new(BIN)
        .args(["info", "--json"])
        .current_dir(&d.0)
        .env("XDG_RUNTIME_DIR", xdg_runtime_dir())
        .env("VK_ICD_FILENAMES", d.path("no-such-icd.json"))
        .env_remove("VK_DRIVER_FILES")
        .env_remove("WGPU_BACKEND")
        .env_remove("RUST_LOG")
        .output()
        .expect("run texmap");
    let stderr = text(&o.stderr);
    if o.status.code() == Some(2) {
        let why = "no GL adapter either";
        return texmap::gpu::require::no_adapter("the_fallback_to_gl_is_said", why);
    }
    assert!(o.status.success(), "{:?}\n{stderr}", o.status);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("one JSON object");
    assert!(
        v["adapter"].as_str().is_some_and(|a| a.contains("gl")),
        "{v}"
    );
    let warnings: Vec<&str> = stderr
        .lines()
        .filter(|l| l.contains("no Vulkan adapter; drawing on"))
        .collect();
    assert_eq!(warnings.len(), 1, "{stderr}");
    // Where Vulkan is there, nothing is said.
    let o = texmap(&d.0, &["info", "--json"]);
    assert!(o.status.success());
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("one JSON object");
    if v["adapter"].as_str().is_some_and(|a| a.contains("vulkan")) {
        let stderr = text(&o.stderr);
        assert!(!stderr.contains("no Vulkan adapter"), "{stderr}");
    }
}
