//! The report's figures (numbered as in the study where they match) and the
//! HTML page that holds them.

use std::fmt::Write as _;

use anyhow::Result;
use glam::DVec3;
use pancoat_coating::analysis::rsd_cap_band;
use pancoat_coating::{SetupResult, SpraySetup};
use pancoat_geometry::{Surface, Tablet};

use super::plots::{histogram, Chart, Series};
use super::render::{coating_colour, render, tag_colour, Camera, ColouredTriangle};
use super::{PowerLaw, ReportInput};

/// The study's cap-to-band surface area ratios, for Fig. 10.
const STUDY_BETAS: [(&str, f64); 4] = [
    ("biconvex", 1.94),
    ("flat", 1.323),
    ("ellipse", 1.257),
    ("star", 1.143),
];

struct Figure {
    title: String,
    caption: String,
    body: String,
}

fn svg_figure(title: &str, caption: &str, chart: &Chart) -> Result<Figure> {
    Ok(Figure {
        title: title.into(),
        caption: caption.into(),
        body: chart.to_svg(720, 420)?,
    })
}

fn image_figure(title: &str, caption: &str, uris: &[(String, String)]) -> Figure {
    let mut body = String::from("<div class=\"row\">");
    for (label, uri) in uris {
        let _ = write!(
            body,
            "<div class=\"pic\"><img alt=\"{label}\" src=\"{uri}\"><div>{label}</div></div>"
        );
    }
    body.push_str("</div>");
    Figure {
        title: title.into(),
        caption: caption.into(),
        body,
    }
}

fn chart(title: &str, x: &str, y: &str, series: Vec<Series>) -> Chart {
    Chart {
        title: title.into(),
        x_label: x.into(),
        y_label: y.into(),
        series,
        log_x: false,
    }
}

fn label(setup: &SetupResult) -> String {
    format!("{:.0} deg", setup.spray_angle_deg)
}

fn tablet_triangles(tablet: &Tablet, colour: impl Fn(usize) -> [u8; 3]) -> Vec<ColouredTriangle> {
    (0..tablet.mesh.triangle_count())
        .map(|t| ColouredTriangle {
            corners: tablet.mesh.corners(t),
            colour: colour(t),
        })
        .collect()
}

