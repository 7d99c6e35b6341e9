//! Decks for the established MPI engines: the study of a config as a
//! complete, runnable LAMMPS (`fix rigid/small`, `pair granular`) or
//! LIGGGHTS (`fix multisphere`) case, for pans too large for pancoat's own
//! DEM (`pancoat export lammps|liggghts`).
//!
//! Both decks run in pancoat's frame (metres, pan axis +z through the
//! origin, gravity -y, rotation about +z), so their dumps import with the
//! default axes; `import.toml` in the deck's folder holds the rest of the
//! import settings (the clump template in the tablet's mesh frame, the time
//! step, the shape and the pan). Each tablet is the config's clump with the
//! true shape's mass and inertia (as pancoat's own DEM). The stages are
//! pancoat's: fill, settle until the mean kinetic energy per tablet is
//! below `1/2 m v^2` at `dem.settle.speed_m_s` (or `dem.settle.max_time_s`
//! has passed), then `dem.duration_s` of rotation from t = 0 with a dump
//! every `dem.output_interval_s`.

pub mod lammps;
pub mod liggghts;

use std::fmt::Write as _;
use std::path::Path;

use anyhow::{bail, Context};
use std::f64::consts::PI;

use glam::{DMat3, DQuat, DVec3};
use pancoat_coating::rng::SplitMix64;
use pancoat_dem::walls::pan::{pan_shape, Pan};
use pancoat_dem::{Material, PairCoefficients, SettleConfig, ShapeTemplate};
use pancoat_geometry::clump::{write_template, ClumpSphere};
use pancoat_geometry::io::write_atomically;
use pancoat_geometry::pan::PanMesh;

use crate::study::Study;

/// The engine a deck is written for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Engine {
    /// LAMMPS (29 Sep 2021 and later): `fix rigid/small`, `pair granular`.
    Lammps,
    /// LIGGGHTS 3.8: `fix multisphere`, `fix mesh/surface`.
    Liggghts,
}

impl Engine {
    /// The engine's name on the command line and in outputs.
    pub fn name(self) -> &'static str {
        match self {
            Engine::Lammps => "lammps",
            Engine::Liggghts => "liggghts",
        }
    }

    /// The engine's executable (Debian's package of the same name).
    pub fn executable(self) -> &'static str {
        match self {
            Engine::Lammps => "lmp",
            Engine::Liggghts => "liggghts",
        }
    }

    /// The Debian package that holds the executable.
    pub fn package(self) -> &'static str {
        match self {
            Engine::Lammps => "lammps",
            Engine::Liggghts => "liggghts",
        }
    }
}

/// The file of every deck that holds the dumps' import settings.
pub const IMPORT_FILE: &str = "import.toml";
/// The clump template in the tablet's mesh frame (for the import).
pub const TEMPLATE_FILE: &str = "clump_mesh_frame.txt";
/// The dump of the rotation stage, relative to the deck's folder.
pub const DUMP_FILE: &str = "out/tablets.dump.gz";
/// The engine's input script.
pub const INPUT_FILE: &str = "in.pancoat";

/// How many times longer than wide the facets along the length of a
/// built pan are in a deck's mesh (the anchors' LIGGGHTS drum: about 3).
pub const ENGINE_FACET_ASPECT: f64 = 6.0;

