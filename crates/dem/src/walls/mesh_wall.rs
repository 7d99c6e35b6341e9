//! The pan as a triangle mesh that turns with it (baffles, shaped ends, a
//! user's CAD file), as LIGGGHTS' `fix mesh/surface` with `fix move/mesh
//! rotate` and `fix wall/gran ... mesh` model it.
//!
//! The mesh is kept in the pan's own frame, which turns by the pan's angle
//! about +z; a sphere's centre is turned into that frame to find the
//! triangles near it, and its contacts are turned back. The triangles sit in
//! a uniform grid of cells: each cell lists every triangle whose bounding
//! box, grown by the reach (a little more than the largest sphere radius),
//! meets the cell, so a sphere finds every triangle it can touch in the list
//! of the one cell its centre is in, and the cost of the walls grows with the
//! spheres near them, not with the triangle count.
//!
//! Which side of the walls a point is on (filling, the guards, the nozzle)
//! comes from the winding number of the mesh about it (-1 in the tablets'
//! space, whose normals face into it; 0 outside the pan or inside a baffle,
//! however the baffles' boxes cut the drum). It is found once for every
//! cell's centre, walking from a corner cell outside the mesh (0) from
//! cell to neighbouring cell and counting the triangles each step crosses
//! (a triangle crossed along its normal takes 1 off); a point then takes its
//! cell centre's and counts the crossings on its way from it, all among the
//! cell's own triangles. A cell that lists no triangle is wholly on one side.
//!
//! A pan read as a soup ([`TabletSide::ReachableFrom`]: open shells, ends
//! wound alike) has no winding number to go by: its walls are two-sided,
//! as the contact code takes every wall, and its tablets' space is found by
//! a flood fill of the cells from the given point, stepping from a cell's
//! centre to a neighbour's only where the step crosses no triangle. A point
//! is in that space when a straight line from the centre of a reached cell
//! next to it (or its own) crosses no triangle. A fill that reaches the
//! grid's border has leaked out through a hole, and the pan is refused.

use std::collections::VecDeque;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;

use glam::{DVec3, Vec4};
use pancoat_geometry::mesh::vertex_bounds;
use pancoat_geometry::pan::{PanMesh, TabletSide};
use serde::{Deserialize, Deserializer, Serialize, Serializer};

use crate::error::DemError;
use crate::walls::mesh_contact::{
    closest_point, sphere_mesh_contacts_into, MeshContact, WallTriangle,
};

/// The reach of the grid as a multiple of the largest sphere radius (it
/// must exceed the filling's gap of 2 % of the radius).
pub const REACH_PER_RADIUS: f64 = 1.1;

/// The grid's cell edge as a multiple of the reach.
const CELL_PER_REACH: f64 = 1.0;

/// The number of the next [`MeshWall`] made.
static NEXT_WALL_ID: AtomicU64 = AtomicU64::new(0);

/// Whether the space of a cell holds tablets.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u8)]
pub enum CellClass {
    /// A triangle passes within the reach of the cell.
    Surface,
    /// No triangle within the reach; in the tablets' space.
    Inside,
    /// No triangle within the reach; outside the pan or inside a baffle.
    Outside,
}

/// A triangle's plane and the lines of its three edges in that plane, in
/// single precision, lane by lane (lane 0: the plane, `normal . x =
/// offset`; lanes 1-3: the edges, with unit normals in the plane pointing
/// out of the triangle), m: one cache line per triangle, from which the
/// kernel's filter bounds a point's distance to the triangle from below
/// (see [`TrianglePlanes::may_come_within`]) in a few four-lane operations.
#[derive(Debug, Clone, Copy, PartialEq)]
#[repr(C, align(64))]
struct TrianglePlanes {
    x: Vec4,
    y: Vec4,
    z: Vec4,
    offset: Vec4,
}

impl TrianglePlanes {
    /// The planes of `corners`, whose unit normal is `normal` (zero for a
    /// degenerate triangle, whose edges then bound nothing).
    fn new(corners: [DVec3; 3], normal: DVec3) -> Self {
        let mut lanes = [(DVec3::ZERO, f64::INFINITY); 4];
        lanes[0] = (normal, normal.dot(corners[0]));
        for e in 0..3 {
            let (start, end) = (corners[e], corners[(e + 1) % 3]);
            let outward = (end - start).cross(normal).normalize_or_zero();
            if outward != DVec3::ZERO {
                lanes[e + 1] = (outward, outward.dot(start));
            }
        }
        TrianglePlanes {
            x: Vec4::from_array(lanes.map(|(n, _)| n.x as f32)),
            y: Vec4::from_array(lanes.map(|(n, _)| n.y as f32)),
            z: Vec4::from_array(lanes.map(|(n, _)| n.z as f32)),
            offset: Vec4::from_array(lanes.map(|(_, o)| o as f32)),
        }
    }

    /// Whether the triangle may come closer than `distance_m` to `p`
    /// (false only when it cannot): the squared distance is at least the
    /// plane distance squared plus the square of how far `p`'s projection
    /// lies outside the farthest edge line (Pythagoras in the plane), each
    /// taken `slack_m` nearer than computed to cover the single
    /// precision (see [`planes_slack_m`]).
    #[inline]
    fn may_come_within(&self, p: &SplatPoint, distance_m: f32, slack_m: f32) -> bool {
        let lane = self.x * p.x + self.y * p.y + self.z * p.z - self.offset;
        let across = at_least_zero(lane.x.abs() - slack_m);
        let farthest_edge = larger(larger(lane.y, lane.z), lane.w);
        let outside = at_least_zero(farthest_edge - slack_m);
        across * across + outside * outside < distance_m * distance_m
    }
}

