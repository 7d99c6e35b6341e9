//! The coating run: one pass over the frames, every spray set-up at once,
//! accumulating thickness per tablet per triangle (Eq. 18) and ray hits.

use std::time::Instant;

use pancoat_geometry::Pose;
use pancoat_trajectory::PanRecord;
use rayon::prelude::*;

use crate::analysis;
use crate::bed::bed_distance;
use crate::cap_band::{CapBand, PerRay};
use crate::clearance::{frame_clearance, FrameClearance, NozzleClearance};
use crate::image::{
    count_zone_pixels, render_frame, render_frame_timed, PixelCounts, RenderTiming,
};
use crate::raster::IdBuffer;
use crate::rays::{random_zone_points, trace_zone_rays, RayKind, TabletHit};
use crate::results::{
    AverageTablet, AverageTabletSpread, CoatingResults, SetupResult, ShapeSummary, TabletCoating,
    TimeSeries, Uncertainty, BLOCKS,
};
use crate::rng::SplitMix64;
use crate::scene::Scene;
use crate::setup::{Projection, SprayGeometry, SpraySetup};
use crate::tablet_maps::{TabletMaps, TabletThickness};
use crate::view::View;
use crate::zone::ZoneGrid;
use crate::CoatingError;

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
    /// [`crate::tablet_maps`]).
    pub tablet_maps: TabletMaps,
}

/// What every set-up needs to spray one frame.
#[derive(Debug, Clone, Copy)]
struct FrameContext<'a> {
    scene: &'a Scene,
    options: &'a CoatingOptions,
    /// Frame index (the ray sampler's stream).
    frame: usize,
    time_s: f64,
    poses: &'a [Pose],
    /// Index of the main shape (the one most tablets have).
    main: usize,
    /// Tablets of the main shape.
    main_tablets: usize,
}

/// What one frame put into the zone, for the time series.
#[derive(Debug, Clone, Copy)]
struct FrameTally {
    cap_pixels: u64,
    band_pixels: u64,
    tablets_in_zone: usize,
    bed_distance_m: Option<f64>,
    clearance: FrameClearance,
    pixels_behind_nozzle_plane: u64,
    /// The rays of each kind of the frame on the cap and band of the main
    /// shape.
    ray_hits: PerRay<CapBand<u64>>,
}

/// The ray hits of one set-up: per shape and kind of ray, the rays that
/// met a cap and a band triangle (the m_c and m_b of Eq. 6).
#[derive(Debug, Clone)]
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

/// A shape's ratios at one time (Eqs. 4, 6, 9, 12, 19-21), from the sums so
/// far.
#[derive(Debug, Clone, Copy)]
struct ShapeRatios {
    /// beta (Eq. 11).
    beta: f64,
    /// mu_c / mu_b.
    thickness_ratio: f64,
    /// alpha (Eq. 4).
    projected_area_ratio: f64,
    /// Cap and band ray hits (m_c and m_b of Eq. 6) per kind of ray.
    hits: PerRay<CapBand<u64>>,
    /// m_c / m_b (Eq. 6) per kind of ray.
    sample_ratios: PerRay<f64>,
    /// Eq. 9 of the average tablet.
    rsd_average_tablet: f64,
    /// Eq. 12.
    rsd_cap_band: f64,
    /// CoV of the tablets' coating volumes.
    inter_tablet_cov: f64,
    /// Coating on the shape's tablets, m^3.
    coating_volume_m3: f64,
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
    /// h_ij per global triangle ID, m (when kept).
    thickness_m: TabletThickness,
    /// Per shape, sum over its tablets of h_ij (N times Eq. 19's h_j).
    shape_sums_m: Vec<Vec<f64>>,
    /// Without the per-tablet map: per shape, the sums of h_ij over each
    /// quarter (`k mod 4`, k the tablet's place within its shape) of its
    /// tablets, for the split of the average tablet's Eq. 9.
    quarter_sums_m: Option<Vec<[Vec<f64>; 4]>>,
    tablet_volume_m3: Vec<f64>,
    /// The part of each tablet's coating volume on its cap, m^3.
    tablet_cap_volume_m3: Vec<f64>,
    visits: analysis::VisitTally,
    hits: RayHits,
    deposited_m3: f64,
    sprayed_m3: f64,
    missed_m3: f64,
    series: TimeSeries,
    timing: CoatTiming,
}

