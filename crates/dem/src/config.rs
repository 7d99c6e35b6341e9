//! The DEM's parameters as they appear in a study config (TOML sections
//! `[pan]`, `[materials]`, `[dem]`), with the study's values as defaults
//! (Section 3.1, Table 2). Lengths in configs are in mm, converted once by
//! [`PanConfig::radius_m`] and friends.

use serde::{Deserialize, Serialize};

use crate::law::contact::TangentialCap;
use crate::law::material::{Material, PairCoefficients};

/// The pan: a horizontal drum along z. Its walls are the exact cylinder
/// with flat ends (the study's pan, the default), or a triangle mesh that
/// turns with it: built from the settings below (ends, baffles), or read
/// from `mesh_file`. Every mesh setting is left out of a written config
/// while at its default, so the hash of a config that sets none is what it
/// was before they existed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PanConfig {
    /// Inner radius, mm. Default 35.8 mm: Froude number
    /// `omega^2 R / g = 0.016` at 20 rpm, as the study. With `mesh_file`,
    /// the mesh's own (its largest distance from the axis) is used.
    pub radius_mm: f64,
    /// Inner length between the end walls, mm (the study gives none).
    /// Default 200 mm: 1000 of the study's tablets (153.8 mm^3 each) fill
    /// about a third of the cross-section at rest and stay below the
    /// study's nozzle at the centre of the drum (in 150 mm, the LIGGGHTS
    /// anchor case, they reach its plane over 2-4 % of the spray zone;
    /// docs/reproduction.md, "The cone rays and the pan's length"). With
    /// `mesh_file`, the mesh's own extent along the axis is used.
    pub length_mm: f64,
    /// Rotation speed about +z, rpm (positive lifts the bed on the +x side).
    pub speed_rpm: f64,
    /// `exact` (the analytic cylinder and flat ends) or `mesh`; default
    /// `mesh` when ends, baffles or a mesh file are set, else `exact`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub walls: Option<WallModel>,
    /// A pan mesh (`.stl`, ASCII or binary, or `.obj`) whose normals face
    /// the tablets; a relative path is taken from the config file's folder.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mesh_file: Option<std::path::PathBuf>,
    /// The unit of `mesh_file`'s coordinates.
    #[serde(skip_serializing_if = "is_default")]
    pub mesh_units: MeshUnits,
    /// The pan's axis in `mesh_file`'s frame (default +z).
    #[serde(skip_serializing_if = "is_default")]
    pub mesh_axis: MeshAxis,
    /// The middle of the pan's axis in `mesh_file`'s frame, in its units;
    /// default the centre of the mesh's bounding box.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mesh_centre: Option<[f64; 3]>,
    /// Reverse every triangle of `mesh_file` (normals that face away from
    /// the tablets).
    #[serde(skip_serializing_if = "is_default")]
    pub mesh_flip_normals: bool,
    /// A point in the tablets' space in `mesh_file`'s frame and units, for
    /// a mesh that is not one closed, consistently wound surface (open
    /// baffle shells, ends wound alike): its walls are two-sided and the
    /// tablets' space is what can be reached from here without crossing a
    /// wall. Default `mesh_centre` (the middle of the pan's axis).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mesh_inside: Option<[f64; 3]>,
    /// The ends of a built mesh: `flat`, `conical` or `dished`.
    #[serde(skip_serializing_if = "is_default")]
    pub end: EndShape,
    /// How far conical or dished ends bulge beyond the cylinder, mm.
    #[serde(skip_serializing_if = "is_default_end_depth")]
    pub end_depth_mm: f64,
    /// Straight mixing baffles of a built mesh, equally spaced (0: none).
    #[serde(skip_serializing_if = "is_default")]
    pub baffles: usize,
    /// How far each baffle reaches from the wall towards the axis, mm.
    #[serde(skip_serializing_if = "is_default_baffle_height")]
    pub baffle_height_mm: f64,
    /// Baffle thickness, mm.
    #[serde(skip_serializing_if = "is_default_baffle_thickness")]
    pub baffle_thickness_mm: f64,
    /// Baffle angle to the pan axis, degrees (0 to 60).
    #[serde(skip_serializing_if = "is_default")]
    pub baffle_angle_deg: f64,
    /// Gap between each baffle and the ends, mm.
    #[serde(skip_serializing_if = "is_default_baffle_gap")]
    pub baffle_end_gap_mm: f64,
    /// Facets around the circumference of a built mesh.
    #[serde(skip_serializing_if = "is_default_segments")]
    pub mesh_segments: usize,
}

/// How the pan's walls are modelled.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum WallModel {
    /// The analytic cylinder and flat ends (exact and fast).
    Exact,
    /// A triangle mesh (built or read from `mesh_file`).
    Mesh,
}

