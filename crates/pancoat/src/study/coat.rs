//! Stage 2, the coating: sprays the frames of a trajectory with one or more
//! spray set-ups in one pass (image method and ray sampler, Sections
//! 3.2-3.3 of the study), and writes the cap-to-band analysis:
//! `coating.json` ([`CoatingFile`]), a time series, the average tablet's
//! per-triangle thickness and the per-tablet coating as CSV.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use anyhow::{bail, Context};
use pancoat_coating::image::id_png::write_id_png;
use pancoat_coating::TabletMaps;
use pancoat_coating::{
    Coater, CoatingOptions, CoatingResults, Scene, SetupResult, ShapeModel, SpraySetup,
};
use pancoat_geometry::io::write_atomically;
use pancoat_trajectory::{
    builtin_shape_record, load_trajectory_with_report, tablet_shape_record, Frame, ImportOptions,
    InputFormat, ShapeChoice, ShapeRecord, TrajectoryHeader, TrajectoryReader,
};
use serde::Serialize;

use crate::progress::{Cancelled, Progress};

/// Frames from a native trajectory (read on demand) or an imported one.
#[derive(Debug)]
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

    /// Opens `trajectory` in any format the trajectory crate reads, with
    /// the import settings `options` (a dump's template, units, axes,
    /// shape).
    pub fn open(
        trajectory: &Path,
        options: &ImportOptions,
        progress: &mut dyn Progress,
    ) -> anyhow::Result<Self> {
        let native = options.format.is_none_or(|f| f == InputFormat::Native)
            && TrajectoryReader::open(trajectory).is_ok();
        if native {
            let reader = TrajectoryReader::open(trajectory)?;
            let mut header = reader.header().clone();
            if let Some(choice) = &options.shape {
                let record = shape_record(choice)?;
                progress.note(&format!(
                    "note: coating every tablet as `{}` (--shape)",
                    record.name
                ));
                header.shapes = vec![record];
                header.tablet_shapes.iter_mut().for_each(|s| *s = 0);
            }
            return Ok(FrameSource::Native(Box::new(reader), header));
        }
        let (header, frames, report) = load_trajectory_with_report(trajectory, options)?;
        progress.note(&format!(
            "read {} frames ({:?}); {}",
            frames.len(),
            report.format,
            report.shape_note
        ));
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

    /// The time of frame `index`, s, without reading its poses.
    pub fn frame_time(&mut self, index: usize) -> anyhow::Result<f64> {
        match self {
            FrameSource::Native(reader, _) => Ok(reader.frame_time(index)?),
            FrameSource::Loaded(_, frames) => frames
                .get(index)
                .map(|f| f.time_s)
                .with_context(|| format!("frame {index} of {}: out of range", frames.len())),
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

/// Sprays every frame of `source` (named `trajectory` in errors) with
/// `setups`, one pass for all of them; `frame_interval_s` overrides the
/// trajectory's Delta t of Eq. 18; `tablet_maps` says how each tablet's
/// per-triangle thickness is kept. Reports a `coating` stage to `progress`;
/// `after_frame(index, frame, coater)` runs after each frame is sprayed
/// (snapshots, pictures).
pub fn coat_frames(
    source: &mut FrameSource,
    trajectory: &Path,
    setups: Vec<SpraySetup>,
    frame_interval_s: Option<f64>,
    tablet_maps: TabletMaps,
    progress: &mut dyn Progress,
    mut after_frame: impl FnMut(usize, &Frame, &Coater) -> anyhow::Result<()>,
) -> anyhow::Result<Coater> {
    let header = source.header().clone();
    let options = CoatingOptions {
        frame_interval_s: frame_interval_s.unwrap_or(header.frame_interval_s),
        pan: header.pan,
        tablet_maps,
    };
    let mut coater = Coater::new(scene_of(&header)?, setups, options)?;
    let count = source.frame_count();
    if count == 0 {
        bail!("{}: the trajectory holds no frames", trajectory.display());
    }
    progress.stage("coating", Some(count as u64));
    for index in 0..count {
        let frame = source.frame(index)?;
        coater
            .add_frame(frame.time_s, &frame.poses)
            .with_context(|| format!("{}", trajectory.display()))?;
        after_frame(index, &frame, &coater)?;
        progress.advance(index as u64 + 1, "");
        if progress.cancelled() {
            return Err(anyhow::Error::new(Cancelled))
                .with_context(|| format!("coating {}", trajectory.display()));
        }
    }
    progress.finish();
    for warning in coater.nozzle_warnings() {
        progress.warn(&warning);
    }
    Ok(coater)
}

/// The frame rate and where the time went, in words.
pub fn timing_note(coater: &Coater, wall_s: f64) -> String {
    let frames = coater.frames();
    let t = coater.timing();
    let setups = coater.setups().count();
    format!(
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
    )
}

/// Writes the ID image of `frame` (number `index`) for every set-up of
/// `coater` as PNG into `out`, in the study's colour code (Fig. 3); returns
/// the files written.
pub fn write_id_pngs(
    coater: &Coater,
    frame: &Frame,
    index: usize,
    out: &Path,
) -> anyhow::Result<Vec<PathBuf>> {
    let angles: Vec<f64> = coater.setups().map(|s| s.spray_angle_deg).collect();
    let mut written = Vec::new();
    for (setup, angle) in angles.into_iter().enumerate() {
        let (buffer, grid) = coater.id_image(setup, &frame.poses)?;
        let path = out.join(format!("{}_frame{index}.png", setup_stem(setup, angle)));
        write_id_png(&path, &buffer, &grid, true)?;
        written.push(path);
    }
    Ok(written)
}

/// The file stem of set-up `index` at spray angle `angle_deg`: `setup0_theta30`.
pub fn setup_stem(index: usize, angle_deg: f64) -> String {
    format!("setup{index}_theta{angle_deg}")
}

/// `coating.json`: every set-up's ratios, RSDs, uncertainties and
/// clearance, with the names of the CSV files that hold its series, its
/// average tablet and its tablets. Written with its keys in alphabetical
/// order (see [`write_coating_files`]).
#[derive(Debug, Clone, Serialize)]
pub struct CoatingFile<'a> {
    /// The trajectory coated, as given.
    pub trajectory: &'a str,
    /// Frames processed.
    pub frames: usize,
    /// Frame interval Delta t of Eq. 18, s.
    pub frame_interval_s: f64,
    /// Tablets.
    pub tablets: usize,
    /// One entry per set-up, in the order given.
    pub setups: Vec<CoatingFileSetup<'a>>,
}

/// One set-up of `coating.json`: its [`SetupResult`] as `results.json` has
/// it, less the series, the average tablet and the tablets, which are in
/// CSV files named here (`series_csv`, `average_tablet_csv`,
/// `tablets_csv`); with replicas, the thickness ratio's errors and each
/// replica's ratio beside `thickness_ratio` (their mean).
#[derive(Debug, Clone, Copy)]
pub struct CoatingFileSetup<'a> {
    /// The set-up's results.
    pub result: &'a SetupResult,
    /// Its number, which names its CSV files ([`setup_stem`]).
    pub index: usize,
}

/// The keys of a [`SetupResult`] that `coating.json` leaves to CSV files.
const KEYS_IN_CSV_FILES: [&str; 3] = ["series", "average_tablet", "tablets"];

impl Serialize for CoatingFileSetup<'_> {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        use serde::ser::Error as _;
        use serde_json::{json, Value};
        let mut value = serde_json::to_value(self.result).map_err(S::Error::custom)?;
        let Value::Object(keys) = &mut value else {
            return Err(S::Error::custom("a set-up's results are not a JSON object"));
        };
        for key in KEYS_IN_CSV_FILES {
            keys.remove(key);
        }
        if let Some(replicas) = &self.result.replicas {
            let ratio = &replicas.thickness_ratio;
            keys.insert("thickness_ratio_stderr".into(), json!(ratio.stderr));
            keys.insert(
                "thickness_ratio_between_replica_stderr".into(),
                json!(ratio.between_replica_stderr),
            );
            keys.insert(
                "thickness_ratio_within_replica_stderr".into(),
                json!(ratio.within_replica_stderr),
            );
            keys.insert("thickness_ratio_replicas".into(), json!(ratio.replicas));
        }
        for (key, file) in self.csv_files() {
            keys.insert(key.into(), json!(file));
        }
        value.serialize(serializer)
    }
}

