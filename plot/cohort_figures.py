#!/usr/bin/python3
"""Figures of a finished cohort run, in the style of the report's.

    cohort_figures.py RUN_DIR [--out DIR] [--times T,T,...] [--links | --no-links]

reads the run folder `cohort run` wrote (summary.json, metrics.csv, trajectory.csv and the
figure data: scene.json, agent_metrics.csv, obstacles.csv, links.csv) and writes into it (or
--out) each figure as PNG (300 dpi) and PDF:

    trajectories     x-y paths, the formation at the snapshot times, obstacles to scale
    snapshots        one panel per snapshot time: the scene then, with links and hulls
    trajectories_3d  the same in 3D (only when some agent leaves the ground plane)
    graph            the communication graph at t = 0 and the links that came up later
    errors           formation error per agent and group norm; containment error per follower
    safety           the margins of (5) and (6) over time with the zero line
    scaling          the scaling factor (10)-(11) over time (only when a formation scaled)

Time axes carry the run's events: mission phases, faults and their detection. docs/figures.md
describes each figure. Exit codes: 0 done, 2 a bad run folder or a missing library.

As a module: make_figures(run_dir, out_dir=None) -> list of paths written; load_run() and
build_figures() give the data and the matplotlib figures themselves (the tests read the plotted
series back from the Line2D objects: each carries a gid naming what it shows).
"""

import argparse
import csv
import json
import math
import os
import sys
import warnings

try:
    import numpy as np
    import matplotlib
    import matplotlib.ticker

    if "matplotlib.pyplot" not in sys.modules:  # an importer's pyplot keeps its backend
        matplotlib.use("Agg")
    from matplotlib.figure import Figure
    from matplotlib.layout_engine import ConstrainedLayoutEngine
    from matplotlib.collections import LineCollection
    from matplotlib.lines import Line2D
    from matplotlib.patches import Circle, FancyArrowPatch, Polygon, Rectangle
    from matplotlib.transforms import Affine2D
    from mpl_toolkits.mplot3d.art3d import Line3DCollection, Poly3DCollection

    _IMPORT_ERROR = None
except ImportError as error:  # reported by make_figures / main with the fix
    _IMPORT_ERROR = error

__all__ = ["make_figures", "build_figures", "load_run", "snapshot_times", "BadRunFolder",
           "MissingDependency", "COLUMN_WIDTH", "PAGE_WIDTH", "DPI", "FIGURE_SIZES"]

COLUMN_WIDTH = 3.5  # in: one column of a two-column paper
PAGE_WIDTH = 7.16   # in: both columns
DPI = 300

# (width, height) in inches of the fixed-size figures (one panel less: 60 % of the height). The
# x-y figures are COLUMN_WIDTH (trajectories) or PAGE_WIDTH (snapshots) wide, and as high as the
# scene's proportions need.
FIGURE_SIZES = {
    "trajectories_3d": (COLUMN_WIDTH, 2.9),
    "errors": (COLUMN_WIDTH, 3.6),
    "safety": (COLUMN_WIDTH, 3.0),
    "scaling": (COLUMN_WIDTH, 2.0),
}

# Per role, (marker, trail) colours: the replay's (web/replay/src/scene.js ROLE_COLORS), so an
# agent looks the same in both; the kind is the marker.
ROLE_PALETTE = {
    "target": ("#d62728", "#eb9394"),
    "leader": ("#1f77b4", "#8fbbd9"),
    "follower": ("#2ca02c", "#95d095"),
}
FAILED_COLOUR = "#9a9a9a"  # the replay's too
GOAL_COLOUR = "#9467bd"
KIND_MARKERS = ["o", "^", "s", "D", "v", "P", "X", "h"]
EVENT_COLOURS = {"phase": "#555555", "fault": "#c92a2a", "detected": "#e67700", "peak": "#7048e8"}
HULL_COLOUR = "#1f77b4"
OBSTACLE_FACE = "#adb5bd"
OBSTACLE_EDGE = "#495057"

STYLE = {
    "font.size": 7,
    "axes.titlesize": 7.5,
    "axes.labelsize": 7,
    "xtick.labelsize": 6.5,
    "ytick.labelsize": 6.5,
    "legend.fontsize": 6,
    "legend.frameon": False,
    "lines.linewidth": 0.9,
    "axes.linewidth": 0.6,
    "xtick.major.width": 0.6,
    "ytick.major.width": 0.6,
    "xtick.major.size": 2.5,
    "ytick.major.size": 2.5,
    "axes.grid": True,
    "grid.linewidth": 0.3,
    "grid.alpha": 0.5,
    "pdf.fonttype": 42,  # TrueType in the PDF: text stays text
    "savefig.dpi": DPI,
}

ERROR_COLUMNS = {1: "formation_error", 2: "containment_error"}  # agent_errors tuple index
SYMLOG_LINEAR = 1e-3  # m: error axes are linear below this, logarithmic above
MAX_ID_LABELS = 40  # more agents than this: no id at each path's end
MAX_GRAPH_AGENTS = 60  # more agents than this: no graph figure
MAX_AGENT_LINES = 40  # more agents than this: their spread (median, 10-90 %, max) instead
MAX_TRAIL_POINTS = 3000  # per agent: trails are decimated to at most this many points
MAX_TRAIL_LINES = 300  # more agents than this: their paths as one collection per role and kind


def _figsize(width, height):
    """(width, height) in inches of a whole number of pixels at DPI: matplotlib truncates
    size x dpi, so each side is a hundredth of a pixel over."""
    return tuple((round(v * DPI) + 0.01) / DPI for v in (width, height))


class BadRunFolder(Exception):
    """The folder is not a finished run's (a file is missing or unreadable)."""


class MissingDependency(Exception):
    """numpy or matplotlib cannot be imported."""


def _require_libraries():
    if _IMPORT_ERROR is not None:
        raise MissingDependency(
            f"{_IMPORT_ERROR}: the figures need numpy and matplotlib "
            "(Debian/Ubuntu: sudo apt-get install python3-matplotlib python3-numpy)")


# --------------------------------------------------------------------------------------------
# Reading a run folder


def _read_csv(path):
    """Columns of a CSV file as lists of strings, by header name."""
    with open(path, newline="") as f:
        reader = csv.reader(f)
        try:
            header = next(reader)
        except StopIteration:
            raise BadRunFolder(f"{path} is empty") from None
        columns = [[] for _ in header]
        for row in reader:
            for k, cell in enumerate(row):
                columns[k].append(cell)
    return dict(zip(header, columns))


def _numbers(cells):
    """Floats of a CSV column; an empty cell (does not apply) is NaN."""
    return np.array([float(c) if c else math.nan for c in cells], dtype=float)


