"""Shared by the Python tests: where the CLI, the C++ reference program and scratch folders are.

Under ctest the environment says (python/tests/CMakeLists.txt); run by hand from the source tree,
the defaults point into build/:  PYTHONPATH=build/python /usr/bin/python3 -m pytest python/tests
"""

import csv
import json
import os
import pathlib
import subprocess

import numpy as np
import pytest

SOURCE_DIR = pathlib.Path(os.environ.get("COHORT_SOURCE_DIR", pathlib.Path(__file__).parents[2]))
BUILD_DIR = SOURCE_DIR / "build"


@pytest.fixture(scope="session")
def cli():
    path = pathlib.Path(os.environ.get("COHORT_CLI", BUILD_DIR / "bin" / "cohort"))
    assert path.is_file(), f"no cohort CLI at {path}: build first"
    return path


@pytest.fixture(scope="session")
def reference():
    path = pathlib.Path(os.environ.get("COHORT_REFERENCE", BUILD_DIR / "bin" / "cohort_py_reference"))
    assert path.is_file(), f"no reference program at {path}: build first"

    def evaluate(cases):
        done = subprocess.run([str(path)], input=json.dumps(cases), capture_output=True, text=True,
                              check=True)
        return json.loads(done.stdout)

    return evaluate


@pytest.fixture
def out_dir(request, tmp_path):
    base = os.environ.get("COHORT_TEST_OUT")
    if not base:
        return tmp_path
    path = pathlib.Path(base) / request.node.name.replace("[", "-").replace("]", "")
    path.mkdir(parents=True, exist_ok=True)
    return path


@pytest.fixture
def run_cli(cli, out_dir):
    """Runs `cohort run NAME --out DIR [--set ...]` and returns the folder."""

    def run(name, sets=(), folder="cli"):
        out = out_dir / folder
        cmd = [str(cli), "run", name, "--out", str(out), "--quiet"]
        for s in sets:
            cmd += ["--set", s]
        subprocess.run(cmd, check=True)
        return out

    return run


def read_trajectory(path):
    """trajectory.csv as {t: (K,), positions/velocities: (K, N, 3), yaw: (K, N) (NaN for an
    empty cell), ids, roles, kinds}."""
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    times = sorted({float(r["t"]) for r in rows})
    n = len(rows) // len(times)
    ids = [r["id"] for r in rows[:n]]
    values = np.array([[float(r[k]) for k in ("x", "y", "z", "vx", "vy", "vz")] for r in rows])
    values = values.reshape(len(times), n, 6)
    return {
        "t": np.array([float(r["t"]) for r in rows[::n]]),
        "positions": values[:, :, :3],
        "velocities": values[:, :, 3:],
        "yaw": np.array([float(r["yaw"]) if r["yaw"] else np.nan for r in rows]).reshape(len(times), n),
        "ids": ids,
        "roles": [r["role"] for r in rows[:n]],
        "kinds": [r["kind"] for r in rows[:n]],
        "row_ids": [r["id"] for r in rows],
    }


def read_metrics(path):
    """metrics.csv as {column: (rows,) float64}, NaN for empty cells."""
    with open(path, newline="") as f:
        reader = csv.reader(f)
        header = next(reader)
        rows = [[float(v) if v else np.nan for v in row] for row in reader]
    data = np.array(rows)
    return {name: data[:, k] for k, name in enumerate(header)}


def same_bits(a, b):
    """Equal arrays, to the last bit (NaN equal to NaN, 0 equal to -0 as the CSV writes it)."""
    a = np.asarray(a, dtype=np.float64)
    b = np.asarray(b, dtype=np.float64)
    return a.shape == b.shape and bool(np.all((a == b) | (np.isnan(a) & np.isnan(b))))
