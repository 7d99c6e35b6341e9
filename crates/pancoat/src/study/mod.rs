//! The study as a pipeline: a [`Study`] is a config checked and built once
//! (tablet, clump, DEM set-up, spray set-ups); its stages are functions with
//! typed inputs and outputs that report to a [`Progress`]:
//!
//! - [`simulate`]: fill, settle and rotate the pan (DEM) into a trajectory;
//! - [`coat`]: spray the frames of a trajectory with every set-up
//!   ([`coat::coat_frames`]) and write `coating.json` and its CSV files;
//! - [`run`]: the whole study, simulate -> coat -> analyse -> report, into
//!   [`RunResults`] (`results.json`) and `report.html`;
//! - [`sweep`]: one trajectory at many spray angles, and where cap and band
//!   coat equally;
//! - [`reproduction`]: the study's four shapes against its published values.
//!
//! ```no_run
//! use pancoat::study::{RunOptions, Study};
//! use pancoat::{config::StudyConfig, progress::Silent};
//!
//! let mut config = StudyConfig::default();
//! config.tablets.count = 100;
//! config.dem.duration_s = Some(1.0);
//! let study = Study::try_from(config)?;
//! let results = study.run("out".as_ref(), &RunOptions::default(), &mut Silent)?;
//! println!("{}", results.coating.setups[0].main.thickness_ratio);
//! # Ok::<(), anyhow::Error>(())
//! ```

pub mod checkpoint;
pub mod coat;
pub mod design;
pub mod import;
pub mod outputs;
pub mod replicas;
pub mod reproduction;
pub mod run;
pub mod simulate;
pub mod sweep;

use std::path::Path;
use std::sync::Arc;

use anyhow::{bail, Context};
use pancoat_coating::{SpraySetup, TurningWalls, STUDY_SPRAY_ANGLES_DEG};
use pancoat_dem::walls::mesh_wall::MeshWall;
use pancoat_dem::{ShapeTemplate, SimulationSetup};
use pancoat_geometry::clump::read_template;
use pancoat_geometry::pan::PanMesh;
use pancoat_geometry::{ClumpOptions, ClumpSphere, ImportOptions, Tablet};
use pancoat_trajectory::PanRecord;

use crate::config::{StudyConfig, StudyOverrides};
use crate::progress::Progress;

pub use crate::results::RunResults;
pub use coat::{CoatingFile, FrameSource};
pub use run::RunOptions;
pub use simulate::{BedFiles, DemOptions, SimulationOutcome};

/// Spheres of the clump fitted to an imported mesh when `tablets.spheres` is
/// not set (the built-in tablets' converged count).
pub const IMPORTED_TABLET_SPHERES: usize = pancoat_geometry::tablet::CONVERGED_CLUMP_SPHERES;

/// A study whose config has been checked and whose tablet, clump and DEM
/// set-up have been built, once; made with `Study::try_from(config)`.
#[derive(Debug, Clone)]
pub struct Study {
    config: StudyConfig,
    tablet: Tablet,
    dem: SimulationSetup,
    spray: Vec<SpraySetup>,
    /// The pan as trajectories record it, worked out once (a mesh pan's
    /// size read from its mesh).
    pan: PanRecord,
    /// The pan's mesh (`None`: exact walls), read or built once; the DEM
    /// set-up shares it.
    pan_mesh: Option<Arc<PanMesh>>,
    warnings: Vec<String>,
}

impl TryFrom<StudyConfig> for Study {
    type Error = anyhow::Error;

