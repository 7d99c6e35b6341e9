//! The engine's state as struct-of-arrays: spheres and the rigid tablets
//! (clumps) that own them. All in SI units, world frame.

use glam::{DQuat, DVec3};
use pancoat_geometry::{ClumpSphere, Pose, Tablet};
use serde::{Deserialize, Serialize};

use crate::error::DemError;
use crate::law::rigid;

/// One tablet shape as the DEM sees it: mass and principal inertia of the
/// true shape, and the clump's spheres in the principal frame.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ShapeTemplate {
    /// The shape's name.
    pub name: String,
    /// Mass, kg.
    pub mass_kg: f64,
    /// Principal moments of inertia about the centre of mass, kg m^2.
    pub principal_moments: DVec3,
    /// Rotation from the principal frame to the mesh frame.
    pub principal_to_mesh: DQuat,
    /// The centre of mass in the mesh frame, m.
    pub centroid_mesh_m: DVec3,
    /// Sphere centres in the principal frame (centre of mass at the
    /// origin), m.
    pub sphere_offsets: Vec<DVec3>,
    /// Sphere radii, m.
    pub sphere_radii: Vec<f64>,
    /// Radius of the smallest sphere about the centre of mass holding every
    /// clump sphere, m.
    pub bounding_radius_m: f64,
}

impl ShapeTemplate {
    /// Mass and inertia from the tablet's true shape (`tablet.mass`), spheres
    /// from `spheres` (e.g. a LIGGGHTS template read by
    /// `pancoat_geometry::clump::read_template`) or else from `tablet.clump`.
    /// Sphere centres are taken in the mesh frame.
    /// Mass and inertia are scaled to `density_kg_m3` when it differs from
    /// the tablet's own density.
    pub fn from_tablet(
        tablet: &Tablet,
        spheres: Option<&[ClumpSphere]>,
        density_kg_m3: f64,
    ) -> Result<Self, DemError> {
        check_positive("materials.tablet.density_kg_m3", density_kg_m3)?;
        let spheres = spheres.unwrap_or(&tablet.clump.spheres);
        let mass = &tablet.mass;
        let scale = density_kg_m3 / tablet.density_kg_m3;
        Self::new(
            &tablet.name,
            mass.mass_kg * scale,
            mass.principal_moments * scale,
            mass.principal_axes,
            mass.centroid,
            spheres,
        )
    }

    /// A template from explicit mass properties; `spheres` and `centroid_m`
    /// are in the mesh frame, `principal_to_mesh` maps principal axes to it.
    pub fn new(
        name: &str,
        mass_kg: f64,
        principal_moments: DVec3,
        principal_to_mesh: DQuat,
        centroid_m: DVec3,
        spheres: &[ClumpSphere],
    ) -> Result<Self, DemError> {
        if spheres.is_empty() {
            return Err(DemError::NoClumpSpheres {
                tablet: name.to_string(),
            });
        }
        check_positive(&format!("{name}: mass_kg"), mass_kg)?;
        for k in 0..3 {
            check_positive(
                &format!("{name}: principal moment {k}"),
                principal_moments[k],
            )?;
        }
        let mesh_to_principal = principal_to_mesh.inverse();
        let sphere_offsets: Vec<DVec3> = spheres
            .iter()
            .map(|s| mesh_to_principal * (s.centre - centroid_m))
            .collect();
        let sphere_radii: Vec<f64> = spheres.iter().map(|s| s.radius).collect();
        for (k, &r) in sphere_radii.iter().enumerate() {
            check_positive(&format!("{name}: radius of clump sphere {k}"), r)?;
        }
        let bounding_radius_m = sphere_offsets
            .iter()
            .zip(&sphere_radii)
            .map(|(o, r)| o.length() + r)
            .fold(0.0, f64::max);
        Ok(ShapeTemplate {
            name: name.to_string(),
            mass_kg,
            principal_moments,
            principal_to_mesh,
            centroid_mesh_m: centroid_m,
            sphere_offsets,
            sphere_radii,
            bounding_radius_m,
        })
    }

    /// A solid sphere of radius `radius_m` and density `density_kg_m3`
    /// (inertia `2/5 m r^2`), e.g. for the impact benchmarks.
    pub fn sphere(radius_m: f64, density_kg_m3: f64) -> Result<Self, DemError> {
        let mass = density_kg_m3 * 4.0 / 3.0 * std::f64::consts::PI * radius_m.powi(3);
        let moment = 0.4 * mass * radius_m * radius_m;
        let sphere = ClumpSphere {
            centre: DVec3::ZERO,
            radius: radius_m,
        };
        Self::new(
            "sphere",
            mass,
            DVec3::splat(moment),
            DQuat::IDENTITY,
            DVec3::ZERO,
            &[sphere],
        )
    }

    /// Smallest sphere radius, m.
    pub fn min_radius_m(&self) -> f64 {
        self.sphere_radii
            .iter()
            .copied()
            .fold(f64::INFINITY, f64::min)
    }

