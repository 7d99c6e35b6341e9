//! CSV poses: one row per tablet per frame, columns
//! `time,tablet,x,y,z,qw,qx,qy,qz` (SI units, header row required, other
//! columns ignored; optional `vx,vy,vz` and `wx,wy,wz` velocities).

use std::fmt::Write as _;

use glam::{DQuat, DVec3};
use pancoat_geometry::Pose;

use crate::frame_map::FrameMap;
use crate::{Frame, TrajectoryError};

/// The required columns, in the order pancoat writes them.
pub const CSV_COLUMNS: [&str; 9] = ["time", "tablet", "x", "y", "z", "qw", "qx", "qy", "qz"];

/// Writes frames as CSV (shortest round-trip decimal floats, so reading the
/// file back gives the same numbers).
pub fn frames_to_csv(frames: &[Frame]) -> String {
    let with_v = frames.first().is_some_and(|f| f.velocities.is_some())
        && frames.iter().all(|f| f.velocities.is_some());
    let with_w = frames
        .first()
        .is_some_and(|f| f.angular_velocities.is_some())
        && frames.iter().all(|f| f.angular_velocities.is_some());
    let mut out = CSV_COLUMNS.join(",");
    if with_v {
        out.push_str(",vx,vy,vz");
    }
    if with_w {
        out.push_str(",wx,wy,wz");
    }
    out.push('\n');
    for frame in frames {
        for (tablet, pose) in frame.poses.iter().enumerate() {
            let (p, q) = (pose.position, pose.orientation);
            let _ = write!(out, "{},{tablet}", Num(frame.time_s));
            for value in [p.x, p.y, p.z, q.w, q.x, q.y, q.z] {
                let _ = write!(out, ",{}", Num(value));
            }
            for (wanted, block) in [
                (with_v, &frame.velocities),
                (with_w, &frame.angular_velocities),
            ] {
                if let (true, Some(values)) = (wanted, block) {
                    let v = values[tablet];
                    let _ = write!(out, ",{},{},{}", Num(v.x), Num(v.y), Num(v.z));
                }
            }
            out.push('\n');
        }
    }
    out
}

/// A float written with the fewest digits that read back to the same
/// value: plain for ordinary magnitudes, exponent form for tiny or huge ones.
struct Num(f64);

impl std::fmt::Display for Num {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let magnitude = self.0.abs();
        if magnitude == 0.0 || (1e-4..1e15).contains(&magnitude) {
            write!(f, "{}", self.0)
        } else {
            write!(f, "{:e}", self.0)
        }
    }
}

struct Row {
    line: usize,
    time_s: f64,
    tablet: i64,
    pose: Pose,
    velocity: Option<DVec3>,
    angular_velocity: Option<DVec3>,
}

struct Columns {
    required: [usize; 9],
    velocity: Option<[usize; 3]>,
    angular_velocity: Option<[usize; 3]>,
}

fn find_columns(header: &str, path: &str) -> Result<Columns, TrajectoryError> {
    let names: Vec<String> = header
        .split(',')
        .map(|n| n.trim().trim_matches('"').to_ascii_lowercase())
        .collect();
    let find = |name: &str| names.iter().position(|n| n == name);
    let mut required = [0usize; 9];
    for (slot, name) in required.iter_mut().zip(CSV_COLUMNS) {
        *slot = find(name).ok_or_else(|| TrajectoryError::Parse {
            path: path.to_string(),
            line: 1,
            reason: format!(
                "the header row has no `{name}` column; it needs {}",
                CSV_COLUMNS.join(",")
            ),
        })?;
    }
    let triple = |a: &str, b: &str, c: &str| Some([find(a)?, find(b)?, find(c)?]);
    Ok(Columns {
        required,
        velocity: triple("vx", "vy", "vz"),
        angular_velocity: triple("wx", "wy", "wz"),
    })
}

/// The comma-separated fields of one CSV row, read by column.
struct RowFields<'a> {
    fields: Vec<&'a str>,
    line: usize,
    path: &'a str,
}

