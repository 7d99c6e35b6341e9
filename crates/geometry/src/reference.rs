//! Reference bodies that are not tablets, for checks against closed forms.

use glam::DVec3;

use crate::mesh::{Surface, TabletMesh};

/// A closed icosphere of radius `radius` (m), its icosahedron subdivided
/// `subdivisions` times with every vertex on the sphere; triangles above
/// z = 0 are tagged cap, the rest band. A reference body for tests of mass
/// properties (I = 2/5 m r^2) and of the spray models (Cauchy's theorem).
pub fn icosphere(radius: f64, subdivisions: usize) -> TabletMesh {
    let t = (1.0 + 5f64.sqrt()) / 2.0;
    let mut vertices: Vec<DVec3> = [
        (-1.0, t, 0.0),
        (1.0, t, 0.0),
        (-1.0, -t, 0.0),
        (1.0, -t, 0.0),
        (0.0, -1.0, t),
        (0.0, 1.0, t),
        (0.0, -1.0, -t),
        (0.0, 1.0, -t),
        (t, 0.0, -1.0),
        (t, 0.0, 1.0),
        (-t, 0.0, -1.0),
        (-t, 0.0, 1.0),
    ]
    .iter()
    .map(|&(x, y, z)| DVec3::new(x, y, z).normalize())
    .collect();
    let mut triangles: Vec<[u32; 3]> = vec![
        [0, 11, 5],
        [0, 5, 1],
        [0, 1, 7],
        [0, 7, 10],
        [0, 10, 11],
        [1, 5, 9],
        [5, 11, 4],
        [11, 10, 2],
        [10, 7, 6],
        [7, 1, 8],
        [3, 9, 4],
        [3, 4, 2],
        [3, 2, 6],
        [3, 6, 8],
        [3, 8, 9],
        [4, 9, 5],
        [2, 4, 11],
        [6, 2, 10],
        [8, 6, 7],
        [9, 8, 1],
    ];
    for _ in 0..subdivisions {
        let mut midpoints = std::collections::HashMap::new();
        let mut midpoint = |a: u32, b: u32, vertices: &mut Vec<DVec3>| -> u32 {
            *midpoints.entry((a.min(b), a.max(b))).or_insert_with(|| {
                vertices.push(((vertices[a as usize] + vertices[b as usize]) / 2.0).normalize());
                vertices.len() as u32 - 1
            })
        };
        let mut next = Vec::new();
        for [a, b, c] in triangles {
            let ab = midpoint(a, b, &mut vertices);
            let bc = midpoint(b, c, &mut vertices);
            let ca = midpoint(c, a, &mut vertices);
            next.extend([[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]);
        }
        triangles = next;
    }
    let vertices: Vec<DVec3> = vertices.iter().map(|v| *v * radius).collect();
    let tags = triangles
        .iter()
        .map(|t| {
            let centroid = t.iter().map(|&i| vertices[i as usize]).sum::<DVec3>();
            if centroid.z > 0.0 {
                Surface::Cap
            } else {
                Surface::Band
            }
        })
        .collect();
    TabletMesh {
        vertices,
        triangles,
        tags,
    }
}
