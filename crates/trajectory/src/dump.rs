//! LIGGGHTS / LAMMPS text dumps (`dump custom`): parsing the snapshots, and
//! turning them into tablet poses, either per body (quaternion columns) or
//! per sphere of multi-sphere bodies (a rigid fit of the clump template to
//! each body's spheres, [`crate::kabsch`]).

use std::collections::BTreeMap;

use glam::{DQuat, DVec3};
use pancoat_geometry::{ClumpSphere, Pose};

use crate::frame_map::FrameMap;
use crate::kabsch::{fit_rigid, fit_rigid_unordered, RigidFit};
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

/// A text dump read one snapshot at a time from any buffered source, so
/// that memory holds one snapshot whatever the file's length.
#[derive(Debug)]
pub struct DumpReader<R> {
    source: R,
    path: String,
    /// The last line read, 1-based.
    line: usize,
    buffer: String,
    /// The line of an `ITEM: TIMESTEP` already read: the next snapshot's.
    next_timestep: Option<usize>,
    /// Whether a snapshot was read (an empty file is an error).
    started: bool,
    finished: bool,
}

impl<R: std::io::BufRead> DumpReader<R> {
    /// A reader of the dump in `source`, named `path` in errors.
    pub fn new(source: R, path: &str) -> Self {
        DumpReader {
            source,
            path: path.to_string(),
            line: 0,
            buffer: String::new(),
            next_timestep: None,
            started: false,
            finished: false,
        }
    }

    /// The next line without its line ending, `None` at the end.
    fn read_line(&mut self) -> Result<Option<(usize, &str)>, TrajectoryError> {
        self.buffer.clear();
        let read = self.source.read_line(&mut self.buffer).map_err(|e| {
            let reason = if e.kind() == std::io::ErrorKind::InvalidData {
                "not UTF-8 text; give a text dump".to_string()
            } else {
                format!("cannot read: {e}")
            };
            self.error(self.line + 1, reason)
        })?;
        if read == 0 {
            return Ok(None);
        }
        self.line += 1;
        Ok(Some((
            self.line,
            self.buffer.trim_end_matches(['\n', '\r']),
        )))
    }

    fn next_line(&mut self, wanted: &str) -> Result<(usize, &str), TrajectoryError> {
        let last = self.line;
        let path = self.path.clone();
        match self.read_line()? {
            Some(found) => Ok(found),
            None => Err(TrajectoryError::Parse {
                path,
                line: last + 1,
                reason: format!("the file ends where {wanted} was expected (cut off?)"),
            }),
        }
    }

    fn error(&self, line: usize, reason: String) -> TrajectoryError {
        TrajectoryError::Parse {
            path: self.path.clone(),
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
            _ => {
                let reason = format!(
                    "expected {wanted} ({count} numbers), found `{}`",
                    text.trim()
                );
                Err(self.error(line, reason))
            }
        }
    }

    /// The next `ITEM:` line's item, skipping blank lines; `None` at the
    /// end of the file.
    fn next_item(&mut self) -> Result<Option<(usize, String)>, TrajectoryError> {
        loop {
            let Some((line, raw)) = self.read_line()? else {
                return Ok(None);
            };
            let item = raw.trim();
            if item.is_empty() {
                continue;
            }
            return match item.strip_prefix("ITEM:").map(str::trim) {
                Some(item) => Ok(Some((line, item.to_string()))),
                None => {
                    let reason = format!("expected an `ITEM:` line, found `{item}`");
                    Err(self.error(line, reason))
                }
            };
        }
    }