/// A point's coordinates, each in all four lanes (see
/// [`TrianglePlanes::may_come_within`]).
struct SplatPoint {
    x: Vec4,
    y: Vec4,
    z: Vec4,
}

impl SplatPoint {
    fn new(p: DVec3) -> Self {
        SplatPoint {
            x: Vec4::splat(p.x as f32),
            y: Vec4::splat(p.y as f32),
            z: Vec4::splat(p.z as f32),
        }
    }
}

/// The slack of the single-precision filter for points at most `far_m`
/// from the origin, m: an upper bound of the rounding of each lane of
/// [`TrianglePlanes::may_come_within`] (the normal, the point and the
/// offset each rounded to single precision, relative error 2^-24, and a dot
/// product of three terms), about eight units of 2^-24 of `far_m`, taken
/// eight times over (32 units of 2^-23).
fn planes_slack_m(far_m: f64) -> f32 {
    (32.0 * f64::from(f32::EPSILON) * far_m) as f32
}

/// The larger of `a` and `b` (neither is NaN here).
#[inline]
fn larger(a: f32, b: f32) -> f32 {
    if a > b {
        a
    } else {
        b
    }
}

/// `x`, or zero where `x` is negative.
#[inline]
fn at_least_zero(x: f32) -> f32 {
    larger(x, 0.0)
}

/// Triangles a sphere keeps in its [`NearbyTriangles`] at most (the list
/// is 80 bytes).
pub const NEARBY_KEPT: usize = 13;

/// The fraction of the reach beyond a sphere's radius that it may move, in
/// the pan's frame, before its [`NearbyTriangles`] are listed again (the
/// rest absorbs rounding).
pub const NEARBY_RANGE_FRACTION: f64 = 0.9;

/// The triangles near one sphere, listed from the grid at one pan-frame
/// position of its centre (`reference`) and kept while the centre stays
/// closer to it than [`NEARBY_RANGE_FRACTION`] of `reach - radius`
/// (spheres against the wall mostly turn with it, so they stay for many
/// steps). They are the triangles closer to `reference` than the grid's
/// reach: every triangle it touches from a
/// centre within that range is among them (its distance from `reference`
/// is below `radius + 0.9 (reach - radius)`), so the contacts found from
/// them equal those found from the grid's cell (the same tests, on a
/// superset of the touching triangles, in an order of their own).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NearbyTriangles {
    /// The pan-frame centre they were listed at, m.
    reference: DVec3,
    /// How many are listed, or [`NearbyTriangles::UNLISTED`] /
    /// [`NearbyTriangles::TOO_MANY`].
    count: u32,
    /// The first `count` are the listed triangles.
    triangles: [u32; NEARBY_KEPT],
    /// The distance of the nearest listed triangle from `reference`, m
    /// (infinite when none is listed): a sphere whose centre has moved
    /// less than this less its radius touches none (see
    /// [`NearbyTriangles::clear_of`]).
    nearest_m: f64,
}

impl Default for NearbyTriangles {
    fn default() -> Self {
        NearbyTriangles {
            reference: DVec3::ZERO,
            count: Self::UNLISTED,
            triangles: [0; NEARBY_KEPT],
            nearest_m: f64::INFINITY,
        }
    }
}

impl NearbyTriangles {
    /// Nothing listed yet.
    const UNLISTED: u32 = u32::MAX;
    /// More than [`NEARBY_KEPT`] triangles near: the grid's cell is read
    /// at every step until the sphere has moved out of range.
    const TOO_MANY: u32 = u32::MAX - 1;

    /// Whether the list holds for a sphere at `centre` that may move
    /// `range_m` from its reference.
    #[inline]
    fn holds(&self, centre: DVec3, range_m: f64) -> bool {
        self.count != Self::UNLISTED
            && (centre - self.reference).length_squared() < range_m * range_m
    }

    /// Whether a sphere of `radius_m` at `centre` surely touches none of
    /// the listed triangles: each is at least `nearest_m - |centre -
    /// reference|` from the centre (the triangle inequality), and that
    /// exceeds the radius by `margin_m`, far above the rounding of the
    /// distances, so that the contact test of every listed triangle would
    /// have found it out of reach too.
    #[inline]
    fn clear_of(&self, centre: DVec3, radius_m: f64, margin_m: f64) -> bool {
        let room_m = self.nearest_m - radius_m - margin_m;
        room_m > 0.0 && (centre - self.reference).length_squared() < room_m * room_m
    }

    /// The listed triangles (`None`: too many to keep).
    #[inline]
    fn listed(&self) -> Option<&[u32]> {
        (self.count != Self::TOO_MANY).then(|| &self.triangles[..self.count as usize])
    }
}

/// The pan's triangles in a uniform grid (see the module doc).
#[derive(Debug, Clone)]
pub struct MeshWall {
    /// The pan's mesh in its own frame, m (shared with the set-up that
    /// read or built it).
    pub mesh: Arc<PanMesh>,
    /// Its triangles as the contact code reads them.
    triangles: Vec<WallTriangle>,
    /// Each triangle's unit normal (towards the tablets).
    normals: Vec<DVec3>,
    /// Each triangle's plane and edge lines for the kernel's filter.
    planes: Vec<TrianglePlanes>,
    /// How much nearer than computed the filter takes each of a
    /// triangle's planes, m (see [`planes_slack_m`]): for every point the
    /// kernel tests, which lies in the grid or within the reach of it.
    planes_slack_m: f32,
    /// Distance within which a cell lists a triangle, m.
    reach_m: f64,
    /// Corner of cell (0, 0, 0), m.
    origin: DVec3,
    /// Cell edge, m.
    cell_m: f64,
    /// Cells along x, y, z.
    dims: [usize; 3],
    /// Where each cell's triangles start in `cell_triangles` (CSR).
    cell_start: Vec<u32>,
    /// Triangle indices, cell by cell.
    cell_triangles: Vec<u32>,
    /// Each cell's class (read first by the kernel: a byte per cell, so
    /// the spheres far from the walls touch only this).
    class: Vec<CellClass>,
    /// The winding number of each cell's centre.
    winding: Vec<i32>,
    /// Each cell's Chebyshev distance in cells from the nearest surface
    /// cell (0 for a surface cell; saturating).
    cells_from_surface: Vec<u16>,
    /// This wall's number among the walls made in this process (a clone
    /// keeps it): the step's [`NearbyTriangles`] belong to one wall.
    id: u64,
}

