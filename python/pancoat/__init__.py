"""pancoat from Python: the spray coating of tablets in a rotating pan.

The same library as the ``pancoat`` command line, called in-process:

>>> import pancoat
>>> study = pancoat.Study.default(tablets=100, duration_s=0.5)
>>> results = study.run("out")                      # fill, settle, rotate, coat, report
>>> traj = pancoat.open_trajectory("out/trajectory.pctraj")
>>> coating = pancoat.coat(traj, spray_angles_deg=(30, 60))
>>> [s.thickness_ratio for s in coating.setups]     # mu_c / mu_b (Eqs. 19-21)

Arrays are numpy ``float64`` in SI units (m, s); tables are pandas
DataFrames when pandas is installed, else dicts of numpy arrays. Long calls
release the GIL, report to ``progress(stage, done, total, status)`` when
given, and stop on Ctrl-C (``KeyboardInterrupt``; a stopped DEM run keeps
its checkpoint, see ``pancoat resume``). Errors carry the command line's
messages. The API is listed in docs/python.md.
"""

from __future__ import annotations

import json
import os
from typing import Any, Callable, Dict, Iterator, List, Optional, Sequence, Tuple, Union

import numpy as np

from . import _native
from ._native import (
    CoatingError,
    ConfigError,
    PancoatError,
    PancoatWarning,
    SimulationError,
    TrajectoryError,
)

#: The study's two spray angles, degrees below the horizontal (Table 2):
#: what :func:`coat` sprays at when no angles are given.
STUDY_SPRAY_ANGLES_DEG = tuple(_native.STUDY_SPRAY_ANGLES_DEG)

__all__ = [
    "Study",
    "RunResults",
    "Trajectory",
    "Frame",
    "CoatingResult",
    "SetupResult",
    "SweepResult",
    "open_trajectory",
    "coat",
    "sweep",
    "shapes",
    "tablet_mesh",
    "TabletMesh",
    "AverageTablet",
    "PancoatError",
    "ConfigError",
    "TrajectoryError",
    "CoatingError",
    "SimulationError",
    "PancoatWarning",
    "STUDY_SPRAY_ANGLES_DEG",
]

__version__ = _native.version()

#: ``progress(stage, done, total, status)``: ``stage`` names the stage
#: (``fill/settle``, ``rotate``, ``coating``), ``done`` of ``total`` units
#: (frames; ``total`` is None when unknown), ``status`` in words.
ProgressCallback = Callable[[str, int, Optional[int], str], Any]

PathLike = Union[str, "os.PathLike[str]"]


def _f64(data: bytes, columns: int = 0) -> np.ndarray:
    array = np.frombuffer(data, dtype="<f8").astype(np.float64)
    return array.reshape(-1, columns) if columns else array


def _u32(data: bytes, columns: int = 0) -> np.ndarray:
    array = np.frombuffer(data, dtype="<u4").astype(np.int64)
    return array.reshape(-1, columns) if columns else array


def _table(columns: Dict[str, np.ndarray]):
    """A pandas DataFrame of ``columns`` when pandas is installed, else the dict."""
    try:
        import pandas
    except ImportError:
        return columns
    return pandas.DataFrame(columns)


class _Record:
    """Attribute access to the keys of a results document."""

    def __init__(self, data: Dict[str, Any]):
        self._data = data

    def __getattr__(self, name: str) -> Any:
        try:
            value = self._data[name]
        except KeyError:
            raise AttributeError(name) from None
        return _Record(value) if isinstance(value, dict) else value

    def __dir__(self) -> List[str]:
        return sorted(set(self._data) | set(super().__dir__()))

    def to_dict(self) -> Dict[str, Any]:
        """The document as plain Python (a copy)."""
        return json.loads(json.dumps(self._data))

    def __repr__(self) -> str:
        return f"{type(self).__name__}({', '.join(sorted(self._data))})"


#: The config keys a study's keyword arguments override (the command
#: line's flags): ``preset`` (``"quick"`` or ``"paper"``), ``tablets``,
#: ``duration_s``, ``shape``, ``seed``, ``replicas``, ``spheres``.
OVERRIDES = ("preset", "tablets", "duration_s", "shape", "seed", "replicas", "spheres")


def _overrides(given: Dict[str, Any]) -> str:
    unknown = sorted(set(given) - set(OVERRIDES))
    if unknown:
        raise TypeError(f"unknown override {unknown[0]!r}: use one of {', '.join(OVERRIDES)}")
    return json.dumps({k: v for k, v in given.items() if v is not None})


