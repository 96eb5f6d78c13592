//! The report's Markdown as HTML, for the gallery's index: headings,
//! paragraphs, sortable tables, charts as figures, inline code, emphasis
//! and links.

use super::chart::escape;

/// A Markdown table: the header row, the rule and a row for each of `rows`
/// (cells as written).
pub fn table(head: &[&str], rows: impl IntoIterator<Item = Vec<String>>) -> String {
    let mut t = format!("| {} |\n|{}\n", head.join(" | "), "---|".repeat(head.len()));
    for row in rows {
        t.push_str(&format!("| {} |\n", row.join(" | ")));
    }
    t
}

/// Body rows a table shows before it collapses behind its summary.
pub const LONG_TABLE: usize = 20;

/// The columns that name a row; the others hold its measurements.
const KEY_COLUMNS: &[&str] = &[
    "sun azimuth",
    "height field",
    "scene",
    "technique",
    "preset",
    "angle",
    "light elevation",
    "camera elevation",
];

/// The HTML id of a table row: its key cells (see [`KEY_COLUMNS`]) and a
/// hash of its table's header, so that two tables with the same keys do
/// not share ids.
pub fn row_id<H: AsRef<str>, C: AsRef<str>>(head: &[H], cells: &[C]) -> String {
    let mut hash: u32 = 0x811c_9dc5;
    for b in head.iter().flat_map(|h| h.as_ref().bytes().chain([b'|'])) {
        hash = (hash ^ u32::from(b)).wrapping_mul(0x0100_0193);
    }
    let keys: Vec<&str> = head
        .iter()
        .zip(cells)
        .filter(|(h, _)| KEY_COLUMNS.contains(&h.as_ref()))
        .map(|(_, c)| c.as_ref())
        .collect();
    format!("row-{}-{:06x}", slug(&keys.join(" ")), hash & 0xff_ffff)
}

/// `s` in lower-case letters and digits, each other run a single dash.
pub fn slug(s: &str) -> String {
    let mut out = String::new();
    for c in s.chars() {
        if c.is_ascii_alphanumeric() {
            out.push(c.to_ascii_lowercase());
        } else if !out.ends_with('-') {
            out.push('-');
        }
    }
    out.trim_matches('-').to_string()
}

/// `md` as an HTML fragment. Tables sort by any column (the page's script)
/// and give each row an id ([`row_id`]); one longer than [`LONG_TABLE`]
/// collapses, and shows the rows named in `cited` above it. An image line,
/// `![caption](chart.png) ([SVG](chart.svg))`, becomes a figure: the SVG
/// with the PNG as fallback, and its caption.
pub fn to_html(md: &str, cited: &[String]) -> String {
    let mut out = String::new();
    let mut paragraph: Vec<&str> = Vec::new();
    let mut table: Vec<&str> = Vec::new();
    let flush_paragraph = |p: &mut Vec<&str>, out: &mut String| {
        if !p.is_empty() {
            out.push_str(&format!("<p>{}</p>\n", inline(&p.join(" "))));
            p.clear();
        }
    };
    for line in md.lines() {
        let t = line.trim();
        if t.starts_with('|') {
            flush_paragraph(&mut paragraph, &mut out);
            table.push(t);
            continue;
        }
        if !table.is_empty() {
            out.push_str(&table_html(&table, cited));
            table.clear();
        }
        if t.is_empty() {
            flush_paragraph(&mut paragraph, &mut out);
        } else if let Some(figure) = figure_html(t) {
            flush_paragraph(&mut paragraph, &mut out);
            out.push_str(&figure);
        } else if let Some((level, text)) = heading(t) {
            flush_paragraph(&mut paragraph, &mut out);
            out.push_str(&format!("<h{level}>{}</h{level}>\n", inline(text)));
        } else {
            paragraph.push(t);
        }
    }
    flush_paragraph(&mut paragraph, &mut out);
    if !table.is_empty() {
        out.push_str(&table_html(&table, cited));
    }
    out
}

/// Escaped for an attribute's value.
pub fn attr(s: &str) -> String {
    escape(s).replace('"', "&quot;")
}

