//! Independent replicas of one study taken together: beds filled from the
//! seeds s, s + 1, ..., each rotated and coated alike. A rerun with another
//! seed differs from a run by more than that run's batch-means error (the
//! bed is chaotic and its slow motions outlast the blocks of frames), so a
//! number a user acts on carries the scatter between replicas.
//!
//! # The combination
//! Each replica i gives a value y_i with its own batch-means standard error
//! s_i. The replicas are a random-effects sample: y_i = mu + b_i + e_i, with
//! b_i the bed-to-bed part (variance tau^2) and e_i the run's own sampling
//! noise (variance s_i^2). tau^2 is the DerSimonian-Laird moment estimate
//! (DerSimonian & Laird 1986, Controlled Clinical Trials 7, 177-188):
//! with w_i = 1 / s_i^2, the weighted mean y_w and Q = sum w_i (y_i - y_w)^2,
//!
//! tau^2 = max(0, (Q - (n - 1)) / (sum w_i - sum w_i^2 / sum w_i)).
//!
//! The reported value is the plain mean over the replicas, and its combined
//! standard error sqrt(sum (s_i^2 + tau^2)) / n. With equal s_i this is
//! sqrt(max(s^2, sd^2) / n), sd the replicas' sample standard deviation: the
//! between-replica error when the replicas scatter more than their batch
//! means say, and never less than the batch means' own error (a few
//! replicas can agree by chance). Also reported: the between-replica
//! standard error sd / sqrt(n), the within-replica one sqrt(sum s_i^2) / n,
//! and every replica's value.

use crate::analysis::results::{
    AverageTablet, AverageTabletSpread, CoatingResults, FrameRecord, SetupResult, ShapeSummary,
    TimeSeries, Uncertainty,
};
pub use crate::analysis::results::{ReplicaStat, ReplicaStats};
use crate::cap_band::CapBand;
use crate::spray::clearance::{FrameClearance, NozzleClearance};
use crate::CoatingError;

/// Combines the replicas' `values` and their own standard errors `stderrs`
/// (0 or `NaN` where a quantity has none); non-finite values are left out
/// of the statistics but kept in the lists.
pub fn combine(values: &[f64], stderrs: &[f64]) -> ReplicaStat {
    let pairs: Vec<(f64, f64)> = values
        .iter()
        .zip(stderrs)
        .filter(|(y, _)| y.is_finite())
        .map(|(y, s)| (*y, if s.is_finite() { s * s } else { 0.0 }))
        .collect();
    let n = pairs.len() as f64;
    let mean = pairs.iter().map(|(y, _)| y).sum::<f64>() / n;
    let within_sum: f64 = pairs.iter().map(|(_, v)| v).sum();
    let sample_variance = if pairs.len() > 1 {
        pairs.iter().map(|(y, _)| (y - mean).powi(2)).sum::<f64>() / (n - 1.0)
    } else {
        f64::NAN
    };
    let tau2 = between_variance(&pairs, sample_variance);
    let stderr = if pairs.len() > 1 {
        (within_sum + n * tau2).sqrt() / n
    } else {
        within_sum.sqrt() / n
    };
    ReplicaStat {
        mean,
        stderr,
        between_replica_stderr: (sample_variance / n).sqrt(),
        within_replica_stderr: within_sum.sqrt() / n,
        between_replica_variance: tau2,
        replicas: values.to_vec(),
        replica_stderrs: stderrs
            .iter()
            .map(|s| if s.is_finite() { *s } else { 0.0 })
            .collect(),
    }
}

/// The DerSimonian-Laird tau^2 of `(value, variance)` pairs; the sample
/// variance when some replica has no error of its own (every weight
/// infinite), `NaN` for fewer than two.
fn between_variance(pairs: &[(f64, f64)], sample_variance: f64) -> f64 {
    if pairs.len() < 2 {
        return f64::NAN;
    }
    if pairs.iter().any(|(_, v)| *v <= 0.0) {
        return sample_variance;
    }
    let weights: Vec<f64> = pairs.iter().map(|(_, v)| 1.0 / v).collect();
    let total: f64 = weights.iter().sum();
    let weighted_mean = pairs
        .iter()
        .zip(&weights)
        .map(|((y, _), w)| w * y)
        .sum::<f64>()
        / total;
    let q: f64 = pairs
        .iter()
        .zip(&weights)
        .map(|((y, _), w)| w * (y - weighted_mean).powi(2))
        .sum();
    let scale = total - weights.iter().map(|w| w * w).sum::<f64>() / total;
    ((q - (pairs.len() as f64 - 1.0)) / scale).max(0.0)
}

