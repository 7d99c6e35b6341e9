//! `pancoat shapes`: the built-in tablets (and imported ones) as a table or
//! JSON, and mesh or clump export.

use std::path::PathBuf;

use anyhow::{bail, Context};
use clap::{Args, Subcommand};
use pancoat::results::ShapeRow;
use pancoat::study::IMPORTED_TABLET_SPHERES;
use pancoat_geometry::clump::{write_template, DEFAULT_MIN_RADIUS_FRACTION};
use pancoat_geometry::{
    builtin_tablet, export_mesh, ClumpOptions, MeshFormat, ShapeName, Tablet, STUDY_DENSITY_KG_M3,
};

use crate::cli::import::mesh_file_tablet;

/// Arguments of `pancoat shapes`.
#[derive(Debug, Args)]
#[command(args_conflicts_with_subcommands = true)]
pub struct ShapesArgs {
    /// Print a JSON array instead of a table.
    #[arg(long)]
    json: bool,
    /// Also list a tablet imported from a closed STL or OBJ file (in mm).
    #[arg(long = "tablet", value_name = "FILE")]
    tablets: Vec<PathBuf>,
    /// Spheres in every tablet's clump (default: each built-in tablet's own
    /// count, and 7 for imported tablets), to see the fit at that count.
    #[arg(long)]
    spheres: Option<usize>,
    /// The smallest sphere of a clump as a fraction of the tablet's
    /// inscribed sphere (docs/tablets.md).
    #[arg(long, value_name = "FRACTION", default_value_t = DEFAULT_MIN_RADIUS_FRACTION)]
    min_radius_fraction: f64,
    /// Cap/band threshold for imported tablets: a triangle whose normal is
    /// within this angle of the tablet axis is cap.
    #[arg(long, default_value_t = 60.0, value_name = "DEGREES")]
    cap_angle: f64,
    #[command(subcommand)]
    action: Option<ShapesAction>,
}

#[derive(Debug, Subcommand)]
enum ShapesAction {
    /// Write a tablet's mesh (OBJ groups `cap`/`band`, STL, PLY) or clump.
    Export(ExportArgs),
}

#[derive(Debug, Args)]
struct ExportArgs {
    /// Built-in tablet name (biconvex, flat, ellipse, star) or an STL/OBJ file.
    name: String,
    /// Mesh format.
    #[arg(long, default_value = "obj", value_parser = ["obj", "stl", "ply"])]
    format: String,
    /// Output file.
    #[arg(long)]
    out: PathBuf,
    /// Write the clump's spheres as `x y z r` lines in metres (LIGGGHTS
    /// `particletemplate/multisphere`) instead of the mesh.
    #[arg(long)]
    clump: bool,
    /// Mesh units: `mm` (default) or `m`.
    #[arg(long, default_value = "mm", value_parser = ["mm", "m"])]
    units: String,
    /// Spheres in the clump (default: the tablet's own).
    #[arg(long)]
    spheres: Option<usize>,
}

/// Runs `pancoat shapes`.
pub fn run(args: ShapesArgs) -> anyhow::Result<()> {
    if let Some(ShapesAction::Export(export)) = args.action {
        return run_export(export);
    }
    let mut rows = ShapeRow::builtin(args.spheres, args.min_radius_fraction)?;
    for path in &args.tablets {
        let clump = ClumpOptions {
            sphere_count: args.spheres.unwrap_or(IMPORTED_TABLET_SPHERES),
            min_radius_fraction: args.min_radius_fraction,
            ..ClumpOptions::default()
        };
        let tablet = mesh_file_tablet(path, clump, args.cap_angle)?;
        rows.push(ShapeRow::of(&tablet).with_default_spheres(IMPORTED_TABLET_SPHERES));
    }
    if args.json {
        println!("{}", serde_json::to_string_pretty(&rows)?);
    } else {
        print_table(&rows);
    }
    Ok(())
}

fn print_table(rows: &[ShapeRow]) {
    println!(
        "{:<10} {:<40} {:>9} {:>11} {:>7} {:>7} {:>7} | {:>7} {:>8} {:>8} {:>8} {:>8} {:>8}",
        "name",
        "dimensions (mm)",
        "triangles",
        "volume mm3",
        "cap mm2",
        "band mm2",
        "beta",
        "spheres",
        "vol err",
        "coverage",
        "max dev",
        "rms dev",
        "rim rec"
    );
    for r in rows {
        println!(
            "{:<10} {:<40} {:>9} {:>11.2} {:>7.2} {:>7.2} {:>7.4} | {:>7} {:>7.1}% {:>7.1}% {:>5.3} mm {:>5.3} mm {:>5.3} mm",
            r.name,
            r.dimensions_mm,
            r.triangles,
            r.volume_mm3,
            r.cap_area_mm2,
            r.band_area_mm2,
            r.cap_band_area_ratio,
            r.spheres,
            r.clump_volume_error * 100.0,
            r.clump_coverage * 100.0,
            r.clump_max_deviation_mm,
            r.clump_rms_deviation_mm,
            r.clump_rim_recess_mm,
        );
    }
    println!(
        "clump: spheres (default count per shape: `--json` key default_spheres), volume error and coverage of the true solid, the largest and RMS gap between the surface and the spheres, the rim recess at mid-height (docs/tablets.md)"
    );
}

fn run_export(args: ExportArgs) -> anyhow::Result<()> {
    let tablet = match builtin_tablet(&args.name) {
        Some(builtin) => {
            let spheres = args.spheres.unwrap_or(builtin.spheres);
            let shape = builtin.shape.clone();
            Tablet::from_shape(
                builtin.name,
                shape.clone(),
                shape.default_resolution(),
                STUDY_DENSITY_KG_M3,
                ClumpOptions {
                    sphere_count: spheres,
                    ..ClumpOptions::default()
                },
            )?
        }
        None if std::path::Path::new(&args.name).exists() => mesh_file_tablet(
            std::path::Path::new(&args.name),
            ClumpOptions {
                sphere_count: args.spheres.unwrap_or(IMPORTED_TABLET_SPHERES),
                ..ClumpOptions::default()
            },
            60.0,
        )?,
        None => bail!(
            "unknown tablet `{}`: use one of {}, or the path of an STL/OBJ file",
            args.name,
            ShapeName::list()
        ),
    };
    if args.clump {
        let comment = format!(
            "pancoat clump of the {} tablet: {} spheres, x y z r in metres, tablet axis z",
            tablet.name,
            tablet.clump.spheres.len()
        );
        let text = write_template(&tablet.clump.spheres, &comment);
        pancoat_geometry::io::write_atomically(&args.out, text.as_bytes())?;
    } else {
        let format = MeshFormat::parse(&args.format).context("unknown format")?;
        let scale = if args.units == "mm" { 1e3 } else { 1.0 };
        export_mesh(&tablet.mesh, &args.out, format, scale)?;
    }
    eprintln!("wrote {}", args.out.display());
    Ok(())
}
