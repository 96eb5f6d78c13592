//! `texmap render`: bad flags, scene files and glTF files fail in one line
//! and leave the output as it was; good input writes the asked image.

use super::*;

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

    // --depth-prepass draws the same image of a scene with hidden surfaces.
    let city = |out: &str, extra: &[&str]| {
        let mut a = vec![
            "render",
            "--scene",
            "city",
            "--surface",
            "normal",
            "--shadow",
            "pcf",
            "--size",
            "96x64",
            "--out",
            out,
        ];
        a.extend_from_slice(extra);
        let o = texmap(&d.0, &a);
        assert!(o.status.success(), "{}", text(&o.stderr));
        std::fs::read(d.path(out)).unwrap()
    };
    assert!(
        city("one.png", &[]) == city("two.png", &["--depth-prepass"]),
        "the depth prepass changed city's image"
    );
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