/// The ends of a built pan mesh.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum EndShape {
    /// Flat discs.
    #[default]
    Flat,
    /// Cones bulging outwards.
    Conical,
    /// Spherical caps bulging outwards.
    Dished,
}

/// The unit of a mesh file's coordinates.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum MeshUnits {
    /// Metres.
    M,
    /// Centimetres.
    Cm,
    /// Millimetres (the default: CAD exports).
    #[default]
    Mm,
    /// Inches.
    In,
}

impl MeshUnits {
    /// Metres per unit.
    pub fn metres(self) -> f64 {
        match self {
            MeshUnits::M => 1.0,
            MeshUnits::Cm => 1e-2,
            MeshUnits::Mm => 1e-3,
            MeshUnits::In => 0.0254,
        }
    }
}

/// The direction of a mesh file's pan axis.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MeshAxis(pub [f64; 3]);

impl Default for MeshAxis {
    fn default() -> Self {
        MeshAxis([0.0, 0.0, 1.0])
    }
}

/// The default of `end_depth_mm`.
pub const DEFAULT_END_DEPTH_MM: f64 = 15.0;
/// The default of `baffle_height_mm`.
pub const DEFAULT_BAFFLE_HEIGHT_MM: f64 = 8.0;
/// The default of `baffle_thickness_mm`.
pub const DEFAULT_BAFFLE_THICKNESS_MM: f64 = 2.0;
/// The default of `baffle_end_gap_mm`.
pub const DEFAULT_BAFFLE_END_GAP_MM: f64 = 2.0;
/// The default of `mesh_segments`.
pub const DEFAULT_MESH_SEGMENTS: usize = 128;

fn is_default<T: Default + PartialEq>(value: &T) -> bool {
    *value == T::default()
}
fn is_default_end_depth(value: &f64) -> bool {
    *value == DEFAULT_END_DEPTH_MM
}
fn is_default_baffle_height(value: &f64) -> bool {
    *value == DEFAULT_BAFFLE_HEIGHT_MM
}
fn is_default_baffle_thickness(value: &f64) -> bool {
    *value == DEFAULT_BAFFLE_THICKNESS_MM
}
fn is_default_baffle_gap(value: &f64) -> bool {
    *value == DEFAULT_BAFFLE_END_GAP_MM
}
fn is_default_segments(value: &usize) -> bool {
    *value == DEFAULT_MESH_SEGMENTS
}

impl Default for PanConfig {
    fn default() -> Self {
        PanConfig {
            radius_mm: 35.8,
            length_mm: 200.0,
            speed_rpm: 20.0,
            walls: None,
            mesh_file: None,
            mesh_units: MeshUnits::default(),
            mesh_axis: MeshAxis::default(),
            mesh_centre: None,
            mesh_flip_normals: false,
            mesh_inside: None,
            end: EndShape::Flat,
            end_depth_mm: DEFAULT_END_DEPTH_MM,
            baffles: 0,
            baffle_height_mm: DEFAULT_BAFFLE_HEIGHT_MM,
            baffle_thickness_mm: DEFAULT_BAFFLE_THICKNESS_MM,
            baffle_angle_deg: 0.0,
            baffle_end_gap_mm: DEFAULT_BAFFLE_END_GAP_MM,
            mesh_segments: DEFAULT_MESH_SEGMENTS,
        }
    }
}

impl PanConfig {
    /// Radius in m.
    pub fn radius_m(&self) -> f64 {
        self.radius_mm * 1e-3
    }
    /// Length in m.
    pub fn length_m(&self) -> f64 {
        self.length_mm * 1e-3
    }
    /// Angular speed about +z, rad/s.
    pub fn omega_rad_s(&self) -> f64 {
        self.speed_rpm * 2.0 * std::f64::consts::PI / 60.0
    }
    /// Inner volume of the exact cylinder, m^3.
    pub fn volume_m3(&self) -> f64 {
        std::f64::consts::PI * self.radius_m().powi(2) * self.length_m()
    }
    /// The wall model in force (see [`PanConfig::walls`]).
    pub fn wall_model(&self) -> WallModel {
        self.walls.unwrap_or(
            if self.mesh_file.is_some() || self.baffles > 0 || self.end != EndShape::Flat {
                WallModel::Mesh
            } else {
                WallModel::Exact
            },
        )
    }
}

/// Materials and pair coefficients (Table 2).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MaterialsConfig {
    /// The tablets' material (E 5 GPa, nu 0.3, rho 1300 kg/m^3).
    pub tablet: Material,
    /// The pan's material (steel: E 210 GPa, nu 0.3, rho 7800 kg/m^3).
    pub pan: Material,
    /// Tablet-tablet friction and restitution (0.74, 0.74).
    pub tablet_tablet: PairCoefficients,
    /// Tablet-pan friction and restitution (0.74, 0.74).
    pub tablet_pan: PairCoefficients,
}

