//! `pancoat reproduce --out DIR`: runs the study's four shapes (the configs
//! of `studies/`, built in), each coated at 30 and 60 degrees, and writes a
//! table of pancoat's numbers beside the study's values and claims, each
//! marked as holding or not (`DIR/reproduction.md`, `DIR/reproduction.json`).

use std::fmt::Write as _;
use std::path::PathBuf;

use anyhow::Context;
use clap::Args;
use pancoat_coating::CoatingResults;
use pancoat_geometry::io::write_atomically;
use serde::Serialize;

use super::run::run_study;
use crate::config::StudyConfig;

/// The study's configs, one per shape (also in `studies/`).
const STUDIES: [(&str, f64, &str); 4] = [
    (
        "biconvex",
        1.94,
        include_str!("../../../../studies/biconvex.toml"),
    ),
    ("flat", 1.323, include_str!("../../../../studies/flat.toml")),
    (
        "ellipse",
        1.257,
        include_str!("../../../../studies/ellipse.toml"),
    ),
    ("star", 1.143, include_str!("../../../../studies/star.toml")),
];

/// Arguments of `pancoat reproduce`.
#[derive(Debug, Args)]
pub struct ReproduceArgs {
    /// Output folder: one sub-folder per shape, and the table.
    #[arg(long)]
    out: PathBuf,
    /// Only these shapes (default: all four).
    #[arg(long = "shape")]
    shapes: Vec<String>,
    /// Rotating time, s, for every shape (default: the preset's).
    #[arg(long, value_name = "SECONDS")]
    duration: Option<f64>,
    /// `quick` (default) or `paper`.
    #[arg(long, value_parser = ["quick", "paper"])]
    preset: Option<String>,
    /// Reuse trajectories already in the output folders.
    #[arg(long)]
    reuse_trajectory: bool,
    /// No progress bars.
    #[arg(long)]
    quiet: bool,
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
    /// Whether it holds.
    pub holds: bool,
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
}

fn rows(shape: &str, study_beta: f64, results: &CoatingResults) -> Vec<Row> {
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
        })
        .collect()
}

/// The study's claims (Sections 3.1, 4.2, 4.3, Appendix A) checked on the
/// rows of one shape.
pub fn checks(shape: &str, shape_rows: &[Row]) -> Vec<Check> {
    let mut out = Vec::new();
    let mut add = |claim: String, pancoat: String, holds: bool| {
        out.push(Check {
            shape: shape.to_string(),
            claim,
            pancoat,
            holds,
        });
    };
    if let Some(r) = shape_rows.first() {
        let error = (r.beta - r.study_beta) / r.study_beta;
        add(
            format!("beta = {} within 1 %", r.study_beta),
            format!("{:.4} ({:+.2} %)", r.beta, 100.0 * error),
            error.abs() <= 0.01,
        );
    }
    for r in shape_rows {
        let angle = r.spray_angle_deg;
        if (angle - 30.0).abs() < 1e-9 {
            add(
                "thickness ratio below 1 at 30 deg".into(),
                format!("{:.3}", r.thickness_ratio),
                r.thickness_ratio < 1.0,
            );
        }
        if (angle - 60.0).abs() < 1e-9 {
            add(
                "thickness ratio above 1 at 60 deg".into(),
                format!("{:.3}", r.thickness_ratio),
                r.thickness_ratio > 1.0,
            );
        }
        for (kind, value) in [
            ("cylinder", r.normalised_sample_ratio_cylinder),
            ("cone", r.normalised_sample_ratio_cone),
        ] {
            let error = (value - r.thickness_ratio) / r.thickness_ratio;
            add(
                format!("{angle:.0} deg: normalised sample ratio ({kind}) within 5 % of the thickness ratio"),
                format!("{value:.3} vs {:.3} ({:+.1} %)", r.thickness_ratio, 100.0 * error),
                error.abs() <= 0.05,
            );
        }
        let difference = r.rsd_cap_band - r.rsd_average_tablet;
        add(
            format!(
                "{angle:.0} deg: RSD of Eq. 12 within 2 % (absolute) of the average tablet's Eq. 9"
            ),
            format!(
                "{:.4} vs {:.4} ({:+.4})",
                r.rsd_cap_band, r.rsd_average_tablet, difference
            ),
            difference.abs() <= 0.02,
        );
    }
    out
}

