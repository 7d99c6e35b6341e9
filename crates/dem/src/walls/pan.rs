//! The pan: a horizontal drum along world z, centred on the origin,
//! rotating about +z. Its walls are the exact cylinder closed by flat end
//! walls at `z = +-L/2` (each sphere keeps one tangential history per wall:
//! cylinder, low end, high end), or a triangle mesh that turns with the pan
//! ([`crate::walls::mesh_wall`]; each sphere keeps a history per contact). The
//! wall's velocity at a contact point `x` is `omega z x x` either way.

use std::sync::{Arc, OnceLock};

use glam::DVec3;
use pancoat_geometry::pan::PanMesh;
use serde::{Deserialize, Serialize};

use crate::config::{EndShape, PanConfig, WallModel};
use crate::error::DemError;
use crate::walls::mesh_wall::{MeshWall, SharedMeshWall};

/// The pan's geometry and current angular speed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Pan {
    /// Inner radius, m (of a mesh: its largest distance from the axis).
    pub radius_m: f64,
    /// Inner length, m (of a mesh: its extent along the axis).
    pub length_m: f64,
    /// Angular speed about +z now, rad/s (0 while filling).
    pub omega_rad_s: f64,
    /// Angular speed once rotating, rad/s.
    pub target_omega_rad_s: f64,
    /// How far the pan has turned since the run began, rad (the mesh
    /// wall's frame is the world's turned by this about +z).
    #[serde(default)]
    pub angle_rad: f64,
    /// The mesh wall, when the walls are a mesh.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mesh: Option<SharedMeshWall>,
}

impl Pan {
    /// The pan of a config with exact walls, at rest.
    pub fn from_config(config: &PanConfig) -> Self {
        Pan {
            radius_m: config.radius_m(),
            length_m: config.length_m(),
            omega_rad_s: 0.0,
            target_omega_rad_s: config.omega_rad_s(),
            angle_rad: 0.0,
            mesh: None,
        }
    }

    /// The pan of a config, at rest, with the wall of its mesh (`None`
    /// for exact walls; see [`PanWalls::wall`]); a pan read from a file
    /// takes its radius and length from the mesh ([`mesh_size_m`]).
    pub fn with_wall(config: &PanConfig, wall: Option<SharedMeshWall>) -> Self {
        let mut pan = Pan::from_config(config);
        if let Some(wall) = &wall {
            if config.mesh_file.is_some() {
                (pan.radius_m, pan.length_m) = mesh_size_m(&wall.0.mesh);
            }
        }
        pan.mesh = wall;
        pan
    }

    /// The mesh wall, if any.
    pub fn mesh_wall(&self) -> Option<&MeshWall> {
        self.mesh.as_ref().map(|m| &*m.0)
    }

    /// World point `x` in the mesh's frame (turned back by the pan's angle).
    pub fn to_pan_frame(&self, x: DVec3) -> DVec3 {
        self.turn().to_pan_frame(x)
    }

    /// The pan's turn now.
    pub fn turn(&self) -> Turn {
        Turn::at(self.angle_rad)
    }

    /// Velocity of the wall material at point `x`, m/s.
    pub fn wall_velocity(&self, x: DVec3) -> DVec3 {
        DVec3::new(-self.omega_rad_s * x.y, self.omega_rad_s * x.x, 0.0)
    }

    /// Whether a sphere of radius `r` at `centre` is wholly inside, with
    /// `margin_m` to spare.
    pub fn contains(&self, centre: DVec3, r: f64, margin_m: f64) -> bool {
        if let Some(mesh) = self.mesh_wall() {
            return mesh.contains(self.to_pan_frame(centre), r, margin_m);
        }
        let rho = (centre.x * centre.x + centre.y * centre.y).sqrt();
        rho + r + margin_m <= self.radius_m && centre.z.abs() + r + margin_m <= 0.5 * self.length_m
    }

    /// The smallest gap between a sphere (centre, radius) and the exact
    /// walls, m (negative when it overlaps one).
    pub fn wall_gap_m(&self, centre: DVec3, radius_m: f64) -> f64 {
        let rho = (centre.x * centre.x + centre.y * centre.y).sqrt();
        let half_length = 0.5 * self.length_m;
        (self.radius_m - rho)
            .min(half_length - centre.z)
            .min(half_length + centre.z)
            - radius_m
    }

