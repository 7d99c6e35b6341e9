//! Contacts of a sphere with a triangle mesh wall (a pan with baffles): the
//! geometry the mesh-wall force kernel needs, as pure functions.
//!
//! For each triangle near the sphere, the closest point of the triangle to
//! the sphere's centre and the region it lies in (the face's interior, an
//! edge, a vertex; Ericson, *Real-Time Collision Detection*, 5.1.5). A
//! sphere over the edge shared by two facets of one flat region, or over a
//! convex edge or vertex, finds the same closest point on several
//! triangles; it must feel one contact there, not one per triangle. So the
//! candidates are taken face regions first, then edges, then vertices (and
//! by depth, then triangle index, so the choice does not depend on the order
//! the triangles come in), and a candidate is dropped when its closest point
//! lies on a triangle already taken (a shared edge or vertex), or in the
//! plane touching the sphere at a contact already taken (another facet of
//! the same flat patch, which the sphere's disc of intersection may reach
//! without being over it): what is left is one contact per distinct touching surface, e.g.
//! both the wall and the baffle for a sphere in the corner between them.

use glam::DVec3;
use pancoat_geometry::triangle::closest_point_on_triangle;
pub use pancoat_geometry::triangle::TriangleRegion;

use crate::law::contact::ContactKinematics;

/// A triangle of a mesh wall, m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WallTriangle {
    /// Its corners.
    pub corners: [DVec3; 3],
}

/// Faces before edges before vertices: the order in which candidate
/// contacts are taken (see the module doc).
fn region_rank(region: TriangleRegion) -> u8 {
    match region {
        TriangleRegion::Face => 0,
        TriangleRegion::Edge(_) => 1,
        TriangleRegion::Vertex(_) => 2,
    }
}

/// One contact of a sphere with a mesh wall.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeshContact {
    /// The triangle.
    pub triangle: usize,
    /// Where on it.
    pub region: TriangleRegion,
    /// The closest point of the triangle to the sphere's centre, m.
    pub point: DVec3,
    /// Unit normal from the contact point towards the sphere's centre.
    pub normal: DVec3,
    /// Overlap `radius - distance`, m (positive).
    pub overlap_m: f64,
}

/// The closest point of `triangle` to `p`, and its region (the geometry
/// crate's [`closest_point_on_triangle`], Ericson 2005, 5.1.5).
#[inline]
pub fn closest_point(triangle: &WallTriangle, p: DVec3) -> (DVec3, TriangleRegion) {
    closest_point_on_triangle(p, triangle.corners)
}

/// The contacts of a sphere (`centre`, `radius_m`) with the triangles
/// `candidates` of `triangles`: one per distinct touching patch (see the
/// module doc), ordered by region, depth and triangle.
pub fn sphere_mesh_contacts(
    centre: DVec3,
    radius_m: f64,
    triangles: &[WallTriangle],
    candidates: impl IntoIterator<Item = usize>,
) -> Vec<MeshContact> {
    let (mut found, mut kept) = (Vec::new(), Vec::new());
    sphere_mesh_contacts_into(
        centre, radius_m, triangles, candidates, &mut found, &mut kept,
    );
    kept
}

/// [`sphere_mesh_contacts`] into `kept`, with `found` as scratch (both
/// cleared first), so that the force kernel allocates nothing per sphere.
pub fn sphere_mesh_contacts_into(
    centre: DVec3,
    radius_m: f64,
    triangles: &[WallTriangle],
    candidates: impl IntoIterator<Item = usize>,
    found: &mut Vec<MeshContact>,
    kept: &mut Vec<MeshContact>,
) {
    found.clear();
    kept.clear();
    found.extend(candidates.into_iter().filter_map(|t| {
        let (point, region) = closest_point(&triangles[t], centre);
        let offset = centre - point;
        let distance = offset.length();
        let overlap_m = radius_m - distance;
        (overlap_m > 0.0 && distance > 0.0).then(|| MeshContact {
            triangle: t,
            region,
            point,
            normal: offset / distance,
            overlap_m,
        })
    }));
    found.sort_by(|x, y| {
        region_rank(x.region)
            .cmp(&region_rank(y.region))
            .then(y.overlap_m.total_cmp(&x.overlap_m))
            .then(x.triangle.cmp(&y.triangle))
    });
    for contact in found.iter() {
        let shadowed = kept
            .iter()
            .any(|k| same_patch(k, contact, triangles, radius_m));
        if !shadowed {
            kept.push(*contact);
        }
    }
}

/// Points closer than this fraction of the radius are the same point.
pub const SAME_POINT_FRACTION: f64 = 1e-6;

/// A facet whose contact point is closer than this fraction of the radius
/// to the plane touching the sphere at a kept contact belongs to its patch (meshes written
/// in single precision are flat to a few 1e-7 of their size).
pub const SAME_PLANE_FRACTION: f64 = 1e-4;

/// Contacts whose normals are closer than this angle's cosine (10 degrees)
/// are one surface: the facets of a curved wall (a cylinder of 128 facets
/// bends by 2.8 degrees at each edge, so a sphere in the shallow valley
/// between two facets finds both faces), not a corner.
pub const SAME_SURFACE_COS: f64 = 0.984_807_753_012_208;

