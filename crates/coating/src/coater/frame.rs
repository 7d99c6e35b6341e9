//! Spraying one frame with one set-up: for each gun, its bed distance and
//! place, the image method's pixels deposited by Eq. 18, the ray sampler's
//! hits (Eqs. 5-7) and the nozzle's clearance; then the frame's entry of
//! the time series.

use pancoat_geometry::Pose;

use super::series::FrameTally;
use super::timing::{Stage, StageTimer};
use super::{CoatingOptions, SetupState, ShapeCounts};
use crate::analysis;
use crate::image::{count_zone_pixels, render_frame_timed, PixelCounts, RenderTiming};
use crate::rays::bed::bed_distance;
use crate::rays::{random_zone_points, trace_zone_rays, RayKind};
use crate::rng::SplitMix64;
use crate::scene::Scene;
use crate::spray::clearance::{frame_clearance, FrameClearance};
use crate::spray::setup::SprayGeometry;
use crate::spray::view::View;

/// What every set-up needs to spray one frame.
#[derive(Debug, Clone, Copy)]
pub(super) struct FrameContext<'a> {
    pub(super) scene: &'a Scene,
    pub(super) options: &'a CoatingOptions,
    pub(super) shapes: &'a ShapeCounts,
    /// Frame index (the ray sampler's stream).
    pub(super) frame: usize,
    pub(super) time_s: f64,
    pub(super) poses: &'a [Pose],
}

/// One gun of a set-up: where it sprays from, and the bed distance it found
/// last (the fallback of a frame whose spray axis meets nothing).
#[derive(Debug)]
pub(super) struct Gun {
    geometry: SprayGeometry,
    last_bed_distance_m: Option<f64>,
}

impl Gun {
    /// A gun spraying from `geometry`, no bed distance found yet.
    pub(super) fn at(geometry: SprayGeometry) -> Self {
        Gun {
            geometry,
            last_bed_distance_m: None,
        }
    }
}

/// What the guns of a set-up put into their zones in one frame, summed
/// over the guns.
#[derive(Debug, Default)]
struct GunSums {
    /// Zone pixels on caps of the main shape.
    cap_pixels: u64,
    /// Zone pixels on bands of the main shape.
    band_pixels: u64,
    /// The tablets that received pixels (repeats possible).
    tablets_in_zone: Vec<usize>,
    /// Zone pixels where a tablet was clipped at the nozzle plane.
    pixels_behind_nozzle_plane: u64,
    /// The first gun's bed distance, m.
    first_bed_distance_m: Option<f64>,
    /// The nozzle clearance over the guns so far.
    clearance: Option<FrameClearance>,
}

