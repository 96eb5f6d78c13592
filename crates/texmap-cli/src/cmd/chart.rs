//! Small SVG line charts for reports (text a browser or a Markdown viewer
//! shows as is), and their PNG rasterisation (resvg) for viewers that show
//! no SVG.

use std::fmt::{Display, Write};

/// One named line of (x, y) points.
pub struct Series {
    pub name: String,
    pub points: Vec<[f32; 2]>,
    /// Drawn dashed: a reference line. One named `bound: NAME …` takes the
    /// colour of the series named NAME; others are grey.
    pub dashed: bool,
}

/// The image's width and height.
const SIZE: [f32; 2] = [720.0, 400.0];
/// Margins around the plot: left, right, top, bottom.
const MARGINS: [f32; 4] = [64.0, 230.0, 36.0, 48.0];
const COLOURS: [&str; 8] = [
    "#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#17becf",
];

/// A chart with logarithmic x and y axes (decades marked) of every series'
/// positive points; non-positive or non-finite points are left out.
pub fn log_log(title: &str, x_label: &str, y_label: &str, series: &[Series]) -> String {
    let [w, h] = SIZE;
    let [left, right, top, bottom] = MARGINS;
    let pts = || {
        series
            .iter()
            .flat_map(|s| s.points.iter())
            .filter(plottable)
    };
    let range = |i: usize| {
        let (lo, hi) = pts().fold((f32::INFINITY, f32::NEG_INFINITY), |(lo, hi), p| {
            (lo.min(p[i].log10()), hi.max(p[i].log10()))
        });
        if lo.is_finite() {
            (lo.floor(), hi.ceil().max(lo.floor() + 1.0))
        } else {
            (0.0, 1.0)
        }
    };
    let ((x0, x1), (y0, y1)) = (range(0), range(1));
    let px = |x: f32| left + (x.log10() - x0) / (x1 - x0) * (w - left - right);
    let py = |y: f32| h - bottom - (y.log10() - y0) / (y1 - y0) * (h - top - bottom);
    let mut svg = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n<text x=\"{}\" y=\"20\" text-anchor=\"middle\" font-size=\"14\">{}</text>\n",
        (left + w - right) / 2.0,
        escape(title)
    );
    for d in x0 as i32..=x1 as i32 {
        let x = format!("{:.1}", px(10f32.powi(d)));
        let line = [&x as &dyn Display, &top, &x, &(h - bottom)];
        grid_line(&mut svg, line, [&x, &(h - bottom + 16.0)], "middle", d);
    }
    for d in y0 as i32..=y1 as i32 {
        let y = py(10f32.powi(d));
        let (at, label_at) = (format!("{y:.1}"), format!("{:.1}", y + 4.0));
        let line = [&left as &dyn Display, &at, &(w - right), &at];
        grid_line(&mut svg, line, [&(left - 6.0), &label_at], "end", d);
    }
    let _ = writeln!(
        svg,
        "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">{}</text>\n<text x=\"16\" y=\"{}\" text-anchor=\"middle\" transform=\"rotate(-90 16 {})\">{}</text>",
        (left + w - right) / 2.0,
        h - 10.0,
        escape(x_label),
        (top + h - bottom) / 2.0,
        (top + h - bottom) / 2.0,
        escape(y_label)
    );
    let solid: Vec<&Series> = series.iter().filter(|s| !s.dashed).collect();
    let colour_of = |s: &Series| -> &str {
        let own = |i: usize| COLOURS[i % COLOURS.len()];
        if !s.dashed {
            return own(solid.iter().position(|x| std::ptr::eq(*x, s)).unwrap_or(0));
        }
        let bounded = s
            .name
            .strip_prefix("bound: ")
            .and_then(|r| r.split(' ').next());
        bounded
            .and_then(|b| solid.iter().position(|x| x.name == b))
            .map_or("#777777", own)
    };
    for (i, s) in series.iter().enumerate() {
        let colour = colour_of(s);
        let dash = if s.dashed {
            " stroke-dasharray=\"6 4\""
        } else {
            ""
        };
        let line = s
            .points
            .iter()
            .filter(plottable)
            .map(|p| (px(p[0]), py(p[1])));
        series_line(
            &mut svg,
            line,
            colour,
            dash,
            (w - right + 10.0, top + 16.0 * (i as f32 + 1.0)),
            &s.name,
        );
    }
    svg.push_str("</svg>\n");
    svg
}

