//! The numbers of a design (`results.json` of `pancoat design`, and each
//! point's `point.json`): where every point of the grid stood and its best
//! spray angle, as [`crate::study::design`] finds them.

use pancoat_geometry::ShapeName;
use serde::{Deserialize, Serialize};

use super::sweep::SweepResult;
use crate::config::{DesignConfig, StudyConfig};

/// One point of the grid.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PointSpec {
    /// The tablet shape.
    pub shape: ShapeName,
    /// Pan speed, rpm.
    pub speed_rpm: f64,
    /// Tablets in the pan.
    pub tablet_count: usize,
    /// Friction coefficient (`None`: the config's).
    pub friction: Option<f64>,
}

impl PointSpec {
    /// The point's folder name, e.g. `flat-20rpm-1000` or
    /// `flat-20rpm-1000-mu0.5`.
    pub fn label(&self) -> String {
        let mut label = format!(
            "{}-{}rpm-{}",
            self.shape.as_str(),
            self.speed_rpm,
            self.tablet_count
        );
        if let Some(mu) = self.friction {
            label.push_str(&format!("-mu{mu}"));
        }
        label
    }

    /// `base` with this point's shape, speed, count and friction.
    pub fn config(&self, base: &StudyConfig) -> StudyConfig {
        let mut config = base.clone();
        config.design = None;
        config.tablets.shape = self.shape;
        config.tablets.mesh_file = None;
        config.tablets.clump_file = None;
        config.tablets.spheres = None;
        config.tablets.count = self.tablet_count;
        config.pan.speed_rpm = self.speed_rpm;
        if let Some(mu) = self.friction {
            config.materials.tablet_tablet.friction = mu;
            config.materials.tablet_pan.friction = mu;
        }
        config
    }
}

/// The answer at one point.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct DesignPoint {
    /// Where it stood in the grid.
    pub spec: PointSpec,
    /// Its folder under `points/`.
    pub label: String,
    /// The hash of its config ([`StudyConfig::hash`]): a point is reused
    /// only for the same config.
    pub config_hash: String,
    /// `omega^2 R / g` of the pan.
    pub froude_number: f64,
    /// The first angle at which the thickness ratio (with replicas, their
    /// mean) crosses 1, degrees.
    pub best_angle_deg: Option<f64>,
    /// Its standard uncertainty, degrees.
    pub best_angle_uncertainty_deg: Option<f64>,
    /// The inter-tablet CoV there (interpolated between the two angles).
    pub inter_tablet_cov_at_best: Option<f64>,
    /// The sweep: every angle's ratio, its error and the crossings.
    pub sweep: SweepResult,
    /// Wall seconds of the DEM and of the sweep (0 when read back).
    pub wall_s: [f64; 2],
}

/// A whole design (`results.json`).
#[derive(Debug, Clone, Serialize)]
pub struct DesignResults {
    /// The pancoat that ran it.
    pub pancoat_version: String,
    /// The base config's hash.
    pub config_hash: String,
    /// The grid.
    pub design: DesignConfig,
    /// Every point, in the grid's order.
    pub points: Vec<DesignPoint>,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_point_changes_only_its_own_keys() {
        let base = StudyConfig::default();
        let spec = PointSpec {
            shape: ShapeName::Star,
            speed_rpm: 30.0,
            tablet_count: 600,
            friction: Some(0.3),
        };
        let config = spec.config(&base);
        assert_eq!(config.tablets.shape, ShapeName::Star);
        assert_eq!(config.tablets.count, 600);
        assert_eq!(config.pan.speed_rpm, 30.0);
        assert_eq!(config.materials.tablet_pan.friction, 0.3);
        assert_eq!(config.materials.tablet_tablet.friction, 0.3);
        assert_eq!(config.pan.radius_mm, base.pan.radius_mm);
        assert_eq!(config.dem, base.dem);
        assert_eq!(spec.label(), "star-30rpm-600-mu0.3");
    }
}
