//! The spray set-up: nozzle, direction, elliptic zone and flux (Section 3.2,
//! Table 2), as written in configs (mm, deg) and as used inside (m, unit vectors).

use glam::DVec3;
use pancoat_trajectory::PanRecord;
use serde::{Deserialize, Serialize};

use crate::spray::zone::ZoneGrid;
use crate::CoatingError;

/// The study's two spray angles, degrees below the horizontal (Table 2, Section
/// 3.1: 30 and 60 degrees): the set-ups a study, `pancoat coat`
/// and the Python package's `coat` use when none are given.
pub const STUDY_SPRAY_ANGLES_DEG: [f64; 2] = [30.0, 60.0];

/// Which side of the pan the spray points to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum SpraySide {
    /// Towards +x, where the wall (rotating about +z) carries the bed up
    /// (the study's Fig. 2).
    #[default]
    Rising,
    /// Towards -x, the falling side of the bed.
    Falling,
}

impl SpraySide {
    /// Both sides.
    pub const ALL: [SpraySide; 2] = [SpraySide::Rising, SpraySide::Falling];

    /// Its name in configs and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            SpraySide::Rising => "rising",
            SpraySide::Falling => "falling",
        }
    }

    /// The side of a name (see [`SpraySide::name`]).
    pub fn from_name(name: &str) -> Option<SpraySide> {
        SpraySide::ALL.into_iter().find(|s| s.name() == name)
    }
}

/// How the zone's major axis lies.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum ZoneAxis {
    /// Major axis along the pan axis (z), the study's Fig. 2.
    #[default]
    PanAxis,
    /// Major axis in the pan's cross-section plane.
    CrossSection,
}

/// How a gun's spray is spread over its zone.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum SprayPattern {
    /// The same flux everywhere in the ellipse (the study's).
    #[default]
    Uniform,
    /// An elliptic Gaussian about the zone's centre, cut at the ellipse,
    /// with standard deviations `pattern_sigma_major_mm` and
    /// `pattern_sigma_minor_mm`, scaled so that the gun sprays what a
    /// uniform gun of the same zone and rate per pixel sprays.
    Gaussian,
    /// A measured pattern: the relative flux on a grid over the zone's
    /// bounding box, read from `pattern_file` (see
    /// [`crate::spray::pattern::read_pattern_csv`]), cut at the ellipse and scaled
    /// as the Gaussian.
    Measured,
}

/// The two kinds of rays of the study's Fig. 4 that the ray sampler casts:
/// parallel to the spray direction through the zone (the elliptic
/// cylinder), or from the nozzle through the zone placed on the bed (the
/// elliptic cone). Each is cast in the view of its [`Projection`], the
/// image method's counterpart.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RayKind {
    /// Parallel to the spray axis (elliptic cylinder).
    Cylinder,
    /// From the nozzle (elliptic cone).
    Cone,
}

impl RayKind {
    /// Both kinds, cylinder first (the order of every per-kind array).
    pub const ALL: [RayKind; 2] = [RayKind::Cylinder, RayKind::Cone];

    /// The projection whose view the rays follow: orthographic for the
    /// cylinder, perspective for the cone.
    pub fn projection(self) -> Projection {
        match self {
            RayKind::Cylinder => Projection::Orthographic,
            RayKind::Cone => Projection::Perspective,
        }
    }

    /// The kind's name: `cylinder` or `cone`.
    pub fn name(self) -> &'static str {
        match self {
            RayKind::Cylinder => "cylinder",
            RayKind::Cone => "cone",
        }
    }
}

/// How the image method projects the bed onto the spray zone (Section 3.2,
/// Fig. 4): orthographically along the spray direction (the elliptic
/// cylinder, the study's) or in perspective from the nozzle (the elliptic
/// cone). Written `orthographic` or `perspective` in configs and in
/// `coating.json`; the ray names `cylinder` and `cone` are read as the same
/// two.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Projection {
    /// Parallel to the spray axis: the study's image method.
    #[default]
    #[serde(alias = "cylinder")]
    Orthographic,
    /// From the nozzle.
    #[serde(alias = "cone")]
    Perspective,
}

