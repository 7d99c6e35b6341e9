//! The report's tables and words: the verdict, the results, the nozzle
//! clearance, the set-up and its provenance.

use std::fmt::Write as _;

use pancoat_coating::SpraySetup;

use super::figure::{escape, label};
use super::ReportInput;

pub(super) fn summary_table(input: &ReportInput<'_>) -> String {
    let mut out = String::from(
        "<table><tr><th>spray angle</th><th>thickness ratio</th><th>alpha</th><th>sample ratio (cyl / cone)</th>\
         <th>normalised (cyl / cone)</th><th>RSD Eq. 9</th><th>Eq. 9 without noise</th><th>RSD Eq. 12</th>\
         <th>within-region w: pattern / noise</th><th>inter-tablet CoV</th><th>deposited / sprayed</th></tr>",
    );
    for s in &input.results.coating.setups {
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
    let errors = match &input.results.replicas {
        Some(r) => format!(
            "every number is the mean over {} replicas (seeds {:?}, folders replica-1 ...); \
             &plusmn;: its standard error, combining the replicas' scatter with each run's batch \
             means (docs/config.md, \"Replicas\")",
            r.count, r.seeds
        ),
        None => "&plusmn;: standard errors by batch means over 8 blocks of frames of this one run \
                 (a rerun with another seed scatters more: `replicas = N`, docs/config.md)"
            .to_string(),
    };
    out.push_str(&format!(
        "</table><p>{errors}. Eq. 9 splits exactly as Eq. 9&sup2; = Eq. 12&sup2; + w&sup2;; the within-region spread w is split \
         into a pattern and sampling noise by comparing the average tablets of the even and the odd \
         tablet ids (the noise falls as the run grows; docs/coating.md).</p>"
    ));
    out
}

/// Per set-up, whether the bed reached the nozzle (coating.json's
/// `nozzle_clearance`).
pub(super) fn clearance_table(input: &ReportInput<'_>) -> String {
    let mm = |v: Option<f64>| v.map_or("-".to_string(), |v| format!("{v:.1} mm"));
    let mut out = String::from(
        "<table><tr><th>spray angle</th><th>frames with the bed at the nozzle</th>\
         <th>tablets at the nozzle plane (mean / max)</th><th>zone seen through them</th>\
         <th>bed clearance below the nozzle (min / median)</th></tr>",
    );
    for s in &input.results.coating.setups {
        let c = &s.nozzle_clearance;
        let seen = c
            .fraction_of_zone_behind_nozzle_plane
            .map_or("-".to_string(), |f| format!("{:.2} %", 100.0 * f));
        let _ = write!(
            out,
            "<tr><td>{:.1} deg</td><td>{} of {}</td><td>{:.2} / {}</td><td>{seen}</td><td>{} / {}</td></tr>",
            s.spray_angle_deg,
            c.frames_with_buried_nozzle,
            frames_in_all(input),
            c.mean_tablets_at_nozzle_plane,
            c.max_tablets_at_nozzle_plane,
            mm(c.min_bed_clearance_mm),
            mm(c.median_bed_clearance_mm),
        );
    }
    out.push_str("</table>");
    out
}

/// Frames coated in all: with replicas, every replica's.
fn frames_in_all(input: &ReportInput<'_>) -> usize {
    let replicas = input.results.replicas.as_ref().map_or(1, |r| r.count);
    input.results.coating.frames * replicas
}

pub(super) fn verdict(input: &ReportInput<'_>) -> String {
    let mut lines = Vec::new();
    if let Some(warning) = crate::regime::flow_regime_warning(&input.results.pan) {
        lines.push(format!("<li class=\"warning\">{}</li>", escape(&warning)));
    }
    for s in &input.results.coating.setups {
        if let Some(warning) = s
            .nozzle_clearance
            .warning(frames_in_all(input), &s.setup.label())
        {
            lines.push(format!("<li class=\"warning\">{}</li>", escape(&warning)));
        }
    }
    for s in &input.results.coating.setups {
        let r = s.main.thickness_ratio;
        let side = if r > 1.0 {
            "caps get more coating than bands"
        } else {
            "bands get more coating than caps"
        };
        let over = s.replicas.as_ref().map_or(String::new(), |rep| {
            format!(
                ", the mean of {} replicas (each: {})",
                rep.count,
                rep.thickness_ratio
                    .replicas
                    .iter()
                    .map(|v| format!("{v:.3}"))
                    .collect::<Vec<_>>()
                    .join(", ")
            )
        });
        lines.push(format!(
            "<li>At {}: cap-to-band thickness ratio {:.3} +- {:.3}{over} ({side}); intra-tablet RSD {:.3}; tablet-to-tablet CoV {:.3}.</li>",
            label(s),
            r,
            s.uncertainty.thickness_ratio_stderr,
            s.main.rsd_average_tablet,
            s.main.inter_tablet_cov
        ));
    }
    format!("<ul>{}</ul>", lines.join(""))
}

pub(super) fn provenance_table(input: &ReportInput<'_>) -> String {
    let p = &input.results.provenance;
    let mut out = format!(
        "<table><tr><th>pancoat</th><td>{}</td></tr><tr><th>seed</th><td>{}</td></tr>\
         <tr><th>config hash</th><td><code>{}</code></td></tr><tr><th>preset</th><td>{}</td></tr>\
         <tr><th>DEM</th><td>{}</td></tr><tr><th>DEM engine</th><td>{}</td></tr><tr><th>rotating time</th><td>{:.2} s</td></tr>\
         <tr><th>pan</th><td>radius {:.1} mm, length {:.1} mm, {:.1} rpm</td></tr>\
         <tr><th>tablets</th><td>{} x {} ({})</td></tr>",
        escape(&p.pancoat_version),
        p.seed,
        escape(&p.config_hash),
        escape(&p.preset),
        escape(&p.dem_note),
        escape(&p.dem_engine),
        p.rotating_time_s,
        input.results.pan.radius_m * 1e3,
        input.results.pan.length_m * 1e3,
        input.results.pan.speed_rpm,
        input.results.coating.tablets,
        escape(&input.tablet.name),
        escape(
            &input
                .tablet
                .shape
                .as_ref()
                .map(|s| s.dimensions())
                .unwrap_or_else(|| "imported mesh".into())
        ),
    );
    for (stage, seconds) in p.stage_wall_s.iter() {
        let _ = write!(
            out,
            "<tr><th>{} (wall)</th><td>{seconds:.1} s</td></tr>",
            escape(&stage.name())
        );
    }
    out.push_str("</table>");
    out
}

pub(super) fn spray_table(setups: &[SpraySetup]) -> String {
    let mut out = String::from("<table><tr><th>set-up</th><th>nozzle (mm)</th><th>zone (mm)</th><th>pixels across</th><th>rays / frame</th></tr>");
    for s in setups {
        let _ = write!(
            out,
            "<tr><td>{}</td><td>{:?}</td><td>{} x {}</td><td>{}</td><td>{}</td></tr>",
            escape(&s.label()),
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
