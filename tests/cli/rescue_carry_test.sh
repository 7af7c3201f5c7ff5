#!/usr/bin/env bash
# The rescue mission keeps the lost robots clear: they have no obstacle sensor, so those who carry
# them do (docs/scenarios.md, `mission`). From the run's own trajectory: every pair with a lost
# robot in it (lost robots with each other, with rescuers, with obstacles) keeps a body gap of at
# least 0.3 m; the two swarms' homes are max(2 * 2.5 + 2, 2.5 + 4.5 + 1) = 8 m apart, so a lost
# robot at one never hears the other swarm (4.5 m radio); and with stale messages (1 and 5 steps
# of delay) the mission still succeeds with no collision of any agent.
source "$(dirname "$0")/lib.sh"
PY=/usr/bin/python3

expect_exit 0 "rescue_mission --check" -- \
  "$COHORT" run rescue_mission --no-replay --check --quiet --out "$WORK/done"
# Past the mission's end, so the swarms have settled at their homes.
expect_exit 0 "rescue_mission until 420 s" -- "$COHORT" run rescue_mission --no-replay --quiet \
  --set stop.mission_done=false --set duration=420 --out "$WORK/run"

if $PY - "$WORK/run" <<'PYEOF'; then passes=$((passes + 1)); else failures=$((failures + 1)); fi
import csv, math, sys
run = sys.argv[1]
radius = {"ugv": 0.25, "lost": 0.2}
# The scenario's static cylinders (centre, radius); the moving one is checked by the summary.
cylinders = {"O1": (9, -5, 1.0), "O2": (19, 7, 1.2), "O3": (23, -6, 1.0), "O5": (2, 9, 0.8)}
steps = {}
for r in csv.DictReader(open(f"{run}/trajectory.csv")):
    if r["kind"] in radius:
        steps.setdefault(r["t"], []).append((r["id"], float(r["x"]), float(r["y"]), radius[r["kind"]]))
worst = (math.inf, None)
for t, bodies in steps.items():
    for i, (a, xa, ya, ra) in enumerate(bodies):
        if not a.startswith("L"):
            continue
        for b, xb, yb, rb in bodies:
            if b != a and not (b.startswith("L") and b < a):
                gap = math.hypot(xa - xb, ya - yb) - ra - rb
                worst = min(worst, (gap, f"{a}-{b} at t = {t}"))
        for o, (xo, yo, ro) in cylinders.items():
            worst = min(worst, (math.hypot(xa - xo, ya - yo) - ra - ro, f"{a}-{o} at t = {t}"))
if not worst[0] >= 0.3:
    print(f"FAIL: a lost robot came within {worst[0]:.3f} m ({worst[1]}); expected >= 0.3 m")
    sys.exit(1)
last = {}
for r in csv.DictReader(open(f"{run}/trajectory.csv")):
    if r["id"] in ("E1", "E2"):
        last[r["id"]] = (float(r["x"]), float(r["y"]))
apart = math.dist(last["E1"], last["E2"])
if abs(apart - 8.0) > 0.05:
    print(f"FAIL: the swarms' homes are {apart:.3f} m apart, expected 8 m")
    sys.exit(1)
PYEOF

# Stale messages: 0.05 s and 0.25 s of delay (1 and 5 steps), 10 seeds each.
expect_exit 0 "sweep rescue_mission with delay" -- "$COHORT" sweep rescue_mission --seeds 10 \
  --jobs 2 --grid network.delay=0.05,0.25 --out "$WORK/delay"
expect_text "20 runs \(2 grid points x 10 seeds\), 20 met every expectation, 0 did not, 0 errors; [0-9]+ runs with violations, 0 with collisions" \
  "$WORK/stdout" "every run with delay succeeds, no collision of any agent"
finish