/// One gun of a set-up: where it sprays from, and the bed distance it found
/// last (the fallback of a frame whose spray axis meets nothing).
#[derive(Debug)]
struct Gun {
    geometry: SprayGeometry,
    last_bed_distance_m: Option<f64>,
}

/// What the guns of a set-up put into their zones in one frame, summed
/// over the guns.
#[derive(Debug, Default)]
struct GunSums {
    cap_pixels: u64,
    band_pixels: u64,
    tablets_in_zone: Vec<usize>,
    pixels_behind_nozzle_plane: u64,
}

/// Seconds spent in each part of coating, summed over frames and set-ups
/// (set-ups run side by side, so the sum may exceed the wall time).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct CoatTiming {
    /// The image method's rendering: culling, transform, rasterisation.
    pub render: RenderTiming,
    /// Counting the zone's pixels per triangle and depositing (Eq. 18), s.
    pub counting_s: f64,
    /// The ray sampler, s.
    pub rays_s: f64,
    /// Bed distance, nozzle clearance and the time series, s.
    pub other_s: f64,
}

impl CoatTiming {
    fn plus(self, other: CoatTiming) -> CoatTiming {
        CoatTiming {
            render: self.render.plus(other.render),
            counting_s: self.counting_s + other.counting_s,
            rays_s: self.rays_s + other.rays_s,
            other_s: self.other_s + other.other_s,
        }
    }
}

/// Coats tablets frame by frame for any number of spray set-ups.
#[derive(Debug)]
pub struct Coater {
    scene: Scene,
    states: Vec<SetupState>,
    options: CoatingOptions,
    frames: usize,
    main_shape: usize,
    shape_tablet_counts: Vec<usize>,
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
        let mut shape_tablet_counts = vec![0usize; scene.shapes.len()];
        for &shape in &scene.tablet_shapes {
            shape_tablet_counts[shape as usize] += 1;
        }
        let main_shape = (0..scene.shapes.len())
            .max_by_key(|&s| (shape_tablet_counts[s], std::cmp::Reverse(s)))
            .unwrap_or(0);
        let states = setups
            .into_iter()
            .map(|setup| SetupState::new(setup, &scene, options.tablet_maps))
            .collect::<Result<_, _>>()?;
        Ok(Coater {
            scene,
            states,
            options,
            frames: 0,
            main_shape,
            shape_tablet_counts,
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
        self.states[setup].thickness_m.all()
    }

    /// Whether each tablet's per-triangle thickness is kept.
    pub fn keeps_tablet_maps(&self) -> bool {
        self.states
            .first()
            .is_none_or(|state| state.thickness_m.is_kept())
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
            frame: self.frames,
            time_s,
            poses,
            main: self.main_shape,
            main_tablets: self.shape_tablet_counts[self.main_shape],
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
    /// (for inspection, e.g. [`crate::id_png::write_id_png`]).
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
    /// warning naming it ([`NozzleClearance::warning`]).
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
            if let Some(text) = state.nozzle_clearance().warning(self.frames, &label) {
                warnings.push(text);
            }
            sprays.push(spray);
        }
        warnings
    }

    /// The results so far.
    pub fn results(&self) -> CoatingResults {
        CoatingResults {
            frames: self.frames,
            frame_interval_s: self.options.frame_interval_s,
            tablets: self.scene.tablet_count(),
            setups: self.states.iter().map(|s| s.result(self)).collect(),
        }
    }
}