/// Everything a deck needs, in SI units and pancoat's frame.
#[derive(Debug, Clone)]
pub struct DeckCase {
    /// Tablets in the pan.
    pub tablet_count: usize,
    /// The tablet: mass, principal moments and frame, clump spheres.
    pub shape: ShapeTemplate,
    /// The tablet for the import: a built-in name or a mesh file's path.
    pub shape_label: String,
    /// Tablet and pan materials with the stiffness factor applied.
    pub tablet_material: Material,
    /// The pan's material, stiffness factor applied.
    pub pan_material: Material,
    /// Tablet-tablet friction and restitution.
    pub tablet_tablet: PairCoefficients,
    /// Tablet-pan friction and restitution.
    pub tablet_pan: PairCoefficients,
    /// Time step, s.
    pub time_step_s: f64,
    /// Rotating time, s.
    pub duration_s: f64,
    /// Steps between dumps.
    pub output_every_steps: u64,
    /// Steps of rotation.
    pub rotation_steps: u64,
    /// Settling criteria.
    pub settle: SettleConfig,
    /// Neighbour skin, m.
    pub skin_m: f64,
    /// Pan rotation speed, rpm (about +z).
    pub speed_rpm: f64,
    /// The pan's radius and length (a mesh file's own), m.
    pub pan_radius_m: f64,
    /// The pan's inner length, m.
    pub pan_length_m: f64,
    /// The radius of the largest cylinder about the axis, over the pan's
    /// length, that no wall or baffle enters, m.
    pub free_radius_m: f64,
    /// The pan as a mesh (the exact drum as a built mesh of
    /// `pan.mesh_segments` facets round).
    pub pan_mesh: PanMesh,
    /// Mixing baffles of a built mesh: count, height m, thickness m, angle
    /// degrees, end gap m.
    pub baffles: Option<pancoat_geometry::pan::Baffles>,
    /// Whether the pan was read from a file.
    pub pan_from_file: bool,
    /// Non-flat ends of a built mesh.
    pub shaped_ends: bool,
    /// The filling's seed.
    pub seed: u64,
    /// Which part of the tangential force the Coulomb limit caps.
    pub tangential_cap: pancoat_dem::TangentialCap,
    /// The config's hash, for provenance.
    pub config_hash: String,
}

impl DeckCase {
    /// The deck of a checked study.
    pub fn from_study(study: &Study) -> anyhow::Result<Self> {
        let config = study.config();
        let setup = study.dem_setup();
        let Some(shape) = setup.shapes.first().cloned() else {
            bail!("the study has no tablet shape");
        };
        if config.pan.speed_rpm == 0.0 || !config.pan.speed_rpm.is_finite() {
            bail!(
                "`pan.speed_rpm` = {}: a deck turns the pan; give a speed other than 0",
                config.pan.speed_rpm
            );
        }
        let dem = &config.dem;
        let time_step_s = dem.time_step();
        let output_every_steps = whole_steps(dem.output_interval_s, time_step_s)
            .context("`dem.output_interval_s` must be a whole number of time steps for a deck")?;
        let rotation_steps = (dem.duration() / time_step_s).round() as u64;
        let (tablet_material, pan_material) = setup.scaled_materials();
        let largest_sphere = shape.sphere_radii.iter().copied().fold(0.0, f64::max);
        // A built pan as LIGGGHTS wants it: the same surface in fewer
        // triangles (its mesh walls cost per triangle); a file as given.
        let pan_mesh = match &config.pan.mesh_file {
            Some(_) => PanMesh::clone(&*setup.pan_mesh()?.context("the pan file gave no mesh")?),
            None => {
                pan_shape(&config.pan).coarse_mesh(config.pan.mesh_segments, ENGINE_FACET_ASPECT)?
            }
        };
        let pan = setup.pan_at_rest()?;
        let free_radius_m = free_radius(&pan);
        let shape_label = match &config.tablets.mesh_file {
            Some(path) => std::path::absolute(path)
                .unwrap_or(path.clone())
                .display()
                .to_string(),
            None => config.tablets.shape.to_string(),
        };
        Ok(DeckCase {
            tablet_count: config.tablets.count,
            shape,
            shape_label,
            tablet_material,
            pan_material,
            tablet_tablet: config.materials.tablet_tablet,
            tablet_pan: config.materials.tablet_pan,
            time_step_s,
            duration_s: dem.duration(),
            output_every_steps,
            rotation_steps,
            settle: dem.settle,
            skin_m: dem.skin() * largest_sphere,
            speed_rpm: config.pan.speed_rpm,
            pan_radius_m: pan.radius_m,
            pan_length_m: pan.length_m,
            free_radius_m,
            pan_mesh,
            baffles: pan_shape(&config.pan).baffles,
            pan_from_file: config.pan.mesh_file.is_some(),
            shaped_ends: config.pan.end != pancoat_dem::EndShape::Flat,
            seed: config.seed,
            tangential_cap: dem.tangential_cap,
            config_hash: config.hash(),
        })
    }