    /// Reads one snapshot whose `ITEM: TIMESTEP` is at `line`, up to the
    /// next `ITEM: TIMESTEP` (kept for the next call) or the end.
    fn snapshot(&mut self, line: usize) -> Result<Snapshot, TrajectoryError> {
        let (_, values) = self.numbers("the step number", 1)?;
        let mut snapshot = Snapshot {
            step: values[0] as u64,
            time_s: None,
            line,
            atoms_line: 0,
            bounds: [[0.0, 1.0]; 3],
            columns: Vec::new(),
            rows: Vec::new(),
        };
        let mut atom_count: Option<usize> = None;
        while let Some((line, item)) = self.next_item()? {
            if item == "TIMESTEP" {
                self.next_timestep = Some(line);
                break;
            }
            self.item(&mut snapshot, &mut atom_count, line, &item)?;
        }
        Ok(snapshot)
    }

    /// One item (other than `TIMESTEP`) of `snapshot`.
    fn item(
        &mut self,
        snapshot: &mut Snapshot,
        atom_count: &mut Option<usize>,
        line: usize,
        item: &str,
    ) -> Result<(), TrajectoryError> {
        if item == "TIME" {
            snapshot.time_s = Some(self.numbers("the time", 1)?.1[0]);
        } else if item == "UNITS" {
            self.next_line("the unit style")?;
        } else if item.starts_with("NUMBER OF ATOMS") {
            let (at, values) = self.numbers("the atom count", 1)?;
            if values[0] < 0.0 || values[0].fract() != 0.0 {
                return Err(self.error(at, "the atom count must be a whole number".into()));
            }
            *atom_count = Some(values[0] as usize);
        } else if item.starts_with("BOX BOUNDS") {
            for axis in 0..3 {
                let (_, v) = self.numbers("a box bounds line `lo hi`", 2)?;
                snapshot.bounds[axis] = [v[0], v[1]];
            }
        } else if let Some(names) = item.strip_prefix("ATOMS") {
            let count = atom_count.ok_or_else(|| {
                self.error(line, "`ITEM: ATOMS` before `ITEM: NUMBER OF ATOMS`".into())
            })?;
            read_atoms(self, snapshot, names, line, count)?;
        } else {
            return Err(self.error(line, format!("unknown dump item `ITEM: {item}`")));
        }
        Ok(())
    }

    fn next_snapshot(&mut self) -> Result<Option<Snapshot>, TrajectoryError> {
        let line = match self.next_timestep.take() {
            Some(line) => line,
            None => match self.next_item()? {
                Some((line, item)) if item == "TIMESTEP" => line,
                Some((line, _)) => {
                    let reason = "the dump must start with `ITEM: TIMESTEP`".to_string();
                    return Err(self.error(line, reason));
                }
                None if self.started => return Ok(None),
                None => {
                    let reason = "no `ITEM: TIMESTEP` found: not a LAMMPS/LIGGGHTS dump";
                    return Err(self.error(1, reason.into()));
                }
            },
        };
        self.started = true;
        self.snapshot(line).map(Some)
    }
}

impl<R: std::io::BufRead> Iterator for DumpReader<R> {
    type Item = Result<Snapshot, TrajectoryError>;

    /// The next snapshot; after an error, nothing more.
    fn next(&mut self) -> Option<Self::Item> {
        if self.finished {
            return None;
        }
        let next = self.next_snapshot().transpose();
        if !matches!(next, Some(Ok(_))) {
            self.finished = true;
        }
        next
    }
}

/// Parses every snapshot of a text dump held in memory.
pub fn parse_dump(text: &str, path: &str) -> Result<Vec<Snapshot>, TrajectoryError> {
    DumpReader::new(text.as_bytes(), path).collect()
}

