//! The numbers of a sweep (`sweep.json`, and each point of a design): the
//! ratio and its error at every spray angle and where it crosses 1, as
//! [`crate::study::sweep`] finds them.

use serde::{Deserialize, Serialize};

/// A number written by serde_json, which writes NaN as `null`: `null`
/// reads back as NaN (a sweep of a short run may have undefined ratios).
fn nan_from_null<'de, D: serde::Deserializer<'de>>(deserializer: D) -> Result<f64, D::Error> {
    Ok(Option::<f64>::deserialize(deserializer)?.unwrap_or(f64::NAN))
}

fn not_a_number() -> f64 {
    f64::NAN
}

/// One angle of the sweep.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct SweepPoint {
    /// Spray angle theta, degrees.
    #[serde(deserialize_with = "nan_from_null")]
    pub spray_angle_deg: f64,
    /// mu_c / mu_b of the average tablet (Eqs. 19-21).
    #[serde(deserialize_with = "nan_from_null")]
    pub thickness_ratio: f64,
    /// Standard error of the ratio from batch means over blocks of frames.
    #[serde(deserialize_with = "nan_from_null")]
    pub thickness_ratio_stderr: f64,
    /// Normalised sample ratio of the cylinder rays (Eq. 7).
    #[serde(deserialize_with = "nan_from_null")]
    pub normalised_sample_ratio_cylinder: f64,
    /// Normalised sample ratio of the cone rays (Eq. 7).
    #[serde(default = "not_a_number", deserialize_with = "nan_from_null")]
    pub normalised_sample_ratio_cone: f64,
    /// The share of the zone's pixels, over all frames, where the image
    /// method saw through tablets at the nozzle plane (`docs/coating.md`,
    /// "Nozzle clearance").
    #[serde(default)]
    pub fraction_of_zone_behind_nozzle_plane: Option<f64>,
    /// Cap-to-band RSD (Eq. 12).
    #[serde(deserialize_with = "nan_from_null")]
    pub rsd_cap_band: f64,
    /// The coefficient of variation of the coat between tablets.
    #[serde(deserialize_with = "nan_from_null")]
    pub inter_tablet_cov: f64,
    /// With replicas: each replica's thickness ratio (absent for one).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub thickness_ratio_replicas: Vec<f64>,
    /// With replicas: the replicas' standard deviation over sqrt(n).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub thickness_ratio_between_replica_stderr: Option<f64>,
}

/// Where the ratio crosses 1.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Crossing {
    /// Interpolated angle, degrees.
    #[serde(deserialize_with = "nan_from_null")]
    pub spray_angle_deg: f64,
    /// Its standard uncertainty, degrees (from the two ratios' standard errors).
    #[serde(deserialize_with = "nan_from_null")]
    pub uncertainty_deg: f64,
}

/// The sweep's result for the trajectory's main shape.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct SweepResult {
    /// The shape.
    pub shape: String,
    /// beta of the shape.
    #[serde(deserialize_with = "nan_from_null")]
    pub cap_band_area_ratio: f64,
    /// Frames coated.
    pub frames: usize,
    /// Every angle.
    pub points: Vec<SweepPoint>,
    /// Every crossing of 1 (usually one), in angle order; with replicas,
    /// of their mean ratio.
    pub crossings: Vec<Crossing>,
    /// Replicas swept (1 for one trajectory).
    #[serde(default = "one", skip_serializing_if = "is_one")]
    pub replicas: usize,
    /// With replicas: each replica's own crossings.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub replica_crossings: Vec<Vec<Crossing>>,
}

fn one() -> usize {
    1
}

fn is_one(n: &usize) -> bool {
    *n == 1
}