impl SetupState {
    fn new(setup: SpraySetup, scene: &Scene, maps: TabletMaps) -> Result<Self, CoatingError> {
        let geometry = setup.geometry();
        let grid = ZoneGrid::new(
            geometry.semi_major_m,
            geometry.semi_minor_m,
            setup.pixels_across,
            setup.pixels_down(),
        );
        let pattern = setup.pattern_weights(&grid)?;
        let guns = setup
            .gun_geometries()
            .into_iter()
            .map(|geometry| Gun {
                geometry,
                last_bed_distance_m: None,
            })
            .collect();
        let tablets = scene.tablet_count();
        Ok(SetupState {
            buffer: IdBuffer::new(grid.width, grid.height),
            grid,
            pattern,
            guns,
            setup,
            scratch: Vec::new(),
            thickness_m: TabletThickness::new(maps, scene.total_triangles()),
            shape_sums_m: scene
                .shapes
                .iter()
                .map(|s| vec![0.0; s.triangle_count()])
                .collect(),
            quarter_sums_m: (maps.resolved(scene.total_triangles()) == TabletMaps::Off).then(
                || {
                    (scene.shapes.iter())
                        .map(|s| std::array::from_fn(|_| vec![0.0; s.triangle_count()]))
                        .collect()
                },
            ),
            tablet_volume_m3: vec![0.0; tablets],
            tablet_cap_volume_m3: vec![0.0; tablets],
            visits: analysis::VisitTally::new(tablets),
            hits: RayHits::new(scene.shapes.len()),
            deposited_m3: 0.0,
            sprayed_m3: 0.0,
            missed_m3: 0.0,
            series: TimeSeries::default(),
            timing: CoatTiming::default(),
        })
    }

    /// The bed distance of `gun` for this frame: fixed, else its spray
    /// axis's first tablet hit, else the pan wall, else the last frame's.
    fn frame_bed_distance(
        &self,
        gun: &Gun,
        scene: &Scene,
        options: &CoatingOptions,
        poses: &[Pose],
    ) -> Option<f64> {
        let geometry = &gun.geometry;
        geometry
            .bed_distance_m
            .or_else(|| bed_distance(geometry, scene, poses, options.pan.as_ref()))
            .or(gun.last_bed_distance_m)
    }

    fn image_view(&self, geometry: &SprayGeometry, bed_distance_m: Option<f64>) -> Option<View> {
        View::of(self.setup.image_projection, *geometry, bed_distance_m)
    }

    /// Where `gun` sprays from this frame, and its distance to the bed: at
    /// its nozzle, or with `gun_to_bed_mm` moved along the spray axis to
    /// stand that far before the bed found from its nozzle (`bed`), never
    /// behind the nozzle.
    fn placed(&self, gun: &Gun, bed: Option<f64>) -> (SprayGeometry, Option<f64>) {
        let (Some(wanted_mm), Some(found)) = (self.setup.gun_to_bed_mm, bed) else {
            return (gun.geometry, bed);
        };
        let shift = (found - wanted_mm * 1e-3).max(0.0);
        let geometry = SprayGeometry {
            nozzle_m: gun.geometry.nozzle_m + gun.geometry.direction * shift,
            ..gun.geometry
        };
        (geometry, Some(found - shift))
    }

