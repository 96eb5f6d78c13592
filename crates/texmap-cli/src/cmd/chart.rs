//! Report charts, drawn by plotters as SVG (text a browser or a Markdown
//! viewer shows as is), and their PNG copies, rasterised from that SVG by
//! resvg with the system's fonts so that both formats show one drawing.

use plotters::coord::combinators::{BindKeyPoints, LogCoord, WithKeyPoints};
use plotters::coord::ranged1d::{AsRangedCoord, Ranged, ValueFormatter};
use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::ops::Range;

/// One named line of (x, y) points.
pub struct Series {
    pub name: String,
    pub points: Vec<[f32; 2]>,
    /// Drawn dashed: a reference line. One named `bound: NAME …` takes the
    /// colour of the series named NAME; others are grey.
    pub dashed: bool,
}

/// The image's width and height.
const SIZE: (u32, u32) = (720, 400);
/// The legend's column, right of the plot.
const LEGEND_WIDTH: u32 = 220;
const COLOURS: [RGBColor; 8] = [
    RGBColor(0x1f, 0x77, 0xb4),
    RGBColor(0xd6, 0x27, 0x28),
    RGBColor(0x2c, 0xa0, 0x2c),
    RGBColor(0xff, 0x7f, 0x0e),
    RGBColor(0x94, 0x67, 0xbd),
    RGBColor(0x8c, 0x56, 0x4b),
    RGBColor(0xe3, 0x77, 0xc2),
    RGBColor(0x17, 0xbe, 0xcf),
];
const GREY: RGBColor = RGBColor(0x77, 0x77, 0x77);
/// The Pareto front's points and line.
const FRONT: RGBColor = RGBColor(0x2c, 0xa0, 0x2c);
const FONT: &str = "sans-serif";

type Area<'a> = DrawingArea<SVGBackend<'a>, Shift>;
type Chart<'a, 'b, X, Y> = ChartContext<'a, SVGBackend<'b>, Cartesian2d<X, Y>>;

/// A drawing error of plotters as ours.
fn drawn<T, E: std::fmt::Debug>(r: Result<T, E>) -> anyhow::Result<T> {
    r.map_err(|e| anyhow::anyhow!("chart: {e:?}"))
}

/// The SVG of what `draw` puts on a white canvas of [`SIZE`], given the
/// plot's area and the legend's.
fn svg_of(draw: impl FnOnce(&Area, &Area) -> anyhow::Result<()>) -> anyhow::Result<String> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, SIZE).into_drawing_area();
        drawn(root.fill(&WHITE))?;
        let (plot, legend) = root.split_horizontally(SIZE.0 - LEGEND_WIDTH);
        draw(&plot, &legend)?;
        drawn(root.present())?;
    }
    Ok(svg)
}

/// One line's style: its colour, 2 px wide.
fn stroke(colour: RGBColor) -> ShapeStyle {
    ShapeStyle {
        color: colour.to_rgba(),
        filled: false,
        stroke_width: 2,
    }
}

/// Dashes of `on` pixels every `on + off` along the polyline `line`
/// (pixels), as segments; pieces under a pixel are left out, as they
/// rasterise to nothing (plotters' dashed series can end on one of no
/// length, which resvg warns it cannot stroke).
fn dashes(line: &[(f32, f32)], on: f32, off: f32) -> Vec<[(i32, i32); 2]> {
    let mut out = Vec::new();
    let period = on + off;
    // How far into the current period the walk is.
    let mut phase = 0.0f32;
    for w in line.windows(2) {
        let (a, b) = (w[0], w[1]);
        let len = (b.0 - a.0).hypot(b.1 - a.1);
        let at = |d: f32| {
            let t = d / len;
            (
                (a.0 + (b.0 - a.0) * t).round() as i32,
                (a.1 + (b.1 - a.1) * t).round() as i32,
            )
        };
        let mut d = 0.0;
        while d < len {
            let drawing = phase < on;
            let end = (d + if drawing { on - phase } else { period - phase }).min(len);
            if drawing && end - d >= 1.0 {
                out.push([at(d), at(end)]);
            }
            phase = (phase + end - d) % period;
            d = end;
        }
    }
    out
}