class Run:
    """A finished run's data, as arrays.

    t_traj [S], pos [S, N, 3]: trajectory samples; ids, roles, kinds [N]; metrics: column name
    -> array over every step; agent_errors: id -> (t, formation_error, containment_error);
    scene: scene.json (None for a folder written before it existed); events: list of
    (t, kind, label) with kind phase | fault | detected.
    """

    def __init__(self, run_dir):
        self.dir = os.path.abspath(run_dir)
        if not os.path.isdir(self.dir):
            raise BadRunFolder(f"{run_dir}: no such folder")
        # The trajectory and metrics as CSV or in run.h5 (cohort run --format hdf5).
        self.h5 = os.path.join(self.dir, "run.h5")
        if not os.path.isfile(self.h5):
            self.h5 = None
        for name in ("summary.json",) + (() if self.h5 else ("metrics.csv", "trajectory.csv")):
            if not os.path.isfile(os.path.join(self.dir, name)):
                raise BadRunFolder(f"{run_dir} is not a finished run folder: no {name} "
                                   "(make one with: cohort run SCENARIO --out DIR)")
        try:
            self._load()
        except (OSError, ValueError, KeyError, IndexError) as error:
            raise BadRunFolder(f"{run_dir}: cannot read the run: {error}") from error

    def path(self, name):
        return os.path.join(self.dir, name)

    def _load(self):
        with open(self.path("summary.json")) as f:
            self.summary = json.load(f)
        self.name = self.summary.get("scenario", os.path.basename(self.dir))
        self.scene = None
        if os.path.isfile(self.path("scene.json")):
            with open(self.path("scene.json")) as f:
                self.scene = json.load(f)

        if self.h5:
            self._load_h5()
        else:
            self._load_csv()
        self.index = {a: i for i, a in enumerate(self.ids)}
        self._load_scene()

    def _load_h5(self):
        """metrics, trajectory and the per-agent errors from run.h5 (layout: docs/performance.md)."""
        try:
            import h5py
        except ImportError:
            raise BadRunFolder(f"{self.dir} holds run.h5, which needs h5py to read "
                               "(Debian: python3-h5py)") from None
        with h5py.File(self.h5, "r") as f:
            self.metrics = {k: np.asarray(f["metrics"][k][()], dtype=float) for k in f["metrics"]}
            if self.metrics["t"].size == 0:
                raise BadRunFolder(f"{self.dir}: run.h5 has no metrics rows")
            g = f["trajectory"]
            self.t_traj = g["t"][()]
            if self.t_traj.size == 0:
                raise BadRunFolder(f"{self.dir}: run.h5 has no trajectory samples")
            self.pos = np.stack([g[c][()] for c in ("x", "y", "z")], axis=-1)
            self.yaw = g["yaw"][()]

            def strings(d):
                return [v.decode() if isinstance(v, bytes) else str(v) for v in d[()]]

            self.ids = strings(f["agents/id"])
            self.roles = strings(f["agents/role"])
            self.kinds = strings(f["agents/kind"])
            # [N, S] on the trajectory's times, NaN where agent_metrics.csv has no value
            self._agent_grids = None
            if "agent_metrics" in f:
                self._agent_grids = [f["agent_metrics"][k][()].T
                                     for k in ("formation_error", "containment_error")]

    def _load_csv(self):
        self._agent_grids = None
        m = _read_csv(self.path("metrics.csv"))
        self.metrics = {k: _numbers(v) for k, v in m.items()}
        if self.metrics["t"].size == 0:
            raise BadRunFolder(f"{self.dir}: metrics.csv has no rows")

        # Every trajectory sample lists every agent in the same order. Columns by name: yaw (a
        # unicycle's heading, empty for other dynamics) came later than the rest.
        with open(self.path("trajectory.csv")) as f:
            header = f.readline().strip().split(",")
        col = {name: k for k, name in enumerate(header)}
        ids = np.loadtxt(self.path("trajectory.csv"), delimiter=",", skiprows=1,
                         usecols=(col["id"], col["role"], col["kind"]), dtype=str, ndmin=2,
                         comments=None)
        used = [col["t"], col["x"], col["y"], col["z"]] + ([col["yaw"]] if "yaw" in col else [])
        num = np.loadtxt(self.path("trajectory.csv"), delimiter=",", skiprows=1, usecols=used,
                         dtype=float, ndmin=2, converters=lambda c: float(c) if c else math.nan)
        if num.shape[0] == 0:
            raise BadRunFolder(f"{self.dir}: trajectory.csv has no rows")
        n = int(np.count_nonzero(num[:, 0] == num[0, 0]))
        if num.shape[0] % n != 0:
            raise BadRunFolder(f"{self.dir}: trajectory.csv has a partial sample")
        samples = num.shape[0] // n
        self.ids = [str(s) for s in ids[:n, 0]]
        self.roles = [str(s) for s in ids[:n, 1]]
        self.kinds = [str(s) for s in ids[:n, 2]]
        self.t_traj = num[::n, 0].copy()
        self.pos = num[:, 1:4].reshape(samples, n, 3)
        # [S, N] rad; NaN where the agent is not a unicycle (or the file predates the column)
        self.yaw = (num[:, 4].reshape(samples, n) if num.shape[1] > 4 else
                    np.full((samples, n), math.nan))

    def _load_scene(self):

        # Per-agent facts: scene.json when there, else what trajectory.csv says.
        agents = {a["id"]: a for a in (self.scene or {}).get("agents", [])}
        self.radius = np.array([agents.get(a, {}).get("radius") or 0.0 for a in self.ids])
        self.control = [agents.get(a, {}).get("control", "") for a in self.ids]
        self.group_of = [agents.get(a, {}).get("group") for a in self.ids]
        self.goals = {a: (np.array(agents[a]["goal"], dtype=float), agents[a]["goal_tolerance"])
                      for a in self.ids if agents.get(a, {}).get("goal") is not None}
        self.groups = (self.scene or {}).get("groups", [])
        self.obstacles = (self.scene or {}).get("obstacles", [])

        self.agent_errors = {}
        if self._agent_grids is not None and not os.path.isfile(self.path("agent_metrics.csv")):
            grids = self._agent_grids
            has = ~(np.isnan(grids[0]) & np.isnan(grids[1])).all(axis=1)
            for i in np.flatnonzero(has):
                self.agent_errors[self.ids[i]] = (self.t_traj, grids[0][i], grids[1][i])
        elif os.path.isfile(self.path("agent_metrics.csv")):
            am = _read_csv(self.path("agent_metrics.csv"))
            t = _numbers(am["t"])
            who = np.array([self.index[a] for a in am["id"]], dtype=np.int64)
            at = np.minimum(np.searchsorted(self.t_traj, t), self.t_traj.size - 1)
            # On the trajectory's times; NaN where the agent has no row (no slot, no leader
            # reaching it, failed).
            grids = []
            for key in ("formation_error", "containment_error"):
                grid = np.full((len(self.ids), self.t_traj.size), np.nan)
                grid[who, at] = _numbers(am[key])
                grids.append(grid)
            for i in np.flatnonzero(np.bincount(who, minlength=len(self.ids))):
                self.agent_errors[self.ids[i]] = (self.t_traj, grids[0][i], grids[1][i])

        # Obstacle centres over time (t = 0 for all, later rows for the moving ones).
        self.obstacle_track = {}
        if os.path.isfile(self.path("obstacles.csv")):
            ob = _read_csv(self.path("obstacles.csv"))
            t = _numbers(ob["t"])
            xyz = np.stack([_numbers(ob[c]) for c in ("x", "y", "z")], axis=1)
            rows = {}
            for k, name in enumerate(ob["id"]):
                rows.setdefault(name, []).append(k)
            for name, ks in rows.items():
                self.obstacle_track[name] = (t[ks], xyz[ks])

        self.link_log = []  # (t, receiver, sender, up) in file order
        if os.path.isfile(self.path("links.csv")):
            lk = _read_csv(self.path("links.csv"))
            self.link_log = list(zip(_numbers(lk["t"]), lk["receiver"], lk["sender"],
                                     (u == "1" for u in lk["up"])))

        self.events = []
        mission = self.summary.get("mission")
        if mission:
            for phase in mission.get("phases", []):
                self.events.append((float(phase["t"]), "phase", phase["name"]))
        for e in (self.scene or {}).get("events", []):
            label = f"{e['agent']} fails" if e["event"] == "fault" else f"{e['agent']} detected"
            self.events.append((float(e["t"]), e["event"], label))
        self.events.sort(key=lambda e: e[0])

    # ---- derived views

    @property
    def duration(self):
        return float(self.metrics["t"][-1])

    def sample(self, t):
        """Index of the trajectory sample nearest time t."""
        return int(np.argmin(np.abs(self.t_traj - t)))

    def is_3d(self):
        z = self.pos[:, :, 2]
        return bool(np.nanmax(z) - np.nanmin(z) > 1e-6)

    def failed_at(self, agent):
        for t, kind, label in self.events:
            if kind == "fault" and label == f"{agent} fails":
                return t
        return math.inf

    def alive(self, i, t):
        return self.failed_at(self.ids[i]) > t + 1e-9

    def obstacle_center(self, o, t):
        track = self.obstacle_track.get(o["id"])
        if track is None:
            return np.array(o["center"], dtype=float)
        ts, xyz = track
        k = int(np.argmin(np.abs(ts - t))) if ts.size > 1 else 0
        return xyz[k]

    def links_at(self, t):
        """The (receiver, sender) links in use at the trajectory sample nearest t (links.csv
        drops a failed agent's links at the first sample after its fault; from the fault's
        own time on they are left out here too)."""
        at = self.t_traj[self.sample(t)]
        links = set()
        for lt, receiver, sender, up in self.link_log:
            if lt > at + 1e-9:
                break
            if up:
                links.add((receiver, sender))
            else:
                links.discard((receiver, sender))
        return {(r, s) for r, s in links
                if self.failed_at(r) > at + 1e-9 and self.failed_at(s) > at + 1e-9}

    def hulls_at(self, t):
        """Polygons (arrays [k, 2]) to draw at time t, as (kind, points): when the run has
        containment followers, the hull of each formation's leaders (kind "hull"; leaders in no
        formation make one hull together); otherwise each formation's shape, its members joined
        in the order of their angle about their centroid ("formation"). Failed agents and
        virtual targets are left out."""
        p = self.pos[self.sample(t)]
        containment = any(c == "containment" for c in self.control)
        out = []
        grouped = set()
        for group in self.groups:
            members = [self.index[a] for a in group["members"] if a in self.index]
            grouped.update(members)
            live = [i for i in members if self.alive(i, t) and self.roles[i] != "target"]
            if containment:
                leaders = [i for i in live if self.roles[i] == "leader"]
                if len(leaders) >= 2:
                    out.append(("hull", _hull_points(p[leaders, :2])))
            elif len(live) >= 3:
                c = p[live, :2].mean(axis=0)
                live.sort(key=lambda i: math.atan2(p[i, 1] - c[1], p[i, 0] - c[0]))
                out.append(("formation", p[live, :2]))
        free = [i for i, r in enumerate(self.roles)
                if r == "leader" and i not in grouped and self.alive(i, t)]
        if containment and len(free) >= 2:
            out.append(("hull", _hull_points(p[free, :2])))
        return out


def load_run(run_dir):
    _require_libraries()
    return Run(run_dir)


def _hull_points(points):
    """The convex hull's corners of 2D points, counter-clockwise."""
    return points[_convex_hull(points)]


