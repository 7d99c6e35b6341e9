//! The study reproduced, `pancoat reproduce`: the study's four shapes (the
//! configs of `studies/`, built in), each run and coated at 30 and 60
//! degrees, and a table of pancoat's numbers beside the study's values and
//! claims, each marked as holding, failing or undecided
//! (`reproduction.md`, `reproduction.json`).

use std::fmt::Write as _;
use std::path::Path;
use std::time::Instant;

use anyhow::Context;
use pancoat_coating::analysis::replicas::{combine, ReplicaStat, ReplicaStats};
use pancoat_coating::analysis::results::SetupResult;
use pancoat_coating::CoatingResults;
use pancoat_geometry::io::write_atomically;
use pancoat_geometry::ShapeName;
use serde::Serialize;

use super::coat::sorted_json;
use super::sweep::{combine_sweeps, sweep, SweepOptions, SweepResult};
use super::{RunOptions, Study};
use crate::config::{StudyConfig, StudyOverrides};
use crate::progress::Progress;

/// The config of the study's run of `shape` (also in `studies/`).
pub fn builtin_study(shape: ShapeName) -> anyhow::Result<StudyConfig> {
    let text = match shape {
        ShapeName::Biconvex => include_str!("../../../../studies/biconvex.toml"),
        ShapeName::Flat => include_str!("../../../../studies/flat.toml"),
        ShapeName::Ellipse => include_str!("../../../../studies/ellipse.toml"),
        ShapeName::Star => include_str!("../../../../studies/star.toml"),
    };
    toml::from_str(text).with_context(|| format!("built-in study {shape}"))
}

/// The spray angles of each shape's sweep (where its ratio crosses 1).
pub const SWEEP_ANGLES_DEG: [f64; 15] = [
    20.0, 25.0, 30.0, 35.0, 40.0, 45.0, 50.0, 55.0, 60.0, 65.0, 70.0, 75.0, 80.0, 85.0, 90.0,
];

/// The rows and claims of a reproduction (`reproduction.json`).
#[derive(Debug, Clone, Serialize)]
pub struct Reproduction {
    /// Independent beds per shape (their mean is judged).
    pub replicas: usize,
    /// One row per shape and spray angle.
    pub rows: Vec<Row>,
    /// Each shape's sweep from 20 to 90 degrees (over its replicas).
    pub sweeps: Vec<SweepResult>,
    /// Every claim checked.
    pub checks: Vec<Check>,
    /// Each shape's run summary ([`super::run::summary`]), not in the file.
    #[serde(skip)]
    pub summaries: Vec<String>,
}

/// Runs the built-in study of each of `shapes` (with `overrides`) into
/// `out/SHAPE`, and checks the study's claims on the results.
pub fn reproduce(
    shapes: &[ShapeName],
    overrides: &StudyOverrides,
    out: &Path,
    options: &RunOptions,
    progress: &mut dyn Progress,
) -> anyhow::Result<Reproduction> {
    std::fs::create_dir_all(out).with_context(|| format!("cannot create {}", out.display()))?;
    let mut reproduction = Reproduction {
        replicas: 1,
        rows: Vec::new(),
        sweeps: Vec::new(),
        checks: Vec::new(),
        summaries: Vec::new(),
    };
    for &shape in shapes {
        let study = Study::try_from(builtin_study(shape)?.with(overrides))?;
        reproduction.replicas = study.config().replicas;
        progress.warn(&format!("== {shape}"));
        let started = Instant::now();
        let shape_out = out.join(shape.as_str());
        let results = study.run(&shape_out, options, progress)?;
        let swept = sweep_shape(&study, &shape_out, progress)?;
        let wall_s = started.elapsed().as_secs_f64();
        reproduction
            .summaries
            .push(super::run::summary(&shape_out, &results, wall_s));
        let shape_rows = rows(shape, &results.coating);
        reproduction
            .checks
            .extend(checks(shape.as_str(), &shape_rows, Some(&swept)));
        reproduction.rows.extend(shape_rows);
        reproduction.sweeps.push(swept);
    }
    reproduction
        .checks
        .extend(across_shapes(&reproduction.rows));
    Ok(reproduction)
}

/// The run of `study` in `out` (each replica's trajectory) swept at
/// [`SWEEP_ANGLES_DEG`] with its first spray set-up, taken together.
fn sweep_shape(
    study: &Study,
    out: &Path,
    progress: &mut dyn Progress,
) -> anyhow::Result<SweepResult> {
    let replicas = study.config().replicas;
    let trajectories: Vec<std::path::PathBuf> = if replicas > 1 {
        (0..replicas)
            .map(|k| {
                out.join(super::replicas::replica_folder(k))
                    .join("trajectory.pctraj")
            })
            .collect()
    } else {
        vec![out.join("trajectory.pctraj")]
    };
    let options = SweepOptions {
        spray_angles_deg: SWEEP_ANGLES_DEG.to_vec(),
        pixels_across: 400,
        rays_per_frame: 6,
        blocks: pancoat_coating::analysis::results::BLOCKS,
        template: study.spray_setups()[0].clone(),
    };
    let mut sweeps = Vec::with_capacity(trajectories.len());
    for trajectory in &trajectories {
        let mut source = super::FrameSource::native(trajectory)?;
        sweeps.push(sweep(&mut source, trajectory, &options, progress)?);
    }
    combine_sweeps(&sweeps)
}

