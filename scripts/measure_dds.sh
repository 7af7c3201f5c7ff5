#!/usr/bin/env bash
# Measures the DDS runtime (docs/distributed.md): for 15 and for 100 agent processes on this
# machine, lockstep and free-running, the latency per step, the messages per second and (running
# free) how far the run drifts from the simulator's. Usage: scripts/measure_dds.sh [OUT_DIR]
# (build first: scripts/build.sh). The scenario is the generated swarm field of `cohort bench`:
# 1 swarm of 1 target, 4 leaders and 10 followers (15 agents); 10 swarms of 10 (100 agents).
set -euo pipefail
cd "$(dirname "$0")/.."
COHORT=${COHORT:-build/bin/cohort}
OUT=${1:-out/measure-dds}
DURATION=${DURATION:-20}
mkdir -p "$OUT"
export COHORT_DDS_TAG="measure-$$"

# field FILE BLOCK KEY: a number from dds.json (KEY inside BLOCK, or top-level when BLOCK is -).
field() {
  if [[ $2 == - ]]; then grep -m1 "\"$3\":" "$1" | sed -E 's/.*: ([^,]*),?/\1/'
  else sed -n "/\"$2\": {/,/}/p" "$1" | grep -m1 "\"$3\":" | sed -E 's/.*: ([^,]*),?/\1/'; fi
  return 0  # a block that is null (no such measurement in this mode) gives ""
}
ms() { awk -v x="$1" 'BEGIN { if (x == "null" || x == "") print "-"; else printf "%.2f", x * 1000 }'; }
# Largest distance between the same agent's positions in two trajectory.csv (x, y: columns 5, 6).
drift() {
  awk -F, 'NR == FNR { if (FNR > 1) a[$1 "," $2] = $5 "," $6; next }
           FNR > 1 && (($1 "," $2) in a) { split(a[$1 "," $2], p, ","); dx = p[1] - $5; dy = p[2] - $6;
             d = sqrt(dx * dx + dy * dy); if (d > m) m = d }
           END { printf "%.3g", m + 0 }' "$1" "$2"
}

# final FILE BLOCK: the final_error of a summary.json block, 3 digits.
final() { sed -n "/\"$2\": {/,/}/p" "$1" | grep -m1 '"final_error":' | sed -E 's/.*: ([^,]*),?/\1/' |
  awk '{ if ($1 == "null") print "-"; else printf "%.3g", $1 }'; }

echo "| agents | mode | steps/s | step latency p50 / p99 (ms) | command latency p50 / p99 (ms) | staleness p99 (steps) | samples written/s | samples taken/s | formation / containment final error (m) | max drift from run (m) |"
echo "|---|---|---|---|---|---|---|---|---|---|"
domain=40
for n in 15 100; do
  if [[ $n -eq 15 ]]; then sets=(--set generate.swarms=1 --set generate.followers=10)
  else sets=(--set generate.swarms=10); fi
  sets+=(--set duration="$DURATION")
  "$COHORT" run scale_swarms "${sets[@]}" --quiet --out "$OUT/run-$n"
  printf '| %s | run | | | | | | | %s / %s | |\n' "$n" \
    "$(final "$OUT/run-$n/summary.json" formation)" "$(final "$OUT/run-$n/summary.json" containment)"
  for mode in lockstep free; do
    flag=(); [[ $mode == lockstep ]] && flag=(--lockstep)
    domain=$((domain + 1))
    "$COHORT" launch scale_swarms "${sets[@]}" "${flag[@]}" --quiet --domain $domain \
      --startup-timeout 300 --out "$OUT/$mode-$n"
    j="$OUT/$mode-$n/dds.json"
    stale=$(field "$j" command_staleness_steps p99 || true)
    printf '| %s | %s | %.0f | %s / %s | %s / %s | %s | %.0f | %.0f | %s / %s | %s |\n' "$n" "$mode" \
      "$(field "$j" - steps_per_s)" \
      "$(ms "$(field "$j" step_latency_s p50)")" "$(ms "$(field "$j" step_latency_s p99)")" \
      "$(ms "$(field "$j" command_latency_s p50)")" "$(ms "$(field "$j" command_latency_s p99)")" \
      "${stale:--}" \
      "$(field "$j" - samples_written_per_s)" "$(field "$j" - samples_received_per_s)" \
      "$(final "$OUT/$mode-$n/summary.json" formation)" "$(final "$OUT/$mode-$n/summary.json" containment)" \
      "$(drift "$OUT/run-$n/trajectory.csv" "$OUT/$mode-$n/trajectory.csv")"
  done
done
