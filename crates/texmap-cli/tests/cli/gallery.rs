//! `texmap gallery`: every scene and technique in the pages it writes,
//! checked in headless Chromium where it is installed, and its bad input.

use super::*;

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