class RunResults(_Record):
    """What a study run produced: ``results.json`` as attributes
    (``provenance``, ``tablet``, ``pan``, ``coating``, ``ray_study``, ...);
    ``to_dict()`` equals the file. ``out_dir`` is the run's folder."""

    def __init__(self, data: Dict[str, Any], out_dir: str):
        super().__init__(data)
        self.__dict__["out_dir"] = out_dir

    @property
    def setups(self) -> List[_Record]:
        """The coating of each spray set-up (``coating.setups``)."""
        return [_Record(s) for s in self._data["coating"]["setups"]]


class Study:
    """A study: a config read, checked and built (tablet, clump, DEM set-up,
    spray set-ups). Make one with :meth:`load`, :meth:`default` or
    :meth:`from_toml`; their keyword arguments override the config as the
    command line's flags do (:data:`OVERRIDES`: ``preset`` ``quick`` or
    ``paper``, ``tablets``, ``duration_s``, ``shape``, ``seed``,
    ``replicas``, ``spheres``)."""

    def __init__(self, native: "_native.Study"):
        self._native = native

    @classmethod
    def load(cls, path: PathLike, **overrides: Any) -> "Study":
        """The study of a TOML config file (keys: docs/config.md); raises
        :class:`ConfigError` naming the file, key and fix."""
        return cls(_native.Study.load(os.fspath(path), _overrides(overrides)))

    @classmethod
    def default(cls, **overrides: Any) -> "Study":
        """The built-in default study (``pancoat run`` without a config)."""
        return cls(_native.Study.default(_overrides(overrides)))

    @classmethod
    def from_toml(cls, text: str, folder: PathLike = ".", **overrides: Any) -> "Study":
        """The study of TOML ``text``; relative file paths in it are taken
        from ``folder``."""
        return cls(_native.Study.from_toml(text, os.fspath(folder), _overrides(overrides)))

    @property
    def config(self) -> Dict[str, Any]:
        """The config as a dict, every key with the value in use (what
        ``pancoat config --print-default`` prints as TOML)."""
        return json.loads(self._native.config_json())

    @property
    def warnings(self) -> List[str]:
        """What the user should know before the study runs (a pan outside
        the study's flow regime)."""
        return list(self._native.warnings())

    def run(
        self,
        out_dir: PathLike,
        progress: Optional[ProgressCallback] = None,
        force: bool = False,
    ) -> RunResults:
        """The whole study into ``out_dir`` (as ``pancoat run``): the DEM,
        the coating of every set-up, ``coating.json``, ``results.json`` and
        ``report.html``. ``force`` overwrites an earlier run's outputs."""
        out = os.fspath(out_dir)
        text = self._native.run(out, progress, force)
        return RunResults(json.loads(text), out)

    def simulate(
        self,
        out_dir: PathLike,
        progress: Optional[ProgressCallback] = None,
        force: bool = False,
    ) -> "Trajectory":
        """The DEM alone (as ``pancoat simulate``); returns the trajectory
        written to ``out_dir/trajectory.pctraj``, opened."""
        path = self._native.simulate(os.fspath(out_dir), progress, force)
        return open_trajectory(path)

    def __repr__(self) -> str:
        tablets = self.config["tablets"]
        return f"Study({tablets['count']} {tablets['shape']} tablets)"


class Frame:
    """One frame of a trajectory: ``time_s``, ``positions_m`` (N, 3) and
    ``quaternions`` (N, 4, as qw qx qy qz: the tablet's mesh frame turned
    into the world, pancoat's frame: pan axis z, gravity -y)."""

    __slots__ = ("time_s", "positions_m", "quaternions")

    def __init__(self, time_s: float, positions_m: np.ndarray, quaternions: np.ndarray):
        self.time_s = time_s
        self.positions_m = positions_m
        self.quaternions = quaternions

    def __repr__(self) -> str:
        return f"Frame(t={self.time_s:g} s, {len(self.positions_m)} tablets)"