/// One series: its polyline through `points` (already placed) and its
/// name in the legend at `legend`.
fn series_line(
    svg: &mut String,
    points: impl Iterator<Item = (f32, f32)>,
    colour: &str,
    dash: &str,
    legend: (f32, f32),
    name: &str,
) {
    let points: Vec<String> = points.map(|(x, y)| format!("{x:.1},{y:.1}")).collect();
    let _ = writeln!(
        svg,
        "<polyline fill=\"none\" stroke=\"{colour}\" stroke-width=\"2\"{dash} points=\"{}\"/>\n<text x=\"{}\" y=\"{}\" fill=\"{colour}\">{}</text>",
        points.join(" "),
        legend.0,
        legend.1,
        escape(name)
    );
}

/// A light grey grid line from (x1, y1) to (x2, y2) and the label of
/// decade `d` at (x, y), anchored there by `anchor`; coordinates as they are
/// to be written.
fn grid_line(
    svg: &mut String,
    [x1, y1, x2, y2]: [&dyn Display; 4],
    [x, y]: [&dyn Display; 2],
    anchor: &str,
    d: i32,
) {
    let _ = writeln!(
        svg,
        "<line x1=\"{x1}\" y1=\"{y1}\" x2=\"{x2}\" y2=\"{y2}\" stroke=\"#ddd\"/><text x=\"{x}\" y=\"{y}\" text-anchor=\"{anchor}\">{}</text>",
        decade(d)
    );
}

/// Whether a point can be drawn on logarithmic axes.
fn plottable(p: &&[f32; 2]) -> bool {
    p[0] > 0.0 && p[1] > 0.0 && p[0].is_finite() && p[1].is_finite()
}

fn decade(d: i32) -> String {
    match d {
        0 => "1".into(),
        1 => "10".into(),
        -1 => "0.1".into(),
        _ => format!("1e{d}"),
    }
}

/// Escapes text for HTML and SVG.
pub fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// `svg` rasterised at `scale` pixels per SVG unit on white, as PNG bytes.
/// Text uses the system's fonts (none found: the lines alone).
pub fn png(svg: &str, scale: f32) -> anyhow::Result<Vec<u8>> {
    use resvg::{tiny_skia, usvg};
    let mut options = usvg::Options::default();
    let fonts = options.fontdb_mut();
    fonts.load_system_fonts();
    // The charts ask for sans-serif; fontdb maps it to Arial, which Linux
    // rarely has, so take the first common sans family installed.
    let installed = |name: &str| {
        fonts
            .faces()
            .any(|f| f.families.iter().any(|(family, _)| family == name))
    };
    let sans = [
        "DejaVu Sans",
        "Liberation Sans",
        "Noto Sans",
        "Arial",
        "Helvetica",
    ]
    .into_iter()
    .find(|n| installed(n));
    if let Some(name) = sans {
        fonts.set_sans_serif_family(name);
        options.font_family = name.to_string();
    }
    let tree = usvg::Tree::from_str(svg, &options)?;
    let size = tree.size();
    let (w, h) = (
        (size.width() * scale).ceil() as u32,
        (size.height() * scale).ceil() as u32,
    );
    let mut pixmap =
        tiny_skia::Pixmap::new(w, h).ok_or_else(|| anyhow::anyhow!("chart of {w}x{h} pixels"))?;
    pixmap.fill(tiny_skia::Color::WHITE);
    resvg::render(
        &tree,
        tiny_skia::Transform::from_scale(scale, scale),
        &mut pixmap.as_mut(),
    );
    Ok(pixmap.encode_png()?)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The PNG is the SVG's size times the scale, white with the first
    /// series' colour along its line.
    #[test]
    fn png_draws_the_lines() {
        let svg = log_log(
            "t",
            "x",
            "y",
            &[Series {
                name: "a".into(),
                points: vec![[1.0, 1.0], [100.0, 100.0]],
                dashed: false,
            }],
        );
        let bytes = png(&svg, 2.0).unwrap();
        let img = resvg::tiny_skia::Pixmap::decode_png(&bytes).unwrap();
        assert_eq!(
            (img.width(), img.height()),
            (SIZE[0] as u32 * 2, SIZE[1] as u32 * 2)
        );
        let blue = img
            .pixels()
            .iter()
            .filter(|p| p.blue() > 150 && p.red() < 80 && p.green() < 160)
            .count();
        assert!(blue > 500, "{blue} pixels of the line's colour");
        let corner = img.pixel(1, 1).unwrap();
        assert_eq!(
            (corner.red(), corner.green(), corner.blue()),
            (255, 255, 255)
        );
    }

    #[test]
    fn chart_has_a_line_per_series_and_skips_bad_points() {
        let svg = log_log(
            "t <1>",
            "x",
            "y",
            &[
                Series {
                    name: "a".into(),
                    points: vec![[1.0, 10.0], [10.0, 1.0], [0.0, 5.0], [f32::NAN, 1.0]],
                    dashed: false,
                },
                Series {
                    name: "b & c".into(),
                    points: vec![[2.0, 3.0]],
                    dashed: false,
                },
            ],
        );
        assert_eq!(svg.matches("<polyline").count(), 2);
        assert!(svg.contains("t &lt;1&gt;") && svg.contains("b &amp; c"));
        let first = svg
            .split("points=\"")
            .nth(1)
            .unwrap()
            .split('"')
            .next()
            .unwrap();
        assert_eq!(first.split(' ').count(), 2, "{first}");
        assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
    }
}