impl ReplicaStats {
    /// The statistics of one set-up over `replicas` (the same set-up of
    /// each replica's coating).
    pub fn of(replicas: &[&SetupResult], seeds: &[u64]) -> Self {
        let stat = |value: fn(&SetupResult) -> f64, stderr: fn(&SetupResult) -> f64| {
            let values: Vec<f64> = replicas.iter().map(|r| value(r)).collect();
            let errors: Vec<f64> = replicas.iter().map(|r| stderr(r)).collect();
            combine(&values, &errors)
        };
        let none = |_: &SetupResult| 0.0;
        ReplicaStats {
            count: replicas.len(),
            seeds: seeds.to_vec(),
            thickness_ratio: stat(
                |r| r.main.thickness_ratio,
                |r| r.uncertainty.thickness_ratio_stderr,
            ),
            projected_area_ratio: stat(
                |r| r.main.projected_area_ratio,
                |r| r.uncertainty.thickness_ratio_stderr * r.main.cap_band_area_ratio,
            ),
            normalised_sample_ratio_cylinder: stat(
                |r| r.main.normalised_sample_ratio_cylinder,
                |r| r.uncertainty.normalised_sample_ratio_cylinder_stderr,
            ),
            normalised_sample_ratio_cone: stat(
                |r| r.main.normalised_sample_ratio_cone,
                |r| r.uncertainty.normalised_sample_ratio_cone_stderr,
            ),
            rsd_cap_band: stat(
                |r| r.main.rsd_cap_band,
                |r| r.uncertainty.rsd_cap_band_stderr,
            ),
            rsd_average_tablet: stat(|r| r.main.rsd_average_tablet, none),
            inter_tablet_cov: stat(|r| r.main.inter_tablet_cov, none),
            mean_visits_per_tablet: stat(|r| r.main.mean_visits_per_tablet, none),
        }
    }
}

/// The coating of `replicas` (the same set-ups on beds of `seeds`) taken
/// together: every ratio, RSD, CoV, volume and time the mean over the
/// replicas, with the combined standard errors in `uncertainty` and the
/// details in each set-up's `replicas`; ray hits and per-frame counts
/// pooled (summed); the average tablet the mean over all the replicas'
/// tablets (Eq. 19), the time series the mean per frame, the tablets listed
/// replica after replica.
pub fn combine_results(
    replicas: &[CoatingResults],
    seeds: &[u64],
) -> Result<CoatingResults, CoatingError> {
    let first = replicas
        .first()
        .ok_or_else(|| invalid("no replicas to combine"))?;
    if replicas
        .iter()
        .any(|r| r.setups.len() != first.setups.len())
    {
        return Err(invalid(
            "the replicas were coated with different spray set-ups",
        ));
    }
    let setups = (0..first.setups.len())
        .map(|k| {
            let set: Vec<&SetupResult> = replicas.iter().map(|r| &r.setups[k]).collect();
            combine_setup(&set, seeds)
        })
        .collect::<Result<Vec<_>, _>>()?;
    Ok(CoatingResults {
        frames: replicas.iter().map(|r| r.frames).min().unwrap_or(0),
        frame_interval_s: first.frame_interval_s,
        tablets: first.tablets,
        setups,
    })
}

fn invalid(reason: &str) -> CoatingError {
    CoatingError::Replicas(reason.to_string())
}

fn combine_setup(set: &[&SetupResult], seeds: &[u64]) -> Result<SetupResult, CoatingError> {
    let first = set[0];
    if set.iter().any(|r| {
        r.average_tablet.thickness_m.len() != first.average_tablet.thickness_m.len()
            || r.per_shape.len() != first.per_shape.len()
    }) {
        return Err(invalid("the replicas hold different tablets"));
    }
    let stats = ReplicaStats::of(set, seeds);
    let mean = |f: fn(&SetupResult) -> f64| mean_of(set.iter().map(|r| f(r)));
    let uncertainty = Uncertainty {
        blocks: first.uncertainty.blocks,
        thickness_ratio_stderr: stats.thickness_ratio.stderr,
        normalised_sample_ratio_cylinder_stderr: stats.normalised_sample_ratio_cylinder.stderr,
        normalised_sample_ratio_cone_stderr: stats.normalised_sample_ratio_cone.stderr,
        rsd_cap_band_stderr: stats.rsd_cap_band.stderr,
    };
    Ok(SetupResult {
        setup: first.setup.clone(),
        spray_angle_deg: first.spray_angle_deg,
        main: mean_summary(&set.iter().map(|r| &r.main).collect::<Vec<_>>()),
        per_shape: (0..first.per_shape.len())
            .map(|k| mean_summary(&set.iter().map(|r| &r.per_shape[k]).collect::<Vec<_>>()))
            .collect(),
        deposited_volume_m3: mean(|r| r.deposited_volume_m3),
        sprayed_volume_m3: mean(|r| r.sprayed_volume_m3),
        missed_volume_m3: mean(|r| r.missed_volume_m3),
        pixels_in_zone: first.pixels_in_zone,
        pixel_area_m2: first.pixel_area_m2,
        mean_bed_distance_m: optional_mean(set.iter().map(|r| r.mean_bed_distance_m)),
        nozzle_clearance: pooled_clearance(set),
        uncertainty,
        average_tablet_spread: mean_spread(set),
        series: mean_series(set),
        average_tablet: AverageTablet {
            thickness_m: (0..first.average_tablet.thickness_m.len())
                .map(|j| mean_of(set.iter().map(|r| r.average_tablet.thickness_m[j])))
                .collect(),
            ..first.average_tablet.clone()
        },
        tablets: set.iter().flat_map(|r| r.tablets.iter().cloned()).collect(),
        replicas: Some(stats),
    })
}