    /// Seconds per turn of the pan (infinite at rest).
    pub fn period_s(&self) -> f64 {
        60.0 / self.speed_rpm
    }

    /// The clump's spheres in the principal frame, centre of mass at the
    /// origin (the frame both engines' bodies are built in).
    pub fn principal_spheres(&self) -> Vec<ClumpSphere> {
        let shape = &self.shape;
        (shape.sphere_offsets.iter().zip(&shape.sphere_radii))
            .map(|(&centre, &radius)| ClumpSphere { centre, radius })
            .collect()
    }

    /// The clump's spheres in the tablet's mesh frame, in the same order
    /// (the template the dumps are imported with).
    pub fn mesh_frame_spheres(&self) -> Vec<ClumpSphere> {
        let shape = &self.shape;
        (self.principal_spheres().into_iter())
            .map(|s| ClumpSphere {
                centre: shape.centroid_mesh_m + shape.principal_to_mesh * s.centre,
                radius: s.radius,
            })
            .collect()
    }

    /// The kinetic energy of the whole bed below which it counts as
    /// settled, J: `N 1/2 m v^2` at `dem.settle.speed_m_s`.
    pub fn settled_kinetic_energy_j(&self) -> f64 {
        let v = self.settle.speed_m_s;
        self.tablet_count as f64 * 0.5 * self.shape.mass_kg * v * v
    }

    /// Steps of settling at most (`dem.settle.max_time_s`).
    pub fn settle_max_steps(&self) -> u64 {
        (self.settle.max_time_s / self.time_step_s).ceil() as u64
    }

    /// Steps between the settled checks: a twentieth of a second, at
    /// least one step.
    pub fn settle_check_steps(&self) -> u64 {
        ((0.05 / self.time_step_s).round() as u64).max(1)
    }

    /// The simulation box: the pan's bounding box with a margin of a tenth
    /// of its size and a sphere, m.
    pub fn box_corners(&self) -> (DVec3, DVec3) {
        let (mut low, mut high) = (DVec3::splat(f64::MAX), DVec3::splat(f64::MIN));
        for &v in &self.pan_mesh.vertices {
            low = low.min(v);
            high = high.max(v);
        }
        let margin = 0.1 * (high - low) + DVec3::splat(self.shape.bounding_radius_m);
        (low - margin, high + margin)
    }

    /// The import settings of the deck's dumps (`import.toml`).
    pub fn import_toml(&self) -> String {
        let mut out =
            String::from("# pancoat's import settings for this deck's dumps (`--import-config`)\n");
        let _ = writeln!(out, "from = \"dump\"");
        let _ = writeln!(out, "template = \"{TEMPLATE_FILE}\"");
        let _ = writeln!(out, "timestep_s = {:e}", self.time_step_s);
        let _ = writeln!(out, "pan_axis = \"z\"");
        let _ = writeln!(out, "gravity = \"-y\"");
        let _ = writeln!(out, "shape = {}", toml_string(&self.shape_label));
        let _ = writeln!(out, "\n[pan]");
        let _ = writeln!(out, "radius_m = {:e}", self.pan_radius_m);
        let _ = writeln!(out, "length_m = {:e}", self.pan_length_m);
        let _ = writeln!(out, "speed_rpm = {}", self.speed_rpm);
        out
    }

