"""The examples in python/examples run on a trajectory and write their
figures; each notebook is its script's twin and runs in a Jupyter kernel
(nbclient) when one is installed."""

import json
import os
import pathlib
import subprocess
import sys

import pytest

EXAMPLES = pathlib.Path(__file__).resolve().parents[1] / "examples"
SCRIPTS = ["ratio_vs_angle", "average_tablet_3d"]
FIGURES = {"ratio_vs_angle": "ratio_vs_angle.png", "average_tablet_3d": "average_tablet_3d.png"}


def example_env(trajectory_path, out):
    return dict(os.environ, PANCOAT_TRAJECTORY=trajectory_path, PANCOAT_EXAMPLE_OUT=str(out), MPLBACKEND="Agg")


@pytest.mark.parametrize("name", SCRIPTS)
def test_script_runs(name, trajectory_path, tmp_path):
    done = subprocess.run([sys.executable, str(EXAMPLES / f"{name}.py")], cwd=tmp_path,
                          env=example_env(trajectory_path, tmp_path), capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    figure = tmp_path / FIGURES[name]
    assert figure.stat().st_size > 10_000


@pytest.mark.parametrize("name", SCRIPTS)
def test_notebook_is_the_scripts_twin(name):
    sys.path.insert(0, str(EXAMPLES))
    try:
        from make_notebooks import notebook
    finally:
        sys.path.pop(0)
    written = json.loads((EXAMPLES / f"{name}.ipynb").read_text())
    assert written == notebook((EXAMPLES / f"{name}.py").read_text()), \
        "run python/examples/make_notebooks.py after changing the script"


@pytest.mark.parametrize("name", SCRIPTS)
def test_notebook_runs(name, trajectory_path, tmp_path, monkeypatch):
    nbclient = pytest.importorskip("nbclient")
    nbformat = pytest.importorskip("nbformat")
    for key, value in example_env(trajectory_path, tmp_path).items():
        monkeypatch.setenv(key, value)
    book = nbformat.read(str(EXAMPLES / f"{name}.ipynb"), as_version=4)
    nbclient.NotebookClient(book, timeout=600, kernel_name="python3",
                            resources={"metadata": {"path": str(tmp_path)}}).execute()
    assert (tmp_path / FIGURES[name]).stat().st_size > 10_000