impl MaterialsConfig {
    /// The tablet and pan materials with both Young's moduli times `scale`
    /// (shear moduli scale alike, Poisson's ratios unchanged).
    pub fn scaled(&self, scale: f64) -> (Material, Material) {
        let scaled = |m: &Material| Material {
            youngs_modulus_pa: m.youngs_modulus_pa * scale,
            ..*m
        };
        (scaled(&self.tablet), scaled(&self.pan))
    }
}

impl Default for MaterialsConfig {
    fn default() -> Self {
        MaterialsConfig {
            tablet: Material::study_tablet(),
            pan: Material::study_pan(),
            tablet_tablet: PairCoefficients::study(),
            tablet_pan: PairCoefficients::study(),
        }
    }
}

/// A named set of run parameters.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Preset {
    /// Reduced stiffness (both Young's moduli times
    /// [`Preset::QUICK_STIFFNESS_SCALE`], so the shear moduli scale alike),
    /// a matching larger time step and a short rotation: minutes on a laptop.
    #[default]
    Quick,
    /// The study: E 5 GPa, time step 1e-6 s, 60 s of rotation.
    Paper,
}

impl Preset {
    /// Every preset.
    pub const ALL: [Preset; 2] = [Preset::Quick, Preset::Paper];

    /// The preset of a name (see [`Preset::name`]).
    pub fn from_name(name: &str) -> Option<Preset> {
        Preset::ALL.into_iter().find(|p| p.name() == name)
    }

    /// The factor on both Young's moduli in the quick preset.
    pub const QUICK_STIFFNESS_SCALE: f64 = 1e-3;

    /// Factor on the Young's (and so shear) moduli.
    pub fn stiffness_scale(self) -> f64 {
        match self {
            Preset::Quick => Self::QUICK_STIFFNESS_SCALE,
            Preset::Paper => 1.0,
        }
    }
    /// Time step, s.
    pub fn time_step_s(self) -> f64 {
        match self {
            Preset::Quick => 2.5e-5,
            Preset::Paper => 1e-6,
        }
    }
    /// Rotating time, s. Quick: 12 s, long enough for the cumulative
    /// cap-to-band ratio of the default study to have settled (over the
    /// last third of the run it stays within two batch-means standard
    /// errors, at 30 and 60 degrees; docs/performance.md), as the 6 s used
    /// before was not; paper: the study's 60 s.
    pub fn duration_s(self) -> f64 {
        match self {
            Preset::Quick => 12.0,
            Preset::Paper => 60.0,
        }
    }
    /// Its name in configs and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Preset::Quick => "quick",
            Preset::Paper => "paper",
        }
    }
}

/// When the deposited bed counts as settled.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SettleConfig {
    /// Settled when the mean kinetic energy per tablet (translational plus
    /// rotational) is below `1/2 m v^2` at this speed, m/s.
    pub speed_m_s: f64,
    /// Give up settling (and go on rotating) after this long, s.
    pub max_time_s: f64,
    /// Time of deposition after each insertion batch while filling, s.
    pub batch_fall_time_s: f64,
}

impl Default for SettleConfig {
    fn default() -> Self {
        SettleConfig {
            speed_m_s: 0.005,
            max_time_s: 2.0,
            batch_fall_time_s: 0.12,
        }
    }
}

/// The default skin fraction at time steps up to [`SMALL_STEP_LIMIT_S`].
pub const SMALL_STEP_SKIN_FRACTION: f64 = 0.2;
/// The default skin fraction at longer time steps.
pub const LARGE_STEP_SKIN_FRACTION: f64 = 0.4;
/// The longest time step given the thin default skin, s.
pub const SMALL_STEP_LIMIT_S: f64 = 5e-6;
/// The default inner skin, as a share of the Verlet skin.
pub const DEFAULT_INNER_SKIN_SHARE: f64 = 0.2;

/// The default kinetic energy jump factor between two output intervals.
pub const DEFAULT_KINETIC_ENERGY_JUMP: f64 = 100.0;

/// The guards' settings (`[dem.guards]`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct GuardConfig {
    /// Largest overlap allowed, as a fraction of the smaller sphere's
    /// radius; default from the stiffness (see [`crate::run::guard::OVERLAP_LIMIT_FACTOR`]).
    pub max_overlap_ratio: Option<f64>,
    /// Largest factor by which the kinetic energy may grow between two
    /// output intervals while the pan rotates (over the larger of the last
    /// value and that of the whole bed moving with the pan's wall).
    pub kinetic_energy_jump: f64,
}

