//! The coating run: one pass over the frames, every spray set-up at once,
//! accumulating thickness per tablet per triangle (Eq. 18) and ray hits.
//!
//! A [`Coater`] holds one running state per set-up: what it sprays with
//! (guns, zone grid, ID buffer) and what it has summed so far
//! (`SetupSums`). The private modules: `frame` sprays one frame into the
//! sums, `series` makes the frame's entry of the time series, `summary`
//! makes a set-up's results from its sums alone, and `timing` times the
//! stages.

mod frame;
mod series;
mod summary;
pub mod tablet_maps;
mod timing;

use pancoat_geometry::Pose;
use pancoat_trajectory::PanRecord;
use rayon::prelude::*;

use crate::analysis;
use crate::analysis::results::{CoatingResults, TimeSeries};
use crate::cap_band::{CapBand, PerRay};
use crate::coater::tablet_maps::{TabletMaps, TabletThickness};
use crate::image::raster::IdBuffer;
use crate::image::render_frame;
use crate::rays::{RayKind, TabletHit};
use crate::scene::Scene;
use crate::spray::setup::SpraySetup;
use crate::spray::zone::ZoneGrid;
use crate::CoatingError;

use frame::{FrameContext, Gun};
use summary::Run;
pub use timing::CoatTiming;

/// What the coating of a trajectory needs besides the set-ups and shapes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CoatingOptions {
    /// Time each frame stands for, Delta t of Eq. 18, s (the trajectory's
    /// frame interval).
    pub frame_interval_s: f64,
    /// The pan, when known (set-ups are checked against it; the cone's bed
    /// distance falls back to its wall).
    pub pan: Option<PanRecord>,
    /// How each tablet's per-triangle thickness is kept (see
    /// [`crate::coater::tablet_maps`]).
    pub tablet_maps: TabletMaps,
}

/// The tablets of each shape of a scene, and its main shape.
#[derive(Debug, Clone, PartialEq)]
struct ShapeCounts {
    /// Tablets of each shape.
    tablets: Vec<usize>,
    /// Index of the main shape: the one most tablets have (the first of
    /// those on a tie).
    main: usize,
}

impl ShapeCounts {
    fn of(scene: &Scene) -> Self {
        let mut tablets = vec![0usize; scene.shapes.len()];
        for &shape in &scene.tablet_shapes {
            tablets[shape as usize] += 1;
        }
        let main = (0..tablets.len())
            .max_by_key(|&s| (tablets[s], std::cmp::Reverse(s)))
            .unwrap_or(0);
        ShapeCounts { tablets, main }
    }

    /// Tablets of the main shape.
    fn main_tablets(&self) -> usize {
        self.tablets[self.main]
    }
}

/// The ray hits of one set-up: per shape and kind of ray, the rays that
/// met a cap and a band triangle (the m_c and m_b of Eq. 6).
#[derive(Debug, Clone, PartialEq)]
struct RayHits {
    /// Per shape.
    per_shape: Vec<PerRay<CapBand<u64>>>,
}

impl RayHits {
    fn new(shapes: usize) -> Self {
        RayHits {
            per_shape: vec![PerRay::default(); shapes],
        }
    }

    /// The cap and band hits of each kind of ray on `shape`.
    fn of_shape(&self, shape: usize) -> PerRay<CapBand<u64>> {
        self.per_shape[shape]
    }

    /// Counts every hit of `hits` (rays of `kind`) on its tablet's shape and
    /// surface.
    fn tally(&mut self, scene: &Scene, kind: RayKind, hits: &[Option<TabletHit>]) {
        for hit in hits.iter().flatten() {
            let shape = scene.tablet_shapes[hit.tablet as usize] as usize;
            let is_cap = scene.shapes[shape].is_cap[hit.triangle as usize];
            *self.per_shape[shape][kind].surface_mut(is_cap) += 1;
        }
    }
}

