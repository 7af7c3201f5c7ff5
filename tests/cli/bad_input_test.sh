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

# Every number has a finite range; sizes a run needs are refused at the key that asks for them.
two='name: t
dt: 0.01
duration: 1
agents:
  - {id: L, role: leader, control: goal, start: [0, 0], goal: [1, 0]}
  - {id: M, role: leader, control: goal, start: [0, 3], goal: [1, 3]}
  - {id: F, role: follower, start: [0.5, 1.5], hears: [L, M]}'
printf '%s\n' "$two" >"$WORK/two.yaml"
# bad_set NAME KEY-PATTERN --set...: validate exits 2 with one "error:" line naming KEY-PATTERN.
bad_set() {
  local name=$1 key=$2
  shift 2
  expect_exit 2 "$name" -- timeout 20 "$COHORT" validate "$WORK/two.yaml" "$@" &&
    expect_text "^error: .*$key" "$WORK/stderr" "$name names $key" &&
    [[ $(wc -l <"$WORK/stderr") -eq 1 ]] || { echo "FAIL: $name: not one line"; failures=$((failures + 1)); }
}
bad_set huge_start 'agents\[0\]\.start.*\[-1e\+06, 1e\+06\]' --set 'agents.L.start=[1e300, 0]'
bad_set huge_region 'start_region\.min' \
  --set 'agents.F={id: F, role: follower, start_region: {min: [-1e300, 0], max: [1, 1]}, hears: [L, M]}'
bad_set huge_offset 'offset' --set 'agents.L.offset=[0, -1e300]'
bad_set huge_formation 'formations\[1\]' --set 'resilience.formations=[[[0, 0]], [[1e300, 0], [0, 1]]]'
bad_set huge_delay 'network.delay' --set network.delay=1e300
bad_set long_delay 'network.delay.*steps of messages' --set network.delay=5000
bad_set huge_sensor 'sensor_range' --set agents.L.sensor_range=1e308
bad_set many_agents 'generate.swarms' --set generate.swarms=100000000
bad_set many_agents2 'generate.swarms.*limit' --set generate.swarms=1000000
bad_set long_duration 'duration' --set duration=1e18
bad_set tiny_dt 'duration.*steps, more than the limit' --set dt=1e-300
bad_set truncated_steps 'duration' --set duration=42949673
bad_set zero_steps 'duration.*0 steps' --set duration=0.001
bad_set huge_int 'trajectory_every' --set output.trajectory_every=99999999999
bad_set expect_typo "did you mean 'formation.final_error'" --set 'expect={formation.final_eror: {max: 1}}'
bad_set start_in_obstacle "'L' overlaps obstacle" --set 'obstacles=[{shape: sphere, center: [0, 0], radius: 1}]'
bad_set bodies_overlap "overlaps the body of 'F'" --set 'agents.F.start=[0.1, 0.1]'
expect_exit 0 "intended overlap" -- "$COHORT" validate "$WORK/two.yaml" \
  --set 'obstacles=[{shape: sphere, center: [0, 0], radius: 1}]' --set allow_initial_overlap=true
expect_exit 0 "a summary path that exists" -- "$COHORT" validate "$WORK/two.yaml" \
  --set 'expect={containment.per_follower.0.inside: {equals: true}}'

# The file itself: not a regular file, too large, nested too deep, a quadratic key check.
expect_exit 2 "/dev/zero" -- timeout 10 "$COHORT" validate /dev/zero &&
  expect_text "character device" "$WORK/stderr" "/dev/zero is named a device"
mkfifo "$WORK/fifo"
expect_exit 2 "a FIFO" -- timeout 10 "$COHORT" validate "$WORK/fifo" &&
  expect_text "FIFO" "$WORK/stderr" "the FIFO is named"
expect_exit 2 "a folder" -- "$COHORT" validate "$WORK" &&
  expect_text "directory" "$WORK/stderr" "the folder is named"
head -c $((17 * 1024 * 1024)) /dev/zero | tr '\0' ' ' >"$WORK/big.yaml"
expect_exit 2 "17 MiB" -- timeout 10 "$COHORT" validate "$WORK/big.yaml" &&
  expect_text "16 MiB" "$WORK/stderr" "the size limit is named"
{ printf 'name: t\nx: '; head -c 10000 /dev/zero | tr '\0' '['; } >"$WORK/deep.yaml"
expect_exit 2 "10k-level nesting" -- timeout 10 "$COHORT" validate "$WORK/deep.yaml" &&
  expect_text "deep\.yaml:2:[0-9]+: .*nested too deep.*64" "$WORK/stderr" "deep nesting has line and column"
{ printf 'name: t\nx: '; head -c 100 /dev/zero | tr '\0' '['; head -c 100 /dev/zero | tr '\0' ']'; } >"$WORK/deep2.yaml"
expect_exit 2 "100-level nesting" -- "$COHORT" validate "$WORK/deep2.yaml" &&
  expect_text "deep2\.yaml:2:[0-9]+: .*nested more than 64" "$WORK/stderr" "the nesting limit is named"
# Aliases that expand to billions of values.
{ printf 'name: t\na: &a [1, 1, 1, 1, 1, 1, 1, 1, 1, 1]\n'; prev=a
  for k in b c d e f g h i j; do printf '%s: &%s [*%s, *%s, *%s, *%s, *%s, *%s, *%s, *%s, *%s, *%s]\n' $k $k $prev $prev $prev $prev $prev $prev $prev $prev $prev $prev; prev=$k; done; } >"$WORK/laughs.yaml"
expect_exit 2 "alias bomb" -- timeout 10 "$COHORT" validate "$WORK/laughs.yaml" &&
  expect_text "aliases" "$WORK/stderr" "the expansion is refused"
# 100k unknown keys: linear, so well within the timeout (it took minutes when quadratic).
{ printf 'name: t\n'; seq -f 'k%g: 1' 1 100000; } >"$WORK/keys.yaml"
expect_exit 2 "100k unknown keys" -- timeout 20 "$COHORT" validate "$WORK/keys.yaml" &&
  expect_text "keys\.yaml:2:1: k1: unknown key" "$WORK/stderr" "the first unknown key is named"

# Flags: out of range is a usage error (exit 2, one line), never a crash or a silent default.
for flags in "--steps 0" "--agents 0" "--warmup -1" "--threads -1" "--steps 99999999999"; do
  expect_exit 2 "bench $flags" -- timeout 20 "$COHORT" bench $flags &&
    expect_text "^error: --" "$WORK/stderr" "bench $flags names the flag"
done
expect_exit 2 "sweep --jobs 1000000" -- timeout 20 "$COHORT" sweep "$WORK/two.yaml" --jobs 1000000 \
  --out "$WORK/out-sweep" &&
  expect_text "^error: --jobs.*256" "$WORK/stderr" "the --jobs bound is named"

# Usage errors.
expect_exit 2 "unknown scenario" -- "$COHORT" run no_such_scenario --quiet
expect_text "formation_square" "$WORK/stderr" "the built-in names are listed"
expect_exit 2 "unknown option" -- "$COHORT" run --no-such-flag
expect_exit 2 "no subcommand" -- "$COHORT"
finish
