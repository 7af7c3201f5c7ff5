#!/usr/bin/env bash
# Measures the safety filter free-running over DDS (docs/distributed.md, "The filter running
# free"): for each obstacle scenario and each rate, RUNS runs of
#   cohort launch NAME --rate R --set safety.filter=cbf --set apf.enabled=false [--set ...]
# through scripts/measure_rescue_freerun.sh (each launch in a network namespace of its own, JOBS
# at a time). Prints, per scenario and rate, that script's per-run lines and then one JSON line
# with the totals: runs, runs in which an agent broke (5) or (6) (entered the margin d_safe),
# the violations of each run, collisions, runs whose expectations held (exit 0 of --check), runs
# the filter found no command for, the agent-steps stopped because a command outlived the delay
# its filter allowed for, and the command staleness.
#
# Usage: scripts/measure_filter_freerun.sh [--runs N] [--rates "1 5"] [--jobs J] [--out DIR]
#            [--scenarios "apf_single_agent concave_trap heart_formation scaling_corridor"]
#            [--set KEY=VALUE]...
# scale_swarms is not among the defaults: thousands of agent processes do not fit one machine.
set -euo pipefail
cd "$(dirname "$0")/.."
RUNS=3
RATES="1 5"
JOBS=3
OUT=out/measure-filter-freerun
SCENARIOS="apf_single_agent concave_trap heart_formation scaling_corridor rescue_mission"
sets=()
while [[ $# -gt 0 ]]; do
  case $1 in
    --runs) RUNS=$2; shift 2 ;;
    --rates) RATES=$2; shift 2 ;;
    --jobs) JOBS=$2; shift 2 ;;
    --out) OUT=$2; shift 2 ;;
    --scenarios) SCENARIOS=$2; shift 2 ;;
    --set) sets+=(--set "$2"); shift 2 ;;
    -h | --help) sed -n '2,16p' "$0"; exit 0 ;;
    *) echo "measure_filter_freerun.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
for s in $SCENARIOS; do
  for r in $RATES; do
    scripts/measure_rescue_freerun.sh --runs "$RUNS" --rate "$r" --jobs "$JOBS" \
      --out "$OUT/$s/rate-$r" --scenario "$s" --set safety.filter=cbf --set apf.enabled=false \
      ${sets[@]+"${sets[@]}"}
  done
done
