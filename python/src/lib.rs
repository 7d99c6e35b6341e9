//! `pancoat._native`: the Rust library of pancoat inside CPython. The
//! package `pancoat` (python/pancoat/__init__.py) wraps it: numpy arrays,
//! pandas tables and docstrings live there; this module hands over JSON
//! text (the same serialisers as the command line's files) and
//! little-endian `f64` / `u32` bytes. Every long call releases the GIL,
//! reports to an optional progress callback and stops on Ctrl-C.

#![warn(missing_docs)]

use std::path::PathBuf;

use anyhow::Context;
use pancoat::coating::{CoatingResults, SpraySetup, TabletMaps};
use pancoat::config::{StudyConfig, StudyOverrides};
use pancoat::dem::Preset;
use pancoat::geometry::clump::DEFAULT_MIN_RADIUS_FRACTION;
use pancoat::geometry::{builtin_tablet, ShapeName, Surface, TabletMesh};
use pancoat::progress::{Cancelled, Progress};
use pancoat::results::ShapeRow;
use pancoat::study::checkpoint::DEFAULT_CHECKPOINT_EVERY_S;
use pancoat::study::coat::{coat_frames, sorted_json, CoatingFile, FrameSource};
use pancoat::study::import::ImportSettings;
use pancoat::study::outputs::{claim_output_folder, RUN_OUTPUTS, SIMULATE_OUTPUTS};
use pancoat::study::sweep::{combine_sweeps, sweep, SweepOptions};
use pancoat::study::{DemOptions, RunOptions, Study};
use pancoat::trajectory::TrajectoryError as TrajectoryFileError;
use pyo3::exceptions::{PyException, PyKeyboardInterrupt, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyBytes;
use serde::Deserialize;

pyo3::create_exception!(
    pancoat,
    PancoatError,
    PyException,
    "Base of every error pancoat raises; the message is the command line's."
);
pyo3::create_exception!(
    pancoat,
    ConfigError,
    PancoatError,
    "A study config that cannot be read or built (the file, key and fix are named)."
);
pyo3::create_exception!(
    pancoat,
    TrajectoryError,
    PancoatError,
    "A trajectory or dump that cannot be read."
);
pyo3::create_exception!(
    pancoat,
    CoatingError,
    PancoatError,
    "A spray set-up that cannot be coated, or a coating that failed."
);
pyo3::create_exception!(
    pancoat,
    SimulationError,
    PancoatError,
    "A DEM run that failed (a blow-up, an output folder in use)."
);

/// What kind of error a call raises when its cause is none of the
/// recognised ones.
#[derive(Debug, Clone, Copy)]
enum Kind {
    Config,
    Trajectory,
    Coating,
    Simulation,
}

/// The Python exception of `error`: `KeyboardInterrupt` when the work was
/// stopped, `TrajectoryError` when a trajectory could not be read, else
/// the call's own kind; the message is the command line's (`error: ...`
/// without the prefix).
fn to_py(error: anyhow::Error, kind: Kind) -> PyErr {
    let message = format!("{error:#}");
    if error.chain().any(|cause| cause.is::<Cancelled>()) {
        return PyKeyboardInterrupt::new_err(message);
    }
    if error.chain().any(|cause| cause.is::<TrajectoryFileError>()) {
        return TrajectoryError::new_err(message);
    }
    match kind {
        Kind::Config => ConfigError::new_err(message),
        Kind::Trajectory => TrajectoryError::new_err(message),
        Kind::Coating => CoatingError::new_err(message),
        Kind::Simulation => SimulationError::new_err(message),
    }
}

/// Progress of a call with the GIL released: stages and advances go to the
/// Python callback `callback(stage, done, total, status)`, with the GIL taken
/// back for each; warnings are kept for the caller to raise as Python
/// warnings once the call returns. A pending Ctrl-C, or an exception raised
/// by the callback, cancels the work (see [`Progress::cancelled`]).
struct PyProgress {
    callback: Option<Py<PyAny>>,
    stage: String,
    total: Option<u64>,
    warnings: Vec<String>,
    /// The exception that stopped the work (Ctrl-C or the callback's).
    error: Option<PyErr>,
}

impl PyProgress {
    fn new(callback: Option<Py<PyAny>>) -> Self {
        PyProgress {
            callback,
            stage: String::new(),
            total: None,
            warnings: Vec::new(),
            error: None,
        }
    }

    /// Calls the callback and checks for Ctrl-C, holding the GIL.
    fn report(&mut self, done: u64, status: &str) {
        if self.error.is_some() {
            return;
        }
        let stage = self.stage.clone();
        let total = self.total;
        let outcome = Python::attach(|py| -> PyResult<()> {
            py.check_signals()?;
            if let Some(callback) = &self.callback {
                callback.call1(py, (stage, done, total, status))?;
            }
            Ok(())
        });
        if let Err(error) = outcome {
            self.error = Some(error);
        }
    }

    /// The result of a call, the exception that stopped it first, then the
    /// warnings raised as `pancoat.PancoatWarning`.
    fn finish<T>(self, py: Python<'_>, result: PyResult<T>) -> PyResult<T> {
        if let Some(error) = self.error {
            return Err(error);
        }
        let value = result?;
        let warning = py.get_type::<PancoatWarning>();
        for line in &self.warnings {
            let text = std::ffi::CString::new(line.replace('\0', " "))
                .map_err(|e| PyValueError::new_err(e.to_string()))?;
            // Level 2: the user's call of the pancoat function, not the wrapper's.
            PyErr::warn(py, &warning, &text, 2)?;
        }
        Ok(value)
    }
}

impl Progress for PyProgress {
    fn stage(&mut self, name: &str, total: Option<u64>) {
        self.stage = name.to_string();
        self.total = total;
        self.report(0, "");
    }

    fn advance(&mut self, done: u64, status: &str) {
        self.report(done, status);
    }

    fn warn(&mut self, line: &str) {
        let text = line.strip_prefix("warning: ").unwrap_or(line);
        self.warnings.push(text.to_string());
    }

    fn cancelled(&mut self) -> bool {
        self.error.is_some()
    }
}

pyo3::create_exception!(
    pancoat,
    PancoatWarning,
    pyo3::exceptions::PyUserWarning,
    "What the user should know about a run (a nozzle inside the bed, a bed that did not settle)."
);

/// The config keys a caller may override when loading a study (as the
/// command line's flags).
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct Overrides {
    preset: Option<Preset>,
    tablets: Option<usize>,
    duration_s: Option<f64>,
    shape: Option<String>,
    seed: Option<u64>,
    replicas: Option<usize>,
    spheres: Option<usize>,
}

impl Overrides {
    fn from_json(text: &str) -> anyhow::Result<StudyOverrides> {
        let given: Overrides = serde_json::from_str(text).context(
            "overrides: use preset, tablets, duration_s, shape, seed, replicas or spheres",
        )?;
        let shape = match &given.shape {
            None => None,
            Some(name) => Some(ShapeName::parse(name).with_context(|| {
                format!(
                    "shape = {name:?}: not a built-in tablet ({})",
                    ShapeName::list()
                )
            })?),
        };
        Ok(StudyOverrides {
            preset: given.preset,
            tablet_count: given.tablets,
            duration_s: given.duration_s,
            shape,
            seed: given.seed,
            replicas: given.replicas,
            spheres: given.spheres,
        })
    }
}

/// A study: a config checked and built (tablet, clump, DEM set-up, spray
/// set-ups), ready to run.
#[pyclass(module = "pancoat._native", name = "Study")]
struct PyStudy {
    study: Study,
}

#[pymethods]
impl PyStudy {
    /// The study of a TOML config file, with `overrides_json` applied.
    #[staticmethod]
    fn load(path: PathBuf, overrides_json: &str) -> PyResult<Self> {
        let overrides = Overrides::from_json(overrides_json).map_err(|e| to_py(e, Kind::Config))?;
        let study = Study::load(Some(&path), &overrides).map_err(|e| to_py(e, Kind::Config))?;
        Ok(PyStudy { study })
    }

    /// The built-in default study, with `overrides_json` applied.
    #[staticmethod]
    fn default(overrides_json: &str) -> PyResult<Self> {
        let overrides = Overrides::from_json(overrides_json).map_err(|e| to_py(e, Kind::Config))?;
        let study = Study::load(None, &overrides).map_err(|e| to_py(e, Kind::Config))?;
        Ok(PyStudy { study })
    }

    /// The study of TOML `text`; relative paths in it are taken from `folder`.
    #[staticmethod]
    fn from_toml(text: &str, folder: PathBuf, overrides_json: &str) -> PyResult<Self> {
        let build = || -> anyhow::Result<Study> {
            let overrides = Overrides::from_json(overrides_json)?;
            let config = StudyConfig::from_toml(text, "(TOML text)", &folder)?.with(&overrides);
            Study::try_from(config).context("in the config (TOML text)")
        };
        let study = build().map_err(|e| to_py(e, Kind::Config))?;
        Ok(PyStudy { study })
    }

    /// The config as JSON, every key with the value in use (as `pancoat
    /// config --print-default` writes it in TOML).
    fn config_json(&self) -> PyResult<String> {
        serde_json::to_string(&self.study.resolved_config())
            .map_err(|e| ConfigError::new_err(e.to_string()))
    }

    /// What the user should know before the study runs.
    fn warnings(&self) -> Vec<String> {
        self.study.warnings().to_vec()
    }

    /// The whole study into `out` (as `pancoat run`); returns results.json's text.
    #[pyo3(signature = (out, progress=None, force=false))]
    fn run(
        &self,
        py: Python<'_>,
        out: PathBuf,
        progress: Option<Py<PyAny>>,
        force: bool,
    ) -> PyResult<String> {
        let mut reporter = PyProgress::new(progress);
        let study = &self.study;
        let result = py.detach(|| -> anyhow::Result<String> {
            claim_output_folder(&out, &RUN_OUTPUTS, force)?;
            let options = RunOptions {
                reuse_trajectory: false,
                dem_engine: None,
                dem: DemOptions {
                    checkpoint_every_s: Some(DEFAULT_CHECKPOINT_EVERY_S),
                    ..DemOptions::default()
                },
            };
            let results = study.run(&out, &options, &mut reporter)?;
            Ok(serde_json::to_string(&results)?)
        });
        let result = result.map_err(|e| to_py(e, Kind::Simulation));
        reporter.finish(py, result)
    }

    /// Stage 1 alone, the DEM (as `pancoat simulate`); returns the trajectory's path.
    #[pyo3(signature = (out, progress=None, force=false))]
    fn simulate(
        &self,
        py: Python<'_>,
        out: PathBuf,
        progress: Option<Py<PyAny>>,
        force: bool,
    ) -> PyResult<PathBuf> {
        let mut reporter = PyProgress::new(progress);
        let study = &self.study;
        let result = py.detach(|| -> anyhow::Result<PathBuf> {
            claim_output_folder(&out, &SIMULATE_OUTPUTS, force)?;
            let options = DemOptions {
                checkpoint_every_s: Some(DEFAULT_CHECKPOINT_EVERY_S),
                ..DemOptions::default()
            };
            Ok(study.simulate(&out, &options, &mut reporter)?.trajectory)
        });
        let result = result.map_err(|e| to_py(e, Kind::Simulation));
        reporter.finish(py, result)
    }
}

/// How to read a trajectory from another code (the command line's import
/// flags, in the same names).
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct ImportJson {
    import_config: Option<PathBuf>,
    from: Option<String>,
    template: Option<PathBuf>,
    timestep: Option<f64>,
    unit_scale: Option<f64>,
    pan_axis: Option<String>,
    gravity: Option<String>,
    pan_centre: Option<String>,
    shape: Option<String>,
    pan: Option<String>,
}

/// An opened trajectory: a `.pctraj` file read frame by frame, or a CSV
/// file or dump read whole (the options of `pancoat trajectory convert`).
#[pyclass(module = "pancoat._native", name = "Trajectory")]
struct PyTrajectory {
    path: PathBuf,
    /// `None` only while a call holds it with the GIL released.
    source: Option<FrameSource>,
    tablets: usize,
    frames: usize,
}

impl PyTrajectory {
    fn source(&mut self) -> PyResult<&mut FrameSource> {
        self.source
            .as_mut()
            .ok_or_else(|| PancoatError::new_err("the trajectory is in use by another call"))
    }
}

#[pymethods]
impl PyTrajectory {
    /// Opens `path` with the import settings `import_json`.
    #[staticmethod]
    fn open(py: Python<'_>, path: PathBuf, import_json: &str) -> PyResult<Self> {
        let opened = py.detach(|| -> anyhow::Result<FrameSource> {
            let given: ImportJson = serde_json::from_str(import_json)?;
            let settings = ImportSettings {
                import_config: given.import_config,
                from: given.from,
                template: given.template,
                timestep: given.timestep,
                unit_scale: given.unit_scale,
                pan_axis: given.pan_axis,
                gravity: given.gravity,
                pan_centre: given.pan_centre,
                shape: given.shape,
                pan: given.pan,
            };
            FrameSource::open(&path, &settings.options()?, &mut pancoat::progress::Silent)
        });
        let source = opened.map_err(|e| to_py(e, Kind::Trajectory))?;
        Ok(PyTrajectory {
            tablets: source.header().tablet_count(),
            frames: source.frame_count(),
            path,
            source: Some(source),
        })
    }

    /// The file opened.
    #[getter]
    fn path(&self) -> PathBuf {
        self.path.clone()
    }

    /// Frames in the trajectory.
    fn frame_count(&self) -> usize {
        self.frames
    }

    /// Tablets per frame.
    fn tablet_count(&self) -> usize {
        self.tablets
    }

    /// The header (shapes without their meshes, pan, frame interval) as JSON.
    fn header_json(&mut self) -> PyResult<String> {
        let header = self.source()?.header();
        let shapes: Vec<&str> = header.shapes.iter().map(|s| s.name.as_str()).collect();
        let summary = serde_json::json!({
            "shapes": shapes,
            "tablet_shapes": header.tablet_shapes,
            "pan": header.pan,
            "frame_interval_s": header.frame_interval_s,
        });
        Ok(summary.to_string())
    }

    /// Every frame's time, s, as little-endian f64 bytes.
    fn times<'py>(&mut self, py: Python<'py>) -> PyResult<Bound<'py, PyBytes>> {
        let count = self.frames;
        let source = self.source()?;
        let mut bytes = Vec::with_capacity(8 * count);
        for index in 0..count {
            let time = source
                .frame_time(index)
                .map_err(|e| to_py(e, Kind::Trajectory))?;
            bytes.extend_from_slice(&time.to_le_bytes());
        }
        Ok(PyBytes::new(py, &bytes))
    }

    /// Frame `index`: its time, the positions (x y z per tablet, m) and the
    /// orientations (qw qx qy qz per tablet), as little-endian f64 bytes.
    fn frame<'py>(
        &mut self,
        py: Python<'py>,
        index: usize,
    ) -> PyResult<(f64, Bound<'py, PyBytes>, Bound<'py, PyBytes>)> {
        if index >= self.frames {
            return Err(pyo3::exceptions::PyIndexError::new_err(format!(
                "frame {index}: the trajectory holds {} frames",
                self.frames
            )));
        }
        let frame = self
            .source()?
            .frame(index)
            .map_err(|e| to_py(e, Kind::Trajectory))?;
        let mut positions = Vec::with_capacity(24 * frame.poses.len());
        let mut quaternions = Vec::with_capacity(32 * frame.poses.len());
        for pose in &frame.poses {
            for value in pose.position.to_array() {
                positions.extend_from_slice(&value.to_le_bytes());
            }
            let q = pose.orientation;
            for value in [q.w, q.x, q.y, q.z] {
                quaternions.extend_from_slice(&value.to_le_bytes());
            }
        }
        Ok((
            frame.time_s,
            PyBytes::new(py, &positions),
            PyBytes::new(py, &quaternions),
        ))
    }
}