    /// Checks everything that can be checked before any work (the tablet
    /// count and shape, the DEM parameters: sizes, moduli, restitution,
    /// friction, time step, fill; then every spray set-up against the pan);
    /// errors name the key, the value and the allowed range.
    fn try_from(config: StudyConfig) -> anyhow::Result<Self> {
        if config.tablets.count == 0 {
            bail!("`tablets.count` = 0 is out of range: allowed 1 or more");
        }
        if !(1..=crate::config::MAX_REPLICAS).contains(&config.replicas) {
            bail!(
                "`replicas` = {} is out of range: allowed 1 to {} (independent beds, seeds `seed`, `seed + 1`, ...)",
                config.replicas,
                crate::config::MAX_REPLICAS
            );
        }
        let tablet = build_tablet(&config)?;
        let template = clump_template(&config)?;
        let shape = ShapeTemplate::from_tablet(
            &tablet,
            template.as_deref(),
            config.materials.tablet.density_kg_m3,
        )?;
        let dem = SimulationSetup::single_shape(
            shape,
            config.tablets.count,
            config.pan.clone(),
            config.materials,
            config.dem,
            config.seed,
        );
        dem.validate()?;
        let pan_at_rest = dem.pan_at_rest()?;
        let pan = PanRecord {
            radius_m: pan_at_rest.radius_m,
            length_m: pan_at_rest.length_m,
            speed_rpm: config.pan.speed_rpm,
        };
        let spray = spray_setups(&config, &pan, pan_at_rest.mesh_wall())?;
        let pan_mesh = dem.pan_mesh()?;
        let warnings = crate::regime::flow_regime_warning(&pan)
            .into_iter()
            .collect();
        Ok(Study {
            config,
            tablet,
            dem,
            spray,
            pan,
            pan_mesh,
            warnings,
        })
    }
}

impl Study {
    /// Reads, checks and builds the study of a TOML config file (or the
    /// default study, without one), with `overrides` applied; an error in
    /// the config names the file.
    pub fn load(path: Option<&Path>, overrides: &StudyOverrides) -> anyhow::Result<Self> {
        let Some(path) = path else {
            return Study::try_from(StudyConfig::default().with(overrides));
        };
        let config = StudyConfig::load(path)?.with(overrides);
        Study::try_from(config).with_context(|| format!("in the config {}", path.display()))
    }

    /// The config as given.
    pub fn config(&self) -> &StudyConfig {
        &self.config
    }

    /// The config with what the study chose written out: the spray set-ups
    /// in force and the clump's sphere count (the shape's default unless
    /// the config names one; left out when a template file gives the
    /// clump). `pancoat config --print-default` prints it.
    pub fn resolved_config(&self) -> StudyConfig {
        let mut config = self.config.clone();
        if config.spray.is_empty() {
            config.spray = self.spray.clone();
        }
        if config.tablets.clump_file.is_none() {
            config.tablets.spheres = Some(self.tablet.clump.spheres.len());
        }
        config
    }

    /// The tablet: mesh, mass properties and clump.
    pub fn tablet(&self) -> &Tablet {
        &self.tablet
    }

    /// The DEM set-up: shapes, tablet count, pan, materials, time stepping.
    pub fn dem_setup(&self) -> &SimulationSetup {
        &self.dem
    }

    /// The spray set-ups in force: the configured ones, or the study's two
    /// (30 and 60 degrees, Table 2) when none is configured.
    pub fn spray_setups(&self) -> &[SpraySetup] {
        &self.spray
    }

    /// What the user should know before the study runs (a pan outside the
    /// study's flow regime); each stage prints them.
    pub fn warnings(&self) -> &[String] {
        &self.warnings
    }

    /// The pan as recorded in trajectories (SI units).
    pub fn pan_record(&self) -> PanRecord {
        self.pan
    }

    /// The pan's mesh in its own frame (`None` for exact walls).
    pub fn pan_mesh(&self) -> Option<&PanMesh> {
        self.pan_mesh.as_deref()
    }

    /// Stage 1, the DEM: see [`simulate::simulate`].
    pub fn simulate(
        &self,
        out: &Path,
        options: &DemOptions,
        progress: &mut dyn Progress,
    ) -> anyhow::Result<SimulationOutcome> {
        simulate::simulate(self, out, options, progress)
    }

