//! A set-up's results from its sums: every shape's ratios and statistics,
//! the main shape's standard errors and the split of its Eq. 9, the average
//! tablet and each tablet's coating. Pure functions of the sums (nothing
//! here changes them or reads a clock), so any sums make a result.

use super::{SetupSums, ShapeCounts};
use crate::analysis;
use crate::analysis::results::{
    AverageTablet, AverageTabletSpread, SetupResult, ShapeSummary, TabletCoating, TimeSeries,
    Uncertainty, BLOCKS,
};
use crate::cap_band::{CapBand, PerRay};
use crate::scene::Scene;
use crate::spray::clearance::NozzleClearance;
use crate::spray::setup::{Projection, SpraySetup};
use crate::spray::zone::ZoneGrid;

/// What a set-up's results need besides its own sums: the run's scene, its
/// shapes' tablets and the frame interval.
#[derive(Debug, Clone, Copy)]
pub(super) struct Run<'a> {
    pub(super) scene: &'a Scene,
    pub(super) shapes: &'a ShapeCounts,
    /// Delta t of Eq. 18, s.
    pub(super) dt_s: f64,
}

/// A shape's ratios at one time (Eqs. 4, 6, 9, 12, 19-21), from the sums so
/// far.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct ShapeRatios {
    /// beta (Eq. 11).
    pub(super) beta: f64,
    /// mu_c / mu_b.
    pub(super) thickness_ratio: f64,
    /// alpha (Eq. 4).
    pub(super) projected_area_ratio: f64,
    /// Cap and band ray hits (m_c and m_b of Eq. 6) per kind of ray.
    pub(super) hits: PerRay<CapBand<u64>>,
    /// m_c / m_b (Eq. 6) per kind of ray.
    pub(super) sample_ratios: PerRay<f64>,
    /// Eq. 9 of the average tablet.
    pub(super) rsd_average_tablet: f64,
    /// Eq. 12.
    pub(super) rsd_cap_band: f64,
    /// CoV of the tablets' coating volumes.
    pub(super) inter_tablet_cov: f64,
    /// Coating on the shape's tablets, m^3.
    pub(super) coating_volume_m3: f64,
}

/// The results of `setup` (its zone `grid`) from `sums`.
pub(super) fn setup_result(
    sums: &SetupSums,
    setup: &SpraySetup,
    grid: &ZoneGrid,
    run: Run,
) -> SetupResult {
    let (scene, main_shape) = (run.scene, run.shapes.main);
    let per_shape: Vec<ShapeSummary> = (0..scene.shapes.len())
        .map(|shape| sums.shape_summary(run, shape))
        .collect();
    let main = per_shape[main_shape].clone();
    SetupResult {
        setup: setup.clone(),
        spray_angle_deg: setup.spray_angle_deg,
        main: main.clone(),
        per_shape,
        deposited_volume_m3: sums.deposited_m3,
        sprayed_volume_m3: sums.sprayed_m3,
        missed_volume_m3: sums.missed_m3,
        pixels_in_zone: grid.pixels_in_zone,
        pixel_area_m2: grid.pixel_area_m2(),
        mean_bed_distance_m: mean_bed_distance(&sums.series),
        nozzle_clearance: nozzle_clearance(setup, grid, &sums.series),
        uncertainty: uncertainty(&sums.series, &main),
        average_tablet_spread: sums.average_tablet_spread(scene, main_shape, &main),
        series: sums.series.clone(),
        average_tablet: sums.average_tablet(run),
        tablets: sums.tablet_coatings(run),
        replicas: None,
    }
}

/// Whether the bed reached the nozzle of `setup` (zone `grid`) over the
/// frames of `series`; the pixels behind the nozzle plane count for the
/// orthographic image only.
pub(super) fn nozzle_clearance(
    setup: &SpraySetup,
    grid: &ZoneGrid,
    series: &TimeSeries,
) -> NozzleClearance {
    NozzleClearance::summarise(
        &series.frame_clearance,
        (setup.image_projection == Projection::Orthographic)
            .then_some(&series.frame_pixels_behind_nozzle_plane[..]),
        grid.pixels_in_zone,
    )
}

/// The mean bed distance over the frames where it was known, m.
fn mean_bed_distance(series: &TimeSeries) -> Option<f64> {
    let known: Vec<f64> = series.bed_distance_m.iter().flatten().copied().collect();
    (!known.is_empty()).then(|| known.iter().sum::<f64>() / known.len() as f64)
}

/// Batch-means standard errors of the main shape's ratios (its summary
/// `main`) over the frames of `series`.
fn uncertainty(series: &TimeSeries, main: &ShapeSummary) -> Uncertainty {
    let beta = main.cap_band_area_ratio;
    let split = |hits: &[CapBand<u64>]| -> (Vec<u64>, Vec<u64>) {
        (
            hits.iter().map(|h| h.cap).collect(),
            hits.iter().map(|h| h.band).collect(),
        )
    };
    let (cyl_cap, cyl_band) = split(&series.frame_cylinder_hits_cap_band);
    let (cone_cap, cone_band) = split(&series.frame_cone_hits_cap_band);
    let ratio_stderr = analysis::block_ratio_stderr(
        &series.frame_cap_pixels,
        &series.frame_band_pixels,
        beta,
        BLOCKS,
    );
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

/// The tablets of shape `shape`, as indices.
fn tablets_of(scene: &Scene, shape: usize) -> impl Iterator<Item = usize> + '_ {
    (0..scene.tablet_count()).filter(move |&t| scene.tablet_shapes[t] as usize == shape)
}

