#!/usr/bin/env bash
# What DDS Security costs (docs/distributed.md, docs/security.md): the same runs with and without
# --security — 15 agent processes of the generated swarm field (1 swarm of 1 target, 4 leaders,
# 10 followers; `cohort bench`'s scale_swarms), lockstep and free-running, DURATION s simulated.
# Usage: scripts/measure_dds_security.sh [OUT_DIR] (build first: scripts/build.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
COHORT=${COHORT:-build/bin/cohort}
OUT=${1:-out/measure-dds-security}
DURATION=${DURATION:-20}
mkdir -p "$OUT"
export COHORT_DDS_TAG="measure-security-$$"
sets=(--set generate.swarms=1 --set generate.followers=10 --set duration="$DURATION")
[[ -e "$OUT/keys/cohort_keystore.json" ]] || "$COHORT" keys "$OUT/keys" scale_swarms "${sets[@]}" --quiet

field() {  # field FILE BLOCK KEY (BLOCK - = top level)
  if [[ $2 == - ]]; then grep -m1 "\"$3\":" "$1" | sed -E 's/.*: ([^,]*),?/\1/'
  else sed -n "/\"$2\": {/,/}/p" "$1" | grep -m1 "\"$3\":" | sed -E 's/.*: ([^,]*),?/\1/'; fi
  return 0
}
ms() { awk -v x="$1" 'BEGIN { if (x == "null" || x == "") print "-"; else printf "%.2f", x * 1000 }'; }

echo "| mode | security | steps/s | step latency p50 / p99 (ms) | command latency p50 / p99 (ms) | samples written/s | start-up (s) |"
echo "|---|---|---|---|---|---|---|"
domain=60
for mode in lockstep free; do
  for sec in off on; do
    flag=(); [[ $mode == lockstep ]] && flag=(--lockstep)
    [[ $sec == on ]] && flag+=(--security "$OUT/keys")
    domain=$((domain + 1))
    "$COHORT" launch scale_swarms "${sets[@]}" "${flag[@]}" --domain $domain --startup-timeout 300 \
      --out "$OUT/$mode-$sec" 2>"$OUT/$mode-$sec.log" >/dev/null
    j="$OUT/$mode-$sec/dds.json"
    up=$(grep -oE 'agents up in [0-9.]+' "$OUT/$mode-$sec.log" | grep -oE '[0-9.]+$')
    printf '| %s | %s | %.0f | %s / %s | %s / %s | %.0f | %.1f |\n' "$mode" "$sec" \
      "$(field "$j" - steps_per_s)" \
      "$(ms "$(field "$j" step_latency_s p50)")" "$(ms "$(field "$j" step_latency_s p99)")" \
      "$(ms "$(field "$j" command_latency_s p50)")" "$(ms "$(field "$j" command_latency_s p99)")" \
      "$(field "$j" - samples_written_per_s)" "${up:-0}"
  done
done
