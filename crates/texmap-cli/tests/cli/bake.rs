//! `texmap bake`: each baker writes all of its maps or none, and bad input
//! fails in one line.

use super::*;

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
