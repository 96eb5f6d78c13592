//! The report's Markdown as HTML, for the gallery's index: headings,
//! paragraphs, tables, inline code, emphasis and links; image lines are
//! left out (the index shows the images itself).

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

/// `md` as an HTML fragment.
pub fn to_html(md: &str) -> String {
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
            out.push_str(&table_html(&table));
            table.clear();
        }
        if t.is_empty() || t.starts_with("![") {
            flush_paragraph(&mut paragraph, &mut out);
        } else if let Some((level, text)) = heading(t) {
            flush_paragraph(&mut paragraph, &mut out);
            out.push_str(&format!("<h{level}>{}</h{level}>\n", inline(text)));
        } else {
            paragraph.push(t);
        }
    }
    flush_paragraph(&mut paragraph, &mut out);
    if !table.is_empty() {
        out.push_str(&table_html(&table));
    }
    out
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

/// A Markdown table (header, rule, rows) as an HTML table.
fn table_html(rows: &[&str]) -> String {
    let mut h = String::from("<table class=\"data\">\n");
    for (i, row) in rows.iter().enumerate() {
        let c = cells(row);
        if c.iter()
            .all(|x| !x.is_empty() && x.chars().all(|ch| "-: ".contains(ch)))
        {
            continue;
        }
        let tag = if i == 0 { "th" } else { "td" };
        h.push_str("<tr>");
        for x in c {
            h.push_str(&format!("<{tag}>{}</{tag}>", inline(x)));
        }
        h.push_str("</tr>\n");
    }
    h.push_str("</table>\n");
    h
}

/// Escapes `s` and renders `code`, **bold**, *emphasis* and [links](href).
fn inline(s: &str) -> String {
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
        let h = to_html(md);
        assert!(h.contains("<h3>Shadows &lt;on&gt; city</h3>"), "{h}");
        assert!(h.contains(
            "<p>A <code>code</code> and <b>bold</b> <a href=\"a.svg\">link</a> line continues.</p>"
        ), "{h}");
        assert!(!h.contains("c.png"), "image lines are left out: {h}");
        assert!(h.contains("<tr><th>a</th><th>b</th></tr>"), "{h}");
        assert!(
            h.contains("<tr><td>1 &amp; 2</td><td><i>x</i></td></tr>"),
            "{h}"
        );
        assert!(!h.contains("---"), "{h}");
    }
}
