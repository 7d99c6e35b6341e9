//! What a coating run reports, per spray set-up (serde, for `coating.json`).

use serde::{Deserialize, Serialize};

use crate::clearance::{FrameClearance, NozzleClearance};
use crate::setup::SpraySetup;

/// The headline quantities of one shape under one spray set-up.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ShapeSummary {
    /// The shape's name.
    pub shape: String,
    /// Tablets of this shape (`tablet_count`: the set-up's `tablets` are
    /// the per-tablet results beside this summary in `results.json`).
    pub tablet_count: usize,
    /// beta = S_c / S_b of the mesh (Eq. 11).
    pub cap_band_area_ratio: f64,
    /// mu_c / mu_b of the average tablet (Eqs. 19-21), at the end.
    pub thickness_ratio: f64,
    /// alpha = (mu_c / mu_b) beta (Eq. 4).
    pub projected_area_ratio: f64,
    /// Raw m_c / m_b of the cylinder rays (Eq. 6).
    pub sample_ratio_cylinder: f64,
    /// Raw m_c / m_b of the cone rays (Eq. 6).
    pub sample_ratio_cone: f64,
    /// (m_c / m_b) / beta of the cylinder rays (Eq. 7).
    pub normalised_sample_ratio_cylinder: f64,
    /// (m_c / m_b) / beta of the cone rays (Eq. 7).
    pub normalised_sample_ratio_cone: f64,
    /// Cylinder rays that hit a cap / a band of this shape.
    pub cylinder_hits_cap_band: [u64; 2],
    /// Cone rays that hit a cap / a band of this shape.
    pub cone_hits_cap_band: [u64; 2],
    /// RSD of the average tablet over its triangles (Eq. 9).
    pub rsd_average_tablet: f64,
    /// The cap-to-band RSD from alpha and beta (Eq. 12).
    pub rsd_cap_band: f64,
    /// CoV of the coating volume over the tablets of this shape.
    pub inter_tablet_cov: f64,
    /// Mean over these tablets of their intra-tablet RSD (Eq. 9 per tablet),
    /// over the tablets that received coating.
    pub mean_intra_tablet_rsd: f64,
    /// Coating volume on these tablets, m^3.
    pub coating_volume_m3: f64,
    /// Mean number of visits to the zone per tablet.
    pub mean_visits_per_tablet: f64,
    /// Mean time per visit, s.
    pub mean_time_per_visit_s: f64,
}

/// Time series of one set-up (the main shape), one entry per frame.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct TimeSeries {
    /// Frame times, s.
    pub time_s: Vec<f64>,
    /// mu_c / mu_b of the average tablet so far (Eqs. 19-21).
    pub thickness_ratio: Vec<f64>,
    /// alpha so far (Eq. 4).
    pub projected_area_ratio: Vec<f64>,
    /// m_c / m_b of the cylinder rays so far (Eq. 6).
    pub sample_ratio_cylinder: Vec<f64>,
    /// m_c / m_b of the cone rays so far (Eq. 6).
    pub sample_ratio_cone: Vec<f64>,
    /// RSD of the average tablet so far (Eq. 9).
    pub rsd_average_tablet: Vec<f64>,
    /// Cap-to-band RSD so far (Eq. 12).
    pub rsd_cap_band: Vec<f64>,
    /// Inter-tablet CoV of coating volume so far.
    pub inter_tablet_cov: Vec<f64>,
    /// Volume deposited on tablets so far, m^3.
    pub deposited_volume_m3: Vec<f64>,
    /// Volume sprayed so far (n_p V_p dt per frame), m^3.
    pub sprayed_volume_m3: Vec<f64>,
    /// Volume that hit no tablet so far, m^3.
    pub missed_volume_m3: Vec<f64>,
    /// Zone pixels on caps of the main shape in the frame.
    pub frame_cap_pixels: Vec<u64>,
    /// Zone pixels on bands of the main shape in the frame.
    pub frame_band_pixels: Vec<u64>,
    /// Tablets that received pixels in the frame.
    pub frame_tablets_in_zone: Vec<u32>,
    /// Bed distance used for the cone in the frame, m (`None` when unknown).
    pub bed_distance_m: Vec<Option<f64>>,
    /// The nozzle's clearance in the frame ([`crate::clearance`]).
    pub frame_clearance: Vec<FrameClearance>,
    /// Zone pixels where the orthographic image clipped a tablet at the
    /// nozzle plane in the frame (0 for the perspective image).
    pub frame_pixels_behind_nozzle_plane: Vec<u64>,
    /// Cylinder rays of the frame that hit a cap / a band of the main shape.
    pub frame_cylinder_hits_cap_band: Vec<[u64; 2]>,
    /// Cone rays of the frame that hit a cap / a band of the main shape.
    pub frame_cone_hits_cap_band: Vec<[u64; 2]>,
}