    /// Sprays one frame with every gun of the set-up (their deposits add
    /// up), then tallies the frame.
    fn spray(&mut self, context: &FrameContext) {
        let (scene, poses) = (context.scene, context.poses);
        let mut sums = GunSums::default();
        let mut render = RenderTiming::default();
        let (mut counting_s, mut rays_s, mut other_s) = (0.0, 0.0, 0.0);
        let hits_before = self.hits.of_shape(context.main);
        let mut first_bed = None;
        let mut clearance: Option<FrameClearance> = None;
        for g in 0..self.guns.len() {
            let begun = Instant::now();
            let found = self.frame_bed_distance(&self.guns[g], scene, context.options, poses);
            let gun = &mut self.guns[g];
            gun.last_bed_distance_m = found.or(gun.last_bed_distance_m);
            let (geometry, bed) = self.placed(&self.guns[g], found);
            if g == 0 {
                first_bed = bed;
            }
            let started = Instant::now();
            let mut gun_render = RenderTiming::default();
            let counts = self.gun_pixels(&geometry, bed, context, &mut gun_render);
            let dt_s = context.options.frame_interval_s;
            self.deposit(scene, &counts, dt_s, context.main, &mut sums);
            let counted = Instant::now();
            self.sample_rays(g, &geometry, context, bed);
            let traced = Instant::now();
            let gun_clearance = frame_clearance(
                &geometry,
                scene,
                poses,
                self.setup.nozzle_clearance_mm * 1e-3,
            );
            clearance = Some(match clearance {
                Some(sum) => sum.with(gun_clearance),
                None => gun_clearance,
            });
            let rendered_s = gun_render.culling_s + gun_render.transform_s + gun_render.raster_s;
            render = render.plus(gun_render);
            counting_s += ((counted - started).as_secs_f64() - rendered_s).max(0.0);
            rays_s += (traced - counted).as_secs_f64();
            other_s += (started - begun).as_secs_f64() + traced.elapsed().as_secs_f64();
        }
        sums.tablets_in_zone.sort_unstable();
        sums.tablets_in_zone.dedup();
        self.visits.record_frame(&sums.tablets_in_zone);
        let ray_hits = self.hits.of_shape(context.main) - hits_before;
        let frame = FrameTally {
            cap_pixels: sums.cap_pixels,
            band_pixels: sums.band_pixels,
            tablets_in_zone: sums.tablets_in_zone.len(),
            bed_distance_m: first_bed,
            clearance: clearance.unwrap_or_default(),
            pixels_behind_nozzle_plane: sums.pixels_behind_nozzle_plane,
            ray_hits,
        };
        let recording = Instant::now();
        self.record(context, frame);
        let timing = CoatTiming {
            render,
            counting_s,
            rays_s,
            other_s: other_s + recording.elapsed().as_secs_f64(),
        };
        self.timing = self.timing.plus(timing);
    }

    /// The image method for a gun at `geometry` at this frame: the zone's
    /// pixels per triangle (with the pattern's weights).
    fn gun_pixels(
        &mut self,
        geometry: &SprayGeometry,
        bed: Option<f64>,
        context: &FrameContext,
        render: &mut RenderTiming,
    ) -> PixelCounts {
        let (scene, poses) = (context.scene, context.poses);
        match self.image_view(geometry, bed) {
            Some(view) => {
                render_frame_timed(&mut self.buffer, &self.grid, &view, scene, poses, render);
                count_zone_pixels(
                    &self.buffer,
                    &self.grid,
                    &mut self.scratch,
                    self.pattern.as_deref(),
                )
            }
            None => PixelCounts {
                per_triangle: Vec::new(),
                per_triangle_weight: Vec::new(),
                missed: self.grid.pixels_in_zone,
                missed_weight: self.grid.pixels_in_zone as f64,
                behind_nozzle_plane: 0,
            },
        }
    }