    /// The LAMMPS-language loop that runs until the bed's kinetic energy
    /// (the thermo keyword or compute `kinetic_energy`) is below the
    /// settled value, or the settling time is up.
    pub fn settle_loop(&self, kinetic_energy: &str) -> String {
        let checks = self.settle_max_steps().div_ceil(self.settle_check_steps());
        format!(
            "# settle: until the kinetic energy is below N 1/2 m v^2 at v = {speed} m/s, at most {max} s\n\
             variable settled_ke equal {threshold:.6e}\n\
             variable bed_ke equal {kinetic_energy}\n\
             variable settle_check loop {checks}\n\
             label settle_loop\n\
             run {every}\n\
             if \"${{bed_ke}} < ${{settled_ke}}\" then \"jump SELF settle_done\"\n\
             next settle_check\n\
             jump SELF settle_loop\n\
             label settle_done\n\
             print \"PANCOAT_SETTLED ke=${{bed_ke}}\"\n",
            speed = self.settle.speed_m_s,
            max = self.settle.max_time_s,
            threshold = self.settled_kinetic_energy_j(),
            every = self.settle_check_steps(),
        )
    }
}

/// `seconds / time_step` when it is a whole number (to 1e-6), else an error.
fn whole_steps(seconds: f64, time_step_s: f64) -> anyhow::Result<u64> {
    let steps = seconds / time_step_s;
    if steps.round() < 1.0 || (steps - steps.round()).abs() > 1e-6 * steps.max(1.0) {
        bail!("{seconds} s is {steps} time steps of {time_step_s} s");
    }
    Ok(steps.round() as u64)
}

fn toml_string(text: &str) -> String {
    toml::Value::String(text.to_string()).to_string()
}

/// The radius of the largest cylinder about the axis that no wall enters
/// over the pan's length, m: found by bisection on rings of test points
/// (96 round, 9 along) that must each lie inside the pan.
fn free_radius(pan: &Pan) -> f64 {
    if pan.mesh_wall().is_none() {
        return pan.radius_m;
    }
    let half_length = 0.5 * pan.length_m;
    let fits = |rho: f64| {
        (0..9).all(|k| {
            let z = half_length * (k as f64 / 4.0 - 1.0) * 0.8;
            (0..96).all(|j| {
                let angle = std::f64::consts::TAU * j as f64 / 96.0;
                pan.contains(
                    DVec3::new(rho * angle.cos(), rho * angle.sin(), z),
                    0.0,
                    0.0,
                )
            })
        })
    };
    let (mut inside, mut outside) = (0.0, pan.radius_m * 1.01);
    for _ in 0..40 {
        let mid = 0.5 * (inside + outside);
        if fits(mid) {
            inside = mid;
        } else {
            outside = mid;
        }
    }
    inside
}

/// One tablet of a lattice start: its centre of mass and orientation (the
/// principal frame to the world).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StartPose {
    /// Centre of mass, m.
    pub centre: DVec3,
    /// Principal frame to world.
    pub orientation: DQuat,
}

/// How the tablets of a lattice start are turned.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StartOrder {
    /// Uniformly random orientations, on a face-centred cubic lattice of
    /// bounding spheres (what a poured bed has; the default when it fits).
    Random,
    /// Principal axes along the world's, thinnest one vertical, on a lattice
    /// of the tablets' boxes (twice as many fit): the bed starts ordered
    /// and its caps face up until the pan has mixed it.
    Stacked,
}