/// One spray set-up, in config units. Every default is the study's.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SpraySetup {
    /// Nozzle position in the world frame, mm. Default the origin: on the pan
    /// axis at mid-length ("the nozzle at the centre of the drum", Section 3.3).
    pub nozzle_mm: [f64; 3],
    /// Spray angle theta below the horizontal in the pan's cross-section
    /// plane, degrees (Fig. 2; Table 2 uses 30 and 60). Default 30.
    pub spray_angle_deg: f64,
    /// The side the spray points to. Default the rising side (+x).
    pub side: SpraySide,
    /// Length of the elliptic zone's major axis, mm. Default 40 (Section 3.2).
    pub zone_major_mm: f64,
    /// Length of the elliptic zone's minor axis, mm. Default 20 (Section 3.2).
    pub zone_minor_mm: f64,
    /// Orientation of the zone's major axis. Default along the pan axis.
    pub zone_major_axis: ZoneAxis,
    /// Pixels across the zone's major axis. Default 800, which gives about
    /// 251,000 pixels in the 40 x 20 mm ellipse (Fig. 3).
    pub pixels_across: u32,
    /// Spray volume rate per pixel V_p, m^3/s. Default 1e-13 (Table 2).
    pub volume_rate_per_pixel_m3_s: f64,
    /// Random rays per frame of each type (cylinder and cone). Default 6
    /// (Section 3.3).
    pub rays_per_frame: u32,
    /// Seed of the ray sampler. Default 0.
    pub seed: u64,
    /// The image method's projection: orthographic (the elliptic cylinder,
    /// the study's; the default) or perspective (the cone).
    pub image_projection: Projection,
    /// Distance from the nozzle to the bed along the spray axis, mm, where the
    /// cone's ellipse is placed. Default none: found per frame as the first
    /// tablet hit by the spray axis (see [`crate::rays::bed`]).
    pub bed_distance_mm: Option<f64>,
    /// Tablets whose bounding sphere comes this close to the nozzle, mm, are
    /// counted as burying it (see [`crate::spray::clearance`]). Default 0: only
    /// tablets that contain the nozzle.
    pub nozzle_clearance_mm: f64,
    /// The gun's distance from the bed, mm: each frame the gun stands this
    /// far before the bed along its spray axis (the bed found along the axis
    /// from `nozzle_mm`, as for `bed_distance_mm`), but never further back
    /// than `nozzle_mm` (its mounting point). Default none: the gun stays at
    /// `nozzle_mm`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub gun_to_bed_mm: Option<f64>,
    /// Guns in a row along the pan axis, `gun_spacing_mm` apart and centred
    /// on `nozzle_mm`, each with this zone, angle, pattern and rate; their
    /// deposits add up where zones overlap. Default 1 (the study's).
    #[serde(skip_serializing_if = "is_one_gun")]
    pub guns: u32,
    /// Distance between neighbouring guns along the pan axis, mm.
    #[serde(skip_serializing_if = "is_default_spacing")]
    pub gun_spacing_mm: f64,
    /// The flux over each gun's zone. Default uniform (the study's).
    #[serde(skip_serializing_if = "is_uniform")]
    pub pattern: SprayPattern,
    /// The grid of a measured pattern (CSV; relative to the config's
    /// folder).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub pattern_file: Option<std::path::PathBuf>,
    /// Standard deviation of a Gaussian pattern along the zone's major
    /// axis, mm; default a quarter of `zone_major_mm`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub pattern_sigma_major_mm: Option<f64>,
    /// Standard deviation of a Gaussian pattern along the zone's minor
    /// axis, mm; default a quarter of `zone_minor_mm`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub pattern_sigma_minor_mm: Option<f64>,
}

/// The default distance between guns, mm.
pub const DEFAULT_GUN_SPACING_MM: f64 = 50.0;

fn is_one_gun(guns: &u32) -> bool {
    *guns == 1
}
fn is_default_spacing(spacing: &f64) -> bool {
    *spacing == DEFAULT_GUN_SPACING_MM
}
fn is_uniform(pattern: &SprayPattern) -> bool {
    *pattern == SprayPattern::Uniform
}

