#!/usr/bin/env bash
# The safety filter under randomised starts: every built-in scenario with obstacles, and two with
# the potential field switched off (the filter alone must keep (5)-(6)), over 20 seeds each:
# no violation, no collision, no infeasible step. docs/safety.md has the 1,000-seed numbers.
source "$(dirname "$0")/lib.sh"

total() { grep -o "\"$1\": [0-9]*" "$2/totals.json" | head -1 | grep -o '[0-9]*$'; }  # the study's, not a grid point's
check_clean() {  # NAME DIR
  local v c e
  v=$(total runs_with_violations "$2"); c=$(total runs_with_collisions "$2"); e=$(total errors "$2")
  if [[ "$v" == 0 && "$c" == 0 && "$e" == 0 ]]; then passes=$((passes + 1)); else
    echo "FAIL: $1: $v runs with violations, $c with collisions, $e errors"
    failures=$((failures + 1))
  fi
}
for s in apf_single_agent formation_containment_sine heart_formation scaling_corridor \
         concave_trap rescue_mission; do
  expect_exit 0 "sweep $s with cbf" -- "$COHORT" sweep "$s" --seeds 20 --jobs 2 \
    --set safety.filter=cbf --out "$WORK/$s"
  check_clean "$s with cbf" "$WORK/$s"
done
for s in apf_single_agent heart_formation; do
  expect_exit 0 "sweep $s, cbf without APF" -- "$COHORT" sweep "$s" --seeds 20 --jobs 2 \
    --set safety.filter=cbf --set apf.enabled=false --out "$WORK/$s-bare"
  check_clean "$s, cbf without APF" "$WORK/$s-bare"
done
# Without either, the same starts do break (5): the check above can fail.
expect_exit 0 "sweep apf_single_agent without APF or filter" -- "$COHORT" sweep apf_single_agent \
  --seeds 5 --jobs 2 --set apf.enabled=false --out "$WORK/unsafe"
v=$(total runs_with_violations "$WORK/unsafe")
if [[ "$v" -gt 0 ]]; then passes=$((passes + 1)); else
  echo "FAIL: apf_single_agent without APF broke nothing: the sweep would not see a violation"
  failures=$((failures + 1))
fi
finish