/// A chart's image line as a figure (id `fig-STEM`): its SVG where the line
/// links one, the PNG as fallback, the alt text as caption.
fn figure_html(t: &str) -> Option<String> {
    let body = t.strip_prefix("![")?;
    let close = body.find("](")?;
    let caption = &body[..close];
    let rest = &body[close + 2..];
    let src = &rest[..rest.find(')')?];
    let stem = src.rsplit('/').next()?.split('.').next()?;
    let svg = rest
        .split("[SVG](")
        .nth(1)
        .and_then(|r| r.split(')').next());
    let picture = match svg {
        Some(svg) => format!(
            "<a href=\"{0}\"><picture><source srcset=\"{0}\" type=\"image/svg+xml\"><img src=\"{1}\" alt=\"{2}\"></picture></a>",
            attr(svg),
            attr(src),
            attr(caption)
        ),
        None => format!(
            "<a href=\"{0}\"><img src=\"{0}\" alt=\"{1}\"></a>",
            attr(src),
            attr(caption)
        ),
    };
    Some(format!(
        "<figure class=\"chart\" id=\"fig-{}\">{picture}<figcaption>{}</figcaption></figure>\n",
        slug(stem),
        inline(caption)
    ))
}

fn heading(t: &str) -> Option<(usize, &str)> {
    let level = t.chars().take_while(|c| *c == '#').count();
    (1..=6)
        .contains(&level)
        .then(|| t[level..].strip_prefix(' '))
        .flatten()
        .map(|text| (level + 1, text))
}

fn cells(row: &str) -> Vec<&str> {
    let inner = row.trim().trim_start_matches('|').trim_end_matches('|');
    inner.split('|').map(str::trim).collect()
}

/// A Markdown table (header, rule, rows) as a sortable HTML table, rows
/// with ids; a long one behind `<details>`, after the rows of it that
/// `cited` names.
fn table_html(rows: &[&str], cited: &[String]) -> String {
    let is_rule = |c: &[&str]| {
        c.iter()
            .all(|x| !x.is_empty() && x.chars().all(|ch| "-: ".contains(ch)))
    };
    let mut parsed = rows.iter().map(|r| cells(r));
    let Some(head) = parsed.next() else {
        return String::new();
    };
    let body: Vec<Vec<&str>> = parsed.filter(|c| !is_rule(c)).collect();
    let row_html = |c: &[&str], id: Option<&str>| {
        let mut h = match id {
            Some(id) => format!("<tr id=\"{}\">", attr(id)),
            None => "<tr>".to_string(),
        };
        for x in c {
            h.push_str(&format!("<td>{}</td>", inline(x)));
        }
        h + "</tr>\n"
    };
    let head_html: String = head
        .iter()
        .map(|x| format!("<th>{}</th>", inline(x)))
        .collect();
    let mut ids: Vec<String> = Vec::new();
    let mut full = format!(
        "<div class=\"scroll\"><table class=\"data sortable\">\n<thead><tr>{head_html}</tr></thead><tbody>\n"
    );
    let mut picked = String::new();
    for c in &body {
        let mut id = row_id(&head, c);
        if ids.contains(&id) {
            id = format!("{id}-{}", ids.len());
        }
        full.push_str(&row_html(c, Some(&id)));
        if cited.contains(&id) {
            picked.push_str(&row_html(c, None));
        }
        ids.push(id);
    }
    full.push_str("</tbody></table></div>\n");
    if body.len() <= LONG_TABLE {
        return full;
    }
    let summary = if picked.is_empty() {
        format!("All {} rows", body.len())
    } else {
        format!(
            "All {} rows (above: the ones the findings cite)",
            body.len()
        )
    };
    let picked = if picked.is_empty() {
        String::new()
    } else {
        format!("<div class=\"scroll\"><table class=\"data picked\">\n<thead><tr>{head_html}</tr></thead><tbody>\n{picked}</tbody></table></div>\n")
    };
    format!("{picked}<details><summary>{summary}</summary>\n{full}</details>\n")
}

