//! `pancoat coat`: sprays a trajectory with one or more spray set-ups (image
//! method and ray sampler, Sections 3.2-3.3 of the study; see
//! [`pancoat::study::coat`]) and writes the cap-to-band analysis:
//! `coating.json`, CSV time series, the average tablet's per-triangle
//! thickness and per-tablet coating.

use std::path::PathBuf;

use anyhow::{anyhow, Context};
use clap::Args;
use pancoat::progress::Progress;
use pancoat::study::coat::{
    coat_frames, timing_note, write_coating_files, write_id_pngs, FrameSource,
};
use pancoat::study::outputs::{claim_output_folder, COAT_OUTPUTS};
use pancoat_coating::{CoatingResults, Projection, SpraySetup, SpraySide, STUDY_SPRAY_ANGLES_DEG};
use pancoat_trajectory::parse_numbers;

use crate::cli::import::ImportArgs;
use crate::cli::side_parser;
use crate::cli::tablet_maps_parser;
use crate::cli::terminal::Terminal;
use pancoat_coating::TabletMaps;

/// Arguments of `pancoat coat`.
#[derive(Debug, Args)]
pub struct CoatArgs {
    /// The trajectory (`.pctraj`, CSV or LIGGGHTS/LAMMPS dump).
    trajectory: PathBuf,
    /// Spray angle below the horizontal, degrees; repeat for several
    /// set-ups, all evaluated in one pass (default 30 and 60, Table 2).
    #[arg(long = "spray-angle", value_name = "DEG")]
    spray_angles: Vec<f64>,
    /// Output folder (created if missing).
    #[arg(long)]
    out: PathBuf,
    /// A JSON file holding a list of spray set-ups (keys as in
    /// docs/coating.md); replaces --spray-angle and the flags below.
    #[arg(long, value_name = "FILE")]
    setups: Option<PathBuf>,
    /// Random rays per frame of each type (cylinder, cone); default 6.
    #[arg(long, value_name = "N")]
    rays: Option<u32>,
    /// Pixels across the zone's major axis; default 800 (~251,000 in the zone).
    #[arg(long, value_name = "N")]
    pixels: Option<u32>,
    /// The side the spray points to: `rising` (towards +x, where the wall
    /// carries the bed up) or `falling`.
    #[arg(long, value_parser = side_parser(), default_value = "rising")]
    side: SpraySide,
    /// Nozzle position `X,Y,Z` in mm (default 0,0,0: on the axis at mid-length).
    #[arg(long, allow_hyphen_values = true, value_name = "X,Y,Z")]
    nozzle_mm: Option<String>,
    /// Zone major and minor axes `MAJOR,MINOR` in mm (default 40,20).
    #[arg(long, value_name = "MAJOR,MINOR")]
    zone_mm: Option<String>,
    /// Spray volume rate per pixel, m^3/s (default 1e-13, Table 2).
    #[arg(long, value_name = "M3_PER_S")]
    rate: Option<f64>,
    /// Seed of the ray sampler (default 0).
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Render the image method from the nozzle (elliptic cone) instead of
    /// parallel to the spray (the study's elliptic cylinder).
    #[arg(long)]
    cone_image: bool,
    /// Override the trajectory's frame interval (the Delta t of Eq. 18), s.
    #[arg(long, value_name = "SECONDS")]
    frame_interval: Option<f64>,
    /// How each tablet's per-triangle thickness is kept: `auto` (f64 up to
    /// 1 GiB, else none), `f64`, `f32`, `off` (per-tablet RSDs not computed;
    /// for 1e5-1e6 tablets).
    #[arg(long, default_value = "auto", value_parser = tablet_maps_parser())]
    tablet_maps: TabletMaps,
    /// Write the ID image of this frame (0-based) for every set-up as PNG,
    /// in the study's colour code (Fig. 3).
    #[arg(long, value_name = "FRAME")]
    png_frame: Option<usize>,
    /// Overwrite the outputs of an earlier `pancoat coat` in the output folder.
    #[arg(long)]
    force: bool,
    #[command(flatten)]
    import: ImportArgs,
}

