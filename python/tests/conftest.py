"""Shared fixtures: the command line built from the same tree (the reference
the Python API is compared with) and one small study run through Python."""

import os
import pathlib
import subprocess

import pytest

import pancoat

ROOT = pathlib.Path(__file__).resolve().parents[2]
FIXTURES = ROOT / "crates" / "trajectory" / "tests" / "fixtures"


@pytest.fixture(scope="session")
def cli() -> pathlib.Path:
    """The `pancoat` binary of this checkout (built if missing or stale), or
    PANCOAT_BIN."""
    given = os.environ.get("PANCOAT_BIN")
    if given:
        return pathlib.Path(given)
    subprocess.run(
        ["cargo", "build", "--release", "--locked", "-p", "pancoat"], cwd=ROOT, check=True
    )
    return ROOT / "target" / "release" / "pancoat"


@pytest.fixture(scope="session")
def small_run(tmp_path_factory):
    """60 biconvex tablets, 0.5 s of rotation at the quick preset, run
    through `Study.run`: (the run folder, its RunResults, the progress calls)."""
    out = tmp_path_factory.mktemp("run") / "small"
    calls = []
    study = pancoat.Study.default(tablets=60, duration_s=0.5, seed=3)
    results = study.run(out, progress=lambda *event: calls.append(event))
    return out, results, calls


@pytest.fixture(scope="session")
def trajectory_path(small_run) -> str:
    return str(small_run[0] / "trajectory.pctraj")


@pytest.fixture(scope="session")
def second_trajectory_path(tmp_path_factory) -> str:
    """Another bed of the same study (seed 4), through `Study.simulate`."""
    out = tmp_path_factory.mktemp("run") / "second"
    study = pancoat.Study.default(tablets=60, duration_s=0.5, seed=4)
    return study.simulate(out).path