    /// The whole study into `out`: one run (`run::run_one`), or with
    /// `replicas` above 1 each replica's run and their combination
    /// ([`replicas::run_replicas`]). Warnings about the set-up go to
    /// `progress` first.
    pub fn run(
        &self,
        out: &Path,
        options: &RunOptions,
        progress: &mut dyn Progress,
    ) -> anyhow::Result<RunResults> {
        for warning in self.warnings() {
            progress.warn(warning);
        }
        if self.config().replicas > 1 {
            return replicas::run_replicas(self, out, options, false, progress);
        }
        Ok(run::run_one(self, out, options, progress)?.results)
    }
}

/// What `pancoat resume` finished.
#[derive(Debug)]
pub enum Resumed {
    /// A `pancoat simulate`.
    Simulated(SimulationOutcome),
    /// A `pancoat run`.
    Ran(Box<RunResults>),
}

/// Continues the run whose checkpoint is in `dir` (see [`checkpoint`]),
/// with checkpoints every `checkpoint_every_s` from now on; its outputs
/// are those the run would have written had it not been stopped (but for
/// wall-clock times).
pub fn resume(
    dir: &Path,
    checkpoint_every_s: Option<f64>,
    progress: &mut dyn Progress,
) -> anyhow::Result<Resumed> {
    use checkpoint::{Checkpoint, Checkpointer, Job, PipelineStage};
    let saved = Checkpoint::load(dir)?;
    if saved.stage == PipelineStage::Finished {
        bail!(
            "{}: the run finished; nothing to continue (its outputs are there)",
            dir.display()
        );
    }
    let study = Study::try_from(saved.config.clone())
        .with_context(|| format!("the config of {}", dir.display()))?;
    let mut checkpoints =
        Checkpointer::new(dir, &saved.config, saved.job.clone(), checkpoint_every_s);
    checkpoints.stage_wall_s = saved.stage_wall_s.clone();
    progress.warn(&format!(
        "continuing the run in {} from its {} stage",
        dir.display(),
        saved.stage.name()
    ));
    match (&saved.job, saved.stage) {
        (Job::Simulate { .. }, _) => {
            let outcome = simulate::run_dem(&study, dir, saved.dem, &mut checkpoints, progress)?;
            checkpoints.save(PipelineStage::Finished, None)?;
            Ok(Resumed::Simulated(outcome))
        }
        (Job::Run { .. }, stage) => {
            let start = match stage {
                PipelineStage::Dem => run::RunStart::Dem(saved.dem.map(Box::new)),
                _ => run::RunStart::Coating,
            };
            let outcome = run::continue_run(&study, dir, start, &mut checkpoints, progress)?;
            Ok(Resumed::Ran(Box::new(outcome.results)))
        }
        (Job::Replicas { .. }, _) => {
            let options = RunOptions {
                reuse_trajectory: false,
                dem_engine: None,
                dem: DemOptions {
                    checkpoint_every_s,
                    ..DemOptions::default()
                },
            };
            let results = replicas::run_replicas(&study, dir, &options, true, progress)?;
            Ok(Resumed::Ran(Box::new(results)))
        }
    }
}

/// The configured spray set-ups, or the study's two; each checked against
/// the pan and, in a mesh pan, against its walls as they turn.
fn spray_setups(
    config: &StudyConfig,
    pan: &PanRecord,
    wall: Option<&MeshWall>,
) -> anyhow::Result<Vec<SpraySetup>> {
    let check = |setup: &SpraySetup| match wall {
        Some(wall) => setup.validate_in_walls(pan, &TurningMeshWall(wall)),
        None => setup.validate(Some(pan)),
    };
    if config.spray.is_empty() {
        let setups = STUDY_SPRAY_ANGLES_DEG.map(SpraySetup::at_angle).to_vec();
        for setup in &setups {
            check(setup).with_context(|| {
                format!(
                    "the study's spray set-up at {} deg (no [[spray]] configured)",
                    setup.spray_angle_deg
                )
            })?;
        }
        return Ok(setups);
    }
    for (k, setup) in config.spray.iter().enumerate() {
        check(setup).with_context(|| format!("in [[spray]] number {}", k + 1))?;
    }
    Ok(config.spray.clone())
}

