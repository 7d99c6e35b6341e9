//! Checks of a set-up before any work: every error names the config key,
//! the value and the allowed range.

use pancoat_geometry::pan::PanMesh;

use crate::config::{DemConfig, MaterialsConfig, PanConfig};
use crate::error::DemError;
use crate::law::material::{mix, Material, PairCoefficients};
use crate::law::timestep::{time_scales, TimeScales};
use crate::state::ShapeTemplate;
use crate::walls::pan::PanWalls;

/// The largest share of the pan's volume the tablets' own volume may take:
/// a bed of packing fraction ~0.58 then fills about 60 % of the pan.
pub const MAX_SOLID_FRACTION: f64 = 0.35;

fn invalid(key: &str, value: f64, allowed: &str) -> DemError {
    DemError::InvalidParameter {
        key: key.to_string(),
        value,
        allowed: allowed.to_string(),
    }
}

fn positive(key: &str, value: f64) -> Result<(), DemError> {
    if value > 0.0 && value.is_finite() {
        Ok(())
    } else {
        Err(invalid(key, value, "a finite value above 0"))
    }
}

fn in_range(key: &str, value: f64, low: f64, high: f64, allowed: &str) -> Result<(), DemError> {
    if value >= low && value <= high && value.is_finite() {
        Ok(())
    } else {
        Err(invalid(key, value, allowed))
    }
}

fn check_pan(pan: &PanConfig) -> Result<(), DemError> {
    positive("pan.radius_mm", pan.radius_mm)?;
    positive("pan.length_mm", pan.length_mm)?;
    in_range(
        "pan.speed_rpm",
        pan.speed_rpm,
        -1e4,
        1e4,
        "a finite speed within +-10000 rpm",
    )?;
    check_built_mesh(pan)
}

/// The settings of a built pan mesh, named as in the config.
fn check_built_mesh(pan: &PanConfig) -> Result<(), DemError> {
    let segments = pan.mesh_segments as f64;
    in_range("pan.mesh_segments", segments, 8.0, 4096.0, "8 to 4096")?;
    if pan.end != crate::config::EndShape::Flat {
        let allowed = format!("above 0 and at most the radius, {} mm", pan.radius_mm);
        if !(pan.end_depth_mm > 0.0 && pan.end_depth_mm <= pan.radius_mm) {
            return Err(invalid("pan.end_depth_mm", pan.end_depth_mm, &allowed));
        }
    }
    if pan.baffles == 0 {
        return Ok(());
    }
    in_range("pan.baffles", pan.baffles as f64, 1.0, 64.0, "0 to 64")?;
    let tallest = 0.8 * pan.radius_mm;
    if !(pan.baffle_height_mm > 0.0 && pan.baffle_height_mm < tallest) {
        let allowed = format!("above 0 and below 0.8 of the radius ({tallest} mm)");
        return Err(invalid(
            "pan.baffle_height_mm",
            pan.baffle_height_mm,
            &allowed,
        ));
    }
    let spacing_mm =
        std::f64::consts::TAU * (pan.radius_mm - pan.baffle_height_mm) / pan.baffles as f64;
    if !(pan.baffle_thickness_mm > 0.0 && pan.baffle_thickness_mm < 0.5 * spacing_mm) {
        let allowed = format!(
            "above 0 and below half the baffles' spacing at their tips ({:.2} mm)",
            0.5 * spacing_mm
        );
        return Err(invalid(
            "pan.baffle_thickness_mm",
            pan.baffle_thickness_mm,
            &allowed,
        ));
    }
    in_range(
        "pan.baffle_angle_deg",
        pan.baffle_angle_deg,
        0.0,
        60.0,
        "0 to 60 degrees",
    )?;
    let gap = pan.baffle_end_gap_mm;
    if !(gap >= 0.0 && 2.0 * gap < pan.length_mm) {
        return Err(invalid(
            "pan.baffle_end_gap_mm",
            gap,
            "0 or more, and less than half the length",
        ));
    }
    Ok(())
}

