//! The time series of a set-up: after each frame, the main shape's ratios
//! from the sums so far and what the frame itself put into the zone.

use super::{SetupSums, ShapeCounts};
use crate::analysis::results::FrameRecord;
use crate::cap_band::{CapBand, PerRay};
use crate::scene::Scene;
use crate::spray::clearance::FrameClearance;

/// What one frame put into the zone, for the time series.
#[derive(Debug, Clone, Copy)]
pub(super) struct FrameTally {
    /// The frame's time, s.
    pub(super) time_s: f64,
    /// Zone pixels of the frame on caps of the main shape.
    pub(super) cap_pixels: u64,
    /// Zone pixels of the frame on bands of the main shape.
    pub(super) band_pixels: u64,
    /// Tablets that received pixels in the frame.
    pub(super) tablets_in_zone: usize,
    /// The first gun's bed distance, m (`None` when unknown).
    pub(super) bed_distance_m: Option<f64>,
    /// The nozzle's clearance, over the guns.
    pub(super) clearance: FrameClearance,
    /// Zone pixels where the orthographic image clipped a tablet at the
    /// nozzle plane.
    pub(super) pixels_behind_nozzle_plane: u64,
    /// The rays of each kind of the frame on the cap and band of the main
    /// shape.
    pub(super) ray_hits: PerRay<CapBand<u64>>,
}

impl SetupSums {
    /// The entry of the series of the frame that left `tally` (tablets of
    /// `scene`, its `shapes`): the main shape's ratios from the sums so far,
    /// the volumes so far, and the frame's own counts.
    pub(super) fn frame_record(
        &self,
        scene: &Scene,
        shapes: &ShapeCounts,
        tally: FrameTally,
    ) -> FrameRecord {
        let ratios = self.ratios(scene, shapes.main, shapes.main_tablets());
        FrameRecord {
            time_s: tally.time_s,
            thickness_ratio: ratios.thickness_ratio,
            projected_area_ratio: ratios.projected_area_ratio,
            sample_ratio_cylinder: ratios.sample_ratios.cylinder,
            sample_ratio_cone: ratios.sample_ratios.cone,
            rsd_average_tablet: ratios.rsd_average_tablet,
            rsd_cap_band: ratios.rsd_cap_band,
            inter_tablet_cov: ratios.inter_tablet_cov,
            deposited_volume_m3: self.deposited_m3,
            sprayed_volume_m3: self.sprayed_m3,
            missed_volume_m3: self.missed_m3,
            frame_cap_pixels: tally.cap_pixels,
            frame_band_pixels: tally.band_pixels,
            frame_tablets_in_zone: tally.tablets_in_zone as u32,
            bed_distance_m: tally.bed_distance_m,
            frame_clearance: tally.clearance,
            frame_pixels_behind_nozzle_plane: tally.pixels_behind_nozzle_plane,
            frame_cylinder_hits_cap_band: tally.ray_hits.cylinder,
            frame_cone_hits_cap_band: tally.ray_hits.cone,
        }
    }
}
