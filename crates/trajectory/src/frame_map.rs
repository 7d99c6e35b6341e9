//! Mapping another code's frame onto pancoat's world frame (pan axis +z,
//! gravity -y, origin at the pan centre; see DESIGN.md "World frame").

use glam::{DMat3, DQuat, DVec3};
use pancoat_geometry::Pose;

use crate::TrajectoryError;

/// How the source code's frame sits relative to pancoat's world frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SourceFrame {
    /// The pan axis in source coordinates (mapped onto world +z; its sign
    /// sets which way the pan's positive rotation turns).
    pub pan_axis: DVec3,
    /// The gravity direction in source coordinates (mapped onto world -y).
    pub gravity: DVec3,
    /// The pan centre (on the axis, mid-length) in source length units
    /// (mapped onto the world origin).
    pub pan_centre: DVec3,
    /// Metres per source length unit (1 for SI dumps, 1e-3 for mm).
    pub metres_per_unit: f64,
}

impl Default for SourceFrame {
    /// pancoat's own frame in metres: the identity map.
    fn default() -> Self {
        SourceFrame {
            pan_axis: DVec3::Z,
            gravity: DVec3::NEG_Y,
            pan_centre: DVec3::ZERO,
            metres_per_unit: 1.0,
        }
    }
}

/// Parses an axis `x`, `+y`, `-z` (or `X`).
pub fn parse_axis(text: &str) -> Result<DVec3, TrajectoryError> {
    let t = text.trim().to_ascii_lowercase();
    let (sign, name) = match t.strip_prefix('-') {
        Some(rest) => (-1.0, rest),
        None => (1.0, t.strip_prefix('+').unwrap_or(&t)),
    };
    let axis = match name {
        "x" => DVec3::X,
        "y" => DVec3::Y,
        "z" => DVec3::Z,
        _ => {
            return Err(TrajectoryError::InvalidOption {
                reason: format!("axis `{text}` is not one of x, y, z, -x, -y, -z"),
            })
        }
    };
    Ok(axis * sign)
}

/// Parses `count` finite numbers separated by commas (`1.5, -2,3e-3`): the
/// one reader of every comma list on the command line and in import
/// settings. The error says what was found.
pub fn parse_numbers<const N: usize>(text: &str) -> Result<[f64; N], String> {
    let mut values = [0.0; N];
    let mut found = 0;
    for part in text.split(',') {
        let part = part.trim();
        let value = part
            .parse::<f64>()
            .map_err(|_| format!("`{part}` is not a number"))?;
        if !value.is_finite() {
            return Err(format!("`{part}` is not a finite number"));
        }
        if found < N {
            values[found] = value;
        }
        found += 1;
    }
    if found != N {
        return Err(format!("expected {N} numbers, got {found}"));
    }
    Ok(values)
}

/// Parses a point `X,Y,Z`.
pub fn parse_point(text: &str) -> Result<DVec3, TrajectoryError> {
    parse_numbers::<3>(text)
        .map(DVec3::from_array)
        .map_err(|why| TrajectoryError::InvalidOption {
            reason: format!("pan centre `{text}` is not three finite numbers `X,Y,Z`: {why}"),
        })
}

/// The proper rotation and offset taking source coordinates to world ones.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrameMap {
    /// Rotation source -> world.
    pub rotation: DQuat,
    /// Source pan centre (source units).
    pub centre: DVec3,
    /// Metres per source unit.
    pub scale: f64,
}