impl Default for SpraySetup {
    fn default() -> Self {
        SpraySetup {
            nozzle_mm: [0.0; 3],
            spray_angle_deg: 30.0,
            side: SpraySide::Rising,
            zone_major_mm: 40.0,
            zone_minor_mm: 20.0,
            zone_major_axis: ZoneAxis::PanAxis,
            pixels_across: 800,
            volume_rate_per_pixel_m3_s: 1e-13,
            rays_per_frame: 6,
            seed: 0,
            image_projection: Projection::Orthographic,
            bed_distance_mm: None,
            nozzle_clearance_mm: 0.0,
            gun_to_bed_mm: None,
            guns: 1,
            gun_spacing_mm: DEFAULT_GUN_SPACING_MM,
            pattern: SprayPattern::Uniform,
            pattern_file: None,
            pattern_sigma_major_mm: None,
            pattern_sigma_minor_mm: None,
        }
    }
}

/// A spray set-up in SI units with its frame: unit spray direction `d`, zone
/// axes `u` (major) and `v` (minor) with `u x v = -d`, so a face wound
/// counter-clockwise seen from outside and facing the nozzle appears
/// counter-clockwise in the (u, v) image.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SprayGeometry {
    /// Nozzle position, m.
    pub nozzle_m: DVec3,
    /// Unit spray direction.
    pub direction: DVec3,
    /// Unit major axis of the zone.
    pub major_axis: DVec3,
    /// Unit minor axis of the zone.
    pub minor_axis: DVec3,
    /// Semi-major axis a, m.
    pub semi_major_m: f64,
    /// Semi-minor axis b, m.
    pub semi_minor_m: f64,
    /// Fixed bed distance, m, if given.
    pub bed_distance_m: Option<f64>,
}

/// The unit spray direction at angle `theta_deg` below the horizontal in the
/// x-y plane: (cos t, -sin t, 0) on the rising side, (-cos t, -sin t, 0) on
/// the falling side (Fig. 2's OA).
pub fn spray_direction(theta_deg: f64, side: SpraySide) -> DVec3 {
    let theta = theta_deg.to_radians();
    let sign = match side {
        SpraySide::Rising => 1.0,
        SpraySide::Falling => -1.0,
    };
    DVec3::new(sign * theta.cos(), -theta.sin(), 0.0)
}

impl SpraySetup {
    /// A default set-up at spray angle `theta_deg`.
    pub fn at_angle(theta_deg: f64) -> Self {
        SpraySetup {
            spray_angle_deg: theta_deg,
            ..SpraySetup::default()
        }
    }

    /// A short label for messages: the spray angle and side.
    pub fn label(&self) -> String {
        format!("(theta {} deg, {:?} side)", self.spray_angle_deg, self.side)
    }

    fn invalid(&self, key: &'static str, value: String, problem: String) -> CoatingError {
        CoatingError::InvalidSetup {
            setup: self.label(),
            key,
            value,
            problem,
        }
    }

    /// The set-up in SI units with its orthonormal frame.
    pub fn geometry(&self) -> SprayGeometry {
        let direction = spray_direction(self.spray_angle_deg, self.side);
        let major_axis = match self.zone_major_axis {
            ZoneAxis::PanAxis => DVec3::Z,
            ZoneAxis::CrossSection => DVec3::Z.cross(direction).normalize(),
        };
        SprayGeometry {
            nozzle_m: DVec3::from_array(self.nozzle_mm) * 1e-3,
            direction,
            major_axis,
            minor_axis: major_axis.cross(direction),
            semi_major_m: 0.5e-3 * self.zone_major_mm,
            semi_minor_m: 0.5e-3 * self.zone_minor_mm,
            bed_distance_m: self.bed_distance_mm.map(|mm| mm * 1e-3),
        }
    }

    /// Each gun's set-up in SI units: the set-up's geometry with the nozzle
    /// moved along the pan axis (see [`SpraySetup::guns`]).
    pub fn gun_geometries(&self) -> Vec<SprayGeometry> {
        let first = self.geometry();
        let count = self.guns.max(1);
        (0..count)
            .map(|k| {
                let offset = (k as f64 - 0.5 * (count - 1) as f64) * self.gun_spacing_mm * 1e-3;
                SprayGeometry {
                    nozzle_m: first.nozzle_m + DVec3::Z * offset,
                    ..first
                }
            })
            .collect()
    }

