//! `texmap bench`: the rows its `--json` prints and the presets
//! `--compare` names.

use super::*;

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
    // Per-round ratios of the passes both sides draw: pom has no shadow
    // pass.
    let passes = v["pass_ratios"].as_object().expect("pass_ratios");
    assert_eq!(passes.keys().collect::<Vec<_>>(), ["main"], "{v}");
    assert_eq!(passes["main"]["rounds"], 3);
    assert!(passes["main"]["median"].as_f64().unwrap() > 0.0);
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
    // The renderer's own settings, on one side.
    assert_eq!(
        compared_presets(&d.0, "normal/pcf", "normal/pcf,depth-prepass=on"),
        ["default", "default, depth-prepass=on"]
    );
    assert_eq!(
        compared_presets(&d.0, "normal/pcf", "normal/pcf,msaa=4"),
        ["default", "default, msaa=4"]
    );
    assert_errors(
        &d.0,
        &[
            ("zero frames", &["bench", "--frames", "0"], 2, "--frames"),
            ("one side", &["bench", "--compare", "pom"], 2, "--compare"),
            (
                "a prepass neither on nor off",
                &["bench", "--compare", "normal", "normal,depth-prepass=maybe"],
                1,
                "depth-prepass=maybe",
            ),
            (
                "three samples a pixel",
                &["bench", "--compare", "normal", "normal,msaa=3"],
                1,
                "'3' is not 1 or 4",
            ),
            (
                "two samples a pixel",
                &["bench", "--msaa", "2"],
                2,
                "--msaa",
            ),
            (
                "unknown preset",
                &["bench", "--surface", "pom", "--preset", "fast"],
                1,
                "fast",
            ),
            (
                "unknown surface",
                &["bench", "--surface", "wobble"],
                1,
                "wobble",
            ),
            (
                "compare and surface",
                &["bench", "--compare", "pom", "relief", "--surface", "pom"],
                1,
                "--compare",
            ),
            (
                "unknown setting",
                &["bench", "--compare", "pom", "normal,softness=1"],
                1,
                "normal takes no parameter 'softness'",
            ),
            (
                "setting out of range",
                &["bench", "--compare", "pom", "pom,max-steps=999"],
                1,
                "999 must be in 1..=256",
            ),
            (
                "setting without a value",
                &["bench", "--compare", "pom", "pom,max-steps"],
                1,
                "NAME=VALUE",
            ),
            (
                "shadow setting out of its words",
                &[
                    "bench",
                    "--compare",
                    "normal/vsm",
                    "normal/vsm,moment-prefilter=sometimes",
                ],
                1,
                "sometimes",
            ),
        ],
    );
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

/// `bench` takes `render`'s camera, light and scale flags on one scene: the
/// flags' light names itself in the shadow column, and the camera and the
/// light change what the shadow maps draw.
#[test]
fn bench_takes_the_camera_light_and_scale_of_render() {
    let d = TempDir::new("bench-view");
    let row = |extra: &[&str]| {
        let mut args = vec![
            "bench", "--scene", "city", "--shadow", "pcf", "--size", "48x32", "--frames", "1",
            "--warmup", "0", "--json",
        ];
        args.extend_from_slice(extra);
        let o = texmap(&d.0, &args);
        assert!(o.status.success(), "{extra:?}: {}", text(&o.stderr));
        let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("one JSON object");
        let r = &v["results"][0];
        (
            r["shadow"].as_str().unwrap().to_string(),
            r["caster_triangles"].as_u64().unwrap(),
        )
    };
    let (name, own) = row(&[]);
    assert_eq!(name, "pcf");
    let (name, above) = row(&["--camera", "0,300,0.1:0,0,0"]);
    assert_eq!(name, "pcf");
    assert_ne!(above, own, "the camera's receivers set the casters drawn");
    let (name, sun) = row(&["--light", "0,-1,0", "--light-size", "1"]);
    assert_eq!(name, "pcf (sun from --light)");
    assert_ne!(sun, own);
    let (name, spot) = row(&["--spot-light", "10,12,5:0,0,-25:35:120"]);
    assert_eq!(name, "pcf (spot light)");
    assert!(spot > 0 && spot != own);
    assert_eq!(
        row(&["--point-light", "10,12,5:120"]).0,
        "pcf (point light)"
    );
    assert_errors(
        &d.0,
        &[
            (
                "a split under a point light",
                &[
                    "bench",
                    "--scene",
                    "city",
                    "--shadow",
                    "pssm",
                    "--point-light",
                    "10,12,5",
                ],
                1,
                "pssm with a point or spot light",
            ),
            (
                "a camera over several scenes",
                &["bench", "--camera", "0,1,2:0,0,0"],
                1,
                "need --scene",
            ),
            (
                "a negative scale",
                &["bench", "--scene", "shapes", "--scale", "-1"],
                2,
                "--scale",
            ),
            (
                "two lights",
                &[
                    "bench",
                    "--scene",
                    "city",
                    "--light",
                    "0,-1,0",
                    "--point-light",
                    "1,2,3",
                ],
                2,
                "--point-light",
            ),
        ],
    );
}
