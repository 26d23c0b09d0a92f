"""addedmass.dem: scenes with the command line's validation, and a run from Python that is
bitwise the committed small record."""
import os

import numpy as np
import pytest

import addedmass
from addedmass import dem


def test_a_scene_from_a_file_text_or_dict_is_the_same_scene(source):
    path = os.path.join(source, "scenes", "small-steady.toml")
    from_file = dem.Scene(path)
    with open(path) as f:
        assert dem.Scene(text=f.read(), name="small-steady").text == from_file.text
    s = dem.Scene({"container": {"length": 0.1}, "motion": {"speed": 0.25}})
    assert "length = 0.1" in s.text and s.derived["grains"] > 0


@pytest.mark.parametrize("scene, parameter", [
    ({"grains": {"diameters": 0.001}}, "grains.diameters"),
    ({"grains": {"diameter": -0.001}}, "grains.diameter"),
    ({"motion": {"speed": float("nan")}}, "motion.speed"),
    ({"container": {"length": 0.0}}, "container.length"),
])
def test_bad_scenes_are_refused_naming_the_key(scene, parameter):
    with pytest.raises(ValueError, match=parameter.replace(".", r"\.")):
        dem.Scene(scene)


def test_missing_and_misplaced_scene_files_are_refused(tmp_path):
    with pytest.raises(FileNotFoundError):
        dem.Scene(tmp_path / "none.toml")
    with pytest.raises(ValueError, match="directory"):
        dem.Scene(tmp_path)


def test_a_run_from_python_is_bitwise_the_committed_small_record(source, tmp_path):
    scene = dem.Scene(os.path.join(source, "scenes", "small-steady.toml"))
    calls = []
    bed = dem.prepare(scene, threads=1)
    grains = bed.state["grains"]
    assert len(bed) == len(grains["x"]) == scene.derived["grains"]
    assert np.all(grains["radius"] > 0) and bed.state["measures"]["settled"]
    run = dem.run(scene, bed, tmp_path / "run", threads=1, progress=lambda steps, fraction: calls.append(fraction))
    assert calls and 0 < calls[-1] <= 1
    committed = addedmass.read_run(os.path.join(source, "tests", "data", "small-steady"))
    assert run.forces.equals(committed.forces)


def ctrl_c_soon():
    """A progress callback that sends this process SIGINT 0.05 s after its first call."""
    import signal
    import threading

    started = threading.Event()

    def progress(*_):
        if not started.is_set():
            started.set()
            threading.Timer(0.05, os.kill, (os.getpid(), signal.SIGINT)).start()

    return progress


def test_ctrl_c_stops_a_run_with_a_checkpoint_and_resume_finishes_it_bitwise(source, tmp_path):
    scene = dem.Scene(os.path.join(source, "scenes", "small-steady.toml"))
    bed = dem.prepare(scene, threads=1)
    out = tmp_path / "run"
    progress = ctrl_c_soon()
    with pytest.raises(KeyboardInterrupt, match="checkpoint"):
        dem.run(scene, bed, out, threads=1, progress=progress)
    assert (out / "checkpoint.bin").exists() and not (out / "summary.json").exists()
    run = dem.run(scene, bed, out, threads=1, resume=True, progress=False)
    committed = addedmass.read_run(os.path.join(source, "tests", "data", "small-steady"))
    assert run.forces.equals(committed.forces)


def test_ctrl_c_stops_a_preparation_with_a_checkpoint_and_the_same_call_finishes_it_bitwise(source, tmp_path):
    scene = dem.Scene(os.path.join(source, "scenes", "small-steady.toml"))
    straight = dem.prepare(scene, threads=1)
    bed_file = tmp_path / "small.bed"
    with pytest.raises(KeyboardInterrupt, match="checkpoint"):
        dem.prepare(scene, bed_file=bed_file, threads=1, progress=ctrl_c_soon())
    assert (tmp_path / "small.bed.part").exists() and not bed_file.exists()
    bed = dem.prepare(scene, bed_file=bed_file, threads=1)
    assert bed_file.exists() and not (tmp_path / "small.bed.part").exists()
    for key in ("x", "y", "radius"):
        assert np.array_equal(bed.state["grains"][key], straight.state["grains"][key])
    # Read back from the file it wrote: the same bed.
    again = dem.prepare(scene, bed_file=bed_file, threads=1)
    assert np.array_equal(again.state["grains"]["x"], straight.state["grains"]["x"])


def test_a_three_dimensional_scene_prepares_and_runs_from_python(tmp_path):
    scene = dem.Scene({
        "dimension": 3,
        "grains": {"surface_fraction": 0.6},
        "container": {"length": 0.016, "width": 0.007},
        "bed": {"height": 0.008, "packing": 0.6, "settle_time_max": 0.3, "settle_speed": 0.02},
        "intruder": {"diameter": 0.003, "x0": 0.003, "depth": 0.0035},
        "motion": {"speed": 0.5, "end": 0.5},
        "record": {"block_steps": 100},
    }, name="tiny-3d")
    assert scene.dimension == 3
    bed = dem.prepare(scene, threads=1)
    grains = bed.state["grains"]
    n = len(bed)
    assert grains["position"].shape == (n, 3) and grains["velocity"].shape == (n, 3)
    assert np.array_equal(grains["position"][:, 2], grains["z"])
    assert np.array_equal(grains["velocity"][:, 0], grains["vx"])
    # Periodic across the motion: every sphere inside [0, W), none below the floor.
    assert np.all((grains["z"] >= 0) & (grains["z"] < 0.007))
    assert np.all(grains["y"] >= grains["radius"] * 0.9)
    assert 0.5 < bed.state["measures"]["surface_fraction"] < 0.66
    assert bed.state["intruder"]["z"] == pytest.approx(0.0035)
    run = dem.run(scene, bed, tmp_path / "run", threads=1, progress=False)
    assert run.summary["dimension"] == 3 and run.summary["grains"] == n
    assert len(run.forces) > 10 and run.forces["F_x_N"].mean() < 0  # the grains hold the sphere back