    /// The weight of every pixel of `grid` under the set-up's pattern
    /// (`None` for a uniform one); see [`ZoneGrid::gaussian_weights`] and
    /// [`crate::spray::pattern`].
    pub fn pattern_weights(
        &self,
        grid: &crate::ZoneGrid,
    ) -> Result<Option<Vec<f64>>, CoatingError> {
        match self.pattern {
            SprayPattern::Uniform => Ok(None),
            SprayPattern::Gaussian => {
                let (major, minor) = self.pattern_sigmas_m();
                Ok(Some(grid.gaussian_weights(major, minor)))
            }
            SprayPattern::Measured => {
                let Some(path) = &self.pattern_file else {
                    return Err(self.invalid(
                        "pattern_file",
                        "none".into(),
                        "a measured pattern needs its grid: set `pattern_file` to a CSV file"
                            .into(),
                    ));
                };
                let pattern = crate::spray::pattern::read_pattern_csv(path)?;
                Ok(Some(pattern.weights(grid)))
            }
        }
    }

    /// The standard deviations of a Gaussian pattern, m (major, minor).
    pub fn pattern_sigmas_m(&self) -> (f64, f64) {
        (
            self.pattern_sigma_major_mm
                .unwrap_or(0.25 * self.zone_major_mm)
                * 1e-3,
            self.pattern_sigma_minor_mm
                .unwrap_or(0.25 * self.zone_minor_mm)
                * 1e-3,
        )
    }

    /// Pixels across the minor axis: `pixels_across` scaled by minor/major.
    pub fn pixels_down(&self) -> u32 {
        let ratio = self.zone_minor_mm / self.zone_major_mm;
        ((self.pixels_across as f64 * ratio).round() as u32).max(1)
    }

    /// The pixel grid of the zone (Eq. 1's n_p pixels of area A_p):
    /// `pixels_across` by [`SpraySetup::pixels_down`] over the ellipse's axes.
    pub fn zone_grid(&self) -> ZoneGrid {
        let geometry = self.geometry();
        ZoneGrid::new(
            geometry.semi_major_m,
            geometry.semi_minor_m,
            self.pixels_across,
            self.pixels_down(),
        )
    }

    /// Checks every key, and with a pan that the nozzle is inside it and the
    /// zone, where the spray starts at the nozzle plane, lies inside it too.
    pub fn validate(&self, pan: Option<&PanRecord>) -> Result<(), CoatingError> {
        self.validate_numbers()?;
        if let Some(pan) = pan {
            self.validate_in_pan(pan, None)?;
        }
        Ok(())
    }

    /// [`SpraySetup::validate`] in a pan whose walls inside its cylinder
    /// (`pan`) turn with it: the nozzle must also stay clear of `walls`
    /// (a mesh pan's baffles) as the pan turns.
    pub fn validate_in_walls(
        &self,
        pan: &PanRecord,
        walls: &dyn TurningWalls,
    ) -> Result<(), CoatingError> {
        self.validate_numbers()?;
        self.validate_in_pan(pan, Some(walls))
    }

