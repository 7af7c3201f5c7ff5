"""Reading a run folder's trajectory and metrics, whichever format `cohort run --format` wrote.

trajectory(run) and metrics(run) take a run folder (trajectory.csv and metrics.csv, or run.h5)
or a Simulation, and return the same dicts as Simulation.trajectory() and Simulation.metrics():
the same keys, shapes and dtypes, NaN where the CSV has an empty cell. run.h5 is read with h5py
(Debian: python3-h5py); CSV needs only numpy.
"""

import math
import os

import numpy as np

_INTEGER_METRICS = ("followers_inside", "apf_clamped", "filter_active")


def _h5py():
    try:
        import h5py
    except ImportError as e:
        raise ImportError("reading run.h5 needs h5py (Debian: python3-h5py; pip: h5py)") from e
    return h5py


def _folder(run):
    from ._cohort import Simulation

    if isinstance(run, Simulation):
        return None
    path = os.fspath(run)
    if not os.path.isdir(path):
        raise FileNotFoundError(f"{path}: no such run folder")
    return path


def _source(path, csv_name):
    """'h5' or 'csv': run.h5 when the folder has it, else the CSV file."""
    if os.path.isfile(os.path.join(path, "run.h5")):
        return "h5"
    if os.path.isfile(os.path.join(path, csv_name)):
        return "csv"
    raise FileNotFoundError(
        f"{path} is not a run folder: neither run.h5 nor {csv_name} (make one with: "
        "cohort run SCENARIO --out DIR)")


def _strings(dataset):
    return [v.decode() if isinstance(v, bytes) else str(v) for v in dataset[()]]


def trajectory(run):
    """The trajectory of a run folder (or Simulation.trajectory() of a Simulation):
    {"t": (K,), "positions": (K, N, 3), "velocities": (K, N, 3), "yaw": (K, N) float64,
    "ids", "roles", "kinds": lists of N str}; yaw is NaN where the agent is not a unicycle."""
    path = _folder(run)
    if path is None:
        return run.trajectory()
    if _source(path, "trajectory.csv") == "h5":
        with _h5py().File(os.path.join(path, "run.h5"), "r") as f:
            g = f["trajectory"]
            return {
                "t": g["t"][()],
                "positions": np.stack([g[c][()] for c in ("x", "y", "z")], axis=-1),
                "velocities": np.stack([g[c][()] for c in ("vx", "vy", "vz")], axis=-1),
                "yaw": g["yaw"][()],
                "ids": _strings(f["agents/id"]),
                "roles": _strings(f["agents/role"]),
                "kinds": _strings(f["agents/kind"]),
            }
    file = os.path.join(path, "trajectory.csv")
    with open(file) as f:
        header = f.readline().strip().split(",")
    col = {name: k for k, name in enumerate(header)}
    labels = np.loadtxt(file, delimiter=",", skiprows=1, dtype=str, ndmin=2, comments=None,
                        usecols=(col["id"], col["role"], col["kind"]))
    names = ["t", "x", "y", "z", "vx", "vy", "vz", "yaw"]
    num = np.loadtxt(file, delimiter=",", skiprows=1, dtype=float, ndmin=2,
                     usecols=[col[c] for c in names],
                     converters=lambda c: float(c) if c else math.nan)
    if num.shape[0] == 0:
        raise ValueError(f"{file} has no rows")
    n = int(np.count_nonzero(num[:, 0] == num[0, 0]))
    k = num.shape[0] // n
    if k * n != num.shape[0]:
        raise ValueError(f"{file} has a partial sample")
    return {
        "t": num[::n, 0].copy(),
        "positions": num[:, 1:4].reshape(k, n, 3),
        "velocities": num[:, 4:7].reshape(k, n, 3),
        "yaw": num[:, 7].reshape(k, n),
        "ids": [str(s) for s in labels[:n, 0]],
        "roles": [str(s) for s in labels[:n, 1]],
        "kinds": [str(s) for s in labels[:n, 2]],
    }


def metrics(run):
    """The metrics of a run folder (or Simulation.metrics() of a Simulation): metrics.csv's
    columns as 1-D arrays, float64 with NaN for empty cells, the counts (followers_inside,
    apf_clamped, filter_active) int64."""
    path = _folder(run)
    if path is None:
        return run.metrics()
    if _source(path, "metrics.csv") == "h5":
        with _h5py().File(os.path.join(path, "run.h5"), "r") as f:
            g = f["metrics"]
            # In the file's column order (creation order; h5py lists names sorted).
            order = [k for k in _metrics_columns() if k in g] + \
                [k for k in g if k not in _metrics_columns()]
            return {k: g[k][()] for k in order}
    file = os.path.join(path, "metrics.csv")
    with open(file) as f:
        header = f.readline().strip().split(",")
    num = np.loadtxt(file, delimiter=",", skiprows=1, dtype=float, ndmin=2,
                     converters=lambda c: float(c) if c else math.nan)
    out = {}
    for k, name in enumerate(header):
        column = num[:, k] if num.size else np.zeros(0)
        out[name] = column.astype(np.int64) if name in _INTEGER_METRICS else column
    return out


def _metrics_columns():
    return ("t", "formation_error", "containment_error", "min_obstacle_margin",
            "min_agent_margin", "xi_norm", "zeta_norm", "followers_inside", "apf_clamped",
            "scale", "filter_active")
