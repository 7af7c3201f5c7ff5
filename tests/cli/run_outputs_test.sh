#!/usr/bin/env bash
# The run folder's contract, --check exit codes, --set, and determinism: two runs of a scenario
# give byte-identical files (summary.json up to its wall_time_s).
source "$(dirname "$0")/lib.sh"

expect_exit 0 "list" -- "$COHORT" list
for name in formation_square formation_hexagon containment_static formation_containment_sine \
            apf_single_agent apf_reciprocal; do
  expect_text "^$name +[A-Za-z]" "$WORK/stdout" "list shows $name with a description"
done

expect_exit 0 "validate" -- "$COHORT" validate formation_containment_sine
expect_text "Laplacian eigenvalues" "$WORK/stdout" "validate prints the spectrum"
expect_text "holds +Assumption 2" "$WORK/stdout" "validate reports Assumption 2"

for k in 1 2; do
  expect_exit 0 "run $k" -- "$COHORT" run formation_containment_sine --out "$WORK/run$k" --quiet
done
for f in trajectory.csv metrics.csv scenario.resolved.yaml replay.html scene.json agent_metrics.csv \
         obstacles.csv links.csv; do
  if cmp -s "$WORK/run1/$f" "$WORK/run2/$f"; then passes=$((passes + 1)); else
    echo "FAIL: $f differs between two runs"; failures=$((failures + 1)); fi
done
if diff <(grep -v wall_time_s "$WORK/run1/summary.json") <(grep -v wall_time_s "$WORK/run2/summary.json") >/dev/null; then
  passes=$((passes + 1)); else echo "FAIL: summary.json differs"; failures=$((failures + 1)); fi

expect_text '"format":"cohort-replay/1"' "$WORK/run1/replay.html" "replay.html holds the run's data"
expect_exit 0 "--no-replay" -- "$COHORT" run containment_static --no-replay --quiet --out "$WORK/norep"
if [[ -f "$WORK/norep/trajectory.csv" && ! -e "$WORK/norep/replay.html" ]]; then passes=$((passes + 1)); else
  echo "FAIL: --no-replay still wrote replay.html"; failures=$((failures + 1)); fi
expect_text '^  replay: false$' "$WORK/norep/scenario.resolved.yaml" "--no-replay is recorded as output.replay"

expect_text '^t,id,role,kind,x,y,z,vx,vy,vz,yaw$' <(head -1 "$WORK/run1/trajectory.csv") "trajectory header"
expect_text '^t,formation_error,containment_error,min_obstacle_margin,min_agent_margin' \
  <(head -1 "$WORK/run1/metrics.csv") "metrics header"
rows=$(($(wc -l <"$WORK/run1/metrics.csv") - 1))
if [[ $rows -eq 3001 ]]; then passes=$((passes + 1)); else
  echo "FAIL: metrics.csv has $rows rows, expected 3001 (t = 0 .. 30 s)"; failures=$((failures + 1)); fi
for key in '"scenario"' '"wall_time_s"' '"settling_time"' '"per_follower"' '"min_agent_margin"' \
           '"max_final_distance"' '"passed"'; do
  expect_text "$key" "$WORK/run1/summary.json" "summary has $key"
done

# The resolved scenario runs again to the same trajectory.
expect_exit 0 "resolved rerun" -- "$COHORT" run "$WORK/run1/scenario.resolved.yaml" --out "$WORK/rerun" --quiet
if cmp -s "$WORK/run1/trajectory.csv" "$WORK/rerun/trajectory.csv"; then passes=$((passes + 1)); else
  echo "FAIL: the resolved scenario gives another trajectory"; failures=$((failures + 1)); fi

# Another seed draws other starts.
expect_exit 0 "seed 7" -- "$COHORT" run formation_containment_sine --set seed=7 --out "$WORK/seed7" --quiet
if cmp -s "$WORK/run1/trajectory.csv" "$WORK/seed7/trajectory.csv"; then
  echo "FAIL: seed 7 gave the same trajectory as seed 1"; failures=$((failures + 1)); else passes=$((passes + 1)); fi

# --check: an impossible expectation fails with exit 1 and says which.
expect_exit 1 "failing expectation" -- "$COHORT" run containment_static --check --quiet \
  --out "$WORK/strict" --set 'expect={formation.final_error: {max: 0}, safety.collisions: {min: 5}}'
expect_text "expectation failed: safety.collisions" "$WORK/stderr" "the failed expectation is named"
expect_exit 0 "passing expectation" -- "$COHORT" run containment_static --check --out "$WORK/ok"
expect_text "every expectation held" "$WORK/stdout" "check reports success"

# --set reaches an agent by id.
expect_exit 0 "--set by id" -- "$COHORT" run containment_static --quiet --out "$WORK/setid" \
  --set agents.F1.start_region.min=[-4,-4] --set agents.F1.start_region.max=[-4,-4]
expect_text '"F1"' "$WORK/setid/summary.json" "the run with an override completes"
expect_text '^0,F1,follower,robot,-4,-4,0,' "$WORK/setid/trajectory.csv" "the override took effect"
finish
