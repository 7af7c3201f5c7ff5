#!/usr/bin/env bash
# Two runs on one DDS domain never mix: each launch draws a run id of its own (its samples travel
# in DDS partition cohort_<id>), and a world that finds another world on its domain refuses,
# naming the domain and --domain. Two launches at once: the first is `cohort run`'s run to the bit,
# the second refuses clearly (exit 2) and leaves nothing running.
source "$(dirname "$0")/lib.sh"
SCENARIO=${4:-formation_containment_sine}

expect_exit 0 "run $SCENARIO" -- "$COHORT" run "$SCENARIO" --quiet --out "$WORK/run"
"$COHORT" launch "$SCENARIO" --lockstep --domain "$DOMAIN" --liveness-timeout 20 --out "$WORK/first" \
  >"$WORK/first.log" 2>&1 &
first=$!
for _ in $(seq 300); do grep -q "agents up" "$WORK/first.log" && break; sleep 0.1; done
expect_text "agents up" "$WORK/first.log" "the first run started"
expect_text "run id [0-9a-f]{16}" "$WORK/first.log" "launch drew a run id"
expect_exit 2 "a second launch on the same domain refuses" -- \
  "$COHORT" launch "$SCENARIO" --lockstep --domain "$DOMAIN" --out "$WORK/second"
cp "$WORK/stderr" "$WORK/second.log"
expect_text "another cohort world \(run [0-9a-f]{16}\) is already on DDS domain $DOMAIN" "$WORK/second.log" \
  "the refusal names the other run and the domain"
expect_text "with --domain N" "$WORK/second.log" "the refusal says how to choose another domain"
[[ ! -e "$WORK/second/summary.json" ]] && passes=$((passes + 1)) ||
  { failures=$((failures + 1)); echo "FAIL: the refused run wrote a result"; }
no_group_left "the refused launch" "$WORK/second.log"
wait $first; code=$?
[[ $code -eq 0 ]] && passes=$((passes + 1)) || { failures=$((failures + 1)); echo "FAIL: first launch exit $code"; tail -5 "$WORK/first.log"; }
if same_trajectory "$WORK/run/trajectory.csv" "$WORK/first/trajectory.csv" >"$WORK/compare"; then
  passes=$((passes + 1)); sed 's/^/first run: trajectory: /' "$WORK/compare"
else
  failures=$((failures + 1)); sed 's/^/FAIL: the first run was disturbed: /' "$WORK/compare"
fi
expect_text '"status": "completed"' "$WORK/first/summary.json" "the first run completed"
no_group_left "the first launch" "$WORK/first.log"

# Partitions: a world and an agent with different run ids never hear each other.
"$COHORT" world apf_single_agent --lockstep --domain "$DOMAIN" --run-id mine --startup-timeout 3 \
  --out "$WORK/alone" >"$WORK/alone.log" 2>&1 &
w=$!
"$COHORT" agent apf_single_agent --lockstep --domain "$DOMAIN" --run-id theirs --id 0 \
  --startup-timeout 5 >"$WORK/agent.log" 2>&1 &
a=$!
wait $w; code=$?
wait $a
[[ $code -eq 1 ]] && passes=$((passes + 1)) || { failures=$((failures + 1)); echo "FAIL: lone world exit $code, expected 1"; }
expect_text "did not show up" "$WORK/alone.log" "the world did not hear the other run's agent"
expect_text "no sensor view" "$WORK/agent.log" "the agent did not hear the other run's world"
expect_exit 2 "a run id with a space is refused" -- "$COHORT" launch "$SCENARIO" --run-id "a b" --domain "$DOMAIN"
expect_text "run-id 'a b'" "$WORK/stderr" "the run id error names it"
finish
