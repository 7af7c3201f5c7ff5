#!/usr/bin/env bash
# Faults for real: two agent processes are SIGKILLed mid-run. The world finds them by their missed
# heartbeats and stops their robots; the other agents notice the silence in their own heartbeat
# tables (the library's detection) and re-form as h_sub3 (the library's reconfiguration), in
# lockstep and running free.
source "$(dirname "$0")/lib.sh"
SCENARIO="$(dirname "$0")/kill_reconfigure.yaml"

# Running free, the world's wall-clock detection (1 s) lags the members' (0.5 s simulated), so
# the members' early detections count as false alarms there: only lockstep checks every
# expectation of the scenario. A run that lost two processes is not completed: it says so in
# summary.json (status failed, the lost agents named) and exits 1, whatever else held.
for mode in lockstep free; do
  flag=(--check); [[ $mode == lockstep ]] && flag=(--lockstep --check)
  [[ $mode == free ]] && flag=(--rate 3)
  expect_exit 1 "$mode: launch with F2 and F4 killed at t = 10 s" -- \
    "$COHORT" launch "$SCENARIO" "${flag[@]}" --domain "$DOMAIN" --out "$WORK/$mode" \
    --kill F2@10 --kill F4@10 --liveness-timeout 1
  expect_text '"reconfigurations": [1-9]' "$WORK/$mode/summary.json" "$mode: the formation re-formed"
  expect_text '"status": "failed"' "$WORK/$mode/summary.json" "$mode: the run is not completed"
  expect_text '"reason": "lost 2 agent process\(es\): F[24], F[24]"' "$WORK/$mode/summary.json" \
    "$mode: the summary names the lost agents"
  expect_text "the run failed: lost 2 agent" "$WORK/stderr" "$mode: the world says so"
  # The network's figures in summary.json and on the console (running free: staleness too).
  expect_text '"command_latency_s": \{' "$WORK/$mode/summary.json" "$mode: latency in the summary"
  if [[ $mode == free ]]; then
    expect_text '"command_staleness_steps": \{' "$WORK/$mode/summary.json" "free: staleness in the summary"
    expect_text "free-running, so not lockstep.* steps old .* ms after their view" \
      "$WORK/stdout" "free: latency and staleness on the console"
  fi
  if [[ $mode == lockstep ]]; then
    # Every expectation of the scenario held but the run's completion.
    if /usr/bin/python3 -c 'import json,sys; f=json.load(open(sys.argv[1]))["expect"]["failed"]; sys.exit(not (len(f) == 1 and f[0].startswith("the run did not complete: lost 2")))' \
      "$WORK/$mode/summary.json"; then passes=$((passes + 1)); else
      failures=$((failures + 1)); echo "FAIL: lockstep: expectations other than completion failed"
      grep -A5 '"expect"' "$WORK/$mode/summary.json"; fi
  fi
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
