//! The design report (`report.html` of `pancoat design`): per tablet shape, a map of the best
//! spray angle over pan speed and fill with the Froude number in each cell,
//! the cap-to-band ratio against spray angle of every point, and a table a
//! process engineer can act on.

use std::fmt::Write as _;

use anyhow::Result;
use pancoat_geometry::ShapeName;

use super::figure::{chart, escape, svg_figure, Figure};
use super::page::{page_head, render_check};
use super::plots::Series;
use crate::results::design::{DesignPoint, DesignResults};

/// The colour of a best angle on the map's scale (20 deg blue .. 70 deg red).
fn angle_colour(angle_deg: f64) -> String {
    let f = ((angle_deg - 20.0) / 50.0).clamp(0.0, 1.0);
    let (r, g, b) = (
        40.0 + 200.0 * f,
        90.0 + 60.0 * (1.0 - (2.0 * f - 1.0).abs()),
        230.0 - 190.0 * f,
    );
    format!("rgb({:.0},{:.0},{:.0})", r, g, b)
}

/// The map of one shape (and friction): a cell per speed and fill.
fn map_svg(points: &[&DesignPoint], speeds: &[f64], counts: &[usize]) -> String {
    let replicas = points.iter().any(|p| !p.sweep.replica_crossings.is_empty());
    let cell_h = if replicas { 78.0 } else { 60.0 };
    let (cell_w, left, top) = (140.0, 90.0, 30.0);
    let width = left + cell_w * speeds.len() as f64 + 10.0;
    let height = top + cell_h * counts.len() as f64 + 40.0;
    let mut svg = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"design-map\" width=\"{width:.0}\" height=\"{height:.0}\" \
         viewBox=\"0 0 {width:.0} {height:.0}\" font-family=\"sans-serif\" font-size=\"12\">"
    );
    for (i, speed) in speeds.iter().enumerate() {
        let x = left + cell_w * (i as f64 + 0.5);
        let _ = write!(
            svg,
            "<text x=\"{x:.0}\" y=\"{:.0}\" text-anchor=\"middle\">{speed} rpm</text>",
            top + cell_h * counts.len() as f64 + 18.0
        );
    }
    for (j, count) in counts.iter().enumerate() {
        // The largest fill at the top.
        let y = top + cell_h * (counts.len() - 1 - j) as f64;
        let _ = write!(
            svg,
            "<text x=\"{:.0}\" y=\"{:.0}\" text-anchor=\"end\">{count} tablets</text>",
            left - 6.0,
            y + cell_h / 2.0 + 4.0
        );
        for (i, speed) in speeds.iter().enumerate() {
            let x = left + cell_w * i as f64;
            let point = points
                .iter()
                .find(|p| p.spec.speed_rpm == *speed && p.spec.tablet_count == *count);
            let (fill, line) = match point.and_then(|p| p.best_angle_deg.map(|a| (p, a))) {
                Some((p, angle)) => (
                    angle_colour(angle),
                    format!(
                        "{angle:.1} &#177; {:.1} deg",
                        p.best_angle_uncertainty_deg.unwrap_or(f64::NAN)
                    ),
                ),
                None => ("#ddd".to_string(), "no crossing".to_string()),
            };
            let froude = point.map_or(String::new(), |p| format!("Fr {:.4}", p.froude_number));
            // With replicas, each one's own crossing: the spread behind the mean.
            let each = point.map_or(String::new(), |p| {
                p.sweep
                    .replica_crossings
                    .iter()
                    .map(|c| {
                        c.first()
                            .map_or("none".to_string(), |c| format!("{:.0}", c.spray_angle_deg))
                    })
                    .collect::<Vec<_>>()
                    .join(", ")
            });
            if !each.is_empty() {
                let _ = write!(
                    svg,
                    "<text x=\"{:.0}\" y=\"{:.0}\" text-anchor=\"middle\" font-size=\"10\" class=\"replicas\">each: {each}</text>",
                    x + cell_w / 2.0,
                    y + cell_h / 2.0 + 30.0
                );
            }
            let _ = write!(
                svg,
                "<rect x=\"{x:.0}\" y=\"{y:.0}\" width=\"{cell_w:.0}\" height=\"{cell_h:.0}\" fill=\"{fill}\" stroke=\"#fff\"/>\
                 <text x=\"{:.0}\" y=\"{:.0}\" text-anchor=\"middle\" font-weight=\"bold\">{line}</text>\
                 <text x=\"{:.0}\" y=\"{:.0}\" text-anchor=\"middle\">{froude}</text>",
                x + cell_w / 2.0,
                y + cell_h / 2.0 - 2.0,
                x + cell_w / 2.0,
                y + cell_h / 2.0 + 14.0
            );
        }
    }
    svg.push_str("</svg>");
    svg
}

fn group_title(shape: ShapeName, friction: Option<f64>) -> String {
    match friction {
        Some(mu) => format!("{} tablet, friction {mu}", shape.as_str()),
        None => format!("{} tablet", shape.as_str()),
    }
}