def _convex_hull(points):
    """Indices of the convex hull of 2D points, counter-clockwise (Andrew's monotone chain)."""
    order = sorted(range(len(points)), key=lambda i: (points[i][0], points[i][1]))
    if len(order) <= 2:
        return order

    def cross(o, a, b):
        return ((points[a][0] - points[o][0]) * (points[b][1] - points[o][1]) -
                (points[a][1] - points[o][1]) * (points[b][0] - points[o][0]))

    lower, upper = [], []
    for i in order:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], i) <= 0:
            lower.pop()
        lower.append(i)
    for i in reversed(order):
        while len(upper) >= 2 and cross(upper[-2], upper[-1], i) <= 0:
            upper.pop()
        upper.append(i)
    return lower[:-1] + upper[:-1]


# --------------------------------------------------------------------------------------------
# Choosing the snapshot times


def _nice_time(t, end, spacing):
    """t rounded to a power of ten no larger than half the `spacing` between snapshots."""
    step = 10.0 ** math.floor(math.log10(max(spacing, 1e-9) / 2.0))
    return min(end, round(t / step) * step)


def peak_deformation(run):
    """(t, value) of the largest formation error after the group first formed, or None when the
    formation never deformed much afterwards. "Formed": the first time the group norm (2) falls
    to twice its median over the run's second half; "much": more than twice its median after
    that and more than 1 % of the scene's extent."""
    t = run.metrics["t"]
    e = run.metrics.get("formation_error")
    if e is None or not np.isfinite(e).any():
        return None
    finite = np.isfinite(e)
    late = e[e.size // 2:][finite[e.size // 2:]]
    if late.size == 0:
        return None
    e = np.where(finite, e, -math.inf)
    below = np.flatnonzero(finite & (e <= 2.0 * float(np.median(late))))
    start = int(below[0]) if below.size else 0
    rest = e[start:]
    if rest.size < 3:
        return None
    k = start + int(np.argmax(rest))
    typical = float(np.median(rest[rest > -math.inf]))
    lo, hi = _extent(run)
    if e[k] <= 2.0 * typical or e[k] <= 0.01 * max(hi[0] - lo[0], hi[1] - lo[1]) or k == start:
        return None
    return float(t[k]), float(e[k])


def _snapshot_candidates(run):
    """The moments worth a snapshot, as (t, priority, why), lower priority first kept: the
    start and end, the mission's phases, the faults, the largest deformation of the formation,
    the smallest scaling factor, and a moment once the group re-formed after the last fault."""
    end = float(run.t_traj[-1])
    out = [(0.0, 0, "start"), (end, 0, "end")]
    out += [(t, 1, f"phase {name}") for t, kind, name in run.events
            if kind == "phase" and 0.0 < t < end]
    faults = [t for t, kind, _ in run.events if kind == "fault" and 0.0 < t < end]
    out += [(t, 1, "fault") for t in faults]
    peak = peak_deformation(run)
    if peak is not None:
        out.append((peak[0], 0.5, "largest deformation"))  # before a fault just ahead of it
    scale = run.metrics.get("scale")
    if scale is not None and (scale < 1.0 - 1e-9).any():
        spans = _scaled_spans(run)
        out.append((float(run.metrics["t"][int(np.nanargmin(scale))]), 1, "smallest scale"))
        out.append((_nice_time(spans[0][0] * 0.5, end, spans[0][0] * 0.5), 2, "before scaling"))
        out.append((_nice_time(spans[-1][1] + 0.5 * (end - spans[-1][1]), end,
                               0.5 * (end - spans[-1][1])), 2, "after scaling"))
    if faults:
        out.append((_nice_time(faults[-1] + 0.5 * (end - faults[-1]), end,
                               0.5 * (end - faults[-1])), 2, "re-formed"))
    return out


def snapshot_times(run, count=6):
    """Default snapshot times, following the run's events (_snapshot_candidates): at most
    `count` + 2 in all, none within 2 % of the run's length of another (the more important is
    kept; every time is a trajectory sample's). A run without events gets evenly spaced round
    times between its start and end."""
    end = float(run.t_traj[-1])
    candidates = _snapshot_candidates(run)
    # Too few events: round times in between fill up to four panels (start and end included).
    candidates += [(_nice_time(end * k / 3, end, end / 3), 3, "even") for k in (1, 2)]
    gap = 0.02 * max(end, 1e-9)
    lo, hi = _extent(run)
    still = 0.01 * max(hi[0] - lo[0], hi[1] - lo[1])
    chosen = []
    for t, priority, _ in sorted(candidates, key=lambda c: (c[1], c[0])):
        k = run.sample(t)
        t = float(run.t_traj[k])
        if len(chosen) >= count + 2 or (priority == 3 and len(chosen) >= 4):
            break
        # Not the same scene twice: no agent moved more than 1 % of the scene in between (the
        # rescue's robots resting in the safe zone from "done" to the end).
        same = [c for c in chosen if np.nanmax(np.abs(run.pos[run.sample(c)] - run.pos[k])) <
                still]
        if all(abs(t - c) > gap for c in chosen) and not same:
            chosen.append(t)
    return sorted(chosen)


# --------------------------------------------------------------------------------------------
# Drawing helpers


class _Look:
    """How each (role, kind) is drawn: the role's colour (the replay's), a marker per kind (the
    most common kind a circle, then triangles, squares, ...)."""

    def __init__(self, run):
        counts = {}
        for role, kind in zip(run.roles, run.kinds):
            counts[kind] = counts.get(kind, 0) + 1
        kinds = sorted(counts, key=lambda k: (-counts[k], k))
        self.marker = {k: KIND_MARKERS[n % len(KIND_MARKERS)] for n, k in enumerate(kinds)}
        self.colour, self.trail = {}, {}
        for role, kind in set(zip(run.roles, run.kinds)):
            dark, light = ROLE_PALETTE.get(role, ("#444444", "#999999"))
            self.colour[(role, kind)] = dark
            self.trail[(role, kind)] = light


def _look(run):
    if getattr(run, "_look", None) is None:
        run._look = _Look(run)
    return run._look


def _agent_label(role, kind):
    return f"{role} ({kind})" if kind else role


def _scatter_agents(ax, run, k, size=14, zorder=5, labels=True, three_d=False, alpha=1.0):
    """The agents at trajectory sample k, coloured by role, shaped by kind (failed ones
    hollow, in red); one legend entry per (role, kind) when `labels`."""
    look = _look(run)
    p = run.pos[k]
    t = run.t_traj[k]
    groups = {}
    for i, (role, kind) in enumerate(zip(run.roles, run.kinds)):
        groups.setdefault((role, kind), []).append(i)
    for (role, kind), members in sorted(groups.items(), key=lambda kv: _role_order(kv[0][0])):
        alive = [i for i in members if run.alive(i, t)]
        dead = [i for i in members if not run.alive(i, t)]
        colour = look.colour.get((role, kind), "#000000")
        face = "none" if role == "target" else colour
        kw = dict(marker=look.marker[kind], s=size, edgecolors=colour, facecolors=face,
                  linewidths=0.8, zorder=zorder, alpha=alpha)
        if three_d:
            kw["depthshade"] = False
        for who, label in ((alive, _agent_label(role, kind)), (dead, "failed")):
            if not who:
                continue
            xyz = p[who]
            coords = (xyz[:, 0], xyz[:, 1], xyz[:, 2]) if three_d else (xyz[:, 0], xyz[:, 1])
            if label == "failed":
                kw.update(facecolors="none", edgecolors=FAILED_COLOUR)
            ax.scatter(*coords, label=label if labels else None, **kw)


def _role_order(role):
    return {"target": 0, "leader": 1, "follower": 2}.get(role, 3)


def _trail(ax, run, i, upto=None, alpha=1.0, three_d=False):
    """Agent i's path up to trajectory sample `upto` (all of it by default), decimated to at
    most MAX_TRAIL_POINTS points."""
    k_end = run.pos.shape[0] if upto is None else upto + 1
    step = max(1, k_end // MAX_TRAIL_POINTS)
    xyz = run.pos[:k_end:step, i]
    if step > 1 and (k_end - 1) % step:
        xyz = np.vstack([xyz, run.pos[k_end - 1, i]])
    role = run.roles[i]
    style = dict(color=_look(run).trail.get((role, run.kinds[i]), "#999999"),
                 lw=0.6 if role != "target" else 0.7, ls="--" if role == "target" else "-",
                 alpha=alpha, zorder=2)
    if three_d:
        (line,) = ax.plot(xyz[:, 0], xyz[:, 1], xyz[:, 2], **style)
    else:
        (line,) = ax.plot(xyz[:, 0], xyz[:, 1], **style)
    line.set_gid(f"trail:{run.ids[i]}")
    return line


def _trails(ax, run, upto=None, alpha=1.0, three_d=False):
    """Every agent's path (see _trail); above MAX_TRAIL_LINES agents one collection per role and
    kind instead of a line each."""
    if len(run.ids) <= MAX_TRAIL_LINES:
        for i in range(len(run.ids)):
            _trail(ax, run, i, upto=upto, alpha=alpha, three_d=three_d)
        return
    k_end = run.pos.shape[0] if upto is None else upto + 1
    step = max(1, k_end // 300)  # a few hundred points per path are plenty at this density
    groups = {}
    for i, key in enumerate(zip(run.roles, run.kinds)):
        groups.setdefault(key, []).append(i)
    for (role, kind), members in groups.items():
        cols = slice(None) if three_d else slice(0, 2)
        segments = np.transpose(run.pos[:k_end:step][:, members, cols], (1, 0, 2))
        style = dict(colors=_look(run).trail.get((role, kind), "#999999"), alpha=alpha,
                     linewidths=0.4, linestyles="--" if role == "target" else "-", zorder=2)
        collection = (Line3DCollection(segments, **style) if three_d else
                      LineCollection(segments, **style))
        collection.set_gid(f"trails:{role}:{kind}")
        if three_d:
            ax.add_collection3d(collection)
        else:
            ax.add_collection(collection)


def _draw_obstacles(ax, run, t, alpha=1.0, label=True, only=None):
    """Obstacles (all, or the list `only`) to scale at time t: spheres and cylinders as discs,
    boxes as rotated rectangles (their x-y footprint)."""
    first = label
    for o in run.obstacles if only is None else only:
        c = run.obstacle_center(o, t)
        kw = dict(facecolor=OBSTACLE_FACE, edgecolor=OBSTACLE_EDGE, lw=0.6, alpha=alpha,
                  zorder=1, label="obstacle" if first else None)
        if o["shape"] == "box":
            hx, hy = o["half_extents"][0], o["half_extents"][1]
            patch = Rectangle((-hx, -hy), 2 * hx, 2 * hy, **kw)
            patch.set_transform(Affine2D().rotate(o.get("yaw", 0.0)).translate(c[0], c[1]) +
                                ax.transData)
        else:
            patch = Circle((c[0], c[1]), o["radius"], **kw)
        patch.set_gid(f"obstacle:{o['id']}")
        ax.add_patch(patch)
        first = False


def _draw_mission(ax, run):
    """The rescue mission's search area and safe zone, when the run has a mission."""
    mission = (run.scene or {}).get("mission")
    if not mission:
        return
    lo, hi = mission["area"]["min"], mission["area"]["max"]
    ax.add_patch(Rectangle((lo[0], lo[1]), hi[0] - lo[0], hi[1] - lo[1], fill=False, lw=0.6,
                           ls=":", edgecolor="#868e96", zorder=0.5, label="search area",
                           gid="mission:area"))
    c = mission["safe_zone"]
    ax.add_patch(Circle((c[0], c[1]), mission["safe_radius"], facecolor="#ebfbee",
                        edgecolor="#2b8a3e", lw=0.6, ls="--", zorder=0.5, label="safe zone",
                        gid="mission:safe_zone"))


def _draw_moving_obstacle_paths(ax, run):
    for o in run.obstacles:
        track = run.obstacle_track.get(o["id"])
        if o.get("moves") and track is not None and track[0].size > 1:
            ax.plot(track[1][:, 0], track[1][:, 1], ls=":", lw=0.6, color=OBSTACLE_EDGE,
                    zorder=1)


def _draw_hulls(ax, polygons, t, annotate=None):
    """The polygons of Run.hulls_at (the leaders' hull dashed and shaded, a formation's shape
    solid); `annotate` is written above them."""
    first = {"hull": True, "formation": True}
    for kind, pts in polygons:
        name = "leaders' hull" if kind == "hull" else "formation"
        if len(pts) >= 3:
            if kind == "hull":
                ax.add_patch(Polygon(pts, closed=True, facecolor=HULL_COLOUR, alpha=0.12,
                                     edgecolor="none", zorder=3))
            ring = np.vstack([pts, pts[:1]])
        else:
            ring = pts
        ax.plot(ring[:, 0], ring[:, 1], color=HULL_COLOUR, lw=0.7,
                ls="--" if kind == "hull" else "-", zorder=3,
                label=name if first[kind] else None, gid=f"{kind}:{t:g}")
        first[kind] = False
    if annotate is not None and polygons:
        points = np.vstack([pts for _, pts in polygons])
        ax.annotate(annotate, (points[:, 0].mean(), points[:, 1].max()), xytext=(0, 4),
                    textcoords="offset points", ha="center", va="bottom", fontsize=6,
                    color="#333333", zorder=6)


def _same_polygons(a, b, tol):
    return len(a) == len(b) and all(
        ka == kb and pa.shape == pb.shape and np.allclose(pa, pb, atol=tol)
        for (ka, pa), (kb, pb) in zip(a, b))


def _draw_links(ax, run, t, label=True):
    """The communication links in use at time t, as thin lines from sender to receiver (one
    collection)."""
    p = run.pos[run.sample(t)]
    segments = []
    for receiver, sender in sorted(run.links_at(t)):
        i, j = run.index.get(receiver), run.index.get(sender)
        if i is not None and j is not None:
            segments.append((p[j, :2], p[i, :2]))
    if segments:
        ax.add_collection(LineCollection(segments, colors="#2b8a3e", linewidths=0.35, alpha=0.6,
                                         zorder=2.5, label="link" if label else None,
                                         gid=f"links:{t:g}"))


def _extent(run):
    """Axis limits that hold every path and obstacle, with a margin."""
    p = run.pos.reshape(-1, 3)
    lo = np.nanmin(p, axis=0)
    hi = np.nanmax(p, axis=0)
    for o in run.obstacles:
        track = run.obstacle_track.get(o["id"])
        centres = track[1] if track is not None else np.array([o["center"]], dtype=float)
        r = o.get("radius")
        if r is None:
            r = float(np.hypot(*o["half_extents"][:2]))
        lo = np.minimum(lo, centres.min(axis=0) - r)
        hi = np.maximum(hi, centres.max(axis=0) + r)
    mission = (run.scene or {}).get("mission")
    if mission:
        c, r = np.array(mission["safe_zone"], dtype=float), mission["safe_radius"]
        lo = np.minimum(lo, np.minimum(c - [r, r, 0], mission["area"]["min"]))
        hi = np.maximum(hi, np.maximum(c + [r, r, 0], mission["area"]["max"]))
    span = hi - lo
    pad = 0.06 * max(span[0], span[1], 1.0)
    return lo - pad, hi + pad


def _legend_below(fig, axes, ncol=4, extra=()):
    """One legend for the figure, in a strip below its panels (the constrained layout keeps the
    panels clear of it)."""
    seen = {}
    pairs = list(extra)
    for ax in axes:
        pairs += list(zip(*ax.get_legend_handles_labels()))
    for h, lab in pairs:
        if lab and not lab.startswith("_"):
            seen[lab] = h  # the last handle (the most opaque snapshot), in first-seen order
    if not seen:
        return 0.0
    rows = math.ceil(len(seen) / ncol)
    height = (0.04 + 0.125 * rows) / fig.get_figheight()  # figure fraction
    fig.legend(list(seen.values()), list(seen.keys()), loc="lower center",
               bbox_to_anchor=(0.5, 0.0), ncol=ncol, handlelength=1.6, columnspacing=1.0,
               handletextpad=0.4, borderaxespad=0.15, borderpad=0.1)
    fig.set_layout_engine(ConstrainedLayoutEngine(rect=(0, height, 1, 1 - height),
                                                  compress=len(axes) > 1))
    return height


def _legend_rows(run, ncol):
    """How many legend rows the scene figures need (agents by role and kind, hull, ...)."""
    entries = len({(r, k) for r, k in zip(run.roles, run.kinds)}) + 3
    entries += 1 if run.obstacles else 0
    entries += 1 if any(kind == "fault" for _, kind, _ in run.events) else 0
    entries += 2 if (run.scene or {}).get("mission") else 0
    entries += 1 if run.goals else 0
    return math.ceil(entries / ncol)


def _merged_events(run, within=0.015):
    """Events after t = 0 grouped when they fall within `within` of the run's duration of each
    other: [(t, kind, label)] (kind of the first; a fault outranks a phase)."""
    merged = []
    for t, kind, name in run.events:
        if t <= 0.0:
            continue  # the start is the axis' own
        if merged and t - merged[-1][0] <= within * max(run.duration, 1e-9):
            previous = merged[-1][2][-1]
            if kind == "detected" and previous == name.replace(" detected", " fails"):
                name = "detected"
            merged[-1][2].append(name)
            if kind == "fault":
                merged[-1][1] = kind
            continue
        merged.append([t, kind, [name]])
    return [(t, kind, ", ".join(names)) for t, kind, names in merged]


def _mark_events(ax, run, label=True):
    """Vertical lines at the run's events; with `label`, their names on a second time axis
    along the top of `ax` (events close together share a tick; upright when they fit, else
    turned 90 degrees)."""
    for t, kind, _ in run.events:
        if t > 0.0:
            ax.axvline(t, color=EVENT_COLOURS.get(kind, "#555555"), lw=0.6,
                       ls=":" if kind == "phase" else "--", zorder=1, gid=f"event:{kind}:{t:g}")
    merged = _merged_events(run)
    if not label or not merged:
        return
    top = ax.secondary_xaxis("top")
    top.set_xticks([m[0] for m in merged], [m[2] for m in merged])
    size = 5.5
    # Upright labels fit when neighbours are further apart than half their widths (an
    # estimate: 0.55 em per character), on the axes' width once laid out.
    span = max(run.duration, 1e-9)
    _lay_out(ax.figure)
    width_pt = ax.get_position().width * ax.figure.get_figwidth() * 72.0
    x = [m[0] / span * width_pt for m in merged]
    half = [0.5 * 0.55 * size * len(m[2]) for m in merged]
    fits = all(x[k + 1] - x[k] > half[k] + half[k + 1] + 2 for k in range(len(x) - 1))
    fits = fits and x[-1] + half[-1] < width_pt + 10
    top.tick_params(axis="x", labelsize=size, length=2, pad=1, rotation=0 if fits else 90)
    for tick, m in zip(top.get_xticklabels(), merged):
        tick.set_color(EVENT_COLOURS.get(m[1], "#555555"))
    top.grid(False)


def _scaled_spans(run):
    s = run.metrics.get("scale")
    if s is None:
        return []
    t = run.metrics["t"]
    below = s < 1.0 - 1e-9
    spans = []
    k = 0
    while k < len(t):
        if below[k]:
            j = k
            while j + 1 < len(t) and below[j + 1]:
                j += 1
            spans.append((t[k], t[j]))
            k = j + 1
        else:
            k += 1
    return spans


def _shade_scaling(ax, run, label=False):
    for n, (a, b) in enumerate(_scaled_spans(run)):
        ax.axvspan(a, b, color="#fab005", alpha=0.15, lw=0,
                   label="formation scaled" if label and n == 0 else None)


def _time_axis(ax, run):
    ax.set_xlim(0.0, run.duration if run.duration > 0 else 1.0)
    ax.set_xlabel("time $t$ (s)")


def _lay_out(fig):
    """Runs the figure's layout engine (which measures text but draws nothing), so the axes'
    positions are final; far cheaper than a draw when the lines hold many points."""
    engine = fig.get_layout_engine()
    if engine is not None:
        engine.execute(fig)


class _LabelPlacer:
    """Places text labels next to their anchor points where they cover no data: candidate
    spots on rings around the anchor, each scored by the data points (markers and path samples,
    in display coordinates) and earlier labels under its box; the first spot that covers
    nothing wins, else the least covered. Labels far from their anchor get a thin leader line.
    Call after the figure's layout is final (draw_without_rendering)."""

    def __init__(self, ax, points, fontsize=5.5):
        self.ax = ax
        self.fontsize = fontsize
        fig = ax.figure
        _lay_out(fig)
        ax.apply_aspect()
        self.scale = fig.dpi / 72.0  # display pixels per point
        self.box = ax.get_window_extent()
        xy = ax.transData.transform(np.asarray(points, dtype=float).reshape(-1, 2))
        self.points = xy[np.isfinite(xy).all(axis=1)]
        self.taken = []  # (x0, y0, x1, y1) of the labels placed, display

    def _cost(self, x0, y0, x1, y1):
        p = self.points
        pad = 1.0 * self.scale
        inside = ((p[:, 0] > x0 - pad) & (p[:, 0] < x1 + pad) &
                  (p[:, 1] > y0 - pad) & (p[:, 1] < y1 + pad))
        cost = float(np.count_nonzero(inside))
        for a0, b0, a1, b1 in self.taken:
            if x0 < a1 + pad and a0 < x1 + pad and y0 < b1 + pad and b0 < y1 + pad:
                cost += 1000.0
        b = self.box
        if x0 < b.x0 or x1 > b.x1 or y0 < b.y0 or y1 > b.y1:
            cost += 1e6
        return cost

    def place(self, xy, text, color="#222222", gid=None):
        ax = self.ax
        ax_xy = ax.transData.transform(np.asarray(xy, dtype=float).reshape(1, 2))[0]
        lines = text.split("\n")
        w = (0.56 * self.fontsize * max(len(t) for t in lines) + 2) * self.scale
        h = (1.2 * self.fontsize * len(lines)) * self.scale
        best = None
        for radius in (4, 8, 13, 20, 30, 42):
            r = radius * self.scale
            for k in range(12):
                a = 2 * math.pi * k / 12 + math.pi / 2
                cx, cy = ax_xy[0] + r * math.cos(a), ax_xy[1] + r * math.sin(a)
                # The box's side facing the anchor touches the ring.
                x0 = cx - w / 2 * (1 - math.cos(a))
                y0 = cy - h / 2 * (1 - math.sin(a))
                cost = self._cost(x0, y0, x0 + w, y0 + h) + radius * 0.01
                if best is None or cost < best[0]:
                    best = (cost, x0, y0, radius)
            if best[0] < 1.0:
                break
        cost, x0, y0, radius = best
        self.taken.append((x0, y0, x0 + w, y0 + h))
        centre = ((x0 + w / 2 - ax_xy[0]) / self.scale, (y0 + h / 2 - ax_xy[1]) / self.scale)
        arrow = dict(arrowstyle="-", lw=0.3, color="#666666", shrinkA=0, shrinkB=1.5) \
            if radius > 8 else None
        ann = ax.annotate(text, xy, xytext=centre, textcoords="offset points", ha="center",
                          va="center", fontsize=self.fontsize, color=color, zorder=7,
                          arrowprops=arrow, annotation_clip=False)
        ann.set_in_layout(False)
        if gid:
            ann.set_gid(gid)
        return ann


def _data_points(run, ks):
    """x-y points a label must not cover: every agent at the samples `ks` and its path."""
    step = max(1, run.pos.shape[0] // 400)
    path = run.pos[::step, :, :2].reshape(-1, 2)
    agents = run.pos[ks][:, :, :2].reshape(-1, 2)
    return np.vstack([path, agents])


def _label_ends(ax, run, placer):
    """Each agent's id at the end of its path (targets too, hollow-marker colour)."""
    k = run.pos.shape[0] - 1
    for i, a in enumerate(run.ids):
        placer.place(run.pos[k, i, :2], a, color=_look(run).colour.get(
            (run.roles[i], run.kinds[i]), "#222222"), gid=f"id:{a}")


def _draw_goals(ax, run, label=True):
    """Goal points (x) with their tolerance circle."""
    first = label
    for a, (g, tol) in run.goals.items():
        ax.plot([g[0]], [g[1]], marker="x", ms=4, mew=0.8, color=GOAL_COLOUR, ls="none",
                zorder=4, label="goal" if first else None, gid=f"goal:{a}")
        if tol:
            ax.add_patch(Circle((g[0], g[1]), tol, fill=False, lw=0.5, ls="--",
                                edgecolor=GOAL_COLOUR, zorder=4))
        first = False


# --------------------------------------------------------------------------------------------
# The figures


def _plan_height(run, width, lo, hi, low=1.1, high=3.4):
    """Height (in) of an x-y panel `width` inches wide showing [lo, hi] at equal scale,
    clamped to [low, high]."""
    aspect = (hi[1] - lo[1]) / max(hi[0] - lo[0], 1e-9)
    return min(high, max(low, aspect * width))


def _snapshot_label(run, times):
    return ", ".join(f"{run.t_traj[run.sample(t)]:g}" for t in times) + " s"


def figure_trajectories(run, times, links=False):
    """x-y paths with the formation at each snapshot time (report Figs 3, 5, 7, 18-21)."""
    lo, hi = _extent(run)
    ncol = 3
    width = COLUMN_WIDTH
    height = (_plan_height(run, width - 0.5, lo, hi) + 0.62 +
              0.04 + 0.125 * _legend_rows(run, ncol))
    fig = Figure(figsize=_figsize(width, height), layout="constrained")
    ax = fig.add_subplot()
    _draw_mission(ax, run)
    _draw_moving_obstacle_paths(ax, run)
    _draw_obstacles(ax, run, 0.0)
    for o in run.obstacles:
        if o.get("moves"):
            for t in times[1:]:
                _draw_obstacles(ax, run, t, alpha=0.35, label=False, only=[o])
    _trails(ax, run)
    # A hull that did not change between snapshots (static leaders) is drawn once, labelled
    # with the first and last of its times. Without any hull, earlier snapshots are lighter.
    tol = 1e-3 * max(hi[0] - lo[0], hi[1] - lo[1])
    spans = []  # [polygons, first k, last k]
    ks = [run.sample(t) for t in times]
    polygon_sets = [run.hulls_at(run.t_traj[k]) for k in ks]
    fade = not any(polygon_sets)
    for n, (k, polygons) in enumerate(zip(ks, polygon_sets)):
        if spans and polygons and _same_polygons(spans[-1][0], polygons, tol):
            spans[-1][2] = k
        else:
            spans.append([polygons, k, k])
        if links:
            _draw_links(ax, run, run.t_traj[k])
        alpha = 0.3 + 0.7 * n / max(1, len(ks) - 1) if fade else 1.0
        _scatter_agents(ax, run, k, alpha=alpha)
    for polygons, k0, k1 in spans:
        _draw_hulls(ax, polygons, run.t_traj[k0])
    _draw_goals(ax, run)
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("$x$ (m)")
    ax.set_ylabel("$y$ (m)")
    title = (f"{run.name}: paths; agents at {_snapshot_label(run, times)}" +
             (" (light to dark)" if fade else ""))
    if len(title) > 62:  # a column is about 62 characters of 6.5 pt wide
        title = title.replace("; agents at", ";\nagents at", 1)
    ax.set_title(title, loc="left", fontsize=6.5)
    _legend_below(fig, [ax], ncol=ncol)
    # Once laid out: each polygon's snapshot time (merged where one polygon stayed put) and
    # each agent's id at the end of its path, where they cover no marker or path.
    placer = _LabelPlacer(ax, _data_points(run, ks))
    for polygons, k0, k1 in spans:
        text = (f"{run.t_traj[k0]:g} s" if k0 == k1 else
                f"{run.t_traj[k0]:g}–{run.t_traj[k1]:g} s")
        for _, pts in polygons:
            top = pts[int(np.argmax(pts[:, 1]))]
            placer.place(top, text, color="#333333", gid=f"time:{run.t_traj[k0]:g}")
    if len(run.ids) <= MAX_ID_LABELS:
        _label_ends(ax, run, placer)
    return fig


def _snapshot_reason(run, t):
    """What happens at snapshot time t, for its panel's title: a fault, the largest
    deformation (with its value), the smallest scaling factor; "" otherwise."""
    dt = 0.02 * max(run.duration, 1e-9)
    parts = [label for et, kind, label in run.events if kind == "fault" and abs(et - t) <= dt]
    peak = peak_deformation(run)
    if peak is not None and abs(peak[0] - t) <= dt:
        parts.append(f"largest deformation, {peak[1]:.3g} m")
    scale = run.metrics.get("scale")
    if scale is not None and (scale < 1.0 - 1e-9).any():
        k = int(np.nanargmin(scale))
        if abs(run.metrics["t"][k] - t) <= dt:
            parts.append(f"smallest scale {scale[k]:.2g}")
    return ", ".join(parts)


def _phase_at(run, t):
    name = None
    for et, kind, label in run.events:
        if kind == "phase" and et <= t + 1e-9:
            name = label
    return name


def figure_snapshots(run, times, links=True):
    """The scene at each snapshot time, one panel each: trails so far, obstacles where they are,
    agents, the leaders' hull, links (report Figs 15, 19)."""
    n = len(times)
    cols = 2 if n <= 4 else 3
    rows = math.ceil(n / cols)
    lo, hi = _extent(run)
    ncol = 8
    panel = _plan_height(run, (PAGE_WIDTH - 0.4) / cols - 0.1, lo, hi, low=1.0, high=3.0)
    # Per row a title; below the last the x ticks and label; above all the suptitle.
    height = rows * (panel + 0.22) + 0.3 + 0.2 + 0.04 + 0.125 * _legend_rows(run, ncol)
    fig = Figure(figsize=_figsize(PAGE_WIDTH, height), layout="constrained")
    axes = fig.subplots(rows, cols, squeeze=False)
    for m, ax in enumerate(axes.flat):
        if m >= n:
            ax.set_axis_off()
            continue
        t = times[m]
        k = run.sample(t)
        _draw_mission(ax, run)
        _draw_obstacles(ax, run, run.t_traj[k])
        _draw_goals(ax, run)
        _trails(ax, run, upto=k, alpha=0.8)
        _draw_hulls(ax, run.hulls_at(run.t_traj[k]), run.t_traj[k])
        if links:
            _draw_links(ax, run, t)
        _scatter_agents(ax, run, k, size=12)
        phase = _phase_at(run, run.t_traj[k])
        title = f"({chr(ord('a') + m)}) $t$ = {run.t_traj[k]:g} s"
        why = _snapshot_reason(run, run.t_traj[k])
        if phase:
            title += f" — {phase}"
        if why:
            # A second line when the panel is too narrow for it (about 45 characters a third
            # of the page, 70 a half).
            title += ("\n" if len(title) + len(why) > (70 if cols == 2 else 45) else " — ") + why
        ax.set_title(title, loc="left")
        ax.set_xlim(lo[0], hi[0])
        ax.set_ylim(lo[1], hi[1])
        ax.set_aspect("equal", adjustable="box")  # the same limits in every panel
        if m % cols == 0:
            ax.set_ylabel("$y$ (m)")
        else:
            ax.yaxis.set_tick_params(labelleft=False)
        if m + cols >= n:
            ax.set_xlabel("$x$ (m)")
        else:
            ax.xaxis.set_tick_params(labelbottom=False)
    fig.suptitle(f"{run.name}: the scene at {_snapshot_label(run, times)}", fontsize=7.5)
    _legend_below(fig, list(axes.flat), ncol=ncol)
    return fig


def figure_3d(run, times):
    """3D paths: agents at altitude above the ground agents, obstacles as solids, the agents at
    the last snapshot time with drop lines from those in the air to the ground."""
    width, height = FIGURE_SIZES["trajectories_3d"]
    fig = Figure(figsize=_figsize(width, height))
    legend_rows = math.ceil((len({(r, k) for r, k in zip(run.roles, run.kinds)}) +
                             (1 if run.obstacles else 0)) / 3)
    bottom = (0.06 + 0.125 * legend_rows) / height
    ax = fig.add_axes((-0.05, bottom - 0.02, 0.99, 0.99 - bottom), projection="3d")
    lo, hi = _extent(run)
    ground = 0.0 if np.nanmin(run.pos[:, :, 2]) >= -1e-9 else lo[2]
    top = max(hi[2], ground + 1.0)
    for o in run.obstacles:
        _obstacle_3d(ax, o, run.obstacle_center(o, 0.0), ground)
    _trails(ax, run, three_d=True)
    k = run.sample(times[-1])
    _scatter_agents(ax, run, k, size=10, three_d=True)
    p = run.pos[k]
    for i in range(len(run.ids)):
        if p[i, 2] - ground > 0.5:
            ax.plot([p[i, 0]] * 2, [p[i, 1]] * 2, [ground, p[i, 2]], color="#868e96", lw=0.5,
                    ls=":")
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_zlim(ground, top)
    span = np.array([hi[0] - lo[0], hi[1] - lo[1], top - ground])
    # True proportions, but the height at least a quarter of the widest side so altitude reads.
    aspect = np.maximum(span / span.max(), [0.05, 0.05, 0.25])
    ax.set_box_aspect(aspect, zoom=1.12)
    ax.view_init(elev=26, azim=-58)
    ax.set_xlabel("$x$ (m)", labelpad=-7)
    ax.set_ylabel("$y$ (m)", labelpad=-7)
    ax.set_zlabel("$z$ (m)", labelpad=-9)
    ax.tick_params(axis="both", pad=-3, labelsize=5.5)
    ax.tick_params(axis="z", pad=-2)
    for axis in (ax.xaxis, ax.yaxis, ax.zaxis):
        axis.pane.set_alpha(0.35)
    stretched = span[2] / span.max() < 0.25
    fig.suptitle(f"{run.name}: paths in 3D, agents at $t$ = {run.t_traj[k]:g} s" +
                 (" (height stretched)" if stretched else ""), fontsize=6.5, y=0.985)
    extra = [(Line2D([], [], color=OBSTACLE_FACE, lw=4), "obstacle")] if run.obstacles else []
    pairs = extra + list(zip(*ax.get_legend_handles_labels()))
    fig.legend([h for h, _ in pairs], [lab for _, lab in pairs], loc="lower center", ncol=3,
               handlelength=1.6, columnspacing=1.0, borderaxespad=0.3)
    return fig


def _obstacle_3d(ax, o, c, ground):
    kw = dict(color=OBSTACLE_FACE, alpha=0.45, linewidth=0, shade=True)
    if o["shape"] == "cylinder":
        h = o.get("height")
        z0 = max(ground, c[2] - h / 2) if h else ground
        z1 = c[2] + h / 2 if h else ground + 1.0
        a = np.linspace(0, 2 * np.pi, 40)
        z = np.array([z0, z1])
        A, Z = np.meshgrid(a, z)
        ax.plot_surface(c[0] + o["radius"] * np.cos(A), c[1] + o["radius"] * np.sin(A), Z, **kw)
    elif o["shape"] == "sphere":
        u, v = np.meshgrid(np.linspace(0, 2 * np.pi, 24), np.linspace(0, np.pi, 12))
        r = o["radius"]
        ax.plot_surface(c[0] + r * np.cos(u) * np.sin(v), c[1] + r * np.sin(u) * np.sin(v),
                        np.maximum(ground, c[2] + r * np.cos(v)), **kw)
    else:
        hx, hy, hz = o["half_extents"]
        yaw = o.get("yaw", 0.0)
        cs, sn = math.cos(yaw), math.sin(yaw)
        corners = []
        for sx, sy, sz in [(-1, -1, -1), (1, -1, -1), (1, 1, -1), (-1, 1, -1),
                           (-1, -1, 1), (1, -1, 1), (1, 1, 1), (-1, 1, 1)]:
            x, y = sx * hx, sy * hy
            corners.append((c[0] + cs * x - sn * y, c[1] + sn * x + cs * y,
                            max(ground, c[2] + sz * hz)))
        faces = [[0, 1, 2, 3], [4, 5, 6, 7], [0, 1, 5, 4], [1, 2, 6, 5], [2, 3, 7, 6],
                 [3, 0, 4, 7]]
        ax.add_collection3d(Poly3DCollection([[corners[i] for i in f] for f in faces],
                                             facecolor=OBSTACLE_FACE, edgecolor=OBSTACLE_EDGE,
                                             linewidths=0.3, alpha=0.45))


def _agent_lines(ax, run, column, agents, what):
    """One thin line per agent (its term of the group norm; gaps where it does not apply), or
    their spread (median, 10-90 %, max) when there are more than MAX_AGENT_LINES."""
    series = [(a, run.agent_errors[a][column]) for a in agents if a in run.agent_errors]
    series = [(a, y) for a, y in series if np.isfinite(y).any()]
    t = run.t_traj
    if not series:
        return 0
    if len(series) <= MAX_AGENT_LINES:
        # A colour per agent, named in the legend (the legend's line is the plotted line's
        # colour); past 20 agents the colours repeat and the legend names the group.
        cmap = matplotlib.colormaps["tab10" if len(series) <= 10 else "tab20"]
        for n, (a, y) in enumerate(series):
            ax.plot(t, y, lw=0.6, alpha=0.9, color=cmap(n % cmap.N), zorder=3,
                    label=a if len(series) <= 20 else None,
                    gid=f"agent:{a}:{ERROR_COLUMNS[column]}")
        if len(series) > 20:  # one legend entry for them all, in their spread of colours
            ax.plot([], [], lw=0.6, color=cmap(0), label=f"each {what} ({len(series)})")
    else:
        grid = np.vstack([y for _, y in series])
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)  # all-NaN times
            p10, med, p90, top = (np.nanpercentile(grid, q, axis=0) for q in (10, 50, 90, 100))
        ax.fill_between(t, p10, p90, color="#a5d8ff", alpha=0.6, lw=0,
                        label=f"{what}s, 10–90 %")
        ax.plot(t, med, color="#1971c2", lw=0.7, label=f"{what}s, median", zorder=3,
                gid=f"spread:median:{ERROR_COLUMNS[column]}")
        ax.plot(t, top, color="#1971c2", lw=0.5, ls="--", label=f"{what}s, max", zorder=3,
                gid=f"spread:max:{ERROR_COLUMNS[column]}")
    return len(series)


def _wide_range(y):
    """True when a positive series spans so many decades that a log axis reads better."""
    y = y[np.isfinite(y) & (y > 0)]
    if y.size < 2:
        return False
    late = y[y.size // 2:]
    return float(y.max()) > 30.0 * max(float(np.median(late)), 1e-12)


def _top_of_lines(ax):
    """The largest finite y of the lines in `ax` (1 when there is none)."""
    high = -math.inf
    for line in ax.get_lines():
        y = np.asarray(line.get_ydata(), dtype=float)
        y = y[np.isfinite(y)]
        if y.size:
            high = max(high, float(y.max()))
    return high if math.isfinite(high) and high > 0 else 1.0


def _legend_right(ax, ncol=1):
    """The panel's legend beside it, outside the axes, so it never covers a curve (the
    constrained layout makes room)."""
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0, ncol=ncol,
              handlelength=1.3, columnspacing=0.7, labelspacing=0.25, handletextpad=0.4,
              fontsize=5.5)


def figure_errors(run):
    """Formation tracking error (2) per agent with the group norm; containment error (4) per
    follower with the group norm (report Fig 16)."""
    t = run.metrics["t"]
    formation = [a for a in run.ids if a in run.agent_errors and
                 np.isfinite(run.agent_errors[a][1]).any()]
    containment = [a for a in run.ids if a in run.agent_errors and
                   np.isfinite(run.agent_errors[a][2]).any()]
    has_formation = bool(formation) or bool(np.nanmax(run.metrics["formation_error"]) > 0)
    has_containment = bool(containment) or any(c == "containment" for c in run.control) or \
        bool(np.nanmax(run.metrics["containment_error"]) > 0)
    panels = []
    if has_formation or not has_containment:
        panels.append((1, "formation_error", formation, "agent", "formation error (m)",
                       "(2) formation tracking error $\\|p_i - p_k - h_i\\|$"))
    if has_containment:
        panels.append((2, "containment_error", containment, "follower", "containment error (m)",
                       "(4) containment error: distance to the leaders' hull"))
    size = FIGURE_SIZES["errors"]
    if len(panels) == 1:
        size = (size[0], size[1] * 0.6)
    fig = Figure(figsize=_figsize(*size), layout="constrained")
    axes = fig.subplots(len(panels), 1, sharex=True, squeeze=False)[:, 0]
    for ax, (column, key, agents, what, ylabel, title) in zip(axes, panels):
        _shade_scaling(ax, run, label=True)
        (line,) = ax.plot(t, run.metrics[key], color="black", lw=1.3, label="group norm",
                          zorder=2)
        line.set_gid(f"metrics:{key}")
        count = _agent_lines(ax, run, column, agents, what)
        log = column == 1 and _wide_range(run.metrics[key])
        if log:
            # Logarithmic above 1 mm, linear from 0 to 1 mm: every sample shows, zeros and the
            # round-off of agents that hold their slot exactly included (a plain log axis had to
            # cut those off, or spend most of its height on 1e-16).
            ax.set_yscale("symlog", linthresh=SYMLOG_LINEAR, linscale=0.25)
            ylabel += "\nlog above 1 mm"
            ax.set_ylim(bottom=0.0, top=_top_of_lines(ax) * 2.0)
            ax.yaxis.set_minor_locator(matplotlib.ticker.NullLocator())
        else:
            ax.set_ylim(bottom=0.0)
        ax.set_ylabel(ylabel)
        ax.set_title(title, loc="left")
        _legend_right(ax, ncol=2 if count > 10 else 1)
        _mark_events(ax, run, label=ax is axes[0])
    _time_axis(axes[-1], run)
    return fig


def figure_safety(run):
    """Minimum safety margins of (5) (agent to obstacle) and (6) (agent to agent) over time; a
    margin below zero breaks the constraint."""
    t = run.metrics["t"]
    d_safe = (run.scene or {}).get("d_safe")
    panels = []
    for key, title in (("min_obstacle_margin",
                        "(5) obstacle margin $\\min\\ \\|p_i - p_o\\| - r_i - r_o - d_{safe}$"),
                       ("min_agent_margin",
                        "(6) agent margin $\\min\\ \\|p_i - p_j\\| - r_i - r_j - 2d_{safe}$")):
        y = run.metrics.get(key)
        if y is not None and np.isfinite(y).any():
            panels.append((key, title, y))
    if not panels:
        return None
    size = FIGURE_SIZES["safety"]
    if len(panels) == 1:
        size = (size[0], size[1] * 0.6)
    fig = Figure(figsize=_figsize(*size), layout="constrained")
    axes = fig.subplots(len(panels), 1, sharex=True, squeeze=False)[:, 0]
    for ax, (key, title, y) in zip(axes, panels):
        _shade_scaling(ax, run, label=True)
        (line,) = ax.plot(t, y, color="#1f77b4", lw=0.9, label="minimum\nmargin")
        line.set_gid(f"metrics:{key}")
        zero = "constraint\n($= 0$)"
        if d_safe is not None:
            zero = f"constraint ($= 0$),\n$d_{{safe}}$ = {d_safe:g} m"
        ax.axhline(0.0, color="#c92a2a", lw=0.8, label=zero, gid="zero")
        k = int(np.nanargmin(y))
        ax.plot([t[k]], [y[k]], marker="v", ms=3.5, color="#c92a2a", ls="none",
                label=f"lowest {y[k]:.3g} m\nat {t[k]:.4g} s")
        # Keep the neighbourhood of zero readable when the margins start far away.
        top = float(np.nanmax(y))
        low = min(float(np.nanmin(y)), 0.0)
        near = float(np.nanpercentile(y, 90))
        hi = min(top, max(4.0 * max(near, 0.0), 1.0)) if top > 8.0 * max(near, 0.25) else top
        pad = 0.08 * (hi - low if hi > low else 1.0)
        ax.set_ylim(low - pad, hi + pad)
        if hi < top:
            ax.text(0.01, 0.97, f"clipped above {hi:.3g} m", transform=ax.transAxes,
                    ha="left", va="top", fontsize=5.5, color="#555555")
        ax.set_ylabel("margin (m)")
        ax.set_title(title, loc="left")
        _legend_right(ax)
        _mark_events(ax, run, label=ax is axes[0])
    _time_axis(axes[-1], run)
    return fig


def _graph_layout(run):
    """Node positions for the graph figure: each formation side by side, its reference in the
    middle and its members where their offsets h_i put them (scaled to a unit circle, so the
    square, hexagon or heart reads); agents in no formation in a row below. Returns (xy [N, 2],
    (xmin, xmax, ymin, ymax))."""
    xy = np.full((len(run.ids), 2), math.nan)
    x0 = 0.0
    for group in run.groups:
        members = [m for m in group["members"] if m in run.index]
        offsets = np.array(group.get("offsets", [[0, 0, 0]] * len(members)), dtype=float)
        ring = offsets[1:, :2]
        reach = float(np.max(np.hypot(ring[:, 0], ring[:, 1]))) if len(ring) else 0.0
        above = 0
        for k, m in enumerate(members):
            i = run.index[m]
            if k == 0:
                xy[i] = (x0 + 1.0, 0.0)
            elif reach > 1e-9 and np.hypot(*ring[k - 1]) < 1e-6 * reach:
                above += 1  # at the reference's x-y (a UAV above its projection): over the ring
                xy[i] = (x0 + 1.0, 1.0 + 0.45 * above)
            elif reach > 1e-9:
                xy[i] = (x0 + 1.0 + ring[k - 1, 0] / reach, ring[k - 1, 1] / reach)
            else:
                a = 2 * math.pi * (k - 1) / max(1, len(members) - 1)
                xy[i] = (x0 + 1.0 + math.cos(a), math.sin(a))
        x0 += 2.8
    rest = [i for i in range(len(run.ids)) if not np.isfinite(xy[i, 0])]
    if rest:
        span = max(x0 - 0.8, 1.0 * (len(rest) - 1), 0.0)
        for c, i in enumerate(sorted(rest, key=lambda i: _role_order(run.roles[i]))):
            xy[i] = (span * (c + 0.5) / len(rest) if x0 > 0 else c, -1.8 if x0 > 0 else 0.0)
    return xy, (float(xy[:, 0].min()), float(xy[:, 0].max()), float(xy[:, 1].min()),
                float(xy[:, 1].max()))


def figure_graph(run):
    """The communication graph (report Fig 8): an arrow from sender j to receiver i for each
    link i hears j at t = 0 (solid), and lighter, dotted, each link that came up only later
    (range links, comm_range); failed agents hollow. Left out without links.csv or with more than
    MAX_GRAPH_AGENTS agents."""
    if not run.link_log or len(run.ids) > MAX_GRAPH_AGENTS:
        return None
    first = run.links_at(0.0)
    later = {(r, s) for _, r, s, up in run.link_log if up} - first
    xy, (xmin, xmax, ymin, ymax) = _graph_layout(run)
    width = COLUMN_WIDTH if xmax - xmin < 6 else PAGE_WIDTH
    plot_w = width - 0.2
    height = 0.75 + plot_w * (ymax - ymin + 0.7) / max(xmax - xmin + 0.7, 1e-9)
    fig = Figure(figsize=_figsize(width, min(height, 4.0)), layout="constrained")
    ax = fig.add_subplot()
    ax.set_axis_off()
    look = _look(run)
    for links, style in ((first, dict(lw=0.6, alpha=0.9, ls="-")),
                         (later, dict(lw=0.5, alpha=0.45, ls=":"))):
        for receiver, sender in sorted(links):
            i, j = run.index.get(receiver), run.index.get(sender)
            if i is None or j is None:
                continue
            arrow = FancyArrowPatch(
                xy[j], xy[i], arrowstyle="-|>", mutation_scale=5, shrinkA=6.5, shrinkB=6.5,
                connectionstyle="arc3,rad=0.12", color="#2b8a3e", zorder=2, **style)
            arrow.set_gid(f"edge:{receiver}:{sender}" + (":later" if links is later else ""))
            ax.add_patch(arrow)
    for i, a in enumerate(run.ids):
        colour = look.colour.get((run.roles[i], run.kinds[i]), "#444444")
        failed = math.isfinite(run.failed_at(a))
        ax.plot([xy[i, 0]], [xy[i, 1]], marker=look.marker[run.kinds[i]], ms=10,
                mfc="white" if failed or run.roles[i] == "target" else colour,
                mec=FAILED_COLOUR if failed else colour, mew=0.9, ls="none", zorder=3,
                gid=f"node:{a}")
        light = failed or run.roles[i] == "target"
        ax.text(xy[i, 0], xy[i, 1], a, ha="center", va="center", fontsize=4.5, zorder=4,
                color="#222222" if light else "white")
    ax.set_xlim(xmin - 0.35, xmax + 0.35)
    ax.set_ylim(ymin - 0.35, ymax + 0.35)
    ax.set_aspect("equal")
    handles = [Line2D([], [], color="#2b8a3e", lw=0.6, label="$i$ hears $j$ at $t$ = 0 (arrow $j \\to i$)")]
    if later:
        handles.append(Line2D([], [], color="#2b8a3e", lw=0.5, ls=":", alpha=0.6,
                              label="comes up later (in range)"))
    for role, kind in sorted(set(zip(run.roles, run.kinds)), key=lambda rk: _role_order(rk[0])):
        colour = look.colour.get((role, kind), "#444444")
        handles.append(Line2D([], [], marker=look.marker[kind], ls="none", ms=4, mec=colour,
                              mfc="white" if role == "target" else colour,
                              label=_agent_label(role, kind)))
    ax.legend(handles=handles, loc="upper center", bbox_to_anchor=(0.5, 0.0), ncol=2,
              fontsize=5.5, handlelength=1.5, columnspacing=1.0)
    ax.set_title(f"{run.name}: communication graph (report Fig 8)", loc="left", fontsize=6.5)
    return fig


def figure_scaling(run):
    """The smallest scaling factor (10)-(11) in use by a formation member."""
    s = run.metrics.get("scale")
    if s is None or not (s < 1.0 - 1e-9).any():
        return None
    t = run.metrics["t"]
    fig = Figure(figsize=_figsize(*FIGURE_SIZES["scaling"]), layout="constrained")
    ax = fig.add_subplot()
    (line,) = ax.plot(t, s, color="#1f5fbf", lw=0.9, label="scaling factor $s$")
    line.set_gid("metrics:scale")
    k = int(np.nanargmin(s))
    ax.plot([t[k]], [s[k]], marker="v", ms=3.5, color="#c92a2a", ls="none",
            label=f"lowest {s[k]:.3g} at {t[k]:.4g} s")
    ax.axhline(1.0, color="#868e96", lw=0.6, ls="--")
    ax.set_ylim(0.0, 1.08)
    ax.set_ylabel("scaling factor $s$ (–)")
    ax.set_title("(10)-(11) formation scaling across the heading", loc="left")
    _legend_right(ax)
    _mark_events(ax, run)
    _time_axis(ax, run)
    return fig


# --------------------------------------------------------------------------------------------
# Entry points


def build_figures(run, times=None, links=None):
    """The run's figures as {name: matplotlib Figure}, in order. `times` are the snapshot times
    (default snapshot_times(run)); `links` draws communication links (default: in the snapshot
    panels only)."""
    _require_libraries()
    if times is None:
        times = snapshot_times(run)
    else:
        times = sorted(float(t) for t in times)
        bad = [t for t in times if t < -1e-9 or t > run.t_traj[-1] + 1e-9]
        if bad:
            raise BadRunFolder(f"snapshot time {bad[0]:g} s is outside the run "
                               f"(0 to {run.t_traj[-1]:g} s)")
    figures = {}
    with matplotlib.rc_context(STYLE):
        figures["trajectories"] = figure_trajectories(run, times, links=bool(links))
        figures["snapshots"] = figure_snapshots(run, times, links=links is not False)
        if run.is_3d():
            figures["trajectories_3d"] = figure_3d(run, times)
        graph = figure_graph(run)
        if graph is not None:
            figures["graph"] = graph
        figures["errors"] = figure_errors(run)
        safety = figure_safety(run)
        if safety is not None:
            figures["safety"] = safety
        scaling = figure_scaling(run)
        if scaling is not None:
            figures["scaling"] = scaling
    return figures


def make_figures(run_dir, out_dir=None, times=None, links=None, formats=("png", "pdf")):
    """Writes the figures of the run in `run_dir` into `out_dir` (default: the run folder) as
    NAME.png and NAME.pdf; returns the paths written. Raises BadRunFolder or MissingDependency."""
    _require_libraries()
    run = Run(run_dir)
    out_dir = run.dir if out_dir is None else os.path.abspath(out_dir)
    os.makedirs(out_dir, exist_ok=True)
    written = []
    with matplotlib.rc_context(STYLE):
        for name, fig in build_figures(run, times=times, links=links).items():
            for fmt in formats:
                path = os.path.join(out_dir, f"{name}.{fmt}")
                # No dates or versions in the files: the same run gives the same bytes.
                metadata = {"png": {"Software": None},
                            "pdf": {"Creator": None, "Producer": None, "CreationDate": None},
                            "svg": {"Creator": None, "Date": None}}[fmt]
                fig.savefig(path, format=fmt, dpi=DPI, metadata=metadata)
                written.append(path)
    return written


def _parse_times(text):
    try:
        return [float(x) for x in text.split(",") if x.strip()]
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a list of times in seconds: {text!r}") from None


def main(argv=None):
    parser = argparse.ArgumentParser(
        prog="cohort_figures.py",
        description="Figures of a finished cohort run (PNG and PDF, into the run folder).")
    parser.add_argument("run_dir", help="a folder `cohort run` wrote")
    parser.add_argument("--out", help="write the figures here instead of the run folder")
    parser.add_argument("--times", type=_parse_times,
                        help="snapshot times in seconds, comma-separated (default: the start, "
                             "the mission phases or faults or evenly spaced, the end)")
    links = parser.add_mutually_exclusive_group()
    links.add_argument("--links", dest="links", action="store_true", default=None,
                       help="draw communication links in every figure")
    links.add_argument("--no-links", dest="links", action="store_false",
                       help="draw no communication links")
    parser.add_argument("--format", action="append", choices=["png", "pdf", "svg"],
                        help="file formats (default png and pdf; repeat for more)")
    args = parser.parse_args(argv)
    try:
        written = make_figures(args.run_dir, args.out, times=args.times, links=args.links,
                               formats=tuple(args.format or ("png", "pdf")))
    except (BadRunFolder, MissingDependency) as error:
        print(f"error: {error}", file=sys.stderr)
        return 2
    for path in written:
        print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
