//! `pancoat coat`: sprays a trajectory with one or more spray set-ups (image
//! method and ray sampler, Sections 3.2-3.3 of the study) and writes the
//! cap-to-band analysis: `coating.json`, CSV time series, the average
//! tablet's per-triangle thickness and per-tablet coating.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use anyhow::{bail, Context};
use clap::{Args, ValueEnum};
use pancoat_coating::image::write_id_png;
use pancoat_coating::{
    Coater, CoatingOptions, CoatingResults, Projection, Scene, SetupResult, ShapeModel, SpraySetup,
    SpraySide,
};
use pancoat_geometry::io::write_atomically;
use pancoat_trajectory::{
    builtin_shape_record, load_trajectory_with_report, tablet_shape_record, Frame, InputFormat,
    ShapeChoice, ShapeRecord, TrajectoryHeader, TrajectoryReader,
};

use super::trajectory::ImportArgs;

/// Which side of the pan the spray points to.
#[derive(Debug, Clone, Copy, ValueEnum)]
enum Side {
    /// Towards +x, where the wall carries the bed up (default).
    Rising,
    /// Towards -x.
    Falling,
}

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
    /// The side the spray points to.
    #[arg(long, value_enum, default_value = "rising")]
    side: Side,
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
    /// Write the ID image of this frame (0-based) for every set-up as PNG,
    /// in the study's colour code (Fig. 3).
    #[arg(long, value_name = "FRAME")]
    png_frame: Option<usize>,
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
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("cannot create the output folder {}", args.out.display()))?;
    let mut source = FrameSource::open(&args.trajectory, &args.import)?;
    let started = std::time::Instant::now();
    let coater = coat_frames(
        &mut source,
        &args.trajectory,
        setups,
        args.frame_interval,
        |index, frame, coater| {
            if args.png_frame == Some(index) {
                write_pngs(coater, frame, index, &args.out)?;
            }
            let count = coater.frames();
            if index % 100 == 99 {
                eprintln!("coated {count} frames");
            }
            Ok(())
        },
    )?;
    print_timing(&coater, started.elapsed().as_secs_f64());
    let results = coater.results();
    write_outputs(&args, &results)?;
    print_summary(&results);
    Ok(())
}

/// The frame rate and where the time went (stderr).
fn print_timing(coater: &Coater, wall_s: f64) {
    let frames = coater.frames();
    let t = coater.timing();
    let setups = coater.setups().count();
    eprintln!(
        "coated {frames} frames x {setups} set-ups in {wall_s:.1} s ({:.1} frames/s); \
         CPU s summed over set-ups: culling {:.2}, transform {:.2}, rasterisation {:.2}, \
         pixel counting and deposit {:.2}, rays {:.2}, other {:.2}",
        frames as f64 / wall_s.max(1e-9),
        t.render.culling_s,
        t.render.transform_s,
        t.render.raster_s,
        t.counting_s,
        t.rays_s,
        t.other_s
    );
}

/// Sprays every frame of `source` (named `trajectory` in errors) with
/// `setups`, one pass for all of them; `frame_interval_s` overrides the
/// trajectory's Delta t of Eq. 18. `after_frame(index, frame, coater)` runs
/// after each frame is sprayed (progress, snapshots, pictures).
pub fn coat_frames(
    source: &mut FrameSource,
    trajectory: &Path,
    setups: Vec<SpraySetup>,
    frame_interval_s: Option<f64>,
    mut after_frame: impl FnMut(usize, &Frame, &Coater) -> anyhow::Result<()>,
) -> anyhow::Result<Coater> {
    let header = source.header().clone();
    let options = CoatingOptions {
        frame_interval_s: frame_interval_s.unwrap_or(header.frame_interval_s),
        pan: header.pan,
    };
    let mut coater = Coater::new(scene_of(&header)?, setups, options)?;
    let count = source.frame_count();
    if count == 0 {
        bail!("{}: the trajectory holds no frames", trajectory.display());
    }
    for index in 0..count {
        let frame = source.frame(index)?;
        coater
            .add_frame(frame.time_s, &frame.poses)
            .with_context(|| format!("{}", trajectory.display()))?;
        after_frame(index, &frame, &coater)?;
    }
    for warning in coater.nozzle_warnings() {
        eprintln!("{warning}");
    }
    Ok(coater)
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
        vec![30.0, 60.0]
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
        let values =
            numbers(text, 3).with_context(|| format!("--nozzle-mm {text}: give X,Y,Z in mm"))?;
        setup.nozzle_mm = [values[0], values[1], values[2]];
    }
    if let Some(text) = &args.zone_mm {
        let values = numbers(text, 2)
            .with_context(|| format!("--zone-mm {text}: give MAJOR,MINOR in mm"))?;
        setup.zone_major_mm = values[0];
        setup.zone_minor_mm = values[1];
    }
    setup.side = match args.side {
        Side::Rising => SpraySide::Rising,
        Side::Falling => SpraySide::Falling,
    };
    setup.seed = args.seed;
    if args.cone_image {
        setup.image_projection = Projection::Perspective;
    }
    Ok(setup)
}

