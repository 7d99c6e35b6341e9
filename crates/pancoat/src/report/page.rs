//! The report page: its figures in order, its head with the style sheet,
//! and the render check (both kept as assets, `assets/report.css` and
//! `assets/render-check.js`, one rule or statement per line; the page holds
//! each as one line).

use std::fmt::Write as _;

use anyhow::Result;
use pancoat_coating::SpraySetup;

use super::charts::{
    cov_figure, ratio_against_sample_ratio, ratio_over_time, ray_count_figure, rsd_against_alpha,
    rsd_comparison, rsd_surface, sample_ratio_over_samples, tablet_histograms,
};
use super::figure::escape;
use super::pictures::{average_tablet_figure, bed_figure, pan_figure, tablet_figure};
use super::tables::{clearance_table, provenance_table, spray_table, summary_table, verdict};
use super::ReportInput;

/// The report's style sheet.
const STYLE: &str = include_str!("../../assets/report.css");

/// A script that, once the page has loaded, marks every figure whose SVG or
/// images actually rendered (non-zero size) and writes a summary line; the
/// browser check (`validation/check_report.sh`) reads it from the DOM.
const RENDER_CHECK: &str = include_str!("../../assets/render-check.js");

/// An asset's lines joined into one.
fn one_line(asset: &str) -> String {
    asset.lines().collect()
}

pub(super) fn page_head() -> String {
    format!(
        "<!DOCTYPE html><html lang=\"en\"><head><meta charset=\"utf-8\">\
         <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\"><title>pancoat report</title>\
         <style>{}</style></head><body>",
        one_line(STYLE)
    )
}

pub(super) fn render_check() -> String {
    format!(
        "<p id=\"render-check\"></p><script>{}</script>",
        one_line(RENDER_CHECK)
    )
}

/// Builds the whole self-contained HTML page.
pub fn html(input: &ReportInput<'_>) -> Result<String> {
    let mut figures = vec![tablet_figure(input)?];
    for k in 0..input.results.coating.setups.len() {
        figures.push(bed_figure(input, k)?);
    }
    if let Some(pan) = input.pan {
        figures.push(pan_figure(input, pan));
    }
    figures.push(average_tablet_figure(input)?);
    figures.push(ratio_over_time(input)?);
    figures.push(sample_ratio_over_samples(input)?);
    figures.push(ratio_against_sample_ratio(input)?);
    figures.push(rsd_against_alpha(input)?);
    figures.push(rsd_surface(input)?);
    figures.push(rsd_comparison(input)?);
    if !input.results.ray_study.is_empty() {
        figures.push(ray_count_figure(input)?);
    }
    figures.push(cov_figure(input)?);
    figures.extend(tablet_histograms(input)?);
    let setups: Vec<SpraySetup> = input
        .results
        .coating
        .setups
        .iter()
        .map(|s| s.setup.clone())
        .collect();
    let mut page = page_head();
    let _ = write!(
        page,
        "<h1>pancoat coating report: {} tablets</h1><h2>What it means</h2>{}<h2>Results</h2>{}\
         <h2>Nozzle clearance</h2><p>Tablets whose bounding sphere reaches the plane of the nozzle \
         (perpendicular to the spray) are clipped by the image method, which then sees through them \
         (docs/coating.md, \"Nozzle clearance\").</p>{}<h2>Set-up and provenance</h2>{}{}",
        escape(&input.tablet.name),
        verdict(input),
        summary_table(input),
        clearance_table(input),
        provenance_table(input),
        spray_table(&setups)
    );
    for (k, f) in figures.iter().enumerate() {
        page.push_str(&f.html(&format!("fig{k}")));
    }
    page.push_str(&render_check());
    page.push_str("</body></html>\n");
    Ok(page)
}