/// The mean of the finite values (`NaN` when there is none).
fn mean_of(values: impl Iterator<Item = f64>) -> f64 {
    let (sum, count) = values
        .filter(|v| v.is_finite())
        .fold((0.0, 0usize), |(s, n), v| (s + v, n + 1));
    if count == 0 {
        f64::NAN
    } else {
        sum / count as f64
    }
}

fn optional_mean(values: impl Iterator<Item = Option<f64>>) -> Option<f64> {
    let known: Vec<f64> = values.flatten().collect();
    (!known.is_empty()).then(|| mean_of(known.into_iter()))
}

fn mean_summary(set: &[&ShapeSummary]) -> ShapeSummary {
    let mean = |f: fn(&ShapeSummary) -> f64| mean_of(set.iter().map(|s| f(s)));
    let pooled = |f: fn(&ShapeSummary) -> [u64; 2]| {
        set.iter()
            .map(|s| f(s))
            .fold([0, 0], |a, h| [a[0] + h[0], a[1] + h[1]])
    };
    ShapeSummary {
        shape: set[0].shape.clone(),
        tablet_count: set[0].tablet_count,
        cap_band_area_ratio: set[0].cap_band_area_ratio,
        thickness_ratio: mean(|s| s.thickness_ratio),
        projected_area_ratio: mean(|s| s.projected_area_ratio),
        sample_ratio_cylinder: mean(|s| s.sample_ratio_cylinder),
        sample_ratio_cone: mean(|s| s.sample_ratio_cone),
        normalised_sample_ratio_cylinder: mean(|s| s.normalised_sample_ratio_cylinder),
        normalised_sample_ratio_cone: mean(|s| s.normalised_sample_ratio_cone),
        cylinder_hits_cap_band: pooled(|s| s.cylinder_hits_cap_band),
        cone_hits_cap_band: pooled(|s| s.cone_hits_cap_band),
        rsd_average_tablet: mean(|s| s.rsd_average_tablet),
        rsd_cap_band: mean(|s| s.rsd_cap_band),
        inter_tablet_cov: mean(|s| s.inter_tablet_cov),
        mean_intra_tablet_rsd: mean(|s| s.mean_intra_tablet_rsd),
        coating_volume_m3: mean(|s| s.coating_volume_m3),
        mean_visits_per_tablet: mean(|s| s.mean_visits_per_tablet),
        mean_time_per_visit_s: mean(|s| s.mean_time_per_visit_s),
    }
}

/// The average tablet's spread over the replicas: every part the mean of
/// the replicas' values; the pattern variance's standard error that of
/// their mean, combined as every other quantity's ([`combine`]: each
/// replica's own error, from the three pairings of its quarters, with the
/// scatter between the replicas), so that it falls as one over the square
/// root of the replicas, as the mean's error does.
fn mean_spread(set: &[&SetupResult]) -> AverageTabletSpread {
    let mean = |f: fn(&AverageTabletSpread) -> f64| {
        mean_of(set.iter().map(|r| f(&r.average_tablet_spread)))
    };
    let pattern = combine(
        &set.iter()
            .map(|r| r.average_tablet_spread.within_region_pattern_variance)
            .collect::<Vec<_>>(),
        &set.iter()
            .map(|r| {
                r.average_tablet_spread
                    .within_region_pattern_variance_stderr
            })
            .collect::<Vec<_>>(),
    );
    AverageTabletSpread {
        within_region_rsd: mean(|s| s.within_region_rsd),
        within_region_noise_rsd: mean(|s| s.within_region_noise_rsd),
        within_region_pattern_rsd: mean(|s| s.within_region_pattern_rsd),
        within_region_pattern_variance: pattern.mean,
        within_region_pattern_variance_stderr: pattern.stderr,
        rsd_average_tablet_noise_free: mean(|s| s.rsd_average_tablet_noise_free),
        rsd_average_tablet_even: mean(|s| s.rsd_average_tablet_even),
        rsd_average_tablet_odd: mean(|s| s.rsd_average_tablet_odd),
    }
}

