#!/usr/bin/env bash
# Malformed, mistyped and out-of-range scenarios exit 2 with file:line:col and the key; no result
# folder is left behind.
source "$(dirname "$0")/lib.sh"

good='name: t
dt: 0.01
duration: 1
agents:
  - {id: A, role: leader, control: goal, start: [0, 0], goal: [1, 0]}'

# case NAME LINE KEY-PATTERN YAML: the scenario must fail at LINE naming KEY-PATTERN.
case_of() {
  local name=$1 line=$2 key=$3 text=$4
  printf '%s\n' "$text" >"$WORK/$name.yaml"
  expect_exit 2 "$name" -- "$COHORT" run "$WORK/$name.yaml" --out "$WORK/out-$name" --quiet &&
    expect_text "$name\.yaml:$line:[0-9]+: .*$key" "$WORK/stderr" "$name names line $line and $key"
  if [[ -e "$WORK/out-$name" || -e "$WORK/out-$name.partial" ]]; then
    echo "FAIL: $name left an output folder"; failures=$((failures + 1))
  fi
}

case_of syntax 4 "YAML syntax error" 'name: t
dt: 0.01
agents: [ {id: A
duration: 1'
case_of wrong_type 2 "dt" 'name: t
dt: fast
agents:
  - {id: A, role: leader, control: goal, start: [0, 0], goal: [1, 0]}'
case_of unknown_key 3 "durration" 'name: t
dt: 0.01
durration: 1
agents:
  - {id: A, role: leader, control: goal, start: [0, 0], goal: [1, 0]}'
case_of negative_radius 4 "radius" 'name: t
agents:
  - {id: A, role: leader, control: goal, start: [0, 0], goal: [1, 0],
     radius: -1}'
case_of zero_dt 2 "dt" 'name: t
dt: 0
agents:
  - {id: A, role: leader, control: goal, start: [0, 0], goal: [1, 0]}'
case_of nan_gain 3 "k_f" 'name: t
controller:
  k_f: .nan
agents:
  - {id: A, role: leader, control: goal, start: [0, 0], goal: [1, 0]}'
case_of zero_sensor 4 "sensor_range" 'name: t
agents:
  - {id: A, role: leader, control: goal, start: [0, 0], goal: [1, 0]}
  - {id: B, role: leader, control: goal, start: [2, 0], goal: [1, 0], sensor_range: 0}'
case_of duplicate_id 4 "id" 'name: t
agents:
  - {id: A, role: leader, control: goal, start: [0, 0], goal: [1, 0]}
  - {id: A, role: leader, control: goal, start: [2, 0], goal: [1, 0]}'
case_of unknown_neighbour 3 "hears" 'name: t
agents:
  - {id: A, role: follower, start: [0, 0], hears: [Z]}'
case_of zero_d_max 2 "apf.d_max" 'name: t
apf: {d_max: 0}
agents:
  - {id: A, role: leader, control: goal, start: [0, 0], goal: [1, 0]}'
case_of negative_u_max 3 "u_max" 'name: t
agents:
  - {id: A, role: leader, control: goal, start: [0, 0], goal: [1, 0], u_max: -2}'
case_of infinite_start 3 "start" 'name: t
agents:
  - {id: A, role: leader, control: goal, start: [.inf, 0], goal: [1, 0]}'
case_of empty_agents 2 "agents" 'name: t
agents: []'
case_of unknown_filter 2 "safety.filter" 'name: t
safety: {filter: qp}
agents:
  - {id: A, role: leader, control: goal, start: [0, 0], goal: [1, 0]}'
case_of gamma_out_of_range 2 "safety.gamma" 'name: t
safety: {filter: cbf, gamma: 1.5}
agents:
  - {id: A, role: leader, control: goal, start: [0, 0], goal: [1, 0]}'
case_of filter_short_sensor 4 "sensor_range" 'name: t
safety: {filter: cbf, gamma: 0.01}
agents:
  - {id: A, role: leader, control: goal, start: [0, 0], goal: [1, 0], sensor_range: 0.3}'
# Assumption 4: a follower no leader reaches.
case_of unreachable_follower 5 "leader" 'name: t
agents:
  - {id: L1, role: leader, control: none, start: [0, 0]}
  - {id: L2, role: leader, control: none, start: [2, 0]}
  - {id: F, role: follower, start: [1, 1]}'
case_of too_few_formations 4 "resilience.formations" 'name: t
resilience:
  reconfigure: true
  formations:
    - [[-1, 0]]
agents:
  - {id: L, role: leader, control: none, start: [0, 0]}
  - {id: F1, role: follower, control: formation, start: [-1, 1], offset: [-1, 1], hears: [L]}
  - {id: F2, role: follower, control: formation, start: [-1, -1], offset: [-1, -1], hears: [L]}
  - {id: F3, role: follower, control: formation, start: [-2, 0], offset: [-2, 0], hears: [L]}'

# A graph that breaks Assumption 2 names it; graph.allow accepts it.
printf '%s\n' 'name: t
agents:
  - {id: T, role: target, start: [0, 0]}
  - {id: L1, role: leader, start: [1, 0], offset: [1, 0]}' >"$WORK/tree.yaml"
expect_exit 2 "broken spanning tree" -- "$COHORT" validate "$WORK/tree.yaml" &&
  expect_text "Assumption 2.*L1" "$WORK/stderr" "the failing assumption and agent are named"
expect_exit 0 "allowed assumption" -- "$COHORT" validate "$WORK/tree.yaml" --set 'graph.allow=[spanning_tree]'

# --set errors name the override.
printf '%s\n' "$good" >"$WORK/good.yaml"
expect_exit 0 "good scenario" -- "$COHORT" run "$WORK/good.yaml" --out "$WORK/out-good" --quiet
expect_exit 2 "bad --set value" -- "$COHORT" run "$WORK/good.yaml" --set dt=-1 --quiet
expect_text "--set dt=-1.*dt" "$WORK/stderr" "the --set is named"
expect_exit 2 "--set typo" -- "$COHORT" run "$WORK/good.yaml" --set controller.kf=2 --quiet
expect_text "kf" "$WORK/stderr" "the mistyped key is named"

# Usage errors.
expect_exit 2 "unknown scenario" -- "$COHORT" run no_such_scenario --quiet
expect_text "formation_square" "$WORK/stderr" "the built-in names are listed"
expect_exit 2 "unknown option" -- "$COHORT" run --no-such-flag
expect_exit 2 "no subcommand" -- "$COHORT"
finish