/// Escapes `s` and renders `code`, **bold**, *emphasis* and [links](href).
pub fn inline(s: &str) -> String {
    let mut out = String::new();
    let mut rest = s;
    while let Some(i) = rest.find(['`', '[', '*']) {
        out.push_str(&escape(&rest[..i]));
        let tail = &rest[i..];
        let (html, used) = if let Some(body) = tail.strip_prefix('`') {
            match body.find('`') {
                Some(j) => (format!("<code>{}</code>", escape(&body[..j])), j + 2),
                None => (escape("`"), 1),
            }
        } else if let Some(body) = tail.strip_prefix("**") {
            match body.find("**") {
                Some(j) => (format!("<b>{}</b>", inline(&body[..j])), j + 4),
                None => (escape("**"), 2),
            }
        } else if let Some(body) = tail.strip_prefix('*') {
            match body.find('*') {
                Some(j) if j > 0 => (format!("<i>{}</i>", inline(&body[..j])), j + 2),
                _ => (escape("*"), 1),
            }
        } else {
            link(tail).unwrap_or_else(|| (escape("["), 1))
        };
        out.push_str(&html);
        rest = &tail[used..];
    }
    out.push_str(&escape(rest));
    out
}

/// `[text](href)` at the start of `s`: its HTML and length.
fn link(s: &str) -> Option<(String, usize)> {
    let close = s.find("](")?;
    let end = s[close..].find(')')? + close;
    let (text, href) = (&s[1..close], &s[close + 2..end]);
    Some((
        format!("<a href=\"{}\">{}</a>", escape(href), inline(text)),
        end + 1,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tables_headings_and_inline_markup_become_html() {
        let md = "## Shadows <on> city\n\nA `code` and **bold** [link](a.svg) line\ncontinues.\n\n![chart](c.png)\n| a | b |\n|---|---|\n| 1 & 2 | *x* |\n";
        let h = to_html(md, &[]);
        assert!(h.contains("<h3>Shadows &lt;on&gt; city</h3>"), "{h}");
        assert!(h.contains(
            "<p>A <code>code</code> and <b>bold</b> <a href=\"a.svg\">link</a> line continues.</p>"
        ), "{h}");
        assert!(
            h.contains("<figure class=\"chart\" id=\"fig-c\"><a href=\"c.png\"><img src=\"c.png\" alt=\"chart\"></a><figcaption>chart</figcaption></figure>"),
            "{h}"
        );
        assert!(
            h.contains("<thead><tr><th>a</th><th>b</th></tr></thead>"),
            "{h}"
        );
        let id = row_id(&["a", "b"], &["1 & 2", "*x*"]);
        assert!(
            h.contains(&format!(
                "<tr id=\"{id}\"><td>1 &amp; 2</td><td><i>x</i></td></tr>"
            )),
            "{h}"
        );
        assert!(!h.contains("---"), "{h}");
    }

    #[test]
    fn rows_are_named_by_their_key_cells_and_their_table() {
        let head = ["scene", "technique", "misclassified %"];
        let a = row_id(&head, &["city, point light", "pcf 5x5", "1.00"]);
        assert!(a.starts_with("row-city-point-light-pcf-5x5-"), "{a}");
        assert_eq!(a, row_id(&head, &["city, point light", "pcf 5x5", "2.00"]));
        let other = ["scene", "technique", "suns"];
        assert_ne!(a, row_id(&other, &["city, point light", "pcf 5x5", "8"]));
    }

    #[test]
    fn long_tables_collapse_after_the_rows_they_cite() {
        let rows: Vec<Vec<String>> = (0..LONG_TABLE + 1)
            .map(|i| vec![format!("t{i}"), i.to_string()])
            .collect();
        let md = table(&["technique", "value"], rows);
        let cited = row_id(&["technique", "value"], &["t3", "3"]);
        let h = to_html(&md, std::slice::from_ref(&cited));
        let details = h.find("<details>").expect("collapsed");
        let picked = h.find("<td>t3</td>").expect("the cited row");
        assert!(picked < details, "{h}");
        assert!(
            h[details..].contains(&format!("<tr id=\"{cited}\">")),
            "{h}"
        );
        assert_eq!(h.matches("<td>t4</td>").count(), 1, "{h}");
        let short = to_html(&table(&["technique"], [vec!["t".to_string()]]), &[]);
        assert!(!short.contains("<details>"), "{short}");
    }

    #[test]
    fn charts_become_figures_with_the_svg_first() {
        let h = to_html("![Lower is better.](a-b.png) ([SVG](a-b.svg))\n", &[]);
        assert!(h.contains("<figure class=\"chart\" id=\"fig-a-b\">"), "{h}");
        assert!(
            h.contains("<source srcset=\"a-b.svg\" type=\"image/svg+xml\"><img src=\"a-b.png\""),
            "{h}"
        );
        assert!(
            h.contains("<figcaption>Lower is better.</figcaption>"),
            "{h}"
        );
    }
}