impl PartialEq for MeshWall {
    fn eq(&self, other: &Self) -> bool {
        self.mesh == other.mesh && self.reach_m == other.reach_m
    }
}

impl MeshWall {
    /// The wall of `mesh` (pan frame; see [`TabletSide`] for which side
    /// holds the tablets) for spheres up to `max_radius_m`. A closed mesh
    /// always makes a wall; a soup fails when its point inside is too near
    /// the walls or its space leaks out (the error says where).
    pub fn new(mesh: impl Into<Arc<PanMesh>>, max_radius_m: f64) -> Result<Self, DemError> {
        let mesh: Arc<PanMesh> = mesh.into();
        let reach_m = REACH_PER_RADIUS * max_radius_m;
        let triangles: Vec<WallTriangle> = (0..mesh.triangles.len())
            .map(|t| WallTriangle {
                corners: mesh.corners(t),
            })
            .collect();
        let normals: Vec<DVec3> = (0..triangles.len()).map(|k| mesh.normal(k)).collect();
        let planes = triangles
            .iter()
            .zip(&normals)
            .map(|(t, &normal)| TrianglePlanes::new(t.corners, normal))
            .collect();
        let cell_m = CELL_PER_REACH * reach_m;
        let (low, high) = vertex_bounds(&mesh.vertices);
        let origin = low - DVec3::splat(reach_m + cell_m);
        let extent = high + DVec3::splat(reach_m + cell_m) - origin;
        let dims = (extent / cell_m)
            .ceil()
            .to_array()
            .map(|n| (n as usize).max(1));
        let grid_end = origin + DVec3::from_array(dims.map(|n| n as f64)) * cell_m;
        let farthest_m = origin.abs().max(grid_end.abs()).length() + reach_m;
        let mut wall = MeshWall {
            mesh,
            triangles,
            normals,
            planes,
            planes_slack_m: planes_slack_m(farthest_m),
            reach_m,
            origin,
            cell_m,
            dims,
            cell_start: Vec::new(),
            cell_triangles: Vec::new(),
            class: Vec::new(),
            winding: Vec::new(),
            cells_from_surface: Vec::new(),
            id: NEXT_WALL_ID.fetch_add(1, Ordering::Relaxed),
        };
        wall.bin_triangles();
        match wall.mesh.tablet_side {
            TabletSide::Normals => wall.classify_cells(),
            TabletSide::ReachableFrom(inside) => wall.flood_cells(inside)?,
        }
        Ok(wall)
    }

    /// This wall's number among the walls made in this process (see
    /// [`NearbyTriangles`]).
    pub fn id(&self) -> u64 {
        self.id
    }

    /// The grid's reach, m.
    pub fn reach_m(&self) -> f64 {
        self.reach_m
    }

    /// The triangles, pan frame.
    pub fn triangles(&self) -> &[WallTriangle] {
        &self.triangles
    }

    fn cell_count(&self) -> usize {
        self.dims[0] * self.dims[1] * self.dims[2]
    }

    fn cell_index(&self, [i, j, k]: [usize; 3]) -> usize {
        (k * self.dims[1] + j) * self.dims[0] + i
    }

    /// The cell of pan-frame point `p`, if inside the grid.
    fn cell_of(&self, p: DVec3) -> Option<usize> {
        let q = (p - self.origin) / self.cell_m;
        if !(q.cmpge(DVec3::ZERO).all()) {
            return None;
        }
        let [i, j, k] = q.to_array().map(|x| x as usize);
        (i < self.dims[0] && j < self.dims[1] && k < self.dims[2])
            .then(|| self.cell_index([i, j, k]))
    }

    /// The range of cells along each axis that the box `low..high` meets.
    fn cell_range(&self, low: DVec3, high: DVec3) -> [std::ops::RangeInclusive<usize>; 3] {
        let to_cell = |x: f64, axis: usize| {
            (((x - self.origin[axis]) / self.cell_m).floor().max(0.0) as usize)
                .min(self.dims[axis] - 1)
        };
        [0, 1, 2].map(|a| to_cell(low[a], a)..=to_cell(high[a], a))
    }

    /// Whether triangle `t` may come within the reach of a point of the
    /// cell at `[i, j, k]`: its distance from the cell's centre is at most
    /// the reach plus half the cell's diagonal.
    fn may_reach(&self, t: usize, cell: [usize; 3]) -> bool {
        let centre = self.cell_centre(self.cell_index(cell));
        let (q, _) = closest_point(&self.triangles[t], centre);
        let limit = self.reach_m + 0.5 * 3f64.sqrt() * self.cell_m;
        (q - centre).length_squared() <= limit * limit
    }

