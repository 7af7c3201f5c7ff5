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
check_files(cf, sine, figures, {"trajectories", "snapshots", "errors", "safety"})
check_series(cf, sine, figures)
check(cf.snapshot_times(run) == [0.0, 3.0, 5.0, 8.0],
      f"sine: snapshot times {cf.snapshot_times(run)}")
hulls = [g for g in lines_by_gid(figures["snapshots"]) if g.startswith("hull:")]
check(len(hulls) == 4, f"sine: a leaders' hull in each of the 4 snapshots ({hulls})")
written = cf.make_figures(sine, os.path.join(WORK, "sine-svg"), formats=("svg",))
check(len(written) == 4 and all(open(p).read(200).lstrip().startswith("<?xml") for p in written),
      "SVG figures on request")

# ---- rescue_mission, shortened, figures by `cohort plot`: the 3D view and the phase events

rescue = os.path.join(WORK, "rescue")
r = cohort("run", "rescue_mission", "--set", "duration=100", "--out", rescue, "--quiet")
check(r.returncode == 0, f"run rescue_mission: exit {r.returncode}: {r.stderr.strip()}")
r = cohort("plot", rescue)
check(r.returncode == 0, f"plot: exit {r.returncode}: {r.stderr.strip()}")
listed = r.stdout.split()
check(len(listed) == 10 and all(os.path.isfile(p) for p in listed),
      f"plot lists the 10 files it wrote: {listed}")
run = cf.load_run(rescue)
figures = cf.build_figures(run)
check_files(cf, rescue, figures, {"trajectories", "snapshots", "trajectories_3d", "errors",
                                  "safety"})
check_series(cf, rescue, figures)
events = lines_by_gid(figures["errors"])
check("event:phase:4.65" in events and "event:phase:82.7" in events,
      f"rescue: the search and rescue phases are marked ({[g for g in events if 'event' in g]})")
check(cf.snapshot_times(run)[:3] == [0.0, 4.65, 82.7],
      f"rescue: snapshots at the phases ({cf.snapshot_times(run)})")
drawn = {p.get_gid(): p for p in figures["trajectories"].axes[0].patches if p.get_gid()}
check(all(f"obstacle:{o['id']}" in drawn for o in run.obstacles) and len(run.obstacles) == 6,
      f"rescue: the 6 obstacles are drawn ({sorted(drawn)})")
check(abs(drawn["obstacle:O2"].get_radius() - 1.2) < 1e-12, "rescue: O2 to scale (r = 1.2 m)")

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