/// Writes `reproduction.md` (made by `command`) and `reproduction.json`
/// into `out`; returns the table.
pub fn write_reproduction(
    out: &Path,
    reproduction: &Reproduction,
    command: &str,
) -> anyhow::Result<String> {
    let table = markdown(reproduction, command);
    write_atomically(&out.join("reproduction.md"), table.as_bytes())?;
    write_atomically(
        &out.join("reproduction.json"),
        sorted_json(reproduction)?.as_bytes(),
    )?;
    Ok(table)
}

/// What pancoat's numbers say of a claim, given their uncertainty.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Verdict {
    /// Holds, beyond two standard errors.
    Holds,
    /// Fails, beyond two standard errors.
    Fails,
    /// The run is too short to tell: the two-standard-error interval
    /// straddles the claim's limit.
    Undecided,
}

impl Verdict {
    /// From an interval `[low, high]` of a quantity that must stay at or
    /// below `limit`.
    fn at_most(low: f64, high: f64, limit: f64) -> Self {
        if !(low.is_finite() && high.is_finite()) {
            Verdict::Undecided
        } else if high <= limit {
            Verdict::Holds
        } else if low > limit {
            Verdict::Fails
        } else {
            Verdict::Undecided
        }
    }

    /// From an interval `[low, high]` of a quantity that must lie within
    /// `[from, to]`.
    fn inside(low: f64, high: f64, from: f64, to: f64) -> Self {
        if !(low.is_finite() && high.is_finite()) {
            Verdict::Undecided
        } else if low >= from && high <= to {
            Verdict::Holds
        } else if high < from || low > to {
            Verdict::Fails
        } else {
            Verdict::Undecided
        }
    }

    /// Its word in the table.
    pub fn word(self) -> &'static str {
        match self {
            Verdict::Holds => "yes",
            Verdict::Fails => "**no**",
            Verdict::Undecided => "undecided",
        }
    }
}

/// One claim of the study, checked on pancoat's numbers.
#[derive(Debug, Clone, Serialize)]
pub struct Check {
    /// The shape.
    pub shape: String,
    /// The claim, in words.
    pub claim: String,
    /// pancoat's value(s), in words.
    pub pancoat: String,
    /// Whether it holds, fails or cannot be told at this run length.
    pub verdict: Verdict,
}

/// One row of the table: one shape at one angle.
#[derive(Debug, Clone, Serialize)]
pub struct Row {
    /// The shape.
    pub shape: String,
    /// Spray angle, degrees.
    pub spray_angle_deg: f64,
    /// The study's beta.
    pub study_beta: f64,
    /// pancoat's beta.
    pub beta: f64,
    /// alpha (Eq. 4).
    pub alpha: f64,
    /// mu_c / mu_b.
    pub thickness_ratio: f64,
    /// Normalised sample ratio, cylinder rays (Eq. 7).
    pub normalised_sample_ratio_cylinder: f64,
    /// Normalised sample ratio, cone rays (Eq. 7).
    pub normalised_sample_ratio_cone: f64,
    /// RSD of the average tablet (Eq. 9).
    pub rsd_average_tablet: f64,
    /// Cap-to-band RSD (Eq. 12).
    pub rsd_cap_band: f64,
    /// Standard error of the thickness ratio (batch means).
    pub thickness_ratio_stderr: f64,
    /// Standard error of the cylinder rays' normalised sample ratio.
    pub normalised_sample_ratio_cylinder_stderr: f64,
    /// Standard error of the cone rays' normalised sample ratio.
    pub normalised_sample_ratio_cone_stderr: f64,
    /// Standard error of Eq. 12.
    pub rsd_cap_band_stderr: f64,
    /// The within-region pattern's variance (Eq. 9^2 = Eq. 12^2 + w^2, w^2 =
    /// pattern + noise).
    pub within_region_pattern_variance: f64,
    /// The pattern variance's standard error.
    pub within_region_pattern_variance_stderr: f64,
    /// The within-region noise, as an RSD.
    pub within_region_noise_rsd: f64,
    /// Eq. 9 without the noise.
    pub rsd_average_tablet_noise_free: f64,
    /// With replicas, each replica's thickness ratio and its own standard
    /// error, in seed order (empty for one run): the claims that take two
    /// numbers of the same beds together pair them replica by replica.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub replica_thickness_ratios: Vec<(f64, f64)>,
    /// With replicas, each replica's Eq. 12 and its own standard error.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub replica_rsd_cap_band: Vec<(f64, f64)>,
    /// With replicas, each replica's normalised sample ratio (cylinder
    /// rays) and its own standard error.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub replica_normalised_sample_ratio_cylinder: Vec<(f64, f64)>,
    /// With replicas, each replica's normalised sample ratio (cone rays)
    /// and its own standard error.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub replica_normalised_sample_ratio_cone: Vec<(f64, f64)>,
}

