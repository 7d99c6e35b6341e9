//! The time series of a set-up: after each frame, the main shape's ratios
//! from the sums so far and what the frame itself put into the zone.

use super::frame::FrameContext;
use super::SetupSums;
use crate::cap_band::{CapBand, PerRay};
use crate::clearance::FrameClearance;

/// What one frame put into the zone, for the time series.
#[derive(Debug, Clone, Copy)]
pub(super) struct FrameTally {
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
    /// Appends the frame of `context`, which left `tally`, to the series,
    /// with the main shape's ratios from the sums so far.
    pub(super) fn record(&mut self, context: &FrameContext, tally: FrameTally) {
        let shapes = context.shapes;
        let ratios = self.ratios(context.scene, shapes.main, shapes.main_tablets());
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
}