    /// Largest sphere radius, m.
    pub fn max_radius_m(&self) -> f64 {
        self.sphere_radii.iter().copied().fold(0.0, f64::max)
    }
}

/// The largest sphere radius of all of `shapes`, m (0 for none).
pub fn max_sphere_radius_m(shapes: &[ShapeTemplate]) -> f64 {
    shapes
        .iter()
        .map(ShapeTemplate::max_radius_m)
        .fold(0.0, f64::max)
}

fn check_positive(key: &str, value: f64) -> Result<(), DemError> {
    if value > 0.0 && value.is_finite() {
        Ok(())
    } else {
        Err(DemError::InvalidParameter {
            key: key.to_string(),
            value,
            allowed: "a finite value above 0".into(),
        })
    }
}

/// The spheres of all tablets, tablet by tablet (a tablet's spheres are
/// contiguous).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Spheres {
    /// Centre, m.
    pub position: Vec<DVec3>,
    /// Radius, m.
    pub radius: Vec<f64>,
    /// Material index (0: tablet).
    pub material: Vec<u8>,
    /// Index of the owning tablet.
    pub owner: Vec<u32>,
    /// Centre in the owner's principal frame, m.
    pub body_offset: Vec<DVec3>,
}

impl Spheres {
    /// The overlap of spheres `i` and `j`, `r_i + r_j - |x_i - x_j|`, m
    /// (negative when apart); the force kernel computes it alike.
    pub fn overlap_m(&self, i: usize, j: usize) -> f64 {
        self.radius[i] + self.radius[j] - (self.position[i] - self.position[j]).length()
    }

    /// Number of spheres.
    pub fn len(&self) -> usize {
        self.position.len()
    }
    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.position.is_empty()
    }
}

/// The rigid tablets.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Tablets {
    /// Centre of mass, m.
    pub position: Vec<DVec3>,
    /// Velocity of the centre of mass, m/s.
    pub velocity: Vec<DVec3>,
    /// Rotation from the principal frame to the world frame.
    pub orientation: Vec<DQuat>,
    /// Angular momentum about the centre of mass, world frame, kg m^2/s.
    pub angular_momentum: Vec<DVec3>,
    /// Angular velocity, world frame, rad/s (derived from the momentum).
    pub angular_velocity: Vec<DVec3>,
    /// Mass, kg.
    pub mass: Vec<f64>,
    /// Principal moments of inertia, kg m^2.
    pub principal_moments: Vec<DVec3>,
    /// Index of the shape template.
    pub shape: Vec<u32>,
    /// Index of the first sphere; spheres of tablet `t` are
    /// `first_sphere[t]..first_sphere[t + 1]`.
    pub first_sphere: Vec<u32>,
    /// Total force of the last force evaluation, N.
    pub force: Vec<DVec3>,
    /// Total torque about the centre of mass of the last evaluation, N m.
    pub torque: Vec<DVec3>,
}

impl Tablets {
    /// Number of tablets.
    pub fn len(&self) -> usize {
        self.position.len()
    }
    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.position.is_empty()
    }
    /// The range of sphere indices of tablet `t`.
    pub fn sphere_range(&self, t: usize) -> std::ops::Range<usize> {
        self.first_sphere[t] as usize..self.first_sphere[t + 1] as usize
    }
    /// Translational plus rotational kinetic energy of tablet `t`, J.
    pub fn kinetic_energy(&self, t: usize) -> f64 {
        0.5 * self.mass[t] * self.velocity[t].length_squared()
            + rigid::rotational_energy(
                self.orientation[t],
                self.angular_momentum[t],
                self.principal_moments[t],
            )
    }
}

/// Appends a tablet of shape `shape_index` at `pose_principal` (principal
/// frame to world) with the given velocities.
pub(crate) fn push_tablet(
    tablets: &mut Tablets,
    spheres: &mut Spheres,
    shape: &ShapeTemplate,
    shape_index: u32,
    pose_principal: Pose,
    velocity: DVec3,
    angular_velocity: DVec3,
) {
    if tablets.first_sphere.is_empty() {
        tablets.first_sphere.push(0);
    }
    let owner = tablets.len() as u32;
    let q = pose_principal.orientation;
    let body_omega = q.inverse() * angular_velocity;
    tablets.position.push(pose_principal.position);
    tablets.velocity.push(velocity);
    tablets.orientation.push(q);
    tablets
        .angular_momentum
        .push(q * (body_omega * shape.principal_moments));
    tablets.angular_velocity.push(angular_velocity);
    tablets.mass.push(shape.mass_kg);
    tablets.principal_moments.push(shape.principal_moments);
    tablets.shape.push(shape_index);
    tablets.force.push(DVec3::ZERO);
    tablets.torque.push(DVec3::ZERO);
    for (offset, &radius) in shape.sphere_offsets.iter().zip(&shape.sphere_radii) {
        let arm = q * *offset;
        spheres.position.push(pose_principal.position + arm);
        spheres.radius.push(radius);
        spheres.material.push(0);
        spheres.owner.push(owner);
        spheres.body_offset.push(*offset);
    }
    tablets.first_sphere.push(spheres.len() as u32);
}
