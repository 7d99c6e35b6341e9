//! `pancoat trajectory`: inspect and convert trajectories (`.pctraj`, CSV,
//! LIGGGHTS/LAMMPS dumps).

use std::path::{Path, PathBuf};

use clap::{Args, Subcommand};
use pancoat_trajectory::{load_trajectory_with_report, TrajectoryReader};

use crate::cli::import::{print_report, ImportArgs};

/// Arguments of `pancoat trajectory`.
#[derive(Debug, Args)]
pub struct TrajectoryArgs {
    #[command(subcommand)]
    action: TrajectoryAction,
}

#[derive(Debug, Subcommand)]
enum TrajectoryAction {
    /// Frames, times, tablets, shapes, size, and whether the file was cut off.
    Info {
        /// A `.pctraj`, `.csv` or LIGGGHTS/LAMMPS dump (`.gz` accepted).
        file: PathBuf,
        #[command(flatten)]
        import: ImportArgs,
    },
    /// Converts between formats; the output format comes from OUT's
    /// extension (`.pctraj` or `.csv`).
    Convert {
        /// The input trajectory.
        input: PathBuf,
        /// The output file (`.pctraj` or `.csv`).
        output: PathBuf,
        #[command(flatten)]
        import: ImportArgs,
    },
}

/// Runs `pancoat trajectory`.
pub fn run(args: TrajectoryArgs) -> anyhow::Result<()> {
    match args.action {
        TrajectoryAction::Info { file, import } => info(&file, &import),
        TrajectoryAction::Convert {
            input,
            output,
            import,
        } => crate::cli::import::convert_trajectory(&input, &output, &import).map(|_| ()),
    }
}

fn info(file: &Path, import: &ImportArgs) -> anyhow::Result<()> {
    let is_native = std::fs::read(file)
        .map(|b| b.starts_with(&pancoat_trajectory::native::MAGIC))
        .unwrap_or(false);
    if is_native && import.from.is_none() {
        return native_info(file);
    }
    let (header, frames, report) = load_trajectory_with_report(file, &import.options()?)?;
    println!(
        "file:      {} ({:?}{})",
        file.display(),
        report.format,
        if report.gzip { ", gzip" } else { "" }
    );
    print_summary(
        &header,
        frames.len(),
        frames.first().map(|f| f.time_s),
        frames.last().map(|f| f.time_s),
    );
    print_report(&report);
    Ok(())
}

fn native_info(file: &Path) -> anyhow::Result<()> {
    let mut reader = TrajectoryReader::open(file)?;
    let count = reader.frame_count();
    let first = if count > 0 {
        Some(reader.frame_time(0)?)
    } else {
        None
    };
    let last = if count > 0 {
        Some(reader.frame_time(count - 1)?)
    } else {
        None
    };
    println!(
        "file:      {} (.pctraj, {} bytes, {} bytes per frame, velocities {:?})",
        file.display(),
        reader.file_len(),
        reader.frame_bytes(),
        reader.velocity_storage()
    );
    print_summary(reader.header(), count, first, last);
    match reader.truncation() {
        Some(t) => println!(
            "cut off:   yes, after {} whole frames: {} of {} bytes of the next frame at offset {}",
            t.whole_frames, t.partial_bytes, t.frame_bytes, t.partial_frame_offset
        ),
        None => println!("cut off:   no"),
    }
    let corrupt: Vec<usize> = (0..count)
        .filter(|&k| reader.read_frame(k).is_err())
        .collect();
    if corrupt.is_empty() {
        println!("checksums: all {count} frames good");
    } else {
        println!("checksums: {} corrupt frames: {:?}", corrupt.len(), corrupt);
    }
    Ok(())
}

fn print_summary(
    header: &pancoat_trajectory::TrajectoryHeader,
    frames: usize,
    first: Option<f64>,
    last: Option<f64>,
) {
    println!("frames:    {frames}");
    if let (Some(a), Some(b)) = (first, last) {
        println!(
            "times:     {a} s to {b} s (nominal interval {} s)",
            header.frame_interval_s
        );
    }
    println!("tablets:   {}", header.tablet_count());
    for (index, shape) in header.shapes.iter().enumerate() {
        let used = header
            .tablet_shapes
            .iter()
            .filter(|s| **s as usize == index)
            .count();
        println!(
            "shape {index}:   {} ({} triangles, {} tablets)",
            shape.name,
            shape.mesh.triangles.len(),
            used
        );
    }
    match &header.pan {
        Some(pan) => println!(
            "pan:       radius {} m, length {} m, {} rpm",
            pan.radius_m, pan.length_m, pan.speed_rpm
        ),
        None => println!("pan:       not recorded"),
    }
    println!("source:    {}", header.source);
    println!(
        "written by pancoat {} (config {}, seed {})",
        header.pancoat_version,
        if header.config_hash.is_empty() {
            "-"
        } else {
            &header.config_hash
        },
        header.seed
    );
}