    fn validate_numbers(&self) -> Result<(), CoatingError> {
        let finite_positive = |key, value: f64, what: &str| {
            if value.is_finite() && value > 0.0 {
                Ok(())
            } else {
                Err(self.invalid(
                    key,
                    value.to_string(),
                    format!("{what} must be finite and above 0"),
                ))
            }
        };
        if !(self.spray_angle_deg.is_finite() && (0.0..=90.0).contains(&self.spray_angle_deg)) {
            return Err(self.invalid(
                "spray_angle_deg",
                self.spray_angle_deg.to_string(),
                "the angle below the horizontal must lie in 0..=90 degrees (use `side` for the other direction)".into(),
            ));
        }
        if self.nozzle_mm.iter().any(|c| !c.is_finite()) {
            return Err(self.invalid(
                "nozzle_mm",
                format!("{:?}", self.nozzle_mm),
                "coordinates must be finite".into(),
            ));
        }
        finite_positive("zone_major_mm", self.zone_major_mm, "the zone's major axis")?;
        finite_positive("zone_minor_mm", self.zone_minor_mm, "the zone's minor axis")?;
        if self.zone_minor_mm > self.zone_major_mm {
            return Err(self.invalid(
                "zone_minor_mm",
                self.zone_minor_mm.to_string(),
                format!("the minor axis exceeds the major axis ({} mm); swap them or set `zone_major_axis`", self.zone_major_mm),
            ));
        }
        if self.pixels_across == 0 || self.pixels_across > 20_000 {
            return Err(self.invalid(
                "pixels_across",
                self.pixels_across.to_string(),
                "need 1 to 20000 pixels across the zone (the study: 800)".into(),
            ));
        }
        finite_positive(
            "volume_rate_per_pixel_m3_s",
            self.volume_rate_per_pixel_m3_s,
            "the spray rate per pixel",
        )?;
        if self.rays_per_frame > 10_000_000 {
            return Err(self.invalid(
                "rays_per_frame",
                self.rays_per_frame.to_string(),
                "at most 10,000,000 rays per frame".into(),
            ));
        }
        if let Some(distance) = self.bed_distance_mm {
            finite_positive("bed_distance_mm", distance, "the bed distance")?;
        }
        if !(self.nozzle_clearance_mm.is_finite() && self.nozzle_clearance_mm >= 0.0) {
            return Err(self.invalid(
                "nozzle_clearance_mm",
                self.nozzle_clearance_mm.to_string(),
                "the clearance must be finite and 0 or more".into(),
            ));
        }
        if let Some(distance) = self.gun_to_bed_mm {
            finite_positive("gun_to_bed_mm", distance, "the gun's distance from the bed")?;
        }
        if self.guns == 0 || self.guns > 64 {
            return Err(self.invalid("guns", self.guns.to_string(), "need 1 to 64 guns".into()));
        }
        if self.guns > 1 {
            finite_positive("gun_spacing_mm", self.gun_spacing_mm, "the guns' spacing")?;
        }
        match (self.pattern, &self.pattern_file) {
            (SprayPattern::Measured, None) => {
                return Err(self.invalid(
                    "pattern_file",
                    "none".into(),
                    "a measured pattern needs its grid: set `pattern_file` to a CSV file".into(),
                ))
            }
            (SprayPattern::Measured, Some(path)) => {
                crate::spray::pattern::read_pattern_csv(path)?;
            }
            _ => {}
        }
        if let Some(sigma) = self.pattern_sigma_major_mm {
            finite_positive("pattern_sigma_major_mm", sigma, "the pattern's width")?;
        }
        if let Some(sigma) = self.pattern_sigma_minor_mm {
            finite_positive("pattern_sigma_minor_mm", sigma, "the pattern's width")?;
        }
        Ok(())
    }

    fn validate_in_pan(
        &self,
        pan: &PanRecord,
        walls: Option<&dyn TurningWalls>,
    ) -> Result<(), CoatingError> {
        for geometry in self.gun_geometries() {
            self.validate_gun_in_pan(&geometry, pan, walls)?;
        }
        Ok(())
    }

