#!/usr/bin/env bash
# cohort sweep: a row per seed, totals that add the rows up, seeds that differ.
source "$(dirname "$0")/lib.sh"

expect_exit 0 "sweep" -- "$COHORT" sweep formation_hexagon --seeds 6 --jobs 2 --out "$WORK/sweep"
expect_text "formation_hexagon: 6 runs" "$WORK/stdout" "the one-line table"
rows=$(($(wc -l <"$WORK/sweep/sweep.csv") - 1))
if [[ $rows -eq 6 ]]; then passes=$((passes + 1)); else
  echo "FAIL: sweep.csv has $rows rows, expected 6"; failures=$((failures + 1)); fi
expect_text '^seed,.*safety\.collisions.*expect\.passed' <(head -1 "$WORK/sweep/sweep.csv") "columns by dotted path"
# The totals agree with the rows: count the rows whose expect.passed is false.
col=$(head -1 "$WORK/sweep/sweep.csv" | tr ',' '\n' | grep -n '^expect\.passed$' | cut -d: -f1)
failed_rows=$(tail -n +2 "$WORK/sweep/sweep.csv" | cut -d, -f"$col" | grep -c false || true)
failed_total=$(grep -o '"expectation_failures": [0-9]*' "$WORK/sweep/totals.json" | grep -o '[0-9]*$')
if [[ "$failed_rows" == "$failed_total" ]]; then passes=$((passes + 1)); else
  echo "FAIL: totals say $failed_total failures, the rows $failed_rows"; failures=$((failures + 1)); fi
# Different seeds, different runs: the settling times are not all equal.
col=$(head -1 "$WORK/sweep/sweep.csv" | tr ',' '\n' | grep -n '^formation\.max_error$' | cut -d: -f1)
distinct=$(tail -n +2 "$WORK/sweep/sweep.csv" | cut -d, -f"$col" | sort -u | wc -l)
if [[ $distinct -gt 1 ]]; then passes=$((passes + 1)); else
  echo "FAIL: every seed gave the same run"; failures=$((failures + 1)); fi
# The same sweep again gives the same rows (but for wall time).
expect_exit 0 "sweep again" -- "$COHORT" sweep formation_hexagon --seeds 6 --jobs 1 --out "$WORK/again"
wall=$(head -1 "$WORK/sweep/sweep.csv" | tr ',' '\n' | grep -n '^wall_time_s$' | cut -d: -f1)
if diff <(cut -d, -f"$wall" --complement "$WORK/sweep/sweep.csv") \
        <(cut -d, -f"$wall" --complement "$WORK/again/sweep.csv") >/dev/null; then
  passes=$((passes + 1)); else echo "FAIL: the sweep depends on --jobs"; failures=$((failures + 1)); fi
expect_exit 2 "sweep of a bad scenario" -- "$COHORT" sweep no_such --seeds 2
finish