/// A dashed line through `points` (data coordinates) of `chart`, dashed
/// in pixels on its plotting area.
fn draw_dashed<X, Y>(
    chart: &Chart<'_, '_, X, Y>,
    points: &[(f32, f32)],
    colour: RGBColor,
) -> anyhow::Result<()>
where
    X: Ranged<ValueType = f32>,
    Y: Ranged<ValueType = f32>,
{
    let area = chart.plotting_area();
    let (bx, by) = area.get_base_pixel();
    let pixels: Vec<(f32, f32)> = points
        .iter()
        .map(|p| {
            let (x, y) = chart.backend_coord(p);
            ((x - bx) as f32, (y - by) as f32)
        })
        .collect();
    let area = area.strip_coord_spec();
    for d in dashes(&pixels, 6.0, 4.0) {
        drawn(area.draw(&PathElement::new(d.to_vec(), stroke(colour))))?;
    }
    Ok(())
}

/// Legend entry `i`: a short stroke of the line's style and its name.
fn legend_entry(
    legend: &Area,
    i: usize,
    name: &str,
    colour: RGBColor,
    dashed: bool,
) -> anyhow::Result<()> {
    let y = 36 + 16 * i as i32;
    let sample = [(10, y), (34, y)];
    if dashed {
        drawn(legend.draw(&DashedPathElement::new(sample, 6, 4, stroke(colour))))?;
    } else {
        drawn(legend.draw(&PathElement::new(sample, stroke(colour))))?;
    }
    let font = (FONT, 12).into_font().color(&colour);
    drawn(legend.draw(&Text::new(name.to_string(), (40, y - 6), font)))
}

/// Axes over `x` and `y` with their descriptions and light grid lines.
fn axes<'a, 'b, X, Y>(
    plot: &'a Area<'b>,
    title: &str,
    [x_label, y_label]: [&str; 2],
    x: X,
    y: Y,
) -> anyhow::Result<Chart<'a, 'b, X::CoordDescType, Y::CoordDescType>>
where
    X: AsRangedCoord<Value = f32>,
    Y: AsRangedCoord<Value = f32>,
    X::CoordDescType: ValueFormatter<f32>,
    Y::CoordDescType: ValueFormatter<f32>,
{
    let mut chart = drawn(
        ChartBuilder::on(plot)
            .caption(title, (FONT, 14))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(56)
            .build_cartesian_2d(x, y),
    )?;
    drawn(
        chart
            .configure_mesh()
            .light_line_style(RGBColor(0xee, 0xee, 0xee))
            .bold_line_style(RGBColor(0xdd, 0xdd, 0xdd))
            .x_desc(x_label)
            .y_desc(y_label)
            .x_label_formatter(&|v| tick(*v))
            .y_label_formatter(&|v| tick(*v))
            .label_style((FONT, 12))
            .draw(),
    )?;
    Ok(chart)
}

/// A tick's value, short: three significant digits at most.
fn tick(v: f32) -> String {
    if v != 0.0 && (v.abs() >= 1e5 || v.abs() < 1e-3) {
        return format!("{v:.0e}");
    }
    let digits = (2 - v.abs().log10().floor() as i32).clamp(0, 6) as usize;
    let text = format!("{v:.digits$}");
    if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        text
    }
}

/// Whole decades around the positive finite `values` ([1, 10] without any).
fn decades(values: impl Iterator<Item = f32>) -> Range<f32> {
    let (lo, hi) = values
        .filter(|v| v.is_finite() && *v > 0.0)
        .fold((f32::INFINITY, f32::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v.log10()), hi.max(v.log10()))
        });
    if !lo.is_finite() {
        return 1.0..10.0;
    }
    let (lo, hi) = (lo.floor(), hi.ceil().max(lo.floor() + 1.0));
    10f32.powf(lo)..10f32.powf(hi)
}

/// A logarithmic axis over whole decades (`decades`), labelled at each
/// decade, with light lines at 2…9 times each.
fn log_axis(r: Range<f32>) -> WithKeyPoints<LogCoord<f32>> {
    let (lo, hi) = (r.start.log10().round() as i32, r.end.log10().round() as i32);
    let bold = (lo..=hi).map(|d| 10f32.powi(d)).collect();
    let light: Vec<f32> = (lo..hi)
        .flat_map(|d| (2..10).map(move |m| m as f32 * 10f32.powi(d)))
        .collect();
    r.log_scale().with_key_points(bold).with_light_points(light)
}

/// The finite `values`' range with 8% to spare on each side.
fn padded(values: impl Iterator<Item = f32>) -> Range<f32> {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f32::INFINITY, f32::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    if !lo.is_finite() {
        return 0.0..1.0;
    }
    let pad = ((hi - lo) * 0.08).max(1e-3);
    lo - pad..hi + pad
}

