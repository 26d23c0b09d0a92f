"""F_S, F_AM and C_AM from runs (compare/ of the toolkit): the same quantities, under the
same keys, as ``addedmass compare steady|unsteady|field --json``."""
from __future__ import annotations

import os

from ._core import compare as _c
from .records import Run

__all__ = ["steady", "unsteady", "kernel", "field", "sweep", "sweep_plan"]


def _path(run) -> str:
    path = run.path if isinstance(run, Run) else os.fspath(run)
    if not os.path.exists(path):
        raise FileNotFoundError(f"run: no directory {path}")
    return path


def steady(run: "str | os.PathLike | Run", *, skip: float = 1.0, end_margin: float = 0.5) -> dict:
    """The steady drag F_S of a constant-speed run, with its error bar (skip and end_margin
    in intruder diameters of travel, as the CLI's --skip and --end-margin)."""
    return _c.steady(_path(run), float(skip), float(end_margin))


def unsteady(runs, *, skip: float = 1.0, end_margin: float = 0.5, relaxation_time: float = 0.0, baseline_length: float = 0.0,
             steady_law: str = "quadratic") -> dict:
    """F_AM of each ramp run (the paper's estimator and the impulse estimator) and C_AM fitted
    through F_AM = C_AM rho V Gamma over them (fit_nominal, fit_measured, impulse_fit_*).
    On one clock (the CLI's --relaxation-time, --baseline-length): relaxation_time [s] after
    the ramp closes the impulse's window and opens F_Sf's, which holds baseline_length
    intruder diameters of travel (Fig. 4: 5 T and 3)."""
    if isinstance(runs, (str, os.PathLike, Run)):
        runs = [runs]
    return _c.unsteady([_path(r) for r in runs], float(skip), float(end_margin), float(relaxation_time), float(baseline_length), steady_law)


def kernel(runs, *, checks=(), skip: float = 1.0, end_margin: float = 0.5, relaxation_time: float = 0.0, baseline_length: float = 0.0,
           steady_law: str = "linear", two_times: bool = False) -> dict:
    """The response kernel fitted to ramp, step or table runs, in two shapes: the exponential
    (C_AM/T) exp(-t/T) and C_0 delta(t) + (C_1/T) exp(-t/T) (under "two_part"), and with
    ``checks`` (runs of any program but constant) their predictions of those runs' forces:
    the object ``compare kernel --json --check ...`` prints (cam, cam_error, lag_time_s,
    lag_time_error_s, covariance, chi2, dof, per run the paper's estimator measured and
    predicted, and "checks"); with ``two_times`` also two exponentials under "two_times", with
    the likelihood ratio's p-values against the one-time shapes. The windows as ``unsteady``'s."""
    if isinstance(runs, (str, os.PathLike, Run)):
        runs = [runs]
    if isinstance(checks, (str, os.PathLike, Run)):
        checks = [checks]
    return _c.kernel([_path(r) for r in runs], [_path(r) for r in checks], float(skip), float(end_margin), float(relaxation_time),
                     float(baseline_length), steady_law, bool(two_times))


def field(run: "str | os.PathLike | Run") -> dict:
    """The velocity field a run sampled: lambda/D, and C_AM from Eq. (1) at it and by
    quadrature of the measured A_r, A_theta."""
    return _c.field(_path(run))


def _sweep_file(sweep_file) -> str:
    sweep_file = os.fspath(sweep_file)
    if not os.path.isfile(sweep_file):
        raise FileNotFoundError(f"sweep: no file {sweep_file}")
    return sweep_file


def _cache(cache) -> str | None:
    return None if cache is None else os.fspath(cache)


def sweep_plan(sweep_file: str | os.PathLike, *, cache: str | os.PathLike | None = None, from_nothing: bool = False,
               throughput: float | None = None, reference: str | os.PathLike = "figures/runs/paper") -> dict:
    """The cost of a sweep before it runs (the object ``compare sweep --plan --json`` prints):
    each run's grain-steps, core-hours and wall time on this machine, at ``throughput``
    grain-steps per core-second (default: measured, as the CLI does), and C_AM's error per
    core-hour from the paper preset's cache ``reference``."""
    return _c.sweep_plan(_sweep_file(sweep_file), _cache(cache), bool(from_nothing), None if throughput is None else float(throughput),
                         os.fspath(reference))


def sweep(sweep_file: str | os.PathLike, *, cache: str | os.PathLike | None = None) -> str:
    """Run a sweep's unfinished runs into its cache, one after another in this process
    (resumable: a finished run is never redone), and return the cache directory (default:
    the sweep file without its extension, + .runs)."""
    return os.fspath(_c.sweep(_sweep_file(sweep_file), _cache(cache)))