/// One labelled point of a scatter chart.
pub struct Point {
    pub label: String,
    pub x: f32,
    pub y: f32,
}

/// Indices of the points no other point beats on both axes (lower is
/// better on both), by increasing x: the Pareto front.
pub fn pareto_front(points: &[Point]) -> Vec<usize> {
    let beats = |a: &Point, b: &Point| a.x <= b.x && a.y <= b.y && (a.x < b.x || a.y < b.y);
    let mut front: Vec<usize> = (0..points.len())
        .filter(|&i| points[i].x.is_finite() && points[i].y.is_finite())
        .filter(|&i| !points.iter().any(|p| beats(p, &points[i])))
        .collect();
    front.sort_by(|&a, &b| points[a].x.total_cmp(&points[b].x));
    front
}

/// An axis of [`plot`]: logarithmic (decades marked) or linear (five steps).
struct Axis {
    log: bool,
    lo: f32,
    hi: f32,
}

impl Axis {
    /// Fitted to `values` (positive ones, on a logarithmic axis).
    fn fit(log: bool, values: impl Iterator<Item = f32>) -> Axis {
        let (mut lo, mut hi) = (f32::INFINITY, f32::NEG_INFINITY);
        for v in values.filter(|v| v.is_finite() && (!log || *v > 0.0)) {
            let v = if log { v.log10() } else { v };
            (lo, hi) = (lo.min(v), hi.max(v));
        }
        if !lo.is_finite() {
            (lo, hi) = (0.0, 1.0);
        }
        if log {
            (lo, hi) = (lo.floor(), hi.ceil().max(lo.floor() + 1.0));
        } else {
            let pad = ((hi - lo) * 0.08).max(1e-3);
            (lo, hi) = (lo - pad, hi + pad);
        }
        Axis { log, lo, hi }
    }

    /// Where `v` falls, 0 at `lo` to 1 at `hi`.
    fn at(&self, v: f32) -> f32 {
        let v = if self.log { v.log10() } else { v };
        (v - self.lo) / (self.hi - self.lo)
    }

    /// Tick values and their labels.
    fn ticks(&self) -> Vec<(f32, String)> {
        if self.log {
            return (self.lo as i32..=self.hi as i32)
                .map(|d| (10f32.powi(d), decade(d)))
                .collect();
        }
        // Steps of 1, 2 or 5 times a power of ten, about five of them.
        let raw = (self.hi - self.lo) / 5.0;
        let power = 10f32.powf(raw.log10().floor());
        let step = [1.0, 2.0, 5.0, 10.0]
            .into_iter()
            .map(|m| m * power)
            .find(|s| *s >= raw)
            .unwrap_or(10.0 * power);
        let first = (self.lo / step).ceil() as i64;
        let last = (self.hi / step).floor() as i64;
        (first..=last)
            .map(|k| {
                let v = k as f32 * step;
                let text = format!("{v:.3}");
                let text = text.trim_end_matches('0').trim_end_matches('.');
                (v, text.to_string())
            })
            .collect()
    }
}