/// The rows of one shape's results, beside the study's beta of `shape`.
pub fn rows(shape: ShapeName, results: &CoatingResults) -> Vec<Row> {
    let study_beta = shape.study_beta();
    results
        .setups
        .iter()
        .map(|s| Row {
            shape: shape.to_string(),
            spray_angle_deg: s.spray_angle_deg,
            study_beta,
            beta: s.main.cap_band_area_ratio,
            alpha: s.main.projected_area_ratio,
            thickness_ratio: s.main.thickness_ratio,
            normalised_sample_ratio_cylinder: s.main.normalised_sample_ratio_cylinder,
            normalised_sample_ratio_cone: s.main.normalised_sample_ratio_cone,
            rsd_average_tablet: s.main.rsd_average_tablet,
            rsd_cap_band: s.main.rsd_cap_band,
            thickness_ratio_stderr: s.uncertainty.thickness_ratio_stderr,
            normalised_sample_ratio_cylinder_stderr: s
                .uncertainty
                .normalised_sample_ratio_cylinder_stderr,
            normalised_sample_ratio_cone_stderr: s.uncertainty.normalised_sample_ratio_cone_stderr,
            rsd_cap_band_stderr: s.uncertainty.rsd_cap_band_stderr,
            within_region_pattern_variance: s.average_tablet_spread.within_region_pattern_variance,
            within_region_pattern_variance_stderr: s
                .average_tablet_spread
                .within_region_pattern_variance_stderr,
            within_region_noise_rsd: s.average_tablet_spread.within_region_noise_rsd,
            rsd_average_tablet_noise_free: s.average_tablet_spread.rsd_average_tablet_noise_free,
            replica_thickness_ratios: per_replica(s, |r| &r.thickness_ratio),
            replica_rsd_cap_band: per_replica(s, |r| &r.rsd_cap_band),
            replica_normalised_sample_ratio_cylinder: per_replica(s, |r| {
                &r.normalised_sample_ratio_cylinder
            }),
            replica_normalised_sample_ratio_cone: per_replica(s, |r| {
                &r.normalised_sample_ratio_cone
            }),
        })
        .collect()
}

/// Each replica's value of the quantity `stat` picks and its own standard
/// error (empty for a set-up of one run).
fn per_replica(setup: &SetupResult, stat: fn(&ReplicaStats) -> &ReplicaStat) -> Vec<(f64, f64)> {
    setup.replicas.as_ref().map_or_else(Vec::new, |r| {
        let stat = stat(r);
        stat.replicas
            .iter()
            .copied()
            .zip(stat.replica_stderrs.iter().copied())
            .collect()
    })
}

/// The standard error of `wa a + wb b` (`weights` = `(wa, wb)`; a linear
/// combination of two numbers of the same beds, or one linearised about
/// their means), taken replica by replica: with each replica's `a` in
/// `first` and `b` in `second` (value and own error), each replica's
/// combination with its own error (the two in quadrature, weighted), all
/// combined as every quantity over replicas, so that the beds' correlation
/// between `a` and `b` counts; without replicas (or with lists that do not
/// pair), the two standard errors `errors` in quadrature, weighted.
fn paired_stderr(
    first: &[(f64, f64)],
    second: &[(f64, f64)],
    weights: (f64, f64),
    errors: (f64, f64),
) -> f64 {
    let (wa, wb) = weights;
    if first.len() < 2 || first.len() != second.len() {
        return (wa * errors.0).hypot(wb * errors.1);
    }
    let (values, stderrs): (Vec<f64>, Vec<f64>) = first
        .iter()
        .zip(second)
        .map(|(&(a, sa), &(b, sb))| (wa * a + wb * b, (wa * sa).hypot(wb * sb)))
        .unzip();
    combine(&values, &stderrs).stderr
}