fn read_atoms<R: std::io::BufRead>(
    lines: &mut DumpReader<R>,
    snapshot: &mut Snapshot,
    names: &str,
    line: usize,
    count: usize,
) -> Result<(), TrajectoryError> {
    snapshot.columns = names.split_whitespace().map(str::to_string).collect();
    snapshot.atoms_line = line;
    let width = snapshot.columns.len();
    // Room for what the file can hold, not for what a header may claim.
    snapshot.rows.reserve(count.min(1 << 16));
    for _ in 0..count {
        let (at, text) = lines.next_line("an atom row")?;
        let values: Result<Vec<f64>, _> = text.split_whitespace().map(str::parse::<f64>).collect();
        let reason = match values {
            Ok(v) if v.len() == width && v.iter().all(|x| x.is_finite()) => {
                snapshot.rows.push(v);
                continue;
            }
            Ok(v) if v.len() == width => {
                let k = v.iter().position(|x| !x.is_finite()).unwrap_or(0);
                format!(
                    "`{}` = {} is not a finite number; every value of an atom row must be",
                    snapshot.columns[k], v[k]
                )
            }
            Ok(v) => format!(
                "the atom row has {} values but `ITEM: ATOMS` names {width} columns",
                v.len()
            ),
            Err(_) => format!("the atom row `{}` is not all numbers", text.trim()),
        };
        return Err(lines.error(at, reason));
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
    let mut converter = SnapshotConverter::new(&snapshots[0], settings, map, path)?;
    let frames = snapshots
        .iter()
        .map(|snapshot| converter.frame(snapshot))
        .collect::<Result<Vec<_>, _>>()?;
    Ok((frames, converter.report()))
}

/// How a dump gives orientations.
#[derive(Debug, Clone)]
enum Orientations {
    /// Per body, from these quaternion columns (w, x, y, z).
    PerBody([&'static str; 4]),
    /// Per sphere: the spheres of each body fitted to the template (in
    /// metres); `mismatch_m` is the residual above which ids are taken to
    /// be out of template order.
    PerSphere {
        template_m: Vec<DVec3>,
        mismatch_m: f64,
    },
}

/// Turns the snapshots of one dump into frames one at a time, checking that
/// every snapshot holds the first one's bodies, and gathers the fit report.
#[derive(Debug)]
pub struct SnapshotConverter<'a> {
    settings: DumpSettings<'a>,
    map: &'a FrameMap,
    path: &'a str,
    orientations: Orientations,
    /// Body ids of the first snapshot, ascending.
    bodies: Vec<i64>,
    frames: usize,
    report: FitReport,
    residual_sum_m: f64,
    fits: usize,
}

impl<'a> SnapshotConverter<'a> {
    /// A converter for dumps laid out as `first` (quaternion columns, or a
    /// body column and `settings.template`).
    pub fn new(
        first: &Snapshot,
        settings: &DumpSettings<'a>,
        map: &'a FrameMap,
        path: &'a str,
    ) -> Result<Self, TrajectoryError> {
        let quaternion = [
            ["quat1", "quat2", "quat3", "quat4"],
            ["qw", "qx", "qy", "qz"],
            ["quatw", "quati", "quatj", "quatk"],
        ]
        .into_iter()
        .find(|names| names.iter().all(|n| first.column(&[n]).is_some()));
        let body_column = first.column(&["mol", "id_multisphere", "body"]);
        let orientations = match (quaternion, body_column, settings.template) {
            (Some(names), _, _) => Orientations::PerBody(names),
            (None, Some(_), Some(template)) => {
                let min_radius_m = template
                    .iter()
                    .map(|s| s.radius)
                    .fold(f64::INFINITY, f64::min)
                    * map.scale;
                Orientations::PerSphere {
                    template_m: template.iter().map(|s| s.centre * map.scale).collect(),
                    mismatch_m: 0.01 * min_radius_m,
                }
            }
            (None, Some(_), None) => return Err(error_at(
                path,
                first.atoms_line,
                "a per-sphere dump of multi-sphere bodies needs the clump template (--template FILE, lines `x y z r`)".into(),
            )),
            (None, None, _) => return Err(error_at(
                path,
                first.atoms_line,
                "the ATOMS columns have neither quaternions (quat1..quat4 or qw qx qy qz) nor a body column (mol); pancoat cannot recover tablet orientations".into(),
            )),
        };
        let per_sphere = matches!(orientations, Orientations::PerSphere { .. });
        Ok(SnapshotConverter {
            settings: *settings,
            map,
            path,
            orientations,
            bodies: Vec::new(),
            frames: 0,
            report: FitReport {
                per_sphere,
                ..FitReport::default()
            },
            residual_sum_m: 0.0,
            fits: 0,
        })
    }

    /// The frame of `snapshot`.
    pub fn frame(&mut self, snapshot: &Snapshot) -> Result<Frame, TrajectoryError> {
        let frame = match self.orientations.clone() {
            Orientations::PerBody(names) => self.per_body(snapshot, names)?,
            Orientations::PerSphere {
                template_m,
                mismatch_m,
            } => self.per_sphere(snapshot, &template_m, mismatch_m)?,
        };
        self.frames += 1;
        Ok(frame)
    }

    /// The fit report over the frames so far.
    pub fn report(&self) -> FitReport {
        FitReport {
            mean_rms_residual_m: self.residual_sum_m / self.fits.max(1) as f64,
            ..self.report
        }
    }

    /// Checks that `these` (ascending body ids) are the first snapshot's.
    fn same_bodies(
        &mut self,
        these: Vec<i64>,
        snapshot: &Snapshot,
        column: &str,
    ) -> Result<(), TrajectoryError> {
        if self.frames == 0 {
            self.bodies = these;
            return Ok(());
        }
        if these == self.bodies {
            return Ok(());
        }
        Err(error_at(self.path, snapshot.line, format!(
            "this snapshot has {} bodies, the first {}, or other {column}; every snapshot needs the same bodies",
            these.len(), self.bodies.len()
        )))
    }

    fn per_body(
        &mut self,
        snapshot: &Snapshot,
        names: [&str; 4],
    ) -> Result<Frame, TrajectoryError> {
        let (path, map) = (self.path, self.map);
        let layout = layout(snapshot, path)?;
        let q_cols = names.map(|n| snapshot.column(&[n]));
        let [Some(qw), Some(qx), Some(qy), Some(qz)] = q_cols else {
            return Err(error_at(
                path,
                snapshot.atoms_line,
                format!("the columns {names:?} are missing"),
            ));
        };
        let mut rows: Vec<&Vec<f64>> = snapshot.rows.iter().collect();
        rows.sort_by(|a, b| a[layout.id].total_cmp(&b[layout.id]));
        let these: Vec<i64> = rows.iter().map(|r| r[layout.id] as i64).collect();
        self.same_bodies(these, snapshot, "ids")?;
        let mut poses = Vec::with_capacity(rows.len());
        for (k, row) in rows.iter().enumerate() {
            let q = DQuat::from_xyzw(row[qx], row[qy], row[qz], row[qw]);
            let orientation = unit_quaternion(q).ok_or_else(|| {
                error_at(
                    path,
                    snapshot.atoms_line,
                    format!(
                        "body id {} has a quaternion of norm {}; expected a unit quaternion",
                        self.bodies[k],
                        q.length()
                    ),
                )
            })?;
            let source = Pose {
                position: position(row, &layout, &snapshot.bounds),
                orientation,
            };
            poses.push(map.pose(&source));
        }
        let velocities = vector_columns(snapshot, &rows, ["vx", "vy", "vz"]);
        let spins = vector_columns(snapshot, &rows, ["omegax", "omegay", "omegaz"]);
        Ok(Frame {
            time_s: snapshot_time(snapshot, &self.settings, path)?,
            poses,
            velocities: velocities.map(|v| v.into_iter().map(|v| map.velocity(v)).collect()),
            angular_velocities: spins
                .map(|w| w.into_iter().map(|w| map.angular_velocity(w)).collect()),
        })
    }

    fn per_sphere(
        &mut self,
        snapshot: &Snapshot,
        template_m: &[DVec3],
        mismatch_m: f64,
    ) -> Result<Frame, TrajectoryError> {
        let groups = self.spheres_by_body(snapshot)?;
        self.same_bodies(groups.keys().copied().collect(), snapshot, "mol ids")?;
        let mut poses = Vec::with_capacity(groups.len());
        for (tablet, (mol, mut spheres)) in groups.into_iter().enumerate() {
            spheres.sort_by(|a, b| a.0.total_cmp(&b.0));
            if spheres.len() != template_m.len() {
                return Err(error_at(self.path, snapshot.atoms_line, format!(
                    "body (mol) {mol} has {} spheres but the template has {}; use the template the dump was made with",
                    spheres.len(), template_m.len()
                )));
            }
            let observed: Vec<DVec3> = spheres.iter().map(|s| s.1).collect();
            let fit = self.fit_body(snapshot, template_m, &observed, mismatch_m)?;
            if fit.rms_residual > self.report.max_rms_residual_m {
                self.report.max_rms_residual_m = fit.rms_residual;
                self.report.worst = (self.frames, tablet);
            }
            self.residual_sum_m += fit.rms_residual;
            self.fits += 1;
            poses.push(fit.pose);
        }
        Ok(Frame {
            time_s: snapshot_time(snapshot, &self.settings, self.path)?,
            poses,
            velocities: None,
            angular_velocities: None,
        })
    }

    /// The spheres of each body (`mol`) of a per-sphere snapshot, as (sphere
    /// id, centre in pancoat's frame), bodies in id order.
    fn spheres_by_body(
        &self,
        snapshot: &Snapshot,
    ) -> Result<BTreeMap<i64, Vec<(f64, DVec3)>>, TrajectoryError> {
        let layout = layout(snapshot, self.path)?;
        let Some(body) = snapshot.column(&["mol", "id_multisphere", "body"]) else {
            return Err(error_at(
                self.path,
                snapshot.atoms_line,
                "this snapshot has no body column (mol)".into(),
            ));
        };
        let mut groups: BTreeMap<i64, Vec<(f64, DVec3)>> = BTreeMap::new();
        for row in &snapshot.rows {
            groups.entry(row[body] as i64).or_default().push((
                row[layout.id],
                self.map.point(position(row, &layout, &snapshot.bounds)),
            ));
        }
        Ok(groups)
    }

    /// The rigid fit of the template to one body's sphere centres (in id
    /// order); when that fit is poor, the ids are taken not to be in template
    /// order and the spheres are matched by position.
    fn fit_body(
        &mut self,
        snapshot: &Snapshot,
        template_m: &[DVec3],
        observed: &[DVec3],
        mismatch_m: f64,
    ) -> Result<RigidFit, TrajectoryError> {
        let mut fit = fit_rigid(template_m, observed).ok_or_else(|| {
            error_at(
                self.path,
                snapshot.atoms_line,
                "a template needs at least two spheres".into(),
            )
        })?;
        if fit.rms_residual > mismatch_m {
            if let Some((unordered, _)) = fit_rigid_unordered(template_m, observed) {
                if unordered.rms_residual < fit.rms_residual {
                    fit = unordered;
                    self.report.reordered_bodies += 1;
                }
            }
        }
        Ok(fit)
    }
}

/// `q` normalised, when its norm is within 1e-3 of one.
fn unit_quaternion(q: DQuat) -> Option<DQuat> {
    let norm = q.length();
    (norm - 1.0).abs().lt(&1e-3).then(|| q / norm)
}

/// The vectors of three columns of `rows`, when the snapshot has all three.
fn vector_columns(snapshot: &Snapshot, rows: &[&Vec<f64>], names: [&str; 3]) -> Option<Vec<DVec3>> {
    let [Some(a), Some(b), Some(c)] = names.map(|n| snapshot.column(&[n])) else {
        return None;
    };
    Some(rows.iter().map(|r| DVec3::new(r[a], r[b], r[c])).collect())
}