/// Whether `candidate` is `kept` again: its point on `kept`'s triangle, or
/// in the plane that touches the sphere at `kept`'s point (the face's plane
/// for a face contact; the flat patch's for an edge or vertex contact on a
/// flat patch), or its normal within [`SAME_SURFACE_COS`] of `kept`'s.
fn same_patch(
    kept: &MeshContact,
    candidate: &MeshContact,
    triangles: &[WallTriangle],
    radius_m: f64,
) -> bool {
    if kept.normal.dot(candidate.normal) >= SAME_SURFACE_COS {
        return true;
    }
    let (nearest, _) = closest_point(&triangles[kept.triangle], candidate.point);
    if (nearest - candidate.point).length() <= SAME_POINT_FRACTION * radius_m {
        return true;
    }
    (candidate.point - kept.point).dot(kept.normal).abs() <= SAME_PLANE_FRACTION * radius_m
}

/// Previous contacts whose normal is within this angle's cosine of a new
/// contact's hand their shear history over (about 25 degrees: a sphere
/// crossing onto a facet bent further than that starts afresh).
pub const HISTORY_MATCH_COS: f64 = 0.9;

/// The kinematics of `contact` for the contact law, for a sphere of
/// `radius_m` and `mass_kg` moving with `velocity` and
/// `angular_velocity`, against a wall turning at `wall_omega_rad_s` about
/// the z axis (its material point at the contact moves at omega x r). The
/// wall counts as infinitely large and heavy: `R* = r`, `m* = m`.
pub fn mesh_contact_kinematics(
    contact: &MeshContact,
    radius_m: f64,
    mass_kg: f64,
    velocity: DVec3,
    angular_velocity: DVec3,
    wall_omega_rad_s: f64,
) -> ContactKinematics {
    let n = contact.normal;
    // The sphere's material point at the contact, and the wall's there.
    let arm = -(radius_m - 0.5 * contact.overlap_m) * n;
    let sphere_point_velocity = velocity + angular_velocity.cross(arm);
    let wall_velocity = DVec3::new(0.0, 0.0, wall_omega_rad_s).cross(contact.point);
    ContactKinematics {
        overlap_m: contact.overlap_m,
        normal: n,
        relative_velocity: sphere_point_velocity - wall_velocity,
        radius_eff_m: radius_m,
        mass_eff_kg: mass_kg,
    }
}

/// The shear history of each of `contacts` (a sphere's contacts with a mesh
/// wall at this step), taken over from `previous` (its contacts at the last
/// step, as normal and shear): each new contact, in order, takes the unused
/// previous one whose normal is nearest, if within [`HISTORY_MATCH_COS`],
/// turned into its tangent plane with its length kept (a sphere sliding
/// across facets, or rolling round a convex edge, keeps its shear); a new
/// contact without a match starts at zero.
pub fn carry_history(previous: &[(DVec3, DVec3)], contacts: &[MeshContact]) -> Vec<DVec3> {
    let mut carried = vec![DVec3::ZERO; contacts.len()];
    carry_history_into(previous, contacts, &mut carried);
    carried
}

/// [`carry_history`] into `carried` (one entry per contact, in order; at
/// most 64 previous contacts are matched).
pub fn carry_history_into(
    previous: &[(DVec3, DVec3)],
    contacts: &[MeshContact],
    carried: &mut [DVec3],
) {
    let previous = &previous[..previous.len().min(64)];
    let mut used = 0u64;
    for (contact, out) in contacts.iter().zip(carried.iter_mut()) {
        // The unused previous contact of the largest cosine at least
        // HISTORY_MATCH_COS (the last of equals, as `Iterator::max_by`).
        let mut best: Option<(usize, f64)> = None;
        for (k, (normal, _)) in previous.iter().enumerate() {
            let cos = normal.dot(contact.normal);
            let free = used & (1 << k) == 0;
            if free
                && cos >= HISTORY_MATCH_COS
                && best.is_none_or(|(_, top)| cos.total_cmp(&top).is_ge())
            {
                best = Some((k, cos));
            }
        }
        *out = DVec3::ZERO;
        let Some((k, _)) = best else {
            continue;
        };
        used |= 1 << k;
        let shear = previous[k].1;
        let tangent = shear - shear.dot(contact.normal) * contact.normal;
        let length = tangent.length();
        if length > 0.0 {
            *out = tangent * (shear.length() / length);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn history_follows_a_turning_normal_and_not_a_sharp_bend() {
        let contact = |normal: DVec3| MeshContact {
            triangle: 0,
            region: TriangleRegion::Edge(0),
            point: DVec3::ZERO,
            normal,
            overlap_m: 1e-5,
        };
        let shear = DVec3::new(1e-6, 2e-7, 0.0);
        let previous = [(DVec3::Z, shear)];
        let tilted = DVec3::new(10f64.to_radians().sin(), 0.0, 10f64.to_radians().cos());
        let carried = carry_history(&previous, &[contact(tilted)]);
        assert!((carried[0].length() - shear.length()).abs() < 1e-18);
        assert!(carried[0].dot(tilted).abs() < 1e-18);
        let bent = DVec3::new(40f64.to_radians().sin(), 0.0, 40f64.to_radians().cos());
        assert_eq!(
            carry_history(&previous, &[contact(bent)]),
            vec![DVec3::ZERO]
        );
        // One previous contact hands its history to one new contact only.
        let twice = carry_history(&previous, &[contact(DVec3::Z), contact(tilted)]);
        assert_eq!(twice[0], shear);
        assert_eq!(twice[1], DVec3::ZERO);
    }
}
