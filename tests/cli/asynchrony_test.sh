#!/usr/bin/env bash
# The asynchrony model from outside (docs/network.md, "Asynchrony"; docs/safety.md, "Delay"):
# absent or at its defaults it changes no byte; on, it changes the run, the same way every time
# and whatever the number of jobs; the safety filter's delay margin is what keeps (5)-(6) under
# it (a short sweep with the margin has no violation, the same sweep without it has some); bad
# values are one error line with file:line:col and exit 2.
source "$(dirname "$0")/lib.sh"

same() {  # WHAT DIR1 DIR2: trajectory, metrics and summary (minus wall time) are identical
  local f ok=1
  for f in trajectory.csv metrics.csv; do cmp -s "$2/$f" "$3/$f" || ok=0; done
  diff <(grep -v wall_time_s "$2/summary.json") <(grep -v wall_time_s "$3/summary.json") >/dev/null || ok=0
  if [[ $ok == 1 ]]; then passes=$((passes + 1)); else echo "FAIL: $1"; failures=$((failures + 1)); fi
}
differs() {  # WHAT DIR1 DIR2
  if cmp -s "$2/trajectory.csv" "$3/trajectory.csv"; then
    echo "FAIL: $1"; failures=$((failures + 1)); else passes=$((passes + 1)); fi
}
total() { grep -o "\"$1\": [0-9]*" "$2/totals.json" | head -1 | grep -o '[0-9]*$'; }

# The model's settings for apf_single_agent (dt 0.01): periods of 2-4 steps, clocks up to 10
# steps apart, ticks up to a step late, views up to 0.3 s = 30 steps old.
ASYNC=(--set 'asynchrony.period=[2,4]' --set asynchrony.offset=10 --set asynchrony.jitter=1
       --set asynchrony.max_delay=0.3)

# Absent = every key at its default: the same bytes.
for s in apf_single_agent formation_containment_sine; do
  expect_exit 0 "run $s" -- "$COHORT" run "$s" --quiet --no-replay --out "$WORK/$s-plain"
  expect_exit 0 "run $s, asynchrony at its defaults" -- "$COHORT" run "$s" --quiet --no-replay \
    --set asynchrony.period=1 --set asynchrony.max_delay=0 --out "$WORK/$s-default"
  same "$s: asynchrony at its defaults changed the outputs" "$WORK/$s-plain" "$WORK/$s-default"
done
if grep -q asynchrony "$WORK/apf_single_agent-plain/scenario.resolved.yaml"; then
  echo "FAIL: the resolved scenario names asynchrony though the run has none"
  failures=$((failures + 1)); else passes=$((passes + 1)); fi

# On: a different run, the same one twice, and its resolved scenario runs it again.
for k in 1 2; do
  expect_exit 0 "run with asynchrony ($k)" -- "$COHORT" run apf_single_agent --quiet --no-replay \
    "${ASYNC[@]}" --out "$WORK/async$k"
done
differs "asynchrony on did not change the run" "$WORK/apf_single_agent-plain" "$WORK/async1"
same "two runs with asynchrony differ" "$WORK/async1" "$WORK/async2"
expect_text '^  period: \[2, 4\]$' "$WORK/async1/scenario.resolved.yaml" "resolved period range"
expect_exit 0 "rerun the resolved scenario" -- "$COHORT" run "$WORK/async1/scenario.resolved.yaml" \
  --quiet --no-replay --out "$WORK/async-resolved"
same "the resolved scenario runs differently" "$WORK/async1" "$WORK/async-resolved"

# The filter alone (no potential field) under the model, 40 seeds = 40 timings: with the delay
# margin nothing breaks (5); without it the same timings do (so the first check can fail). The
# rows do not depend on --jobs.
SAFE=(--set safety.filter=cbf --set apf.enabled=false "${ASYNC[@]}")
expect_exit 0 "sweep with the margin" -- "$COHORT" sweep apf_single_agent --seeds 40 --jobs 1 \
  "${SAFE[@]}" --out "$WORK/margin"