    /// Lists every triangle in each cell its bounding box, grown by the
    /// reach, meets and that it may reach (see [`MeshWall::may_reach`]).
    fn bin_triangles(&mut self) {
        let mut counts = vec![0u32; self.cell_count() + 1];
        let ranges: Vec<_> = self
            .triangles
            .iter()
            .map(|t| {
                let [a, b, c] = t.corners;
                let grow = DVec3::splat(self.reach_m);
                self.cell_range(a.min(b).min(c) - grow, a.max(b).max(c) + grow)
            })
            .collect();
        let mut listed = Vec::new();
        for (t, [ri, rj, rk]) in ranges.iter().enumerate() {
            for k in rk.clone() {
                for j in rj.clone() {
                    for i in ri.clone() {
                        if self.may_reach(t, [i, j, k]) {
                            let cell = self.cell_index([i, j, k]);
                            counts[cell + 1] += 1;
                            listed.push((t as u32, cell as u32));
                        }
                    }
                }
            }
        }
        for c in 1..counts.len() {
            counts[c] += counts[c - 1];
        }
        let mut fill = counts.clone();
        let mut entries = vec![0u32; counts[self.cell_count()] as usize];
        for (t, cell) in listed {
            entries[fill[cell as usize] as usize] = t;
            fill[cell as usize] += 1;
        }
        self.cell_start = counts;
        self.cell_triangles = entries;
    }

    fn cell_centre(&self, cell: usize) -> DVec3 {
        let [i, j, k] = self.cell_coordinates(cell);
        self.origin + (DVec3::new(i as f64, j as f64, k as f64) + 0.5) * self.cell_m
    }

    fn cell_list(&self, cell: usize) -> &[u32] {
        &self.cell_triangles[self.cell_start[cell] as usize..self.cell_start[cell + 1] as usize]
    }

    /// The change of the winding number from `from` to `to` (see the module
    /// doc) by the crossings of the triangles `listed`.
    fn crossings(&self, from: DVec3, to: DVec3, listed: &[u32]) -> i32 {
        listed
            .iter()
            .map(|&t| {
                segment_crossing(
                    &self.triangles[t as usize],
                    self.normals[t as usize],
                    from,
                    to,
                )
            })
            .sum()
    }

    /// The winding number of every cell's centre and the cells' classes
    /// (see [`CellClass`] and the module doc).
    fn classify_cells(&mut self) {
        let count = self.cell_count();
        let mut winding = vec![i32::MIN; count];
        // Cell 0 lies outside the mesh's grown bounding box.
        winding[0] = 0;
        let mut queue = VecDeque::from([0usize]);
        while let Some(cell) = queue.pop_front() {
            for next in self.face_neighbours(cell) {
                if winding[next] != i32::MIN {
                    continue;
                }
                let (from, to) = (self.cell_centre(cell), self.cell_centre(next));
                let step = self.crossings(from, to, self.cell_list(cell))
                    + self.crossings(from, to, self.cell_list(next))
                    - self.crossings(from, to, self.shared(cell, next).as_slice());
                winding[next] = winding[cell] + step;
                queue.push_back(next);
            }
        }
        self.set_classes(winding);
    }

    /// Each cell's class from its centre's winding number (see
    /// [`CellClass`]), and the winding numbers kept.
    fn set_classes(&mut self, winding: Vec<i32>) {
        self.class = (0..self.cell_count())
            .map(|cell| {
                if self.cell_start[cell] != self.cell_start[cell + 1] {
                    CellClass::Surface
                } else if winding[cell] <= -1 {
                    CellClass::Inside
                } else {
                    CellClass::Outside
                }
            })
            .collect();
        self.winding = winding;
        self.cells_from_surface = self.count_cells_from_surface();
    }

    /// Each cell's Chebyshev distance in cells from the nearest surface
    /// cell: a breadth-first walk over the 26 neighbours from every
    /// surface cell at once.
    fn count_cells_from_surface(&self) -> Vec<u16> {
        let mut steps = vec![u16::MAX; self.cell_count()];
        let mut queue: VecDeque<usize> = (0..self.cell_count())
            .filter(|&cell| self.class[cell] == CellClass::Surface)
            .collect();
        for &cell in &queue {
            steps[cell] = 0;
        }
        let dims = self.dims;
        while let Some(cell) = queue.pop_front() {
            let next_steps = steps[cell].saturating_add(1);
            if next_steps == u16::MAX {
                continue;
            }
            let [i, j, k] = self.cell_coordinates(cell);
            let around = |x: usize, n: usize| x.saturating_sub(1)..=(x + 1).min(n - 1);
            for c in around(k, dims[2]) {
                for b in around(j, dims[1]) {
                    for a in around(i, dims[0]) {
                        let next = self.cell_index([a, b, c]);
                        if steps[next] == u16::MAX {
                            steps[next] = next_steps;
                            queue.push_back(next);
                        }
                    }
                }
            }
        }
        steps
    }

    /// Whether the mesh may come closer than `distance_m` to pan-frame
    /// point `p` (false only when it cannot). In a surface cell: whether a
    /// triangle of its list is that close, or the distance exceeds the
    /// reach (the list holds every triangle within the reach of the cell).
    /// In a cell `k` cells from the nearest surface cell, the mesh is at
    /// least `reach + (k - 1) cell` away: the way to a triangle leaves its
    /// reach in a surface cell and crosses at least `k - 1` whole cells
    /// from there. Outside the grid, at least the reach.
    pub fn may_come_within(&self, p: DVec3, distance_m: f64) -> bool {
        let Some(cell) = self.cell_of(p) else {
            return distance_m > self.reach_m;
        };
        match self.cells_from_surface[cell] {
            0 => {
                distance_m > self.reach_m
                    || self
                        .cell_list(cell)
                        .iter()
                        .any(|&t| self.is_within(t as usize, p, distance_m))
            }
            k => distance_m > self.reach_m + f64::from(k - 1) * self.cell_m,
        }
    }

