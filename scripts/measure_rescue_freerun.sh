#!/usr/bin/env bash
# Measures the rescue mission free-running over DDS (docs/distributed.md, "The rescue mission
# running free"): RUNS runs of `cohort launch rescue_mission --rate RATE`, JOBS at a time, each in
# a network namespace of its own (`unshare -n`, loopback only), so runs never hear each other and
# nothing leaves the machine. Prints one line per run and, last, one JSON line with the totals
# (runs, successes, runs with 0 collisions, collisions per run, the collision pairs, and the
# command staleness of every run: mean / p99 / max steps). A run exits 1 when an expectation of
# the scenario failed (`--check`).
#
# Usage: scripts/measure_rescue_freerun.sh [--runs N] [--rate R] [--jobs J] [--out DIR]
#                                          [--scenario S] [--set KEY=VALUE]... [--summarise]
# --summarise: start nothing, only summarise the RUNS runs already in --out.
# Needs root (for unshare -n) and a build (scripts/build.sh); COHORT= picks another binary. A run
# lasts the mission's simulated time / RATE of wall time (about 330 s at 1x); runs go in parallel,
# but each (the world and 17 agent processes at 20 Hz) takes about a third of a core at 1x, and
# more at once than the machine has room for makes every command staler (docs/distributed.md).
set -euo pipefail
cd "$(dirname "$0")/.."
COHORT=${COHORT:-build/bin/cohort}
RUNS=20
RATE=1
JOBS=3
OUT=
SCENARIO=rescue_mission
SUMMARISE=0
sets=()
while [[ $# -gt 0 ]]; do
  case $1 in
    --runs) RUNS=$2; shift 2 ;;
    --rate) RATE=$2; shift 2 ;;
    --jobs) JOBS=$2; shift 2 ;;
    --out) OUT=$2; shift 2 ;;
    --scenario) SCENARIO=$2; shift 2 ;;
    --set) sets+=(--set "$2"); shift 2 ;;
    --summarise) SUMMARISE=1; shift ;;
    -h | --help) sed -n '2,15p' "$0"; exit 0 ;;
    *) echo "measure_rescue_freerun.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
[[ $RUNS =~ ^[1-9][0-9]*$ && $JOBS =~ ^[1-9][0-9]*$ ]] ||
  { echo "measure_rescue_freerun.sh: --runs and --jobs take a positive whole number" >&2; exit 2; }
[[ -x $COHORT ]] || { echo "measure_rescue_freerun.sh: no $COHORT (build first: scripts/build.sh)" >&2; exit 2; }
command -v unshare >/dev/null && command -v ip >/dev/null ||
  { echo "measure_rescue_freerun.sh: needs unshare (util-linux) and ip (iproute2)" >&2; exit 2; }
OUT=${OUT:-out/measure-rescue-freerun/rate-$RATE}
mkdir -p "$OUT"
COHORT=$(realpath "$COHORT")
OUT=$(realpath "$OUT")

# one K: run K in a namespace of its own; its exit code goes to run-K.code.
one() {
  local dir="$OUT/run-$1"
  rm -rf "$dir"
  local code=0
  unshare -n bash -c 'ip link set lo up && exec "$@"' run "$COHORT" launch "$SCENARIO" \
    --rate "$RATE" --out "$dir" --quiet --check "${sets[@]}" >"$OUT/run-$1.log" 2>&1 || code=$?
  echo "$code" >"$OUT/run-$1.code"
}

running=0
((SUMMARISE)) && RUNS_TO_START=0 || RUNS_TO_START=$RUNS
for k in $(seq 1 "$RUNS_TO_START"); do
  one "$k" &
  running=$((running + 1))
  if ((running >= JOBS)); then wait -n || true; running=$((running - 1)); fi
done
wait

/usr/bin/python3 - "$OUT" "$RUNS" "$RATE" "$SCENARIO" <<'PY'
import json, os, sys
out, runs, rate, scenario = sys.argv[1], int(sys.argv[2]), float(sys.argv[3]), sys.argv[4]
rows = []
def fmt(x):
    return "-" if x is None else f"{x:.3f}"
