//! `texmap eval shadow`: its parameter flags, the area-light scores, the
//! views it scores and the sun it picks.

use super::*;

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
