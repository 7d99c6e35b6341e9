//! LIGGGHTS / LAMMPS text dumps (`dump custom`): parsing the snapshots, and
//! turning them into tablet poses, either per body (quaternion columns) or
//! per sphere of multi-sphere bodies (a rigid fit of the clump template to
//! each body's spheres, [`crate::kabsch`]).

use std::collections::BTreeMap;

use glam::{DQuat, DVec3};
use pancoat_geometry::{ClumpSphere, Pose};

use crate::frame_map::FrameMap;
use crate::kabsch::{fit_rigid, fit_rigid_unordered};
use crate::{Frame, TrajectoryError};

/// One `ITEM: TIMESTEP` block of a dump.
#[derive(Debug, Clone, PartialEq)]
pub struct Snapshot {
    /// The step number.
    pub step: u64,
    /// The time, when the dump carries `ITEM: TIME`.
    pub time_s: Option<f64>,
    /// The 1-based line of its `ITEM: TIMESTEP`.
    pub line: usize,
    /// The 1-based line of its `ITEM: ATOMS`.
    pub atoms_line: usize,
    /// Box bounds (lo, hi) per axis.
    pub bounds: [[f64; 2]; 3],
    /// Column names of `ITEM: ATOMS`.
    pub columns: Vec<String>,
    /// One row of numbers per atom.
    pub rows: Vec<Vec<f64>>,
}

impl Snapshot {
    /// Index of the first of `names` present.
    pub fn column(&self, names: &[&str]) -> Option<usize> {
        names
            .iter()
            .find_map(|n| self.columns.iter().position(|c| c == n))
    }
}

struct Lines<'a> {
    inner: std::iter::Enumerate<std::str::Lines<'a>>,
    path: &'a str,
    last: usize,
}

impl<'a> Lines<'a> {
    fn next_line(&mut self, wanted: &str) -> Result<(usize, &'a str), TrajectoryError> {
        match self.inner.next() {
            Some((index, text)) => {
                self.last = index + 1;
                Ok((index + 1, text))
            }
            None => Err(TrajectoryError::Parse {
                path: self.path.to_string(),
                line: self.last + 1,
                reason: format!("the file ends where {wanted} was expected (cut off?)"),
            }),
        }
    }

    fn error(&self, line: usize, reason: String) -> TrajectoryError {
        TrajectoryError::Parse {
            path: self.path.to_string(),
            line,
            reason,
        }
    }

    fn numbers(
        &mut self,
        wanted: &str,
        count: usize,
    ) -> Result<(usize, Vec<f64>), TrajectoryError> {
        let (line, text) = self.next_line(wanted)?;
        let values: Result<Vec<f64>, _> = text.split_whitespace().map(str::parse::<f64>).collect();
        match values {
            Ok(v) if v.len() >= count => Ok((line, v)),
            _ => Err(self.error(
                line,
                format!(
                    "expected {wanted} ({count} numbers), found `{}`",
                    text.trim()
                ),
            )),
        }
    }
}

/// Parses every snapshot of a text dump.
pub fn parse_dump(text: &str, path: &str) -> Result<Vec<Snapshot>, TrajectoryError> {
    let mut lines = Lines {
        inner: text.lines().enumerate(),
        path,
        last: 0,
    };
    let mut snapshots = Vec::new();
    let mut current: Option<Snapshot> = None;
    let mut atom_count: Option<usize> = None;
    while let Some((index, raw)) = lines.inner.next() {
        let line = index + 1;
        lines.last = line;
        let item = raw.trim();
        if item.is_empty() {
            continue;
        }
        let Some(item) = item.strip_prefix("ITEM:").map(str::trim) else {
            return Err(lines.error(line, format!("expected an `ITEM:` line, found `{item}`")));
        };
        if item == "TIMESTEP" {
            if let Some(done) = current.take() {
                snapshots.push(done);
            }
            let (_, values) = lines.numbers("the step number", 1)?;
            current = Some(Snapshot {
                step: values[0] as u64,
                time_s: None,
                line,
                atoms_line: 0,
                bounds: [[0.0, 1.0]; 3],
                columns: Vec::new(),
                rows: Vec::new(),
            });
            atom_count = None;
            continue;
        }
        let Some(snapshot) = current.as_mut() else {
            return Err(lines.error(line, "the dump must start with `ITEM: TIMESTEP`".into()));
        };
        if item == "TIME" {
            snapshot.time_s = Some(lines.numbers("the time", 1)?.1[0]);
        } else if item == "UNITS" {
            lines.next_line("the unit style")?;
        } else if item.starts_with("NUMBER OF ATOMS") {
            let (at, values) = lines.numbers("the atom count", 1)?;
            if values[0] < 0.0 || values[0].fract() != 0.0 {
                return Err(lines.error(at, "the atom count must be a whole number".into()));
            }
            atom_count = Some(values[0] as usize);
        } else if item.starts_with("BOX BOUNDS") {
            for axis in 0..3 {
                let (_, v) = lines.numbers("a box bounds line `lo hi`", 2)?;
                snapshot.bounds[axis] = [v[0], v[1]];
            }
        } else if let Some(names) = item.strip_prefix("ATOMS") {
            let count = atom_count.ok_or_else(|| {
                lines.error(line, "`ITEM: ATOMS` before `ITEM: NUMBER OF ATOMS`".into())
            })?;
            read_atoms(&mut lines, snapshot, names, line, count)?;
        } else {
            return Err(lines.error(line, format!("unknown dump item `ITEM: {item}`")));
        }
    }
    snapshots.extend(current);
    if snapshots.is_empty() {
        return Err(lines.error(
            1,
            "no `ITEM: TIMESTEP` found: not a LAMMPS/LIGGGHTS dump".into(),
        ));
    }
    Ok(snapshots)
}

