//! A bounding volume hierarchy (axis-aligned boxes) over one shape's
//! triangles, built once per shape in the tablet frame, for the ray sampler
//! (Section 3.3): first triangle hit along a ray.

use glam::DVec3;

/// Triangles per leaf at most.
const LEAF_SIZE: usize = 4;

/// A node: its box and either two children or a run of triangles.
#[derive(Debug, Clone, Copy)]
struct Node {
    low: DVec3,
    high: DVec3,
    /// For a leaf, the first entry in `order`; else the left child's index
    /// (the right child is `first + 1`).
    first: u32,
    /// Triangles in the leaf, 0 for an inner node.
    count: u32,
}

/// The hierarchy over a triangle list (corner positions, m).
#[derive(Debug, Clone)]
pub struct Bvh {
    nodes: Vec<Node>,
    order: Vec<u32>,
    triangles: Vec<[DVec3; 3]>,
}

/// The nearest hit of a ray: distance along the (unit) ray and the triangle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RayHit {
    /// Ray parameter at the hit (distance, for a unit direction), m.
    pub distance_m: f64,
    /// Index of the triangle hit.
    pub triangle: u32,
}

/// The parameter t at which the ray `origin + t direction` crosses the
/// triangle's front face (Moller-Trumbore), if it does with t in (0, t_max).
/// Back faces (normal along the ray) are not hit, as in the image method.
pub fn ray_triangle(
    origin: DVec3,
    direction: DVec3,
    [a, b, c]: [DVec3; 3],
    t_max: f64,
) -> Option<f64> {
    let edge1 = b - a;
    let edge2 = c - a;
    let p = direction.cross(edge2);
    let determinant = edge1.dot(p);
    if determinant <= 1e-30 {
        return None;
    }
    let inverse = 1.0 / determinant;
    let s = origin - a;
    let u = s.dot(p) * inverse;
    if !(0.0..=1.0).contains(&u) {
        return None;
    }
    let q = s.cross(edge1);
    let v = direction.dot(q) * inverse;
    if v < 0.0 || u + v > 1.0 {
        return None;
    }
    let t = edge2.dot(q) * inverse;
    (t > 0.0 && t < t_max).then_some(t)
}

/// The parameter interval in which the ray meets the box, if it does before `t_max`.
fn ray_box(
    origin: DVec3,
    inverse_direction: DVec3,
    low: DVec3,
    high: DVec3,
    t_max: f64,
) -> Option<f64> {
    let t1 = (low - origin) * inverse_direction;
    let t2 = (high - origin) * inverse_direction;
    let near = t1.min(t2).max_element().max(0.0);
    let far = t1.max(t2).min_element().min(t_max);
    (near <= far).then_some(near)
}

impl Bvh {
    /// Builds the hierarchy by median splits along the longest axis of the
    /// triangle centroids' box.
    pub fn build(triangles: Vec<[DVec3; 3]>) -> Self {
        let mut bvh = Bvh {
            nodes: Vec::with_capacity(2 * triangles.len() / LEAF_SIZE + 2),
            order: (0..triangles.len() as u32).collect(),
            triangles,
        };
        bvh.nodes.push(bvh.leaf(0, bvh.order.len()));
        bvh.split(0);
        bvh
    }

    fn leaf(&self, first: usize, count: usize) -> Node {
        let mut low = DVec3::splat(f64::INFINITY);
        let mut high = DVec3::splat(f64::NEG_INFINITY);
        for &index in &self.order[first..first + count] {
            for corner in self.triangles[index as usize] {
                low = low.min(corner);
                high = high.max(corner);
            }
        }
        Node {
            low,
            high,
            first: first as u32,
            count: count as u32,
        }
    }

    fn centroid(&self, index: u32) -> DVec3 {
        let [a, b, c] = self.triangles[index as usize];
        (a + b + c) / 3.0
    }

    fn split(&mut self, node_index: usize) {
        let node = self.nodes[node_index];
        let (first, count) = (node.first as usize, node.count as usize);
        if count <= LEAF_SIZE {
            return;
        }
        let mut low = DVec3::splat(f64::INFINITY);
        let mut high = DVec3::splat(f64::NEG_INFINITY);
        for &index in &self.order[first..first + count] {
            low = low.min(self.centroid(index));
            high = high.max(self.centroid(index));
        }
        let axis = (high - low).max_position();
        let mut slice = self.order[first..first + count].to_vec();
        slice.sort_by(|&i, &j| {
            self.centroid(i)[axis]
                .total_cmp(&self.centroid(j)[axis])
                .then(i.cmp(&j))
        });
        self.order[first..first + count].copy_from_slice(&slice);
        let half = count / 2;
        let left = self.nodes.len();
        let left_node = self.leaf(first, half);
        let right_node = self.leaf(first + half, count - half);
        self.nodes.push(left_node);
        self.nodes.push(right_node);
        self.nodes[node_index].first = left as u32;
        self.nodes[node_index].count = 0;
        self.split(left);
        self.split(left + 1);
    }

    /// The nearest front-face hit of `origin + t direction` with t in (0, `t_max`).
    pub fn first_hit(&self, origin: DVec3, direction: DVec3, t_max: f64) -> Option<RayHit> {
        let inverse_direction = direction.recip();
        let mut best: Option<RayHit> = None;
        let mut limit = t_max;
        let mut stack = [0u32; 64];
        let mut depth = 1;
        while depth > 0 {
            depth -= 1;
            let node = self.nodes[stack[depth] as usize];
            if ray_box(origin, inverse_direction, node.low, node.high, limit).is_none() {
                continue;
            }
            if node.count > 0 {
                for &index in &self.order[node.first as usize..(node.first + node.count) as usize] {
                    if let Some(t) =
                        ray_triangle(origin, direction, self.triangles[index as usize], limit)
                    {
                        limit = t;
                        best = Some(RayHit {
                            distance_m: t,
                            triangle: index,
                        });
                    }
                }
            } else if depth + 2 <= stack.len() {
                stack[depth] = node.first + 1;
                stack[depth + 1] = node.first;
                depth += 2;
            }
        }
        best
    }

    /// Number of triangles.
    pub fn triangle_count(&self) -> usize {
        self.triangles.len()
    }
}