/// Coating results of every set-up, with the meshes of the trajectory's
/// shapes (for the average tablet).
#[pyclass(module = "pancoat._native", name = "Coating")]
struct PyCoating {
    trajectory: String,
    results: CoatingResults,
    meshes: Vec<(String, TabletMesh)>,
}

#[pymethods]
impl PyCoating {
    /// coating.json's text (the same document `pancoat coat` writes).
    fn document_json(&self) -> PyResult<String> {
        sorted_json(&CoatingFile::of(&self.trajectory, &self.results))
            .map_err(|e| to_py(e, Kind::Coating))
    }

    /// Set-ups coated.
    fn setup_count(&self) -> usize {
        self.results.setups.len()
    }

    /// Per tablet of set-up `setup`: shape index (u32 bytes), then as f64
    /// bytes the coat volume, its cap part, the cap and band mean
    /// thickness (m), the intra-tablet RSD, the time in the zone (s); then
    /// the visits (u32 bytes); and the shapes' names.
    #[allow(clippy::type_complexity)]
    fn per_tablet<'py>(
        &self,
        py: Python<'py>,
        setup: usize,
    ) -> PyResult<(Vec<Bound<'py, PyBytes>>, Vec<String>)> {
        let result =
            self.results.setups.get(setup).ok_or_else(|| {
                pyo3::exceptions::PyIndexError::new_err(format!("set-up {setup}"))
            })?;
        let areas: Vec<(f64, f64)> = self
            .meshes
            .iter()
            .map(|(_, mesh)| {
                let a = mesh.tagged_areas();
                (a.cap_m2, a.band_m2)
            })
            .collect();
        let mut columns: Vec<Vec<u8>> = vec![Vec::new(); 8];
        for t in &result.tablets {
            let (cap_area, band_area) = areas
                .get(t.shape as usize)
                .copied()
                .unwrap_or((f64::NAN, f64::NAN));
            let band_volume = t.volume_m3 - t.cap_volume_m3;
            columns[0].extend_from_slice(&t.shape.to_le_bytes());
            let values = [
                t.volume_m3,
                t.cap_volume_m3,
                t.cap_volume_m3 / cap_area,
                band_volume / band_area,
                t.intra_rsd,
                t.time_in_zone_s,
            ];
            for (column, value) in columns[1..7].iter_mut().zip(values) {
                column.extend_from_slice(&value.to_le_bytes());
            }
            columns[7].extend_from_slice(&t.visits.to_le_bytes());
        }
        let names = self.meshes.iter().map(|(name, _)| name.clone()).collect();
        Ok((columns.iter().map(|c| PyBytes::new(py, c)).collect(), names))
    }

    /// The average tablet of set-up `setup` (Eq. 19): its shape's name,
    /// vertices (f64 bytes, m), triangles (u32 bytes), thickness per
    /// triangle (f64 bytes, m) and whether each triangle is on the cap (one
    /// byte each).
    #[allow(clippy::type_complexity)]
    fn average_tablet<'py>(
        &self,
        py: Python<'py>,
        setup: usize,
    ) -> PyResult<(
        String,
        Bound<'py, PyBytes>,
        Bound<'py, PyBytes>,
        Bound<'py, PyBytes>,
        Bound<'py, PyBytes>,
    )> {
        let result =
            self.results.setups.get(setup).ok_or_else(|| {
                pyo3::exceptions::PyIndexError::new_err(format!("set-up {setup}"))
            })?;
        let average = &result.average_tablet;
        let (_, mesh) = self
            .meshes
            .iter()
            .find(|(name, _)| *name == average.shape)
            .ok_or_else(|| {
                CoatingError::new_err(format!("no mesh of the shape {}", average.shape))
            })?;
        let (vertices, triangles, _) = mesh_bytes(mesh);
        let thickness: Vec<u8> = average
            .thickness_m
            .iter()
            .flat_map(|h| h.to_le_bytes())
            .collect();
        let cap: Vec<u8> = average.is_cap.iter().map(|&c| u8::from(c)).collect();
        Ok((
            average.shape.clone(),
            PyBytes::new(py, &vertices),
            PyBytes::new(py, &triangles),
            PyBytes::new(py, &thickness),
            PyBytes::new(py, &cap),
        ))
    }
}