impl RowFields<'_> {
    fn error(&self, reason: String) -> TrajectoryError {
        TrajectoryError::Parse {
            path: self.path.to_string(),
            line: self.line,
            reason,
        }
    }

    /// Field `index` (column `name`) as a finite number.
    fn number(&self, index: usize, name: &str) -> Result<f64, TrajectoryError> {
        let field = self.fields.get(index).ok_or_else(|| {
            self.error(format!(
                "the row has {} fields; `{name}` is missing",
                self.fields.len()
            ))
        })?;
        match field.parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(v),
            _ => Err(self.error(format!("`{name}` = `{field}` is not a finite number"))),
        }
    }

    /// The vector of three columns, when the file has them.
    fn vector(
        &self,
        columns: Option<[usize; 3]>,
        names: [&str; 3],
    ) -> Result<Option<DVec3>, TrajectoryError> {
        let Some([a, b, c]) = columns else {
            return Ok(None);
        };
        Ok(Some(DVec3::new(
            self.number(a, names[0])?,
            self.number(b, names[1])?,
            self.number(c, names[2])?,
        )))
    }

    /// The tablet id of column `index`: a non-negative integer.
    fn tablet(&self, index: usize) -> Result<i64, TrajectoryError> {
        let value = self.number(index, "tablet")?;
        if value.fract() != 0.0 || value < 0.0 {
            return Err(self.error(format!("`tablet` = {value} is not a non-negative integer")));
        }
        Ok(value as i64)
    }

    /// The pose of columns x, y, z, qw, qx, qy, qz (indices `pose_columns`);
    /// the quaternion must have a norm within 1e-3 of one, and is normalised.
    fn pose(&self, pose_columns: &[usize]) -> Result<Pose, TrajectoryError> {
        let mut v = [0.0; 7];
        for (k, value) in v.iter_mut().enumerate() {
            *value = self.number(pose_columns[k], CSV_COLUMNS[2 + k])?;
        }
        let q = DQuat::from_xyzw(v[4], v[5], v[6], v[3]);
        let norm = q.length();
        if (norm - 1.0).abs() > 1e-3 {
            return Err(self.error(format!(
                "the quaternion (qw,qx,qy,qz) has norm {norm}; give a unit quaternion"
            )));
        }
        let orientation = if (norm - 1.0).abs() > 1e-12 {
            q / norm
        } else {
            q
        };
        Ok(Pose {
            position: DVec3::new(v[0], v[1], v[2]),
            orientation,
        })
    }
}

fn parse_row(
    text: &str,
    line: usize,
    columns: &Columns,
    path: &str,
) -> Result<Row, TrajectoryError> {
    let row = RowFields {
        fields: text.split(',').map(str::trim).collect(),
        line,
        path,
    };
    let c = &columns.required;
    let tablet = row.tablet(c[1])?;
    let pose = row.pose(&c[2..9])?;
    Ok(Row {
        line,
        time_s: row.number(c[0], "time")?,
        tablet,
        pose,
        velocity: row.vector(columns.velocity, ["vx", "vy", "vz"])?,
        angular_velocity: row.vector(columns.angular_velocity, ["wx", "wy", "wz"])?,
    })
}

/// Reads CSV poses, grouping rows by time into frames (sorted by time) and
/// mapping them through `map`. Every frame must list the same tablet ids,
/// each once; tablet ids become indices in ascending order.
pub fn frames_from_csv(
    text: &str,
    path: &str,
    map: &FrameMap,
) -> Result<Vec<Frame>, TrajectoryError> {
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty());
    let (_, header) = lines.next().ok_or_else(|| TrajectoryError::Parse {
        path: path.to_string(),
        line: 1,
        reason: "the file is empty; it needs a header row time,tablet,x,y,z,qw,qx,qy,qz".into(),
    })?;
    let columns = find_columns(header, path)?;
    let mut rows = Vec::new();
    for (index, text) in lines {
        rows.push(parse_row(text, index + 1, &columns, path)?);
    }
    rows.sort_by(|a, b| a.time_s.total_cmp(&b.time_s).then(a.tablet.cmp(&b.tablet)));
    let mut frames = Vec::new();
    let mut ids: Vec<i64> = Vec::new();
    let mut start = 0;
    while start < rows.len() {
        let time_s = rows[start].time_s;
        let end = start
            + rows[start..]
                .iter()
                .take_while(|r| r.time_s == time_s)
                .count();
        let group = &rows[start..end];
        if frames.is_empty() {
            ids = group.iter().map(|r| r.tablet).collect();
        }
        frames.push(group_to_frame(group, &ids, path, map)?);
        start = end;
    }
    Ok(frames)
}

fn group_to_frame(
    group: &[Row],
    ids: &[i64],
    path: &str,
    map: &FrameMap,
) -> Result<Frame, TrajectoryError> {
    for pair in group.windows(2) {
        if pair[0].tablet == pair[1].tablet {
            return Err(TrajectoryError::Parse {
                path: path.to_string(),
                line: pair[0].line.max(pair[1].line),
                reason: format!(
                    "tablet {} appears twice at time {} s (also on line {})",
                    pair[1].tablet,
                    pair[1].time_s,
                    pair[0].line.min(pair[1].line)
                ),
            });
        }
    }
    let found: Vec<i64> = group.iter().map(|r| r.tablet).collect();
    if found != ids {
        let missing = ids.iter().find(|id| !found.contains(id));
        let extra = found.iter().find(|id| !ids.contains(id));
        return Err(TrajectoryError::Parse {
            path: path.to_string(),
            line: group[0].line,
            reason: format!(
                "the frame at time {} s lists {} tablets, the first frame {}{}{}; every frame needs the same tablets",
                group[0].time_s,
                found.len(),
                ids.len(),
                missing.map_or(String::new(), |id| format!("; tablet {id} is missing")),
                extra.map_or(String::new(), |id| format!("; tablet {id} is not in the first frame"))
            ),
        });
    }
    let all =
        |f: &dyn Fn(&Row) -> Option<DVec3>| -> Option<Vec<DVec3>> { group.iter().map(f).collect() };
    Ok(Frame {
        time_s: group[0].time_s,
        poses: group.iter().map(|r| map.pose(&r.pose)).collect(),
        velocities: all(&|r| r.velocity.map(|v| map.velocity(v))),
        angular_velocities: all(&|r| r.angular_velocity.map(|w| map.angular_velocity(w))),
    })
}