/// The study's claims (Sections 3.1, 4.2, 4.3, Appendix A) checked on the
/// rows of one shape, each with its uncertainty (two standard errors):
/// - the thickness ratio below (above) 1: its interval below (above) 1;
/// - a normalised sample ratio within 5 % of the thickness ratio: the
///   interval of their relative difference (linearised, the two standard
///   errors added in quadrature; with replicas, the two ratios of each bed
///   paired) inside +-5 %;
/// - Eq. 12 within 0.02 of Eq. 9: holds when the measured difference is
///   within 0.02; otherwise judged on Eq. 9 with the noise taken out,
///   sqrt(Eq. 12^2 + P), over P +- 2 s_P (P the within-region pattern's
///   variance from the even/odd split, s_P its standard error from the
///   other pairings of quarters).
///
/// With the shape's sweep, also: the flat tablet's optimum (ratio 1) at
/// 40-50 deg (Section 4.2), both where the swept ratio crosses 1 and by the
/// study's linear interpolation between 30 and 60 deg; the RSD of Eq. 12
/// larger at 30 than at 60 deg for the biconvex tablet and smaller for the
/// flat and star tablets (Section 4.3); the biconvex tablet's alpha within
/// 1.7-2.2 (Fig. 10). Every interval is two standard errors wide on each
/// side (with replicas, their combined errors; the claims that take two
/// numbers of the same beds together, a sample ratio against the
/// thickness ratio, the RSD order and the interpolated optimum over 30 and
/// 60 deg, pair them replica by replica: `paired_stderr`).
pub fn checks(shape: &str, shape_rows: &[Row], sweep: Option<&SweepResult>) -> Vec<Check> {
    let mut out = Vec::new();
    let mut add = |claim: String, pancoat: String, verdict: Verdict| {
        out.push(Check {
            shape: shape.to_string(),
            claim,
            pancoat,
            verdict,
        });
    };
    if let Some(r) = shape_rows.first() {
        let error = (r.beta - r.study_beta) / r.study_beta;
        add(
            format!("beta = {} within 1 %", r.study_beta),
            format!("{:.4} ({:+.2} %)", r.beta, 100.0 * error),
            Verdict::at_most(error.abs(), error.abs(), 0.01),
        );
    }
    for r in shape_rows {
        let angle = r.spray_angle_deg;
        let (ratio, sigma) = (r.thickness_ratio, r.thickness_ratio_stderr);
        let shown = format!("{ratio:.3} +- {sigma:.3}");
        if (angle - 30.0).abs() < 1e-9 {
            add(
                "thickness ratio below 1 at 30 deg".into(),
                shown.clone(),
                Verdict::at_most(ratio - 2.0 * sigma, ratio + 2.0 * sigma, 1.0),
            );
        }
        if (angle - 60.0).abs() < 1e-9 {
            add(
                "thickness ratio above 1 at 60 deg".into(),
                shown,
                Verdict::at_most(-ratio - 2.0 * sigma, -ratio + 2.0 * sigma, -1.0),
            );
        }
        for (kind, value, value_sigma, per_replica) in [
            (
                "cylinder",
                r.normalised_sample_ratio_cylinder,
                r.normalised_sample_ratio_cylinder_stderr,
                &r.replica_normalised_sample_ratio_cylinder,
            ),
            (
                "cone",
                r.normalised_sample_ratio_cone,
                r.normalised_sample_ratio_cone_stderr,
                &r.replica_normalised_sample_ratio_cone,
            ),
        ] {
            // (value - ratio) / ratio, linearised about the means: the
            // sample and thickness ratios of one bed paired replica by replica.
            let error = (value - ratio) / ratio;
            let error_sigma = paired_stderr(
                per_replica,
                &r.replica_thickness_ratios,
                (1.0 / ratio, -value / (ratio * ratio)),
                (value_sigma, sigma),
            );
            add(
                format!("{angle:.0} deg: normalised sample ratio ({kind}) within 5 % of the thickness ratio"),
                format!(
                    "{value:.3} vs {ratio:.3} ({:+.1} +- {:.1} %)",
                    100.0 * error,
                    100.0 * error_sigma
                ),
                Verdict::at_most(
                    error.abs() - 2.0 * error_sigma,
                    error.abs() + 2.0 * error_sigma,
                    0.05,
                ),
            );
        }
        add(
            format!(
                "{angle:.0} deg: RSD of Eq. 12 within 2 % (absolute) of the average tablet's Eq. 9"
            ),
            format!(
                "{:.4} vs {:.4} ({:+.4}; without noise {:.4})",
                r.rsd_cap_band,
                r.rsd_average_tablet,
                r.rsd_cap_band - r.rsd_average_tablet,
                r.rsd_average_tablet_noise_free
            ),
            eq12_verdict(r),
        );
        if shape == "biconvex" {
            let (alpha, sigma) = (r.alpha, r.thickness_ratio_stderr * r.beta);
            add(
                format!("{angle:.0} deg: alpha within 1.7-2.2 (Fig. 10)"),
                format!("{alpha:.3} +- {sigma:.3}"),
                Verdict::inside(alpha - 2.0 * sigma, alpha + 2.0 * sigma, 1.7, 2.2),
            );
        }
    }
    let at = |angle: f64| {
        shape_rows
            .iter()
            .find(|r| (r.spray_angle_deg - angle).abs() < 1e-9)
    };
    if let (Some(r30), Some(r60)) = (at(30.0), at(60.0)) {
        let larger_at_30 = match shape {
            "biconvex" => Some(true),
            "flat" | "star" => Some(false),
            _ => None,
        };
        if let Some(larger) = larger_at_30 {
            let difference = r30.rsd_cap_band - r60.rsd_cap_band;
            let sigma = paired_stderr(
                &r30.replica_rsd_cap_band,
                &r60.replica_rsd_cap_band,
                (1.0, -1.0),
                (r30.rsd_cap_band_stderr, r60.rsd_cap_band_stderr),
            );
            let signed = if larger { difference } else { -difference };
            add(
                format!(
                    "RSD of Eq. 12 {} at 30 deg than at 60 deg (Section 4.3)",
                    if larger { "larger" } else { "smaller" }
                ),
                format!(
                    "{:.4} vs {:.4} ({difference:+.4} +- {sigma:.4})",
                    r30.rsd_cap_band, r60.rsd_cap_band
                ),
                Verdict::at_most(-signed - 2.0 * sigma, -signed + 2.0 * sigma, 0.0),
            );
        }
        if shape == "flat" {
            let (angle, sigma) = interpolated_optimum(r30, r60);
            add(
                "optimum spray angle (ratio 1) at 40-50 deg, by linear interpolation between 30 and 60 deg as the study".into(),
                format!("{angle:.1} +- {sigma:.1} deg"),
                Verdict::inside(angle - 2.0 * sigma, angle + 2.0 * sigma, 40.0, 50.0),
            );
        }
    }
    if let (true, Some(swept)) = (shape == "flat", sweep) {
        let (shown, verdict) = match swept.crossings.first() {
            Some(c) => (
                format!(
                    "{:.1} +- {:.1} deg (swept every 5 deg)",
                    c.spray_angle_deg, c.uncertainty_deg
                ),
                Verdict::inside(
                    c.spray_angle_deg - 2.0 * c.uncertainty_deg,
                    c.spray_angle_deg + 2.0 * c.uncertainty_deg,
                    40.0,
                    50.0,
                ),
            ),
            None => ("no crossing of 1 from 20 to 90 deg".into(), Verdict::Fails),
        };
        add(
            "optimum spray angle (ratio 1) at 40-50 deg, where the swept ratio crosses 1".into(),
            shown,
            verdict,
        );
    }
    out
}

