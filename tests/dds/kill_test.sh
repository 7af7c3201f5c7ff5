#!/usr/bin/env bash
# Faults for real: two agent processes are SIGKILLed mid-run. The world finds them by their missed
# heartbeats and stops their robots; the other agents notice the silence in their own heartbeat
# tables (the library's detection) and re-form as h_sub3 (the library's reconfiguration), in
# lockstep and running free.
source "$(dirname "$0")/lib.sh"
SCENARIO="$(dirname "$0")/kill_reconfigure.yaml"

# Running free, the world's wall-clock detection (1 s) lags the members' (0.5 s simulated), so
# the members' early detections count as false alarms there: only lockstep checks every
# expectation of the scenario.
for mode in lockstep free; do
  flag=(--check); [[ $mode == lockstep ]] && flag=(--lockstep --check)
  [[ $mode == free ]] && flag=(--rate 3)
  expect_exit 0 "$mode: launch with F2 and F4 killed at t = 10 s" -- \
    "$COHORT" launch "$SCENARIO" "${flag[@]}" --domain "$DOMAIN" --out "$WORK/$mode" \
    --kill F2@10 --kill F4@10 --liveness-timeout 1
  expect_text '"reconfigurations": [1-9]' "$WORK/$mode/summary.json" "$mode: the formation re-formed"
  grep -q "killed agent F2" "$WORK/stderr" && passes=$((passes + 1)) ||
    { failures=$((failures + 1)); echo "FAIL: $mode: launch did not report the kill"; }
  expect_text '"agent": "F4"' "$WORK/$mode/dds.json" "$mode: the world saw F4's process die"
  # Both deaths were also seen by the surviving members (from their heartbeat tables).
  count=$(grep -cE '"members_saw_at_t": [0-9]' "$WORK/$mode/dds.json")
  if [[ $count -eq 2 ]]; then passes=$((passes + 1)); else
    failures=$((failures + 1)); echo "FAIL: $mode: members saw $count of 2 deaths"; cat "$WORK/$mode/dds.json"; fi
  cp "$WORK/stderr" "$WORK/$mode.log"
  no_group_left "$mode: after the run" "$WORK/$mode.log"
done
finish