/// `count` tablets inside the free cylinder of the pan, the lowest sites
/// first: turned uniformly at random (seeded) on a face-centred cubic
/// lattice of bounding spheres when that holds them, else stacked
/// ([`StartOrder::Stacked`]). The start of a deck whose engine cannot pour
/// clumps (LAMMPS); the bed falls and settles from there.
pub fn lattice_start(case: &DeckCase) -> anyhow::Result<(Vec<StartPose>, StartOrder)> {
    let mut rng = SplitMix64::for_stream(case.seed, 0x6465_636b);
    let sites = random_sites(case);
    if sites.len() >= case.tablet_count {
        let poses = (sites.into_iter().take(case.tablet_count))
            .map(|centre| {
                let (u1, u2, u3) = (rng.next_f64(), rng.next_f64(), rng.next_f64());
                StartPose {
                    centre,
                    orientation: pancoat_geometry::uniform_rotation(u1, u2, u3),
                }
            })
            .collect();
        return Ok((poses, StartOrder::Random));
    }
    let upright = thin_axis_vertical(&case.principal_spheres());
    let half = box_half_extents(&case.principal_spheres(), upright);
    let sites = stacked_sites(case, half);
    if sites.len() < case.tablet_count {
        bail!(
            "`tablets.count` = {}: the lattice start holds at most {} tablets in this pan (free radius {:.1} mm, length {:.1} mm); give fewer tablets or a larger pan",
            case.tablet_count,
            sites.len(),
            case.free_radius_m * 1e3,
            case.pan_length_m * 1e3
        );
    }
    let half_turns = [
        DQuat::IDENTITY,
        DQuat::from_rotation_x(PI),
        DQuat::from_rotation_y(PI),
        DQuat::from_rotation_z(PI),
    ];
    let poses = (sites.into_iter().take(case.tablet_count))
        .map(|centre| StartPose {
            centre,
            orientation: upright * half_turns[(rng.next_u64() % 4) as usize],
        })
        .collect();
    Ok((poses, StartOrder::Stacked))
}

/// The sites of a face-centred cubic lattice of bounding spheres (4 %
/// apart) whose spheres lie in the free cylinder, lowest first.
fn random_sites(case: &DeckCase) -> Vec<DVec3> {
    let bound = 1.02 * case.shape.bounding_radius_m;
    let cell = 2.0 * bound * std::f64::consts::SQRT_2;
    let rho_max = case.free_radius_m - bound;
    let z_max = 0.5 * case.pan_length_m - bound;
    let basis = [
        DVec3::ZERO,
        DVec3::new(0.5, 0.5, 0.0),
        DVec3::new(0.5, 0.0, 0.5),
        DVec3::new(0.0, 0.5, 0.5),
    ];
    let (n, m) = (
        (rho_max / cell).ceil() as i64 + 1,
        (z_max / cell).ceil() as i64 + 1,
    );
    let mut sites = Vec::new();
    for i in -n..=n {
        for j in -n..=n {
            for k in -m..=m {
                for b in basis {
                    let p = (DVec3::new(i as f64, j as f64, k as f64) + b) * cell;
                    if p.x.hypot(p.y) <= rho_max && p.z.abs() <= z_max {
                        sites.push(p);
                    }
                }
            }
        }
    }
    lowest_first(sites)
}

/// The sites of a lattice of boxes of half extents `half` in the free
/// cylinder, lowest first.
fn stacked_sites(case: &DeckCase, half: DVec3) -> Vec<DVec3> {
    let gap = 0.04 * half.max_element() + 1e-4;
    let spacing = 2.0 * half + DVec3::splat(gap);
    let rho_max = case.free_radius_m - gap;
    let z_max = 0.5 * case.pan_length_m - gap;
    let (nx, ny) = (
        (rho_max / spacing.x).floor() as i64,
        (rho_max / spacing.y).floor() as i64,
    );
    let nz = ((z_max - half.z) / spacing.z).floor() as i64;
    let mut sites = Vec::new();
    for i in -nx..=nx {
        for j in -ny..=ny {
            let (x, y) = (i as f64 * spacing.x, j as f64 * spacing.y);
            if (x.abs() + half.x).hypot(y.abs() + half.y) > rho_max {
                continue;
            }
            for k in -nz..=nz {
                sites.push(DVec3::new(x, y, k as f64 * spacing.z));
            }
        }
    }
    lowest_first(sites)
}