/// The points of one shape and friction, in grid order.
fn groups(results: &DesignResults) -> Vec<(ShapeName, Option<f64>, Vec<&DesignPoint>)> {
    let mut groups: Vec<(ShapeName, Option<f64>, Vec<&DesignPoint>)> = Vec::new();
    for point in &results.points {
        let key = (point.spec.shape, point.spec.friction);
        match groups.iter_mut().find(|g| (g.0, g.1) == key) {
            Some(group) => group.2.push(point),
            None => groups.push((key.0, key.1, vec![point])),
        }
    }
    groups
}

fn ratio_chart(title: &str, points: &[&DesignPoint]) -> Result<Figure> {
    let mut series: Vec<Series> = points
        .iter()
        .map(|p| {
            Series::line(
                format!("{} rpm, {} tablets", p.spec.speed_rpm, p.spec.tablet_count),
                p.sweep
                    .points
                    .iter()
                    .map(|s| (s.spray_angle_deg, s.thickness_ratio))
                    .collect(),
            )
        })
        .collect();
    if let (Some(first), Some(last)) = (
        points.first().and_then(|p| p.sweep.points.first()),
        points.first().and_then(|p| p.sweep.points.last()),
    ) {
        series.push(Series::reference(
            "caps and bands equal",
            vec![(first.spray_angle_deg, 1.0), (last.spray_angle_deg, 1.0)],
        ));
    }
    let chart = chart(
        &format!("Cap-to-band thickness ratio against spray angle: {title}"),
        "spray angle (deg)",
        "mu_c / mu_b",
        series,
    );
    svg_figure(
        &format!("The ratio against spray angle: {}", escape(title)),
        "Each point's cap-to-band thickness ratio of the average tablet (Eqs. 19-21) at every spray \
         angle of the sweep; where it crosses 1 caps and bands coat equally.",
        &chart,
    )
}

fn table(results: &DesignResults) -> String {
    let mut html = String::from(
        "<table><tr><th>shape</th><th>speed (rpm)</th><th>tablets</th><th>friction</th>\
         <th>Froude number</th><th>best spray angle (deg)</th><th>+- (deg)</th>\
         <th>inter-tablet CoV there</th><th>crossings of 1</th></tr>",
    );
    let number =
        |v: Option<f64>, digits: usize| v.map_or("-".to_string(), |v| format!("{v:.digits$}"));
    for p in &results.points {
        let _ = write!(
            html,
            "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{:.4}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
            p.spec.shape.as_str(),
            p.spec.speed_rpm,
            p.spec.tablet_count,
            number(p.spec.friction, 2),
            p.froude_number,
            number(p.best_angle_deg, 1),
            number(p.best_angle_uncertainty_deg, 1),
            number(p.inter_tablet_cov_at_best, 3),
            p.sweep.crossings.len()
        );
    }
    html.push_str("</table>");
    html
}

/// The whole page.
pub fn design_html(results: &DesignResults) -> Result<String> {
    let grid = &results.design;
    let mut page = page_head();
    let _ = write!(
        page,
        "<h1>pancoat design: the best spray angle</h1>\
         <h2>What it means</h2><p>For each tablet shape, pan speed and fill, the spray angle below \
         the horizontal at which caps and bands receive the same mean coat (the cap-to-band \
         thickness ratio of the average tablet crosses 1), with its standard uncertainty from the \
         frame-to-frame scatter. Aim the guns there to coat caps and bands alike; a steeper angle \
         favours the caps, a shallower one the bands. Cells without a crossing never reach 1 \
         between {:.0} and {:.0} degrees. The Froude number omega^2 R / g sets the bed's motion.</p>\
         <h2>Every point</h2>{}",
        grid.spray_angles_deg.first().copied().unwrap_or(f64::NAN),
        grid.spray_angles_deg.last().copied().unwrap_or(f64::NAN),
        table(results)
    );
    let mut counts = grid.tablet_counts.clone();
    counts.sort_unstable();
    counts.dedup();
    let mut speeds = grid.speeds_rpm.clone();
    speeds.sort_by(f64::total_cmp);
    speeds.dedup();
    for (k, (shape, friction, points)) in groups(results).into_iter().enumerate() {
        let title = group_title(shape, friction);
        let _ = write!(
            page,
            "<figure class=\"fig\" id=\"map{k}\"><h3>The best spray angle: {}</h3>{}\
             <figcaption>Best spray angle (degrees, +- its standard uncertainty) over pan speed and \
             fill, coloured from 20 (blue) to 70 degrees (red); grey: no crossing of 1 in the \
             sweep's range. With replicas: where their mean ratio crosses 1, the uncertainty from \
             their combined standard errors, and (\"each\") every replica's own crossing.</figcaption></figure>",
            escape(&title),
            map_svg(&points, &speeds, &counts)
        );
        let figure = ratio_chart(&title, &points)?;
        page.push_str(&figure.html(&format!("ratio{k}")));
    }
    page.push_str(&render_check());
    page.push_str("</body></html>\n");
    Ok(page)
}