    /// The cells reached from `inside` by steps that cross no triangle
    /// (winding -1, the rest 0) and the cells' classes, for a soup (see the
    /// module doc).
    fn flood_cells(&mut self, inside: DVec3) -> Result<(), DemError> {
        let count = self.cell_count();
        let refuse = |problem: String| DemError::PanSpace {
            inside_mm: (inside * 1e3).to_array(),
            problem,
        };
        let start = self.cell_of(inside).ok_or_else(|| {
            refuse("the point is outside the mesh's bounds; give `pan.mesh_inside` (the mesh file's units and frame) a point in the pan's open space".into())
        })?;
        let first = self.neighbourhood(start).find(|&cell| {
            !self.blocked(inside, self.cell_centre(cell), start, cell)
        }).ok_or_else(|| refuse(format!(
            "the point is walled in within {:.2} mm on every side; give `pan.mesh_inside` (the mesh file's units and frame) a point in the pan's open space",
            1e3 * self.cell_m
        )))?;
        let mut winding = vec![0i32; count];
        let mut parent = vec![u32::MAX; count];
        winding[first] = -1;
        parent[first] = first as u32;
        let mut queue = VecDeque::from([first]);
        while let Some(cell) = queue.pop_front() {
            if self.on_border(cell) {
                return Err(refuse(self.leak_report(cell, &parent)));
            }
            for next in self.face_neighbours(cell) {
                if winding[next] == -1
                    || self.blocked(self.cell_centre(cell), self.cell_centre(next), cell, next)
                {
                    continue;
                }
                winding[next] = -1;
                parent[next] = cell as u32;
                queue.push_back(next);
            }
        }
        self.set_classes(winding);
        Ok(())
    }

    /// Where a flood fill that reached the border at `cell` left the mesh:
    /// the last cell on its way there that is near a triangle or within
    /// the mesh's bounding box.
    fn leak_report(&self, cell: usize, parent: &[u32]) -> String {
        let (low, high) = vertex_bounds(&self.mesh.vertices);
        let within = |c: usize| {
            let p = self.cell_centre(c);
            p.cmpge(low).all() && p.cmple(high).all()
        };
        let mut at = cell;
        while parent[at] as usize != at && self.cell_list(at).is_empty() && !within(at) {
            at = parent[at] as usize;
        }
        let p = self.cell_centre(at) * 1e3;
        format!(
            "that space is not enclosed: it leaks out of the mesh near ({:.1}, {:.1}, {:.1}) mm in the pan's frame (axis z, centre at the origin), through a hole or gap wider than about {:.2} mm; close the surface there, or give `pan.mesh_inside` a point in the pan",
            p.x, p.y, p.z, 1e3 * self.cell_m
        )
    }

    fn cell_coordinates(&self, cell: usize) -> [usize; 3] {
        let [nx, ny, _] = self.dims;
        [cell % nx, (cell / nx) % ny, cell / (nx * ny)]
    }

    fn on_border(&self, cell: usize) -> bool {
        let ijk = self.cell_coordinates(cell);
        (0..3).any(|a| ijk[a] == 0 || ijk[a] + 1 == self.dims[a])
    }

    /// The cells sharing a face with `cell`.
    fn face_neighbours(&self, cell: usize) -> impl Iterator<Item = usize> {
        let ijk = self.cell_coordinates(cell);
        let dims = self.dims;
        let stride = [1, dims[0], dims[0] * dims[1]];
        (0..3)
            .flat_map(move |a| {
                [
                    (ijk[a] > 0).then(|| cell - stride[a]),
                    (ijk[a] + 1 < dims[a]).then(|| cell + stride[a]),
                ]
            })
            .flatten()
    }