/// Standard errors of the main shape's ratios by batch means over
/// [`BLOCKS`] consecutive blocks of frames
/// ([`crate::analysis::block_ratio_stderr`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Uncertainty {
    /// Blocks of frames.
    pub blocks: usize,
    /// Of mu_c / mu_b.
    pub thickness_ratio_stderr: f64,
    /// Of the cylinder rays' normalised sample ratio (Eq. 7).
    pub normalised_sample_ratio_cylinder_stderr: f64,
    /// Of the cone rays' normalised sample ratio (Eq. 7).
    pub normalised_sample_ratio_cone_stderr: f64,
    /// Of Eq. 12, propagated from the thickness ratio's.
    pub rsd_cap_band_stderr: f64,
}

/// Blocks of frames for the batch-means standard errors (as `pancoat sweep`).
pub const BLOCKS: usize = 8;

/// The average tablet's Eq. 9 taken apart (Eq. 9^2 = Eq. 12^2 + w^2), with
/// the within-region spread w split into noise and pattern by the average
/// tablets of the even and the odd tablet ids
/// ([`crate::analysis::WithinRegionSplit`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct AverageTabletSpread {
    /// w, the within-region RSD of the average tablet.
    pub within_region_rsd: f64,
    /// The part of w that is sampling noise.
    pub within_region_noise_rsd: f64,
    /// The part of w that is a real pattern, sqrt(max(0, pattern variance)).
    pub within_region_pattern_rsd: f64,
    /// The pattern's variance as estimated (may be below 0 when the noise
    /// dominates).
    pub within_region_pattern_variance: f64,
    /// Its standard error: the spread (sample standard deviation) of the
    /// estimates from the three ways of pairing the quarters `k mod 4` of
    /// the tablets into halves.
    pub within_region_pattern_variance_stderr: f64,
    /// Eq. 9 without the noise: sqrt(Eq. 12^2 + pattern variance).
    pub rsd_average_tablet_noise_free: f64,
    /// Eq. 9 of the even ids' average tablet.
    pub rsd_average_tablet_even: f64,
    /// Eq. 9 of the odd ids' average tablet.
    pub rsd_average_tablet_odd: f64,
}

/// The coating of one tablet.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TabletCoating {
    /// Shape index.
    pub shape: u32,
    /// Coating volume, m^3.
    pub volume_m3: f64,
    /// The part of it on the cap, m^3 (the band's is the rest).
    #[serde(default)]
    pub cap_volume_m3: f64,
    /// Intra-tablet RSD over its triangles (Eq. 9); `NaN` if uncoated or
    /// when the per-tablet maps are not kept.
    pub intra_rsd: f64,
    /// Visits to the zone (runs of consecutive frames with pixels).
    pub visits: u32,
    /// Time in the zone, s (frames with pixels times the frame interval).
    pub time_in_zone_s: f64,
    /// Mean time per visit, s (`NaN` if it never visited).
    pub time_per_visit_s: f64,
}

/// The average tablet of the main shape (Eq. 19) with its mesh data.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AverageTablet {
    /// The shape.
    pub shape: String,
    /// h_j of each triangle, m.
    pub thickness_m: Vec<f64>,
    /// A_j of each triangle, m^2.
    pub area_m2: Vec<f64>,
    /// Whether each triangle is on the cap.
    pub is_cap: Vec<bool>,
}