fn lowest_first(mut sites: Vec<DVec3>) -> Vec<DVec3> {
    sites.sort_by(|a, b| {
        (a.y, a.x.abs(), a.x, a.z)
            .partial_cmp(&(b.y, b.x.abs(), b.x, b.z))
            .unwrap_or(std::cmp::Ordering::Equal)
    });
    sites
}

/// The rotation (principal frame to world) that puts the clump's thinnest
/// principal extent along the world's y axis (a cyclic permutation of the
/// axes, so proper).
fn thin_axis_vertical(spheres: &[ClumpSphere]) -> DQuat {
    let extent = box_half_extents(spheres, DQuat::IDENTITY);
    // Principal axis k goes to world y.
    let thinnest = (0..3)
        .min_by(|&a, &b| extent[a].total_cmp(&extent[b]))
        .unwrap_or(2);
    let to_y = [
        DMat3::from_cols(DVec3::Y, DVec3::Z, DVec3::X), // x -> y, y -> z, z -> x
        DMat3::IDENTITY,
        DMat3::from_cols(DVec3::Z, DVec3::X, DVec3::Y), // z -> y, x -> z, y -> x
    ];
    DQuat::from_mat3(&to_y[thinnest])
}

/// Half the extents of the box about the centre of mass that holds every
/// sphere of the clump turned by `orientation`, m.
fn box_half_extents(spheres: &[ClumpSphere], orientation: DQuat) -> DVec3 {
    spheres.iter().fold(DVec3::ZERO, |acc, s| {
        acc.max((orientation * s.centre).abs() + DVec3::splat(s.radius))
    })
}

/// The inertia tensor of a tablet turned by `orientation` (principal frame
/// to world), kg m^2: `R diag(I) R^T`.
pub fn world_inertia(principal_moments: DVec3, orientation: DQuat) -> DMat3 {
    let rotation = DMat3::from_quat(orientation);
    rotation * DMat3::from_diagonal(principal_moments) * rotation.transpose()
}

/// The smallest prime at least `n` (LIGGGHTS wants prime seeds above 10000).
pub fn prime_at_least(n: u64) -> u64 {
    let is_prime = |k: u64| k >= 2 && (2..).take_while(|d| d * d <= k).all(|d| k % d != 0);
    (n..).find(|&k| is_prime(k)).unwrap_or(n)
}

/// Writes a deck of `study` for `engine` into `out` (created): the engine's
/// files, `import.toml`, the clump template in the mesh frame, `run.sh` and
/// `README.md`. Errors name the key an engine cannot express.
pub fn write_deck(study: &Study, engine: Engine, out: &Path) -> anyhow::Result<Deck> {
    let case = DeckCase::from_study(study)?;
    std::fs::create_dir_all(out.join("out"))
        .with_context(|| format!("cannot create the deck folder {}", out.display()))?;
    let warnings = match engine {
        Engine::Lammps => lammps::write(&case, out)?,
        Engine::Liggghts => liggghts::write(&case, out)?,
    };
    let template = write_template(
        &case.mesh_frame_spheres(),
        &format!(
            "pancoat clump of the {} tablet in its mesh frame: {} spheres, x y z r in metres (the dumps' import template)",
            case.shape.name,
            case.shape.sphere_radii.len()
        ),
    );
    write_text(out, TEMPLATE_FILE, &template)?;
    write_text(out, IMPORT_FILE, &case.import_toml())?;
    let config_text = toml::to_string(study.config()).context("cannot write the config")?;
    write_text(out, "pancoat.toml", &config_text)?;
    write_text(out, "run.sh", &run_script(engine))?;
    set_executable(&out.join("run.sh"))?;
    write_text(out, "README.md", &readme(&case, engine, &warnings))?;
    Ok(Deck { case, warnings })
}