/// Draws `series` on `chart`, each in `colour_of`'s colour (dashed where
/// the series is), with its legend entry; points outside the axes' domain
/// (`ok`) are left out.
fn lines<X, Y>(
    chart: &mut ChartContext<'_, SVGBackend<'_>, Cartesian2d<X, Y>>,
    legend: &Area,
    series: &[Series],
    colour_of: impl Fn(usize) -> (RGBColor, bool),
    ok: impl Fn(&[f32; 2]) -> bool,
) -> anyhow::Result<()>
where
    X: Ranged<ValueType = f32> + ValueFormatter<f32>,
    Y: Ranged<ValueType = f32> + ValueFormatter<f32>,
{
    for (i, s) in series.iter().enumerate() {
        let (colour, dashed) = colour_of(i);
        let mut points: Vec<(f32, f32)> = s
            .points
            .iter()
            .filter(|p| ok(p))
            .map(|p| (p[0], p[1]))
            .collect();
        // A repeated point would make a line of no length, which resvg
        // cannot stroke.
        points.dedup();
        if dashed {
            draw_dashed(chart, &points, colour)?;
        } else {
            drawn(chart.draw_series(LineSeries::new(points, stroke(colour))))?;
        }
        legend_entry(legend, i, &s.name, colour, dashed)?;
    }
    Ok(())
}

/// Whether a point can be drawn on logarithmic axes.
fn plottable(p: &[f32; 2]) -> bool {
    p[0] > 0.0 && p[1] > 0.0 && p[0].is_finite() && p[1].is_finite()
}

/// Every series' points that `ok` keeps.
fn kept<'a>(
    series: &'a [Series],
    ok: impl Fn(&[f32; 2]) -> bool + 'a,
) -> impl Iterator<Item = &'a [f32; 2]> + 'a {
    series
        .iter()
        .flat_map(|s| s.points.iter())
        .filter(move |p| ok(p))
}

/// A chart with logarithmic x and y axes of every series' positive points;
/// non-positive or non-finite points are left out.
pub fn log_log(
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
) -> anyhow::Result<String> {
    let x = decades(kept(series, plottable).map(|p| p[0]));
    let y = decades(kept(series, plottable).map(|p| p[1]));
    let solid: Vec<usize> = (0..series.len()).filter(|&i| !series[i].dashed).collect();
    let own = |k: usize| COLOURS[k % COLOURS.len()];
    let colour_of = |i: usize| {
        let s = &series[i];
        if !s.dashed {
            return (own(solid.iter().position(|&j| j == i).unwrap_or(0)), false);
        }
        let bounded = s
            .name
            .strip_prefix("bound: ")
            .and_then(|r| r.split(' ').next());
        let colour = bounded
            .and_then(|b| solid.iter().position(|&j| series[j].name == b))
            .map_or(GREY, own);
        (colour, true)
    };
    svg_of(|plot, legend| {
        let mut chart = axes(plot, title, [x_label, y_label], log_axis(x), log_axis(y))?;
        lines(&mut chart, legend, series, colour_of, plottable)
    })
}