    /// Eq. 18 for every triangle that holds pixels of one gun (their
    /// pattern weight for a non-uniform spray), adding the main shape's cap
    /// and band pixels, the tablets in the zone and the pixels behind the
    /// nozzle plane to the frame's `sums`.
    fn deposit(
        &mut self,
        scene: &Scene,
        counts: &PixelCounts,
        dt_s: f64,
        main: usize,
        sums: &mut GunSums,
    ) {
        let rate = self.setup.volume_rate_per_pixel_m3_s;
        let pixel_volume_m3 = rate * dt_s;
        for (&(id, pixels), &weight) in counts.per_triangle.iter().zip(&counts.per_triangle_weight)
        {
            let (tablet, triangle) = scene.locate(id);
            let shape_index = scene.tablet_shapes[tablet] as usize;
            let shape = &scene.shapes[shape_index];
            let increment = analysis::thickness_increment(
                weight,
                rate,
                dt_s,
                shape.triangle_areas_m2[triangle],
            );
            self.thickness_m.add(id as usize, increment);
            self.shape_sums_m[shape_index][triangle] += increment;
            if let Some(quarters) = &mut self.quarter_sums_m {
                quarters[shape_index][scene.quarter_of(tablet)][triangle] += increment;
            }
            let volume = weight * pixel_volume_m3;
            self.tablet_volume_m3[tablet] += volume;
            if shape.is_cap[triangle] {
                self.tablet_cap_volume_m3[tablet] += volume;
            }
            self.deposited_m3 += volume;
            if shape_index == main {
                if shape.is_cap[triangle] {
                    sums.cap_pixels += pixels as u64;
                } else {
                    sums.band_pixels += pixels as u64;
                }
            }
            if sums.tablets_in_zone.last() != Some(&tablet) {
                sums.tablets_in_zone.push(tablet);
            }
        }
        self.sprayed_m3 += self.grid.pixels_in_zone as f64 * pixel_volume_m3;
        self.missed_m3 += counts.missed_weight * pixel_volume_m3;
        sums.pixels_behind_nozzle_plane += counts.behind_nozzle_plane;
    }

    /// Casts `rays_per_frame` rays of each kind through gun `g`'s zone
    /// (seeded per set-up, gun and frame; uniformly over the zone whatever
    /// the pattern: the rays sample what the zone shows).
    fn sample_rays(
        &mut self,
        g: usize,
        geometry: &SprayGeometry,
        context: &FrameContext,
        bed: Option<f64>,
    ) {
        let (scene, poses, frame) = (context.scene, context.poses, context.frame);
        let count = self.setup.rays_per_frame as usize;
        if count == 0 {
            return;
        }
        let geometry = *geometry;
        let (a, b) = (geometry.semi_major_m, geometry.semi_minor_m);
        for (k, kind) in RayKind::ALL.into_iter().enumerate() {
            let Some(view) = View::of(kind.projection(), geometry, bed) else {
                continue;
            };
            let seed = self.setup.seed ^ ((g as u64) << 40);
            let mut rng = SplitMix64::for_stream(seed, 2 * frame as u64 + k as u64);
            let points = random_zone_points(&mut rng, count, a, b);
            let hits = trace_zone_rays(&view, scene, poses, &points);
            self.hits.tally(scene, kind, &hits);
        }
    }

    fn record(&mut self, context: &FrameContext, tally: FrameTally) {
        let ratios = self.ratios(context.scene, context.main, context.main_tablets);
        let s = &mut self.series;
        s.time_s.push(context.time_s);
        s.thickness_ratio.push(ratios.thickness_ratio);
        s.projected_area_ratio.push(ratios.projected_area_ratio);
        s.sample_ratio_cylinder.push(ratios.sample_ratios.cylinder);
        s.sample_ratio_cone.push(ratios.sample_ratios.cone);
        s.rsd_average_tablet.push(ratios.rsd_average_tablet);
        s.rsd_cap_band.push(ratios.rsd_cap_band);
        s.inter_tablet_cov.push(ratios.inter_tablet_cov);
        s.deposited_volume_m3.push(self.deposited_m3);
        s.sprayed_volume_m3.push(self.sprayed_m3);
        s.missed_volume_m3.push(self.missed_m3);
        s.frame_cap_pixels.push(tally.cap_pixels);
        s.frame_band_pixels.push(tally.band_pixels);
        s.frame_tablets_in_zone.push(tally.tablets_in_zone as u32);
        s.bed_distance_m.push(tally.bed_distance_m);
        s.frame_clearance.push(tally.clearance);
        s.frame_pixels_behind_nozzle_plane
            .push(tally.pixels_behind_nozzle_plane);
        s.frame_cylinder_hits_cap_band
            .push(tally.ray_hits.cylinder.into());
        s.frame_cone_hits_cap_band.push(tally.ray_hits.cone.into());
    }

