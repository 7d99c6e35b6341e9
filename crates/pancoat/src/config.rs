//! The study configuration (TOML): tablets, pan, materials, DEM settings and
//! the raw spray sections for the coating stage. Every section may be left
//! out; `StudyConfig::default()` is the study's set-up with 1000 biconvex
//! tablets (Section 3.1, Table 2).

use std::path::{Path, PathBuf};

use anyhow::{bail, Context};
use pancoat_coating::SpraySetup;
use pancoat_dem::{DemConfig, MaterialsConfig, PanConfig, ShapeTemplate, SimulationSetup};
use pancoat_geometry::clump::read_template;
use pancoat_geometry::{
    builtin_tablet, import_mesh, ClumpOptions, ClumpSphere, ImportOptions, Tablet,
};
use pancoat_trajectory::PanRecord;
use serde::{Deserialize, Serialize};

/// Which tablets, how many, and their clump.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TabletsConfig {
    /// Built-in shape name (`biconvex`, `flat`, `ellipse`, `star`).
    pub shape: String,
    /// A closed STL/OBJ mesh in mm instead of a built-in shape.
    pub mesh_file: Option<PathBuf>,
    /// Number of tablets.
    pub count: usize,
    /// Spheres of the fitted clump (default: the shape's own, Table 1).
    pub spheres: Option<usize>,
    /// A LIGGGHTS `x y z r` template (metres, mesh frame) used instead of
    /// the fitted clump.
    pub clump_file: Option<PathBuf>,
}

impl Default for TabletsConfig {
    fn default() -> Self {
        TabletsConfig {
            shape: "biconvex".into(),
            mesh_file: None,
            count: 1000,
            spheres: None,
            clump_file: None,
        }
    }
}

/// A whole study.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct StudyConfig {
    /// Seed of the random filling.
    pub seed: u64,
    /// The tablets.
    pub tablets: TabletsConfig,
    /// The pan.
    pub pan: PanConfig,
    /// Materials and pair coefficients.
    pub materials: MaterialsConfig,
    /// Time stepping, stiffness, output, settling.
    pub dem: DemConfig,
    /// Spray set-ups (`[[spray]]`, keys as `pancoat_coating::SpraySetup`);
    /// none given means the study's two: 30 and 60 degrees.
    pub spray: Vec<SpraySetup>,
}

impl Default for StudyConfig {
    fn default() -> Self {
        StudyConfig {
            seed: 1,
            tablets: TabletsConfig::default(),
            pan: PanConfig::default(),
            materials: MaterialsConfig::default(),
            dem: DemConfig::default(),
            spray: Vec::new(),
        }
    }
}

impl StudyConfig {
    /// Reads a TOML config; errors name the file, and the key and line of
    /// the problem. Relative file paths in it are taken relative to the
    /// config's folder.
    pub fn load(path: &Path) -> anyhow::Result<Self> {
        let text = std::fs::read_to_string(path)
            .with_context(|| format!("cannot read the config {}", path.display()))?;
        let mut config: StudyConfig =
            toml::from_str(&text).with_context(|| format!("invalid config {}", path.display()))?;
        let folder = path.parent().unwrap_or(Path::new(""));
        for file in [
            &mut config.tablets.mesh_file,
            &mut config.tablets.clump_file,
        ]
        .into_iter()
        .flatten()
        {
            if file.is_relative() {
                *file = folder.join(&*file);
            }
        }
        Ok(config)
    }

    /// A short hash of the config (hex), for provenance.
    pub fn hash(&self) -> String {
        let text = serde_json::to_string(self).unwrap_or_default();
        // FNV-1a, 64 bit: stable across runs and platforms.
        let hash = text.bytes().fold(0xcbf2_9ce4_8422_2325u64, |h, b| {
            (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3)
        });
        format!("{hash:016x}")
    }

    /// Builds the tablet (mesh, mass properties at the configured density,
    /// clump).
    pub fn build_tablet(&self) -> anyhow::Result<Tablet> {
        let density = self.materials.tablet.density_kg_m3;
        if let Some(file) = &self.tablets.mesh_file {
            let mesh = import_mesh(file, ImportOptions::default())
                .with_context(|| format!("`tablets.mesh_file` = {}", file.display()))?;
            let name = file
                .file_stem()
                .map_or("tablet".into(), |s| s.to_string_lossy().to_string());
            let clump = ClumpOptions {
                sphere_count: self.tablets.spheres.unwrap_or(7),
                ..ClumpOptions::default()
            };
            return Ok(Tablet::from_mesh(&name, mesh, density, clump)?);
        }
        let Some(mut builtin) = builtin_tablet(&self.tablets.shape) else {
            bail!(
                "`tablets.shape` = \"{}\" is not a built-in tablet: use biconvex, flat, ellipse or star, or give `tablets.mesh_file`",
                self.tablets.shape
            );
        };
        if let Some(spheres) = self.tablets.spheres {
            if spheres == 0 {
                bail!("`tablets.spheres` = 0 is out of range: allowed 1 or more");
            }
            builtin.spheres = spheres;
        }
        Ok(builtin.build()?)
    }

