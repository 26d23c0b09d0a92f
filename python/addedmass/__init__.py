"""addedmass: the added-mass force in dry granular matter (Seguin & Gondret, PRE 105, 054903, 2022).

A thin layer over the toolkit's C++ libraries:

- ``addedmass.theory``: C_AM of Eq. (1) and its sphere analogue, the same integral for any
  velocity field (a Python callable or a table), its inverse, the drag laws, the unsteady
  force and the Conclusion's criteria;
- ``addedmass.dem``: scenes (TOML or dicts), beds and runs of the DEM engine (disks in 2D, spheres in 3D);
- ``addedmass.read_run``: a run's records as pandas DataFrames, the seals checked;
- ``addedmass.compare``: F_S, F_AM and C_AM of runs, as the command line's JSON.

Bad input raises ValueError (or FileNotFoundError) whose message names the parameter.
"""
from . import compare, dem, theory
from .records import Run, read_run

__all__ = ["theory", "dem", "compare", "read_run", "Run"]
__version__ = "0.1.0"


def _executable():
    """The addedmass command line beside this package (build tree or install), for the
    functions that drive it (compare.sweep, compare.sweep_plan)."""
    import os
    import shutil

    if os.environ.get("ADDEDMASS_EXECUTABLE"):
        return os.environ["ADDEDMASS_EXECUTABLE"]
    here = os.path.dirname(os.path.abspath(__file__))
    built = os.path.join(here, "..", "..", "app", "addedmass")  # BUILD/python/addedmass -> BUILD/app
    if os.path.exists(built):
        return os.path.normpath(built)
    found = shutil.which("addedmass")
    if found is None:
        raise FileNotFoundError("addedmass: the command line is not on PATH (set ADDEDMASS_EXECUTABLE)")
    return found
