#!/usr/bin/python3
"""The figures of a sweep (`cohort plot SWEEP_DIR`, plot/cohort_sweep_figures.py): the success
rates and intervals plotted must be those of sweep.csv, recomputed here from its rows (status
completed and expect.passed true; the Wilson score interval by its formula), the distributions
must hold every run's value, and every worst seed listed must rerun to the value named.

    sweep_figures_test.py COHORT_BINARY SCRATCH_DIR
"""

import csv
import importlib.util
import json
import math
import os
import shlex
import subprocess
import sys

COHORT = os.path.abspath(sys.argv[1])
WORK = os.path.abspath(sys.argv[2])
SOURCE = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
Z = 1.959963984540054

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


def cohort(*args):
    return subprocess.run([COHORT, *args], capture_output=True, text=True)


def wilson(s, n):
    p = s / n
    c = (p + Z * Z / (2 * n)) / (1 + Z * Z / n)
    h = Z / (1 + Z * Z / n) * math.sqrt(p * (1 - p) / n + Z * Z / (4 * n * n))
    return (0.0 if s == 0 else c - h, 1.0 if s == n else c + h)


os.makedirs(WORK, exist_ok=True)
sweep = os.path.join(WORK, "sweep")
# Few seeds and a short run; expect.max on the error makes some runs fail, so rates differ.
r = cohort("sweep", "formation_hexagon", "--seeds", "4", "--grid", "controller.k_f=0.5,1,2",
           "--grid", "controller.switching=sign,tanh", "--set", "duration=4",
           "--set", "expect.formation.final_error.max=0.3", "--out", sweep)
check(r.returncode == 0, f"sweep: exit {r.returncode}: {r.stderr.strip()}")
r = cohort("plot", sweep)
check(r.returncode == 0, f"plot SWEEP_DIR: exit {r.returncode}: {r.stderr.strip()}")
listed = [line for line in r.stdout.split("\n") if line.startswith("/")]
for name in ("success_rate.png", "success_rate.pdf", "distributions.png", "distributions.pdf",
             "worst_seeds.txt"):
    path = os.path.join(sweep, name)
    check(path in listed and os.path.isfile(path), f"plot wrote and listed {name}")
check(open(os.path.join(sweep, "success_rate.png"), "rb").read(8) == b"\x89PNG\r\n\x1a\n",
      "success_rate.png is a PNG")
check(open(os.path.join(sweep, "distributions.pdf"), "rb").read(5) == b"%PDF-",
      "distributions.pdf is a PDF")

spec = importlib.util.spec_from_file_location("cohort_sweep_figures",
                                              os.path.join(SOURCE, "plot", "cohort_sweep_figures.py"))
sf = importlib.util.module_from_spec(spec)
spec.loader.exec_module(sf)
data = sf.sweep_figure_data(sf.load_sweep(sweep))
with open(os.path.join(sweep, "sweep.csv"), newline="") as f:
    rows = list(csv.DictReader(f))


def rows_at(k_f, switching):
    return [r for r in rows if float(r["controller.k_f"]) == float(k_f)
            and r["controller.switching"] == switching]


# Success against k_f: one line per switching value, rates and intervals from the rows.
lines = dict((label, rest) for label, *rest in data["success"]["controller.k_f"])
check(set(lines) == {"switching=sign", "switching=tanh"}, f"a line per switching: {set(lines)}")
rates = set()
for switching in ("sign", "tanh"):
    x, rate, low, high = lines[f"switching={switching}"]
    check([float(v) for v in x] == [0.5, 1.0, 2.0], f"{switching}: x = the k_f values ({x})")
    for k, k_f in enumerate((0.5, 1, 2)):
        mine = rows_at(k_f, switching)
        s = sum(r["status"] == "completed" and r["expect.passed"] == "true" for r in mine)
        lo, hi = wilson(s, len(mine))
        rates.add(s)
        check(len(mine) == 4 and abs(rate[k] - s / 4) < 1e-12,
              f"{switching} k_f={k_f}: rate {rate[k]} vs rows {s}/4")
        check(abs(low[k] - lo) < 1e-12 and abs(high[k] - hi) < 1e-12,
              f"{switching} k_f={k_f}: interval [{low[k]}, {high[k]}] vs [{lo}, {hi}]")
check(len(rates) > 1, f"the study has differing success counts ({rates})")
# The plotted line is the data (read back from the artist by its gid).
figures = sf.build_sweep_figures(sf.load_sweep(sweep))
plotted = {l.get_gid(): l for ax in figures["success_rate"].axes for l in ax.lines if l.get_gid()}
line = plotted.get("success:controller.k_f:switching=tanh")
check(line is not None and list(line.get_ydata()) == list(lines["switching=tanh"][1]),
      "the success line drawn is the data")

# Distributions: every run's value at its grid point.
per_point = dict(data["distributions"]["formation.final_error"])
mine = sorted(float(r["formation.final_error"]) for r in rows_at(2, "tanh"))
check(sorted(per_point["k_f=2, switching=tanh"]) == mine, "distribution of k_f=2, tanh")
dots = {l.get_gid(): l for ax in figures["distributions"].axes for l in ax.lines if l.get_gid()}
drawn = dots.get("values:formation.final_error:k_f=2, switching=tanh")
check(drawn is not None and sorted(drawn.get_ydata()) == mine, "the dots drawn are the runs")

# The worst seeds: each line's command reruns that run and gives the value named.
worst = open(os.path.join(sweep, "worst_seeds.txt")).read().strip().split("\n")
check(len(worst) >= 6, f"worst seeds listed ({len(worst)})")
line = next(l for l in worst if "safety.min_agent_margin" in l)
command = shlex.split(line.split(": ", 2)[2])
check(command[:3] == ["cohort", "run", "formation_hexagon"], f"a rerun command: {command}")
rerun = os.path.join(WORK, "rerun")
r = cohort(*command[1:], "--set", "duration=4", "--set", "expect.formation.final_error.max=0.3",
           "--out", rerun, "--quiet", "--no-replay")
check(r.returncode == 0, f"rerun: {r.stderr.strip()}")
value = float(line.split("smallest ")[1].split(" ")[0])
got = json.load(open(os.path.join(rerun, "summary.json")))["safety"]["min_agent_margin"]
check(abs(got - value) <= 5e-4 * abs(value), f"the rerun's margin {got} is the one listed {value}")
check(all(math.isclose(min(float(r["safety.min_agent_margin"]) for r in rows_at(*point)),
                       float(next(l for l in worst if l.startswith(f"k_f={point[0]}, switching={point[1]}: safety.min_agent_margin"))
                             .split("smallest ")[1].split(" ")[0]), rel_tol=5e-4)
          for point in (("0.5", "sign"), ("2", "tanh"))),
      "the worst margin listed is the rows' minimum")

# A folder that is neither: exit 2 with the fix.
os.makedirs(os.path.join(WORK, "half"), exist_ok=True)
open(os.path.join(WORK, "half", "sweep.csv"), "w").write("seed\n")
r = cohort("plot", os.path.join(WORK, "half"))
check(r.returncode == 2 and "no totals.json" in r.stderr, f"half a sweep: {r.returncode} {r.stderr}")
r = cohort("plot", sweep, "--times", "1")
check(r.returncode == 2 and "sweep" in r.stderr, "--times on a sweep is refused")

print(f"{passes} passed, {failures} failed")
sys.exit(1 if failures else 0)
