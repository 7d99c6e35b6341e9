//! The tablets of a trajectory: which shape each one has, and the global
//! triangle IDs of Eq. 13.

pub mod bvh;
pub mod model;

use pancoat_geometry::Pose;

use crate::scene::model::ShapeModel;
use crate::CoatingError;

/// Shapes and the shape of each tablet, with the ID offsets of Eq. 13.
#[derive(Debug, Clone)]
pub struct Scene {
    /// The shapes.
    pub shapes: Vec<ShapeModel>,
    /// Shape index of each tablet.
    pub tablet_shapes: Vec<u32>,
    /// ID of the first triangle of each tablet, and the total at the end.
    id_offsets: Vec<u32>,
    /// Each tablet's place among its shape's tablets, mod 4.
    quarters: Vec<u8>,
}

impl Scene {
    /// A scene, refusing tablets that name an unknown shape and more
    /// triangles in all than a `u32` ID can number.
    pub fn new(shapes: Vec<ShapeModel>, tablet_shapes: Vec<u32>) -> Result<Self, CoatingError> {
        let mut id_offsets = Vec::with_capacity(tablet_shapes.len() + 1);
        let mut total: u64 = 0;
        for (tablet, &shape) in tablet_shapes.iter().enumerate() {
            let model = shapes
                .get(shape as usize)
                .ok_or(CoatingError::UnknownShape {
                    tablet,
                    shape,
                    count: shapes.len(),
                })?;
            id_offsets.push(total as u32);
            total += model.triangle_count() as u64;
            if total >= u32::MAX as u64 {
                return Err(CoatingError::InvalidShape {
                    name: model.name.clone(),
                    problem: format!(
                        "{} tablets hold more than 2^32 - 1 triangles in all; use a coarser mesh",
                        tablet_shapes.len()
                    ),
                });
            }
        }
        id_offsets.push(total as u32);
        let mut seen = vec![0usize; shapes.len()];
        let quarters = (tablet_shapes.iter())
            .map(|&shape| {
                let place = seen[shape as usize];
                seen[shape as usize] += 1;
                (place % 4) as u8
            })
            .collect();
        Ok(Scene {
            shapes,
            tablet_shapes,
            id_offsets,
            quarters,
        })
    }

    /// The quarter (0 to 3) a tablet falls in: its place among the tablets
    /// of its shape, mod 4 (the halves of the average tablet's Eq. 9 split).
    pub fn quarter_of(&self, tablet: usize) -> usize {
        usize::from(self.quarters[tablet])
    }

    /// Number of tablets.
    pub fn tablet_count(&self) -> usize {
        self.tablet_shapes.len()
    }

    /// Triangles of all tablets together.
    pub fn total_triangles(&self) -> usize {
        self.id_offsets.last().copied().unwrap_or(0) as usize
    }

    /// The shape of `tablet`.
    pub fn shape_of(&self, tablet: usize) -> &ShapeModel {
        &self.shapes[self.tablet_shapes[tablet] as usize]
    }

    /// The ID of triangle `triangle` of tablet `tablet`: p_ij = i N_p + j
    /// (Eq. 13) for one shape; with several shapes, the triangles of all
    /// earlier tablets plus j.
    pub fn global_id(&self, tablet: usize, triangle: usize) -> u32 {
        self.id_offsets[tablet] + triangle as u32
    }

    /// The (tablet, triangle) of a global ID (the inverse of Eq. 13).
    pub fn locate(&self, id: u32) -> (usize, usize) {
        let tablet = self.id_offsets.partition_point(|&offset| offset <= id) - 1;
        (tablet, (id - self.id_offsets[tablet]) as usize)
    }

    /// Refuses a frame whose pose count is wrong or whose poses are not finite.
    pub fn check_poses(
        &self,
        frame: usize,
        time_s: f64,
        poses: &[Pose],
    ) -> Result<(), CoatingError> {
        if poses.len() != self.tablet_count() {
            return Err(CoatingError::PoseCount {
                frame,
                time_s,
                got: poses.len(),
                expected: self.tablet_count(),
            });
        }
        for (tablet, pose) in poses.iter().enumerate() {
            let orientation = pose.orientation;
            let finite = pose.position.is_finite()
                && orientation.is_finite()
                && orientation.length_squared() > 0.0;
            if !finite {
                return Err(CoatingError::NonFinitePose {
                    frame,
                    time_s,
                    tablet,
                    position: format!("{:?}", pose.position.to_array()),
                    orientation: format!("{:?}", orientation.to_array()),
                });
            }
        }
        Ok(())
    }
}
