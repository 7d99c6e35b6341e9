//! The report's charts (numbered as the study's figures where they match):
//! ratios over time and over samples, the RSDs against alpha and beta, the
//! ray-count study, the inter-tablet CoV and the per-tablet histograms.

use anyhow::Result;
use pancoat_coating::analysis::{alpha_at_rsd, rsd_cap_band};
use pancoat_coating::SetupResult;
use pancoat_geometry::ShapeName;

use super::figure::{chart, label, svg_figure, Figure};
use super::plots::{histogram, Series};
use super::ReportInput;

pub(super) fn ratio_over_time(input: &ReportInput<'_>) -> Result<Figure> {
    let mut series = Vec::new();
    let mut t_end: f64 = 0.0;
    for (k, s) in input.results.coating.setups.iter().enumerate() {
        let points: Vec<(f64, f64)> = s
            .series
            .time_s
            .iter()
            .copied()
            .zip(s.series.thickness_ratio.iter().copied())
            .collect();
        t_end = t_end.max(points.last().map(|p| p.0).unwrap_or(0.0));
        let replicas: Vec<Vec<(f64, f64)>> = input
            .replicas
            .iter()
            .filter_map(|r| r.coating.setups.get(k))
            .map(|r| {
                r.series
                    .time_s
                    .iter()
                    .copied()
                    .zip(r.series.thickness_ratio.iter().copied())
                    .collect()
            })
            .collect();
        let mut line = Series::line(label(s), points.clone());
        if replicas.is_empty() {
            // One run: its batch-means error, at the end.
            let mut errors = vec![(0.0, 0.0); points.len()];
            if let Some(last) = errors.last_mut() {
                *last = (0.0, 2.0 * s.uncertainty.thickness_ratio_stderr);
            }
            line = line.with_errors(errors);
        }
        series.push(line);
        if !replicas.is_empty() {
            let (lower, upper) = replica_band(&points, &replicas);
            series.push(Series::band(&lower, &upper));
            series.extend(replicas.into_iter().map(Series::thin));
        }
    }
    series.push(Series::reference("ratio 1", vec![(0.0, 1.0), (t_end, 1.0)]));
    let c = chart(
        "Cap-to-band thickness ratio of the average tablet",
        "coating time (s)",
        "mu_c / mu_b (-)",
        series,
    );
    let spread = if input.replicas.is_empty() {
        "The bar at the end is +- 2 standard errors (batch means over blocks of frames of this one run; a rerun with another seed scatters more, docs/config.md, \"Replicas\")."
            .to_string()
    } else {
        format!(
            "Thick: the mean over {} replicas; thin: each replica; band: the mean +- 2 between-replica standard errors at each time.",
            input.replicas.len()
        )
    };
    svg_figure(
        "Fig. 7: thickness ratio over time",
        &format!("mu_c / mu_b of the average tablet (Eqs. 19-21) as coating proceeds. {spread}"),
        &c,
    )
}

/// Points of a curve, (x, y).
type Curve = Vec<(f64, f64)>;

/// The band `mean +- 2 sd / sqrt(n)` of the replicas' curves, frame by
/// frame (over the frames every replica has): its lower and upper edges.
fn replica_band(mean: &[(f64, f64)], replicas: &[Curve]) -> (Curve, Curve) {
    let n = replicas.len() as f64;
    let frames = replicas
        .iter()
        .map(Vec::len)
        .min()
        .unwrap_or(0)
        .min(mean.len());
    (0..frames)
        .filter_map(|i| {
            let values: Vec<f64> = replicas
                .iter()
                .map(|r| r[i].1)
                .filter(|v| v.is_finite())
                .collect();
            if values.len() < 2 {
                return None;
            }
            let m = values.iter().sum::<f64>() / values.len() as f64;
            let variance =
                values.iter().map(|v| (v - m).powi(2)).sum::<f64>() / (values.len() as f64 - 1.0);
            let half = 2.0 * (variance / n).sqrt();
            let (t, y) = mean[i];
            Some(((t, y - half), (t, y + half)))
        })
        .unzip()
}

