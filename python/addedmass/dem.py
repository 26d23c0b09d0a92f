"""The DEM engine (dem/ of the toolkit), disks in 2D and spheres in 3D: scenes, beds and runs.

A scene is the same TOML a run directory holds (scenes/README.md lists every key); from
Python it is read from a file, from TOML text or from a dict of sections, with the same
validation and messages as the command line (ValueError naming the key).
"""
import math
import os

from ._core import dem as _d

__all__ = ["Scene", "prepare", "run", "scene_keys"]


def _toml_value(key, value):
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if not math.isfinite(value):
            raise ValueError(f"{key}: must be finite, got {value!r}")
        return repr(value)
    if isinstance(value, str):
        return '"' + value.replace("\\", "\\\\").replace('"', '\\"') + '"'
    raise ValueError(f"{key}: a scene value is a number, a bool or a string, got {type(value).__name__}")


def _dict_to_toml(scene):
    top, sections = [], []
    for key, value in scene.items():
        if isinstance(value, dict):
            sections.append(f"[{key}]")
            sections += [f"{k} = {_toml_value(f'{key}.{k}', v)}" for k, v in value.items()]
        else:
            top.append(f"{key} = {_toml_value(key, value)}")
    return "\n".join(top + sections) + "\n"


class Scene:
    """A validated scene. ``Scene("scenes/small-steady.toml")``, ``Scene(text=...)`` or
    ``Scene({"container": {"length": 0.1}, "motion": {"speed": 0.5}})``."""

    def __init__(self, source=None, *, text=None, name="scene"):
        if isinstance(source, dict):
            self._scene = _d.parse_scene(_dict_to_toml(source), name)
        elif text is not None:
            self._scene = _d.parse_scene(text, name)
        elif isinstance(source, (str, os.PathLike)):
            path = os.fspath(source)
            if not os.path.exists(path):
                raise FileNotFoundError(f"scene: no file {path}")
            if os.path.isdir(path):
                raise ValueError(f"scene: {path} is a directory, not a scene file")
            self._scene = _d.read_scene(path)
        else:
            raise ValueError("scene: give a file, text= or a dict")

    @property
    def text(self):
        """The scene as TOML, every key written (what a run directory's scene.toml holds)."""
        return self._scene.text

    @property
    def name(self):
        return self._scene.name

    @property
    def dimension(self):
        """2 (disks, the paper's) or 3 (spheres)."""
        return self._scene.dimension

    @property
    def derived(self):
        """k, m, rho_g, nominal rho, lambda, beta, t_c, dt and N, as a dict (SI)."""
        return self._scene.derived

    @property
    def planned_steps(self):
        return self._scene.planned_steps

    def __repr__(self):
        return f"Scene({self.name!r}, {self.derived['grains']} grains)"


class Bed:
    """A settled bed: ``state`` holds the grains as NumPy arrays (x, y, vx, vy, radius [m,
    m/s], in 3D z and vz too; ``position`` and ``velocity`` the same as N x 2 or N x 3
    arrays), the intruder and the bed's measures (H, phi, rho, h, settle time, contacts)."""

    def __init__(self, bed):
        self._bed = bed

    @property
    def state(self):
        return self._bed.state

    def __len__(self):
        return self._bed.grains

    def __repr__(self):
        m = self.state["measures"]
        return f"Bed({len(self)} grains, H = {m['surface_height']:.4g} m, phi = {m['surface_fraction']:.4f})"


def _progress_bar(total, description):
    try:
        from tqdm.auto import tqdm
    except ImportError:
        return None
    return tqdm(total=total, desc=description, unit="%")


def prepare(scene, *, bed_file=None, threads=0, progress=None):
    """Pour and settle the scene's bed (or read it from ``bed_file`` when that file holds
    this scene's bed; a new bed is written there). ``progress(simulated_time, fraction)``
    is called as it settles. Preparing into ``bed_file``, Ctrl-C stops with a checkpoint
    beside it (``bed_file + ".part"``) and raises KeyboardInterrupt; the same call
    continues from it."""
    if bed_file is not None and os.path.isdir(bed_file):
        raise ValueError(f"bed_file: {bed_file} is a directory, not a bed file")
    return Bed(_d.prepare(scene._scene, None if bed_file is None else os.fspath(bed_file), int(threads), progress))


def run(scene, bed, out_dir, *, threads=0, resume=False, progress=True, stop_after=None):
    """Run the scene from its bed into ``out_dir`` (forces.csv, summary.json, ... as
    ``addedmass dem run`` writes them) and return ``read_run(out_dir)``.

    The engine runs with the GIL released. ``progress`` is True (a tqdm bar where tqdm is
    installed), False, or a callable ``f(steps, fraction_of_travel)``. Ctrl-C stops the run
    with a checkpoint and raises KeyboardInterrupt; ``resume=True`` continues it."""
    from .records import read_run

    out_dir = os.fspath(out_dir)
    if os.path.exists(out_dir) and not os.path.isdir(out_dir):
        raise ValueError(f"out_dir: {out_dir} is a file, not a directory")
    bar, callback = None, None
    if callable(progress):
        callback = progress
    elif progress:
        bar = _progress_bar(100, scene.name)
        if bar is not None:
            def callback(steps, fraction):
                bar.n = round(100 * min(max(fraction, 0.0), 1.0), 1)
                bar.refresh()
    try:
        result = _d.run(scene._scene, bed._bed, out_dir, int(threads), bool(resume), stop_after, callback)
    finally:
        if bar is not None:
            bar.close()
    if not result["completed"]:
        if stop_after is not None:
            return result
        raise KeyboardInterrupt(f"the run stopped with a checkpoint in {out_dir}; run(..., resume=True) continues it")
    return read_run(out_dir)


def scene_keys():
    """scenes/README.md's key table (Markdown): every key, its default and meaning."""
    return _d.scene_keys_markdown()