impl CoatingFileSetup<'_> {
    /// Its CSV files, the series, the average tablet and the tablets: the
    /// key that names each in `coating.json`, and the file's name.
    pub fn csv_files(&self) -> [(&'static str, String); 3] {
        let stem = setup_stem(self.index, self.result.spray_angle_deg);
        [
            ("series_csv", format!("{stem}_series.csv")),
            ("average_tablet_csv", format!("{stem}_average_tablet.csv")),
            ("tablets_csv", format!("{stem}_tablets.csv")),
        ]
    }
}

impl<'a> CoatingFile<'a> {
    /// The document of `results`, coated from `trajectory` (as given).
    pub fn of(trajectory: &'a str, results: &'a CoatingResults) -> Self {
        let setups = results
            .setups
            .iter()
            .enumerate()
            .map(|(index, result)| CoatingFileSetup { result, index })
            .collect();
        CoatingFile {
            trajectory,
            frames: results.frames,
            frame_interval_s: results.frame_interval_s,
            tablets: results.tablets,
            setups,
        }
    }
}

/// Writes `coating.json` and the per-set-up CSV files of `results` into
/// `out`; `trajectory` names the source in the JSON.
pub fn write_coating_files(
    out: &Path,
    trajectory: &str,
    results: &CoatingResults,
    progress: &mut dyn Progress,
) -> anyhow::Result<()> {
    let document = CoatingFile::of(trajectory, results);
    for entry in &document.setups {
        let result = entry.result;
        let texts = [
            result.series.to_csv(),
            average_tablet_csv(result),
            tablets_csv(result),
        ];
        for ((_, name), text) in entry.csv_files().into_iter().zip(texts) {
            write_atomically(&out.join(name), text.as_bytes())?;
        }
    }
    let path = out.join("coating.json");
    write_atomically(&path, sorted_json(&document)?.as_bytes())?;
    progress.note(&format!("wrote {}", path.display()));
    Ok(())
}

/// Pretty JSON with every object's keys in alphabetical order.
pub fn sorted_json(value: &impl Serialize) -> anyhow::Result<String> {
    // serde_json's `Value` keeps object keys in a sorted map.
    let value = serde_json::to_value(value)?;
    Ok(serde_json::to_string_pretty(&value)?)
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
    let mut text = String::from(
        "tablet,shape,volume_m3,intra_rsd,visits,time_in_zone_s,time_per_visit_s,cap_volume_m3\n",
    );
    for (i, t) in result.tablets.iter().enumerate() {
        let _ = writeln!(
            text,
            "{i},{},{:e},{},{},{},{},{:e}",
            t.shape,
            t.volume_m3,
            t.intra_rsd,
            t.visits,
            t.time_in_zone_s,
            t.time_per_visit_s,
            t.cap_volume_m3
        );
    }
    text
}
