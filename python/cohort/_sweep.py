"""cohort.sweep: a parameter study from Python, locally or on a Dask cluster (docs/sweeps.md).

The runs are the library's (cohort._cohort._sweep_run makes each exactly as `cohort sweep`
does), and so are the rows and the statistics (_sweep_tables: io/sweep.hpp), so a study here
gives the CLI's numbers; this file only decides where the runs happen.
"""

import concurrent.futures
import json
import os

import numpy as np

from . import _cohort

__all__ = ["sweep", "SweepResult"]


def _text(value):
    """A grid or override value as `--set` spells it: str as it is, anything else as JSON."""
    if isinstance(value, str):
        return value
    if hasattr(value, "tolist"):
        value = value.tolist()
    return json.dumps(value)


def _axes(grid):
    """[(key, [value texts])] from {key: [values] | "V1,V2,..." | "START:STOP:STEP"}."""
    axes = []
    for key, values in (grid or {}).items():
        if not isinstance(key, str):
            raise TypeError("grid keys must be str (dotted paths, as --set takes)")
        if isinstance(values, str):
            axes.append(_cohort._parse_grid_axis(f"{key}={values}"))
            continue
        texts = [_text(v) for v in (values.tolist() if hasattr(values, "tolist") else values)]
        if not texts:
            raise ValueError(f"grid {key!r}: no values")
        # The list goes through the library's parser too, so the same keys are refused.
        parsed_key, _ = _cohort._parse_grid_axis(f"{key}={texts[0]}")
        axes.append((parsed_key, texts))
    return axes


def _sets(overrides):
    if overrides is None:
        return []
    if isinstance(overrides, dict):
        return [f"{k}={_text(v)}" for k, v in overrides.items()]
    if isinstance(overrides, str):
        raise TypeError('overrides must be a dict or a list of "KEY=VALUE" strings')
    return list(overrides)


def _run_task(task):
    """One run on whichever process gets it (a thread here or a Dask worker): only the module
    cohort has to be importable there. Returns (summary JSON text or "", error text)."""
    scenario, text, sets = task
    return _cohort._sweep_run(scenario, text, sets)


class SweepResult:
    """A finished study.

    columns   {column: (runs,) array}, the columns of sweep.csv in its order: float64 for
              numbers (NaN where the cell is empty), bool for true/false, else object (str/None)
    rows      the same as a list of lists (one per run: grid point major, then seed)
    totals    the dict totals.json holds (statistics per grid point under "points")
    summaries the summary dict of each run (None where it has an error), in row order
    """

    def __init__(self, tables, summaries):
        self.rows = tables["rows"]
        self.totals = tables["totals"]
        self.summaries = summaries
        self._csv = tables["csv"]
        self._totals_json = tables["totals_json"]
        self.columns = {}
        for k, name in enumerate(tables["columns"]):
            cells = [r[k] for r in self.rows]
            present = [c for c in cells if c is not None]
            if present and all(isinstance(c, bool) for c in present) and len(present) == len(cells):
                self.columns[name] = np.array(cells, dtype=bool)
            elif present and all(isinstance(c, (int, float)) and not isinstance(c, bool)
                                 for c in present):
                self.columns[name] = np.array([np.nan if c is None else c for c in cells],
                                              dtype=np.float64)
            else:
                self.columns[name] = np.array(cells, dtype=object)

    def __len__(self):
        return len(self.rows)

    def write(self, out_dir):
        """Writes sweep.csv and totals.json (what `cohort sweep --out` writes, but for the wall
        times) into out_dir, which must be new, empty or a sweep folder; returns the paths.
        `cohort plot out_dir` then draws the study."""
        out_dir = os.fspath(out_dir)
        if os.path.isdir(out_dir):
            names = set(os.listdir(out_dir))
            if names and not {"sweep.csv", "totals.json"} <= names:
                raise FileExistsError(f"{out_dir} holds files that are not a sweep's; "
                                      "write into a new or empty folder")
        os.makedirs(out_dir, exist_ok=True)
        paths = [os.path.join(out_dir, "sweep.csv"), os.path.join(out_dir, "totals.json")]
        for path, text in zip(paths, (self._csv, self._totals_json)):
            with open(path, "w") as f:
                f.write(text)
        return paths

    def __repr__(self):
        return (f"<cohort.SweepResult {self.totals['scenario']}: {len(self.rows)} runs, "
                f"{len(self.totals['points'])} grid points>")


def sweep(scenario, seeds=10, grid=None, first_seed=1, overrides=None, jobs=0, client=None):
    """Runs `scenario` at every point of `grid` for seeds first_seed ... first_seed + seeds - 1.

    scenario    a built-in name or a YAML path (as `cohort sweep`), or a cohort.Scenario (swept
                as its resolved YAML)
    grid        {dotted key: values}: a list, or a string "V1,V2,..." or "START:STOP:STEP" as
                `--grid` takes; the Cartesian product, the last key varying fastest
    overrides   as Scenario.load's: applied to every run before the grid values
    jobs        runs at once on this machine (0 = every core); ignored with a client
    client      a dask.distributed.Client: the runs go to its workers (which must be able to
                import cohort); the results are the same as the local ones

    A bad key or value raises ScenarioError naming `--grid KEY=VALUE` before anything runs.
    Returns a SweepResult.
    """
    if isinstance(seeds, bool) or not isinstance(seeds, (int, np.integer)) or seeds < 1:
        raise ValueError(f"seeds must be a whole number, at least 1 (got {seeds!r})")
    if first_seed < 0:
        raise ValueError(f"first_seed must be >= 0 (got {first_seed!r})")
    if isinstance(scenario, _cohort.Scenario):
        name, text, source = scenario.name, scenario.resolved_yaml(), scenario.source
    else:
        path = os.fspath(scenario)
        name_probe = _cohort.Scenario.load(path)  # raises ScenarioError as the CLI would
        name = name_probe.name
        if path in _cohort.builtin_scenarios():  # a built-in name wins, as in the CLI
            text, source = "", path
        else:
            # The text travels with each task, so a worker on another machine needs no file.
            with open(path) as f:
                text, source = f.read(), path
    axes = _axes(grid)
    keys = [k for k, _ in axes]
    if len(set(keys)) != len(keys):
        raise ValueError("a grid key appears twice")
    base = _sets(overrides)

    # Every grid point (last axis fastest) is loaded once, so a bad value fails before any run.
    points = [[]]
    for key, values in axes:
        points = [p + [(key, v)] for p in points for v in values]
    tasks, labels = [], []
    for point in points:
        sets = base + [f"{k}={v}" for k, v in point]
        _cohort._sweep_check(source, text, sets, axes)
        for k in range(int(seeds)):
            seed = int(first_seed) + k
            tasks.append((source, text, sets + [f"seed={seed}"]))
            labels.append(([v for _, v in point], seed))

    if client is not None:
        futures = client.map(_run_task, tasks, pure=False)
        results = client.gather(futures)
    else:
        workers = jobs if jobs > 0 else (os.cpu_count() or 1)
        with concurrent.futures.ThreadPoolExecutor(max_workers=workers) as pool:
            results = list(pool.map(_run_task, tasks))  # in task order, whatever finishes first

    runs = [(values, seed, summary, error)
            for (values, seed), (summary, error) in zip(labels, results)]
    tables = _cohort._sweep_tables(name, axes, int(first_seed), int(seeds), runs)
    summaries = [json.loads(s) if s else None for s, _ in results]
    return SweepResult(tables, summaries)