expect_exit 0 "sweep with the margin, 2 jobs" -- "$COHORT" sweep apf_single_agent --seeds 40 \
  --jobs 2 "${SAFE[@]}" --out "$WORK/margin2"
if diff <(cut -d, -f1-3 "$WORK/margin/sweep.csv"; grep -v wall "$WORK/margin/totals.json") \
        <(cut -d, -f1-3 "$WORK/margin2/sweep.csv"; grep -v wall "$WORK/margin2/totals.json") >/dev/null &&
   [[ $(wc -l <"$WORK/margin/sweep.csv") -eq 41 ]]; then passes=$((passes + 1)); else
  echo "FAIL: the sweep's rows depend on --jobs"; failures=$((failures + 1)); fi
v=$(total runs_with_violations "$WORK/margin"); c=$(total runs_with_collisions "$WORK/margin")
e=$(total errors "$WORK/margin")
if [[ "$v" == 0 && "$c" == 0 && "$e" == 0 ]]; then passes=$((passes + 1)); else
  echo "FAIL: with the delay margin: $v runs with violations, $c with collisions, $e errors"
  failures=$((failures + 1)); fi
expect_exit 0 "sweep without the margin" -- "$COHORT" sweep apf_single_agent --seeds 40 --jobs 2 \
  "${SAFE[@]}" --set safety.delay_margin=false --out "$WORK/nomargin"
v=$(total runs_with_violations "$WORK/nomargin")
if [[ "$v" -gt 0 ]]; then passes=$((passes + 1)); else
  echo "FAIL: without the delay margin nothing broke (5): the check above could not fail"
  failures=$((failures + 1)); fi

# Bad values: one line naming file:line:col and the key, exit 2, no output folder.
bad() {  # WHAT YAML-LINE PATTERN
  { sed '/^expect:/,$d' "$(dirname "$0")/../../scenarios/apf_single_agent.yaml"; echo "$2"; } \
    >"$WORK/bad.yaml"
  expect_exit 2 "$1" -- "$COHORT" run "$WORK/bad.yaml" --quiet --out "$WORK/bad-out"
  expect_text "$3" "$WORK/stderr" "$1: the message"
  [[ ! -e "$WORK/bad-out" ]] && passes=$((passes + 1)) || { echo "FAIL: $1 wrote output"; failures=$((failures + 1)); }
}
bad "jitter of a period" "asynchrony: {period: 3, jitter: 3, max_delay: 0.05}" \
  'bad\.yaml:[0-9]+:[0-9]+: asynchrony\.jitter: expected jitter < the shortest period \(3 steps\), got 3'
bad "max_delay between steps" "asynchrony: {period: 2, max_delay: 0.055}" \
  'bad\.yaml:[0-9]+:[0-9]+: asynchrony\.max_delay: expected a whole number of steps of dt = 0\.01 s'
bad "max_delay shorter than the hold" "asynchrony: {period: [2, 6], jitter: 1, max_delay: 0.03}" \
  'bad\.yaml:[0-9]+:[0-9]+: asynchrony\.max_delay: expected at least period \+ jitter - 1 = 6 steps'
bad "period range upside down" "asynchrony: {period: [5, 2], max_delay: 1}" \
  'bad\.yaml:[0-9]+:[0-9]+: asynchrony\.period.*expected hi >= lo \(5\), got 2'
bad "period 0" "asynchrony: {period: 0}" \
  'bad\.yaml:[0-9]+:[0-9]+: asynchrony\.period: expected an integer in \[1, 10000\], got 0'
bad "unknown key" "asynchrony: {max_dealy: 0.1}" "bad\.yaml:[0-9]+:[0-9]+: .*max_dealy.*max_delay"
bad "negative offset" "asynchrony: {offset: -1}" \
  'bad\.yaml:[0-9]+:[0-9]+: asynchrony\.offset: expected an integer in \[0, 10000\], got -1'
finish