    /// The tablets of shape `shape`, as indices.
    fn tablets_of(scene: &Scene, shape: usize) -> impl Iterator<Item = usize> + '_ {
        (0..scene.tablet_count()).filter(move |&t| scene.tablet_shapes[t] as usize == shape)
    }

    /// The ratios of shape `shape` (its `tablets` tablets) so far: what the
    /// time series follows frame by frame.
    fn ratios(&self, scene: &Scene, shape: usize, tablets: usize) -> ShapeRatios {
        let model = &scene.shapes[shape];
        let average = analysis::average_tablet(&self.shape_sums_m[shape], tablets);
        let (cap_mean, band_mean) =
            analysis::cap_band_means(&average, &model.triangle_areas_m2, &model.is_cap);
        let beta = model.beta();
        let ratio = analysis::thickness_ratio(cap_mean, band_mean);
        let alpha = analysis::projected_area_ratio(ratio, beta);
        let volumes: Vec<f64> = Self::tablets_of(scene, shape)
            .map(|t| self.tablet_volume_m3[t])
            .collect();
        let hits = self.hits.of_shape(shape);
        ShapeRatios {
            beta,
            thickness_ratio: ratio,
            projected_area_ratio: alpha,
            hits,
            sample_ratios: hits.map(|h| analysis::sample_ratio(h.cap, h.band)),
            rsd_average_tablet: analysis::relative_standard_deviation(
                &average,
                &model.triangle_areas_m2,
            ),
            rsd_cap_band: analysis::rsd_cap_band(alpha, beta),
            inter_tablet_cov: analysis::coefficient_of_variation(&volumes),
            coating_volume_m3: volumes.iter().sum(),
        }
    }

    /// The summary of shape `shape`: its ratios, and the per-tablet RSD and
    /// visit statistics (a pass over every triangle, so taken once, at the
    /// end), with the frame interval `dt_s`.
    fn summary(&self, scene: &Scene, shape: usize, tablets: usize, dt_s: f64) -> ShapeSummary {
        let r = self.ratios(scene, shape, tablets);
        let rsds: Vec<f64> = Self::tablets_of(scene, shape)
            .map(|t| self.tablet_rsd(scene, t))
            .filter(|r| r.is_finite())
            .collect();
        let members: Vec<usize> = Self::tablets_of(scene, shape).collect();
        let visits: u64 = members.iter().map(|&t| self.visits.visits(t) as u64).sum();
        let frames: u64 = members
            .iter()
            .map(|&t| self.visits.frames_in_zone(t) as u64)
            .sum();
        let PerRay { cylinder, cone } = r.sample_ratios;
        ShapeSummary {
            shape: scene.shapes[shape].name.clone(),
            tablet_count: tablets,
            cap_band_area_ratio: r.beta,
            thickness_ratio: r.thickness_ratio,
            projected_area_ratio: r.projected_area_ratio,
            sample_ratio_cylinder: cylinder,
            sample_ratio_cone: cone,
            normalised_sample_ratio_cylinder: analysis::normalised_sample_ratio(cylinder, r.beta),
            normalised_sample_ratio_cone: analysis::normalised_sample_ratio(cone, r.beta),
            cylinder_hits_cap_band: r.hits.cylinder.into(),
            cone_hits_cap_band: r.hits.cone.into(),
            rsd_average_tablet: r.rsd_average_tablet,
            rsd_cap_band: r.rsd_cap_band,
            inter_tablet_cov: r.inter_tablet_cov,
            mean_intra_tablet_rsd: rsds.iter().sum::<f64>() / rsds.len() as f64,
            coating_volume_m3: r.coating_volume_m3,
            mean_visits_per_tablet: visits as f64 / members.len() as f64,
            mean_time_per_visit_s: frames as f64 * dt_s / visits as f64,
        }
    }

    /// Eq. 9 over one tablet's triangles (`NaN` without the per-tablet map).
    fn tablet_rsd(&self, scene: &Scene, tablet: usize) -> f64 {
        let model = scene.shape_of(tablet);
        let first = scene.global_id(tablet, 0) as usize;
        match self.thickness_m.range(first, model.triangle_count()) {
            Some(thickness) => {
                analysis::relative_standard_deviation(&thickness, &model.triangle_areas_m2)
            }
            None => f64::NAN,
        }
    }

    fn nozzle_clearance(&self) -> NozzleClearance {
        NozzleClearance::summarise(
            &self.series.frame_clearance,
            (self.setup.image_projection == Projection::Orthographic)
                .then_some(&self.series.frame_pixels_behind_nozzle_plane[..]),
            self.grid.pixels_in_zone,
        )
    }

    /// Batch-means standard errors of the main shape's ratios.
    fn uncertainty(&self, main: &ShapeSummary) -> Uncertainty {
        let s = &self.series;
        let beta = main.cap_band_area_ratio;
        let split = |hits: &[[u64; 2]]| -> (Vec<u64>, Vec<u64>) {
            (
                hits.iter().map(|h| h[0]).collect(),
                hits.iter().map(|h| h[1]).collect(),
            )
        };
        let (cyl_cap, cyl_band) = split(&s.frame_cylinder_hits_cap_band);
        let (cone_cap, cone_band) = split(&s.frame_cone_hits_cap_band);
        let ratio_stderr =
            analysis::block_ratio_stderr(&s.frame_cap_pixels, &s.frame_band_pixels, beta, BLOCKS);
        Uncertainty {
            blocks: BLOCKS,
            thickness_ratio_stderr: ratio_stderr,
            normalised_sample_ratio_cylinder_stderr: analysis::block_ratio_stderr(
                &cyl_cap, &cyl_band, beta, BLOCKS,
            ),
            normalised_sample_ratio_cone_stderr: analysis::block_ratio_stderr(
                &cone_cap, &cone_band, beta, BLOCKS,
            ),
            rsd_cap_band_stderr: analysis::rsd_cap_band_stderr(
                main.projected_area_ratio,
                beta,
                ratio_stderr * beta,
            ),
        }
    }

    /// The main shape's Eq. 9 taken apart, from the average tablets of its
    /// even and odd tablet ids (counted within the shape). The pattern's
    /// standard error comes from the three ways of pairing the four
    /// quarters `k mod 4` into halves (even/odd among them): the spread of
    /// the three estimates.
    fn average_tablet_spread(
        &self,
        scene: &Scene,
        shape: usize,
        main: &ShapeSummary,
    ) -> AverageTabletSpread {
        let model = &scene.shapes[shape];
        let triangles = model.triangle_count();
        let mut quarters = vec![vec![0.0; triangles]; 4];
        let mut counts = [0usize; 4];
        for (k, tablet) in Self::tablets_of(scene, shape).enumerate() {
            let first = scene.global_id(tablet, 0) as usize;
            if let Some(thickness) = self.thickness_m.range(first, triangles) {
                for (sum, h) in quarters[k % 4].iter_mut().zip(thickness.iter()) {
                    *sum += h;
                }
            }
            counts[k % 4] += 1;
        }
        if let Some(sums) = &self.quarter_sums_m {
            quarters = sums[shape].to_vec();
        }
        let half = |a: usize, b: usize| -> Vec<f64> {
            let sums: Vec<f64> = (0..triangles)
                .map(|j| quarters[a][j] + quarters[b][j])
                .collect();
            analysis::average_tablet(&sums, counts[a] + counts[b])
        };
        let (areas, is_cap) = (&model.triangle_areas_m2, &model.is_cap);
        let (even, odd) = (half(0, 2), half(1, 3));
        let split = analysis::WithinRegionSplit::of_halves(&even, &odd, areas, is_cap);
        let others = [
            analysis::WithinRegionSplit::of_halves(&half(0, 1), &half(2, 3), areas, is_cap),
            analysis::WithinRegionSplit::of_halves(&half(0, 3), &half(1, 2), areas, is_cap),
        ];
        let estimates = [
            split.pattern_variance,
            others[0].pattern_variance,
            others[1].pattern_variance,
        ];
        let rsd = |h: &[f64]| analysis::relative_standard_deviation(h, areas);
        AverageTabletSpread {
            within_region_rsd: split.within,
            within_region_noise_rsd: split.noise,
            within_region_pattern_rsd: split.pattern_variance.max(0.0).sqrt(),
            within_region_pattern_variance: split.pattern_variance,
            within_region_pattern_variance_stderr: analysis::batch_means_stderr(&estimates)
                * 3f64.sqrt(),
            rsd_average_tablet_noise_free: split.noise_free_rsd(main.rsd_cap_band),
            rsd_average_tablet_even: rsd(&even),
            rsd_average_tablet_odd: rsd(&odd),
        }
    }

    fn result(&self, coater: &Coater) -> SetupResult {
        let scene = &coater.scene;
        let dt = coater.options.frame_interval_s;
        let per_shape: Vec<ShapeSummary> = (0..scene.shapes.len())
            .map(|s| self.summary(scene, s, coater.shape_tablet_counts[s], dt))
            .collect();
        let main = per_shape[coater.main_shape].clone();
        let main_model = &scene.shapes[coater.main_shape];
        let tablets_of_main = coater.shape_tablet_counts[coater.main_shape].max(1) as f64;
        let known: Vec<f64> = self
            .series
            .bed_distance_m
            .iter()
            .flatten()
            .copied()
            .collect();
        SetupResult {
            setup: self.setup.clone(),
            spray_angle_deg: self.setup.spray_angle_deg,
            main: main.clone(),
            per_shape,
            deposited_volume_m3: self.deposited_m3,
            sprayed_volume_m3: self.sprayed_m3,
            missed_volume_m3: self.missed_m3,
            pixels_in_zone: self.grid.pixels_in_zone,
            pixel_area_m2: self.grid.pixel_area_m2(),
            mean_bed_distance_m: (!known.is_empty())
                .then(|| known.iter().sum::<f64>() / known.len() as f64),
            nozzle_clearance: self.nozzle_clearance(),
            uncertainty: self.uncertainty(&main),
            average_tablet_spread: self.average_tablet_spread(scene, coater.main_shape, &main),
            series: self.series.clone(),
            average_tablet: AverageTablet {
                shape: main_model.name.clone(),
                thickness_m: self.shape_sums_m[coater.main_shape]
                    .iter()
                    .map(|s| s / tablets_of_main)
                    .collect(),
                area_m2: main_model.triangle_areas_m2.clone(),
                is_cap: main_model.is_cap.clone(),
            },
            tablets: (0..scene.tablet_count())
                .map(|t| TabletCoating {
                    shape: scene.tablet_shapes[t],
                    volume_m3: self.tablet_volume_m3[t],
                    cap_volume_m3: self.tablet_cap_volume_m3[t],
                    intra_rsd: self.tablet_rsd(scene, t),
                    visits: self.visits.visits(t),
                    time_in_zone_s: self.visits.frames_in_zone(t) as f64 * dt,
                    time_per_visit_s: self.visits.frames_in_zone(t) as f64 * dt
                        / self.visits.visits(t) as f64,
                })
                .collect(),
            replicas: None,
        }
    }
}