class Trajectory:
    """An opened trajectory (see :func:`open_trajectory`): ``len(traj)``
    frames, ``traj[i]`` a :class:`Frame` (negative indices count from the
    end), iteration streams the frames one by one."""

    def __init__(self, native: "_native.Trajectory"):
        self._native = native
        self._times: Optional[np.ndarray] = None

    @property
    def path(self) -> str:
        """The file opened."""
        return os.fspath(self._native.path)

    @property
    def tablet_count(self) -> int:
        """Tablets in each frame."""
        return self._native.tablet_count()

    @property
    def times_s(self) -> np.ndarray:
        """Every frame's time, s."""
        if self._times is None:
            self._times = _f64(self._native.times())
        return self._times.copy()

    @property
    def header(self) -> Dict[str, Any]:
        """The shapes' names, each tablet's shape index, the pan and the
        frame interval (s)."""
        return json.loads(self._native.header_json())

    def __len__(self) -> int:
        return self._native.frame_count()

    def __getitem__(self, index: int) -> Frame:
        count = len(self)
        if not isinstance(index, (int, np.integer)):
            raise TypeError("a frame index is an integer")
        if index < 0:
            index += count
        if not 0 <= index < count:
            raise IndexError(f"frame {index}: the trajectory holds {count} frames")
        time_s, positions, quaternions = self._native.frame(int(index))
        return Frame(time_s, _f64(positions, 3), _f64(quaternions, 4))

    def __iter__(self) -> Iterator[Frame]:
        for index in range(len(self)):
            yield self[index]

    def __repr__(self) -> str:
        return f"Trajectory({self.path!r}, {len(self)} frames, {self.tablet_count} tablets)"


def open_trajectory(
    path: PathLike,
    template: Optional[PathLike] = None,
    timestep: Optional[float] = None,
    pan_axis: Optional[str] = None,
    gravity: Optional[str] = None,
    shape: Optional[str] = None,
    **import_options: Any,
) -> Trajectory:
    """Opens a ``.pctraj`` file, a CSV file (``time,tablet,x,y,z,qw,qx,qy,qz``)
    or a LIGGGHTS/LAMMPS dump, with the options of ``pancoat trajectory
    convert``: ``template`` (the clump of a per-sphere dump, ``x y z r``
    lines), ``timestep`` (s per step), ``pan_axis`` (the source's pan axis,
    mapped onto +z, e.g. ``"x"``), ``gravity`` (mapped onto -y, e.g.
    ``"-z"``), ``shape`` (a built-in name or an STL/OBJ file in mm); and by
    keyword ``unit_scale``, ``pan_centre`` (``"X,Y,Z"``), ``pan``
    (``"R,L,RPM"``), ``import_config`` (a TOML file), ``from_format``
    (``pctraj``, ``csv``, ``dump``). Raises :class:`TrajectoryError`."""
    settings: Dict[str, Any] = dict(
        template=os.fspath(template) if template is not None else None,
        timestep=timestep,
        pan_axis=pan_axis,
        gravity=gravity,
        shape=os.fspath(shape) if shape is not None else None,
    )
    if "from_format" in import_options:
        import_options["from"] = import_options.pop("from_format")
    if "import_config" in import_options and import_options["import_config"] is not None:
        import_options["import_config"] = os.fspath(import_options["import_config"])
    settings.update(import_options)
    settings = {k: v for k, v in settings.items() if v is not None}
    return Trajectory(_native.Trajectory.open(os.fspath(path), json.dumps(settings)))


class TabletMesh:
    """A tablet's tagged triangle mesh in its own frame (axis z, m):
    ``vertices`` (V, 3), ``triangles`` (T, 3) vertex indices, ``is_cap``
    (T,) booleans (cap or band, the study's Section 2.1)."""

    def __init__(self, vertices: np.ndarray, triangles: np.ndarray, is_cap: np.ndarray):
        self.vertices = vertices
        self.triangles = triangles
        self.is_cap = is_cap

    @property
    def region(self) -> np.ndarray:
        """``"cap"`` or ``"band"`` per triangle."""
        return np.where(self.is_cap, "cap", "band")

    def __repr__(self) -> str:
        return f"{type(self).__name__}({len(self.vertices)} vertices, {len(self.triangles)} triangles)"


class AverageTablet(TabletMesh):
    """The average tablet of a set-up (Eq. 19): its shape's mesh with the
    mean coat thickness ``thickness_m`` (T,) of every triangle over all
    tablets of the shape, ready for matplotlib's ``plot_trisurf`` or
    PyVista (``pyvista.PolyData(vertices, faces)`` with ``faces`` from
    :meth:`pyvista_faces`)."""

    def __init__(self, shape: str, vertices, triangles, is_cap, thickness_m):
        super().__init__(vertices, triangles, is_cap)
        self.shape = shape
        self.thickness_m = thickness_m

    def pyvista_faces(self) -> np.ndarray:
        """The triangles in PyVista's flat face layout (3, i, j, k, ...)."""
        counts = np.full((len(self.triangles), 1), 3, dtype=np.int64)
        return np.hstack([counts, self.triangles]).ravel()