/// Lines on a linear x axis and a logarithmic y axis.
pub fn lin_log(
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
) -> anyhow::Result<String> {
    let ok = |p: &[f32; 2]| p[0].is_finite() && p[1].is_finite() && p[1] > 0.0;
    let x = padded(kept(series, ok).map(|p| p[0]));
    let y = decades(kept(series, ok).map(|p| p[1]));
    // Past the palette's first round, lines are dashed.
    let colour_of = |i: usize| (COLOURS[i % COLOURS.len()], i >= COLOURS.len());
    svg_of(|plot, legend| {
        let mut chart = axes(plot, title, [x_label, y_label], x, log_axis(y))?;
        lines(&mut chart, legend, series, colour_of, ok)
    })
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

/// Where a point's label goes: right or left of it, above or below, the
/// first spot whose box overlaps no label placed so far (else the first);
/// the box is remembered. Returns the label's baseline (x, y) and which side of it x is on.
fn label_spot(placed: &mut Vec<[f32; 4]>, x: f32, y: f32, label: &str) -> (f32, f32, HPos) {
    let (w, h) = (label.chars().count() as f32 * 6.2 + 4.0, 11.0);
    let spots = [
        (x + 8.0, y - 4.0, HPos::Left),
        (x + 8.0, y + 12.0, HPos::Left),
        (x - 8.0, y - 4.0, HPos::Right),
        (x - 8.0, y + 12.0, HPos::Right),
        (x + 8.0, y - 16.0, HPos::Left),
        (x - 8.0, y + 24.0, HPos::Right),
    ];
    let boxed = |(lx, ly, anchor): (f32, f32, HPos)| {
        let x0 = if matches!(anchor, HPos::Right) {
            lx - w
        } else {
            lx
        };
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
/// better, with the Pareto front ringed and joined by a dashed line. Values
/// at or below 0 are drawn at `floor` (said in the title).
pub fn pareto(
    title: &str,
    x_label: &str,
    y_label: &str,
    points: &[Point],
    floor: f32,
) -> anyhow::Result<String> {
    let at = |p: &Point| (p.x.max(floor), p.y.max(floor));
    let shown: Vec<usize> = (0..points.len())
        .filter(|&i| points[i].x.is_finite() && points[i].y.is_finite())
        .collect();
    let x = decades(shown.iter().map(|&i| at(&points[i]).0));
    let y = decades(shown.iter().map(|&i| at(&points[i]).1));
    let front = pareto_front(points);
    let title = format!("{title} (values under {floor} drawn at {floor})");
    svg_of(|plot, legend| {
        let mut chart = axes(plot, &title, [x_label, y_label], log_axis(x), log_axis(y))?;
        let line: Vec<(f32, f32)> = front.iter().map(|&i| at(&points[i])).collect();
        draw_dashed(&chart, &line, FRONT)?;
        // Labels keep clear of every point's ring as well as of each other.
        let mut placed: Vec<[f32; 4]> = shown
            .iter()
            .map(|&i| {
                let (x, y) = chart.backend_coord(&at(&points[i]));
                let (x, y) = (x as f32, y as f32);
                [x - 7.0, y - 7.0, x + 7.0, y + 7.0]
            })
            .collect();
        for &i in &shown {
            let p = at(&points[i]);
            let on_front = front.contains(&i);
            let fill = if on_front { FRONT } else { COLOURS[0] };
            drawn(chart.draw_series(std::iter::once(Circle::new(p, 4, fill.filled()))))?;
            if on_front {
                drawn(chart.draw_series(std::iter::once(Circle::new(
                    p,
                    7,
                    FRONT.stroke_width(1),
                ))))?;
            }
            let (px, py) = chart.backend_coord(&p);
            let (lx, ly, side) = label_spot(&mut placed, px as f32, py as f32, &points[i].label);
            let font = (FONT, 10)
                .into_font()
                .color(&BLACK)
                .pos(Pos::new(side, VPos::Bottom));
            drawn(plot.draw(&Text::new(
                points[i].label.clone(),
                (lx as i32, ly as i32),
                font,
            )))?;
        }
        if !front.is_empty() {
            let font = (FONT, 12).into_font().color(&FRONT);
            drawn(legend.draw(&Text::new("ringed, dashed:", (10, 30), font.clone())))?;
            drawn(legend.draw(&Text::new("the Pareto front", (10, 46), font)))?;
        }
        Ok(())
    })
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

/// The `points` attribute of an SVG element's text (tests).
#[cfg(test)]
fn points_of(element: &str) -> &str {
    let tail = element
        .split("points=\"")
        .nth(1)
        .expect("a points attribute");
    tail.split('"').next().unwrap_or(tail)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn line(name: &str, points: Vec<[f32; 2]>) -> Series {
        Series {
            name: name.into(),
            points,
            dashed: false,
        }
    }

    /// The PNG is the SVG's size times the scale, white with the first
    /// series' colour along its line.
    #[test]
    fn png_draws_the_lines() {
        let svg = log_log(
            "t",
            "x",
            "y",
            &[line("a", vec![[1.0, 1.0], [100.0, 100.0]])],
        )
        .unwrap();
        let bytes = png(&svg, 2.0).unwrap();
        let img = resvg::tiny_skia::Pixmap::decode_png(&bytes).unwrap();
        assert_eq!((img.width(), img.height()), (SIZE.0 * 2, SIZE.1 * 2));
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

    /// The stroke colour of line `i` as plotters writes it.
    fn rgb(c: RGBColor) -> String {
        format!("#{:02X}{:02X}{:02X}", c.0, c.1, c.2)
    }

    #[test]
    fn chart_has_a_line_per_series_and_skips_bad_points() {
        let svg = log_log(
            "t <1>",
            "x",
            "y",
            &[
                line(
                    "a",
                    vec![[1.0, 10.0], [10.0, 1.0], [0.0, 5.0], [f32::NAN, 1.0]],
                ),
                line("b & c", vec![[2.0, 3.0], [4.0, 5.0]]),
            ],
        )
        .unwrap();
        assert!(
            svg.contains("t &lt;1&gt;") && svg.contains("b &amp; c"),
            "{svg}"
        );
        // Each series' polyline, in its colour, through its plottable points.
        for (i, n) in [(0, 2), (1, 2)] {
            let colour = rgb(COLOURS[i]);
            let poly = svg
                .lines()
                .find(|l| l.contains("<polyline") && l.contains(&colour))
                .unwrap_or_else(|| panic!("no line in {colour}: {svg}"));
            assert_eq!(points_of(poly).split_whitespace().count(), n, "{poly}");
        }
        assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
    }

    #[test]
    fn a_bound_takes_its_series_colour() {
        let mut bound = line("bound: a (theory)", vec![[1.0, 2.0], [10.0, 20.0]]);
        bound.dashed = true;
        let svg = log_log(
            "t",
            "x",
            "y",
            &[
                line("z", vec![[1.0, 1.0], [2.0, 2.0]]),
                line("a", vec![[1.0, 3.0], [5.0, 9.0]]),
                bound,
            ],
        )
        .unwrap();
        // Dashes are short paths in the second solid series' colour.
        let red = rgb(COLOURS[1]);
        assert!(svg.matches(&red).count() > 4, "{svg}");
    }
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
        let svg = pareto("t", "ms", "error", &points, 0.01).unwrap();
        assert!(svg.starts_with("<svg") && svg.contains("Pareto front"));
        assert_eq!(svg.matches("r=\"7\"").count(), 3, "three points ringed");
        assert_eq!(svg.matches("r=\"4\"").count(), 5, "every point drawn");
        for p in &points {
            assert!(svg.contains(&escape(&p.label)), "{}", p.label);
        }
    }

    #[test]
    fn dashes_are_never_shorter_than_a_pixel() {
        // 10.4 px: one whole dash, then a gap, then 0.4 px that is left out.
        assert_eq!(
            dashes(&[(0.0, 0.0), (10.4, 0.0)], 6.0, 4.0),
            vec![[(0, 0), (6, 0)]]
        );
        // Round a corner the dash carries on: 3 px before it, 3 after.
        let d = dashes(&[(0.0, 0.0), (3.0, 0.0), (3.0, 20.0)], 6.0, 4.0);
        assert_eq!(d[0], [(0, 0), (3, 0)]);
        assert_eq!(d[1], [(3, 0), (3, 3)]);
        assert_eq!(d[2], [(3, 7), (3, 13)]);
        for seg in &d {
            assert!(seg[0] != seg[1]);
        }
    }

    #[test]
    fn charts_hold_no_line_of_no_length() {
        // Two front points drawn ever farther apart, in steps well under a
        // pixel, so that some gap ends a fraction of a pixel before the line
        // does (plotters' own dashes then end on one of no length).
        for k in 0..300 {
            let t = 1.0 + k as f32 / 600.0;
            let points = [pt("a", 2.0, 5.0), pt("b", 2.0 * t, 5.0 / t)];
            let svg = pareto("t", "ms", "error", &points, 0.01).unwrap();
            for line in svg.split("<polyline").skip(1) {
                let pts = points_of(line);
                let mut distinct: Vec<&str> = pts.split_whitespace().collect();
                distinct.dedup();
                assert!(distinct.len() > 1, "step {k}: a line of no length: {pts}");
            }
        }
    }

    #[test]
    fn linear_axes_hold_their_ends() {
        let r = padded([60.0f32, 85.0].into_iter());
        assert!(r.start < 60.0 && r.end > 85.0);
        assert_eq!(decades([0.5f32, 20.0, -1.0].into_iter()), 0.1..100.0);
        let svg = lin_log(
            "s",
            "angle (°)",
            "reads/px",
            &[Series {
                name: "pom".into(),
                points: vec![[60.0, 20.0], [85.0, 40.0]],
                dashed: false,
            }],
        )
        .unwrap();
        assert!(svg.contains("<polyline") && svg.contains("angle (°)"));
    }

    #[test]
    fn ticks_are_short() {
        assert_eq!(tick(1.0), "1");
        assert_eq!(tick(0.25), "0.25");
        assert_eq!(tick(12.5), "12.5");
        assert_eq!(tick(200.0), "200");
        assert_eq!(tick(0.0001), "1e-4");
    }
}
