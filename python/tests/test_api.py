"""The Python API against the command line of the same checkout: the same
library, so the same numbers to the last bit; and the API's own promises
(numpy frames, errors, the GIL, progress and Ctrl-C)."""

import csv
import json
import os
import signal
import subprocess
import threading
import time

import numpy as np
import pytest

import pancoat
from conftest import FIXTURES


def cli_error(cli, *args) -> str:
    """The message the command line prints for a failing command."""
    done = subprocess.run([str(cli), *map(str, args)], capture_output=True, text=True)
    assert done.returncode != 0, done
    assert "error: " in done.stderr, done.stderr
    message = done.stderr[done.stderr.index("error: ") + len("error: "):]
    assert message.endswith("\n")
    return message[:-1]


def no_duplicate_keys(pairs):
    keys = [key for key, _ in pairs]
    assert len(keys) == len(set(keys)), f"a key twice in one object: {sorted(keys)}"
    return dict(pairs)


def test_run_results_equal_results_json(small_run):
    out, results, _ = small_run
    on_disk = json.loads((out / "results.json").read_text(), object_pairs_hook=no_duplicate_keys)
    json.loads((out / "coating.json").read_text(), object_pairs_hook=no_duplicate_keys)
    assert on_disk["coating"]["setups"][0]["tablet_count"] == 60
    assert len(on_disk["coating"]["setups"][0]["tablets"]) == 60
    assert results.to_dict() == on_disk
    assert results.provenance.seed == 3
    assert [s.spray_angle_deg for s in results.setups] == [30.0, 60.0]


def test_run_reports_every_stage(small_run):
    _, _, calls = small_run
    stages = [c[0] for c in calls]
    for stage in ("fill/settle", "rotate", "coating"):
        assert stage in stages
    coating = [c for c in calls if c[0] == "coating"]
    # One call at the start, then one per frame, up to the total.
    assert coating[-1][1] == coating[-1][2] == 11


def test_coat_equals_cli_coating_json(cli, trajectory_path, tmp_path):
    out = tmp_path / "cli"
    subprocess.run(
        [str(cli), "coat", trajectory_path, "--spray-angle", "30", "--spray-angle", "45",
         "--rays", "20", "--out", str(out)],
        check=True, capture_output=True,
    )
    expected = json.loads((out / "coating.json").read_text())
    result = pancoat.coat(trajectory_path, spray_angles_deg=(30, 45), rays_per_frame=20)
    assert result.to_dict() == expected
    setup = result.setups[1]
    assert setup.spray_angle_deg == 45.0
    assert setup.thickness_ratio == expected["setups"][1]["thickness_ratio"]
    assert setup.thickness_ratio_stderr == expected["setups"][1]["uncertainty"]["thickness_ratio_stderr"]
    assert setup.alpha == expected["setups"][1]["projected_area_ratio"]
    assert setup.beta == expected["setups"][1]["cap_band_area_ratio"]

    # The per-tablet table holds the CLI's per-tablet file, and its mean
    # thicknesses are the volumes over the areas of the mesh's own
    # triangles (areas computed here, in numpy).
    table = setup.per_tablet()
    with open(out / expected["setups"][1]["tablets_csv"]) as f:
        rows = list(csv.DictReader(f))
    assert len(table["tablet"]) == len(rows) == 60
    np.testing.assert_array_equal(table["volume_m3"], [float(r["volume_m3"]) for r in rows])
    np.testing.assert_array_equal(table["cap_volume_m3"], [float(r["cap_volume_m3"]) for r in rows])
    np.testing.assert_array_equal(table["visits"], [int(r["visits"]) for r in rows])
    mesh = pancoat.tablet_mesh("biconvex")
    corners = mesh.vertices[mesh.triangles]
    areas = 0.5 * np.linalg.norm(np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0]), axis=1)
    cap_area, band_area = areas[mesh.is_cap].sum(), areas[~mesh.is_cap].sum()
    volume = np.asarray(table["cap_thickness_m"]) * cap_area + np.asarray(table["band_thickness_m"]) * band_area
    np.testing.assert_allclose(volume, table["volume_m3"], rtol=1e-12, atol=1e-30)
    assert set(table["shape"]) == {"biconvex"}

    average = setup.average_tablet()
    with open(out / expected["setups"][1]["average_tablet_csv"]) as f:
        rows = list(csv.DictReader(f))
    np.testing.assert_array_equal(average.thickness_m, [float(r["thickness_m"]) for r in rows])
    np.testing.assert_array_equal(average.is_cap, [r["surface"] == "cap" for r in rows])
    assert average.triangles.shape == (len(rows), 3) and average.vertices.shape[1] == 3
    assert average.pyvista_faces()[:4].tolist() == [3, *average.triangles[0]]


def test_an_opened_trajectory_coats_alike(trajectory_path):
    opened = pancoat.open_trajectory(trajectory_path)
    by_path = pancoat.coat(trajectory_path, spray_angles_deg=(50,))
    by_object = pancoat.coat(opened, spray_angles_deg=(50,))
    assert by_path.to_dict() == by_object.to_dict()
    assert len(opened) == 11  # still usable afterwards