impl Default for GuardConfig {
    fn default() -> Self {
        GuardConfig {
            max_overlap_ratio: None,
            kinetic_energy_jump: DEFAULT_KINETIC_ENERGY_JUMP,
        }
    }
}

impl GuardConfig {
    /// Whether every setting is its default.
    pub fn is_default(&self) -> bool {
        *self == GuardConfig::default()
    }
}

/// Time stepping and output.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DemConfig {
    /// `quick` (default) or `paper`.
    pub preset: Preset,
    /// Time step, s; default from the preset.
    pub time_step_s: Option<f64>,
    /// Rotating time, s; default from the preset.
    pub duration_s: Option<f64>,
    /// Factor on both Young's moduli; default from the preset.
    pub stiffness_scale: Option<f64>,
    /// Time between frames, s.
    pub output_interval_s: f64,
    /// Largest allowed time step as a fraction of the Rayleigh time.
    pub max_rayleigh_fraction: f64,
    /// Verlet skin of the neighbour list, as a fraction of the largest
    /// sphere radius; default from the time step (see
    /// [`DemConfig::skin`]). Changes the speed only, never the trajectory.
    pub skin_fraction: Option<f64>,
    /// The inner skin of the overlap test, as a share of the Verlet skin:
    /// each step tests only the listed pairs within it, a list made again
    /// when a sphere may have moved half of it; 0: every listed pair. Default
    /// [`DEFAULT_INNER_SKIN_SHARE`]. Changes the speed only, never the
    /// trajectory. Left out of a written config when not set, so that the
    /// hash of a config that does not set it is what it was before it
    /// existed.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub inner_skin_share: Option<f64>,
    /// Which part of the tangential force the Coulomb limit caps:
    /// `spring` (default, LIGGGHTS 3.x as in the study) or `total` (LAMMPS
    /// `gran/hertz/history`); see [`crate::law::contact`].
    pub tangential_cap: TangentialCap,
    /// Settling criteria.
    pub settle: SettleConfig,
    /// The checks that stop a run whose bed has blown up (left out of a
    /// written config while at their defaults, so that the hash of a config
    /// that does not set them is what it was before they existed).
    #[serde(skip_serializing_if = "GuardConfig::is_default")]
    pub guards: GuardConfig,
}

impl Default for DemConfig {
    fn default() -> Self {
        DemConfig {
            preset: Preset::Quick,
            time_step_s: None,
            duration_s: None,
            stiffness_scale: None,
            output_interval_s: 0.05,
            max_rayleigh_fraction: crate::law::timestep::DEFAULT_RAYLEIGH_FRACTION,
            skin_fraction: None,
            inner_skin_share: None,
            tangential_cap: TangentialCap::default(),
            settle: SettleConfig::default(),
            guards: GuardConfig::default(),
        }
    }
}

impl DemConfig {
    /// The time step in force, s.
    pub fn time_step(&self) -> f64 {
        self.time_step_s.unwrap_or(self.preset.time_step_s())
    }
    /// The rotating time in force, s.
    pub fn duration(&self) -> f64 {
        self.duration_s.unwrap_or(self.preset.duration_s())
    }
    /// The Verlet skin in force, as a fraction of the largest sphere
    /// radius: `skin_fraction`, else [`SMALL_STEP_SKIN_FRACTION`] at time
    /// steps up to [`SMALL_STEP_LIMIT_S`] (the study's 1e-6 s: the lists
    /// live thousands of steps, a thin skin lists fewer pairs) and
    /// [`LARGE_STEP_SKIN_FRACTION`] above (the quick preset's 2.5e-5 s: the
    /// rotating bed crosses a thin skin in ~20 steps, and a thicker one
    /// saves rebuilds). Measured in docs/performance.md.
    pub fn skin(&self) -> f64 {
        self.skin_fraction
            .unwrap_or(if self.time_step() <= SMALL_STEP_LIMIT_S {
                SMALL_STEP_SKIN_FRACTION
            } else {
                LARGE_STEP_SKIN_FRACTION
            })
    }
    /// The inner skin's share of the Verlet skin in force
    /// (`inner_skin_share`, else [`DEFAULT_INNER_SKIN_SHARE`]).
    pub fn inner_skin_share(&self) -> f64 {
        self.inner_skin_share.unwrap_or(DEFAULT_INNER_SKIN_SHARE)
    }
    /// The stiffness factor in force.
    pub fn stiffness(&self) -> f64 {
        self.stiffness_scale
            .unwrap_or(self.preset.stiffness_scale())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn preset_names_are_their_config_names() {
        for preset in Preset::ALL {
            let json = serde_json::to_string(&preset).expect("serialises");
            assert_eq!(json, format!("\"{}\"", preset.name()));
            assert_eq!(Preset::from_name(preset.name()), Some(preset));
        }
        assert_eq!(Preset::from_name("fast"), None);
    }
}