/// Runs `pancoat coat`.
pub fn run(args: CoatArgs) -> anyhow::Result<()> {
    let setups = spray_setups(&args)?;
    // Refuse unworkable set-ups before reading a large trajectory (the pan's
    // bounds are checked once the header is known).
    for setup in &setups {
        setup.validate(None)?;
    }
    claim_output_folder(&args.out, &COAT_OUTPUTS, args.force)?;
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("cannot create the output folder {}", args.out.display()))?;
    let mut progress = Terminal::new(false);
    let mut source = FrameSource::open(&args.trajectory, &args.import.options()?, &mut progress)?;
    let started = std::time::Instant::now();
    let mut pictures = Vec::new();
    let coater = coat_frames(
        &mut source,
        &args.trajectory,
        setups,
        args.frame_interval,
        args.tablet_maps,
        &mut progress,
        |index, frame, coater| {
            if args.png_frame == Some(index) {
                pictures.extend(write_id_pngs(coater, frame, index, &args.out)?);
            }
            Ok(())
        },
    )?;
    progress.note(&timing_note(&coater, started.elapsed().as_secs_f64()));
    let results = coater.results();
    let trajectory = args.trajectory.display().to_string();
    write_coating_files(&args.out, &trajectory, &results, &mut progress)?;
    for picture in &pictures {
        progress.note(&format!("wrote {}", picture.display()));
    }
    print_summary(&results);
    Ok(())
}

/// The set-ups from `--setups FILE` or from the flags.
fn spray_setups(args: &CoatArgs) -> anyhow::Result<Vec<SpraySetup>> {
    if let Some(path) = &args.setups {
        let text = std::fs::read_to_string(path)
            .with_context(|| format!("cannot read {}", path.display()))?;
        let setups: Vec<SpraySetup> = serde_json::from_str(&text).with_context(|| {
            format!("{}: expected a JSON list of spray set-ups", path.display())
        })?;
        return Ok(setups);
    }
    let angles = if args.spray_angles.is_empty() {
        STUDY_SPRAY_ANGLES_DEG.to_vec()
    } else {
        args.spray_angles.clone()
    };
    let base = base_setup(args)?;
    Ok(angles
        .into_iter()
        .map(|angle| SpraySetup {
            spray_angle_deg: angle,
            ..base.clone()
        })
        .collect())
}

fn base_setup(args: &CoatArgs) -> anyhow::Result<SpraySetup> {
    let mut setup = SpraySetup::default();
    if let Some(rays) = args.rays {
        setup.rays_per_frame = rays;
    }
    if let Some(pixels) = args.pixels {
        setup.pixels_across = pixels;
    }
    if let Some(rate) = args.rate {
        setup.volume_rate_per_pixel_m3_s = rate;
    }
    if let Some(text) = &args.nozzle_mm {
        setup.nozzle_mm = parse_numbers::<3>(text)
            .map_err(|why| anyhow!("--nozzle-mm {text}: give X,Y,Z in mm ({why})"))?;
    }
    if let Some(text) = &args.zone_mm {
        let [major, minor] = parse_numbers::<2>(text)
            .map_err(|why| anyhow!("--zone-mm {text}: give MAJOR,MINOR in mm ({why})"))?;
        setup.zone_major_mm = major;
        setup.zone_minor_mm = minor;
    }
    setup.side = args.side;
    setup.seed = args.seed;
    if args.cone_image {
        setup.image_projection = Projection::Perspective;
    }
    Ok(setup)
}