def test_frames_equal_trajectory_convert_csv(cli, trajectory_path, tmp_path):
    converted = tmp_path / "frames.csv"
    subprocess.run([str(cli), "trajectory", "convert", trajectory_path, str(converted)],
                   check=True, capture_output=True)
    table = np.genfromtxt(converted, delimiter=",", names=True)
    traj = pancoat.open_trajectory(trajectory_path)
    times = np.unique(table["time"])
    assert len(traj) == len(times) == 11
    np.testing.assert_array_equal(traj.times_s, times)
    for index, frame in enumerate(traj):
        rows = table[table["time"] == times[index]]
        assert frame.time_s == times[index]
        assert frame.positions_m.dtype == np.float64 and frame.positions_m.shape == (60, 3)
        np.testing.assert_array_equal(frame.positions_m, np.column_stack([rows["x"], rows["y"], rows["z"]]))
        np.testing.assert_array_equal(frame.quaternions, np.column_stack([rows["qw"], rows["qx"], rows["qy"], rows["qz"]]))
    np.testing.assert_array_equal(traj[-1].positions_m, traj[10].positions_m)
    with pytest.raises(IndexError):
        traj[11]
    # The CSV file read back gives the same frames (the CSV reader
    # normalises each quaternion: a change in the last bit at most).
    from_csv = pancoat.open_trajectory(converted, shape="biconvex")
    np.testing.assert_array_equal(from_csv.times_s, traj.times_s)
    for a, b in zip(from_csv, traj):
        np.testing.assert_array_equal(a.positions_m, b.positions_m)
        np.testing.assert_allclose(a.quaternions, b.quaternions, rtol=0, atol=4e-16)


def test_dump_import_equals_cli(cli, tmp_path):
    dump = FIXTURES / "liggghts_tablets7_3frames.dump.gz"
    options = dict(template=FIXTURES / "tablet7.multisphere", timestep=1e-5, pan_axis="x", gravity="-z")
    converted = tmp_path / "dump.csv"
    subprocess.run(
        [str(cli), "trajectory", "convert", str(dump), str(converted), "--template", str(options["template"]),
         "--timestep", "1e-5", "--pan-axis", "x", "--gravity=-z"],
        check=True, capture_output=True,
    )
    table = np.genfromtxt(converted, delimiter=",", names=True)
    traj = pancoat.open_trajectory(dump, **options)
    assert len(traj) == 3
    frame = traj[2]
    rows = table[table["time"] == np.unique(table["time"])[2]]
    np.testing.assert_array_equal(frame.positions_m[:, 0], rows["x"])
    np.testing.assert_array_equal(frame.quaternions[:, 0], rows["qw"])


def test_sweep_equals_cli_sweep_json(cli, trajectory_path, tmp_path):
    out = tmp_path / "sweep"
    subprocess.run([str(cli), "sweep", trajectory_path, "--spray-angle", "20:70:10", "--out", str(out)],
                   check=True, capture_output=True)
    expected = json.loads((out / "sweep.json").read_text())
    result = pancoat.sweep(trajectory_path, range(20, 80, 10))
    assert result.to_dict() == expected
    np.testing.assert_array_equal(result.angles_deg, [20, 30, 40, 50, 60, 70])
    assert len(result.thickness_ratio) == 6


def test_a_sweep_of_replicas_equals_cli_sweep_json(cli, trajectory_path, second_trajectory_path, tmp_path):
    out = tmp_path / "sweep2"
    beds = [trajectory_path, second_trajectory_path]
    subprocess.run([str(cli), "sweep", *beds, "--spray-angle", "30:60:15", "--out", str(out)],
                   check=True, capture_output=True)
    expected = json.loads((out / "sweep.json").read_text())
    result = pancoat.sweep(beds, [30, 45, 60])
    assert result.to_dict() == expected
    assert result.replicas == 2 and len(result.replica_crossings) == 2


def test_shapes_equal_cli_json(cli):
    done = subprocess.run([str(cli), "shapes", "--json"], check=True, capture_output=True, text=True)
    assert pancoat.shapes() == json.loads(done.stdout)
    assert [s["spheres"] for s in pancoat.shapes(spheres=10)] == [10, 10, 10, 10]


def test_study_config_is_print_default(cli):
    done = subprocess.run([str(cli), "config", "--print-default"], check=True, capture_output=True, text=True)
    study = pancoat.Study.default()
    config = study.config
    assert config["tablets"]["spheres"] == 19 and config["tablets"]["count"] == 1000
    assert f"spheres = {config['tablets']['spheres']}" in done.stdout
    again = pancoat.Study.from_toml("seed = 7\n[tablets]\nshape = \"star\"\ncount = 200\n")
    assert again.config["seed"] == 7 and again.config["tablets"]["spheres"] == 19


