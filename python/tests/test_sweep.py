"""cohort.sweep: the same rows and totals as `cohort sweep` for the same scenario, seeds and grid;
numpy columns; bad grids raise ScenarioError naming --grid; and on a Dask LocalCluster of two
worker processes the same results as locally."""

import csv
import json
import math
import os

import numpy as np
import pytest

import cohort

GRID = {"controller.k_f": [1, 2], "network.drop": "0:0.2:0.2"}
SETS = {"duration": 6}


def _strip_wall(rows, header):
    k = header.index("wall_time_s")
    return [r[:k] + r[k + 1:] for r in rows]


def test_sweep_matches_the_cli(cli, out_dir):
    import subprocess

    local = cohort.sweep("formation_hexagon", seeds=3, grid=GRID, overrides=SETS, jobs=2)
    assert len(local) == 12
    cmd = [str(cli), "sweep", "formation_hexagon", "--seeds", "3", "--jobs", "2",
           "--grid", "controller.k_f=1,2", "--grid", "network.drop=0:0.2:0.2",
           "--set", "duration=6", "--out", str(out_dir / "cli")]
    subprocess.run(cmd, check=True, capture_output=True)
    with open(out_dir / "cli" / "sweep.csv", newline="") as f:
        cli_rows = list(csv.reader(f))
    written = local.write(out_dir / "py")
    with open(written[0], newline="") as f:
        py_rows = list(csv.reader(f))
    assert py_rows[0] == cli_rows[0]
    assert _strip_wall(py_rows, py_rows[0]) == _strip_wall(cli_rows, cli_rows[0])
    with open(out_dir / "cli" / "totals.json") as f:
        assert json.load(f) == local.totals

    # numpy columns: the grid values and the summary numbers, one entry per run.
    c = local.columns
    assert c["seed"].dtype == np.float64 and list(c["seed"][:3]) == [1, 2, 3]
    assert list(c["controller.k_f"]) == [1] * 6 + [2] * 6
    assert list(c["network.drop"][:3]) == [0, 0, 0] and c["network.drop"][3] == 0.2
    assert c["expect.passed"].dtype == bool
    errors = c["formation.final_error"]
    assert errors.shape == (12,) and np.all(np.isfinite(errors))
    # The totals' statistics are those of the columns.
    first = local.totals["points"][0]
    mine = errors[:3]
    assert first["metrics"]["formation.final_error"]["max"] == mine.max()
    assert math.isclose(first["metrics"]["formation.final_error"]["median"], np.median(mine))
    assert first["successes"] == int(np.sum(c["expect.passed"][:3]))


def test_bad_grid_raises_before_running():
    with pytest.raises(cohort.ScenarioError) as e:
        cohort.sweep("formation_hexagon", seeds=1, grid={"controller.k_f": [1, "fast"]})
    assert e.value.file == "--grid controller.k_f=fast"
    with pytest.raises(cohort.ScenarioError, match="STOP must be >= START"):
        cohort.sweep("formation_hexagon", seeds=1, grid={"network.drop": "0.5:0:0.1"})
    with pytest.raises(cohort.ScenarioError, match="--seeds"):
        cohort.sweep("formation_hexagon", seeds=1, grid={"seed": [1, 2]})
    with pytest.raises(ValueError, match="at least 1"):
        cohort.sweep("formation_hexagon", seeds=0)


def test_dask_cluster_gives_the_local_results():
    distributed = pytest.importorskip("distributed")
    local = cohort.sweep("formation_hexagon", seeds=2, grid={"controller.k_f": [1, 3]},
                         overrides=SETS, jobs=1)
    # Two worker processes: each imports cohort from PYTHONPATH, as a real cluster's workers
    # import it from where it is installed.
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        remote = cohort.sweep("formation_hexagon", seeds=2, grid={"controller.k_f": [1, 3]},
                              overrides=SETS, client=client)
        pids = client.run(os.getpid)
    assert len(pids) == 2 and os.getpid() not in pids.values()
    assert remote.totals == local.totals
    for a, b in zip(remote.summaries, local.summaries):
        a.pop("wall_time_s")
        b.pop("wall_time_s")
        assert a == b
    assert len(remote) == 4