/// A deck written by [`write_deck`].
#[derive(Debug, Clone)]
pub struct Deck {
    /// What it holds.
    pub case: DeckCase,
    /// What the user should know before running it (also in its README).
    pub warnings: Vec<String>,
}

/// Writes `text` to `folder/name` atomically.
pub(crate) fn write_text(folder: &Path, name: &str, text: &str) -> anyhow::Result<()> {
    let path = folder.join(name);
    write_atomically(&path, text.as_bytes())
        .with_context(|| format!("cannot write {}", path.display()))
}

fn set_executable(path: &Path) -> anyhow::Result<()> {
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        std::fs::set_permissions(path, std::fs::Permissions::from_mode(0o755))
            .with_context(|| format!("cannot make {} executable", path.display()))?;
    }
    Ok(())
}

fn run_script(engine: Engine) -> String {
    let exe = engine.executable();
    format!(
        r#"#!/bin/sh
# Runs this deck with {name} on RANKS MPI ranks (default 1); the dump ends up as
# {DUMP_FILE}.
# usage: ./run.sh [RANKS]      (MPIRUN=... to use another launcher, e.g. srun)
set -e
cd "$(dirname "$0")"
ranks="${{1:-1}}"
mkdir -p out
command -v {exe} >/dev/null 2>&1 || {{ echo "run.sh: '{exe}' not found: install it (Debian: apt-get install {package} openmpi-bin)" >&2; exit 127; }}
if [ "$ranks" -gt 1 ]; then
  root=""
  [ "$(id -u)" = 0 ] && root="--allow-run-as-root"
  ${{MPIRUN:-mpirun $root -np $ranks}} {exe} -in {INPUT_FILE} -log out/log.{name} -var ranks "$ranks"
else
  {exe} -in {INPUT_FILE} -log out/log.{name} -var ranks 1
fi
{gzip}"#,
        name = engine.name(),
        package = engine.package(),
        gzip = match engine {
            // LIGGGHTS 3.8 writes plain text dumps.
            Engine::Liggghts => "gzip -f out/tablets.dump\n",
            Engine::Lammps => "",
        },
    )
}