def test_errors_carry_the_cli_messages(cli, tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("[tablets]\ncount = 1000\nshape = \"pentagon\"\n")
    with pytest.raises(pancoat.ConfigError) as config_error:
        pancoat.Study.load(bad)
    assert str(config_error.value) == cli_error(cli, "config", "--check", bad)
    assert "bad.toml" in str(config_error.value)

    missing = tmp_path / "missing.pctraj"
    with pytest.raises(pancoat.TrajectoryError) as trajectory_error:
        pancoat.coat(missing)
    assert str(trajectory_error.value) == cli_error(cli, "coat", missing, "--out", tmp_path / "o")

    dump = FIXTURES / "liggghts_tablets7_3frames.dump.gz"
    with pytest.raises(pancoat.TrajectoryError) as no_template:
        pancoat.open_trajectory(dump)
    assert str(no_template.value) == cli_error(cli, "trajectory", "info", dump)

    with pytest.raises(pancoat.CoatingError) as coating_error:
        pancoat.coat(missing, spray_angles_deg=(30,), zone_major_mm=-4)
    assert str(coating_error.value) == cli_error(cli, "coat", missing, "--zone-mm=-4,20", "--out", tmp_path / "o")
    assert issubclass(pancoat.ConfigError, pancoat.PancoatError)
    with pytest.raises(TypeError, match="unknown override 'tablet'"):
        pancoat.Study.default(tablet=10)
    with pytest.raises(pancoat.ConfigError, match="shape"):
        pancoat.Study.default(shape="pentagon")


def _spin_while(call):
    """How many loop turns another Python thread makes while `call` runs,
    and its rate when nothing else runs (turns per second)."""
    stop, count = threading.Event(), [0]

    def spin():
        while not stop.is_set():
            count[0] += 1

    thread = threading.Thread(target=spin)
    thread.start()
    time.sleep(0.3)
    start_count, start = count[0], time.perf_counter()
    time.sleep(0.3)
    rate = (count[0] - start_count) / (time.perf_counter() - start)
    before, started = count[0], time.perf_counter()
    call()
    elapsed = time.perf_counter() - started
    during = count[0] - before
    stop.set()
    thread.join()
    return during, rate * elapsed, elapsed


def test_coat_releases_the_gil(trajectory_path):
    during, alone, elapsed = _spin_while(
        lambda: pancoat.coat(trajectory_path, spray_angles_deg=(20, 30, 40, 50, 60, 70), pixels_across=1600))
    assert elapsed > 0.2, "the coating is too short to tell"
    # With the GIL held the other thread would stand still for the call.
    assert during > 0.1 * alone, (during, alone, elapsed)


def test_a_callback_exception_stops_the_coating(trajectory_path):
    seen = []

    def stop_at_three(stage, done, total, status):
        seen.append(done)
        if done == 3:
            raise RuntimeError("enough")

    with pytest.raises(RuntimeError, match="enough"):
        pancoat.coat(trajectory_path, progress=stop_at_three)
    assert max(seen) == 3


def test_ctrl_c_stops_the_coating(trajectory_path):
    def long_coat():
        pancoat.coat(trajectory_path, spray_angles_deg=range(20, 75, 5), pixels_across=1600)

    started = time.perf_counter()
    long_coat()
    whole = time.perf_counter() - started
    # Python's own Ctrl-C handler, also where the tests were started in the
    # background (a shell starts background jobs with SIGINT ignored).
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    # SIGINT from another thread a fifth into the call, as Ctrl-C would.
    timer = threading.Timer(0.2 * whole, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    started = time.perf_counter()
    try:
        with pytest.raises(KeyboardInterrupt):
            long_coat()
    finally:
        stopped_after = time.perf_counter() - started
        timer.join()
        signal.signal(signal.SIGINT, previous)
    # Stopped at the next frame (11 in all), not at the end of the call.
    assert stopped_after < 0.7 * whole, (stopped_after, whole)


@pytest.mark.parametrize("stage, calls", [("fill/settle", 3), ("rotate", 4)])
def test_a_stopped_run_resumes_from_its_checkpoint(cli, tmp_path, stage, calls):
    out = tmp_path / "stopped"
    seen = []

    def stop_in_stage(name, done, total, status):
        if name == stage:
            seen.append(done)
            if len(seen) == calls:
                raise KeyboardInterrupt

    study = pancoat.Study.default(tablets=40, duration_s=0.5, seed=5)
    with pytest.raises(KeyboardInterrupt):
        study.run(out, progress=stop_in_stage)
    assert len(seen) == calls, "stopped at the next report"
    assert (out / "checkpoint.json").exists() and not (out / "results.json").exists()
    subprocess.run([str(cli), "resume", str(out), "--quiet"], check=True, capture_output=True)
    uninterrupted = study.run(tmp_path / "whole")
    resumed = json.loads((out / "results.json").read_text())
    for key in ("coating", "tablet", "pan"):
        assert resumed[key] == uninterrupted.to_dict()[key]
