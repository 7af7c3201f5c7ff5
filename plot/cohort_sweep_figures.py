#!/usr/bin/python3
"""Figures of a finished parameter study (`cohort sweep`), docs/sweeps.md.

    cohort_sweep_figures.py SWEEP_DIR [--out DIR] [--format png|pdf|svg ...]

reads sweep.csv (one row per run) and totals.json (the statistics per grid point) and writes
into SWEEP_DIR (or --out), as PNG (300 dpi) and PDF:

    success_rate   the success rate against each grid axis with its Wilson 95 % interval,
                   one line per combination of the other axes' values
    distributions  per main metric (final formation error, settling time, final containment
                   error, minimum margins), its values per grid point: box (quartiles), whiskers
                   (5th-95th percentile) and every run as a dot

and worst_seeds.txt: per grid point and metric, the seed at the worst end with the command that
reruns it (`cohort run NAME --set seed=K --set KEY=VALUE ...`); the same lines go to stdout.
Exit codes: 0 done, 2 a folder that is not a finished sweep or a missing library.

As a module: make_sweep_figures(sweep_dir, out_dir=None) -> paths written; load_sweep() and
sweep_figure_data() give what is plotted (the tests compare it with sweep.csv), and
build_sweep_figures() the matplotlib figures (each plotted series carries a gid).
"""

import argparse
import csv
import json
import os
import shlex
import sys

try:
    import numpy as np
    import matplotlib

    if "matplotlib.pyplot" not in sys.modules:  # an importer's pyplot keeps its backend
        matplotlib.use("Agg")
    from matplotlib.figure import Figure
    from matplotlib.patches import Rectangle

    _IMPORT_ERROR = None
except ImportError as error:  # reported by make_sweep_figures / main with the fix
    _IMPORT_ERROR = error

__all__ = ["make_sweep_figures", "build_sweep_figures", "sweep_figure_data", "load_sweep",
           "worst_seed_lines", "BadSweepFolder", "MissingDependency", "MAIN_METRICS"]

COLUMN_WIDTH = 3.5  # in, as the run figures
DPI = 300
MAX_LINES = 8  # success-rate lines per axis panel (combinations of the other axes)

# The metrics shown and listed, with their axis labels; those a sweep has no values of are left
# out (a scenario without followers has no containment error).
MAIN_METRICS = [
    ("formation.final_error", "final formation error (m)"),
    ("formation.settling_time", "settling time (s)"),
    ("containment.final_error", "final containment error (m)"),
    ("safety.min_agent_margin", "min agent margin (6) (m)"),
    ("safety.min_obstacle_margin", "min obstacle margin (5) (m)"),
]

STYLE = {
    "font.size": 7,
    "axes.titlesize": 7.5,
    "axes.labelsize": 7,
    "xtick.labelsize": 6.5,
    "ytick.labelsize": 6.5,
    "legend.fontsize": 6,
    "legend.frameon": False,
    "lines.linewidth": 0.9,
    "axes.grid": True,
    "grid.linewidth": 0.3,
    "grid.alpha": 0.5,
    "pdf.fonttype": 42,
    "savefig.dpi": DPI,
}


class BadSweepFolder(Exception):
    """The folder is not a finished sweep's (sweep.csv or totals.json missing or unreadable)."""


class MissingDependency(Exception):
    """numpy or matplotlib cannot be imported."""


def _require_libraries():
    if _IMPORT_ERROR is not None:
        raise MissingDependency(
            f"{_IMPORT_ERROR}: the figures need numpy and matplotlib "
            "(Debian/Ubuntu: sudo apt-get install python3-matplotlib python3-numpy)")


class Sweep:
    """A sweep folder: rows (dicts of strings, as sweep.csv has them), totals (totals.json)."""

    def __init__(self, sweep_dir):
        self.dir = os.path.abspath(sweep_dir)
        for name in ("sweep.csv", "totals.json"):
            if not os.path.isfile(os.path.join(self.dir, name)):
                raise BadSweepFolder(f"{sweep_dir} is not a finished sweep folder: no {name} "
                                     "(make one with: cohort sweep SCENARIO --out DIR)")
        try:
            with open(os.path.join(self.dir, "sweep.csv"), newline="") as f:
                self.rows = list(csv.DictReader(f))
            with open(os.path.join(self.dir, "totals.json")) as f:
                self.totals = json.load(f)
            self.scenario = self.totals["scenario"]
            self.axes = list(self.totals.get("grid", {}).keys())
            self.points = self.totals["points"]
        except (OSError, ValueError, KeyError) as error:
            raise BadSweepFolder(f"{sweep_dir}: cannot read the sweep: {error}") from None

    def point_rows(self, point):
        """The rows of one grid point (its values compared as the CSV writes them)."""
        want = {k: _cell(v) for k, v in point["grid"].items()}
        return [r for r in self.rows if all(r[k] == v for k, v in want.items())]