fn read_atoms(
    lines: &mut Lines,
    snapshot: &mut Snapshot,
    names: &str,
    line: usize,
    count: usize,
) -> Result<(), TrajectoryError> {
    snapshot.columns = names.split_whitespace().map(str::to_string).collect();
    snapshot.atoms_line = line;
    let width = snapshot.columns.len();
    snapshot.rows.reserve(count);
    for _ in 0..count {
        let (at, text) = lines.next_line("an atom row")?;
        let values: Result<Vec<f64>, _> = text.split_whitespace().map(str::parse::<f64>).collect();
        match values {
            Ok(v) if v.len() == width => snapshot.rows.push(v),
            Ok(v) => {
                return Err(lines.error(
                    at,
                    format!(
                        "the atom row has {} values but `ITEM: ATOMS` names {width} columns",
                        v.len()
                    ),
                ))
            }
            Err(_) => {
                return Err(lines.error(
                    at,
                    format!("the atom row `{}` is not all numbers", text.trim()),
                ))
            }
        }
    }
    Ok(())
}

/// How the dump's snapshots become frames.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DumpSettings<'a> {
    /// The clump template (mesh frame, dump length units) for per-sphere dumps.
    pub template: Option<&'a [ClumpSphere]>,
    /// Seconds per step, for dumps without `ITEM: TIME`.
    pub timestep_s: Option<f64>,
}

/// What the import found.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FitReport {
    /// Whether bodies were fitted from spheres (else read per body).
    pub per_sphere: bool,
    /// Largest RMS fit residual of any body in any frame, m.
    pub max_rms_residual_m: f64,
    /// Mean RMS fit residual, m.
    pub mean_rms_residual_m: f64,
    /// (frame, tablet) of the largest residual.
    pub worst: (usize, usize),
    /// Bodies whose sphere ids were not in template order and were matched
    /// by position instead (counted over all frames).
    pub reordered_bodies: usize,
}

struct Layout {
    id: usize,
    position: [usize; 3],
    scaled: bool,
}

fn error_at(path: &str, line: usize, reason: String) -> TrajectoryError {
    TrajectoryError::Parse {
        path: path.to_string(),
        line,
        reason,
    }
}

fn layout(snapshot: &Snapshot, path: &str) -> Result<Layout, TrajectoryError> {
    let id = snapshot.column(&["id"]).ok_or_else(|| {
        error_at(
            path,
            snapshot.atoms_line,
            "the ATOMS columns have no `id`".into(),
        )
    })?;
    for (names, scaled) in [
        (["x", "y", "z"], false),
        (["xu", "yu", "zu"], false),
        (["xs", "ys", "zs"], true),
    ] {
        if let [Some(a), Some(b), Some(c)] = names.map(|n| snapshot.column(&[n])) {
            return Ok(Layout {
                id,
                position: [a, b, c],
                scaled,
            });
        }
    }
    Err(error_at(
        path,
        snapshot.atoms_line,
        "the ATOMS columns have no positions (`x y z`, `xu yu zu` or `xs ys zs`)".into(),
    ))
}

