#!/usr/bin/env bash
# `external: true` (an agent driven from outside over DDS): read, written back into
# scenario.resolved.yaml only where set (so other records keep their bytes), ignored by
# `cohort run` (the agent follows its own law), and a wrong value is bad input.
source "$(dirname "$0")/lib.sh"

scene='name: ext
dt: 0.1
duration: 1
agents:
  - {id: A, role: leader, control: goal, start: [0, 0], goal: [1, 0], EXT}
  - {id: B, role: leader, control: goal, start: [5, 0], goal: [6, 0]}'
printf '%s\n' "${scene/EXT/external: true}" >"$WORK/ext.yaml"
printf '%s\n' "${scene/, EXT/}" >"$WORK/plain.yaml"
printf '%s\n' "${scene/EXT/external: 3}" >"$WORK/bad.yaml"

expect_exit 0 "run with an external agent" -- "$COHORT" run "$WORK/ext.yaml" --out "$WORK/ext" --quiet
expect_exit 0 "run without" -- "$COHORT" run "$WORK/plain.yaml" --out "$WORK/plain" --quiet
# Only A carries the key in the resolved scenario.
if [[ $(grep -c '^ *external: true$' "$WORK/ext/scenario.resolved.yaml") -eq 1 ]] &&
  ! grep -q external "$WORK/plain/scenario.resolved.yaml"; then passes=$((passes + 1))
else failures=$((failures + 1)); echo "FAIL: external in the resolved scenarios:"; grep -n external "$WORK"/*/scenario.resolved.yaml; fi
# The resolved scenario reads back as the same scenario.
expect_exit 0 "run the resolved scenario" -- "$COHORT" run "$WORK/ext/scenario.resolved.yaml" --out "$WORK/again" --quiet
cmp -s "$WORK/ext/scenario.resolved.yaml" "$WORK/again/scenario.resolved.yaml" && passes=$((passes + 1)) ||
  { failures=$((failures + 1)); echo "FAIL: the resolved scenario does not read back the same"; }
# cohort run decides A with its law: the same trajectory as without the key.
cmp -s "$WORK/ext/trajectory.csv" "$WORK/plain/trajectory.csv" && passes=$((passes + 1)) ||
  { failures=$((failures + 1)); echo "FAIL: external changed cohort run's trajectory"; }
expect_exit 2 "external: 3" -- "$COHORT" run "$WORK/bad.yaml" --out "$WORK/bad" --quiet &&
  expect_text 'bad\.yaml:5:[0-9]+: .*' "$WORK/stderr" "names the line of external"
sed 's/^/  stderr: /' "$WORK/stderr" | head -2
finish