fn tablet_views() -> [(&'static str, Camera); 2] {
    let oblique = Camera {
        view: DVec3::new(-0.5, -0.8, -1.0),
        up: DVec3::Z,
    };
    let side = Camera {
        view: DVec3::new(0.0, -1.0, -0.15),
        up: DVec3::Z,
    };
    [("from above", oblique), ("from the side", side)]
}

fn tablet_figure(input: &ReportInput<'_>) -> Result<Figure> {
    let triangles = tablet_triangles(input.tablet, |t| {
        tag_colour(input.tablet.mesh.tags[t] == Surface::Cap)
    });
    let mut uris = Vec::new();
    for (name, camera) in tablet_views() {
        uris.push((
            name.to_string(),
            render(&triangles, camera, 320).to_data_uri()?,
        ));
    }
    let areas = input.tablet.areas();
    let caption = format!(
        "The {} tablet: cap (red) {:.2} mm2, band (blue) {:.2} mm2, beta = {:.4}; {} triangles, a clump of {} spheres.",
        input.tablet.name,
        areas.cap_m2 * 1e6,
        areas.band_m2 * 1e6,
        areas.cap_band_ratio(),
        input.tablet.mesh.triangle_count(),
        input.tablet.clump.spheres.len()
    );
    Ok(image_figure("The tablet", &caption, &uris))
}

fn bed_figure(input: &ReportInput<'_>, setup_index: usize) -> Result<Figure> {
    let setup = &input.coating.setups[setup_index];
    let direction = setup.setup.geometry().direction;
    let camera = Camera {
        view: direction,
        up: direction.cross(DVec3::Z).normalize_or(DVec3::Y),
    };
    let per_tablet = input.tablet.mesh.triangle_count();
    let scale = input
        .snapshots
        .last()
        .and_then(|s| s.thickness_m.get(setup_index))
        .map(|h| h.iter().copied().fold(0.0, f64::max))
        .unwrap_or(0.0)
        .max(f64::MIN_POSITIVE);
    let mut uris = Vec::new();
    for snapshot in &input.snapshots {
        let Some(thickness) = snapshot.thickness_m.get(setup_index) else {
            continue;
        };
        let mut triangles = Vec::with_capacity(snapshot.poses.len() * per_tablet);
        for (i, pose) in snapshot.poses.iter().enumerate() {
            for t in 0..per_tablet {
                let corners = input
                    .tablet
                    .mesh
                    .corners(t)
                    .map(|c| pose.transform_point(c));
                let h = thickness.get(i * per_tablet + t).copied().unwrap_or(0.0);
                triangles.push(ColouredTriangle {
                    corners,
                    colour: coating_colour((h / scale).sqrt()),
                });
            }
        }
        let uri = render(&triangles, camera, 360).to_data_uri()?;
        uris.push((format!("t = {:.2} s", snapshot.time_s), uri));
    }
    let caption = format!(
        "The bed seen along the spray direction at {}, coloured by coating thickness (darker blue = thicker; \
         square-root scale, normalised to the thickest triangle at the last time shown), as the study's Fig. 5.",
        label(setup)
    );
    Ok(image_figure(
        &format!("Fig. 5: the bed at {}", label(setup)),
        &caption,
        &uris,
    ))
}

fn average_tablet_figure(input: &ReportInput<'_>) -> Result<Figure> {
    let mut uris = Vec::new();
    for setup in &input.coating.setups {
        let h = &setup.average_tablet.thickness_m;
        if h.len() != input.tablet.mesh.triangle_count() {
            continue;
        }
        let max = h.iter().copied().fold(0.0, f64::max).max(f64::MIN_POSITIVE);
        let triangles = tablet_triangles(input.tablet, |t| coating_colour(h[t] / max));
        for (name, camera) in tablet_views() {
            uris.push((
                format!("{} {name}", label(setup)),
                render(&triangles, camera, 260).to_data_uri()?,
            ));
        }
    }
    let caption =
        "Coating thickness on the average tablet (Eq. 19), normalised by its thickest triangle, \
                   as the study's Fig. 6.";
    Ok(image_figure("Fig. 6: the average tablet", caption, &uris))
}

fn ratio_over_time(input: &ReportInput<'_>) -> Result<Figure> {
    let mut series = Vec::new();
    let mut t_end: f64 = 0.0;
    for s in &input.coating.setups {
        let points: Vec<(f64, f64)> = s
            .series
            .time_s
            .iter()
            .copied()
            .zip(s.series.thickness_ratio.iter().copied())
            .collect();
        t_end = t_end.max(points.last().map(|p| p.0).unwrap_or(0.0));
        series.push(Series::line(label(s), points));
    }
    series.push(Series::reference("ratio 1", vec![(0.0, 1.0), (t_end, 1.0)]));
    let c = chart(
        "Cap-to-band thickness ratio of the average tablet",
        "coating time (s)",
        "mu_c / mu_b (-)",
        series,
    );
    svg_figure(
        "Fig. 7: thickness ratio over time",
        "mu_c / mu_b of the average tablet (Eqs. 19-21) as coating proceeds.",
        &c,
    )
}

fn samples_axis(s: &SetupResult) -> Vec<f64> {
    let rays = s.setup.rays_per_frame as f64;
    (1..=s.series.time_s.len())
        .map(|k| k as f64 * rays)
        .collect()
}

fn sample_ratio_over_samples(input: &ReportInput<'_>) -> Result<Figure> {
    let mut series = Vec::new();
    let mut n_end: f64 = 0.0;
    for s in &input.coating.setups {
        let x = samples_axis(s);
        n_end = n_end.max(x.last().copied().unwrap_or(0.0));
        series.push(Series::line(
            format!("{} cylinder", label(s)),
            x.iter()
                .copied()
                .zip(s.series.sample_ratio_cylinder.iter().copied())
                .collect(),
        ));
        series.push(Series::line(
            format!("{} cone", label(s)),
            x.iter()
                .copied()
                .zip(s.series.sample_ratio_cone.iter().copied())
                .collect(),
        ));
    }
    let beta = input.tablet.areas().cap_band_ratio();
    series.push(Series::reference("beta", vec![(0.0, beta), (n_end, beta)]));
    let c = chart(
        "Cap-to-band sample ratio",
        "rays of each type (-)",
        "m_c / m_b (-)",
        series,
    );
    svg_figure(
        "Fig. 8: sample ratio over samples",
        "Raw cap-to-band sample ratio m_c / m_b of the ray sampler (Eq. 6) against the number of rays; the line is beta.",
        &c,
    )
}

fn ratio_against_sample_ratio(input: &ReportInput<'_>) -> Result<Figure> {
    let mut series = Vec::new();
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for s in &input.coating.setups {
        let m = &s.main;
        for v in [
            m.thickness_ratio,
            m.normalised_sample_ratio_cylinder,
            m.normalised_sample_ratio_cone,
        ] {
            if v.is_finite() {
                lo = lo.min(v);
                hi = hi.max(v);
            }
        }
        series.push(Series::dots(
            format!("{} cylinder", label(s)),
            vec![(m.thickness_ratio, m.normalised_sample_ratio_cylinder)],
        ));
        series.push(Series::dots(
            format!("{} cone", label(s)),
            vec![(m.thickness_ratio, m.normalised_sample_ratio_cone)],
        ));
    }
    if lo.is_finite() {
        series.push(Series::reference(
            "equal (Eq. 7)",
            vec![(lo * 0.95, lo * 0.95), (hi * 1.05, hi * 1.05)],
        ));
    }
    let c = chart(
        "Normalised sample ratio against thickness ratio",
        "mu_c / mu_b (-)",
        "(m_c / m_b) / beta (-)",
        series,
    );
    svg_figure(
        "Fig. 9: thickness ratio and normalised sample ratio",
        "Eq. 7 says the two are equal.",
        &c,
    )
}

fn rsd_against_alpha(input: &ReportInput<'_>) -> Result<Figure> {
    let mut series: Vec<Series> = STUDY_BETAS
        .iter()
        .map(|(name, beta)| {
            let points = (0..=100)
                .map(|k| 0.5 + 2.5 * k as f64 / 100.0)
                .map(|a| (a, rsd_cap_band(a, *beta)))
                .collect();
            Series::line(format!("{name} (beta {beta})"), points)
        })
        .collect();
    for s in &input.coating.setups {
        series.push(Series::dots(
            format!("this run, {}", label(s)),
            vec![(s.main.projected_area_ratio, s.main.rsd_cap_band)],
        ));
    }
    let c = chart(
        "Cap-to-band RSD (Eq. 12)",
        "projected area ratio alpha (-)",
        "RSD (-)",
        series,
    );
    svg_figure(
        "Fig. 10: RSD against alpha",
        "Eq. 12 for the study's four betas; zero at alpha = beta. Dots: this run.",
        &c,
    )
}

fn rsd_surface(input: &ReportInput<'_>) -> Result<Figure> {
    // Iso-RSD contours of Eq. 12 in the alpha-beta plane (Fig. 1).
    let levels = [0.02, 0.05, 0.1, 0.15, 0.2];
    let mut series = Vec::new();
    for level in levels {
        let mut below = Vec::new();
        let mut above = Vec::new();
        for k in 0..=80 {
            let beta = 0.8 + 1.7 * k as f64 / 80.0;
            if let Some(a) = alpha_at_rsd(beta, level, false) {
                below.push((a, beta));
            }
            if let Some(a) = alpha_at_rsd(beta, level, true) {
                above.push((a, beta));
            }
        }
        series.push(Series::line(format!("RSD {level}"), below));
        series.push(Series::line("", above));
    }
    series.push(Series::reference(
        "alpha = beta (RSD 0)",
        vec![(0.8, 0.8), (2.5, 2.5)],
    ));
    for s in &input.coating.setups {
        series.push(Series::dots(
            format!("this run, {}", label(s)),
            vec![(s.main.projected_area_ratio, s.main.cap_band_area_ratio)],
        ));
    }
    let c = chart(
        "Cap-to-band RSD over the alpha-beta plane (Eq. 12)",
        "alpha (-)",
        "beta (-)",
        series,
    );
    svg_figure(
        "Fig. 1: the alpha-beta surface",
        "Contours of equal cap-to-band RSD; the diagonal is RSD 0.",
        &c,
    )
}

/// The alpha on one side of alpha = beta where Eq. 12 equals `level`
/// (bisection; the RSD grows monotonically away from the diagonal).
fn alpha_at_rsd(beta: f64, level: f64, above: bool) -> Option<f64> {
    let (mut lo, mut hi) = if above { (beta, 6.0) } else { (0.3, beta) };
    let f = |a: f64| rsd_cap_band(a, beta) - level;
    if f(if above { hi } else { lo }) < 0.0 {
        return None;
    }
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        let inside = f(mid) < 0.0;
        if inside == above {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let a = 0.5 * (lo + hi);
    (0.5..=2.6).contains(&a).then_some(a)
}

fn rsd_comparison(input: &ReportInput<'_>) -> Result<Figure> {
    let mut series = Vec::new();
    let mut hi: f64 = 0.0;
    for s in &input.coating.setups {
        hi = hi.max(s.main.rsd_average_tablet).max(s.main.rsd_cap_band);
        series.push(Series::dots(
            label(s),
            vec![(s.main.rsd_average_tablet, s.main.rsd_cap_band)],
        ));
    }
    series.push(Series::reference(
        "equal",
        vec![(0.0, 0.0), (hi * 1.1, hi * 1.1)],
    ));
    let c = chart(
        "RSD from cap-to-band ratios against the average tablet's",
        "RSD of the average tablet, Eq. 9 (-)",
        "RSD from alpha and beta, Eq. 12 (-)",
        series,
    );
    svg_figure(
        "Fig. 11: the two RSDs",
        "The study finds Eq. 12 within 2 % of Eq. 9.",
        &c,
    )
}

fn ray_count_figure(input: &ReportInput<'_>) -> Result<Figure> {
    let mut series = Vec::new();
    for s in &input.coating.setups {
        let points = |cone: bool| -> Vec<(f64, f64)> {
            input
                .ray_study
                .iter()
                .filter(|p| (p.spray_angle_deg - s.spray_angle_deg).abs() < 1e-9)
                .map(|p| {
                    (
                        p.rays_per_frame as f64,
                        if cone {
                            p.normalised_sample_ratio_cone
                        } else {
                            p.normalised_sample_ratio_cylinder
                        },
                    )
                })
                .collect()
        };
        let (cyl, cone) = (points(false), points(true));
        if cyl.is_empty() {
            continue;
        }
        let (lo, hi) = (
            cyl.first().map(|p| p.0).unwrap_or(1.0),
            cyl.last().map(|p| p.0).unwrap_or(10.0),
        );
        series.push(Series::line(format!("{} cylinder", label(s)), cyl));
        series.push(Series::line(format!("{} cone", label(s)), cone));
        series.push(Series::reference(
            format!("{} thickness ratio", label(s)),
            vec![(lo, s.main.thickness_ratio), (hi, s.main.thickness_ratio)],
        ));
    }
    let mut c = chart(
        "Normalised sample ratio against rays per frame",
        "rays of each type per frame (-)",
        "(m_c / m_b) / beta (-)",
        series,
    );
    c.log_x = true;
    svg_figure(
        "Fig. A1: rays per frame",
        "The study's Appendix A: the normalised sample ratio approaches the thickness ratio.",
        &c,
    )
}

fn cov_figure(input: &ReportInput<'_>, fits: &[Option<PowerLaw>]) -> Result<Figure> {
    let mut series = Vec::new();
    let mut notes = Vec::new();
    for (s, fit) in input.coating.setups.iter().zip(fits) {
        let points: Vec<(f64, f64)> = s
            .series
            .time_s
            .iter()
            .copied()
            .zip(s.series.inter_tablet_cov.iter().copied())
            .filter(|(_, c)| c.is_finite())
            .collect();
        if let Some(fit) = fit {
            let fitted = points
                .iter()
                .filter(|(t, _)| *t >= 1.0)
                .map(|(t, _)| (*t, fit.prefactor * t.powf(fit.exponent)))
                .collect();
            series.push(Series::reference(
                format!("{} fit t^{:.2}", label(s), fit.exponent),
                fitted,
            ));
            notes.push(format!(
                "{}: CoV = {:.3} t^{:.3}",
                label(s),
                fit.prefactor,
                fit.exponent
            ));
        }
        series.push(Series::line(label(s), points));
    }
    let c = chart(
        "Inter-tablet coefficient of variation of coating volume",
        "coating time (s)",
        "CoV (-)",
        series,
    );
    let caption = format!(
        "Tablet-to-tablet CoV of coating volume, with a power law fitted over t >= 1 s. {}",
        notes.join("; ")
    );
    svg_figure("Inter-tablet variability over time", &caption, &c)
}

fn tablet_histograms(input: &ReportInput<'_>) -> Result<Vec<Figure>> {
    let mut volume_series = Vec::new();
    let mut visit_series = Vec::new();
    let mut notes = Vec::new();
    for s in &input.coating.setups {
        let volumes: Vec<f64> = s.tablets.iter().map(|t| t.volume_m3 * 1e9).collect();
        volume_series.push(Series::line(label(s), histogram(&volumes, 30)));
        let visits: Vec<f64> = s.tablets.iter().map(|t| t.visits as f64).collect();
        visit_series.push(Series::line(label(s), histogram(&visits, 20)));
        notes.push(format!(
            "{}: {:.2} visits per tablet, {:.3} s per visit",
            label(s),
            s.main.mean_visits_per_tablet,
            s.main.mean_time_per_visit_s
        ));
    }
    Ok(vec![
        svg_figure(
            "Coating volume per tablet",
            "Histogram of the coating volume each tablet received.",
            &chart("Coating volume per tablet", "coating volume (mm3)", "tablets (-)", volume_series),
        )?,
        svg_figure(
            "Visits to the spray zone",
            &format!("Histogram of visits per tablet (a visit: consecutive frames with pixels in the zone). {}.", notes.join("; ")),
            &chart("Visits to the spray zone per tablet", "visits (-)", "tablets (-)", visit_series),
        )?,
    ])
}

fn summary_table(input: &ReportInput<'_>) -> String {
    let mut out = String::from(
        "<table><tr><th>spray angle</th><th>thickness ratio</th><th>alpha</th><th>sample ratio (cyl / cone)</th>\
         <th>normalised (cyl / cone)</th><th>RSD Eq. 9</th><th>Eq. 9 without noise</th><th>RSD Eq. 12</th>\
         <th>within-region w: pattern / noise</th><th>inter-tablet CoV</th><th>deposited / sprayed</th></tr>",
    );
    for s in &input.coating.setups {
        let (m, u, w) = (&s.main, &s.uncertainty, &s.average_tablet_spread);
        let _ = write!(
            out,
            "<tr><td>{:.1} deg</td><td>{:.4} &plusmn; {:.4}</td><td>{:.4}</td><td>{:.4} / {:.4}</td>\
             <td>{:.4} &plusmn; {:.4} / {:.4} &plusmn; {:.4}</td><td>{:.4}</td><td>{:.4}</td><td>{:.4} &plusmn; {:.4}</td>\
             <td>{:.4} / {:.4}</td><td>{:.4}</td><td>{:.1} %</td></tr>",
            s.spray_angle_deg,
            m.thickness_ratio,
            u.thickness_ratio_stderr,
            m.projected_area_ratio,
            m.sample_ratio_cylinder,
            m.sample_ratio_cone,
            m.normalised_sample_ratio_cylinder,
            u.normalised_sample_ratio_cylinder_stderr,
            m.normalised_sample_ratio_cone,
            u.normalised_sample_ratio_cone_stderr,
            m.rsd_average_tablet,
            w.rsd_average_tablet_noise_free,
            m.rsd_cap_band,
            u.rsd_cap_band_stderr,
            w.within_region_pattern_rsd,
            w.within_region_noise_rsd,
            m.inter_tablet_cov,
            100.0 * s.deposited_volume_m3 / s.sprayed_volume_m3.max(f64::MIN_POSITIVE)
        );
    }
    out.push_str(
        "</table><p>&plusmn;: standard errors by batch means over 8 blocks of frames. \
         Eq. 9 splits exactly as Eq. 9&sup2; = Eq. 12&sup2; + w&sup2;; the within-region spread w is split \
         into a pattern and sampling noise by comparing the average tablets of the even and the odd \
         tablet ids (the noise falls as the run grows; docs/coating.md).</p>",
    );
    out
}

/// `text` with the HTML special characters escaped.
fn escape(text: &str) -> String {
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

/// Per set-up, whether the bed reached the nozzle (coating.json's
/// `nozzle_clearance`).
fn clearance_table(input: &ReportInput<'_>) -> String {
    let mm = |v: Option<f64>| v.map_or("-".to_string(), |v| format!("{v:.1} mm"));
    let mut out = String::from(
        "<table><tr><th>spray angle</th><th>frames with the bed at the nozzle</th>\
         <th>tablets at the nozzle plane (mean / max)</th><th>zone seen through them</th>\
         <th>bed clearance below the nozzle (min / median)</th></tr>",
    );
    for s in &input.coating.setups {
        let c = &s.nozzle_clearance;
        let seen = c
            .fraction_of_zone_behind_nozzle_plane
            .map_or("-".to_string(), |f| format!("{:.2} %", 100.0 * f));
        let _ = write!(
            out,
            "<tr><td>{:.1} deg</td><td>{} of {}</td><td>{:.2} / {}</td><td>{seen}</td><td>{} / {}</td></tr>",
            s.spray_angle_deg,
            c.frames_with_buried_nozzle,
            input.coating.frames,
            c.mean_tablets_at_nozzle_plane,
            c.max_tablets_at_nozzle_plane,
            mm(c.min_bed_clearance_mm),
            mm(c.median_bed_clearance_mm),
        );
    }
    out.push_str("</table>");
    out
}

fn verdict(input: &ReportInput<'_>) -> String {
    let mut lines = Vec::new();
    for s in &input.coating.setups {
        if let Some(warning) = s
            .nozzle_clearance
            .warning(input.coating.frames, &s.setup.label())
        {
            lines.push(format!("<li class=\"warning\">{}</li>", escape(&warning)));
        }
    }
    for s in &input.coating.setups {
        let r = s.main.thickness_ratio;
        let side = if r > 1.0 {
            "caps get more coating than bands"
        } else {
            "bands get more coating than caps"
        };
        lines.push(format!(
            "<li>At {}: cap-to-band thickness ratio {:.3} ({side}); intra-tablet RSD {:.3}; tablet-to-tablet CoV {:.3}.</li>",
            label(s),
            r,
            s.main.rsd_average_tablet,
            s.main.inter_tablet_cov
        ));
    }
    format!("<ul>{}</ul>", lines.join(""))
}

fn provenance_table(input: &ReportInput<'_>) -> String {
    let p = &input.provenance;
    let mut out = format!(
        "<table><tr><th>pancoat</th><td>{}</td></tr><tr><th>seed</th><td>{}</td></tr>\
         <tr><th>config hash</th><td><code>{}</code></td></tr><tr><th>preset</th><td>{}</td></tr>\
         <tr><th>DEM</th><td>{}</td></tr><tr><th>rotating time</th><td>{:.2} s</td></tr>\
         <tr><th>pan</th><td>radius {:.1} mm, length {:.1} mm, {:.1} rpm</td></tr>\
         <tr><th>tablets</th><td>{} x {} ({})</td></tr>",
        p.pancoat_version,
        p.seed,
        p.config_hash,
        p.preset,
        p.dem_note,
        p.rotating_time_s,
        input.pan.radius_m * 1e3,
        input.pan.length_m * 1e3,
        input.pan.speed_rpm,
        input.coating.tablets,
        input.tablet.name,
        input
            .tablet
            .shape
            .as_ref()
            .map(|s| s.dimensions())
            .unwrap_or_else(|| "imported mesh".into()),
    );
    for (stage, seconds) in &p.stage_wall_s {
        let _ = write!(
            out,
            "<tr><th>{stage} (wall)</th><td>{seconds:.1} s</td></tr>"
        );
    }
    out.push_str("</table>");
    out
}

fn spray_table(setups: &[SpraySetup]) -> String {
    let mut out = String::from("<table><tr><th>set-up</th><th>nozzle (mm)</th><th>zone (mm)</th><th>pixels across</th><th>rays / frame</th></tr>");
    for s in setups {
        let _ = write!(
            out,
            "<tr><td>{}</td><td>{:?}</td><td>{} x {}</td><td>{}</td><td>{}</td></tr>",
            s.label(),
            s.nozzle_mm,
            s.zone_major_mm,
            s.zone_minor_mm,
            s.pixels_across,
            s.rays_per_frame
        );
    }
    out.push_str("</table>");
    out
}

/// Builds the whole self-contained HTML page.
pub fn html(input: &ReportInput<'_>, fits: &[Option<PowerLaw>]) -> Result<String> {
    let mut figures = vec![tablet_figure(input)?];
    for k in 0..input.coating.setups.len() {
        figures.push(bed_figure(input, k)?);
    }
    figures.push(average_tablet_figure(input)?);
    figures.push(ratio_over_time(input)?);
    figures.push(sample_ratio_over_samples(input)?);
    figures.push(ratio_against_sample_ratio(input)?);
    figures.push(rsd_against_alpha(input)?);
    figures.push(rsd_surface(input)?);
    figures.push(rsd_comparison(input)?);
    if !input.ray_study.is_empty() {
        figures.push(ray_count_figure(input)?);
    }
    figures.push(cov_figure(input, fits)?);
    figures.extend(tablet_histograms(input)?);
    let setups: Vec<SpraySetup> = input
        .coating
        .setups
        .iter()
        .map(|s| s.setup.clone())
        .collect();
    let mut page = String::from(PAGE_HEAD);
    let _ = write!(
        page,
        "<h1>pancoat coating report: {} tablets</h1><h2>What it means</h2>{}<h2>Results</h2>{}\
         <h2>Nozzle clearance</h2><p>Tablets whose bounding sphere reaches the plane of the nozzle \
         (perpendicular to the spray) are clipped by the image method, which then sees through them \
         (docs/coating.md, \"Nozzle clearance\").</p>{}<h2>Set-up and provenance</h2>{}{}",
        input.tablet.name,
        verdict(input),
        summary_table(input),
        clearance_table(input),
        provenance_table(input),
        spray_table(&setups)
    );
    for (k, f) in figures.iter().enumerate() {
        let _ = write!(
            page,
            "<figure class=\"fig\" id=\"fig{k}\"><h3>{}</h3>{}<figcaption>{}</figcaption></figure>",
            f.title, f.body, f.caption
        );
    }
    page.push_str(RENDER_CHECK);
    page.push_str("</body></html>\n");
    Ok(page)
}

/// A script that, once the page has loaded, marks every figure whose SVG or
/// images actually rendered (non-zero size) and writes a summary line; the
/// browser check (`validation/check_report.sh`) reads it from the DOM.
const RENDER_CHECK: &str = "<p id=\"render-check\"></p><script>window.addEventListener('load',function(){\
var figs=document.querySelectorAll('figure.fig'),ok=0;figs.forEach(function(f){var good=true,n=0;\
f.querySelectorAll('svg').forEach(function(s){n++;var b=s.getBoundingClientRect();if(!(b.width>0&&b.height>0))good=false;});\
f.querySelectorAll('img').forEach(function(i){n++;if(!(i.complete&&i.naturalWidth>0))good=false;});\
if(n==0)good=false;f.setAttribute('data-rendered',good?'yes':'no');if(good)ok++;});\
document.getElementById('render-check').textContent='rendered '+ok+' of '+figs.length+' figures';});</script>";

const PAGE_HEAD: &str = "<!DOCTYPE html><html lang=\"en\"><head><meta charset=\"utf-8\">\
<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\"><title>pancoat report</title><style>\
body{font-family:sans-serif;max-width:1100px;margin:1em auto;padding:0 1em;color:#222}\
table{border-collapse:collapse;margin:0.5em 0}td,th{border:1px solid #ccc;padding:3px 8px;text-align:left}\
figure.fig{margin:1.5em 0;border-top:1px solid #ddd;padding-top:0.5em}figure svg{max-width:100%;height:auto}\
.row{display:flex;flex-wrap:wrap;gap:10px}.pic{text-align:center;font-size:0.9em}.pic img{max-width:100%;border:1px solid #eee}\
figcaption{font-size:0.9em;color:#555}.warning{color:#a40000}</style></head><body>";
