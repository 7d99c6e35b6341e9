//! `pancoat shapes`: the built-in tablets (and imported ones) as a table or
//! JSON, and mesh or clump export.

use std::path::PathBuf;

use anyhow::{bail, Context};
use clap::{Args, Subcommand};
use pancoat_geometry::clump::write_template;
use pancoat_geometry::{
    builtin_tablet, builtin_tablets, export_mesh, import_mesh, ClumpOptions, ImportOptions,
    MeshFormat, Tablet, STUDY_DENSITY_KG_M3,
};
use serde::Serialize;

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
    /// Spheres in the clump of imported tablets.
    #[arg(long, default_value_t = 7)]
    spheres: usize,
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

/// A tablet's summary: one row of the table, the JSON object of
/// `--json`, and the `tablet` entry of a run's `results.json`.
#[derive(Debug, Serialize)]
pub struct ShapeRow {
    name: String,
    dimensions_mm: String,
    triangles: usize,
    spheres: usize,
    volume_mm3: f64,
    mass_mg: f64,
    cap_area_mm2: f64,
    band_area_mm2: f64,
    cap_band_area_ratio: f64,
    clump_volume_error: f64,
    clump_coverage: f64,
}

impl ShapeRow {
    /// The summary of `tablet`, in mm, mg and mm^2.
    pub fn of(tablet: &Tablet) -> Self {
        let areas = tablet.areas();
        ShapeRow {
            name: tablet.name.clone(),
            dimensions_mm: tablet
                .shape
                .as_ref()
                .map(|s| s.dimensions())
                .unwrap_or_else(|| "imported".into()),
            triangles: tablet.mesh.triangle_count(),
            spheres: tablet.clump.spheres.len(),
            volume_mm3: tablet.mass.volume_m3 * 1e9,
            mass_mg: tablet.mass.mass_kg * 1e6,
            cap_area_mm2: areas.cap_m2 * 1e6,
            band_area_mm2: areas.band_m2 * 1e6,
            cap_band_area_ratio: areas.cap_band_ratio(),
            clump_volume_error: tablet.clump.volume_error,
            clump_coverage: tablet.clump.coverage,
        }
    }
}

/// Runs `pancoat shapes`.
pub fn run(args: ShapesArgs) -> anyhow::Result<()> {
    if let Some(ShapesAction::Export(export)) = args.action {
        return run_export(export);
    }
    let mut tablets = Vec::new();
    for builtin in builtin_tablets() {
        tablets.push(
            builtin
                .build()
                .with_context(|| format!("building the {} tablet", builtin.name))?,
        );
    }
    for path in &args.tablets {
        tablets.push(load_file_tablet(path, args.spheres, args.cap_angle)?);
    }
    let rows: Vec<ShapeRow> = tablets.iter().map(ShapeRow::of).collect();
    if args.json {
        println!("{}", serde_json::to_string_pretty(&rows)?);
    } else {
        print_table(&rows);
    }
    Ok(())
}

/// Loads a tablet from a closed mesh file in millimetres.
pub fn load_file_tablet(
    path: &std::path::Path,
    spheres: usize,
    cap_angle_deg: f64,
) -> anyhow::Result<Tablet> {
    if !(0.0..=90.0).contains(&cap_angle_deg) {
        bail!("--cap-angle {cap_angle_deg} is out of range: allowed 0 to 90 degrees");
    }
    let options = ImportOptions {
        cap_angle_deg,
        ..ImportOptions::default()
    };
    let mesh = import_mesh(path, options)?;
    let name = path
        .file_stem()
        .and_then(|s| s.to_str())
        .unwrap_or("tablet");
    let clump = ClumpOptions {
        sphere_count: spheres,
        ..ClumpOptions::default()
    };
    Ok(Tablet::from_mesh(name, mesh, STUDY_DENSITY_KG_M3, clump)?)
}

fn print_table(rows: &[ShapeRow]) {
    println!(
        "{:<10} {:<40} {:>9} {:>7} {:>11} {:>12} {:>13} {:>7} {:>12} {:>9}",
        "name",
        "dimensions (mm)",
        "triangles",
        "spheres",
        "volume mm3",
        "cap mm2",
        "band mm2",
        "beta",
        "clump vol err",
        "coverage"
    );
    for r in rows {
        println!(
            "{:<10} {:<40} {:>9} {:>7} {:>11.2} {:>12.2} {:>13.2} {:>7.4} {:>12.1}% {:>8.1}%",
            r.name,
            r.dimensions_mm,
            r.triangles,
            r.spheres,
            r.volume_mm3,
            r.cap_area_mm2,
            r.band_area_mm2,
            r.cap_band_area_ratio,
            r.clump_volume_error * 100.0,
            r.clump_coverage * 100.0
        );
    }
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
                ClumpOptions { sphere_count: spheres, ..ClumpOptions::default() },
            )?
        }
        None if std::path::Path::new(&args.name).exists() => {
            load_file_tablet(std::path::Path::new(&args.name), args.spheres.unwrap_or(7), 60.0)?
        }
        None => bail!(
            "unknown tablet `{}`: use one of biconvex, flat, ellipse, star, or the path of an STL/OBJ file",
            args.name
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