fn readme(case: &DeckCase, engine: Engine, warnings: &[String]) -> String {
    let name = engine.name();
    let notes: String = warnings
        .iter()
        .map(|w| format!("\n**Note:** {w}.\n"))
        .collect();
    let frames = case.rotation_steps / case.output_every_steps + 1;
    format!(
        r#"# A {name} deck of a pancoat study

Written by `pancoat export {name}` from `pancoat.toml` (config hash {hash}).
{count} {shape} tablets ({spheres} spheres each, mass {mass:.4e} kg and the true
shape's inertia), a pan of radius {radius:.1} mm and length {length:.1} mm at {rpm} rpm,
time step {dt:e} s; fill, settle, then {duration} s of rotation with a dump every
{every} steps ({frames} frames).
{notes}
## Run it

```
./run.sh            # one rank
./run.sh 8          # 8 MPI ranks (mpirun; MPIRUN="srun" or similar on a cluster)
```

On a cluster, copy this folder, run `./run.sh RANKS` in a job, and bring back
`{DUMP_FILE}` (and `out/log.{name}`).

## Coat and report the dump

```
pancoat run pancoat.toml --trajectory {DUMP_FILE} --import-config {IMPORT_FILE} --out results
```

or convert it first: `pancoat trajectory convert {DUMP_FILE} bed.pctraj --import-config {IMPORT_FILE}`.

## Files

- `{INPUT_FILE}`: the input script (pancoat's frame: metres, pan axis +z, gravity -y).
{files}- `{TEMPLATE_FILE}`: the clump in the tablet's mesh frame, for the import.
- `{IMPORT_FILE}`: the import settings (template, time step, shape, pan).
- `pancoat.toml`: the study's config as exported.
"#,
        hash = case.config_hash,
        count = case.tablet_count,
        shape = case.shape.name,
        spheres = case.shape.sphere_radii.len(),
        mass = case.shape.mass_kg,
        radius = case.pan_radius_m * 1e3,
        length = case.pan_length_m * 1e3,
        rpm = case.speed_rpm,
        dt = case.time_step_s,
        duration = case.duration_s,
        every = case.output_every_steps,
        files = match engine {
            Engine::Lammps => lammps::FILES_NOTE,
            Engine::Liggghts => liggghts::FILES_NOTE,
        },
    )
}

/// A finished engine run of a deck.
#[derive(Debug, Clone)]
pub struct EngineRun {
    /// The engine, its version (from its log's first line) and the ranks,
    /// in words: `provenance.dem_engine` of the results.
    pub description: String,
    /// The dump it wrote.
    pub dump: std::path::PathBuf,
}

/// Runs the deck in `deck` (written by [`write_deck`]) with `engine` on
/// `ranks` MPI ranks through its `run.sh`, the engine's screen output in
/// `deck/out/screen.txt`. Errors name the missing package, or the log and
/// its last error line.
pub fn run_deck(deck: &Path, engine: Engine, ranks: usize) -> anyhow::Result<EngineRun> {
    if !on_path(engine.executable()) {
        bail!(
            "`{}` is not installed: `apt-get install {} openmpi-bin` (Debian), or run `{}/run.sh` where {} is",
            engine.executable(),
            engine.package(),
            deck.display(),
            engine.name()
        );
    }
    if ranks > 1 && !on_path("mpirun") {
        bail!("--ranks {ranks} needs `mpirun`: `apt-get install openmpi-bin` (Debian)");
    }
    let screen_path = deck.join("out").join("screen.txt");
    let screen = std::fs::File::create(&screen_path)
        .with_context(|| format!("cannot write {}", screen_path.display()))?;
    let status = std::process::Command::new("sh")
        .arg(deck.join("run.sh"))
        .arg(ranks.to_string())
        .stdout(screen.try_clone()?)
        .stderr(screen)
        .status()
        .with_context(|| format!("cannot start {}/run.sh", deck.display()))?;
    let log_path = deck.join("out").join(format!("log.{}", engine.name()));
    let log = std::fs::read_to_string(&log_path).unwrap_or_default();
    if !status.success() || !log.contains("PANCOAT_DONE") {
        let screen = std::fs::read_to_string(&screen_path).unwrap_or_default();
        let error = (log.lines().chain(screen.lines()))
            .rfind(|line| line.contains("ERROR"))
            .unwrap_or("no ERROR line");
        bail!(
            "{} stopped before the end of the deck ({status}): {error}; see {} and {}",
            engine.name(),
            log_path.display(),
            screen_path.display()
        );
    }
    let version = log
        .lines()
        .next()
        .unwrap_or(engine.name())
        .trim()
        .to_string();
    Ok(EngineRun {
        description: format!(
            "{} on {ranks} MPI rank{} ({version})",
            engine.name(),
            if ranks == 1 { "" } else { "s" }
        ),
        dump: deck.join(DUMP_FILE),
    })
}

fn on_path(executable: &str) -> bool {
    std::env::var_os("PATH").is_some_and(|paths| {
        std::env::split_paths(&paths).any(|dir| dir.join(executable).is_file())
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn primes_above_ten_thousand() {
        assert_eq!(prime_at_least(10_000), 10_007);
        assert_eq!(prime_at_least(10_007), 10_007);
        assert_eq!(prime_at_least(15_485_860), 15_485_863);
    }

    #[test]
    fn whole_steps_are_refused_when_fractional() {
        assert_eq!(whole_steps(0.05, 2.5e-5).ok(), Some(2000));
        assert!(whole_steps(0.05, 3e-5).is_err());
        assert!(whole_steps(1e-6, 2.5e-5).is_err());
    }
}