/// A mesh as vertex (f64), triangle (u32) and cap-flag (u8) bytes.
fn mesh_bytes(mesh: &TabletMesh) -> (Vec<u8>, Vec<u8>, Vec<u8>) {
    let vertices = mesh
        .vertices
        .iter()
        .flat_map(|v| v.to_array())
        .flat_map(|x| x.to_le_bytes())
        .collect();
    let triangles = mesh
        .triangles
        .iter()
        .flatten()
        .flat_map(|i| i.to_le_bytes())
        .collect();
    let cap = mesh
        .tags
        .iter()
        .map(|&t| u8::from(t == Surface::Cap))
        .collect();
    (vertices, triangles, cap)
}

/// Takes a trajectory's frames out for a call without the GIL: an opened
/// trajectory lends its source (and gets it back), a path is opened.
enum Frames<'a> {
    Lent(PyRefMut<'a, PyTrajectory>),
    Path(PathBuf),
}

impl Frames<'_> {
    fn take(&mut self) -> PyResult<(FrameSource, PathBuf)> {
        match self {
            Frames::Lent(trajectory) => {
                let source = trajectory.source.take().ok_or_else(|| {
                    PancoatError::new_err("the trajectory is in use by another call")
                })?;
                Ok((source, trajectory.path.clone()))
            }
            Frames::Path(path) => {
                let source = FrameSource::open(
                    path,
                    &ImportSettings::default()
                        .options()
                        .map_err(|e| to_py(e, Kind::Trajectory))?,
                    &mut pancoat::progress::Silent,
                )
                .map_err(|e| to_py(e, Kind::Trajectory))?;
                Ok((source, path.clone()))
            }
        }
    }

    fn give_back(&mut self, source: FrameSource) {
        if let Frames::Lent(trajectory) = self {
            trajectory.source = Some(source);
        }
    }
}

