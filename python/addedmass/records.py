"""A run's records as pandas DataFrames.

forces.csv is a CSV after '#' header lines (what wrote it, and the command), ending with a
seal line ("# addedmass-seal 1 fnv1a64 <hex>", a checksum of every byte before it):
pandas reads it with ``pd.read_csv(path, comment="#")``. read_run checks the seal first.
forces.bin (``record.every_step``) is "AMSTEP0\\n", uint32 version 1, uint32 field count 6,
then six little-endian float64 per step: t, x, U, F_x, F_y, contacts.
"""
import os

import numpy as np
import pandas as pd

from ._core import compare as _c

__all__ = ["Run", "read_run", "read_forces", "read_steps"]

FORCE_COLUMNS = {"time_s": "t_s", "x_m": "x_m", "speed_m_s": "U_m_s", "fx_N": "F_x_N", "fy_N": "F_y_N",
                 "contacts": "contacts", "steps": "steps"}
STEP_COLUMNS = ["t_s", "x_m", "U_m_s", "F_x_N", "F_y_N", "contacts"]


def _sealed_csv(path, what):
    from io import StringIO

    if not os.path.exists(path):
        raise FileNotFoundError(f"{what}: no file {path}")
    if os.path.isdir(path):
        raise ValueError(f"{what}: {path} is a directory, not a file")
    text = _c.check_seal(path)  # ValueError naming the file when the seal is missing or wrong
    return pd.read_csv(StringIO(text), comment="#")


def read_forces(path):
    """forces.csv as a DataFrame, its columns renamed with units (t_s, x_m, U_m_s, F_x_N,
    F_y_N, contacts, steps): block averages of the force of the grains on the intruder (the
    drag is -F_x)."""
    return _sealed_csv(path, "forces").rename(columns=FORCE_COLUMNS)


def read_steps(path):
    """forces.bin, one row per step, as a DataFrame (t_s, x_m, U_m_s, F_x_N, F_y_N, contacts)."""
    if not os.path.exists(path):
        raise FileNotFoundError(f"steps: no file {path}")
    with open(path, "rb") as f:
        header = f.read(16)
    if len(header) < 16 or header[:8] != b"AMSTEP0\n":
        raise ValueError(f"steps: {path} is not an every-step record (no AMSTEP0 header)")
    version, fields = np.frombuffer(header[8:], dtype="<u4")
    if version != 1 or fields != 6:
        raise ValueError(f"steps: {path} is version {version} with {fields} fields; this reader knows version 1 with 6")
    data = np.fromfile(path, dtype="<f8", offset=16)
    if data.size % 6:
        raise ValueError(f"steps: {path} ends inside a record (truncated)")
    return pd.DataFrame(data.reshape(-1, 6), columns=STEP_COLUMNS)


class Run:
    """One run directory: ``forces`` (DataFrame), ``steps`` (forces.bin, or None),
    ``field`` (field.csv, or None), ``summary`` (dict), ``scene`` (its TOML text) and
    ``path``."""

    def __init__(self, path):
        path = os.fspath(path)
        if not os.path.exists(path):
            raise FileNotFoundError(f"run: no directory {path}")
        if not os.path.isdir(path):
            raise ValueError(f"run: {path} is a file; a run is a directory")
        summary_file = os.path.join(path, "summary.json")
        if not os.path.exists(summary_file):
            raise FileNotFoundError(f"run: {path} has no summary.json (an unfinished or foreign directory)")
        # The library's reader: its seal checked, every key of its schema typed.
        self.summary = _c.read_summary(summary_file)
        self.path = path
        self.forces = read_forces(os.path.join(path, "forces.csv"))
        steps = os.path.join(path, "forces.bin")
        self.steps = read_steps(steps) if os.path.exists(steps) else None
        field = os.path.join(path, "field.csv")
        self.field = _sealed_csv(field, "field") if os.path.exists(field) else None
        with open(os.path.join(path, "scene.toml")) as f:
            self.scene = f.read()

    def __repr__(self):
        return f"Run({self.path!r}, {len(self.forces)} blocks, {self.summary.get('grains')} grains)"


def read_run(path):
    """A run directory's records (see Run). Raises FileNotFoundError for a missing run and
    ValueError for a damaged one (a broken seal names the file)."""
    return Run(path)
