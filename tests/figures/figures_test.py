#!/usr/bin/python3
"""The figures: `cohort run --plots` and `cohort plot` on a short formation_containment_sine and
a shortened rescue_mission (3D). Every figure file must be a valid PNG / PDF of the figure's
size, and the series plotted must be the run's data, read back from the matplotlib artists (not
the pixels) and compared with metrics.csv, agent_metrics.csv and trajectory.csv read here
independently. Bad folders and a missing matplotlib must exit 2 with a clear message.

    figures_test.py COHORT_BINARY SCRATCH_DIR
"""

import csv
import math
import os
import re
import struct
import subprocess
import sys
import zlib

COHORT = os.path.abspath(sys.argv[1])
WORK = os.path.abspath(sys.argv[2])
PYTHON = os.environ.get("COHORT_PYTHON", "/usr/bin/python3")

failures = 0
passes = 0


def check(ok, what):
    global failures, passes
    if ok:
        passes += 1
    else:
        failures += 1
        print(f"FAIL: {what}")
    return ok


def cohort(*args, env=None):
    full = dict(os.environ)
    full.update(env or {})
    return subprocess.run([COHORT, *args], capture_output=True, text=True, env=full)


def columns(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return {name: [r[k] for r in rows[1:]] for k, name in enumerate(rows[0])}


def numbers(cells):
    return [float(c) if c else math.nan for c in cells]


def same(a, b, rel=1e-12, what=""):
    """Equal sequences of floats (NaN equals NaN)."""
    a, b = list(a), list(b)
    if len(a) != len(b):
        return check(False, f"{what}: {len(a)} values plotted, {len(b)} in the file")
    for k, (x, y) in enumerate(zip(a, b)):
        if math.isnan(x) and math.isnan(y):
            continue
        if not abs(x - y) <= rel * max(1.0, abs(y)):
            return check(False, f"{what}: value {k} plotted {x!r}, file {y!r}")
    return check(True, what)


def png_size(path):
    with open(path, "rb") as f:
        data = f.read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        return None
    length, kind = struct.unpack(">I4s", data[8:16])
    if kind != b"IHDR" or length != 13:
        return None
    width, height = struct.unpack(">II", data[16:24])
    crc = struct.unpack(">I", data[29:33])[0]
    if zlib.crc32(data[12:29]) != crc or not data.endswith(b"IEND\xaeB`\x82"):
        return None
    return width, height


def pdf_box(path):
    with open(path, "rb") as f:
        data = f.read()
    if not data.startswith(b"%PDF-1.") or not data.rstrip().endswith(b"%%EOF"):
        return None
    if b"trailer" not in data or b"startxref" not in data:
        return None
    boxes = re.findall(rb"/MediaBox \[ *([0-9.]+) ([0-9.]+) ([0-9.]+) ([0-9.]+) *\]", data)
    if len(boxes) != 1:
        return None
    return float(boxes[0][2]), float(boxes[0][3])


def import_module():
    share = os.path.join(os.path.dirname(os.path.dirname(COHORT)), "share", "cohort")
    sys.path.insert(0, share)
    import cohort_figures  # noqa: E402  (the copy the binary runs)

    return cohort_figures


def lines_by_gid(fig):
    out = {}
    for ax in fig.axes:
        for line in ax.get_lines():
            if line.get_gid():
                out[line.get_gid()] = line
    return out


def peak_time(metrics):
    """The largest formation error after the group formed (first at twice its median over the
    second half), read from metrics.csv here: (t, value)."""
    t = numbers(metrics["t"])
    e = numbers(metrics["formation_error"])
    late = sorted(v for v in e[len(e) // 2:] if not math.isnan(v))
    median = late[len(late) // 2] if len(late) % 2 else 0.5 * (late[len(late) // 2 - 1] +
                                                                 late[len(late) // 2])
    start = next(k for k, v in enumerate(e) if not math.isnan(v) and v <= 2 * median)
    k = max(range(start, len(e)), key=lambda j: -math.inf if math.isnan(e[j]) else e[j])
    return t[k], e[k]


def check_times(run, times, what):
    """Snapshot times: sorted, each a trajectory sample's, none within 2 % of the run of
    another (no two alike)."""
    samples = set(float(x) for x in run.t_traj)
    check(times == sorted(times) and all(t in samples for t in times),
          f"{what}: snapshot times {times} are sorted trajectory samples")
    gaps = [b - a for a, b in zip(times, times[1:])]
    check(all(g > 0.02 * run.duration for g in gaps), f"{what}: no two snapshots alike {times}")


def agg_renderer(fig):
    """The figure laid out and drawn by an Agg canvas, whose renderer measures text."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    if not isinstance(fig.canvas, FigureCanvasAgg):
        FigureCanvasAgg(fig)
    fig.canvas.draw()
    return fig.canvas.get_renderer()


def display_boxes(fig, prefix):
    """Window extents of the annotations whose gid starts with `prefix` (after a draw)."""
    import matplotlib.text
    renderer = agg_renderer(fig)
    out = []
    for ax in fig.axes:
        for text in ax.texts:
            gid = text.get_gid() or ""
            if gid.startswith(prefix):
                # The text's own box (an Annotation's extent also holds its leader line).
                box = matplotlib.text.Text.get_window_extent(text, renderer)
                out.append((gid, box, text))
    return out


def check_labels_clear(run, fig, what):
    """Ids and snapshot-time labels of the trajectories figure: one id per agent, anchored at the
    end of its path; no label covers an agent marker at a snapshot time or another label."""
    ax = fig.axes[0]
    boxes = display_boxes(fig, "id:") + display_boxes(fig, "time:")
    ids = {gid[3:]: text for gid, _, text in boxes if gid.startswith("id:")}
    check(sorted(ids) == sorted(run.ids), f"{what}: an id label per agent ({sorted(ids)})")
    worst = 0.0
    for a, text in ids.items():
        end = run.pos[-1, run.index[a], :2]
        worst = max(worst, abs(text.xy[0] - end[0]) + abs(text.xy[1] - end[1]))
    check(worst < 1e-9, f"{what}: id labels point at the ends of the paths ({worst})")
    import numpy as np
    ks = [run.sample(t) for t in cf.snapshot_times(run)]
    markers = ax.transData.transform(run.pos[ks][:, :, :2].reshape(-1, 2))
    covered = []
    for gid, box, _ in boxes:
        box = box.padded(-0.5)  # a marker's centre on the very edge is not under the text
        inside = [(x, y) for x, y in markers if box.x0 < x < box.x1 and box.y0 < y < box.y1]
        if inside:
            covered.append(gid)
    check(not covered, f"{what}: labels over agent markers: {covered}")
    overlaps = [(a, b) for n, (a, ba, _) in enumerate(boxes) for b, bb, _ in boxes[n + 1:]
                if ba.overlaps(bb)]
    check(not overlaps, f"{what}: labels over each other: {overlaps}")


def check_legends_and_axes(cf, fig, what):
    """Every panel's legend lies outside its axes and names each line in the line's colour; a
    log error axis reaches below the smallest sample of every line drawn."""
    from matplotlib.colors import to_rgba
    renderer = agg_renderer(fig)
    for ax in fig.axes:
        legend = ax.get_legend()
        if legend is None:
            continue
        inside = legend.get_window_extent(renderer).overlaps(ax.get_window_extent(renderer))
        check(not inside, f"{what}: the legend of '{ax.get_title()}' covers its axes")
        lines = {l.get_label(): l for l in ax.get_lines()}
        for handle, text in zip(legend.legend_handles if hasattr(legend, "legend_handles")
                                else legend.legendHandles, legend.get_texts()):
            line = lines.get(text.get_text())
            if line is None or not hasattr(handle, "get_color"):
                continue
            check(to_rgba(handle.get_color()) == to_rgba(line.get_color()),
                  f"{what}: legend '{text.get_text()}' colour {handle.get_color()} vs line "
                  f"{line.get_color()}")
        if ax.get_yscale() in ("log", "symlog"):
            low = min((min((v for v in l.get_ydata() if not math.isnan(v)), default=math.inf)
                       for l in ax.get_lines() if (l.get_gid() or "").startswith(("agent:", "metrics:"))),
                      default=math.inf)
            floor = ax.get_ylim()[0]
            check(floor <= low, f"{what}: log axis floor {floor} above the smallest sample {low}")


def check_files(cf, run_dir, figures, expected):
    """Every figure of `figures` was written as a PNG and a PDF of its size."""
    names = set(figures)
    check(names == set(expected), f"{run_dir}: figures {sorted(names)}, expected {sorted(expected)}")
    for name, fig in figures.items():
        w_in, h_in = fig.get_size_inches()
        check(abs(w_in - cf.COLUMN_WIDTH) < 1e-3 or abs(w_in - cf.PAGE_WIDTH) < 1e-3,
              f"{name}: {w_in} in wide, not a column or page width")
        png = os.path.join(run_dir, f"{name}.png")
        size = png_size(png) if os.path.isfile(png) else None
        check(size == (round(w_in * cf.DPI), round(h_in * cf.DPI)),
              f"{png}: PNG size {size}, expected {(round(w_in * cf.DPI), round(h_in * cf.DPI))}")
        pdf = os.path.join(run_dir, f"{name}.pdf")
        box = pdf_box(pdf) if os.path.isfile(pdf) else None
        check(box is not None and abs(box[0] - w_in * 72) < 0.01 and abs(box[1] - h_in * 72) < 0.01,
              f"{pdf}: PDF page {box}, expected {(w_in * 72, h_in * 72)} pt")


def check_series(cf, run_dir, figures):
    """The plotted series are the run's data."""
    metrics = columns(os.path.join(run_dir, "metrics.csv"))
    t = numbers(metrics["t"])
    errors = lines_by_gid(figures["errors"])
    for key in ("formation_error", "containment_error"):
        line = errors.get(f"metrics:{key}")
        if check(line is not None, f"{run_dir}: errors figure plots {key}"):
            same(line.get_xdata(), t, what=f"{key}: time axis")
            same(line.get_ydata(), numbers(metrics[key]), what=f"{key}: group norm")
    safety = lines_by_gid(figures["safety"])
    for key in ("min_obstacle_margin", "min_agent_margin"):
        values = numbers(metrics[key])
        if all(math.isnan(v) for v in values):
            check(f"metrics:{key}" not in safety, f"{key}: no panel without data")
            continue
        line = safety.get(f"metrics:{key}")
        if check(line is not None, f"{run_dir}: safety figure plots {key}"):
            same(line.get_xdata(), t, what=f"{key}: time axis")
            same(line.get_ydata(), values, what=f"{key}: margin")
    check("zero" in safety and list(safety["zero"].get_ydata()) == [0, 0],
          "safety figure draws the zero line")

    # Each agent's line is its agent_metrics.csv rows; their squares add up to the group norm.
    per = columns(os.path.join(run_dir, "agent_metrics.csv"))
    traj = columns(os.path.join(run_dir, "trajectory.csv"))
    t_traj = sorted({float(v) for v in traj["t"]})
    by_t = {}
    for key in ("formation_error", "containment_error"):
        rows = {}
        for ti, who, v in zip(numbers(per["t"]), per["id"], numbers(per[key])):
            if not math.isnan(v):
                rows.setdefault(who, {})[ti] = v
                by_t.setdefault((key, ti), 0.0)
                by_t[(key, ti)] += v * v
        drawn = [g for g in errors if g.startswith("agent:") and g.endswith(f":{key}")]
        check(len(drawn) == len(rows), f"{key}: {len(drawn)} agent lines for {len(rows)} agents")
        for who, series in rows.items():
            line = errors.get(f"agent:{who}:{key}")
            if not check(line is not None, f"{key}: a line for {who}"):
                continue
            x, y = line.get_xdata(), line.get_ydata()
            plotted = {xi: yi for xi, yi in zip(x, y) if not math.isnan(yi)}
            same(sorted(plotted), sorted(series), what=f"{key} {who}: times")
            same([plotted[k] for k in sorted(plotted)], [series[k] for k in sorted(series)],
                 what=f"{key} {who}: values")
        index = {v: k for k, v in enumerate(t)}
        worst = 0.0
        for ti in t_traj:
            norm = float(metrics[key][index[ti]] or 0.0)
            total = math.sqrt(by_t.get((key, ti), 0.0))
            worst = max(worst, abs(total - norm) / max(1e-9, norm))
        check(worst < 1e-9, f"{key}: agent terms add up to metrics.csv (worst {worst:.2e})")

    # Paths: every agent's trail is its trajectory.csv rows.
    xs, ys, zs = numbers(traj["x"]), numbers(traj["y"]), numbers(traj["z"])
    path = {}
    for who, x, y, z in zip(traj["id"], xs, ys, zs):
        path.setdefault(who, []).append((x, y, z))
    trails = lines_by_gid(figures["trajectories"])
    for who, p in path.items():
        line = trails.get(f"trail:{who}")
        if check(line is not None, f"trajectories: a path for {who}"):
            same(line.get_xdata(), [q[0] for q in p], what=f"path {who}: x")
            same(line.get_ydata(), [q[1] for q in p], what=f"path {who}: y")
    if "trajectories_3d" in figures:
        trails3 = lines_by_gid(figures["trajectories_3d"])
        for who, p in path.items():
            line = trails3.get(f"trail:{who}")
            if check(line is not None, f"3D: a path for {who}"):
                x, y, z = line.get_data_3d()
                same(z, [q[2] for q in p], what=f"3D path {who}: z")


# ---- a short formation_containment_sine, figures by `run --plots`

sine = os.path.join(WORK, "sine")
r = cohort("run", "formation_containment_sine", "--set", "duration=8", "--out", sine, "--quiet",
           "--plots")
check(r.returncode == 0, f"run --plots: exit {r.returncode}: {r.stderr.strip()}")
check(r.stdout == "", f"run --plots --quiet prints nothing: {r.stdout!r}")
cf = import_module()
run = cf.load_run(sine)
figures = cf.build_figures(run)
check_files(cf, sine, figures, {"trajectories", "snapshots", "graph", "errors", "safety"})
check_series(cf, sine, figures)
times = cf.snapshot_times(run)
check_times(run, times, "sine")
check(times[0] == 0.0 and times[-1] == 8.0 and len(times) == 4, f"sine: snapshot times {times}")
hulls = [g for g in lines_by_gid(figures["snapshots"]) if g.startswith("hull:")]
check(len(hulls) == 4, f"sine: a leaders' hull in each of the 4 snapshots ({hulls})")
check_labels_clear(run, figures["trajectories"], "sine")
check_legends_and_axes(cf, figures["errors"], "sine errors")
check_legends_and_axes(cf, figures["safety"], "sine safety")
# The graph (report Fig 8): an arrow per link at t = 0 of links.csv, and nothing else.
links0 = {(r, s_) for t_, r, s_, up in zip(*[columns(os.path.join(sine, "links.csv"))[k]
                                             for k in ("t", "receiver", "sender", "up")])
          if float(t_) == 0.0 and up == "1"}
arrows = {p.get_gid() for p in figures["graph"].axes[0].patches if p.get_gid()}
check(arrows == {f"edge:{r}:{s_}" for r, s_ in links0} and len(links0) == 12,
      f"sine: the graph's arrows are links.csv at t = 0 ({sorted(arrows)})")
written = cf.make_figures(sine, os.path.join(WORK, "sine-svg"), formats=("svg",))
check(len(written) == 5 and all(open(p).read(200).lstrip().startswith("<?xml") for p in written),
      "SVG figures on request")

# ---- rescue_mission, shortened, figures by `cohort plot`: the 3D view and the phase events

rescue = os.path.join(WORK, "rescue")
r = cohort("run", "rescue_mission", "--set", "duration=100", "--out", rescue, "--quiet")
check(r.returncode == 0, f"run rescue_mission: exit {r.returncode}: {r.stderr.strip()}")
r = cohort("plot", rescue)
check(r.returncode == 0, f"plot: exit {r.returncode}: {r.stderr.strip()}")
listed = r.stdout.split()
check(len(listed) == 12 and all(os.path.isfile(p) for p in listed),
      f"plot lists the 12 files it wrote: {listed}")
run = cf.load_run(rescue)
figures = cf.build_figures(run)
check_files(cf, rescue, figures, {"trajectories", "snapshots", "trajectories_3d", "graph",
                                  "errors", "safety"})
check_series(cf, rescue, figures)
events = lines_by_gid(figures["errors"])
check("event:phase:4.65" in events and "event:phase:83.35" in events,
      f"rescue: the search and rescue phases are marked ({[g for g in events if 'event' in g]})")
times = cf.snapshot_times(run)
check_times(run, times, "rescue")
# Each phase has a snapshot, or one within 2 % of the run (4.65 s is that close to 0 s).
check(all(any(abs(t - p) <= 2.0 for t in times) for p in (4.65, 83.35)) and
      any(abs(t - 83.35) < 1e-9 for t in times),
      f"rescue: snapshots at the phases ({times})")
check_labels_clear(run, figures["trajectories"], "rescue")
check_legends_and_axes(cf, figures["errors"], "rescue errors")
check_legends_and_axes(cf, figures["safety"], "rescue safety")
errors_ax = figures["errors"].axes[0]
low = min(v for l in errors_ax.get_lines() if (l.get_gid() or "").startswith("agent:")
          for v in l.get_ydata() if not math.isnan(v))
check(low < 1e-3 and errors_ax.get_ylim()[0] <= low,
      f"rescue: per-agent formation errors down to {low} m all on the axis "
      f"(floor {errors_ax.get_ylim()[0]})")
# The graph: the lost robots hear no one at t = 0; their range links come later (dotted).
later = {p.get_gid() for p in figures["graph"].axes[0].patches
         if (p.get_gid() or "").endswith(":later")}
check(any(g.startswith("edge:L2:") for g in later) and
      not any(g.startswith(("edge:L1:", "edge:L2:", "edge:L3:")) and not g.endswith(":later")
              for g in {p.get_gid() for p in figures["graph"].axes[0].patches if p.get_gid()}),
      f"rescue: the lost robots hear no one at t = 0, L2 later ({later})")
drawn = {p.get_gid(): p for p in figures["trajectories"].axes[0].patches if p.get_gid()}
check(all(f"obstacle:{o['id']}" in drawn for o in run.obstacles) and len(run.obstacles) == 6,
      f"rescue: the 6 obstacles are drawn ({sorted(drawn)})")
check(abs(drawn["obstacle:O2"].get_radius() - 1.2) < 1e-12, "rescue: O2 to scale (r = 1.2 m)")

# ---- heart_formation: a snapshot at the largest deformation (report Fig 21)

heart = os.path.join(WORK, "heart")
r = cohort("run", "heart_formation", "--out", heart, "--quiet")
check(r.returncode == 0, f"run heart_formation: exit {r.returncode}: {r.stderr.strip()}")
run = cf.load_run(heart)
times = cf.snapshot_times(run)
check_times(run, times, "heart")
t_peak, e_peak = peak_time(columns(os.path.join(heart, "metrics.csv")))
step = run.scene["dt"] * run.scene["trajectory_every"]
check(4.5 < e_peak < 5.0 and 60 < t_peak < 70 and
      any(abs(t - t_peak) <= step / 2 + 1e-9 for t in times),
      f"heart: a snapshot at the {e_peak:.3g} m peak at {t_peak} s ({times})")
figures = {"snapshots": cf.figure_snapshots(run, times)}  # only the figure checked: faster
titles = [ax.get_title(loc="left") for ax in figures["snapshots"].axes]
check(any("largest deformation, 4.69 m" in t for t in titles), f"heart: the panel says so {titles}")

# ---- reconfiguration: a failed agent's links go down in links.csv, and are not drawn

reconf = os.path.join(WORK, "reconf")
r = cohort("run", "reconfiguration", "--out", reconf, "--quiet")
check(r.returncode == 0, f"run reconfiguration: exit {r.returncode}: {r.stderr.strip()}")
run = cf.load_run(reconf)
check_times(run, cf.snapshot_times(run), "reconfiguration")
faults = {e["agent"]: e["t"] for e in run.scene["events"] if e["event"] == "fault"}
check(sorted(faults) == ["F2", "F4"], f"reconfiguration: faults {faults}")
lk = columns(os.path.join(reconf, "links.csv"))
up = set()
late_up = []
went = {a: set() for a in faults}
for t_, rec, snd, flag in zip(lk["t"], lk["receiver"], lk["sender"], lk["up"]):
    t_ = float(t_)
    if flag == "1":
        up.add((rec, snd))
        for a, at in faults.items():
            if a in (rec, snd) and t_ >= at:
                late_up.append((t_, rec, snd))
    else:
        up.discard((rec, snd))
        for a, at in faults.items():
            if a in (rec, snd) and at <= t_ <= at + step + 1e-9:
                went[a].add((rec, snd))
check(not late_up, f"reconfiguration: links of failed agents come up after the fault: {late_up}")
check(not any(a in pair for pair in up for a in faults),
      f"reconfiguration: failed agents' links still up at the end: {sorted(up)}")
check(all(len(w) >= 4 for w in went.values()),
      f"reconfiguration: each failed agent's links go at its fault ({went})")
figures = {"snapshots": cf.figure_snapshots(run, cf.snapshot_times(run))}
for ax in figures["snapshots"].axes:
    for c in ax.collections:
        gid = c.get_gid() or ""
        if gid.startswith("links:") and float(gid[6:]) >= min(faults.values()):
            drawn = len(c.get_segments())
            expected = len(run.links_at(float(gid[6:])))
            check(drawn == expected and all(a not in p for p in run.links_at(float(gid[6:]))
                                            for a in faults),
                  f"reconfiguration: {drawn} links drawn at {gid}, none to a failed agent")

# ---- apf_single_agent: the goal is drawn where scene.json puts it

apf = os.path.join(WORK, "apf")
r = cohort("run", "apf_single_agent", "--set", "duration=5", "--out", apf, "--quiet")
check(r.returncode == 0, f"run apf_single_agent: exit {r.returncode}: {r.stderr.strip()}")
run = cf.load_run(apf)
figures = {"trajectories": cf.figure_trajectories(run, cf.snapshot_times(run))}
goals = {l.get_gid(): l for l in figures["trajectories"].axes[0].get_lines()
         if (l.get_gid() or "").startswith("goal:")}
scene_goals = {a["id"]: a["goal"] for a in run.scene["agents"] if a["goal"] is not None}
check(len(scene_goals) == 1 and all(
    f"goal:{a}" in goals and list(goals[f"goal:{a}"].get_xdata()) == [g[0]] and
    list(goals[f"goal:{a}"].get_ydata()) == [g[1]] for a, g in scene_goals.items()),
    f"apf: the goal drawn at {scene_goals} ({sorted(goals)})")

# --times and --out
r = cohort("plot", rescue, "--times", "0,50", "--out", os.path.join(WORK, "times"), "--quiet")
check(r.returncode == 0 and os.path.isfile(os.path.join(WORK, "times", "snapshots.png")),
      f"plot --times --out: exit {r.returncode}: {r.stderr.strip()}")
r = cohort("plot", rescue, "--times", "500", "--quiet")
check(r.returncode == 2 and "outside the run" in r.stderr, f"a time past the end: {r.stderr!r}")

# ---- bad folders and missing libraries: exit 2 and say so

r = cohort("plot", os.path.join(WORK, "no-such-run"))
check(r.returncode == 2 and "no such run folder" in r.stderr, f"missing folder: {r.stderr!r}")
empty = os.path.join(WORK, "empty")
os.makedirs(empty, exist_ok=True)
r = cohort("plot", empty)
check(r.returncode == 2 and "not a finished run folder: no summary.json" in r.stderr,
      f"folder without a run: {r.stderr!r}")
r = cohort("plot", sine, env={"COHORT_PYTHON": os.path.join(WORK, "no-python")})
check(r.returncode == 2 and "cannot run" in r.stderr and "python3-matplotlib" in r.stderr,
      f"missing python: {r.stderr!r}")
bare = os.path.join(WORK, "python-without-site")  # a Python that cannot see matplotlib
with open(bare, "w") as f:
    f.write(f'#!/bin/sh\nexec {PYTHON} -S "$@"\n')
os.chmod(bare, 0o755)
r = cohort("plot", sine, env={"COHORT_PYTHON": bare})
check(r.returncode == 2 and "python3-matplotlib" in r.stderr, f"missing matplotlib: {r.stderr!r}")
r = cohort("run", "formation_square", "--out", os.path.join(WORK, "square"), "--quiet",
           "--plots", env={"COHORT_PYTHON": bare})
check(r.returncode == 2 and os.path.isfile(os.path.join(WORK, "square", "summary.json")),
      f"run --plots without matplotlib: exit {r.returncode}, the run's results kept")

print(f"{passes} passed, {failures} failed")
sys.exit(1 if failures else 0)