    /// `cell` itself, then the cells sharing a face with it, then the rest
    /// of the 3 x 3 x 3 block about it.
    fn neighbourhood(&self, cell: usize) -> impl Iterator<Item = usize> + '_ {
        let [i, j, k] = self.cell_coordinates(cell).map(|x| x as isize);
        let dims = self.dims.map(|n| n as isize);
        let block = (0..27isize).map(|n| [n % 3 - 1, (n / 3) % 3 - 1, n / 9 - 1]);
        let offsets = (0..=3isize).flat_map(move |steps| {
            block
                .clone()
                .filter(move |o| o.iter().map(|x| x.abs()).sum::<isize>() == steps)
        });
        offsets.filter_map(move |[di, dj, dk]| {
            let (a, b, c) = (i + di, j + dj, k + dk);
            let inside = a >= 0 && b >= 0 && c >= 0 && a < dims[0] && b < dims[1] && c < dims[2];
            inside.then(|| self.cell_index([a as usize, b as usize, c as usize]))
        })
    }

    /// Whether the segment `from -> to` (from in cell `a`, to in cell `b`,
    /// at most one cell apart along each axis) crosses a triangle: every
    /// triangle it may cross is listed in a cell of the block spanned by
    /// the two cells, which holds the segment.
    fn blocked(&self, from: DVec3, to: DVec3, a: usize, b: usize) -> bool {
        let (ca, cb) = (self.cell_coordinates(a), self.cell_coordinates(b));
        let [ri, rj, rk] = [0, 1, 2].map(|x| ca[x].min(cb[x])..=ca[x].max(cb[x]));
        rk.flat_map(|k| {
            let ri = ri.clone();
            rj.clone()
                .flat_map(move |j| ri.clone().map(move |i| [i, j, k]))
        })
        .any(|ijk| {
            self.cell_list(self.cell_index(ijk)).iter().any(|&t| {
                segment_crossing(
                    &self.triangles[t as usize],
                    self.normals[t as usize],
                    from,
                    to,
                ) != 0
            })
        })
    }

    /// Whether pan-frame point `p` (in `cell`) is in a soup's tablets'
    /// space: seen without crossing a triangle from a reached cell's centre
    /// next to it.
    fn reached(&self, p: DVec3, cell: usize) -> bool {
        self.neighbourhood(cell).any(|near| {
            self.winding[near] == -1 && !self.blocked(self.cell_centre(near), p, near, cell)
        })
    }

    /// The volume of the tablets' space, m^3: the mesh's own for a closed
    /// pan; for a soup, the reached cells' and, in each cell by a wall, the
    /// share of a 4 x 4 x 4 lattice of points in that space.
    pub fn tablet_space_volume_m3(&self) -> f64 {
        if let Some(volume_m3) = self.mesh.tablet_space_volume_m3() {
            return volume_m3;
        }
        const SIDE: usize = 4;
        let cell_volume = self.cell_m.powi(3);
        let mut volume_m3 = 0.0;
        for cell in 0..self.cell_count() {
            match self.class[cell] {
                CellClass::Inside => volume_m3 += cell_volume,
                CellClass::Outside => {}
                CellClass::Surface => {
                    let corner = self.cell_centre(cell) - DVec3::splat(0.5 * self.cell_m);
                    let step = self.cell_m / SIDE as f64;
                    let inside = (0..SIDE.pow(3))
                        .filter(|n| {
                            let q = DVec3::new(
                                (n % SIDE) as f64,
                                ((n / SIDE) % SIDE) as f64,
                                (n / (SIDE * SIDE)) as f64,
                            );
                            self.reached(corner + (q + 0.5) * step, cell)
                        })
                        .count();
                    volume_m3 += cell_volume * inside as f64 / SIDE.pow(3) as f64;
                }
            }
        }
        volume_m3
    }

    /// The triangles listed in both cells (counted once in a step between
    /// them).
    fn shared(&self, a: usize, b: usize) -> Vec<u32> {
        let (la, lb) = (self.cell_list(a), self.cell_list(b));
        if la.is_empty() || lb.is_empty() {
            return Vec::new();
        }
        // Both lists are in ascending triangle order (binned in order).
        let (mut x, mut y, mut both) = (0, 0, Vec::new());
        while x < la.len() && y < lb.len() {
            match la[x].cmp(&lb[y]) {
                std::cmp::Ordering::Less => x += 1,
                std::cmp::Ordering::Greater => y += 1,
                std::cmp::Ordering::Equal => {
                    both.push(la[x]);
                    x += 1;
                    y += 1;
                }
            }
        }
        both
    }

    /// The winding number of the mesh about pan-frame point `p` (see the
    /// module doc; outside the grid 0); of a soup, -1 in the tablets' space
    /// and 0 elsewhere.
    pub fn winding_at(&self, p: DVec3) -> i32 {
        match (self.cell_of(p), self.mesh.tablet_side) {
            (Some(cell), TabletSide::Normals) => {
                self.winding[cell] + self.crossings(self.cell_centre(cell), p, self.cell_list(cell))
            }
            (Some(cell), TabletSide::ReachableFrom(_)) => -i32::from(self.reached(p, cell)),
            (None, _) => 0,
        }
    }

    /// Whether some cell is clear of the walls by the reach and in the
    /// tablets' space (else no tablet fits anywhere).
    pub fn has_room(&self) -> bool {
        self.class.contains(&CellClass::Inside)
    }

    /// The triangles that may lie within the reach of pan-frame point `p`.
    pub fn candidates(&self, p: DVec3) -> &[u32] {
        match self.cell_of(p) {
            Some(cell) if self.class[cell] == CellClass::Surface => self.cell_list(cell),
            _ => &[],
        }
    }

    /// The class of the cell of pan-frame point `p` (outside the grid:
    /// [`CellClass::Outside`]).
    pub fn class_of(&self, p: DVec3) -> CellClass {
        self.cell_of(p)
            .map_or(CellClass::Outside, |c| self.class[c])
    }

    /// The contacts of a sphere at pan-frame `centre` (see
    /// [`crate::walls::mesh_contact::sphere_mesh_contacts`]), into `kept` (`found`
    /// is scratch).
    pub fn contacts_into(
        &self,
        centre: DVec3,
        radius_m: f64,
        found: &mut Vec<MeshContact>,
        kept: &mut Vec<MeshContact>,
    ) {
        let (splat, radius_f32) = (SplatPoint::new(centre), radius_m as f32);
        let near = self
            .candidates(centre)
            .iter()
            .map(|&t| t as usize)
            .filter(|&t| self.may_touch_splat(t, &splat, radius_f32));
        sphere_mesh_contacts_into(centre, radius_m, &self.triangles, near, found, kept);
    }

    /// The cheap test of whether a sphere (`centre`, `radius_m`) can touch
    /// triangle `t` ([`TrianglePlanes::may_come_within`]: true for every
    /// sphere that touches it).
    #[inline]
    fn may_touch(&self, t: usize, centre: DVec3, radius_m: f64) -> bool {
        self.may_touch_splat(t, &SplatPoint::new(centre), radius_m as f32)
    }

    /// [`MeshWall::may_touch`] of a centre already split into lanes.
    #[inline]
    fn may_touch_splat(&self, t: usize, centre: &SplatPoint, radius_m: f32) -> bool {
        self.planes[t].may_come_within(centre, radius_m, self.planes_slack_m)
    }

    /// Whether triangle `t` comes closer than `distance_m` to `p`: the cheap
    /// tests of [`MeshWall::may_touch`] first, then its closest point.
    #[inline]
    fn is_within(&self, t: usize, p: DVec3, distance_m: f64) -> bool {
        self.distance_within(t, p, distance_m).is_some()
    }

    /// The distance of triangle `t` from `p` when it is closer than
    /// `distance_m`, m (the tests of [`MeshWall::is_within`]).
    #[inline]
    fn distance_within(&self, t: usize, p: DVec3, distance_m: f64) -> Option<f64> {
        if !self.may_touch(t, p, distance_m) {
            return None;
        }
        let (q, _) = closest_point(&self.triangles[t], p);
        let distance_sq = (q - p).length_squared();
        (distance_sq < distance_m * distance_m).then(|| distance_sq.sqrt())
    }

    /// The margin of [`NearbyTriangles::clear_of`], m: a billionth of the
    /// reach, some 1e5 times the rounding of a distance in the pan.
    fn clear_margin_m(&self) -> f64 {
        1e-9 * self.reach_m
    }

    /// [`MeshWall::contacts_into`] with the sphere's [`NearbyTriangles`]:
    /// the triangles near where the sphere was when they were listed,
    /// listed again from the grid only once it has moved (in the pan's
    /// frame) too far from there. The contacts are the same as
    /// [`MeshWall::contacts_into`]'s, to the last bit (see
    /// [`NearbyTriangles`]).
    pub fn contacts_near_into(
        &self,
        centre: DVec3,
        radius_m: f64,
        nearby: &mut NearbyTriangles,
        found: &mut Vec<MeshContact>,
        kept: &mut Vec<MeshContact>,
    ) {
        if !nearby.holds(centre, self.nearby_range_m(radius_m)) {
            self.list_nearby(centre, radius_m, nearby);
        }
        let Some(listed) = nearby.listed() else {
            return self.contacts_into(centre, radius_m, found, kept);
        };
        if listed.is_empty() || nearby.clear_of(centre, radius_m, self.clear_margin_m()) {
            // Most spheres, away from the walls or not yet at them.
            kept.clear();
            return;
        }
        let (splat, radius_f32) = (SplatPoint::new(centre), radius_m as f32);
        let near = listed
            .iter()
            .map(|&t| t as usize)
            .filter(|&t| self.may_touch_splat(t, &splat, radius_f32));
        sphere_mesh_contacts_into(centre, radius_m, &self.triangles, near, found, kept);
    }

    /// How far a sphere of `radius_m` may move from where its
    /// [`NearbyTriangles`] were listed before they are listed again, m: a
    /// fraction [`NEARBY_RANGE_FRACTION`] of the grid's reach beyond the
    /// radius (none for a sphere wider than the reach).
    fn nearby_range_m(&self, radius_m: f64) -> f64 {
        NEARBY_RANGE_FRACTION * (self.reach_m - radius_m).max(0.0)
    }

    /// Lists in `nearby` the triangles that a sphere of `radius_m` at
    /// `centre` would touch if it were as wide as the grid's reach, or
    /// marks it as too many to keep.
    fn list_nearby(&self, centre: DVec3, radius_m: f64, nearby: &mut NearbyTriangles) {
        nearby.reference = centre;
        nearby.count = 0;
        if self.nearby_range_m(radius_m) <= 0.0 {
            nearby.count = NearbyTriangles::TOO_MANY;
            return;
        }
        nearby.nearest_m = f64::INFINITY;
        for &t in self.candidates(centre) {
            let Some(distance_m) = self.distance_within(t as usize, centre, self.reach_m) else {
                continue;
            };
            if nearby.count as usize == NEARBY_KEPT {
                nearby.count = NearbyTriangles::TOO_MANY;
                return;
            }
            nearby.triangles[nearby.count as usize] = t;
            nearby.count += 1;
            nearby.nearest_m = nearby.nearest_m.min(distance_m);
        }
    }

    /// Whether a sphere of radius `radius_m` at pan-frame `centre` lies in
    /// the tablets' space with `margin_m` to spare from every wall (a
    /// sphere of radius 0 and no margin: whether the point is in it). The
    /// radius plus margin must not exceed the reach.
    pub fn contains(&self, centre: DVec3, radius_m: f64, margin_m: f64) -> bool {
        match self.class_of(centre) {
            CellClass::Inside => true,
            CellClass::Outside => false,
            CellClass::Surface => self.clear_and_inside(centre, radius_m + margin_m),
        }
    }

    /// A point in a surface cell: whether every triangle is at least
    /// `clearance_m` away and the point is in the tablets' space.
    fn clear_and_inside(&self, p: DVec3, clearance_m: f64) -> bool {
        let clear = self.candidates(p).iter().all(|&t| {
            let (q, _) = closest_point(&self.triangles[t as usize], p);
            (p - q).length() >= clearance_m
        });
        clear && self.winding_at(p) <= -1
    }

    /// Whether the ring of radius `rho_m` about the axis at height `z_m`
    /// stays clear of the walls by `clearance_m` however far the pan has
    /// turned (checked every degree).
    pub fn ring_is_clear(&self, rho_m: f64, z_m: f64, clearance_m: f64) -> bool {
        (0..360).all(|deg| {
            let angle = (deg as f64).to_radians();
            let p = DVec3::new(rho_m * angle.cos(), rho_m * angle.sin(), z_m);
            self.contains(p, clearance_m.min(self.reach_m), 0.0)
        })
    }
}

