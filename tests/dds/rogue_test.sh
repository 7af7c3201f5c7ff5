#!/usr/bin/env bash
# Trust no sample blindly: a rogue process on the run's domain and partition forges samples on
# its topics while a lockstep run goes on — a state of F2 from a far future step and one 50 m
# off, commands that push F1 away (at u_max, and 1000 times too fast), the world's `done`, and
# the heartbeats of an agent whose process was killed. Each topic has one writer, its owner's,
# and every check drops what the sender could not have written: the run is `cohort run`'s to the
# bit, the drops are counted in dds.json and summary.json, and the dead agent is still found.
source "$(dirname "$0")/lib.sh"
SCENARIO=${4:-formation_containment_sine}
sets=(--set duration=10)
rogue_args=("${sets[@]}")  # what the rogue needs to load the scenario as the run does

expect_exit 0 "run $SCENARIO" -- "$COHORT" run "$SCENARIO" --quiet --out "$WORK/run" "${sets[@]}"

# launch_with_rogue NAME SCENARIO FORGE TARGET [launch args...]: a launch with its own run id and,
# once its agents are up, a rogue forging on its topics until the run ends. Sets $code.
launch_with_rogue() {
  local name=$1 scenario=$2 forge=$3 target=$4
  shift 4
  "$COHORT" launch "$scenario" --lockstep --domain "$DOMAIN" --run-id "rogue-$name" \
    --out "$WORK/$name" "$@" >"$WORK/$name.log" 2>&1 &
  local launch=$!
  for _ in $(seq 300); do grep -q "agents up" "$WORK/$name.log" && break; sleep 0.1; done
  "$COHORT" rogue "$scenario" --lockstep --domain "$DOMAIN" --run-id "rogue-$name" \
    --forge "$forge" --target "$target" --seconds 120 "${rogue_args[@]}" >"$WORK/$name.rogue.log" 2>&1 &
  local rogue=$!
  wait $launch; code=$?
  kill -INT $rogue 2>/dev/null; wait $rogue
  expect_text "rogue: wrote [1-9][0-9]* forged $forge" "$WORK/$name.rogue.log" "$name: the rogue forged"
  no_group_left "$name" "$WORK/$name.log"
}

