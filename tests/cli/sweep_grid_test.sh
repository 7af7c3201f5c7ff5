#!/usr/bin/env bash
# cohort sweep --grid: a row per grid point and seed with the grid values as columns, totals per
# point that agree with the rows (success count, Wilson interval, minimum and its seed), the same
# rows for any --jobs, and bad grids refused with exit 2 before anything runs.
source "$(dirname "$0")/lib.sh"

expect_exit 0 "grid sweep" -- "$COHORT" sweep formation_hexagon --seeds 3 --jobs 2 \
  --grid controller.k_f=1,2 --grid network.drop=0:0.2:0.1 --set duration=8 --out "$WORK/grid"
expect_text "formation_hexagon: 18 runs \(6 grid points x 3 seeds\)" "$WORK/stdout" "the one-line table"
expect_text '^  controller\.k_f=2 network\.drop=0\.1: [0-3]/3 succeeded \(95 % interval [0-9.]+ to [0-9.]+\)$' \
  "$WORK/stdout" "a line per grid point with its interval"
expect_text '^seed,controller\.k_f,network\.drop,scenario,' <(head -1 "$WORK/grid/sweep.csv") \
  "the grid values are the columns after the seed"
# The range 0:0.2:0.1 is 0, 0.1, 0.2 (not 0.30000000000000004-style noise), k_f slowest.
expect_text '^1,1,0,' <(sed -n 2p "$WORK/grid/sweep.csv") "first row: seed 1, k_f 1, drop 0"
expect_text '^3,1,0\.2,' <(sed -n 10p "$WORK/grid/sweep.csv") "row 9: seed 3, k_f 1, drop 0.2"
expect_text '^1,2,0\.1,' <(sed -n 14p "$WORK/grid/sweep.csv") "row 13: seed 1, k_f 2, drop 0.1"

# The totals against the rows, recomputed here independently.
/usr/bin/python3 - "$WORK/grid" <<'PY' >"$WORK/check" 2>&1
import csv, json, math, sys
d = sys.argv[1]
rows = list(csv.DictReader(open(f"{d}/sweep.csv")))
totals = json.load(open(f"{d}/totals.json"))
assert totals["runs"] == 18 and len(totals["points"]) == 6, totals["runs"]
assert totals["grid"] == {"controller.k_f": [1, 2], "network.drop": [0, 0.1, 0.2]}
z = 1.959963984540054
for p in totals["points"]:
    mine = [r for r in rows if r["controller.k_f"] == str(p["grid"]["controller.k_f"])
            and float(r["network.drop"]) == p["grid"]["network.drop"]]
    assert len(mine) == p["runs"] == 3
    s = sum(r["status"] == "completed" and r["expect.passed"] == "true" for r in mine)
    assert s == p["successes"], (s, p["successes"])
    n = len(mine); q = s / n
    c = (q + z * z / (2 * n)) / (1 + z * z / n)
    h = z / (1 + z * z / n) * math.sqrt(q * (1 - q) / n + z * z / (4 * n * n))
    lo = 0.0 if s == 0 else c - h
    hi = 1.0 if s == n else c + h
    assert abs(lo - p["success_interval"][0]) < 1e-12 and abs(hi - p["success_interval"][1]) < 1e-12
    m = p["metrics"]["safety.min_agent_margin"]
    values = [float(r["safety.min_agent_margin"]) for r in mine]
    assert m["min"] == min(values) and m["max"] == max(values)
    assert abs(m["mean"] - sum(values) / n) < 1e-12
    assert m["median"] == sorted(values)[1]
    if m["min"] != m["max"]:
        worst = mine[values.index(min(values))]["seed"]
        assert m["worst"] == {"seed": int(worst), "value": min(values), "is": "smallest"}, m
    e = p["metrics"]["formation.max_error"]
    errors = [float(r["formation.max_error"]) for r in mine]
    if e["min"] != e["max"]:
        assert e["worst"]["seed"] == int(mine[errors.index(max(errors))]["seed"])
        assert e["worst"]["is"] == "largest"
print("totals agree")
PY
expect_text "totals agree" "$WORK/check" "totals.json against sweep.csv"

# The same study at one job: the same rows but for wall time, the same totals.
expect_exit 0 "grid sweep, one job" -- "$COHORT" sweep formation_hexagon --seeds 3 --jobs 1 \
  --grid controller.k_f=1,2 --grid network.drop=0:0.2:0.1 --set duration=8 --out "$WORK/one"
wall=$(head -1 "$WORK/grid/sweep.csv" | tr ',' '\n' | grep -n '^wall_time_s$' | cut -d: -f1)
if diff <(cut -d, -f"$wall" --complement "$WORK/grid/sweep.csv") \
        <(cut -d, -f"$wall" --complement "$WORK/one/sweep.csv") >/dev/null &&
   cmp -s "$WORK/grid/totals.json" "$WORK/one/totals.json"; then
  passes=$((passes + 1)); else echo "FAIL: the grid sweep depends on --jobs"; failures=$((failures + 1)); fi

# Bad grids: exit 2, the grid named, nothing written.
expect_exit 2 "a value --set would refuse" -- "$COHORT" sweep formation_hexagon --seeds 2 \
  --grid controller.k_f=1,fast --out "$WORK/bad1"
expect_text '^error: --grid controller\.k_f=fast: controller\.k_f: expected a number in \(0, 10000\]' "$WORK/stderr" "bad value"
[[ ! -e "$WORK/bad1" ]] && passes=$((passes + 1)) || { echo "FAIL: a bad grid wrote files"; failures=$((failures + 1)); }
expect_exit 2 "an unknown key" -- "$COHORT" sweep formation_hexagon --seeds 2 --grid controller.kf=1,2
expect_text "unknown key 'kf'; did you mean 'k_f'" "$WORK/stderr" "unknown key with a suggestion"
expect_exit 2 "a backwards range" -- "$COHORT" sweep formation_hexagon --seeds 2 --grid network.drop=0.5:0:0.1
expect_text "^error: --grid network\.drop=0\.5:0:0\.1: network\.drop: the range's STOP must be >= START" "$WORK/stderr" "backwards range"
expect_exit 2 "no '='" -- "$COHORT" sweep formation_hexagon --seeds 2 --grid controller.k_f
expect_text "expected KEY=V1,V2" "$WORK/stderr" "no ="
expect_exit 2 "the seed as an axis" -- "$COHORT" sweep formation_hexagon --seeds 2 --grid seed=1,2
expect_text "use --seeds N and --first-seed K" "$WORK/stderr" "seed axis"
expect_exit 2 "one key twice" -- "$COHORT" sweep formation_hexagon --seeds 2 --grid controller.k_f=1 --grid controller.k_f=2
expect_text "already a grid axis" "$WORK/stderr" "twice"
expect_exit 2 "--seeds 0" -- "$COHORT" sweep formation_hexagon --seeds 0
expect_text "at least 1 \(got 0\)" "$WORK/stderr" "--seeds 0 says at least 1"
if grep -q "e+308" "$WORK/stderr"; then echo "FAIL: --seeds 0 prints the largest double"; failures=$((failures + 1)); else passes=$((passes + 1)); fi
finish
