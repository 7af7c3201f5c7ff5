#!/usr/bin/env bash
# Lockstep over DDS reproduces the simulator: `cohort launch SCENARIO --lockstep` and `cohort run
# SCENARIO` write the same trajectory (every number within 1e-9) and the same metrics.
source "$(dirname "$0")/lib.sh"
SCENARIO=${4:-formation_containment_sine}
# Further arguments are overrides for both runs (KEY=VALUE, as --set).
sets=()
for kv in "${@:5}"; do sets+=(--set "$kv"); done

expect_exit 0 "run $SCENARIO" -- "$COHORT" run "$SCENARIO" --quiet --out "$WORK/run" "${sets[@]}"
expect_exit 0 "launch $SCENARIO --lockstep" -- \
  "$COHORT" launch "$SCENARIO" --lockstep --domain "$DOMAIN" --liveness-timeout 20 --out "$WORK/dds" \
  "${sets[@]}"
cp "$WORK/stderr" "$WORK/launch.log"
for f in trajectory.csv metrics.csv summary.json dds.json; do
  expect_text . "$WORK/dds/$f" "launch wrote $f"
done
if same_trajectory "$WORK/run/trajectory.csv" "$WORK/dds/trajectory.csv" >"$WORK/compare"; then
  passes=$((passes + 1)); sed 's/^/trajectory: /' "$WORK/compare"
else
  failures=$((failures + 1)); sed 's/^/FAIL: trajectory differs: /' "$WORK/compare"
fi
if cmp -s "$WORK/run/metrics.csv" "$WORK/dds/metrics.csv"; then
  passes=$((passes + 1))
else
  failures=$((failures + 1)); echo "FAIL: metrics.csv differs"
fi
expect_text '"mode": "lockstep"' "$WORK/dds/dds.json" "dds.json says lockstep"
# Nothing of the launch is left running.
no_group_left "after the run" "$WORK/launch.log"
finish