/// A [`MeshWall`] shared between copies of a simulation; serialised as its
/// mesh and reach, the grid rebuilt when read back.
#[derive(Debug, Clone, PartialEq)]
pub struct SharedMeshWall(pub Arc<MeshWall>);

#[derive(Serialize, Deserialize)]
struct MeshWallRecord {
    vertices: Vec<DVec3>,
    triangles: Vec<[u32; 3]>,
    reach_m: f64,
    /// A soup's point inside (absent: a closed mesh).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    inside_m: Option<DVec3>,
}

impl Serialize for SharedMeshWall {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        MeshWallRecord {
            vertices: self.0.mesh.vertices.clone(),
            triangles: self.0.mesh.triangles.clone(),
            reach_m: self.0.reach_m,
            inside_m: match self.0.mesh.tablet_side {
                TabletSide::Normals => None,
                TabletSide::ReachableFrom(p) => Some(p),
            },
        }
        .serialize(serializer)
    }
}

impl<'de> Deserialize<'de> for SharedMeshWall {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let record = MeshWallRecord::deserialize(deserializer)?;
        let count = record.triangles.len();
        let mesh = PanMesh {
            vertices: record.vertices,
            triangles: record.triangles,
            parts: std::iter::once(0..count).collect(),
            tablet_side: record
                .inside_m
                .map_or(TabletSide::Normals, TabletSide::ReachableFrom),
        };
        if let Err(e) = mesh.check("the checkpoint's pan mesh") {
            return Err(serde::de::Error::custom(e));
        }
        MeshWall::new(mesh, record.reach_m / REACH_PER_RADIUS)
            .map(|wall| SharedMeshWall(Arc::new(wall)))
            .map_err(serde::de::Error::custom)
    }
}