    /// Lower and upper corners of the pan's bounding box, m.
    pub fn bounds(&self) -> (DVec3, DVec3) {
        let half = DVec3::new(self.radius_m, self.radius_m, 0.5 * self.length_m);
        (-half, half)
    }
}

/// A turn about +z by the pan's angle, as its sine and cosine.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Turn {
    /// Sine of the angle.
    pub sin: f64,
    /// Cosine of the angle.
    pub cos: f64,
}

impl Turn {
    /// The turn by `angle_rad` about +z.
    pub fn at(angle_rad: f64) -> Turn {
        let (sin, cos) = angle_rad.sin_cos();
        Turn { sin, cos }
    }

    /// World point or vector `x` in the pan's frame.
    pub fn to_pan_frame(self, x: DVec3) -> DVec3 {
        DVec3::new(
            self.cos * x.x + self.sin * x.y,
            -self.sin * x.x + self.cos * x.y,
            x.z,
        )
    }

    /// Pan-frame point or vector `v` in the world frame.
    pub fn to_world(self, v: DVec3) -> DVec3 {
        DVec3::new(
            self.cos * v.x - self.sin * v.y,
            self.sin * v.x + self.cos * v.y,
            v.z,
        )
    }
}

/// Which wall a contact is with.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Wall {
    /// The cylindrical mantle.
    Cylinder,
    /// The end wall at `z = -L/2`.
    LowEnd,
    /// The end wall at `z = +L/2`.
    HighEnd,
}

/// A sphere-wall overlap: depth and the unit normal from the wall into the
/// pan (towards the sphere's centre).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WallOverlap {
    /// Overlap, m (positive when touching).
    pub overlap_m: f64,
    /// Unit normal pointing into the pan.
    pub normal: DVec3,
}

/// The overlap of a sphere (centre, radius) with `wall`; `overlap_m <= 0`
/// means no contact.
pub fn wall_overlap(pan: &Pan, wall: Wall, centre: DVec3, radius_m: f64) -> WallOverlap {
    match wall {
        Wall::Cylinder => {
            let rho = (centre.x * centre.x + centre.y * centre.y).sqrt();
            let normal = if rho > 0.0 {
                DVec3::new(-centre.x / rho, -centre.y / rho, 0.0)
            } else {
                DVec3::Y
            };
            WallOverlap {
                overlap_m: rho + radius_m - pan.radius_m,
                normal,
            }
        }
        Wall::LowEnd => WallOverlap {
            overlap_m: radius_m - centre.z - 0.5 * pan.length_m,
            normal: DVec3::Z,
        },
        Wall::HighEnd => WallOverlap {
            overlap_m: centre.z + radius_m - 0.5 * pan.length_m,
            normal: DVec3::NEG_Z,
        },
    }
}

/// The radius and length of a pan read from a file, m: its vertices'
/// largest distance from the axis, and twice their largest distance from
/// the mid-plane (the pan is centred on the origin).
pub fn mesh_size_m(mesh: &PanMesh) -> (f64, f64) {
    let (rho, low, high) = mesh.envelope();
    (rho, 2.0 * low.abs().max(high.abs()))
}

/// The drum a config builds: its radius, length, ends and baffles.
pub fn pan_shape(config: &PanConfig) -> pancoat_geometry::pan::PanShape {
    use pancoat_geometry::pan::{Baffles, PanEnd, PanShape};
    let depth_m = config.end_depth_mm * 1e-3;
    PanShape {
        radius_m: config.radius_m(),
        length_m: config.length_m(),
        end: match config.end {
            EndShape::Flat => PanEnd::Flat,
            EndShape::Conical => PanEnd::Conical { depth_m },
            EndShape::Dished => PanEnd::Dished { depth_m },
        },
        baffles: (config.baffles > 0).then_some(Baffles {
            count: config.baffles,
            height_m: config.baffle_height_mm * 1e-3,
            thickness_m: config.baffle_thickness_mm * 1e-3,
            angle_deg: config.baffle_angle_deg,
            end_gap_m: config.baffle_end_gap_mm * 1e-3,
        }),
    }
}