/// A mesh pan's walls as the nozzle check sees them: a nozzle's ring about
/// the axis must stay inside them, clear of every baffle, as the pan turns.
struct TurningMeshWall<'a>(&'a MeshWall);

impl TurningWalls for TurningMeshWall<'_> {
    fn ring_is_clear(&self, rho_m: f64, z_m: f64) -> bool {
        self.0.ring_is_clear(rho_m, z_m, 0.0)
    }
}

/// Builds the tablet (mesh, mass properties, clump) of `config.tablets`.
fn build_tablet(config: &StudyConfig) -> anyhow::Result<Tablet> {
    let tablets = &config.tablets;
    if tablets.spheres == Some(0) {
        bail!("`tablets.spheres` = 0 is out of range: allowed 1 or more");
    }
    if let Some(file) = &tablets.mesh_file {
        let clump = ClumpOptions {
            sphere_count: tablets.spheres.unwrap_or(IMPORTED_TABLET_SPHERES),
            ..ClumpOptions::default()
        };
        let density = config.materials.tablet.density_kg_m3;
        return Tablet::from_mesh_file(file, ImportOptions::default(), density, clump)
            .with_context(|| format!("`tablets.mesh_file` = {}", file.display()));
    }
    let mut builtin = tablets.shape.builtin();
    if let Some(spheres) = tablets.spheres {
        builtin.spheres = spheres;
    }
    Ok(builtin.build()?)
}

/// The clump template file's spheres, when `tablets.clump_file` is set.
fn clump_template(config: &StudyConfig) -> anyhow::Result<Option<Vec<ClumpSphere>>> {
    let Some(file) = &config.tablets.clump_file else {
        return Ok(None);
    };
    let text = std::fs::read_to_string(file)
        .with_context(|| format!("`tablets.clump_file`: cannot read {}", file.display()))?;
    let source = file.display().to_string();
    Ok(Some(read_template(&text, &source)?))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_study_is_checked_when_built() {
        let mut config = StudyConfig::default();
        config.tablets.count = 0;
        let error = Study::try_from(config).expect_err("no tablets");
        assert!(error.to_string().contains("tablets.count"), "{error}");
        let mut config = StudyConfig::default();
        config.tablets.spheres = Some(0);
        let error = Study::try_from(config).expect_err("no spheres");
        assert!(error.to_string().contains("tablets.spheres"), "{error}");
        let study = Study::try_from(StudyConfig::default()).expect("the default study");
        assert_eq!(study.spray_setups().len(), 2);
        assert_eq!(study.dem_setup().tablet_shapes.len(), 1000);
        assert_eq!(study.tablet().name, "biconvex");
    }

    #[test]
    fn a_mesh_pan_is_resolved_once_and_shared() {
        let mut config = StudyConfig::default();
        config.tablets.count = 100;
        config.pan.baffles = 4;
        let study = Study::try_from(config).expect("a baffled pan");
        let setup = study.dem_setup();
        let mesh = setup.pan_mesh().expect("built").expect("a mesh pan");
        let study_mesh = study.pan_mesh().expect("the study keeps it");
        assert!(std::ptr::eq(&*mesh, study_mesh), "one mesh for both");
        let wall = setup.pan_wall().expect("built").expect("a wall");
        let again = setup.pan_wall().expect("built").expect("a wall");
        assert!(Arc::ptr_eq(&wall.0, &again.0), "the wall is gridded once");
        assert!(
            Arc::ptr_eq(&wall.0.mesh, &mesh),
            "the wall holds the same mesh"
        );
        let engine_pan = setup.pan_at_rest().expect("the pan");
        let engine_wall = engine_pan.mesh.expect("a mesh wall");
        assert!(
            Arc::ptr_eq(&engine_wall.0, &wall.0),
            "the engine gets it too"
        );
        let mut changed = setup.clone();
        changed.pan.baffles = 6;
        let other = changed.pan_mesh().expect("built").expect("a mesh pan");
        assert!(!Arc::ptr_eq(&other, &mesh), "a changed pan is built anew");
        assert!(other.parts.len() > mesh.parts.len(), "with its six baffles");
    }
}