/// What one set-up has summed over the frames so far: all its results are
/// made of (by [`summary`]).
#[derive(Debug)]
struct SetupSums {
    /// h_ij per global triangle ID, m (when kept).
    thickness_m: TabletThickness,
    /// Per shape, sum over its tablets of h_ij (N times Eq. 19's h_j).
    shape_sums_m: Vec<Vec<f64>>,
    /// Without the per-tablet map: per shape, the sums of h_ij over each
    /// quarter (`k mod 4`, k the tablet's place within its shape) of its
    /// tablets, for the split of the average tablet's Eq. 9.
    quarter_sums_m: Option<Vec<[Vec<f64>; 4]>>,
    /// Each tablet's coating volume, m^3.
    tablet_volume_m3: Vec<f64>,
    /// The part of each tablet's coating volume on its cap, m^3.
    tablet_cap_volume_m3: Vec<f64>,
    /// Each tablet's visits to the zone.
    visits: analysis::VisitTally,
    /// The rays' cap and band hits.
    hits: RayHits,
    /// Volume deposited on tablets, m^3.
    deposited_m3: f64,
    /// Volume sprayed (n_p V_p dt per frame and gun), m^3.
    sprayed_m3: f64,
    /// Volume that hit no tablet, m^3.
    missed_m3: f64,
    /// One entry per frame.
    series: TimeSeries,
}

impl SetupSums {
    /// Nothing summed yet, for the tablets of `scene`, the thickness map
    /// kept as `maps` asks.
    fn new(scene: &Scene, maps: TabletMaps) -> Self {
        let tablets = scene.tablet_count();
        let zeros = |count: usize| vec![0.0; count];
        let map_is_off = maps.resolved(scene.total_triangles()) == TabletMaps::Off;
        SetupSums {
            thickness_m: TabletThickness::new(maps, scene.total_triangles()),
            shape_sums_m: (scene.shapes.iter())
                .map(|s| zeros(s.triangle_count()))
                .collect(),
            quarter_sums_m: map_is_off.then(|| {
                (scene.shapes.iter())
                    .map(|s| std::array::from_fn(|_| zeros(s.triangle_count())))
                    .collect()
            }),
            tablet_volume_m3: zeros(tablets),
            tablet_cap_volume_m3: zeros(tablets),
            visits: analysis::VisitTally::new(tablets),
            hits: RayHits::new(scene.shapes.len()),
            deposited_m3: 0.0,
            sprayed_m3: 0.0,
            missed_m3: 0.0,
            series: TimeSeries::default(),
        }
    }
}

/// The running state of one spray set-up.
#[derive(Debug)]
struct SetupState {
    setup: SpraySetup,
    /// One per gun (the set-up's own geometry, moved along the axis).
    guns: Vec<Gun>,
    grid: ZoneGrid,
    /// The spray pattern's weight per pixel (`None`: uniform).
    pattern: Option<Vec<f64>>,
    buffer: IdBuffer,
    /// The zone's (triangle ID, pixel) pairs of a frame (reused).
    scratch: Vec<(u32, u32)>,
    sums: SetupSums,
    timing: CoatTiming,
}

impl SetupState {
    fn new(setup: SpraySetup, scene: &Scene, maps: TabletMaps) -> Result<Self, CoatingError> {
        let grid = setup.zone_grid();
        let pattern = setup.pattern_weights(&grid)?;
        let guns = setup.gun_geometries().into_iter().map(Gun::at).collect();
        Ok(SetupState {
            buffer: IdBuffer::new(grid.width, grid.height),
            grid,
            pattern,
            guns,
            setup,
            scratch: Vec::new(),
            sums: SetupSums::new(scene, maps),
            timing: CoatTiming::default(),
        })
    }
}

/// Coats tablets frame by frame for any number of spray set-ups.
#[derive(Debug)]
pub struct Coater {
    scene: Scene,
    states: Vec<SetupState>,
    options: CoatingOptions,
    frames: usize,
    shapes: ShapeCounts,
}

impl Coater {
    /// A coater for `scene` and `setups` (each validated against the pan).
    pub fn new(
        scene: Scene,
        setups: Vec<SpraySetup>,
        options: CoatingOptions,
    ) -> Result<Self, CoatingError> {
        if setups.is_empty() {
            return Err(CoatingError::NoSetup);
        }
        if !(options.frame_interval_s.is_finite() && options.frame_interval_s > 0.0) {
            return Err(CoatingError::InvalidFrameInterval {
                value: options.frame_interval_s,
            });
        }
        for setup in &setups {
            setup.validate(options.pan.as_ref())?;
        }
        let states = setups
            .into_iter()
            .map(|setup| SetupState::new(setup, &scene, options.tablet_maps))
            .collect::<Result<_, _>>()?;
        Ok(Coater {
            shapes: ShapeCounts::of(&scene),
            scene,
            states,
            options,
            frames: 0,
        })
    }