fn frames_of<'a>(trajectory: &'a Bound<'_, PyAny>) -> PyResult<Frames<'a>> {
    if let Ok(opened) = trajectory.cast::<PyTrajectory>() {
        return Ok(Frames::Lent(opened.borrow_mut()));
    }
    let path: PathBuf = trajectory.extract()?;
    Ok(Frames::Path(path))
}

/// Sprays every frame of `trajectory` (an opened trajectory or a path) with
/// the set-ups of `setups_json` (a JSON list, keys as in docs/coating.md),
/// as `pancoat coat` does.
#[pyfunction]
#[pyo3(signature = (trajectory, setups_json, frame_interval_s=None, tablet_maps="auto", progress=None))]
fn coat(
    py: Python<'_>,
    trajectory: &Bound<'_, PyAny>,
    setups_json: &str,
    frame_interval_s: Option<f64>,
    tablet_maps: &str,
    progress: Option<Py<PyAny>>,
) -> PyResult<PyCoating> {
    let setups: Vec<SpraySetup> = serde_json::from_str(setups_json)
        .map_err(|e| CoatingError::new_err(format!("spray set-ups: {e}")))?;
    for setup in &setups {
        setup
            .validate(None)
            .map_err(|e| to_py(e.into(), Kind::Coating))?;
    }
    let maps = TabletMaps::from_name(tablet_maps).ok_or_else(|| {
        CoatingError::new_err(format!(
            "tablet_maps = {tablet_maps:?}: use auto, f64, f32 or off"
        ))
    })?;
    let mut frames = frames_of(trajectory)?;
    let (mut source, path) = frames.take()?;
    let mut reporter = PyProgress::new(progress);
    let outcome = py.detach(|| {
        let coated = coat_frames(
            &mut source,
            &path,
            setups,
            frame_interval_s,
            maps,
            &mut reporter,
            |_, _, _| Ok(()),
        );
        (coated, source)
    });
    let (coated, source) = outcome;
    let meshes = source
        .header()
        .shapes
        .iter()
        .map(|s| (s.name.clone(), s.mesh.clone()))
        .collect();
    frames.give_back(source);
    let coated = coated.map_err(|e| to_py(e, Kind::Coating));
    let coater = reporter.finish(py, coated)?;
    Ok(PyCoating {
        trajectory: path.display().to_string(),
        results: coater.results(),
        meshes,
    })
}