/// Where the line through the ratios at 30 and 60 deg reaches 1 (the
/// study's "linear approximation", Section 4.2), with its standard
/// uncertainty from theirs (linearised; with replicas, replica by replica,
/// see [`paired_stderr`]).
fn interpolated_optimum(r30: &Row, r60: &Row) -> (f64, f64) {
    let (a, b) = (r30.thickness_ratio, r60.thickness_ratio);
    let angle = 30.0 + 30.0 * (1.0 - a) / (b - a);
    // d angle / d a = 30 (1 - b) / (b - a)^2, d angle / d b = -30 (1 - a) / (b - a)^2.
    let scale = 30.0 / (b - a).powi(2);
    let sigma = paired_stderr(
        &r30.replica_thickness_ratios,
        &r60.replica_thickness_ratios,
        (scale * (1.0 - b), -scale * (1.0 - a)),
        (r30.thickness_ratio_stderr, r60.thickness_ratio_stderr),
    );
    (angle, sigma)
}

/// The claims that compare shapes: the elliptic tablet's ratio at 30 deg
/// close to 1 (within 0.05) and the flat tablet's smaller (Section 4.2).
pub fn across_shapes(rows: &[Row]) -> Vec<Check> {
    let at = |shape: &str| {
        rows.iter()
            .find(|r| r.shape == shape && (r.spray_angle_deg - 30.0).abs() < 1e-9)
    };
    let mut out = Vec::new();
    if let Some(e) = at("ellipse") {
        let (gap, sigma) = ((e.thickness_ratio - 1.0).abs(), e.thickness_ratio_stderr);
        out.push(Check {
            shape: "ellipse".into(),
            claim: "thickness ratio at 30 deg close to 1 (within 0.05)".into(),
            pancoat: format!("{:.3} +- {sigma:.3}", e.thickness_ratio),
            verdict: Verdict::at_most(gap - 2.0 * sigma, gap + 2.0 * sigma, 0.05),
        });
        if let Some(f) = at("flat") {
            let difference = e.thickness_ratio - f.thickness_ratio;
            let sigma = e.thickness_ratio_stderr.hypot(f.thickness_ratio_stderr);
            out.push(Check {
                shape: "flat".into(),
                claim: "thickness ratio at 30 deg smaller than the elliptic tablet's".into(),
                pancoat: format!(
                    "{:.3} vs {:.3} ({:+.3} +- {sigma:.3})",
                    f.thickness_ratio, e.thickness_ratio, -difference
                ),
                verdict: Verdict::at_most(
                    -difference - 2.0 * sigma,
                    -difference + 2.0 * sigma,
                    0.0,
                ),
            });
        }
    }
    out
}

/// Eq. 12 against Eq. 9 (see [`checks`]).
fn eq12_verdict(r: &Row) -> Verdict {
    if (r.rsd_average_tablet - r.rsd_cap_band).abs() <= 0.02 {
        return Verdict::Holds;
    }
    let eq12 = r.rsd_cap_band;
    let margin = 2.0 * r.within_region_pattern_variance_stderr;
    let gap = |pattern: f64| (eq12 * eq12 + pattern.max(0.0)).sqrt() - eq12;
    let pattern = r.within_region_pattern_variance;
    Verdict::at_most(gap(pattern - margin), gap(pattern + margin), 0.02)
}