fn samples_axis(s: &SetupResult) -> Vec<f64> {
    let rays = s.setup.rays_per_frame as f64;
    (1..=s.series.time_s.len())
        .map(|k| k as f64 * rays)
        .collect()
}

pub(super) fn sample_ratio_over_samples(input: &ReportInput<'_>) -> Result<Figure> {
    let mut series = Vec::new();
    let mut n_end: f64 = 0.0;
    for s in &input.results.coating.setups {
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

pub(super) fn ratio_against_sample_ratio(input: &ReportInput<'_>) -> Result<Figure> {
    let mut series = Vec::new();
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for (k, s) in input.results.coating.setups.iter().enumerate() {
        let (m, u) = (&s.main, &s.uncertainty);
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
        let rays = [
            (
                "cylinder",
                m.normalised_sample_ratio_cylinder,
                u.normalised_sample_ratio_cylinder_stderr,
                (|r: &SetupResult| r.main.normalised_sample_ratio_cylinder)
                    as fn(&SetupResult) -> f64,
            ),
            (
                "cone",
                m.normalised_sample_ratio_cone,
                u.normalised_sample_ratio_cone_stderr,
                |r: &SetupResult| r.main.normalised_sample_ratio_cone,
            ),
        ];
        for (kind, value, stderr, of_replica) in rays {
            series.push(
                Series::dots(
                    format!("{} {kind}", label(s)),
                    vec![(m.thickness_ratio, value)],
                )
                .with_errors(vec![(2.0 * u.thickness_ratio_stderr, 2.0 * stderr)]),
            );
            let each: Vec<(f64, f64)> = input
                .replicas
                .iter()
                .filter_map(|r| r.coating.setups.get(k))
                .map(|r| (r.main.thickness_ratio, of_replica(r)))
                .collect();
            if !each.is_empty() {
                series.push(Series::dots("", each));
            }
        }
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
    let spread = if input.replicas.is_empty() {
        "Bars: +- 2 standard errors of both ratios (batch means of this one run)."
    } else {
        "Dots with bars: the replicas' mean +- 2 combined standard errors; dots without: each replica, in the same colour."
    };
    svg_figure(
        "Fig. 9: thickness ratio and normalised sample ratio",
        &format!("Eq. 7 says the two are equal. {spread}"),
        &c,
    )
}

pub(super) fn rsd_against_alpha(input: &ReportInput<'_>) -> Result<Figure> {
    let mut series: Vec<Series> = ShapeName::ALL
        .iter()
        .map(|name| {
            let beta = name.study_beta();
            let points = (0..=100)
                .map(|k| 0.5 + 2.5 * k as f64 / 100.0)
                .map(|a| (a, rsd_cap_band(a, beta)))
                .collect();
            Series::line(format!("{name} (beta {beta})"), points)
        })
        .collect();
    for s in &input.results.coating.setups {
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

pub(super) fn rsd_surface(input: &ReportInput<'_>) -> Result<Figure> {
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
    for s in &input.results.coating.setups {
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

pub(super) fn rsd_comparison(input: &ReportInput<'_>) -> Result<Figure> {
    let mut series = Vec::new();
    let mut hi: f64 = 0.0;
    for s in &input.results.coating.setups {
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

pub(super) fn ray_count_figure(input: &ReportInput<'_>) -> Result<Figure> {
    let mut series = Vec::new();
    for s in &input.results.coating.setups {
        let points = |cone: bool| -> Vec<(f64, f64)> {
            input
                .results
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

pub(super) fn cov_figure(input: &ReportInput<'_>) -> Result<Figure> {
    let fits = &input.results.inter_tablet_cov_fit;
    let mut series = Vec::new();
    let mut notes = Vec::new();
    for (s, fit) in input.results.coating.setups.iter().zip(fits) {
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

pub(super) fn tablet_histograms(input: &ReportInput<'_>) -> Result<Vec<Figure>> {
    let mut volume_series = Vec::new();
    let mut visit_series = Vec::new();
    let mut notes = Vec::new();
    for s in &input.results.coating.setups {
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