    fn validate_gun_in_pan(
        &self,
        geometry: &SprayGeometry,
        pan: &PanRecord,
        walls: Option<&dyn TurningWalls>,
    ) -> Result<(), CoatingError> {
        let nozzle = geometry.nozzle_m;
        let which_gun = if self.guns > 1 {
            format!(
                " of the gun at z = {:.1} mm (`guns`, `gun_spacing_mm`)",
                nozzle.z * 1e3
            )
        } else {
            String::new()
        };
        if !inside_pan(nozzle, pan) {
            return Err(self.invalid(
                "nozzle_mm",
                format!("{:?}", self.nozzle_mm),
                format!(
                    "the nozzle{which_gun} is outside the pan (radius {} mm, length {} mm, centred on the origin, axis z)",
                    pan.radius_m * 1e3,
                    pan.length_m * 1e3
                ),
            ));
        }
        let rho_m = nozzle.truncate().length();
        if walls.is_some_and(|walls| !walls.ring_is_clear(rho_m, nozzle.z)) {
            return Err(self.invalid(
                "nozzle_mm",
                format!("{:?}", self.nozzle_mm),
                format!(
                    "the nozzle{which_gun}, {:.1} mm from the axis at z = {:.1} mm, is in the path of the pan's walls or baffles as the pan turns; move it towards the axis",
                    rho_m * 1e3,
                    nozzle.z * 1e3
                ),
            ));
        }
        for (su, sv) in [(1.0, 0.0), (-1.0, 0.0), (0.0, 1.0), (0.0, -1.0)] {
            let corner = nozzle
                + su * geometry.semi_major_m * geometry.major_axis
                + sv * geometry.semi_minor_m * geometry.minor_axis;
            if !inside_pan(corner, pan) {
                return Err(self.invalid(
                    if su != 0.0 { "zone_major_mm" } else { "zone_minor_mm" },
                    format!("{} x {}", self.zone_major_mm, self.zone_minor_mm),
                    format!(
                        "the zone{which_gun} misses the pan: its edge at the nozzle plane, {:.1?} mm, lies outside the pan (radius {} mm, length {} mm); shrink the zone or move the nozzle",
                        (corner * 1e3).to_array(),
                        pan.radius_m * 1e3,
                        pan.length_m * 1e3
                    ),
                ));
            }
        }
        Ok(())
    }
}

/// Walls inside a pan's cylinder that turn with it (a mesh pan's drum and
/// baffles), which a nozzle must stay clear of whatever the pan's angle.
pub trait TurningWalls {
    /// Whether the circle of radius `rho_m` about the pan's axis at
    /// height `z_m` (m) stays inside the walls however far the pan turns.
    fn ring_is_clear(&self, rho_m: f64, z_m: f64) -> bool;
}

/// Whether `point` (m) lies strictly inside the pan's cylinder.
pub fn inside_pan(point: DVec3, pan: &PanRecord) -> bool {
    point.x.hypot(point.y) < pan.radius_m && point.z.abs() < 0.5 * pan.length_m
}

/// Distance along the ray from `origin` (inside the pan) in unit direction
/// `direction` to the pan's cylindrical wall, m, or `None` if the ray runs
/// parallel to the axis.
pub fn distance_to_pan_wall(origin: DVec3, direction: DVec3, pan: &PanRecord) -> Option<f64> {
    let (ox, oy, dx, dy) = (origin.x, origin.y, direction.x, direction.y);
    let a = dx * dx + dy * dy;
    if a < 1e-15 {
        return None;
    }
    let b = ox * dx + oy * dy;
    let c = ox * ox + oy * oy - pan.radius_m * pan.radius_m;
    let disc = b * b - a * c;
    if disc < 0.0 {
        return None;
    }
    let t = (-b + disc.sqrt()) / a;
    (t > 0.0).then_some(t)
}

#[cfg(test)]
mod names {
    use super::*;

    #[test]
    fn sides_and_ray_kinds_read_and_write_their_config_names() {
        for side in SpraySide::ALL {
            let json = serde_json::to_string(&side).expect("serialises");
            assert_eq!(json, format!("\"{}\"", side.name()));
            assert_eq!(SpraySide::from_name(side.name()), Some(side));
        }
        // The image method's projection keeps its written names; the ray
        // names are read too.
        let written = [Projection::Orthographic, Projection::Perspective]
            .map(|k| serde_json::to_string(&k).expect("serialises"));
        assert_eq!(written, ["\"orthographic\"", "\"perspective\""]);
        for (text, projection) in [
            ("\"cylinder\"", Projection::Orthographic),
            ("\"cone\"", Projection::Perspective),
            ("\"perspective\"", Projection::Perspective),
            ("\"orthographic\"", Projection::Orthographic),
        ] {
            let read = serde_json::from_str::<Projection>(text).expect("reads");
            assert_eq!(read, projection);
        }
        assert_eq!(RayKind::Cone.projection(), Projection::Perspective);
        assert_eq!(RayKind::Cylinder.projection(), Projection::Orthographic);
    }
}
