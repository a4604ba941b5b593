//! Small HTML tables for Jupyter (`_repr_html_`).

/// Escapes text for HTML.
pub fn escape(s: &str) -> String {
    let mut o = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => o.push_str("&amp;"),
            '<' => o.push_str("&lt;"),
            '>' => o.push_str("&gt;"),
            '"' => o.push_str("&quot;"),
            '\'' => o.push_str("&#39;"),
            _ => o.push(c),
        }
    }
    o
}

/// A two-column table with a caption.
pub fn table(caption: &str, rows: &[(&str, String)]) -> String {
    let mut o = String::from("<table class=\"acaps\">");
    o.push_str(&format!(
        "<caption style=\"text-align:left;font-weight:bold\">{}</caption>",
        escape(caption)
    ));
    for (k, v) in rows {
        o.push_str(&format!(
            "<tr><th style=\"text-align:left\">{}</th><td style=\"text-align:left\">{}</td></tr>",
            escape(k),
            escape(v)
        ));
    }
    o.push_str("</table>");
    o
}
