import json
import os
import subprocess

import pytest

SOURCE = os.environ.get("ADDEDMASS_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))


@pytest.fixture
def source():
    return SOURCE


@pytest.fixture
def cli():
    """The command line's JSON for the same question, to hold the package to it."""
    from addedmass import _executable

    def run(*args):
        done = subprocess.run([_executable(), *args], capture_output=True, text=True, check=True)
        return json.loads(done.stdout)

    return run


def committed_run(label):
    """A committed run of the paper preset by its sweep/label (figures/runs/paper/labels.csv)."""
    root = os.path.join(SOURCE, "figures", "runs", "paper")
    with open(os.path.join(root, "labels.csv")) as f:
        for line in f:
            if line.startswith(label + ","):
                return os.path.join(root, line.strip().split(",")[1])
    raise KeyError(label)