/// The pan mesh of a config in pancoat's frame (metres, axis +z, centre at
/// the origin, normals towards the tablets), checked: read from
/// `mesh_file`, or built from the radius, length, ends and baffles; `None`
/// for exact walls. Errors name the key and the fix.
pub fn pan_mesh(config: &PanConfig) -> Result<Option<PanMesh>, DemError> {
    use pancoat_geometry::pan::PanPlacement;
    if config.wall_model() == WallModel::Exact {
        if config.baffles > 0 || config.end != EndShape::Flat || config.mesh_file.is_some() {
            return Err(DemError::InvalidPanWalls {
                reason: "`pan.walls = \"exact\"` is the plain cylinder; baffles, shaped ends and `mesh_file` need `walls = \"mesh\"` (or leave `walls` out)".into(),
            });
        }
        return Ok(None);
    }
    if let Some(path) = &config.mesh_file {
        let unit = config.mesh_units.metres();
        let [x, y, z] = config.mesh_axis.0;
        let options = pancoat_geometry::io::PanImport {
            metres_per_unit: unit,
            placement: PanPlacement {
                axis: DVec3::new(x, y, z),
                centre_m: config.mesh_centre.map(|c| DVec3::from_array(c) * unit),
            },
            flip_normals: config.mesh_flip_normals,
            inside_m: config.mesh_inside.map(|p| DVec3::from_array(p) * unit),
        };
        return pancoat_geometry::io::import_pan_mesh(path, options)
            .map(Some)
            .map_err(|problem| DemError::PanMesh { problem });
    }
    let shape = pan_shape(config);
    let mesh = shape
        .mesh(config.mesh_segments)
        .map_err(|problem| DemError::PanMesh { problem })?;
    mesh.check("the built pan")
        .map_err(|problem| DemError::PanMesh { problem })?;
    Ok(Some(mesh))
}

/// A set-up's pan walls, read or built once and then shared: the mesh of
/// its pan config ([`pan_mesh`]) and that mesh's wall in a grid for the
/// set-up's largest sphere ([`MeshWall`]). Each is kept with what it was
/// made from and made again when asked for another config or radius, so a
/// set-up changed after a first use never sees a stale wall. A cache, not
/// part of a set-up's value: any two compare equal.
#[derive(Clone, Default)]
pub struct PanWalls {
    mesh: OnceLock<(PanConfig, Option<Arc<PanMesh>>)>,
    wall: OnceLock<(PanConfig, f64, Option<SharedMeshWall>)>,
}

impl PanWalls {
    /// The mesh of `config` (`None` for exact walls), read or built on the
    /// first call; errors name the key and the fix ([`pan_mesh`]).
    pub fn mesh(&self, config: &PanConfig) -> Result<Option<Arc<PanMesh>>, DemError> {
        if let Some((made_from, mesh)) = self.mesh.get() {
            if made_from == config {
                return Ok(mesh.clone());
            }
        }
        let mesh = pan_mesh(config)?.map(Arc::new);
        let _ = self.mesh.set((config.clone(), mesh.clone()));
        Ok(mesh)
    }

    /// The wall of `config`'s mesh for spheres up to `max_radius_m`
    /// (`None` for exact walls), put in its grid on the first call.
    pub fn wall(
        &self,
        config: &PanConfig,
        max_radius_m: f64,
    ) -> Result<Option<SharedMeshWall>, DemError> {
        if let Some((made_from, radius_m, wall)) = self.wall.get() {
            if made_from == config && *radius_m == max_radius_m {
                return Ok(wall.clone());
            }
        }
        let wall = match self.mesh(config)? {
            Some(mesh) => Some(SharedMeshWall(Arc::new(MeshWall::new(mesh, max_radius_m)?))),
            None => None,
        };
        let _ = self.wall.set((config.clone(), max_radius_m, wall.clone()));
        Ok(wall)
    }
}

impl PartialEq for PanWalls {
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

impl std::fmt::Debug for PanWalls {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("PanWalls")
            .field("mesh_made", &self.mesh.get().is_some())
            .field("wall_made", &self.wall.get().is_some())
            .finish()
    }
}
