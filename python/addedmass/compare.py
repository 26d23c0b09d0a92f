"""F_S, F_AM and C_AM from runs (compare/ of the toolkit): the same quantities, under the
same keys, as ``addedmass compare steady|unsteady|field --json``."""
import os

from ._core import compare as _c
from .records import Run

__all__ = ["steady", "unsteady", "field", "sweep", "sweep_plan"]


def _path(run):
    path = run.path if isinstance(run, Run) else os.fspath(run)
    if not os.path.exists(path):
        raise FileNotFoundError(f"run: no directory {path}")
    return path


def steady(run, *, skip=1.0, end_margin=0.5):
    """The steady drag F_S of a constant-speed run, with its error bar (skip and end_margin
    in intruder diameters of travel, as the CLI's --skip and --end-margin)."""
    return _c.steady(_path(run), float(skip), float(end_margin))


def unsteady(runs, *, skip=1.0, end_margin=0.5, steady_law="quadratic"):
    """F_AM of each ramp run (the paper's estimator and the impulse estimator) and C_AM fitted
    through F_AM = C_AM rho V Gamma over them (fit_nominal, fit_measured, impulse_fit_*)."""
    if isinstance(runs, (str, os.PathLike, Run)):
        runs = [runs]
    return _c.unsteady([_path(r) for r in runs], float(skip), float(end_margin), steady_law)


def field(run):
    """The velocity field a run sampled: lambda/D, and C_AM from Eq. (1) at it and by
    quadrature of the measured A_r, A_theta."""
    return _c.field(_path(run))


def _compare_sweep(sweep_file, cache, *options):
    """``addedmass compare sweep FILE [--cache C] OPTIONS...``: its standard output, or the
    command line's refusal as ValueError (a missing file as FileNotFoundError)."""
    import subprocess

    from . import _executable

    sweep_file = os.fspath(sweep_file)
    if not os.path.isfile(sweep_file):
        raise FileNotFoundError(f"sweep: no file {sweep_file}")
    cmd = [_executable(), "compare", "sweep", sweep_file, *options]
    if cache is not None:
        cmd += ["--cache", os.fspath(cache)]
    done = subprocess.run(cmd, capture_output=True, text=True)
    if done.returncode != 0:
        raise ValueError(done.stderr.strip().removeprefix("addedmass: error: "))
    return done.stdout


def sweep_plan(sweep_file, *, cache=None, from_nothing=False, throughput=None):
    """The cost of a sweep before it runs (``compare sweep --plan --json``): each run's
    grain-steps, core-hours and wall time on this machine, at ``throughput`` grain-steps
    per core-second (default: measured, as the CLI does)."""
    import json

    options = ["--plan", "--json"] + (["--from-nothing"] if from_nothing else [])
    if throughput is not None:
        options += ["--throughput", repr(float(throughput))]
    return json.loads(_compare_sweep(sweep_file, cache, *options))


def sweep(sweep_file, *, cache=None, jobs=1):
    """Run a sweep's unfinished runs into its cache (``compare sweep``; resumable: a finished
    run is never redone) and return the cache directory."""
    _compare_sweep(sweep_file, cache, "--jobs", str(int(jobs)))
    return os.fspath(cache) if cache is not None else os.path.splitext(os.fspath(sweep_file))[0] + ".runs"