fn markdown(rows: &[Row], checks: &[Check], command: &str) -> String {
    let mut text = format!(
        "# The study reproduced\n\nMade by `{command}`. The study's values: beta (Table 1 / Fig. 11 caption) and its claims \
         (Sections 4.2-4.3, Fig. 7-9, 11, Appendix A). An honest miss is a result.\n\n\
         | shape | angle (deg) | beta (study) | beta | alpha | thickness ratio | norm. sample ratio cyl | cone | RSD Eq. 9 | RSD Eq. 12 |\n\
         | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n"
    );
    for r in rows {
        let _ = writeln!(
            text,
            "| {} | {:.0} | {} | {:.4} | {:.3} | {:.3} | {:.3} | {:.3} | {:.4} | {:.4} |",
            r.shape,
            r.spray_angle_deg,
            r.study_beta,
            r.beta,
            r.alpha,
            r.thickness_ratio,
            r.normalised_sample_ratio_cylinder,
            r.normalised_sample_ratio_cone,
            r.rsd_average_tablet,
            r.rsd_cap_band
        );
    }
    text.push_str("\n| shape | the study's claim | pancoat | holds |\n| --- | --- | --- | --- |\n");
    for c in checks {
        let _ = writeln!(
            text,
            "| {} | {} | {} | {} |",
            c.shape,
            c.claim,
            c.pancoat,
            if c.holds { "yes" } else { "**no**" }
        );
    }
    let held = checks.iter().filter(|c| c.holds).count();
    let _ = writeln!(text, "\n{held} of {} claims hold.", checks.len());
    text
}

/// Runs `pancoat reproduce`.
pub fn run(args: ReproduceArgs) -> anyhow::Result<()> {
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("cannot create {}", args.out.display()))?;
    let mut all_rows = Vec::new();
    let mut all_checks = Vec::new();
    for (shape, study_beta, text) in STUDIES {
        if !args.shapes.is_empty() && !args.shapes.iter().any(|s| s == shape) {
            continue;
        }
        let mut config: StudyConfig =
            toml::from_str(text).with_context(|| format!("built-in study {shape}"))?;
        if let Some(duration) = args.duration {
            config.dem.duration_s = Some(duration);
        }
        if let Some(preset) = &args.preset {
            config.dem.preset = if preset == "paper" {
                pancoat_dem::Preset::Paper
            } else {
                pancoat_dem::Preset::Quick
            };
        }
        config.validate()?;
        eprintln!("== {shape}");
        let results = run_study(
            &config,
            &args.out.join(shape),
            args.reuse_trajectory,
            args.quiet,
        )?;
        let shape_rows = rows(shape, study_beta, &results);
        all_checks.extend(checks(shape, &shape_rows));
        all_rows.extend(shape_rows);
    }
    let command = std::env::args().collect::<Vec<_>>().join(" ");
    let table = markdown(&all_rows, &all_checks, &command);
    write_atomically(&args.out.join("reproduction.md"), table.as_bytes())?;
    let json = serde_json::json!({ "rows": all_rows, "checks": all_checks });
    write_atomically(
        &args.out.join("reproduction.json"),
        serde_json::to_string_pretty(&json)?.as_bytes(),
    )?;
    println!("{table}");
    eprintln!("wrote {}", args.out.join("reproduction.md").display());
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(angle: f64, ratio: f64, cyl: f64, rsd9: f64, rsd12: f64) -> Row {
        Row {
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
        }
    }

    #[test]
    fn claims_are_judged_on_the_numbers() {
        let rows = [
            row(30.0, 0.81, 0.83, 0.10, 0.09),
            row(60.0, 0.99, 1.10, 0.05, 0.001),
        ];
        let found = checks("flat", &rows);
        let verdict = |needle: &str| {
            found
                .iter()
                .filter(|c| c.claim.contains(needle))
                .map(|c| c.holds)
                .collect::<Vec<_>>()
        };
        assert_eq!(verdict("beta"), [true]);
        assert_eq!(verdict("below 1 at 30"), [true]);
        assert_eq!(verdict("above 1 at 60"), [false]);
        assert_eq!(
            verdict("30 deg: normalised sample ratio (cylinder)"),
            [true]
        );
        assert_eq!(
            verdict("60 deg: normalised sample ratio (cylinder)"),
            [false]
        );
        assert_eq!(verdict("60 deg: RSD"), [false]);
    }

    #[test]
    fn built_in_studies_parse() {
        for (shape, _, text) in STUDIES {
            let config: StudyConfig = toml::from_str(text).expect("valid study");
            assert_eq!(config.tablets.shape, shape);
            assert_eq!(config.spray.len(), 2);
        }
    }
}