/// Everything one spray set-up produced.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SetupResult {
    /// The set-up as configured.
    pub setup: SpraySetup,
    /// Its spray angle theta, degrees.
    pub spray_angle_deg: f64,
    /// The main shape's summary (the shape most tablets have).
    #[serde(flatten)]
    pub main: ShapeSummary,
    /// Every shape's summary (the main one included).
    pub per_shape: Vec<ShapeSummary>,
    /// Volume deposited on all tablets, m^3.
    pub deposited_volume_m3: f64,
    /// Volume sprayed (n_p V_p dt per frame), m^3.
    pub sprayed_volume_m3: f64,
    /// Volume that hit no tablet, m^3 (sprayed = deposited + missed).
    pub missed_volume_m3: f64,
    /// Pixels in the zone, n_p (Eq. 1).
    pub pixels_in_zone: u64,
    /// Area per pixel A_p, m^2 (Eq. 1).
    pub pixel_area_m2: f64,
    /// Mean bed distance used for the cone over the frames where it was known, m.
    pub mean_bed_distance_m: Option<f64>,
    /// Whether the bed reached the nozzle ([`crate::clearance`]); its keys
    /// sit beside the ratios in `coating.json`.
    #[serde(flatten)]
    pub nozzle_clearance: NozzleClearance,
    /// Standard errors of the main shape's ratios.
    pub uncertainty: Uncertainty,
    /// The main shape's Eq. 9 taken apart into cap-to-band, pattern and noise.
    pub average_tablet_spread: AverageTabletSpread,
    /// The time series.
    pub series: TimeSeries,
    /// The average tablet of the main shape.
    pub average_tablet: AverageTablet,
    /// Per tablet.
    pub tablets: Vec<TabletCoating>,
    /// When the set-up is the mean of independent replicas: each quantity
    /// over the replicas ([`crate::replicas`]); absent for one run.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub replicas: Option<ReplicaStats>,
}

/// The results of a coating run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CoatingResults {
    /// Frames processed.
    pub frames: usize,
    /// Frame interval Delta t of Eq. 18, s.
    pub frame_interval_s: f64,
    /// Tablets.
    pub tablets: usize,
    /// One entry per spray set-up, in the order given.
    pub setups: Vec<SetupResult>,
}

/// One quantity over the replicas.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ReplicaStat {
    /// The mean over the replicas with a finite value.
    pub mean: f64,
    /// Its combined standard error (between-replica scatter and each run's
    /// batch means; the combination is that of the `replicas` module).
    pub stderr: f64,
    /// The replicas' sample standard deviation over sqrt(n) (`NaN` for one
    /// replica).
    pub between_replica_stderr: f64,
    /// sqrt(sum s_i^2) / n: the error of the mean if the runs' batch means
    /// told all.
    pub within_replica_stderr: f64,
    /// tau^2, the bed-to-bed variance beyond the runs' own noise.
    pub between_replica_variance: f64,
    /// Each replica's value, in seed order.
    pub replicas: Vec<f64>,
    /// Each replica's own standard error (0 where it has none).
    pub replica_stderrs: Vec<f64>,
}

/// The quantities of one spray set-up over the replicas (`results.json`
/// and `coating.json`, key `replicas` of each set-up).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ReplicaStats {
    /// Replicas combined.
    pub count: usize,
    /// Their filling seeds.
    pub seeds: Vec<u64>,
    /// mu_c / mu_b (Eqs. 19-21).
    pub thickness_ratio: ReplicaStat,
    /// alpha (Eq. 4).
    pub projected_area_ratio: ReplicaStat,
    /// The cylinder rays' normalised sample ratio (Eq. 7).
    pub normalised_sample_ratio_cylinder: ReplicaStat,
    /// The cone rays' normalised sample ratio (Eq. 7).
    pub normalised_sample_ratio_cone: ReplicaStat,
    /// The cap-to-band RSD (Eq. 12).
    pub rsd_cap_band: ReplicaStat,
    /// The average tablet's RSD (Eq. 9).
    pub rsd_average_tablet: ReplicaStat,
    /// The coefficient of variation between tablets.
    pub inter_tablet_cov: ReplicaStat,
    /// Visits to the zone per tablet.
    pub mean_visits_per_tablet: ReplicaStat,
}
