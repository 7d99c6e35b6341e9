//! A small study driven from Rust instead of the command line: 100 flat
//! tablets tumbled for 1 s, sprayed at 30 and 60 degrees, with the report
//! written as `pancoat run` writes it.
//!
//! ```sh
//! cargo run --release -p pancoat --example small_study -- [OUT_DIR]
//! ```

use std::path::PathBuf;

use pancoat::config::StudyConfig;
use pancoat::geometry::ShapeName;
use pancoat::progress::Progress;
use pancoat::study::{RunOptions, Study};

/// Prints each stage once and every note, nothing in between.
struct StageLog;

impl Progress for StageLog {
    fn stage(&mut self, name: &str, total: Option<u64>) {
        match total {
            Some(total) => eprintln!("{name}: {total} frames"),
            None => eprintln!("{name}"),
        }
    }

    fn note(&mut self, line: &str) {
        eprintln!("  {line}");
    }

    fn warn(&mut self, line: &str) {
        eprintln!("  {line}");
    }
}

fn main() -> anyhow::Result<()> {
    let out = std::env::args().nth(1).map_or_else(
        || std::env::temp_dir().join("pancoat-small-study"),
        PathBuf::from,
    );
    let mut config = StudyConfig::default();
    config.tablets.shape = ShapeName::Flat;
    config.tablets.count = 100;
    config.dem.duration_s = Some(1.0);
    let study = Study::try_from(config)?;
    let results = study.run(&out, &RunOptions::default(), &mut StageLog)?;
    println!(
        "{} tablets of beta {:.3}, {} frames over {:.2} s",
        results.coating.tablets,
        results.tablet.cap_band_area_ratio,
        results.coating.frames,
        results.provenance.rotating_time_s
    );
    for setup in &results.coating.setups {
        let m = &setup.main;
        println!(
            "spray {:>4.1} deg: mu_c/mu_b {:.3} +- {:.3}, RSD {:.4} (Eq. 9) {:.4} (Eq. 12)",
            setup.spray_angle_deg,
            m.thickness_ratio,
            setup.uncertainty.thickness_ratio_stderr,
            m.rsd_average_tablet,
            m.rsd_cap_band
        );
    }
    println!("report: {}", out.join("report.html").display());
    Ok(())
}