/// The thickness ratio at each of `angles_deg` and where it crosses 1
/// (as `pancoat sweep`); `trajectories` holds one trajectory (a path or an
/// opened one) per independent bed, taken together as the command line
/// takes several (their mean ratio with an error combining the beds'
/// scatter and each one's batch means). Returns sweep.json's text.
#[pyfunction]
#[pyo3(signature = (trajectories, angles_deg, setup_json="{}", pixels=400, rays=6, blocks=8, progress=None))]
#[allow(clippy::too_many_arguments)]
fn sweep_angles(
    py: Python<'_>,
    trajectories: Vec<Bound<'_, PyAny>>,
    angles_deg: Vec<f64>,
    setup_json: &str,
    pixels: u32,
    rays: u32,
    blocks: usize,
    progress: Option<Py<PyAny>>,
) -> PyResult<String> {
    let template: SpraySetup = serde_json::from_str(setup_json)
        .map_err(|e| CoatingError::new_err(format!("spray set-up: {e}")))?;
    let options = SweepOptions {
        spray_angles_deg: angles_deg,
        pixels_across: pixels,
        rays_per_frame: rays,
        blocks,
        template,
    };
    let mut reporter = PyProgress::new(progress);
    let mut sweeps = Vec::with_capacity(trajectories.len());
    for trajectory in &trajectories {
        let mut frames = frames_of(trajectory)?;
        let (mut source, path) = frames.take()?;
        let (swept, source) = py.detach(|| {
            let swept = sweep(&mut source, &path, &options, &mut reporter);
            (swept, source)
        });
        frames.give_back(source);
        let swept = swept.map_err(|e| to_py(e, Kind::Coating));
        match swept {
            Ok(result) => sweeps.push(result),
            Err(error) => return reporter.finish(py, Err(error)),
        }
    }
    let combined = combine_sweeps(&sweeps)
        .and_then(|result| Ok(serde_json::to_string(&result)?))
        .map_err(|e| to_py(e, Kind::Coating));
    reporter.finish(py, combined)
}

