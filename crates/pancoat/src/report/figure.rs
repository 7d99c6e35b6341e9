//! One figure of the report: its heading, body and caption, made from a
//! chart (inline SVG) or from pictures (inline PNG).

use std::fmt::Write as _;

use anyhow::Result;
use pancoat_coating::SetupResult;

use super::plots::{Chart, Series};

/// One figure of the page: its heading, its body (inline SVG or images)
/// and its caption, all HTML (any user-supplied part escaped where the
/// figure is made, e.g. the tablet's name in the tablet's caption).
pub(super) struct Figure {
    pub(super) title: String,
    pub(super) caption: String,
    pub(super) body: String,
}

impl Figure {
    /// The figure as HTML, with the element id `id`.
    pub(super) fn html(&self, id: &str) -> String {
        format!(
            "<figure class=\"fig\" id=\"{id}\"><h3>{}</h3>{}<figcaption>{}</figcaption></figure>",
            self.title, self.body, self.caption
        )
    }
}

pub(super) fn svg_figure(title: &str, caption: &str, chart: &Chart) -> Result<Figure> {
    Ok(Figure {
        title: title.into(),
        caption: caption.into(),
        body: chart.to_svg(720, 420)?,
    })
}

pub(super) fn image_figure(title: &str, caption: &str, uris: &[(String, String)]) -> Figure {
    let mut body = String::from("<div class=\"row\">");
    for (label, uri) in uris {
        let _ = write!(
            body,
            "<div class=\"pic\"><img alt=\"{label}\" src=\"{uri}\"><div>{label}</div></div>",
            label = escape(label)
        );
    }
    body.push_str("</div>");
    Figure {
        title: title.into(),
        caption: caption.into(),
        body,
    }
}

pub(super) fn chart(title: &str, x: &str, y: &str, series: Vec<Series>) -> Chart {
    Chart {
        title: title.into(),
        x_label: x.into(),
        y_label: y.into(),
        series,
        log_x: false,
    }
}

pub(super) fn label(setup: &SetupResult) -> String {
    format!("{:.0} deg", setup.spray_angle_deg)
}

/// `text` with the HTML special characters escaped, for text and for
/// attribute values alike: every string that comes from the user or from a
/// file (tablet and file names, config values) goes through it where it is
/// put into the page.
pub(super) fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            _ => out.push(c),
        }
    }
    out
}