for case in state:F2 command:F1 done:world; do
  forge=${case%%:*} target=${case#*:}
  launch_with_rogue "$forge" "$SCENARIO" "$forge" "$target" "${sets[@]}"
  [[ $code -eq 0 ]] && passes=$((passes + 1)) ||
    { failures=$((failures + 1)); echo "FAIL: $forge: launch exit $code"; tail -5 "$WORK/$forge.log"; }
  if same_trajectory "$WORK/run/trajectory.csv" "$WORK/$forge/trajectory.csv" >"$WORK/compare"; then
    passes=$((passes + 1)); sed "s/^/$forge: trajectory: /" "$WORK/compare"
  else
    failures=$((failures + 1)); sed "s/^/FAIL: $forge: the forgery changed the run: /" "$WORK/compare"
  fi
  cmp -s "$WORK/run/metrics.csv" "$WORK/$forge/metrics.csv" && passes=$((passes + 1)) ||
    { failures=$((failures + 1)); echo "FAIL: $forge: metrics.csv differs"; }
  expect_text '"status": "completed"' "$WORK/$forge/summary.json" "$forge: the run completed"
  # Commands are dropped by the world, states and `done` by the agents (reported in heartbeats).
  key=by_agents; [[ $forge == command ]] && key=by_world
  expect_text "\"$key\": [1-9]" "$WORK/$forge/summary.json" "$forge: summary.json counts the dropped samples"
  expect_text "\"$key\": [1-9]" "$WORK/$forge/dds.json" "$forge: dds.json counts the dropped samples"
done
expect_text '"foreign_writer": [1-9]' "$WORK/command/dds.json" "command: dropped as another writer's"

# A killed agent's heartbeats, forged: the world still finds it dead, and says the run lost it.
KILL=$(dirname "$0")/kill_reconfigure.yaml
rogue_args=()
launch_with_rogue heartbeat "$KILL" heartbeat F2 --kill F2@10 --liveness-timeout 1
[[ $code -eq 1 ]] && passes=$((passes + 1)) ||
  { failures=$((failures + 1)); echo "FAIL: heartbeat: launch exit $code, expected 1 (an agent was lost)"; tail -5 "$WORK/heartbeat.log"; }
expect_text '"agent": "F2"' "$WORK/heartbeat/dds.json" "heartbeat: the world saw F2's process die"
expect_text '"status": "failed"' "$WORK/heartbeat/summary.json" "heartbeat: the run is not completed"
expect_text '"reason": "lost 1 agent process\(es\): F2"' "$WORK/heartbeat/summary.json" "heartbeat: the summary names F2"
expect_text '"foreign_writer": [1-9]' "$WORK/heartbeat/dds.json" "heartbeat: the forged heartbeats were dropped"

# An agent that is up (its heartbeats come: here a rogue's, with no F2 process at all) but never
# sends a command: the world holds F2 still, and its summary says it never heard from F2.
mapfile -t ids < <("$COHORT" validate "$SCENARIO" | awk '/^id /{on=1; next} on && !NF {exit} on {print $1}')
free=(--domain "$DOMAIN" --run-id rogue-silent --set duration=3)
"$COHORT" rogue "$SCENARIO" "${free[@]}" --forge heartbeat --target F2 --seconds 120 \
  >"$WORK/silent.rogue.log" 2>&1 &
rogue=$!
"$COHORT" world "$SCENARIO" "${free[@]}" --rate 3 --out "$WORK/silent" >"$WORK/silent.log" 2>&1 &
world=$!
agents=()
for id in "${ids[@]}"; do
  [[ $id == F2 ]] && continue
  "$COHORT" agent "$SCENARIO" "${free[@]}" --id "$id" >>"$WORK/silent.agents.log" 2>&1 &
  agents+=($!)
done
wait $world; code=$?
kill -INT $rogue 2>/dev/null; wait $rogue
for a in "${agents[@]}"; do wait "$a"; done
[[ $code -eq 1 ]] && passes=$((passes + 1)) ||
  { failures=$((failures + 1)); echo "FAIL: silent: world exit $code, expected 1"; tail -5 "$WORK/silent.log"; }
expect_text '"status": "failed"' "$WORK/silent/summary.json" "silent: the run is not completed"
expect_text '"reason": "never received a command from F2"' "$WORK/silent/summary.json" "silent: the summary names F2"
expect_text '"agent_steps_without_command": [1-9]' "$WORK/silent/summary.json" "silent: the held steps are counted"

# A rogue that writes first does not own the topic: it forges X's commands (X of
# tests/dds/fastdds_external.yaml, driven from outside) before the run starts, so its writer is
# the first the world hears; but none of its samples answers a view the world sent, so the topic
# goes to the first writer whose command does — X's own controller (`rogue --forge answer`).
EXT="$(dirname "$0")/fastdds_external.yaml"
expect_exit 0 "run with an external agent" -- "$COHORT" run "$EXT" --quiet --out "$WORK/ext_run"
ext=(--domain "$DOMAIN" --run-id rogue-first)
"$COHORT" rogue "$EXT" --lockstep "${ext[@]}" --forge command --target X --seconds 120 \
  >"$WORK/first.rogue.log" 2>&1 &
rogue=$!
sleep 3.5  # it listens 3 s for the world's clock, then forges
"$COHORT" rogue "$EXT" --lockstep "${ext[@]}" --forge answer --target X --seconds 120 \
  >"$WORK/first.answer.log" 2>&1 &
answer=$!
expect_exit 0 "a lockstep run whose external agent's topic a rogue wrote first" -- \
  timeout 120 "$COHORT" launch "$EXT" --lockstep "${ext[@]}" --out "$WORK/first"
cp "$WORK/stderr" "$WORK/first.log"
kill -INT $rogue $answer 2>/dev/null; wait $rogue; wait $answer
expect_text "rogue: wrote [0-9]{3,} forged command" "$WORK/first.rogue.log" "first: the rogue forged all along"
expect_text "rogue: answered [1-9][0-9]* views of X" "$WORK/first.answer.log" "first: X's controller answered"
if awk -F, -v dt=0.01 '
    NR > 1 && $2 == "X" { k = int($1 / dt + 0.5); n++
      ex = 40 + 0.3 * k * dt; ey = 40 - 0.2 * k * dt
      d = $5 - ex; if (d < 0) d = -d; e = $6 - ey; if (e < 0) e = -e; if (e > d) d = e
      if (d > 1e-9 || $7 != 0) { print "X at step " k ": " $5 " " $6 " " $7 " vs " ex " " ey " 0"; exit 1 } }
    END { if (n < 301) { print "X has " n " rows"; exit 1 } }' "$WORK/first/trajectory.csv"; then
  passes=$((passes + 1))
else failures=$((failures + 1)); echo "FAIL: first: X did not follow its own controller"; fi
expect_text '"inconsistent": [1-9]' "$WORK/first/summary.json" "first: the rogue's commands were dropped as never answering a view"
expect_text '"foreign_writer": [1-9]' "$WORK/first/summary.json" "first: and, once X's controller owned the topic, as another writer's"
expect_text '"rt/cohort/X/command"' "$WORK/first/summary.json" "first: the summary names the topic another writer wrote on"
grep -v ',X,' "$WORK/first/trajectory.csv" >"$WORK/first_others.csv"
grep -v ',X,' "$WORK/ext_run/trajectory.csv" >"$WORK/run_others.csv"
if same_trajectory "$WORK/run_others.csv" "$WORK/first_others.csv" >"$WORK/compare"; then
  passes=$((passes + 1)); sed 's/^/first: the others: /' "$WORK/compare"
else failures=$((failures + 1)); sed 's/^/FAIL: first: the others differ: /' "$WORK/compare"; fi
no_group_left "first" "$WORK/first.log"
finish
