//! What a coating run reports, per spray set-up (serde, for `coating.json`),
//! and the time series as `*_series.csv`.

use serde::{Deserialize, Serialize};

use crate::cap_band::CapBand;
use crate::spray::clearance::{FrameClearance, NozzleClearance};
use crate::spray::setup::SpraySetup;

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

/// Declares [`FrameRecord`] (one frame) and [`TimeSeries`] (one list per
/// field, one entry per frame) from one list of fields, so the two cannot
/// drift apart, with the moves of a frame between them.
macro_rules! frame_fields {
    ($($(#[doc = $doc:literal])* $field:ident: $ty:ty,)*) => {
        /// One frame of the time series of a set-up (the main shape): an
        /// entry of each list of [`TimeSeries`], a row of `*_series.csv`.
        #[derive(Debug, Clone, Copy, Default, PartialEq)]
        pub struct FrameRecord {
            $($(#[doc = $doc])* pub $field: $ty,)*
        }

        /// Time series of one set-up (the main shape), one entry per frame
        /// (the form of `coating.json` and `results.json`).
        #[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
        pub struct TimeSeries {
            $($(#[doc = $doc])* pub $field: Vec<$ty>,)*
        }

        impl TimeSeries {
            /// Appends `frame` to every list.
            pub fn push(&mut self, frame: FrameRecord) {
                $(self.$field.push(frame.$field);)*
            }

            /// Frame `index` (panics past the end of a list).
            pub fn frame(&self, index: usize) -> FrameRecord {
                FrameRecord {
                    $($field: self.$field[index],)*
                }
            }
        }
    };
}

frame_fields! {
    /// Frame times, s.
    time_s: f64,
    /// mu_c / mu_b of the average tablet so far (Eqs. 19-21).
    thickness_ratio: f64,
    /// alpha so far (Eq. 4).
    projected_area_ratio: f64,
    /// m_c / m_b of the cylinder rays so far (Eq. 6).
    sample_ratio_cylinder: f64,
    /// m_c / m_b of the cone rays so far (Eq. 6).
    sample_ratio_cone: f64,
    /// RSD of the average tablet so far (Eq. 9).
    rsd_average_tablet: f64,
    /// Cap-to-band RSD so far (Eq. 12).
    rsd_cap_band: f64,
    /// Inter-tablet CoV of coating volume so far.
    inter_tablet_cov: f64,
    /// Volume deposited on tablets so far, m^3.
    deposited_volume_m3: f64,
    /// Volume sprayed so far (n_p V_p dt per frame), m^3.
    sprayed_volume_m3: f64,
    /// Volume that hit no tablet so far, m^3.
    missed_volume_m3: f64,
    /// Zone pixels on caps of the main shape in the frame.
    frame_cap_pixels: u64,
    /// Zone pixels on bands of the main shape in the frame.
    frame_band_pixels: u64,
    /// Tablets that received pixels in the frame.
    frame_tablets_in_zone: u32,
    /// Bed distance used for the cone in the frame, m (`None` when unknown).
    bed_distance_m: Option<f64>,
    /// The nozzle's clearance in the frame ([`crate::spray::clearance`]).
    frame_clearance: FrameClearance,
    /// Zone pixels where the orthographic image clipped a tablet at the
    /// nozzle plane in the frame (0 for the perspective image).
    frame_pixels_behind_nozzle_plane: u64,
    /// Cylinder rays of the frame that hit a cap / a band of the main shape.
    frame_cylinder_hits_cap_band: CapBand<u64>,
    /// Cone rays of the frame that hit a cap / a band of the main shape.
    frame_cone_hits_cap_band: CapBand<u64>,
}

impl TimeSeries {
    /// Frames in the series.
    pub fn len(&self) -> usize {
        self.time_s.len()
    }

    /// Whether the series has no frame.
    pub fn is_empty(&self) -> bool {
        self.time_s.is_empty()
    }

    /// The frames in order.
    pub fn frames(&self) -> impl Iterator<Item = FrameRecord> + '_ {
        (0..self.len()).map(|index| self.frame(index))
    }

    /// The series as `*_series.csv`: a header of the columns' names, then
    /// one row per frame ([`FrameRecord::csv_row`]).
    pub fn to_csv(&self) -> String {
        let mut text = SERIES_CSV_COLUMNS.map(|(name, _)| name).join(",");
        text.push('\n');
        for frame in self.frames() {
            text.push_str(&frame.csv_row());
            text.push('\n');
        }
        text
    }
}

impl FromIterator<FrameRecord> for TimeSeries {
    fn from_iter<I: IntoIterator<Item = FrameRecord>>(frames: I) -> Self {
        let mut series = TimeSeries::default();
        frames.into_iter().for_each(|frame| series.push(frame));
        series
    }
}

impl FrameRecord {
    /// The frame's row of `*_series.csv`, without its line end.
    pub fn csv_row(&self) -> String {
        SERIES_CSV_COLUMNS.map(|(_, cell)| cell(self)).join(",")
    }
}

/// The columns of `*_series.csv`: each one's name and how a frame writes
/// it (volumes in `{:e}`, an unknown distance empty, the rest as Rust
/// prints them).
const SERIES_CSV_COLUMNS: [(&str, CsvCell); 18] = [
    ("time_s", |f| f.time_s.to_string()),
    ("thickness_ratio", |f| f.thickness_ratio.to_string()),
    ("projected_area_ratio", |f| {
        f.projected_area_ratio.to_string()
    }),
    ("sample_ratio_cylinder", |f| {
        f.sample_ratio_cylinder.to_string()
    }),
    ("sample_ratio_cone", |f| f.sample_ratio_cone.to_string()),
    ("rsd_average_tablet", |f| f.rsd_average_tablet.to_string()),
    ("rsd_cap_band", |f| f.rsd_cap_band.to_string()),
    ("inter_tablet_cov", |f| f.inter_tablet_cov.to_string()),
    ("deposited_volume_m3", |f| {
        format!("{:e}", f.deposited_volume_m3)
    }),
    ("sprayed_volume_m3", |f| {
        format!("{:e}", f.sprayed_volume_m3)
    }),
    ("missed_volume_m3", |f| format!("{:e}", f.missed_volume_m3)),
    ("frame_cap_pixels", |f| f.frame_cap_pixels.to_string()),
    ("frame_band_pixels", |f| f.frame_band_pixels.to_string()),
    ("frame_tablets_in_zone", |f| {
        f.frame_tablets_in_zone.to_string()
    }),
    ("bed_distance_m", |f| optional_cell(f.bed_distance_m)),
    ("frame_tablets_at_nozzle_plane", |f| {
        f.frame_clearance.tablets_at_nozzle_plane.to_string()
    }),
    ("frame_pixels_behind_nozzle_plane", |f| {
        f.frame_pixels_behind_nozzle_plane.to_string()
    }),
    ("frame_bed_clearance_m", |f| {
        optional_cell(f.frame_clearance.bed_clearance_m)
    }),
];

/// How a frame writes one cell of `*_series.csv`.
type CsvCell = fn(&FrameRecord) -> String;

/// A CSV cell of an optional value: empty when it is unknown.
fn optional_cell(value: Option<f64>) -> String {
    value.map_or(String::new(), |v| v.to_string())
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
    /// the tablets into halves; over replicas, the combined error of their
    /// mean ([`crate::analysis::replicas::combine`]).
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
    /// Whether the bed reached the nozzle ([`crate::spray::clearance`]); its keys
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
    /// over the replicas ([`crate::analysis::replicas`]); absent for one run.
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

#[cfg(test)]
mod tests {
    use super::*;

    /// A frame whose every field differs, with a value of each way a cell
    /// is written: plain, small, exponent, `NaN`, unknown.
    fn frame() -> FrameRecord {
        FrameRecord {
            time_s: 0.05,
            thickness_ratio: 1.25,
            projected_area_ratio: 0.00001,
            sample_ratio_cylinder: f64::NAN,
            sample_ratio_cone: 2.0,
            rsd_average_tablet: 0.5,
            rsd_cap_band: 0.125,
            inter_tablet_cov: 3.0,
            deposited_volume_m3: 1.5e-9,
            sprayed_volume_m3: 2e-9,
            missed_volume_m3: 0.0,
            frame_cap_pixels: 12,
            frame_band_pixels: 5,
            frame_tablets_in_zone: 3,
            bed_distance_m: None,
            frame_clearance: FrameClearance {
                tablets_at_nozzle_plane: 1,
                tablets_above_nozzle_plane: 0,
                tablets_near_nozzle: 2,
                bed_clearance_m: Some(-0.002),
            },
            frame_pixels_behind_nozzle_plane: 7,
            frame_cylinder_hits_cap_band: CapBand { cap: 3, band: 4 },
            frame_cone_hits_cap_band: CapBand { cap: 5, band: 6 },
        }
    }

    #[test]
    fn series_csv_has_the_header_and_one_row_per_frame() {
        let mut series: TimeSeries = [frame()].into_iter().collect();
        series.push(FrameRecord {
            bed_distance_m: Some(0.1),
            ..frame()
        });
        let expected = "time_s,thickness_ratio,projected_area_ratio,sample_ratio_cylinder,\
            sample_ratio_cone,rsd_average_tablet,rsd_cap_band,inter_tablet_cov,\
            deposited_volume_m3,sprayed_volume_m3,missed_volume_m3,frame_cap_pixels,\
            frame_band_pixels,frame_tablets_in_zone,bed_distance_m,\
            frame_tablets_at_nozzle_plane,frame_pixels_behind_nozzle_plane,\
            frame_bed_clearance_m\n\
            0.05,1.25,0.00001,NaN,2,0.5,0.125,3,1.5e-9,2e-9,0e0,12,5,3,,1,7,-0.002\n\
            0.05,1.25,0.00001,NaN,2,0.5,0.125,3,1.5e-9,2e-9,0e0,12,5,3,0.1,1,7,-0.002\n";
        assert_eq!(series.to_csv(), expected);
        assert_eq!(
            TimeSeries::default().to_csv(),
            expected.lines().next().unwrap_or_default().to_owned() + "\n"
        );
    }

    #[test]
    fn a_frame_goes_into_the_series_and_back() {
        let mut series = TimeSeries::default();
        series.push(frame());
        series.push(FrameRecord {
            time_s: 0.1,
            ..frame()
        });
        assert_eq!(series.len(), 2);
        assert_eq!(series.frame(1).time_s, 0.1);
        assert_eq!(
            series.frame(0).frame_cone_hits_cap_band,
            frame().frame_cone_hits_cap_band
        );
        assert_eq!(series.time_s, [0.05, 0.1]);
    }

    #[test]
    fn the_series_keeps_its_json_form_of_one_list_per_field() {
        // Without the NaN, which JSON writes as null and cannot read back.
        let finite = FrameRecord {
            sample_ratio_cylinder: 1.0,
            ..frame()
        };
        let series: TimeSeries = [finite].into_iter().collect();
        let json = serde_json::to_value(&series).expect("serialises");
        assert_eq!(
            json["frame_cylinder_hits_cap_band"],
            serde_json::json!([[3, 4]])
        );
        assert_eq!(json["bed_distance_m"], serde_json::json!([null]));
        assert_eq!(json["frame_cap_pixels"], serde_json::json!([12]));
        let back: TimeSeries = serde_json::from_value(json).expect("reads back");
        assert_eq!(back.frame(0), finite);
    }
}