impl SetupSums {
    /// The ratios of shape `shape` (its `tablets` tablets) so far: what the
    /// time series follows frame by frame.
    pub(super) fn ratios(&self, scene: &Scene, shape: usize, tablets: usize) -> ShapeRatios {
        let model = &scene.shapes[shape];
        let average = analysis::average_tablet(&self.shape_sums_m[shape], tablets);
        let (cap_mean, band_mean) =
            analysis::cap_band_means(&average, &model.triangle_areas_m2, &model.is_cap);
        let beta = model.beta();
        let ratio = analysis::thickness_ratio(cap_mean, band_mean);
        let alpha = analysis::projected_area_ratio(ratio, beta);
        let volumes: Vec<f64> = tablets_of(scene, shape)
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
    /// end).
    fn shape_summary(&self, run: Run, shape: usize) -> ShapeSummary {
        let (scene, tablets) = (run.scene, run.shapes.tablets[shape]);
        let r = self.ratios(scene, shape, tablets);
        let rsds: Vec<f64> = tablets_of(scene, shape)
            .map(|t| self.tablet_rsd(scene, t))
            .filter(|r| r.is_finite())
            .collect();
        let members: Vec<usize> = tablets_of(scene, shape).collect();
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
            mean_time_per_visit_s: frames as f64 * run.dt_s / visits as f64,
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
        for (k, tablet) in tablets_of(scene, shape).enumerate() {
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

    /// The average tablet of the main shape (Eq. 19) with its mesh data.
    fn average_tablet(&self, run: Run) -> AverageTablet {
        let main = run.shapes.main;
        let model = &run.scene.shapes[main];
        let tablets = run.shapes.main_tablets().max(1) as f64;
        AverageTablet {
            shape: model.name.clone(),
            thickness_m: self.shape_sums_m[main]
                .iter()
                .map(|s| s / tablets)
                .collect(),
            area_m2: model.triangle_areas_m2.clone(),
            is_cap: model.is_cap.clone(),
        }
    }

    /// Each tablet's coating: its volumes, Eq. 9 and its visits.
    fn tablet_coatings(&self, run: Run) -> Vec<TabletCoating> {
        let scene = run.scene;
        (0..scene.tablet_count())
            .map(|t| {
                let time_in_zone_s = self.visits.frames_in_zone(t) as f64 * run.dt_s;
                TabletCoating {
                    shape: scene.tablet_shapes[t],
                    volume_m3: self.tablet_volume_m3[t],
                    cap_volume_m3: self.tablet_cap_volume_m3[t],
                    intra_rsd: self.tablet_rsd(scene, t),
                    visits: self.visits.visits(t),
                    time_in_zone_s,
                    time_per_visit_s: time_in_zone_s / self.visits.visits(t) as f64,
                }
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use approx::assert_relative_eq;
    use glam::DVec3;
    use pancoat_geometry::{Surface, TabletMesh};

    use super::*;
    use crate::analysis::results::FrameRecord;
    use crate::coater::tablet_maps::TabletMaps;
    use crate::scene::model::ShapeModel;

    /// A shape of two triangles: a cap of 2 mm^2 and a band of 1 mm^2
    /// (beta = 2).
    fn two_triangle_shape() -> ShapeModel {
        let v = |x: f64, y: f64, z: f64| DVec3::new(x, y, z) * 1e-3;
        let mesh = TabletMesh {
            vertices: vec![
                v(0.0, 0.0, 0.0),
                v(2.0, 0.0, 0.0),
                v(0.0, 2.0, 0.0),
                v(0.0, 0.0, 1.0),
                v(2.0, 0.0, 1.0),
                v(0.0, 1.0, 1.0),
            ],
            triangles: vec![[0, 1, 2], [3, 4, 5]],
            tags: vec![Surface::Cap, Surface::Band],
        };
        ShapeModel::new("two", mesh).expect("a valid shape")
    }

    /// Two tablets of the shape: tablet 0 with 3 um on its cap and 1 um on
    /// its band, tablet 1 with 1 um on both; rays, visits and bed distances
    /// as the test below works them out.
    fn hand_made_sums(scene: &Scene) -> SetupSums {
        let mut sums = SetupSums::new(scene, TabletMaps::F64);
        for (id, h) in [3e-6, 1e-6, 1e-6, 1e-6].into_iter().enumerate() {
            sums.thickness_m.add(id, h);
        }
        sums.shape_sums_m = vec![vec![4e-6, 2e-6]];
        sums.tablet_volume_m3 = vec![3e-12, 1e-12];
        sums.tablet_cap_volume_m3 = vec![2e-12, 0.5e-12];
        sums.hits.per_shape[0] = PerRay {
            cylinder: CapBand { cap: 6, band: 3 },
            cone: CapBand { cap: 1, band: 4 },
        };
        for coated in [&[0, 1][..], &[0], &[], &[0, 1]] {
            sums.visits.record_frame(coated);
        }
        for bed_distance_m in [Some(0.1), None, Some(0.2), None] {
            sums.series.push(FrameRecord {
                bed_distance_m,
                ..FrameRecord::default()
            });
        }
        (sums.deposited_m3, sums.sprayed_m3, sums.missed_m3) = (4e-12, 5e-12, 1e-12);
        sums
    }

    #[test]
    fn hand_made_sums_give_the_hand_worked_summary() {
        let scene = Scene::new(vec![two_triangle_shape()], vec![0, 0]).expect("a scene");
        let shapes = ShapeCounts::of(&scene);
        let run = Run {
            scene: &scene,
            shapes: &shapes,
            dt_s: 0.1,
        };
        let setup = SpraySetup::at_angle(90.0);
        let grid = ZoneGrid::new(0.02, 0.01, 40, 20);
        let result = setup_result(&hand_made_sums(&scene), &setup, &grid, run);
        let main = &result.main;
        let close = |value: f64, expected: f64| {
            assert_relative_eq!(value, expected, epsilon = 1e-12, max_relative = 1e-12)
        };
        // The average tablet is (2, 1) um on (cap, band): mu_c / mu_b = 2,
        // beta = 2 mm^2 / 1 mm^2, alpha = 2 x 2 (Eq. 4).
        close(main.thickness_ratio, 2.0);
        close(main.cap_band_area_ratio, 2.0);
        close(main.projected_area_ratio, 4.0);
        // Eq. 12 with alpha 4, beta 2: mean 5/3, variance (2 (1/3)^2 +
        // (2/3)^2) / 3 = 2/9, so sqrt(2)/3 / (5/3) = sqrt(2)/5; the same
        // as Eq. 9 of the average tablet, uniform on each surface.
        close(main.rsd_cap_band, 2f64.sqrt() / 5.0);
        close(main.rsd_average_tablet, 2f64.sqrt() / 5.0);
        // Tablet 0 (3, 1) um: mean 7/3, variance (2 (2/3)^2 + (4/3)^2) / 3
        // = 8/9, RSD (2 sqrt(2)/3) / (7/3); tablet 1 is uniform.
        close(result.tablets[0].intra_rsd, 2.0 * 2f64.sqrt() / 7.0);
        close(result.tablets[1].intra_rsd, 0.0);
        close(main.mean_intra_tablet_rsd, 2f64.sqrt() / 7.0);
        // Volumes 3 and 1: mean 2, population deviation 1.
        close(main.inter_tablet_cov, 0.5);
        close(main.coating_volume_m3, 4e-12);
        // Rays: 6 / 3 and 1 / 4, over beta = 2 (Eqs. 6, 7).
        assert_eq!(
            (main.cylinder_hits_cap_band, main.cone_hits_cap_band),
            ([6, 3], [1, 4])
        );
        close(main.sample_ratio_cylinder, 2.0);
        close(main.normalised_sample_ratio_cylinder, 1.0);
        close(main.normalised_sample_ratio_cone, 0.125);
        // Tablet 0 in frames 1, 2 and 4 (two visits), tablet 1 in 1 and 4
        // (two visits): 2 visits each, 5 frames x 0.1 s over 4 visits.
        close(main.mean_visits_per_tablet, 2.0);
        close(main.mean_time_per_visit_s, 0.125);
        close(result.tablets[0].time_in_zone_s, 0.3);
        close(result.tablets[0].time_per_visit_s, 0.15);
        close(result.tablets[1].cap_volume_m3, 0.5e-12);
        close(
            result.mean_bed_distance_m.expect("two frames knew it"),
            0.15,
        );
        assert_eq!(result.average_tablet.thickness_m, [2e-6, 1e-6]);
        assert_eq!(
            (
                result.deposited_volume_m3,
                result.sprayed_volume_m3,
                result.missed_volume_m3
            ),
            (4e-12, 5e-12, 1e-12)
        );
        assert_eq!(result.pixels_in_zone, grid.pixels_in_zone);
        assert_eq!(result.series.len(), 4);
    }

    #[test]
    fn the_main_shape_is_the_one_most_tablets_have() {
        let shapes = vec![two_triangle_shape(), two_triangle_shape()];
        let scene = Scene::new(shapes, vec![0, 1, 1]).expect("a scene");
        let counts = ShapeCounts::of(&scene);
        assert_eq!((counts.tablets.clone(), counts.main), (vec![1, 2], 1));
        assert_eq!(counts.main_tablets(), 2);
        let tie = Scene::new(vec![two_triangle_shape(), two_triangle_shape()], vec![1, 0])
            .expect("a scene");
        assert_eq!(ShapeCounts::of(&tie).main, 0);
    }
}