/// The four built-in tablets as `pancoat shapes --json` lists them.
#[pyfunction]
#[pyo3(signature = (spheres=None))]
fn shapes_json(py: Python<'_>, spheres: Option<usize>) -> PyResult<String> {
    py.detach(|| -> anyhow::Result<String> {
        let rows = ShapeRow::builtin(spheres, DEFAULT_MIN_RADIUS_FRACTION)?;
        Ok(serde_json::to_string(&rows)?)
    })
    .map_err(|e| to_py(e, Kind::Config))
}

/// The tagged mesh of built-in tablet `name`: vertices (f64 bytes, m, in
/// the tablet frame, axis z), triangles (u32 bytes), cap flags (u8 bytes).
#[pyfunction]
fn tablet_mesh<'py>(
    py: Python<'py>,
    name: &str,
) -> PyResult<(
    Bound<'py, PyBytes>,
    Bound<'py, PyBytes>,
    Bound<'py, PyBytes>,
)> {
    let builtin = builtin_tablet(name).ok_or_else(|| {
        ConfigError::new_err(format!(
            "tablet {name:?}: not a built-in tablet ({})",
            ShapeName::list()
        ))
    })?;
    let tablet = builtin.build().map_err(|e| to_py(e.into(), Kind::Config))?;
    let (vertices, triangles, cap) = mesh_bytes(&tablet.mesh);
    Ok((
        PyBytes::new(py, &vertices),
        PyBytes::new(py, &triangles),
        PyBytes::new(py, &cap),
    ))
}

