//! `pancoat pan build`: a coating pan as a triangle mesh (STL), for DEM
//! codes that take the pan as a moving mesh wall (LIGGGHTS `fix
//! mesh/surface`): a drum with flat, conical or dished ends and straight or
//! angled baffles (see [`pancoat::geometry::pan`]).

use std::path::PathBuf;

use clap::{Args, Subcommand, ValueEnum};
use pancoat::dem::walls::pan::pan_shape;
use pancoat::dem::{EndShape, PanConfig};
use pancoat::geometry::io::write_pan_stl;

/// Arguments of `pancoat pan`.
#[derive(Debug, Args)]
pub struct PanArgs {
    #[command(subcommand)]
    action: PanAction,
}

#[derive(Debug, Subcommand)]
enum PanAction {
    /// Write a pan's mesh: axis z, centred at the origin, normals towards the tablets.
    Build(BuildArgs),
}

/// The ends of the drum.
#[derive(Debug, Clone, Copy, ValueEnum)]
enum End {
    /// Flat discs (the study's pan).
    Flat,
    /// Cones bulging out by --end-depth-mm.
    Conical,
    /// Spherical caps bulging out by --end-depth-mm.
    Dished,
}

#[derive(Debug, Args)]
struct BuildArgs {
    /// Radius of the cylinder, mm (the study's: 35.8).
    #[arg(long, default_value_t = 35.8)]
    radius_mm: f64,
    /// Length of the cylinder without the ends, mm (the default pan's: 200).
    #[arg(long, default_value_t = 200.0)]
    length_mm: f64,
    /// The ends.
    #[arg(long, value_enum, default_value = "flat")]
    end: End,
    /// How far conical or dished ends bulge out at the axis, mm.
    #[arg(long, default_value_t = 15.0)]
    end_depth_mm: f64,
    /// Number of straight baffles along the wall (0: none).
    #[arg(long, default_value_t = 0)]
    baffles: usize,
    /// How far each baffle reaches from the wall towards the axis, mm.
    #[arg(long, default_value_t = 8.0)]
    baffle_height_mm: f64,
    /// Baffle thickness, mm.
    #[arg(long, default_value_t = 2.0)]
    baffle_thickness_mm: f64,
    /// Baffle angle to the pan axis, degrees (0: parallel).
    #[arg(long, default_value_t = 0.0)]
    baffle_angle_deg: f64,
    /// Gap between each baffle and each end of the cylinder, mm.
    #[arg(long, default_value_t = 2.0)]
    baffle_end_gap_mm: f64,
    /// Facets around the circumference.
    #[arg(long, default_value_t = 128)]
    segments: usize,
    /// Units of the written mesh: `mm` (default) or `m`.
    #[arg(long, default_value = "mm", value_parser = ["mm", "m"])]
    units: String,
    /// The STL file to write.
    #[arg(long)]
    out: PathBuf,
}

/// Runs `pancoat pan`.
pub fn run(args: PanArgs) -> anyhow::Result<()> {
    let PanAction::Build(args) = args.action;
    let config = PanConfig {
        radius_mm: args.radius_mm,
        length_mm: args.length_mm,
        end: match args.end {
            End::Flat => EndShape::Flat,
            End::Conical => EndShape::Conical,
            End::Dished => EndShape::Dished,
        },
        end_depth_mm: args.end_depth_mm,
        baffles: args.baffles,
        baffle_height_mm: args.baffle_height_mm,
        baffle_thickness_mm: args.baffle_thickness_mm,
        baffle_angle_deg: args.baffle_angle_deg,
        baffle_end_gap_mm: args.baffle_end_gap_mm,
        ..PanConfig::default()
    };
    let shape = pan_shape(&config);
    let mesh = shape
        .mesh(args.segments)
        .map_err(|e| anyhow::anyhow!("pancoat pan build: {e}"))?;
    let units_per_metre = if args.units == "mm" { 1e3 } else { 1.0 };
    write_pan_stl(&mesh, &args.out, units_per_metre)?;
    println!(
        "{}: {} triangles, {} baffles, volume inside the drum {:.1} cm3 (less the baffles' {:.2} cm3), units {}",
        args.out.display(),
        mesh.triangles.len(),
        mesh.parts.len() - 1,
        -mesh.signed_volume(0) * 1e6,
        (1..mesh.parts.len()).map(|p| mesh.signed_volume(p)).sum::<f64>() * 1e6,
        args.units
    );
    Ok(())
}