impl FrameMap {
    /// Builds the map: the rotation sends the source pan axis to +z and the
    /// source gravity to -y; the two must be perpendicular.
    pub fn new(frame: &SourceFrame) -> Result<Self, TrajectoryError> {
        let invalid = |reason: String| TrajectoryError::InvalidOption { reason };
        if !(frame.metres_per_unit > 0.0 && frame.metres_per_unit.is_finite()) {
            return Err(invalid(format!(
                "unit scale {} must be a positive number of metres per source unit",
                frame.metres_per_unit
            )));
        }
        let (axis, gravity) = (frame.pan_axis, frame.gravity);
        if axis.length() == 0.0 || gravity.length() == 0.0 || !axis.is_finite() {
            return Err(invalid("the pan axis and gravity must be non-zero".into()));
        }
        let (z, y) = (axis.normalize(), -gravity.normalize());
        if z.dot(y).abs() > 1e-9 {
            return Err(invalid(format!(
                "the pan axis {axis} and gravity {gravity} must be perpendicular"
            )));
        }
        let x = y.cross(z);
        // Rows of the source->world matrix are the source vectors of the world axes.
        let matrix = DMat3::from_cols(x, y, z).transpose();
        Ok(FrameMap {
            rotation: DQuat::from_mat3(&matrix).normalize(),
            centre: frame.pan_centre,
            scale: frame.metres_per_unit,
        })
    }

    /// Maps a source point to world metres.
    pub fn point(&self, source: DVec3) -> DVec3 {
        self.rotation * ((source - self.centre) * self.scale)
    }

    /// Maps a source velocity (source units per second) to world m/s.
    pub fn velocity(&self, source: DVec3) -> DVec3 {
        self.rotation * (source * self.scale)
    }

    /// Maps a source angular velocity (rad/s) to the world frame.
    pub fn angular_velocity(&self, source: DVec3) -> DVec3 {
        self.rotation * source
    }

    /// Maps a source pose (position in source units, orientation body ->
    /// source) to the world.
    pub fn pose(&self, source: &Pose) -> Pose {
        Pose {
            position: self.point(source.position),
            orientation: (self.rotation * source.orientation).normalize(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn number_lists_parse_exactly_and_refuse_what_is_not_there() {
        assert_eq!(parse_numbers::<3>(" 1.5,-2, 3e-3 "), Ok([1.5, -2.0, 3e-3]));
        let short = parse_numbers::<3>("1,2").expect_err("two numbers");
        assert!(short.contains("expected 3 numbers, got 2"), "{short}");
        assert!(parse_numbers::<2>("1,2,3").is_err());
        let word = parse_numbers::<2>("1,x").expect_err("a word");
        assert!(word.contains("`x` is not a number"), "{word}");
        assert!(parse_numbers::<1>("inf").is_err());
        assert!(parse_numbers::<2>("1,,2").is_err());
    }

    #[test]
    fn liggghts_drum_frame_maps_onto_pancoat_axes() {
        // Drum axis x, gravity -z: x -> z, -z -> -y, so z -> y and y -> x.
        let map = FrameMap::new(&SourceFrame {
            pan_axis: DVec3::X,
            gravity: DVec3::NEG_Z,
            pan_centre: DVec3::new(0.075, 0.0, 0.0),
            metres_per_unit: 1.0,
        })
        .expect("test value");
        let close = |a: DVec3, b: DVec3| (a - b).length() < 1e-15;
        assert!(close(map.rotation * DVec3::X, DVec3::Z));
        assert!(close(map.rotation * DVec3::NEG_Z, DVec3::NEG_Y));
        assert!(close(map.rotation * DVec3::Y, DVec3::X));
        assert!(close(map.point(DVec3::new(0.075, 0.0, 0.0)), DVec3::ZERO));
    }

    #[test]
    fn parallel_axis_and_gravity_are_refused() {
        let frame = SourceFrame {
            pan_axis: DVec3::Z,
            gravity: DVec3::NEG_Z,
            ..SourceFrame::default()
        };
        assert!(FrameMap::new(&frame).is_err());
        assert!(parse_axis("w").is_err());
        assert_eq!(parse_axis("-X").expect("test value"), DVec3::NEG_X);
        assert_eq!(
            parse_point("1, 2,3").expect("test value"),
            DVec3::new(1.0, 2.0, 3.0)
        );
    }
}