class SetupResult(_Record):
    """One spray set-up's coating: its entry of ``coating.json`` as
    attributes (``spray_angle_deg``, ``thickness_ratio``, ``alpha`` =
    ``projected_area_ratio``, ``beta`` = ``cap_band_area_ratio``,
    ``rsd_cap_band``, ``uncertainty``, ...), with the per-tablet table and
    the average tablet."""

    def __init__(self, data: Dict[str, Any], native: "_native.Coating", index: int):
        super().__init__(data)
        self.__dict__["_native"] = native
        self.__dict__["_index"] = index

    @property
    def thickness_ratio(self) -> float:
        """mu_c / mu_b of the average tablet (Eqs. 19-21); NaN when the
        zone saw no tablet."""
        return _nan(self._data["thickness_ratio"])

    @property
    def thickness_ratio_stderr(self) -> float:
        """The ratio's standard error (batch means; with replicas, combined
        with their scatter)."""
        if "thickness_ratio_stderr" in self._data:
            return _nan(self._data["thickness_ratio_stderr"])
        return _nan(self._data["uncertainty"]["thickness_ratio_stderr"])

    @property
    def alpha(self) -> float:
        """The projected-area ratio alpha (Eq. 5)."""
        return _nan(self._data["projected_area_ratio"])

    @property
    def beta(self) -> float:
        """The cap-to-band surface-area ratio beta (Eq. 11)."""
        return _nan(self._data["cap_band_area_ratio"])

    def per_tablet(self):
        """Every tablet's coat: ``tablet``, ``shape``, ``cap_thickness_m``
        and ``band_thickness_m`` (mean thickness, coat volume over area),
        ``volume_m3``, ``cap_volume_m3``, ``intra_rsd`` (Eq. 9 over its
        triangles), ``visits`` (to the spray zone) and ``time_in_zone_s``;
        a pandas DataFrame, or a dict of numpy arrays without pandas."""
        columns, names = self._native.per_tablet(self._index)
        shape_index = _u32(columns[0])
        volume, cap_volume, cap_h, band_h, rsd, time_in_zone = (_f64(c) for c in columns[1:7])
        return _table(
            {
                "tablet": np.arange(len(shape_index)),
                "shape": np.array(names, dtype=object)[shape_index],
                "cap_thickness_m": cap_h,
                "band_thickness_m": band_h,
                "volume_m3": volume,
                "cap_volume_m3": cap_volume,
                "intra_rsd": rsd,
                "visits": _u32(columns[7]),
                "time_in_zone_s": time_in_zone,
            }
        )

    def average_tablet(self) -> AverageTablet:
        """The average tablet's map (Eq. 19) with its mesh."""
        shape, vertices, triangles, thickness, cap = self._native.average_tablet(self._index)
        return AverageTablet(
            shape,
            _f64(vertices, 3),
            _u32(triangles, 3),
            np.frombuffer(cap, dtype=np.uint8).astype(bool),
            _f64(thickness),
        )


class CoatingResult(_Record):
    """The coating of a trajectory: ``setups`` (a :class:`SetupResult`
    each, in the order given), ``frames``, ``tablets``; ``to_dict()``
    equals the ``coating.json`` that ``pancoat coat`` writes for the same
    trajectory and set-ups."""

    def __init__(self, native: "_native.Coating"):
        super().__init__(json.loads(native.document_json()))
        self.__dict__["_native"] = native

    @property
    def setups(self) -> List[SetupResult]:
        return [SetupResult(s, self._native, i) for i, s in enumerate(self._data["setups"])]


def _trajectory_arg(trajectory: Union[PathLike, Trajectory]):
    if isinstance(trajectory, Trajectory):
        return trajectory._native
    return os.fspath(trajectory)