/// A chart of labelled points and lines on linear or logarithmic axes
/// (`log`: x, y). `front` joins those points (by index) with a step line
/// and rings them. Non-plottable values are left out.
fn plot(
    title: &str,
    labels: [&str; 2],
    log: [bool; 2],
    series: &[Series],
    points: &[Point],
    front: &[usize],
) -> String {
    let [w, h] = SIZE;
    let [left, right, top, bottom] = MARGINS;
    let ok = |v: f32, log: bool| v.is_finite() && (!log || v > 0.0);
    let xs = series
        .iter()
        .flat_map(|s| s.points.iter().map(|p| p[0]))
        .chain(points.iter().map(|p| p.x));
    let ys = series
        .iter()
        .flat_map(|s| s.points.iter().map(|p| p[1]))
        .chain(points.iter().map(|p| p.y));
    let (ax, ay) = (Axis::fit(log[0], xs), Axis::fit(log[1], ys));
    let px = |x: f32| left + ax.at(x) * (w - left - right);
    let py = |y: f32| h - bottom - ay.at(y) * (h - top - bottom);
    let mut svg = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n<text x=\"8\" y=\"20\" font-size=\"14\">{}</text>\n",
        escape(title)
    );
    for (v, label) in ax.ticks() {
        let x = px(v);
        let _ = writeln!(svg, "<line x1=\"{x:.1}\" y1=\"{top}\" x2=\"{x:.1}\" y2=\"{}\" stroke=\"#ddd\"/><text x=\"{x:.1}\" y=\"{}\" text-anchor=\"middle\">{label}</text>", h - bottom, h - bottom + 16.0);
    }
    for (v, label) in ay.ticks() {
        let y = py(v);
        let _ = writeln!(svg, "<line x1=\"{left}\" y1=\"{y:.1}\" x2=\"{}\" y2=\"{y:.1}\" stroke=\"#ddd\"/><text x=\"{}\" y=\"{:.1}\" text-anchor=\"end\">{label}</text>", w - right, left - 6.0, y + 4.0);
    }
    let _ = writeln!(
        svg,
        "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">{}</text>\n<text x=\"16\" y=\"{}\" text-anchor=\"middle\" transform=\"rotate(-90 16 {})\">{}</text>",
        (left + w - right) / 2.0,
        h - 10.0,
        escape(labels[0]),
        (top + h - bottom) / 2.0,
        (top + h - bottom) / 2.0,
        escape(labels[1])
    );
    for (i, s) in series.iter().enumerate() {
        let colour = COLOURS[i % COLOURS.len()];
        // Past the palette's first round, lines are dashed.
        let dash = if i >= COLOURS.len() {
            " stroke-dasharray=\"6 3\""
        } else {
            ""
        };
        let line = s
            .points
            .iter()
            .filter(|p| ok(p[0], log[0]) && ok(p[1], log[1]))
            .map(|p| (px(p[0]), py(p[1])));
        series_line(
            &mut svg,
            line,
            colour,
            dash,
            (w - right + 10.0, top + 16.0 * (i as f32 + 1.0)),
            &s.name,
        );
    }
    let steps: Vec<String> = front
        .iter()
        .map(|&i| &points[i])
        .filter(|p| ok(p.x, log[0]) && ok(p.y, log[1]))
        .map(|p| format!("{:.1},{:.1}", px(p.x), py(p.y)))
        .collect();
    if steps.len() > 1 {
        let _ = writeln!(svg, "<polyline fill=\"none\" stroke=\"#2ca02c\" stroke-width=\"2\" stroke-dasharray=\"6 4\" points=\"{}\"/>", steps.join(" "));
    }
    let mut placed: Vec<[f32; 4]> = Vec::new();
    for (i, p) in points.iter().enumerate() {
        if !(ok(p.x, log[0]) && ok(p.y, log[1])) {
            continue;
        }
        let (x, y) = (px(p.x), py(p.y));
        let on_front = front.contains(&i);
        let colour = if on_front { "#2ca02c" } else { "#1f77b4" };
        let _ = writeln!(
            svg,
            "<circle cx=\"{x:.1}\" cy=\"{y:.1}\" r=\"4\" fill=\"{colour}\"/>"
        );
        if on_front {
            let _ = writeln!(
                svg,
                "<circle cx=\"{x:.1}\" cy=\"{y:.1}\" r=\"7\" fill=\"none\" stroke=\"#2ca02c\"/>"
            );
        }
        let (lx, ly, anchor) = label_spot(&mut placed, x, y, &p.label);
        let _ = writeln!(
            svg,
            "<text x=\"{lx:.1}\" y=\"{ly:.1}\" font-size=\"10\" text-anchor=\"{anchor}\">{}</text>",
            escape(&p.label)
        );
    }
    if !front.is_empty() {
        let at = w - right + 10.0;
        let _ = writeln!(svg, "<text x=\"{at}\" y=\"{}\" fill=\"#2ca02c\">ringed, dashed:</text><text x=\"{at}\" y=\"{}\" fill=\"#2ca02c\">the Pareto front</text>", top + 16.0, top + 32.0);
    }
    svg.push_str("</svg>\n");
    svg
}