impl SetupState {
    /// The bed distance of `gun` for this frame: fixed, else its spray
    /// axis's first tablet hit, else the pan wall, else the last frame's.
    pub(super) fn frame_bed_distance(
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

    /// The image method's view from `geometry`, `bed_distance_m` from the
    /// bed (`None` when the projection needs a bed distance it lacks).
    pub(super) fn image_view(
        &self,
        geometry: &SprayGeometry,
        bed_distance_m: Option<f64>,
    ) -> Option<View> {
        View::of(self.setup.image_projection, *geometry, bed_distance_m)
    }

    /// Where `gun` sprays from this frame, and its distance to the bed: at
    /// its nozzle, or with `gun_to_bed_mm` moved along the spray axis to
    /// stand that far before the bed found from its nozzle (`bed`), never
    /// behind the nozzle.
    pub(super) fn placed(&self, gun: &Gun, bed: Option<f64>) -> (SprayGeometry, Option<f64>) {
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
    /// up), then appends the frame to the series.
    pub(super) fn spray(&mut self, context: &FrameContext) {
        let mut timer = StageTimer::start();
        let hits_before = self.sums.hits.of_shape(context.shapes.main);
        let mut gun_sums = GunSums::default();
        for g in 0..self.guns.len() {
            self.spray_gun(g, context, &mut gun_sums, &mut timer);
        }
        gun_sums.tablets_in_zone.sort_unstable();
        gun_sums.tablets_in_zone.dedup();
        self.sums.visits.record_frame(&gun_sums.tablets_in_zone);
        let tally = FrameTally {
            time_s: context.time_s,
            cap_pixels: gun_sums.cap_pixels,
            band_pixels: gun_sums.band_pixels,
            tablets_in_zone: gun_sums.tablets_in_zone.len(),
            bed_distance_m: gun_sums.first_bed_distance_m,
            clearance: gun_sums.clearance.unwrap_or_default(),
            pixels_behind_nozzle_plane: gun_sums.pixels_behind_nozzle_plane,
            ray_hits: self.sums.hits.of_shape(context.shapes.main) - hits_before,
        };
        let record = self.sums.frame_record(context.scene, context.shapes, tally);
        self.sums.series.push(record);
        timer.lap(Stage::Other);
        self.timing = self.timing.plus(timer.timing());
    }

    /// Sprays the frame with gun `g`: places it, deposits its pixels,
    /// casts its rays and adds its zone and clearance to `gun_sums`.
    fn spray_gun(
        &mut self,
        g: usize,
        context: &FrameContext,
        gun_sums: &mut GunSums,
        timer: &mut StageTimer,
    ) {
        let (scene, poses) = (context.scene, context.poses);
        let found = self.frame_bed_distance(&self.guns[g], scene, context.options, poses);
        let gun = &mut self.guns[g];
        gun.last_bed_distance_m = found.or(gun.last_bed_distance_m);
        let (geometry, bed) = self.placed(&self.guns[g], found);
        if g == 0 {
            gun_sums.first_bed_distance_m = bed;
        }
        timer.lap(Stage::Other);
        let counts = self.gun_pixels(&geometry, bed, context, timer.render());
        let dt_s = context.options.frame_interval_s;
        self.deposit(scene, &counts, dt_s, context.shapes.main, gun_sums);
        timer.lap(Stage::Counting);
        self.sample_rays(g, &geometry, context, bed);
        timer.lap(Stage::Rays);
        let clearance_m = self.setup.nozzle_clearance_mm * 1e-3;
        let clearance = frame_clearance(&geometry, scene, poses, clearance_m);
        gun_sums.clearance = Some(match gun_sums.clearance {
            Some(sum) => sum.with(clearance),
            None => clearance,
        });
        timer.lap(Stage::Other);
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
    /// nozzle plane to the frame's `gun_sums`.
    fn deposit(
        &mut self,
        scene: &Scene,
        counts: &PixelCounts,
        dt_s: f64,
        main: usize,
        gun_sums: &mut GunSums,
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
            self.sums.thickness_m.add(id as usize, increment);
            self.sums.shape_sums_m[shape_index][triangle] += increment;
            if let Some(quarters) = &mut self.sums.quarter_sums_m {
                quarters[shape_index][scene.quarter_of(tablet)][triangle] += increment;
            }
            let volume = weight * pixel_volume_m3;
            self.sums.tablet_volume_m3[tablet] += volume;
            if shape.is_cap[triangle] {
                self.sums.tablet_cap_volume_m3[tablet] += volume;
            }
            self.sums.deposited_m3 += volume;
            if shape_index == main {
                if shape.is_cap[triangle] {
                    gun_sums.cap_pixels += pixels as u64;
                } else {
                    gun_sums.band_pixels += pixels as u64;
                }
            }
            if gun_sums.tablets_in_zone.last() != Some(&tablet) {
                gun_sums.tablets_in_zone.push(tablet);
            }
        }
        self.sums.sprayed_m3 += self.grid.pixels_in_zone as f64 * pixel_volume_m3;
        self.sums.missed_m3 += counts.missed_weight * pixel_volume_m3;
        gun_sums.pixels_behind_nozzle_plane += counts.behind_nozzle_plane;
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
            self.sums.hits.tally(scene, kind, &hits);
        }
    }
}
