"""read_run and addedmass.compare on the committed runs: the command line's numbers."""
import os
import shutil

import pandas as pd
import pytest

import addedmass
from conftest import committed_run


def test_a_committed_run_reads_as_dataframes_with_units():
    run = addedmass.read_run(committed_run("paper-steady/U-1"))
    assert list(run.forces.columns) == ["t_s", "x_m", "U_m_s", "F_x_N", "F_y_N", "contacts", "steps"]
    # The same rows pandas reads from the file with comment="#" (the README's recipe).
    plain = pd.read_csv(os.path.join(run.path, "forces.csv"), comment="#")
    assert len(run.forces) == len(plain) > 100
    assert (run.forces.U_m_s == 1.0).all()
    assert run.summary["engine_revision"] == 3
    assert run.steps is None and run.field is None


def test_steady_gives_the_command_lines_json(cli):
    path = committed_run("paper-steady/U-1")
    assert addedmass.compare.steady(path) == cli("compare", "steady", path, "--json")[0]


def test_unsteady_gives_the_command_lines_json(cli):
    paths = [committed_run("paper-unsteady/gamma-125"), committed_run("paper-unsteady/gamma-500")]
    got = addedmass.compare.unsteady(paths)
    assert got == cli("compare", "unsteady", *paths, "--json")
    assert 0 < got["cam"] < 3 and got["impulse_fit_nominal"]["runs"] == 2


def test_the_kernel_gives_the_command_lines_json(cli):
    paths = [committed_run(f"paper-unsteady/gamma-{g}") for g in ("62.5", "125", "250", "500")]
    got = addedmass.compare.kernel(paths)
    assert got == cli("compare", "kernel", *paths, "--json")
    assert 0 < got["cam"] < 3 and 1e-4 < got["lag_time_s"] < 1e-2 and len(got["runs"]) == 4
    assert got["two_part"]["kernel"] == "instant+exponential"
    checked = addedmass.compare.kernel(paths[:3], checks=paths[3])
    assert checked == cli("compare", "kernel", *paths[:3], "--check", paths[3], "--json")
    assert [c["program"] for c in checked["checks"]] == ["ramp"]
    # On one clock, with the second time asked for.
    timed = addedmass.compare.kernel(paths, relaxation_time=0.005, baseline_length=3, two_times=True)
    assert timed == cli("compare", "kernel", *paths, "--relaxation-time", "0.005", "--baseline-length", "3", "--two-times", "--json")
    assert timed["two_times"]["kernel"] == "two exponentials" and 0 <= timed["two_times"]["p_two_part"] <= 1


def test_the_windows_on_one_clock_are_checked_by_name():
    path = committed_run("paper-unsteady/gamma-125")
    with pytest.raises(ValueError, match="^relaxation_time"):
        addedmass.compare.unsteady(path, relaxation_time=float("nan"))
    with pytest.raises(ValueError, match="^baseline_length"):
        addedmass.compare.unsteady(path, baseline_length=3)


def test_the_field_gives_the_command_lines_json(cli):
    path = committed_run("paper-field/D-15d")
    assert addedmass.compare.field(path) == cli("compare", "field", path, "--json")
    assert addedmass.read_run(path).field is not None


def test_a_broken_seal_names_the_file(tmp_path):
    run = tmp_path / "run"
    shutil.copytree(committed_run("paper-steady/U-6"), run)
    text = (run / "forces.csv").read_text().splitlines(keepends=True)
    text[5] = text[5].replace("1", "2", 1)
    (run / "forces.csv").write_text("".join(text))
    with pytest.raises(ValueError, match="forces.csv"):
        addedmass.read_run(run)


def test_missing_and_misplaced_runs_are_refused(tmp_path):
    with pytest.raises(FileNotFoundError, match="run"):
        addedmass.read_run(tmp_path / "nothing")
    (tmp_path / "file").write_text("x")
    with pytest.raises(ValueError, match="run"):
        addedmass.read_run(tmp_path / "file")
    with pytest.raises(FileNotFoundError, match="summary.json"):
        addedmass.read_run(tmp_path)
    with pytest.raises(ValueError, match="steady_law"):
        addedmass.compare.unsteady([committed_run("paper-unsteady/gamma-125")], steady_law="cubic")


def test_a_sweeps_plan_is_the_command_lines_and_a_missing_sweep_is_refused(source, cli, tmp_path):
    sweep = os.path.join(source, "figures", "data", "size-geometry_paper.sweep.toml")
    got = addedmass.compare.sweep_plan(sweep, cache=tmp_path, from_nothing=True, throughput=1e8)
    assert got["core_hours"] > 0
    assert got == cli("compare", "sweep", sweep, "--plan", "--json", "--from-nothing", "--throughput", "100000000.0", "--cache", str(tmp_path))
    for call in (addedmass.compare.sweep_plan, addedmass.compare.sweep):
        with pytest.raises(FileNotFoundError, match="sweep"):
            call(tmp_path / "none.toml")