/// The table of `reproduction.md`: the rows, each shape's sweep, then the
/// claims with their verdicts and a count; `command` is the command line
/// that made it.
pub fn markdown(reproduction: &Reproduction, command: &str) -> String {
    let (rows, checks) = (&reproduction.rows, &reproduction.checks);
    let errors = if reproduction.replicas > 1 {
        format!(
            "Every number is the mean over {} independent beds (replicas, seeds 1, 2, ...); its \
             standard error combines their scatter with each run's batch means \
             (docs/config.md, \"Replicas\")",
            reproduction.replicas
        )
    } else {
        "Each ratio carries its standard error (batch means over 8 blocks of frames of one run; \
         a rerun with another seed scatters more, docs/config.md, \"Replicas\")"
            .to_string()
    };
    let mut text = format!(
        "# The study reproduced\n\nMade by `{command}`. The study's values: beta (Table 1 / Fig. 11 caption) and its claims \
         (Sections 4.2-4.3, Fig. 7-10, 11, Appendix A). An honest miss is a result.\n\n\
         {errors}; Eq. 9 is also given without its sampling noise (even/odd tablet split, \
         docs/coating.md). A claim is undecided when two standard errors straddle its limit.\n\n\
         | shape | angle (deg) | beta (study) | beta | alpha | thickness ratio | norm. sample ratio cyl | cone | RSD Eq. 9 | Eq. 9 without noise | RSD Eq. 12 |\n\
         | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n"
    );
    for r in rows {
        let _ = writeln!(
            text,
            "| {} | {:.0} | {} | {:.4} | {:.3} | {:.3} +- {:.3} | {:.3} +- {:.3} | {:.3} +- {:.3} | {:.4} | {:.4} | {:.4} +- {:.4} |",
            r.shape,
            r.spray_angle_deg,
            r.study_beta,
            r.beta,
            r.alpha,
            r.thickness_ratio,
            r.thickness_ratio_stderr,
            r.normalised_sample_ratio_cylinder,
            r.normalised_sample_ratio_cylinder_stderr,
            r.normalised_sample_ratio_cone,
            r.normalised_sample_ratio_cone_stderr,
            r.rsd_average_tablet,
            r.rsd_average_tablet_noise_free,
            r.rsd_cap_band,
            r.rsd_cap_band_stderr
        );
    }
    if !reproduction.sweeps.is_empty() {
        text.push_str(
            "\nWhere caps and bands coat equally (the thickness ratio crosses 1, swept every 5 deg from 20 to 90):\n\n\
             | shape | angle (deg) | each replica |\n| --- | --- | --- |\n",
        );
        for swept in &reproduction.sweeps {
            let crossing = swept
                .crossings
                .first()
                .map_or("no crossing".to_string(), |c| {
                    format!("{:.1} +- {:.1}", c.spray_angle_deg, c.uncertainty_deg)
                });
            let each: Vec<String> = swept
                .replica_crossings
                .iter()
                .map(|own| {
                    own.first().map_or("none".to_string(), |c| {
                        format!("{:.1} +- {:.1}", c.spray_angle_deg, c.uncertainty_deg)
                    })
                })
                .collect();
            let _ = writeln!(
                text,
                "| {} | {crossing} | {} |",
                swept.shape,
                if each.is_empty() {
                    "-".to_string()
                } else {
                    each.join(", ")
                }
            );
        }
    }
    text.push_str(
        "\n| shape | the study's claim | pancoat | verdict |\n| --- | --- | --- | --- |\n",
    );
    for c in checks {
        let _ = writeln!(
            text,
            "| {} | {} | {} | {} |",
            c.shape,
            c.claim,
            c.pancoat,
            c.verdict.word()
        );
    }
    let count = |v: Verdict| checks.iter().filter(|c| c.verdict == v).count();
    let _ = writeln!(
        text,
        "\nOf {} claims: {} hold, {} fail, {} undecided at this run length.",
        checks.len(),
        count(Verdict::Holds),
        count(Verdict::Fails),
        count(Verdict::Undecided)
    );
    text
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(angle: f64, ratio: f64, cyl: f64, rsd9: f64, rsd12: f64) -> Row {
        Row {
            thickness_ratio_stderr: 0.01,
            normalised_sample_ratio_cylinder_stderr: 0.005,
            normalised_sample_ratio_cone_stderr: 0.005,
            rsd_cap_band_stderr: 0.001,
            within_region_pattern_variance: rsd9 * rsd9 - rsd12 * rsd12 - 1e-6,
            within_region_pattern_variance_stderr: 1e-6,
            within_region_noise_rsd: 1e-3,
            rsd_average_tablet_noise_free: rsd9,
            shape: "flat".into(),
            spray_angle_deg: angle,
            study_beta: 1.323,
            beta: 1.321,
            alpha: ratio * 1.321,
            thickness_ratio: ratio,
            normalised_sample_ratio_cylinder: cyl,
            normalised_sample_ratio_cone: cyl,
            rsd_average_tablet: rsd9,
            rsd_cap_band: rsd12,
            replica_thickness_ratios: Vec::new(),
            replica_rsd_cap_band: Vec::new(),
            replica_normalised_sample_ratio_cylinder: Vec::new(),
            replica_normalised_sample_ratio_cone: Vec::new(),
        }
    }

    #[test]
    fn claims_are_judged_on_the_numbers() {
        let rows = [
            row(30.0, 0.81, 0.82, 0.10, 0.09),
            row(60.0, 0.99, 1.10, 0.05, 0.001),
        ];
        let found = checks("flat", &rows, None);
        let verdict = |needle: &str| {
            found
                .iter()
                .filter(|c| c.claim.contains(needle))
                .map(|c| c.verdict)
                .collect::<Vec<_>>()
        };
        use Verdict::{Fails, Holds, Undecided};
        assert_eq!(verdict("beta"), [Holds]);
        assert_eq!(verdict("below 1 at 30"), [Holds]);
        // 0.99 +- 0.01: two standard errors straddle 1.
        assert_eq!(verdict("above 1 at 60"), [Undecided]);
        assert_eq!(
            verdict("30 deg: normalised sample ratio (cylinder)"),
            [Holds]
        );
        assert_eq!(
            verdict("60 deg: normalised sample ratio (cylinder)"),
            [Fails]
        );
        assert_eq!(verdict("30 deg: RSD"), [Holds]);
        assert_eq!(verdict("60 deg: RSD"), [Fails]);
    }

    #[test]
    fn the_optimum_the_rsd_order_and_the_shapes_compared() {
        let rows = [
            row(30.0, 0.85, 0.85, 0.10, 0.09),
            row(60.0, 1.10, 1.10, 0.05, 0.001),
        ];
        let crossing = |angle: f64| SweepResult {
            shape: "flat".into(),
            cap_band_area_ratio: 1.321,
            frames: 10,
            points: Vec::new(),
            crossings: vec![super::super::sweep::Crossing {
                spray_angle_deg: angle,
                uncertainty_deg: 1.0,
            }],
            replicas: 1,
            replica_crossings: Vec::new(),
        };
        let verdict = |found: &[Check], needle: &str| {
            found
                .iter()
                .filter(|c| c.claim.contains(needle))
                .map(|c| c.verdict)
                .collect::<Vec<_>>()
        };
        use Verdict::{Fails, Holds, Undecided};
        // 30 + 30 x 0.15 / 0.25 = 48 deg, +- 0.9: inside 40-50.
        let found = checks("flat", &rows, Some(&crossing(55.0)));
        assert_eq!(verdict(&found, "linear interpolation"), [Holds]);
        assert_eq!(verdict(&found, "swept ratio crosses 1"), [Fails]);
        assert_eq!(verdict(&found, "smaller at 30 deg"), [Fails]);
        let found = checks("flat", &rows, Some(&crossing(49.0)));
        assert_eq!(verdict(&found, "swept ratio crosses 1"), [Undecided]);
        let found = checks("flat", &rows, Some(&crossing(45.0)));
        assert_eq!(verdict(&found, "swept ratio crosses 1"), [Holds]);
        // The biconvex tablet: larger at 30 holds here; alpha = ratio x beta.
        // alpha 1.72 +- 2 x 0.0132 straddles 1.7; 1.95 lies inside; 1.5 below.
        let mut biconvex = rows.clone();
        (biconvex[0].alpha, biconvex[1].alpha) = (1.72, 1.95);
        let found = checks("biconvex", &biconvex, None);
        assert_eq!(verdict(&found, "larger at 30 deg"), [Holds]);
        assert_eq!(verdict(&found, "alpha within 1.7-2.2"), [Undecided, Holds]);
        biconvex[1].alpha = 1.5;
        let found = checks("biconvex", &biconvex, None);
        assert_eq!(verdict(&found, "alpha within 1.7-2.2"), [Undecided, Fails]);
        // Across shapes: the ellipse near 1 at 30 deg, the flat tablet below it.
        let mut ellipse = row(30.0, 0.975, 0.975, 0.05, 0.02);
        ellipse.shape = "ellipse".into();
        let all = [rows[0].clone(), ellipse];
        let found = across_shapes(&all);
        assert_eq!(verdict(&found, "close to 1"), [Holds]);
        assert_eq!(verdict(&found, "smaller than the elliptic"), [Holds]);
    }

    #[test]
    fn an_uncertain_pattern_leaves_eq12_undecided() {
        // Eq. 9 0.06 vs Eq. 12 0.02, and a noise of 0.05 in Eq. 9: the
        // pattern's variance is 0.0007; with the noise gone the gap would be
        // 0.0123, within 0.02.
        let mut r = row(30.0, 0.9, 0.9, 0.06, 0.02);
        r.within_region_noise_rsd = 0.05;
        r.within_region_pattern_variance = 0.06f64.powi(2) - 0.02f64.powi(2) - 0.05f64.powi(2);
        r.within_region_pattern_variance_stderr = 1e-5;
        assert_eq!(eq12_verdict(&r), Verdict::Holds);
        // The same estimate, but so uncertain that a gap over 0.02 is possible.
        r.within_region_pattern_variance_stderr = 5e-4;
        assert_eq!(eq12_verdict(&r), Verdict::Undecided);
        // No noise: the pattern alone puts them 0.04 apart.
        r.within_region_noise_rsd = 1e-4;
        r.within_region_pattern_variance = 0.06f64.powi(2) - 0.02f64.powi(2);
        r.within_region_pattern_variance_stderr = 1e-5;
        assert_eq!(eq12_verdict(&r), Verdict::Fails);
    }

    /// Four replicas of `mean + offsets`, each with its own error `error`.
    fn replicas(mean: f64, offsets: [f64; 4], error: f64) -> Vec<(f64, f64)> {
        offsets.iter().map(|d| (mean + d, error)).collect()
    }

    #[test]
    fn two_angles_of_the_same_beds_are_paired_replica_by_replica() {
        let spread = [-0.015, -0.005, 0.005, 0.015];
        let mut rows = [
            row(30.0, 0.85, 0.85, 0.10, 0.035),
            row(60.0, 1.10, 1.10, 0.05, 0.045),
        ];
        // Each angle alone: sd 0.0129 over sqrt(4); the two in quadrature
        // (0.0091) leave -0.010 undecided.
        rows[0].rsd_cap_band_stderr = (0.0005f64 / 3.0).sqrt() / 2.0;
        rows[1].rsd_cap_band_stderr = rows[0].rsd_cap_band_stderr;
        let order = |rows: &[Row]| {
            checks("flat", rows, None)
                .into_iter()
                .find(|c| c.claim.contains("smaller at 30 deg"))
                .map(|c| c.verdict)
        };
        assert_eq!(order(&rows), Some(Verdict::Undecided));
        // Beds that raise Eq. 12 at both angles alike: every replica's
        // difference is -0.010, known to sqrt(2) x 0.001 / sqrt(4).
        let difference_error = |rows: &[Row]| {
            paired_stderr(
                &rows[0].replica_rsd_cap_band,
                &rows[1].replica_rsd_cap_band,
                (1.0, -1.0),
                (1.0, 1.0),
            )
        };
        rows[0].replica_rsd_cap_band = replicas(0.035, spread, 0.001);
        rows[1].replica_rsd_cap_band = replicas(0.045, spread, 0.001);
        let paired = difference_error(&rows);
        assert!(
            (paired - 2f64.sqrt() * 0.001 / 2.0).abs() < 1e-12,
            "{paired}"
        );
        assert_eq!(order(&rows), Some(Verdict::Holds));
        // Beds that move them apart: the differences -0.04 ... +0.02 scatter
        // by sd sqrt(0.002 / 3), over sqrt(4).
        let reversed = [0.015, 0.005, -0.005, -0.015];
        rows[1].replica_rsd_cap_band = replicas(0.045, reversed, 0.001);
        let apart = difference_error(&rows);
        assert!(
            (apart - (0.002f64 / 3.0).sqrt() / 2.0).abs() < 1e-12,
            "{apart}"
        );
        assert_eq!(order(&rows), Some(Verdict::Undecided));
        // The interpolated optimum of ratios 0.85 and 1.10 that move
        // together by d: angle - 48 = -(48 + 72) d to first order, so its
        // error is 120 sd(d) / sqrt(4) (the angles alone in quadrature
        // would give 86.5 sd(d) / 2).
        let moves = [-0.02, -0.01, 0.01, 0.02];
        rows[0].replica_thickness_ratios = replicas(0.85, moves, 1e-4);
        rows[1].replica_thickness_ratios = replicas(1.10, moves, 1e-4);
        let (angle, sigma) = interpolated_optimum(&rows[0], &rows[1]);
        let sd = (2.0 * (0.0004 + 0.0001) / 3.0f64).sqrt();
        assert!((angle - 48.0).abs() < 1e-9);
        assert!((sigma - 120.0 * sd / 2.0).abs() < 1e-9, "{sigma}");
        // A sample ratio 4 % under the thickness ratio in every bed, whose
        // ratios scatter by 0.03: paired, the difference is known to the
        // runs' own errors and lies within 5 %; taken apart, it would not be.
        let beds = [-0.03, -0.01, 0.01, 0.03];
        let mut r = row(30.0, 0.90, 0.864, 0.1, 0.09);
        r.replica_thickness_ratios = replicas(0.90, beds, 1e-3);
        r.replica_normalised_sample_ratio_cylinder =
            beds.iter().map(|d| (0.96 * (0.90 + d), 1e-3)).collect();
        (
            r.thickness_ratio_stderr,
            r.normalised_sample_ratio_cylinder_stderr,
        ) = (0.0129, 0.0124);
        let cylinder = |r: &Row| {
            checks("flat", std::slice::from_ref(r), None)
                .into_iter()
                .find(|c| c.claim.contains("(cylinder)"))
                .map(|c| c.verdict)
        };
        assert_eq!(cylinder(&r), Some(Verdict::Holds));
        r.replica_thickness_ratios.clear();
        assert_eq!(cylinder(&r), Some(Verdict::Undecided));
        // Without replicas: the two errors (0.01 each) in quadrature.
        let (_, single) = interpolated_optimum(
            &row(30.0, 0.85, 0.85, 0.1, 0.09),
            &row(60.0, 1.10, 1.10, 0.05, 0.001),
        );
        assert!((single - 0.01 * 48f64.hypot(72.0)).abs() < 1e-9, "{single}");
    }

    #[test]
    fn built_in_studies_parse() {
        for shape in ShapeName::ALL {
            let config = builtin_study(shape).expect("valid study");
            assert_eq!(config.tablets.shape, shape);
            assert_eq!(config.spray.len(), 2);
        }
    }
}