for k in range(1, runs + 1):
    path = os.path.join(out, f"run-{k}", "summary.json")
    code = open(os.path.join(out, f"run-{k}.code")).read().strip()
    if not os.path.exists(path):
        rows.append({"run": k, "exit": int(code), "status": "no summary"}); continue
    s = json.load(open(path))
    st = s.get("dds", {}).get("command_staleness_steps") or {}
    row = {"run": k, "exit": int(code), "status": s.get("status"),
           "success": bool((s.get("mission") or {"success": True}).get("success")),
           "rescued": (s.get("mission") or {}).get("rescued"),
           "collisions": s.get("safety", {}).get("collisions"),
           "pairs": ["-".join(p) if isinstance(p, list) else p
                     for p in s.get("safety", {}).get("collision_pairs", [])],
           "min_agent_margin": s.get("safety", {}).get("min_agent_margin"),
           "min_obstacle_margin": s.get("safety", {}).get("min_obstacle_margin"),
           "obstacle_violations": s.get("safety", {}).get("obstacle_violations"),
           "agent_violations": s.get("safety", {}).get("agent_violations"),
           "filter_active": s.get("safety", {}).get("filter_active"),
           "filter_infeasible": s.get("safety", {}).get("filter_infeasible"),
           "filter_relaxed": s.get("safety", {}).get("filter_relaxed"),
           "expired_agent_steps": s.get("dds", {}).get("agent_steps_command_expired"),
           "reason": s.get("reason"),
           "staleness_steps": {x: st.get(x) for x in ("mean", "p99", "max")},
           "t_end": s.get("t_end", s.get("duration"))}
    rows.append(row)
    print(f"run {k}: exit {code}, {row['status']}, success {row['success']}, rescued {row['rescued']}, "
          f"collisions {row['collisions']} {row['pairs']}, min margin agents "
          f"{fmt(row['min_agent_margin'])} / obstacles {fmt(row['min_obstacle_margin'])} m, staleness "
          f"mean / p99 / max {st.get('mean', float('nan')):.3g} / {st.get('p99')} / {st.get('max')} steps, "
          f"violations (5) {row['obstacle_violations']} (6) {row['agent_violations']}, "
          f"expired agent-steps {row['expired_agent_steps']}, relaxed {row['filter_relaxed']}"
          + (f", reason: {row['reason']}" if row['status'] != 'completed' and row['reason'] else ""))
ok = [r for r in rows if "success" in r]
total = {"scenario": scenario, "rate": rate, "runs": runs,
         "successes": sum(1 for r in ok if r["success"] and r["status"] == "completed"),
         "expectations_met": sum(1 for r in rows if r["exit"] == 0),
         "zero_collision_runs": sum(1 for r in ok if r["collisions"] == 0),
         "collisions_per_run": [r.get("collisions") for r in rows],
         "collision_pairs": sorted({p for r in ok for p in r["pairs"]}),
         # (5)/(6) broken (the margin d_safe entered) by any agent, and the filter's own record.
         "runs_with_violations": sum(1 for r in ok
                                     if (r["obstacle_violations"] or 0) + (r["agent_violations"] or 0)),
         "violations_per_run": [(r.get("obstacle_violations"), r.get("agent_violations")) for r in ok],
         "filter_infeasible_runs": sum(1 for r in ok if (r["filter_infeasible"] or 0) > 0),
         # Agent-steps with no command that met every condition, relaxed (safety.infeasible).
         "filter_relaxed_agent_steps": [r.get("filter_relaxed") for r in ok],
         "expired_agent_steps": [r.get("expired_agent_steps") for r in ok],
         "statuses": [r.get("status") for r in rows],
         "min_agent_margin": min((r["min_agent_margin"] for r in ok
                                  if r["min_agent_margin"] is not None), default=None),
         "min_obstacle_margin": min((r["min_obstacle_margin"] for r in ok
                                     if r["min_obstacle_margin"] is not None), default=None),
         "staleness_mean_steps": [r["staleness_steps"]["mean"] for r in ok],
         "staleness_p99_steps": [r["staleness_steps"]["p99"] for r in ok],
         "staleness_max_steps": [r["staleness_steps"]["max"] for r in ok]}
print(json.dumps(total))
PY