def load_sweep(sweep_dir):
    return Sweep(sweep_dir)


def _cell(value):
    """A totals.json grid value as sweep.csv writes it."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (int, float)):
        return json.dumps(value)
    return str(value)


def _label(grid, keys=None):
    keys = list(grid) if keys is None else keys
    return ", ".join(f"{k.split('.')[-1]}={_cell(grid[k])}" for k in keys) or "all runs"


def _numbers(cells):
    """Numbers of the non-empty cells (an empty cell: no value, e.g. never settled)."""
    return np.array([float(c) for c in cells if c != ""], dtype=float)


def sweep_figure_data(sweep):
    """What the figures plot, as plain arrays:
    {"success": {axis: [(label, x values, rate, low, high)]},
     "distributions": {metric: [(point label, values)]},
     "missing": {metric: [runs without a value, per point]}}"""
    _require_libraries()
    success = {}
    axes = sweep.axes or [None]
    for axis in axes:
        others = [k for k in sweep.axes if k != axis]
        lines = {}
        for p in sweep.points:
            label = _label(p["grid"], others) if others else ("all runs" if axis is None else axis)
            lines.setdefault(label, []).append(p)
        series = []
        for label, points in list(lines.items())[:MAX_LINES]:
            x = [p["grid"][axis] for p in points] if axis is not None else [0]
            series.append((label, np.array(x, dtype=object),
                           np.array([p["success_rate"] for p in points], dtype=float),
                           np.array([p["success_interval"][0] for p in points], dtype=float),
                           np.array([p["success_interval"][1] for p in points], dtype=float)))
        success[axis if axis is not None else ""] = series
    distributions = {}
    missing = {}  # per metric and point: runs without a value (e.g. never settled)
    for metric, _ in MAIN_METRICS:
        if not sweep.rows or metric not in sweep.rows[0]:
            continue
        per_point = [(_label(p["grid"]), _numbers(r[metric] for r in sweep.point_rows(p)),
                      len(sweep.point_rows(p))) for p in sweep.points]
        if any(len(v) for _, v, _ in per_point):
            distributions[metric] = [(label, v) for label, v, _ in per_point]
            missing[metric] = [n - len(v) for _, v, n in per_point]
    return {"success": success, "distributions": distributions, "missing": missing}


def worst_seed_lines(sweep):
    """Per grid point and main metric with differing values: its worst seed and the command
    that reruns it."""
    lines = []
    for p in sweep.points:
        sets = "".join(f" --set {shlex.quote(k + '=' + _cell(v))}" for k, v in p["grid"].items())
        for metric, _ in MAIN_METRICS:
            worst = p.get("metrics", {}).get(metric, {}).get("worst")
            if not worst:
                continue
            lines.append(f"{_label(p['grid'])}: {metric} {worst['is']} {worst['value']:.4g} "
                         f"at seed {worst['seed']}: cohort run {sweep.scenario} "
                         f"--set seed={worst['seed']}{sets}")
    return lines


def _x_positions(values):
    """Numeric axis values as themselves; anything else as 0, 1, 2 ... with the text as tick."""
    try:
        return np.array([float(v) for v in values]), None
    except (TypeError, ValueError):
        return np.arange(len(values), dtype=float), [str(v) for v in values]


def figure_success(sweep, data):
    axes_names = list(data["success"])
    fig = Figure(figsize=(COLUMN_WIDTH, 1.8 * len(axes_names) + 0.5), layout="constrained")
    n = sweep.totals.get("seeds", "?")
    fig.suptitle(f"{sweep.scenario}: success rate, Wilson 95 % interval, {n} seeds a point",
                 fontsize=7)
    for k, axis in enumerate(axes_names):
        ax = fig.add_subplot(len(axes_names), 1, k + 1)
        series = data["success"][axis]
        for j, (label, x, rate, low, high) in enumerate(series):
            pos, ticks = _x_positions(list(x))
            # Lines that coincide (equal rates) are set slightly apart so each stays visible.
            span = (pos.max() - pos.min()) if len(pos) > 1 and ticks is None else 1.0
            shift = (j - (len(series) - 1) / 2) * 0.015 * span
            line = ax.errorbar(pos + shift, rate, yerr=[rate - low, high - rate], marker="o",
                               markersize=3, capsize=2, label=label if label != axis else None)
            line.lines[0].set_gid(f"success:{axis}:{label}")
            if ticks is not None:
                ax.set_xticks(pos, ticks)
                ax.set_xlim(-0.5, len(pos) - 0.5)
        ax.set_ylim(-0.03, 1.03)
        ax.set_xlabel(axis if axis else "")
        ax.set_ylabel("success rate")
        if axis == "":
            ax.set_xticks([0], ["all runs"])
        if len(sweep.axes) > 1:
            ax.legend(loc="best")
    return fig


def figure_distributions(sweep, data):
    metrics = list(data["distributions"])
    if not metrics:
        return None
    labels = dict(MAIN_METRICS)
    fig = Figure(figsize=(COLUMN_WIDTH * 2, 1.8 * len(metrics) + 0.5), layout="constrained")
    first = None
    for k, metric in enumerate(metrics):
        ax = fig.add_subplot(len(metrics), 1, k + 1, sharex=first)
        first = first or ax
        per_point = data["distributions"][metric]
        for j, (label, values) in enumerate(per_point):
            if data["missing"][metric][j]:
                # Runs without a value are not in the box: say how many (never settled, ...).
                what = "never settled" if metric == "formation.settling_time" else "without a value"
                ax.text(j, 0.04, f"{data['missing'][metric][j]} {what}",
                        transform=ax.get_xaxis_transform(), ha="center", fontsize=5.5,
                        color="0.35")
            if len(values) == 0:
                continue
            q1, med, q3 = np.percentile(values, [25, 50, 75])
            p5, p95 = np.percentile(values, [5, 95])
            ax.add_patch(Rectangle((j - 0.3, q1), 0.6, q3 - q1, fill=False,
                                                      linewidth=0.8))
            ax.plot([j - 0.3, j + 0.3], [med, med], color="C1", gid=f"median:{metric}:{label}")
            ax.plot([j, j], [p5, q1], color="0.3", linewidth=0.6)
            ax.plot([j, j], [q3, p95], color="0.3", linewidth=0.6)
            jitter = (np.arange(len(values)) % 7 - 3) * 0.03
            ax.plot(j + jitter, values, linestyle="none", marker=".", markersize=2.5, alpha=0.6,
                    color="C0", gid=f"values:{metric}:{label}")
        ax.set_xlim(-0.6, len(per_point) - 0.4)
        if k + 1 < len(metrics):
            ax.tick_params(labelbottom=False)
        else:
            ax.set_xticks(range(len(per_point)), [label for label, _ in per_point],
                          rotation=20 if len(per_point) > 4 else 0,
                          ha="right" if len(per_point) > 4 else "center")
        ax.set_ylabel(labels[metric])
    fig.suptitle(f"{sweep.scenario}: per grid point (box 25-75 %, whiskers 5-95 %, a dot a run)",
                 fontsize=7.5)
    return fig


def build_sweep_figures(sweep):
    _require_libraries()
    data = sweep_figure_data(sweep)
    figures = {}
    with matplotlib.rc_context(STYLE):
        figures["success_rate"] = figure_success(sweep, data)
        distributions = figure_distributions(sweep, data)
        if distributions is not None:
            figures["distributions"] = distributions
    return figures


def make_sweep_figures(sweep_dir, out_dir=None, formats=("png", "pdf")):
    """Writes the sweep's figures and worst_seeds.txt; returns the paths written. Raises
    BadSweepFolder or MissingDependency."""
    _require_libraries()
    sweep = Sweep(sweep_dir)
    out_dir = sweep.dir if out_dir is None else os.path.abspath(out_dir)
    os.makedirs(out_dir, exist_ok=True)
    written = []
    with matplotlib.rc_context(STYLE):
        for name, fig in build_sweep_figures(sweep).items():
            for fmt in formats:
                path = os.path.join(out_dir, f"{name}.{fmt}")
                metadata = {"png": {"Software": None},
                            "pdf": {"Creator": None, "Producer": None, "CreationDate": None},
                            "svg": {"Creator": None, "Date": None}}[fmt]
                fig.savefig(path, format=fmt, dpi=DPI, metadata=metadata)
                written.append(path)
    path = os.path.join(out_dir, "worst_seeds.txt")
    with open(path, "w") as f:
        for line in worst_seed_lines(sweep):
            f.write(line + "\n")
    written.append(path)
    return written


def main(argv=None):
    parser = argparse.ArgumentParser(
        prog="cohort_sweep_figures.py",
        description="Figures of a finished cohort sweep (PNG and PDF, into the sweep folder).")
    parser.add_argument("sweep_dir", help="a folder `cohort sweep` wrote")
    parser.add_argument("--out", help="write the figures here instead of the sweep folder")
    parser.add_argument("--format", action="append", choices=["png", "pdf", "svg"],
                        help="file formats (default png and pdf; repeat for more)")
    args = parser.parse_args(argv)
    try:
        written = make_sweep_figures(args.sweep_dir, args.out,
                                     formats=tuple(args.format or ("png", "pdf")))
        lines = worst_seed_lines(Sweep(args.sweep_dir))
    except (BadSweepFolder, MissingDependency) as error:
        print(f"error: {error}", file=sys.stderr)
        return 2
    if lines:
        print("worst seeds (rerun with the command after the colon):")
        for line in lines:
            print("  " + line)
    for path in written:
        print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