fn check_material(name: &str, material: &Material) -> Result<(), DemError> {
    positive(
        &format!("materials.{name}.youngs_modulus_pa"),
        material.youngs_modulus_pa,
    )?;
    positive(
        &format!("materials.{name}.density_kg_m3"),
        material.density_kg_m3,
    )?;
    let nu = material.poisson_ratio;
    if !(nu > -1.0 && nu < 0.5) {
        return Err(invalid(
            &format!("materials.{name}.poisson_ratio"),
            nu,
            "-1 < nu < 0.5",
        ));
    }
    Ok(())
}

fn check_pair(name: &str, pair: &PairCoefficients) -> Result<(), DemError> {
    in_range(
        &format!("materials.{name}.friction"),
        pair.friction,
        0.0,
        f64::MAX,
        "a finite value >= 0",
    )?;
    let e = pair.restitution;
    if !(e > 0.0 && e <= 1.0) {
        return Err(invalid(
            &format!("materials.{name}.restitution"),
            e,
            "0 < e <= 1",
        ));
    }
    Ok(())
}

fn check_materials(materials: &MaterialsConfig) -> Result<(), DemError> {
    check_material("tablet", &materials.tablet)?;
    check_material("pan", &materials.pan)?;
    check_pair("tablet_tablet", &materials.tablet_tablet)?;
    check_pair("tablet_pan", &materials.tablet_pan)
}

fn check_dem(dem: &DemConfig) -> Result<(), DemError> {
    positive("dem.time_step_s", dem.time_step())?;
    in_range(
        "dem.duration_s",
        dem.duration(),
        0.0,
        1e6,
        "0 <= duration <= 1e6 s",
    )?;
    in_range(
        "dem.stiffness_scale",
        dem.stiffness(),
        1e-9,
        1.0,
        "1e-9 <= scale <= 1",
    )?;
    positive("dem.output_interval_s", dem.output_interval_s)?;
    in_range(
        "dem.max_rayleigh_fraction",
        dem.max_rayleigh_fraction,
        1e-6,
        1.0,
        "0 < fraction <= 1",
    )?;
    in_range(
        "dem.skin_fraction",
        dem.skin(),
        0.01,
        2.0,
        "0.01 <= skin <= 2",
    )?;
    in_range(
        "dem.inner_skin_share",
        dem.inner_skin_share(),
        0.0,
        1.0,
        "0 <= share <= 1 (of the Verlet skin; 0: no inner list)",
    )?;
    positive("dem.settle.speed_m_s", dem.settle.speed_m_s)?;
    in_range(
        "dem.settle.max_time_s",
        dem.settle.max_time_s,
        0.0,
        1e4,
        "0 <= time <= 1e4 s",
    )?;
    positive("dem.settle.batch_fall_time_s", dem.settle.batch_fall_time_s)?;
    if let Some(ratio) = dem.guards.max_overlap_ratio {
        in_range(
            "dem.guards.max_overlap_ratio",
            ratio,
            1e-6,
            1.0,
            "0 < ratio <= 1 (of a sphere radius)",
        )?;
    }
    in_range(
        "dem.guards.kinetic_energy_jump",
        dem.guards.kinetic_energy_jump,
        1.0,
        1e12,
        "a factor from 1 to 1e12",
    )
}

/// How many tablets of this volume the pan holds.
pub fn capacity(pan_volume_m3: f64, tablet_volume_m3: f64) -> usize {
    (MAX_SOLID_FRACTION * pan_volume_m3 / tablet_volume_m3).floor() as usize
}

fn check_count(setup: &SetupParts<'_>, mesh: Option<&PanMesh>) -> Result<(), DemError> {
    let density = setup.materials.tablet.density_kg_m3;
    let volume: f64 = setup
        .tablet_shapes
        .iter()
        .map(|&s| {
            setup
                .shapes
                .get(s as usize)
                .map_or(0.0, |t| t.mass_kg / density)
        })
        .sum();
    let mean_volume = volume / setup.tablet_shapes.len().max(1) as f64;
    let pan_volume_m3 = match mesh {
        Some(mesh) => match mesh.tablet_space_volume_m3() {
            Some(volume_m3) => volume_m3,
            // A soup's space is found on the wall's grid.
            None => setup
                .pan_walls
                .wall(setup.pan, crate::state::max_sphere_radius_m(setup.shapes))?
                .map_or(0.0, |wall| wall.0.tablet_space_volume_m3()),
        },
        None => setup.pan.volume_m3(),
    };
    let max = capacity(pan_volume_m3, mean_volume);
    if setup.tablet_shapes.len() > max {
        return Err(DemError::TooManyTablets {
            count: setup.tablet_shapes.len(),
            max,
            radius_mm: setup.pan.radius_mm,
            length_mm: setup.pan.length_mm,
        });
    }
    Ok(())
}

