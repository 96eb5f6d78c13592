//! `texmap eval surface`, `tangents`, `aliasing` and `stability`: their
//! bad input, and the rows their `--json` prints.

use super::*;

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
    assert_errors(
        &d.0,
        &[
            (
                "no shadow",
                &["eval", "aliasing", "--techniques", "basic,none"],
                1,
                "none",
            ),
            (
                "one depth",
                &["eval", "aliasing", "--depths", "1"],
                2,
                "--depths",
            ),
            (
                "zero budget",
                &["eval", "aliasing", "--shadow-res", "0"],
                1,
                "shadow resolution",
            ),
            (
                "unknown scene",
                &["eval", "aliasing", "--scene", "moon"],
                1,
                "moon",
            ),
            (
                "pssm under a point light",
                &["eval", "aliasing", "--point-light", "0,5,0"],
                1,
                "pssm with a point or spot light",
            ),
        ],
    );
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
    assert_errors(
        &d.0,
        &[
            (
                "one frame",
                &["eval", "stability", "--frames", "1"],
                2,
                "--frames",
            ),
            (
                "zero step",
                &["eval", "stability", "--step", "0"],
                2,
                "--step",
            ),
            (
                "no shadow",
                &["eval", "stability", "--techniques", "none"],
                1,
                "none",
            ),
        ],
    );
}

/// `eval surface --term-at-hit`: the rows of techniques that trace their
/// own hit carry `shadow_term_agreement_pct` too, which they leave out
/// without it (horizon's is always there).
#[test]
fn eval_surface_term_at_hit_scores_the_marches_at_their_hits() {
    if !have_gpu("eval surface --term-at-hit") {
        return;
    }
    let d = TempDir::new("term-at-hit");
    let run = |extra: &[&str]| {
        let mut a = vec![
            "eval",
            "surface",
            "--height",
            "procedural:spikes:64",
            "--scale",
            "0.05",
            "--size",
            "64",
            "--angles",
            "60",
            "--techniques",
            "pom,horizon",
            "--json",
        ];
        a.extend_from_slice(extra);
        let o = texmap(&d.0, &a);
        assert!(o.status.success(), "{}", text(&o.stderr));
        let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("one JSON object");
        v["results"]
            .as_array()
            .expect("results")
            .iter()
            .map(|r| {
                let term = r["shadow_term_agreement_pct"].as_f64();
                (r["technique"].as_str().unwrap().to_string(), term)
            })
            .collect::<Vec<_>>()
    };
    for (technique, term) in run(&[]) {
        assert_eq!(
            term.is_some(),
            technique == "horizon",
            "{technique}: {term:?}"
        );
    }
    for (technique, term) in run(&["--term-at-hit"]) {
        let term = term.unwrap_or_else(|| panic!("{technique}: no term at its hit"));
        assert!((0.0..=100.0).contains(&term), "{technique}: {term}");
    }
}
