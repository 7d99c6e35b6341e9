//! The study configuration (TOML): tablets, pan, materials, DEM settings and
//! the raw spray sections for the coating stage. Every section may be left
//! out; `StudyConfig::default()` is the study's set-up with 1000 biconvex
//! tablets (Section 3.1, Table 2). A config is checked and built once, into
//! a [`crate::study::Study`].

use std::path::{Path, PathBuf};

use anyhow::Context;
use pancoat_coating::SpraySetup;
use pancoat_dem::{DemConfig, MaterialsConfig, PanConfig, Preset};
use pancoat_geometry::ShapeName;
use serde::{Deserialize, Serialize};

/// Which tablets, how many, and their clump.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TabletsConfig {
    /// Built-in shape (`biconvex`, `flat`, `ellipse`, `star`).
    pub shape: ShapeName,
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
            shape: ShapeName::Biconvex,
            mesh_file: None,
            count: 1000,
            spheres: None,
            clump_file: None,
        }
    }
}

/// The coating stage's settings (`[coating]`).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CoatingConfig {
    /// Each tablet's per-triangle thickness: `auto` (f64 while it takes at
    /// most 1 GiB, else none), `f64`, `f32` or `off` (the per-tablet RSDs
    /// are then not computed and the bed pictures not drawn;
    /// `pancoat_coating::coater::tablet_maps`).
    pub tablet_maps: pancoat_coating::TabletMaps,
}

impl CoatingConfig {
    fn is_default(&self) -> bool {
        *self == CoatingConfig::default()
    }
}

/// The grid of a design study (`[design]` in a config; every key has a
/// default, the default grid).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DesignConfig {
    /// Pan speeds, rpm.
    pub speeds_rpm: Vec<f64>,
    /// Fills, as tablet counts.
    pub tablet_counts: Vec<usize>,
    /// Tablet shapes (built-in names).
    pub shapes: Vec<ShapeName>,
    /// Friction coefficients, tablet-tablet and tablet-pan alike (empty:
    /// the config's own).
    pub frictions: Vec<f64>,
    /// The spray angles each point is coated at, degrees, increasing.
    pub spray_angles_deg: Vec<f64>,
    /// Pixels across the zone's major axis in the sweeps.
    pub pixels_across: u32,
    /// Rays per frame of each type in the sweeps.
    pub rays_per_frame: u32,
    /// Blocks of frames for the standard errors (batch means).
    pub blocks: usize,
}

impl Default for DesignConfig {
    fn default() -> Self {
        DesignConfig {
            speeds_rpm: vec![10.0, 20.0, 30.0],
            tablet_counts: vec![600, 1000],
            shapes: ShapeName::ALL.to_vec(),
            frictions: Vec::new(),
            spray_angles_deg: (0..=10).map(|k| 20.0 + 5.0 * k as f64).collect(),
            pixels_across: 400,
            rays_per_frame: 6,
            blocks: 8,
        }
    }
}

/// A whole study.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct StudyConfig {
    /// Seed of the random filling.
    pub seed: u64,
    /// Independent beds, filled from the seeds `seed`, `seed + 1`, ..., each
    /// settled, rotated and coated alike; every number is then their mean
    /// with a standard error that holds for a rerun (left out of a written
    /// config at 1, so the hash of a config without it is what it was).
    #[serde(skip_serializing_if = "is_one")]
    pub replicas: usize,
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
    /// How the coating keeps each tablet's per-triangle thickness (left
    /// out of a written config at its default, so the hash of a config
    /// without it is what it was).
    #[serde(skip_serializing_if = "CoatingConfig::is_default")]
    pub coating: CoatingConfig,
    /// The grid of `pancoat design` (left out of a written config when
    /// not given, so the hash of a config without it is what it was).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub design: Option<DesignConfig>,
}

fn is_one(value: &usize) -> bool {
    *value == 1
}

/// The most replicas a study may ask for.
pub const MAX_REPLICAS: usize = 100;

impl Default for StudyConfig {
    fn default() -> Self {
        StudyConfig {
            seed: 1,
            replicas: 1,
            tablets: TabletsConfig::default(),
            pan: PanConfig::default(),
            materials: MaterialsConfig::default(),
            dem: DemConfig::default(),
            spray: Vec::new(),
            coating: CoatingConfig::default(),
            design: None,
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
        let folder = path.parent().unwrap_or(Path::new(""));
        Self::from_toml(&text, &path.display().to_string(), folder)
    }

    /// Reads a config from TOML `text`, named `origin` in errors (a file's
    /// path); relative file paths in it are taken relative to `folder`.
    pub fn from_toml(text: &str, origin: &str, folder: &Path) -> anyhow::Result<Self> {
        let mut config: StudyConfig =
            toml::from_str(text).with_context(|| format!("invalid config {origin}"))?;
        let patterns = config.spray.iter_mut().map(|s| &mut s.pattern_file);
        for file in [
            &mut config.tablets.mesh_file,
            &mut config.tablets.clump_file,
            &mut config.pan.mesh_file,
        ]
        .into_iter()
        .chain(patterns)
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

    /// The config with the command line's overrides applied.
    pub fn with(mut self, overrides: &StudyOverrides) -> Self {
        if let Some(preset) = overrides.preset {
            self.dem.preset = preset;
        }
        if let Some(count) = overrides.tablet_count {
            self.tablets.count = count;
        }
        if let Some(duration) = overrides.duration_s {
            self.dem.duration_s = Some(duration);
        }
        if let Some(shape) = overrides.shape {
            self.tablets.shape = shape;
            self.tablets.mesh_file = None;
        }
        if let Some(seed) = overrides.seed {
            self.seed = seed;
        }
        if let Some(replicas) = overrides.replicas {
            self.replicas = replicas;
        }
        if let Some(spheres) = overrides.spheres {
            self.tablets.spheres = Some(spheres);
        }
        self
    }

    /// The config of replica `index` (0 for the first) of this study: its
    /// seed `seed + index`, one replica.
    pub fn replica(&self, index: usize) -> StudyConfig {
        StudyConfig {
            seed: self.seed.wrapping_add(index as u64),
            replicas: 1,
            ..self.clone()
        }
    }
}

/// Values that replace a config's (the flags of `pancoat run`, `simulate`,
/// `reproduce` and `design`); `None` keeps the config's value.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct StudyOverrides {
    /// `dem.preset`.
    pub preset: Option<Preset>,
    /// `tablets.count`.
    pub tablet_count: Option<usize>,
    /// `dem.duration_s`, s.
    pub duration_s: Option<f64>,
    /// `tablets.shape` (and no `tablets.mesh_file`).
    pub shape: Option<ShapeName>,
    /// `seed`.
    pub seed: Option<u64>,
    /// `replicas`.
    pub replicas: Option<usize>,
    /// `tablets.spheres`.
    pub spheres: Option<usize>,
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
        assert_eq!(config.pan.length_mm, 200.0);
        assert_eq!(config.dem.preset, pancoat_dem::Preset::Paper);
        assert_eq!(config.spray.len(), 1);
        let error =
            toml::from_str::<StudyConfig>("[pan]\nradius = 3.0\n").expect_err("unknown key");
        assert!(error.to_string().contains("radius"), "{error}");
    }
}