fn check_shapes(setup: &SetupParts<'_>, mesh: Option<&PanMesh>) -> Result<(), DemError> {
    if setup.shapes.is_empty() {
        return Err(DemError::NoShapes);
    }
    if let Some(&bad) = setup
        .tablet_shapes
        .iter()
        .find(|&&s| s as usize >= setup.shapes.len())
    {
        return Err(DemError::UnknownShapeIndex {
            index: bad,
            shapes: setup.shapes.len(),
        });
    }
    let smallest_pan_mm = match mesh {
        Some(mesh) if setup.pan.mesh_file.is_some() => {
            let (rho, low, high) = mesh.envelope();
            (2e3 * rho).min(1e3 * (high - low))
        }
        _ => (2.0 * setup.pan.radius_mm).min(setup.pan.length_mm),
    };
    for shape in setup.shapes {
        let size_mm = 2e3 * shape.bounding_radius_m;
        if size_mm >= smallest_pan_mm {
            return Err(invalid(
                "pan.radius_mm",
                setup.pan.radius_mm,
                &format!(
                    "a pan wider and longer than the tablet `{}` ({size_mm:.2} mm across)",
                    shape.name
                ),
            ));
        }
    }
    Ok(())
}

/// The pieces of a simulation set-up that are checked.
#[derive(Debug, Clone, Copy)]
pub struct SetupParts<'a> {
    /// The tablet shapes.
    pub shapes: &'a [ShapeTemplate],
    /// The shape index of every tablet.
    pub tablet_shapes: &'a [u32],
    /// The pan.
    pub pan: &'a PanConfig,
    /// Its mesh and wall, made once.
    pub pan_walls: &'a PanWalls,
    /// Materials and pair coefficients (unscaled).
    pub materials: &'a MaterialsConfig,
    /// Time stepping, stiffness, output, settling.
    pub dem: &'a DemConfig,
}

/// Checks a set-up (pan, materials, DEM settings, tablets, time step) and
/// returns its time scales.
pub fn validate(setup: SetupParts<'_>) -> Result<TimeScales, DemError> {
    check_pan(setup.pan)?;
    check_materials(setup.materials)?;
    check_dem(setup.dem)?;
    let mesh = setup.pan_walls.mesh(setup.pan)?;
    check_shapes(&setup, mesh.as_deref())?;
    check_count(&setup, mesh.as_deref())?;
    check_time_step(&setup)
}

fn check_time_step(setup: &SetupParts<'_>) -> Result<TimeScales, DemError> {
    let (tablet, _) = setup.materials.scaled(setup.dem.stiffness());
    let law = mix(&tablet, &tablet, &setup.materials.tablet_tablet);
    let min_radius = setup
        .shapes
        .iter()
        .map(|s| s.min_radius_m())
        .fold(f64::INFINITY, f64::min);
    let min_mass = setup
        .shapes
        .iter()
        .map(|s| s.mass_kg)
        .fold(f64::INFINITY, f64::min);
    let scales = time_scales(
        min_radius,
        min_mass,
        &tablet,
        &law,
        setup.dem.max_rayleigh_fraction,
    );
    let dt = setup.dem.time_step();
    if dt > scales.max_time_step_s {
        return Err(DemError::TimeStepTooLarge {
            time_step_s: dt,
            max_s: scales.max_time_step_s,
            fraction: setup.dem.max_rayleigh_fraction,
            rayleigh_s: scales.rayleigh_s,
            hertz_s: scales.hertz_s,
            stiffness_scale: setup.dem.stiffness(),
        });
    }
    Ok(scales)
}