/// The package's version (the Rust workspace's).
#[pyfunction]
fn version() -> &'static str {
    env!("CARGO_PKG_VERSION")
}

/// The extension module.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add_class::<PyStudy>()?;
    m.add_class::<PyTrajectory>()?;
    m.add_class::<PyCoating>()?;
    m.add_function(wrap_pyfunction!(coat, m)?)?;
    m.add_function(wrap_pyfunction!(sweep_angles, m)?)?;
    m.add_function(wrap_pyfunction!(shapes_json, m)?)?;
    m.add_function(wrap_pyfunction!(tablet_mesh, m)?)?;
    m.add_function(wrap_pyfunction!(version, m)?)?;
    m.add(
        "STUDY_SPRAY_ANGLES_DEG",
        pyo3::types::PyTuple::new(py, pancoat::coating::STUDY_SPRAY_ANGLES_DEG)?,
    )?;
    m.add("PancoatError", py.get_type::<PancoatError>())?;
    m.add("ConfigError", py.get_type::<ConfigError>())?;
    m.add("TrajectoryError", py.get_type::<TrajectoryError>())?;
    m.add("CoatingError", py.get_type::<CoatingError>())?;
    m.add("SimulationError", py.get_type::<SimulationError>())?;
    m.add("PancoatWarning", py.get_type::<PancoatWarning>())?;
    Ok(())
}