fn position(row: &[f64], layout: &Layout, bounds: &[[f64; 2]; 3]) -> DVec3 {
    let mut p = [0.0; 3];
    for axis in 0..3 {
        let v = row[layout.position[axis]];
        p[axis] = if layout.scaled {
            bounds[axis][0] + v * (bounds[axis][1] - bounds[axis][0])
        } else {
            v
        };
    }
    DVec3::from_array(p)
}

fn snapshot_time(
    snapshot: &Snapshot,
    settings: &DumpSettings,
    path: &str,
) -> Result<f64, TrajectoryError> {
    match (snapshot.time_s, settings.timestep_s) {
        (Some(t), _) => Ok(t),
        (None, Some(dt)) => Ok(snapshot.step as f64 * dt),
        (None, None) => Err(error_at(
            path,
            snapshot.line,
            "the dump carries step numbers, not times; give the time step (--timestep SECONDS)"
                .into(),
        )),
    }
}

/// Turns snapshots into frames in the world frame: per body when the dump
/// has quaternion columns, else per sphere grouped by `mol` (or
/// `id_multisphere`) and fitted to the template.
pub fn snapshots_to_frames(
    snapshots: &[Snapshot],
    settings: &DumpSettings,
    map: &FrameMap,
    path: &str,
) -> Result<(Vec<Frame>, FitReport), TrajectoryError> {
    let first = &snapshots[0];
    let quaternion = [
        ["quat1", "quat2", "quat3", "quat4"],
        ["qw", "qx", "qy", "qz"],
        ["quatw", "quati", "quatj", "quatk"],
    ]
    .into_iter()
    .find(|names| names.iter().all(|n| first.column(&[n]).is_some()));
    let body_column = first.column(&["mol", "id_multisphere", "body"]);
    match (quaternion, body_column, settings.template) {
        (Some(names), _, _) => per_body(snapshots, names, settings, map, path),
        (None, Some(body), Some(template)) => per_sphere(snapshots, body, template, settings, map, path),
        (None, Some(_), None) => Err(error_at(
            path,
            first.atoms_line,
            "a per-sphere dump of multi-sphere bodies needs the clump template (--template FILE, lines `x y z r`)".into(),
        )),
        (None, None, _) => Err(error_at(
            path,
            first.atoms_line,
            "the ATOMS columns have neither quaternions (quat1..quat4 or qw qx qy qz) nor a body column (mol); pancoat cannot recover tablet orientations".into(),
        )),
    }
}

fn per_body(
    snapshots: &[Snapshot],
    names: [&str; 4],
    settings: &DumpSettings,
    map: &FrameMap,
    path: &str,
) -> Result<(Vec<Frame>, FitReport), TrajectoryError> {
    let mut frames = Vec::with_capacity(snapshots.len());
    let mut ids: Vec<i64> = Vec::new();
    for snapshot in snapshots {
        let layout = layout(snapshot, path)?;
        let q_cols = names.map(|n| snapshot.column(&[n]));
        let [Some(qw), Some(qx), Some(qy), Some(qz)] = q_cols else {
            return Err(error_at(
                path,
                snapshot.atoms_line,
                format!("the columns {names:?} are missing"),
            ));
        };
        let v_cols = ["vx", "vy", "vz"].map(|n| snapshot.column(&[n]));
        let w_cols = ["omegax", "omegay", "omegaz"].map(|n| snapshot.column(&[n]));
        let mut rows: Vec<&Vec<f64>> = snapshot.rows.iter().collect();
        rows.sort_by(|a, b| a[layout.id].total_cmp(&b[layout.id]));
        let these: Vec<i64> = rows.iter().map(|r| r[layout.id] as i64).collect();
        if frames.is_empty() {
            ids = these.clone();
        } else if these != ids {
            return Err(error_at(path, snapshot.line, format!(
                "this snapshot has {} bodies, the first {}, or other ids; every snapshot needs the same bodies",
                these.len(), ids.len()
            )));
        }
        let mut poses = Vec::with_capacity(rows.len());
        for (k, row) in rows.iter().enumerate() {
            let q = DQuat::from_xyzw(row[qx], row[qy], row[qz], row[qw]);
            let norm = q.length();
            if !(norm - 1.0).abs().lt(&1e-3) {
                return Err(error_at(
                    path,
                    snapshot.atoms_line,
                    format!(
                        "body id {} has a quaternion of norm {norm}; expected a unit quaternion",
                        these[k]
                    ),
                ));
            }
            let source = Pose {
                position: position(row, &layout, &snapshot.bounds),
                orientation: q / norm,
            };
            poses.push(map.pose(&source));
        }
        let block = |cols: [Option<usize>; 3], f: &dyn Fn(DVec3) -> DVec3| -> Option<Vec<DVec3>> {
            let [Some(a), Some(b), Some(c)] = cols else {
                return None;
            };
            Some(
                rows.iter()
                    .map(|r| f(DVec3::new(r[a], r[b], r[c])))
                    .collect(),
            )
        };
        frames.push(Frame {
            time_s: snapshot_time(snapshot, settings, path)?,
            poses,
            velocities: block(v_cols, &|v| map.velocity(v)),
            angular_velocities: block(w_cols, &|w| map.angular_velocity(w)),
        });
    }
    Ok((frames, FitReport::default()))
}

