#!/usr/bin/env bash
# `cohort launch` leaves nothing running: not when an agent dies unexpectedly (it stops the rest
# and fails), not on SIGINT or SIGTERM, not when the world cannot start, not when launch itself is
# SIGKILLed (the children's parent-death signal).
source "$(dirname "$0")/lib.sh"
SCENARIO=formation_containment_sine  # 30 s of simulated time: running free, 30 s of wall time

wait_up() {  # wait_up LOG: until launch's world and 7 agents are running
  local g
  for _ in $(seq 100); do
    g=$(launch_group "$1")
    [[ -n "$g" && $(pgrep -cg "$g") -ge 8 ]] && { sleep 1; return 0; }
    sleep 0.1
  done
  return 1
}

# An agent dies that nobody planned to kill: launch stops everything and exits 1.
"$COHORT" launch "$SCENARIO" --domain "$DOMAIN" --out "$WORK/died" >"$WORK/died.log" 2>&1 &
launch=$!
wait_up "$WORK/died.log"
kill -KILL "$(pgrep -g "$(launch_group "$WORK/died.log")" -f -- "--id 3 ")"
wait $launch; code=$?
[[ $code -eq 1 ]] && passes=$((passes + 1)) || { failures=$((failures + 1)); echo "FAIL: died: launch exit $code, expected 1"; cat "$WORK/died.log"; }
expect_text "agent L3 killed by signal" "$WORK/died.log" "died: launch names the dead agent"
no_group_left "an agent died" "$WORK/died.log"
# The world, stopped with the rest, keeps what it simulated: an interrupted run.
expect_text '"status": "interrupted"' "$WORK/died/summary.json" "died: the world wrote an interrupted run"

# SIGINT and SIGTERM to launch.
for sig in INT TERM; do
  "$COHORT" launch "$SCENARIO" --domain "$DOMAIN" --out "$WORK/sig" >"$WORK/sig.log" 2>&1 &
  launch=$!
  wait_up "$WORK/sig.log"
  kill -$sig $launch
  wait $launch; code=$?
  [[ $code -eq 130 ]] && passes=$((passes + 1)) || { failures=$((failures + 1)); echo "FAIL: SIG$sig: launch exit $code, expected 130"; cat "$WORK/sig.log"; }
  no_group_left "SIG$sig" "$WORK/sig.log"
  # The world finished its step and wrote what it simulated, the signal named (README).
  expect_text '"status": "interrupted"' "$WORK/sig/summary.json" "SIG$sig: the run is written as interrupted"
  expect_text "\"reason\": \"interrupted by SIG$sig\"" "$WORK/sig/summary.json" "SIG$sig: the reason names the signal"
  expect_text '"mode"' "$WORK/sig/dds.json" "SIG$sig: dds.json is written too"
  grep -q '"dds.json"' "$WORK/sig/.cohort-run.json" && passes=$((passes + 1)) || { failures=$((failures + 1)); echo "FAIL: SIG$sig: dds.json is not in the manifest"; }
done

# The world cannot start (its output folder cannot be made): launch stops the agents.
expect_exit 2 "world fails to start" -- "$COHORT" launch "$SCENARIO" --domain "$DOMAIN" --out /proc/cohort-no
cp "$WORK/stderr" "$WORK/nostart.log"
no_group_left "world failed to start" "$WORK/nostart.log"

# An --out cohort may not write is refused before anything starts, and left alone.
mkdir -p "$WORK/theirs" && echo mine >"$WORK/theirs/keep.txt"
expect_exit 2 "world into a folder of other files" -- "$COHORT" launch "$SCENARIO" --domain "$DOMAIN" --out "$WORK/theirs"
expect_text "theirs: is a folder with 1 entry" "$WORK/stderr" "the refused folder is named"
[[ $(ls -A "$WORK/theirs") == keep.txt ]] && passes=$((passes + 1)) || { failures=$((failures + 1)); echo "FAIL: the refused folder was changed"; }

# Bad input is refused before anything starts.
expect_exit 2 "--kill of an agent that does not exist" -- \
  "$COHORT" launch "$SCENARIO" --domain "$DOMAIN" --kill NOPE@3
expect_text "expected AGENT_ID@SECONDS" "$WORK/stderr" "--kill says what it expects"
expect_exit 2 "more processes than loopback discovery has room for" -- \
  "$COHORT" launch scale_swarms --set generate.swarms=12 --domain "$DOMAIN"
expect_text "at most 120" "$WORK/stderr" "the participant limit is named"
expect_exit 2 "agent with an unknown id" -- "$COHORT" agent "$SCENARIO" --domain "$DOMAIN" --id NOPE
expect_text "has no agent NOPE" "$WORK/stderr" "the unknown id is named"

# launch itself is SIGKILLed: no handler runs, the children go by their parent-death signal.
"$COHORT" launch "$SCENARIO" --domain "$DOMAIN" --out "$WORK/k" >"$WORK/k.log" 2>&1 &
launch=$!
wait_up "$WORK/k.log"
kill -KILL $launch
wait $launch 2>/dev/null
no_group_left "launch SIGKILLed" "$WORK/k.log"
finish