/// Where a point's label goes: right or left of it, above or below, the
/// first spot whose box overlaps no label placed so far (else the first);
/// the box is remembered. Returns (x, y, text-anchor).
fn label_spot(placed: &mut Vec<[f32; 4]>, x: f32, y: f32, label: &str) -> (f32, f32, &'static str) {
    let (w, h) = (label.chars().count() as f32 * 5.6, 11.0);
    let spots = [
        (x + 8.0, y - 4.0, "start"),
        (x + 8.0, y + 12.0, "start"),
        (x - 8.0, y - 4.0, "end"),
        (x - 8.0, y + 12.0, "end"),
        (x + 8.0, y - 16.0, "start"),
        (x - 8.0, y + 24.0, "end"),
    ];
    let boxed = |(lx, ly, anchor): (f32, f32, &str)| {
        let x0 = if anchor == "end" { lx - w } else { lx };
        [x0, ly - h, x0 + w, ly]
    };
    let free = |b: &[f32; 4]| {
        placed
            .iter()
            .all(|o| b[2] <= o[0] || b[0] >= o[2] || b[3] <= o[1] || b[1] >= o[3])
    };
    let spot = spots
        .iter()
        .copied()
        .find(|&s| free(&boxed(s)))
        .unwrap_or(spots[0]);
    placed.push(boxed(spot));
    spot
}

/// Quality against cost: labelled points on logarithmic axes, lower left
/// better, with the Pareto front marked. Values at or below 0 are drawn
/// at `floor` (said in the title).
pub fn pareto(title: &str, x_label: &str, y_label: &str, points: &[Point], floor: f32) -> String {
    let lifted: Vec<Point> = points
        .iter()
        .map(|p| Point {
            label: p.label.clone(),
            x: p.x.max(floor),
            y: p.y.max(floor),
        })
        .collect();
    let front = pareto_front(points);
    plot(
        &format!("{title} (values under {floor} drawn at {floor})"),
        [x_label, y_label],
        [true, true],
        &[],
        &lifted,
        &front,
    )
}

/// Lines on a linear x axis and a logarithmic y axis.
pub fn lin_log(title: &str, x_label: &str, y_label: &str, series: &[Series]) -> String {
    plot(title, [x_label, y_label], [false, true], series, &[], &[])
}

#[cfg(test)]
mod plot_tests {
    use super::*;

    fn pt(label: &str, x: f32, y: f32) -> Point {
        Point {
            label: label.into(),
            x,
            y,
        }
    }

    #[test]
    fn the_pareto_front_keeps_the_points_nothing_beats() {
        let points = [
            pt("cheap, poor", 1.0, 10.0),
            pt("dear, good", 10.0, 1.0),
            pt("beaten", 10.0, 10.0),
            pt("middle", 3.0, 3.0),
            pt("tie on x, worse", 3.0, 4.0),
        ];
        assert_eq!(pareto_front(&points), vec![0, 3, 1]);
        let svg = pareto("t", "ms", "error", &points, 0.01);
        assert!(svg.starts_with("<svg") && svg.contains("Pareto front"));
        assert_eq!(svg.matches("r=\"7\"").count(), 3, "three points ringed");
    }

    #[test]
    fn linear_axes_place_their_ends() {
        let a = Axis::fit(false, [60.0f32, 85.0].into_iter());
        assert!(a.at(60.0) > 0.0 && a.at(85.0) < 1.0 && a.at(60.0) < a.at(85.0));
        let svg = lin_log(
            "s",
            "angle (°)",
            "reads/px",
            &[Series {
                name: "pom".into(),
                points: vec![[60.0, 20.0], [85.0, 40.0]],
                dashed: false,
            }],
        );
        assert!(svg.contains("<polyline") && svg.contains("angle (°)"));
    }
}