fn numbers(text: &str, count: usize) -> anyhow::Result<Vec<f64>> {
    let values: Vec<f64> = text
        .split(',')
        .map(|part| part.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .context("not a number")?;
    if values.len() != count {
        bail!("expected {count} numbers, got {}", values.len());
    }
    Ok(values)
}

/// Frames streamed from a `.pctraj`, or held after importing another format.
/// Frames from a native trajectory (read on demand) or an imported one.
pub enum FrameSource {
    /// A `.pctraj` file, read frame by frame.
    Native(Box<TrajectoryReader>, TrajectoryHeader),
    /// An imported file, held in memory.
    Loaded(TrajectoryHeader, Vec<Frame>),
}

impl FrameSource {
    /// Opens a native `.pctraj` file, to be read frame by frame.
    pub fn native(trajectory: &Path) -> anyhow::Result<Self> {
        let reader = TrajectoryReader::open(trajectory)?;
        let header = reader.header().clone();
        Ok(FrameSource::Native(Box::new(reader), header))
    }

    /// Opens `trajectory` in any format the trajectory crate reads.
    pub fn open(trajectory: &Path, import: &ImportArgs) -> anyhow::Result<Self> {
        let options = import.options()?;
        let native = options.format.is_none_or(|f| f == InputFormat::Native)
            && TrajectoryReader::open(trajectory).is_ok();
        if native {
            let reader = TrajectoryReader::open(trajectory)?;
            let mut header = reader.header().clone();
            if let Some(choice) = &options.shape {
                let record = shape_record(choice)?;
                eprintln!("note: coating every tablet as `{}` (--shape)", record.name);
                header.shapes = vec![record];
                header.tablet_shapes.iter_mut().for_each(|s| *s = 0);
            }
            return Ok(FrameSource::Native(Box::new(reader), header));
        }
        let (header, frames, report) = load_trajectory_with_report(trajectory, &options)?;
        eprintln!(
            "read {} frames ({:?}); {}",
            frames.len(),
            report.format,
            report.shape_note
        );
        Ok(FrameSource::Loaded(header, frames))
    }

    /// The trajectory's header.
    pub fn header(&self) -> &TrajectoryHeader {
        match self {
            FrameSource::Native(_, header) | FrameSource::Loaded(header, _) => header,
        }
    }

    /// Number of frames.
    pub fn frame_count(&self) -> usize {
        match self {
            FrameSource::Native(reader, _) => reader.frame_count(),
            FrameSource::Loaded(_, frames) => frames.len(),
        }
    }

    /// Frame `index`.
    pub fn frame(&mut self, index: usize) -> anyhow::Result<Frame> {
        match self {
            FrameSource::Native(reader, _) => Ok(reader.read_frame(index)?),
            FrameSource::Loaded(_, frames) => Ok(frames[index].clone()),
        }
    }
}

fn shape_record(choice: &ShapeChoice) -> anyhow::Result<ShapeRecord> {
    Ok(match choice {
        ShapeChoice::Builtin(name) => builtin_shape_record(name)?,
        ShapeChoice::Tablet(tablet) => tablet_shape_record(tablet),
        ShapeChoice::Record(record) => (**record).clone(),
    })
}

/// The coating scene of a trajectory: one shape model per recorded shape.
pub fn scene_of(header: &TrajectoryHeader) -> anyhow::Result<Scene> {
    let shapes = header
        .shapes
        .iter()
        .map(|record| ShapeModel::new(&record.name, record.mesh.clone()))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(Scene::new(shapes, header.tablet_shapes.clone())?)
}

fn write_pngs(coater: &Coater, frame: &Frame, index: usize, out: &Path) -> anyhow::Result<()> {
    let angles: Vec<f64> = coater.setups().map(|s| s.spray_angle_deg).collect();
    for (setup, angle) in angles.into_iter().enumerate() {
        let (buffer, grid) = coater.id_image(setup, &frame.poses)?;
        let path = out.join(format!("{}_frame{index}.png", stem(setup, angle)));
        write_id_png(&path, &buffer, &grid, true)?;
        eprintln!("wrote {}", path.display());
    }
    Ok(())
}

/// The file stem of set-up `index` at spray angle `angle_deg`: `setup0_theta30`.
fn stem(index: usize, angle_deg: f64) -> String {
    format!("setup{index}_theta{angle_deg}")
}

fn write_outputs(args: &CoatArgs, results: &CoatingResults) -> anyhow::Result<()> {
    write_coating_files(&args.out, &args.trajectory.display().to_string(), results)
}

/// Writes `coating.json` and the per-set-up CSV files of `results` into
/// `out`; `trajectory` names the source in the JSON.
pub fn write_coating_files(
    out: &Path,
    trajectory: &str,
    results: &CoatingResults,
) -> anyhow::Result<()> {
    let mut entries = Vec::new();
    for (index, result) in results.setups.iter().enumerate() {
        let stem = stem(index, result.spray_angle_deg);
        let files = [
            (format!("{stem}_series.csv"), series_csv(result)),
            (
                format!("{stem}_average_tablet.csv"),
                average_tablet_csv(result),
            ),
            (format!("{stem}_tablets.csv"), tablets_csv(result)),
        ];
        for (name, text) in &files {
            write_atomically(&out.join(name), text.as_bytes())?;
        }
        let mut entry = serde_json::to_value(result)?;
        if let Some(map) = entry.as_object_mut() {
            for key in ["series", "tablets", "average_tablet"] {
                map.remove(key);
            }
            map.insert("series_csv".into(), files[0].0.clone().into());
            map.insert("average_tablet_csv".into(), files[1].0.clone().into());
            map.insert("tablets_csv".into(), files[2].0.clone().into());
        }
        entries.push(entry);
    }
    let document = serde_json::json!({
        "trajectory": trajectory,
        "frames": results.frames,
        "frame_interval_s": results.frame_interval_s,
        "tablets": results.tablets,
        "setups": entries,
    });
    let path = out.join("coating.json");
    write_atomically(&path, serde_json::to_string_pretty(&document)?.as_bytes())?;
    eprintln!("wrote {}", path.display());
    Ok(())
}

fn series_csv(result: &SetupResult) -> String {
    let s = &result.series;
    let mut text = String::from(
        "time_s,thickness_ratio,projected_area_ratio,sample_ratio_cylinder,sample_ratio_cone,rsd_average_tablet,rsd_cap_band,inter_tablet_cov,deposited_volume_m3,sprayed_volume_m3,missed_volume_m3,frame_cap_pixels,frame_band_pixels,frame_tablets_in_zone,bed_distance_m,frame_tablets_at_nozzle_plane,frame_pixels_behind_nozzle_plane,frame_bed_clearance_m\n",
    );
    for i in 0..s.time_s.len() {
        let bed = s.bed_distance_m[i].map_or(String::new(), |d| d.to_string());
        let frame_clearance = &s.frame_clearance[i];
        let clearance = frame_clearance
            .bed_clearance_m
            .map_or(String::new(), |d| d.to_string());
        let _ = writeln!(
            text,
            "{},{},{},{},{},{},{},{},{:e},{:e},{:e},{},{},{},{bed},{},{},{clearance}",
            s.time_s[i],
            s.thickness_ratio[i],
            s.projected_area_ratio[i],
            s.sample_ratio_cylinder[i],
            s.sample_ratio_cone[i],
            s.rsd_average_tablet[i],
            s.rsd_cap_band[i],
            s.inter_tablet_cov[i],
            s.deposited_volume_m3[i],
            s.sprayed_volume_m3[i],
            s.missed_volume_m3[i],
            s.frame_cap_pixels[i],
            s.frame_band_pixels[i],
            s.frame_tablets_in_zone[i],
            frame_clearance.tablets_at_nozzle_plane,
            s.frame_pixels_behind_nozzle_plane[i],
        );
    }
    text
}

fn average_tablet_csv(result: &SetupResult) -> String {
    let average = &result.average_tablet;
    let largest = average.thickness_m.iter().copied().fold(0.0, f64::max);
    let mut text = String::from("triangle,surface,area_m2,thickness_m,thickness_over_max\n");
    for (j, h) in average.thickness_m.iter().enumerate() {
        let surface = if average.is_cap[j] { "cap" } else { "band" };
        let relative = if largest > 0.0 { h / largest } else { 0.0 };
        let _ = writeln!(
            text,
            "{j},{surface},{:e},{h:e},{relative}",
            average.area_m2[j]
        );
    }
    text
}

fn tablets_csv(result: &SetupResult) -> String {
    let mut text =
        String::from("tablet,shape,volume_m3,intra_rsd,visits,time_in_zone_s,time_per_visit_s\n");
    for (i, t) in result.tablets.iter().enumerate() {
        let _ = writeln!(
            text,
            "{i},{},{:e},{},{},{},{}",
            t.shape, t.volume_m3, t.intra_rsd, t.visits, t.time_in_zone_s, t.time_per_visit_s
        );
    }
    text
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