    /// The spray set-ups in force: the configured ones, or the study's two
    /// (30 and 60 degrees, Table 2) when none is configured.
    pub fn spray_setups(&self) -> anyhow::Result<Vec<SpraySetup>> {
        if self.spray.is_empty() {
            return Ok(vec![SpraySetup::at_angle(30.0), SpraySetup::at_angle(60.0)]);
        }
        Ok(self.spray.clone())
    }

    /// The pan as recorded in trajectories (SI units).
    pub fn pan_record(&self) -> PanRecord {
        PanRecord {
            radius_m: self.pan.radius_m(),
            length_m: self.pan.length_m(),
            speed_rpm: self.pan.speed_rpm,
        }
    }

    /// Checks everything that can be checked before any work: the tablet
    /// count, the DEM parameters (sizes, moduli, restitution, friction, time
    /// step, fill) and every spray set-up against the pan. Errors name the
    /// key, the value and the allowed range.
    pub fn validate(&self) -> anyhow::Result<()> {
        if self.tablets.count == 0 {
            bail!("`tablets.count` = 0 is out of range: allowed 1 or more");
        }
        if self.tablets.mesh_file.is_none() && builtin_tablet(&self.tablets.shape).is_none() {
            bail!(
                "`tablets.shape` = \"{}\" is not a built-in tablet: use biconvex, flat, ellipse or star, or set `tablets.mesh_file`",
                self.tablets.shape
            );
        }
        for (k, setup) in self.spray.iter().enumerate() {
            setup
                .validate(Some(&self.pan_record()))
                .with_context(|| format!("in [[spray]] number {}", k + 1))?;
        }
        self.simulation_setup()?.validate()?;
        Ok(())
    }

    /// The DEM set-up of this config (builds the tablet and its clump).
    pub fn simulation_setup(&self) -> anyhow::Result<SimulationSetup> {
        let tablet = self.build_tablet()?;
        let template = self.clump_template()?;
        let shape = ShapeTemplate::from_tablet(
            &tablet,
            template.as_deref(),
            self.materials.tablet.density_kg_m3,
        )?;
        Ok(SimulationSetup::single_shape(
            shape,
            self.tablets.count,
            self.pan,
            self.materials,
            self.dem,
            self.seed,
        ))
    }

    /// The clump template file's spheres, when `tablets.clump_file` is set.
    pub fn clump_template(&self) -> anyhow::Result<Option<Vec<ClumpSphere>>> {
        let Some(file) = &self.tablets.clump_file else {
            return Ok(None);
        };
        let text = std::fs::read_to_string(file)
            .with_context(|| format!("`tablets.clump_file`: cannot read {}", file.display()))?;
        let source = file.display().to_string();
        Ok(Some(read_template(&text, &source)?))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn empty_config_is_the_study_default() {
        let config: StudyConfig = toml::from_str("").expect("empty config");
        assert_eq!(config, StudyConfig::default());
        assert_eq!(config.tablets.count, 1000);
        assert_eq!(config.pan.radius_mm, 35.8);
        assert_eq!(config.materials.tablet.youngs_modulus_pa, 5e9);
        assert_eq!(config.materials.tablet_pan.friction, 0.74);
    }

    #[test]
    fn sections_parse_and_unknown_keys_are_refused() {
        let text = "seed = 3\n[tablets]\nshape = \"flat\"\ncount = 500\nclump_file = \"t.ms\"\n[pan]\nradius_mm = 40.0\n[dem]\npreset = \"paper\"\n[[spray]]\nspray_angle_deg = 45\n";
        let config: StudyConfig = toml::from_str(text).expect("valid");
        assert_eq!(config.tablets.count, 500);
        assert_eq!(config.pan.length_mm, 150.0);
        assert_eq!(config.dem.preset, pancoat_dem::Preset::Paper);
        assert_eq!(config.spray.len(), 1);
        let error =
            toml::from_str::<StudyConfig>("[pan]\nradius = 3.0\n").expect_err("unknown key");
        assert!(error.to_string().contains("radius"), "{error}");
    }
}