def coat(
    trajectory: Union[PathLike, Trajectory],
    spray_angles_deg: Sequence[float] = STUDY_SPRAY_ANGLES_DEG,
    shape: Optional[str] = None,
    *,
    frame_interval_s: Optional[float] = None,
    tablet_maps: str = "auto",
    progress: Optional[ProgressCallback] = None,
    **setup: Any,
) -> CoatingResult:
    """Sprays every frame of ``trajectory`` (a path or an opened
    :class:`Trajectory`) at each spray angle (degrees below the
    horizontal) with the image method and the ray sampler, as ``pancoat
    coat`` does. ``setup`` holds the other set-up keys of docs/coating.md
    (``rays_per_frame``, ``pixels_across``, ``zone_major_mm``,
    ``nozzle_mm``, ``side``, ``seed``, ...), shared by every angle;
    ``shape`` coats every tablet as that built-in shape (a path opens the
    trajectory with it). Raises :class:`CoatingError`."""
    if shape is not None:
        if isinstance(trajectory, Trajectory):
            trajectory = trajectory.path
        trajectory = open_trajectory(trajectory, shape=shape)
    setups = [dict(setup, spray_angle_deg=float(angle)) for angle in spray_angles_deg]
    native = _native.coat(
        _trajectory_arg(trajectory),
        json.dumps(setups),
        frame_interval_s,
        tablet_maps,
        progress,
    )
    return CoatingResult(native)


class SweepResult(_Record):
    """A sweep (``sweep.json``): ``points`` (per angle: ``spray_angle_deg``,
    ``thickness_ratio``, ``thickness_ratio_stderr``, sample ratios, RSD),
    ``crossings`` (angles where the ratio crosses 1, each with its
    ``uncertainty_deg``); :attr:`best_angle_deg` is the first crossing."""

    @property
    def angles_deg(self) -> np.ndarray:
        return np.array([p["spray_angle_deg"] for p in self._data["points"]], dtype=float)

    @property
    def thickness_ratio(self) -> np.ndarray:
        return np.array([_nan(p["thickness_ratio"]) for p in self._data["points"]], dtype=float)

    @property
    def thickness_ratio_stderr(self) -> np.ndarray:
        return np.array(
            [_nan(p["thickness_ratio_stderr"]) for p in self._data["points"]], dtype=float
        )

    @property
    def best_angle_deg(self) -> Optional[Tuple[float, float]]:
        """The spray angle where cap and band get equal coats, with its
        standard uncertainty (degrees); None when the ratio never crosses 1."""
        crossings = self._data["crossings"]
        if not crossings:
            return None
        first = crossings[0]
        return (_nan(first["spray_angle_deg"]), _nan(first["uncertainty_deg"]))


def _nan(value: Optional[float]) -> float:
    return float("nan") if value is None else value


def sweep(
    trajectory: Union[PathLike, Trajectory, Sequence[Union[PathLike, Trajectory]]],
    angles_deg: Sequence[float],
    *,
    pixels: int = 400,
    rays: int = 6,
    blocks: int = 8,
    progress: Optional[ProgressCallback] = None,
    **setup: Any,
) -> SweepResult:
    """The thickness ratio at each angle and where it crosses 1, as
    ``pancoat sweep`` does (same defaults: 400 pixels across the zone, 6
    rays per frame, 8 blocks of frames for the standard errors); ``setup``
    holds the other set-up keys of docs/coating.md. A list of trajectories
    (independent beds: the replicas of a run, ``replica-K/trajectory.pctraj``)
    is taken together as ``pancoat sweep A B ...`` takes them: each angle's
    mean ratio with a standard error that holds for a rerun with another
    seed, each replica's crossings in ``replica_crossings``."""
    many = isinstance(trajectory, (list, tuple))
    given = list(trajectory) if many else [trajectory]
    text = _native.sweep_angles(
        [_trajectory_arg(t) for t in given],
        [float(a) for a in angles_deg],
        json.dumps(setup),
        pixels,
        rays,
        blocks,
        progress,
    )
    return SweepResult(json.loads(text))


def shapes(spheres: Optional[int] = None) -> List[Dict[str, Any]]:
    """The four built-in tablets as ``pancoat shapes --json`` lists them
    (dimensions, areas, beta, the clump's fit; ``spheres`` sets every
    clump's count instead of each shape's default)."""
    return json.loads(_native.shapes_json(spheres))


def tablet_mesh(name: str) -> TabletMesh:
    """The tagged mesh of a built-in tablet (``biconvex``, ``flat``,
    ``ellipse``, ``star``)."""
    vertices, triangles, cap = _native.tablet_mesh(name)
    return TabletMesh(
        _f64(vertices, 3), _u32(triangles, 3), np.frombuffer(cap, dtype=np.uint8).astype(bool)
    )