fn print_summary(results: &CoatingResults) {
    println!(
        "{:>9} {:>7} {:>9} {:>7} {:>7} {:>7} {:>9} {:>9} {:>9}",
        "theta_deg", "beta", "mu_c/mu_b", "alpha", "m/beta", "m/beta", "rsd_eq9", "rsd_eq12", "cov"
    );
    println!(
        "{:>9} {:>7} {:>9} {:>7} {:>7} {:>7}",
        "", "", "", "", "cyl", "cone"
    );
    for result in &results.setups {
        let m = &result.main;
        println!(
            "{:>9} {:>7.3} {:>9.3} {:>7.3} {:>7.3} {:>7.3} {:>9.4} {:>9.4} {:>9.3}",
            result.spray_angle_deg,
            m.cap_band_area_ratio,
            m.thickness_ratio,
            m.projected_area_ratio,
            m.normalised_sample_ratio_cylinder,
            m.normalised_sample_ratio_cone,
            m.rsd_average_tablet,
            m.rsd_cap_band,
            m.inter_tablet_cov
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::Parser;
    use glam::{DQuat, DVec3};
    use pancoat_geometry::Pose;
    use pancoat_trajectory::Frame;
    use std::path::Path;

    #[derive(Debug, Parser)]
    struct Cli {
        #[command(flatten)]
        args: CoatArgs,
    }

    /// Two frames of 12 flat tablets lying face-up below the nozzle.
    fn write_bed(path: &Path, poison: bool) {
        let poses: Vec<Pose> = (0..12)
            .map(|n| Pose {
                position: DVec3::new(
                    (n % 4) as f64 * 0.009 - 0.0135,
                    -0.02,
                    (n / 4) as f64 * 0.009 - 0.009,
                ),
                orientation: DQuat::from_rotation_x(-std::f64::consts::FRAC_PI_2),
            })
            .collect();
        let mut frames: Vec<Frame> = (0..2)
            .map(|f| Frame {
                time_s: f as f64 * 0.05,
                poses: poses.clone(),
                velocities: None,
                angular_velocities: None,
            })
            .collect();
        if poison {
            frames[1].poses[5].position.x = f64::NAN;
        }
        std::fs::write(path, pancoat_trajectory::csv::frames_to_csv(&frames)).expect("write csv");
    }

    fn parse(words: &[&str]) -> CoatArgs {
        Cli::try_parse_from(std::iter::once("coat").chain(words.iter().copied()))
            .expect("arguments parse")
            .args
    }

    #[test]
    fn coat_writes_the_issue_keys_and_tables() {
        let dir = std::env::temp_dir().join(format!("pancoat-coat-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("temp dir");
        let csv = dir.join("bed.csv");
        write_bed(&csv, false);
        let out = dir.join("out");
        let words = [
            csv.to_str().unwrap_or_default(),
            "--spray-angle",
            "90",
            "--spray-angle",
            "60",
            "--out",
            out.to_str().unwrap_or_default(),
            "--shape",
            "flat",
            "--pixels",
            "200",
            "--rays",
            "500",
        ];
        run(parse(&words)).expect("coat runs");
        let text = std::fs::read_to_string(out.join("coating.json")).expect("coating.json");
        let json: serde_json::Value = serde_json::from_str(&text).expect("json");
        let setup = &json["setups"][0];
        for key in [
            "spray_angle_deg",
            "cap_band_area_ratio",
            "thickness_ratio",
            "projected_area_ratio",
            "sample_ratio_cylinder",
            "sample_ratio_cone",
            "rsd_average_tablet",
            "rsd_cap_band",
            "inter_tablet_cov",
            "deposited_volume_m3",
            "sprayed_volume_m3",
            "frames_with_buried_nozzle",
            "pixels_behind_nozzle_plane",
            "min_bed_clearance_mm",
            "uncertainty",
            "average_tablet_spread",
        ] {
            assert!(setup.get(key).is_some(), "coating.json lacks {key}");
        }
        assert_eq!(setup["spray_angle_deg"], 90.0);
        // Face-up flat tablets under a vertical spray: only caps are coated.
        assert!(
            setup["thickness_ratio"].is_null()
                || setup["thickness_ratio"].as_f64().is_some_and(|r| r > 1e3)
        );
        let series =
            std::fs::read_to_string(out.join("setup0_theta90_series.csv")).expect("series");
        assert_eq!(series.lines().count(), 3);
        let average = std::fs::read_to_string(out.join("setup1_theta60_average_tablet.csv"))
            .expect("average");
        assert!(average.lines().nth(1).is_some_and(|l| l.starts_with("0,")));
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn coat_refuses_non_finite_poses_and_bad_setups() {
        let dir = std::env::temp_dir().join(format!("pancoat-coat-bad-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("temp dir");
        let csv = dir.join("bed.csv");
        write_bed(&csv, true);
        let out = dir.join("out");
        let (csv, out) = (
            csv.to_str().unwrap_or_default(),
            out.to_str().unwrap_or_default(),
        );
        let error = run(parse(&[csv, "--out", out, "--pixels", "100"])).expect_err("NaN pose");
        let message = format!("{error:#}");
        // The CSV reader refuses it by line; the coater by frame and tablet
        // for inputs that get past their reader.
        let named = message.contains("line 19")
            || (message.contains("frame 1") && message.contains("tablet 5"));
        assert!(named && message.contains("finite"), "{message}");
        let error = run(parse(&[csv, "--out", out, "--pixels", "0"])).expect_err("zero pixels");
        assert!(format!("{error:#}").contains("pixels_across"));
        let _ = std::fs::remove_dir_all(&dir);
    }
}