/// The change of the winding number along the segment `from -> to` by
/// `triangle` (unit normal `normal`): -1 when the segment crosses it along
/// the normal, +1 against it, 0 when it misses (Moeller and Trumbore's
/// test; a crossing at `to` itself counts, one at `from` does not).
fn segment_crossing(triangle: &WallTriangle, normal: DVec3, from: DVec3, to: DVec3) -> i32 {
    let [a, b, c] = triangle.corners;
    let direction = to - from;
    let (ab, ac) = (b - a, c - a);
    let pvec = direction.cross(ac);
    let determinant = ab.dot(pvec);
    if determinant == 0.0 {
        return 0;
    }
    let inverse = 1.0 / determinant;
    let tvec = from - a;
    let u = tvec.dot(pvec) * inverse;
    if !(0.0..=1.0).contains(&u) {
        return 0;
    }
    let qvec = tvec.cross(ab);
    let v = direction.dot(qvec) * inverse;
    if v < 0.0 || u + v > 1.0 {
        return 0;
    }
    let t = ac.dot(qvec) * inverse;
    if t <= 0.0 || t > 1.0 {
        return 0;
    }
    if direction.dot(normal) > 0.0 {
        -1
    } else {
        1
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use pancoat_geometry::triangle::{closest_point_on_triangle, TriangleRegion};
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn random_vector(rng: &mut ChaCha8Rng, scale: f64) -> DVec3 {
        DVec3::new(
            rng.gen_range(-1.0..1.0),
            rng.gen_range(-1.0..1.0),
            rng.gen_range(-1.0..1.0),
        ) * scale
    }

    /// Triangles of every shape (slivers and needles among them) 0.1 m
    /// from the origin, points about them at up to a few sphere radii:
    /// the single-precision filter never turns away a triangle closer
    /// than the distance asked (the reference is the closest point of the
    /// geometry crate, which its own tests check against a sampled
    /// triangle), and it does turn away triangles beyond it when the
    /// point lies over the face or off one edge, where the bound is the
    /// distance itself.
    #[test]
    fn the_planes_filter_keeps_every_triangle_within_reach() {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let radius_m = 0.0015;
        let slack_m = planes_slack_m(0.2);
        let (mut kept_close, mut dropped_far, mut far) = (0, 0, 0);
        for _ in 0..40_000 {
            let base = DVec3::new(0.1, -0.05, 0.07) + random_vector(&mut rng, 0.01);
            let third_size_m = rng.gen_range(1e-5..0.004);
            let corners = [
                base,
                base + random_vector(&mut rng, 0.004),
                base + random_vector(&mut rng, third_size_m),
            ];
            let normal = (corners[1] - corners[0])
                .cross(corners[2] - corners[0])
                .normalize_or_zero();
            let planes = TrianglePlanes::new(corners, normal);
            let p = corners[0] + random_vector(&mut rng, 0.006);
            let (q, region) = closest_point_on_triangle(p, corners);
            let distance_m = (q - p).length();
            let may = planes.may_come_within(&SplatPoint::new(p), radius_m as f32, slack_m);
            if distance_m < radius_m {
                assert!(may, "{corners:?}: {p} is {distance_m:e} m away");
                kept_close += 1;
            } else if distance_m > 1.001 * radius_m && !matches!(region, TriangleRegion::Vertex(_))
            {
                far += 1;
                dropped_far += usize::from(!may);
            }
        }
        assert!(kept_close > 1000, "only {kept_close} close cases");
        assert!(far > 10_000, "only {far} far cases");
        assert_eq!(
            dropped_far,
            far,
            "kept {} of {far} far triangles",
            far - dropped_far
        );
    }

    /// A degenerate triangle (its corners on a line) bounds nothing: the
    /// filter passes it to the closest-point test.
    #[test]
    fn a_degenerate_triangle_is_never_filtered_out() {
        let corners = [DVec3::ZERO, DVec3::X * 0.001, DVec3::X * 0.002];
        let planes = TrianglePlanes::new(corners, DVec3::ZERO);
        let p = SplatPoint::new(DVec3::new(0.0015, 0.0004, 0.0));
        assert!(planes.may_come_within(&p, 0.0005, 0.0));
    }
}