/// The nozzle clearance of all the replicas' frames together.
fn pooled_clearance(set: &[&SetupResult]) -> NozzleClearance {
    let all = set.iter().map(|r| &r.nozzle_clearance);
    let sum = |f: fn(&NozzleClearance) -> usize| all.clone().map(f).sum::<usize>();
    let pixels: Option<u64> = all.clone().map(|c| c.pixels_behind_nozzle_plane).sum();
    NozzleClearance {
        frames_with_buried_nozzle: sum(|c| c.frames_with_buried_nozzle),
        frames_with_tablets_above_nozzle_plane: sum(|c| c.frames_with_tablets_above_nozzle_plane),
        mean_tablets_at_nozzle_plane: mean_of(all.clone().map(|c| c.mean_tablets_at_nozzle_plane)),
        max_tablets_at_nozzle_plane: all
            .clone()
            .map(|c| c.max_tablets_at_nozzle_plane)
            .max()
            .unwrap_or(0),
        max_tablets_near_nozzle: all
            .clone()
            .map(|c| c.max_tablets_near_nozzle)
            .max()
            .unwrap_or(0),
        pixels_behind_nozzle_plane: pixels,
        fraction_of_zone_behind_nozzle_plane: optional_mean(
            all.clone().map(|c| c.fraction_of_zone_behind_nozzle_plane),
        ),
        min_bed_clearance_mm: all
            .clone()
            .filter_map(|c| c.min_bed_clearance_mm)
            .reduce(f64::min),
        median_bed_clearance_mm: optional_mean(all.map(|c| c.median_bed_clearance_mm)),
    }
}

/// The replicas' series frame by frame (as many frames as the shortest):
/// ratios, RSDs, CoVs and volumes averaged, counts summed.
fn mean_series(set: &[&SetupResult]) -> TimeSeries {
    let frames = set.iter().map(|r| r.series.len()).min().unwrap_or(0);
    (0..frames)
        .map(|i| {
            let replicas: Vec<FrameRecord> = set.iter().map(|r| r.series.frame(i)).collect();
            mean_frame(&replicas)
        })
        .collect()
}

/// One frame over the replicas (`frames`, one each, at least one): the time
/// of the first, ratios, RSDs, CoVs and volumes averaged, counts summed,
/// the clearances combined as those of guns.
fn mean_frame(frames: &[FrameRecord]) -> FrameRecord {
    let mean = |f: fn(&FrameRecord) -> f64| mean_of(frames.iter().map(f));
    let sum = |f: fn(&FrameRecord) -> u64| frames.iter().map(f).sum::<u64>();
    let hits = |f: fn(&FrameRecord) -> CapBand<u64>| {
        frames.iter().map(f).fold(CapBand::default(), |a, h| a + h)
    };
    FrameRecord {
        time_s: frames[0].time_s,
        thickness_ratio: mean(|f| f.thickness_ratio),
        projected_area_ratio: mean(|f| f.projected_area_ratio),
        sample_ratio_cylinder: mean(|f| f.sample_ratio_cylinder),
        sample_ratio_cone: mean(|f| f.sample_ratio_cone),
        rsd_average_tablet: mean(|f| f.rsd_average_tablet),
        rsd_cap_band: mean(|f| f.rsd_cap_band),
        inter_tablet_cov: mean(|f| f.inter_tablet_cov),
        deposited_volume_m3: mean(|f| f.deposited_volume_m3),
        sprayed_volume_m3: mean(|f| f.sprayed_volume_m3),
        missed_volume_m3: mean(|f| f.missed_volume_m3),
        frame_cap_pixels: sum(|f| f.frame_cap_pixels),
        frame_band_pixels: sum(|f| f.frame_band_pixels),
        frame_tablets_in_zone: frames.iter().map(|f| f.frame_tablets_in_zone).sum(),
        bed_distance_m: optional_mean(frames.iter().map(|f| f.bed_distance_m)),
        frame_clearance: (frames.iter().map(|f| f.frame_clearance))
            .fold(FrameClearance::default(), FrameClearance::with),
        frame_pixels_behind_nozzle_plane: sum(|f| f.frame_pixels_behind_nozzle_plane),
        frame_cylinder_hits_cap_band: hits(|f| f.frame_cylinder_hits_cap_band),
        frame_cone_hits_cap_band: hits(|f| f.frame_cone_hits_cap_band),
    }
}
