//! `pancoat export vtk TRAJECTORY --out DIR`: one VTU per frame (tablets as
//! triangle meshes, cell data tablet id and cap/band), a `.pvd` collection
//! with the times, and the pan as a surface when the trajectory records it.
//! `pancoat export lammps|liggghts [CONFIG] --out DIR`: the study of a
//! config as a runnable deck for an MPI engine (see [`pancoat::decks`]).

use std::path::PathBuf;

use anyhow::bail;
use clap::{Args, Subcommand};
use pancoat_trajectory::vtk::{VtkSeriesWriter, VtuEncoding};
use pancoat_trajectory::{load_trajectory_with_report, InputFormat, TrajectoryReader};

use crate::cli::import::ImportArgs;
use crate::cli::StudyFlags;
use pancoat::decks::{write_deck, Engine, DUMP_FILE, IMPORT_FILE};
use pancoat::study::Study;

/// Arguments of `pancoat export`.
#[derive(Debug, Args)]
pub struct ExportArgs {
    #[command(subcommand)]
    format: ExportFormat,
}

#[derive(Debug, Subcommand)]
enum ExportFormat {
    /// ParaView: VTU files per frame and a PVD collection.
    Vtk(VtkArgs),
    /// A LAMMPS deck of the study (`fix rigid/small`, `pair granular`, the
    /// exact drum as a rotating region): `DIR/run.sh [RANKS]`.
    Lammps(DeckArgs),
    /// A LIGGGHTS 3.8 deck of the study (`fix multisphere`, the pan as a
    /// rotating mesh): `DIR/run.sh [RANKS]`.
    Liggghts(DeckArgs),
}

/// Arguments of `pancoat export lammps|liggghts`.
#[derive(Debug, Args)]
pub struct DeckArgs {
    /// Study config (TOML); default: the study's set-up.
    pub config: Option<PathBuf>,
    /// The deck's folder (created).
    #[arg(long)]
    pub out: PathBuf,
    #[command(flatten)]
    pub study: StudyFlags,
}

/// Writes the deck of `args` for `engine` and says how to run it.
pub fn export_deck(args: &DeckArgs, engine: Engine) -> anyhow::Result<()> {
    let study = Study::load(args.config.as_deref(), &args.study.overrides())?;
    let deck = write_deck(&study, engine, &args.out)?;
    for warning in &deck.warnings {
        eprintln!("warning: {warning}");
    }
    let case = &deck.case;
    eprintln!(
        "wrote a {} deck of {} {} tablets to {}: run `{}/run.sh [RANKS]`, then `pancoat run {}/pancoat.toml --trajectory {}/{DUMP_FILE} --import-config {}/{IMPORT_FILE} --out RESULTS`",
        engine.name(),
        case.tablet_count,
        case.shape.name,
        args.out.display(),
        args.out.display(),
        args.out.display(),
        args.out.display(),
        args.out.display(),
    );
    Ok(())
}

#[derive(Debug, Args)]
struct VtkArgs {
    /// The trajectory (`.pctraj`, `.csv` or a LIGGGHTS/LAMMPS dump).
    trajectory: PathBuf,
    /// The output folder (created).
    #[arg(long)]
    out: PathBuf,
    /// Write every Nth frame only.
    #[arg(long, default_value_t = 1, value_name = "N")]
    every: usize,
    /// Write the data arrays as ASCII text (float64 points) instead of
    /// zlib-compressed base64 binary (float32 points), the default.
    #[arg(long)]
    ascii: bool,
    /// File name stem of the frames and the collection.
    #[arg(long, default_value = "tablets")]
    stem: String,
    #[command(flatten)]
    import: ImportArgs,
}

/// Runs `pancoat export`.
pub fn run(args: ExportArgs) -> anyhow::Result<()> {
    let args = match args.format {
        ExportFormat::Vtk(args) => args,
        ExportFormat::Lammps(args) => return export_deck(&args, Engine::Lammps),
        ExportFormat::Liggghts(args) => return export_deck(&args, Engine::Liggghts),
    };
    if args.every == 0 {
        bail!("--every 0: give 1 or more");
    }
    let options = args.import.options()?;
    let native = options.format.is_none_or(|f| f == InputFormat::Native)
        && TrajectoryReader::open(&args.trajectory).is_ok();
    let written = if native {
        export_native(&args)?
    } else {
        let (header, frames, _) = load_trajectory_with_report(&args.trajectory, &options)?;
        let mut series =
            VtkSeriesWriter::create_encoded(&args.out, &args.stem, &header, encoding(&args))?;
        for frame in frames.iter().step_by(args.every) {
            series.write_frame(&header, frame, None)?;
        }
        series.finish()?;
        frames.len().div_ceil(args.every)
    };
    eprintln!(
        "wrote {written} frames to {} ({}.pvd)",
        args.out.display(),
        args.stem
    );
    Ok(())
}

fn encoding(args: &VtkArgs) -> VtuEncoding {
    if args.ascii {
        VtuEncoding::Ascii
    } else {
        VtuEncoding::ZlibBinary
    }
}

/// Streams a `.pctraj` frame by frame, never holding all frames.
fn export_native(args: &VtkArgs) -> anyhow::Result<usize> {
    let mut reader = TrajectoryReader::open(&args.trajectory)?;
    if let Some(t) = reader.truncation() {
        eprintln!(
            "note: {} is cut off after {} whole frames; exporting those",
            args.trajectory.display(),
            t.whole_frames
        );
    }
    let header = reader.header().clone();
    let mut series =
        VtkSeriesWriter::create_encoded(&args.out, &args.stem, &header, encoding(args))?;
    let mut written = 0;
    for index in (0..reader.frame_count()).step_by(args.every) {
        let frame = reader.read_frame(index)?;
        series.write_frame(&header, &frame, None)?;
        written += 1;
    }
    series.finish()?;
    Ok(written)
}