    /// The scene.
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// Frames added so far.
    pub fn frames(&self) -> usize {
        self.frames
    }

    /// h_ij of set-up `setup` per global triangle ID (Eq. 13), m; `None`
    /// when the per-tablet maps are not kept (`CoatingOptions::tablet_maps`).
    pub fn thickness(&self, setup: usize) -> Option<Vec<f64>> {
        self.states[setup].sums.thickness_m.all()
    }

    /// Whether each tablet's per-triangle thickness is kept.
    pub fn keeps_tablet_maps(&self) -> bool {
        self.states
            .first()
            .is_none_or(|state| state.sums.thickness_m.is_kept())
    }

    /// The spray set-ups, in the order given.
    pub fn setups(&self) -> impl Iterator<Item = &SpraySetup> {
        self.states.iter().map(|state| &state.setup)
    }

    /// The zone grid of set-up `setup`.
    pub fn grid(&self, setup: usize) -> &ZoneGrid {
        &self.states[setup].grid
    }

    /// Sprays one frame: the image method deposits by Eq. 18 and the ray
    /// sampler counts cap and band hits, for every set-up. Refuses a frame
    /// with the wrong number of poses or a non-finite one.
    pub fn add_frame(&mut self, time_s: f64, poses: &[Pose]) -> Result<(), CoatingError> {
        self.scene.check_poses(self.frames, time_s, poses)?;
        let context = FrameContext {
            scene: &self.scene,
            options: &self.options,
            shapes: &self.shapes,
            frame: self.frames,
            time_s,
            poses,
        };
        self.states
            .par_iter_mut()
            .for_each(|state| state.spray(&context));
        self.frames += 1;
        Ok(())
    }

    /// Seconds spent in each part of coating so far, summed over set-ups.
    pub fn timing(&self) -> CoatTiming {
        self.states
            .iter()
            .fold(CoatTiming::default(), |sum, state| sum.plus(state.timing))
    }

    /// Renders the ID image of set-up `setup` for `poses` without depositing
    /// (for inspection, e.g. [`crate::image::id_png::write_id_png`]).
    pub fn id_image(
        &self,
        setup: usize,
        poses: &[Pose],
    ) -> Result<(IdBuffer, ZoneGrid), CoatingError> {
        self.scene.check_poses(self.frames, f64::NAN, poses)?;
        let state = &self.states[setup];
        let mut buffer = IdBuffer::new(state.grid.width, state.grid.height);
        let gun = &state.guns[0];
        let bed = state.frame_bed_distance(gun, &self.scene, &self.options, poses);
        let (geometry, bed) = state.placed(gun, bed);
        if let Some(view) = state.image_view(&geometry, bed) {
            render_frame(&mut buffer, &state.grid, &view, &self.scene, poses);
        }
        Ok((buffer, state.grid.clone()))
    }

    /// For every spray in which the bed reached the nozzle so far, one
    /// warning naming it ([`crate::NozzleClearance::warning`]).
    pub fn nozzle_warnings(&self) -> Vec<String> {
        let mut sprays: Vec<SpraySetup> = Vec::new();
        let mut warnings: Vec<String> = Vec::new();
        for state in &self.states {
            // One warning per spray: set-ups that differ only in their
            // resolution (pixels, rays, the rays' seed; e.g. the ray-count
            // study's copies of a set-up) are the same nozzle, said once,
            // by the first of them.
            let spray = SpraySetup {
                pixels_across: 0,
                rays_per_frame: 0,
                seed: 0,
                ..state.setup.clone()
            };
            if sprays.contains(&spray) {
                continue;
            }
            let label = state.setup.label();
            let clearance =
                summary::nozzle_clearance(&state.setup, &state.grid, &state.sums.series);
            if let Some(text) = clearance.warning(self.frames, &label) {
                warnings.push(text);
            }
            sprays.push(spray);
        }
        warnings
    }

    /// The results so far.
    pub fn results(&self) -> CoatingResults {
        let run = Run {
            scene: &self.scene,
            shapes: &self.shapes,
            dt_s: self.options.frame_interval_s,
        };
        CoatingResults {
            frames: self.frames,
            frame_interval_s: self.options.frame_interval_s,
            tablets: self.scene.tablet_count(),
            setups: (self.states.iter())
                .map(|state| summary::setup_result(&state.sums, &state.setup, &state.grid, run))
                .collect(),
        }
    }
}