fn per_sphere(
    snapshots: &[Snapshot],
    body_column: usize,
    template: &[ClumpSphere],
    settings: &DumpSettings,
    map: &FrameMap,
    path: &str,
) -> Result<(Vec<Frame>, FitReport), TrajectoryError> {
    // The template is in the dump's length units, in the tablet mesh frame.
    let template_m: Vec<DVec3> = template.iter().map(|s| s.centre * map.scale).collect();
    let mut report = FitReport {
        per_sphere: true,
        ..FitReport::default()
    };
    let min_radius_m = template
        .iter()
        .map(|s| s.radius)
        .fold(f64::INFINITY, f64::min)
        * map.scale;
    let mismatch_m = 0.01 * min_radius_m;
    let mut residual_sum = 0.0;
    let mut fits = 0usize;
    let mut frames = Vec::with_capacity(snapshots.len());
    let mut bodies: Vec<i64> = Vec::new();
    for (frame_index, snapshot) in snapshots.iter().enumerate() {
        let layout = layout(snapshot, path)?;
        let body = snapshot
            .column(&["mol", "id_multisphere", "body"])
            .unwrap_or(body_column);
        let mut groups: BTreeMap<i64, Vec<(f64, DVec3)>> = BTreeMap::new();
        for row in &snapshot.rows {
            groups.entry(row[body] as i64).or_default().push((
                row[layout.id],
                map.point(position(row, &layout, &snapshot.bounds)),
            ));
        }
        let these: Vec<i64> = groups.keys().copied().collect();
        if frames.is_empty() {
            bodies = these;
        } else if these != bodies {
            return Err(error_at(path, snapshot.line, format!(
                "this snapshot has {} bodies, the first {}, or other mol ids; every snapshot needs the same bodies",
                these.len(), bodies.len()
            )));
        }
        let mut poses = Vec::with_capacity(groups.len());
        for (tablet, (mol, mut spheres)) in groups.into_iter().enumerate() {
            spheres.sort_by(|a, b| a.0.total_cmp(&b.0));
            if spheres.len() != template.len() {
                return Err(error_at(path, snapshot.atoms_line, format!(
                    "body (mol) {mol} has {} spheres but the template has {}; use the template the dump was made with",
                    spheres.len(), template.len()
                )));
            }
            let observed: Vec<DVec3> = spheres.iter().map(|s| s.1).collect();
            let mut fit = fit_rigid(&template_m, &observed).ok_or_else(|| {
                error_at(
                    path,
                    snapshot.atoms_line,
                    "a template needs at least two spheres".into(),
                )
            })?;
            if fit.rms_residual > mismatch_m {
                // The ids are not in template order: match the spheres by position.
                if let Some((unordered, _)) = fit_rigid_unordered(&template_m, &observed) {
                    if unordered.rms_residual < fit.rms_residual {
                        fit = unordered;
                        report.reordered_bodies += 1;
                    }
                }
            }
            if fit.rms_residual > report.max_rms_residual_m {
                report.max_rms_residual_m = fit.rms_residual;
                report.worst = (frame_index, tablet);
            }
            residual_sum += fit.rms_residual;
            fits += 1;
            poses.push(fit.pose);
        }
        frames.push(Frame {
            time_s: snapshot_time(snapshot, settings, path)?,
            poses,
            velocities: None,
            angular_velocities: None,
        });
    }
    report.mean_rms_residual_m = residual_sum / fits.max(1) as f64;
    Ok((frames, report))
}
