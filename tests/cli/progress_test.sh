#!/usr/bin/env bash
# Progress on a terminal: a run shows steps, simulated time, steps per second and ETA, redrawn in
# place on stderr, once it has taken longer than COHORT_PROGRESS_AFTER seconds (default 1; 0 here
# so a short run shows it); nothing with --quiet, when piped, or for a run shorter than a second.
# `script` (util-linux) gives the run a pseudo-terminal.
source "$(dirname "$0")/lib.sh"

if ! command -v script >/dev/null; then
  echo "FAIL: no \`script\` (util-linux/bsdutils) to give the run a terminal"; exit 1
fi

# on_tty OUT CMD...: runs CMD on a pseudo-terminal (stdout and stderr both), its output to OUT.
on_tty() {
  local out=$1
  shift
  script -qec "$(printf '%q ' "$@")" /dev/null >"$out" 2>&1
}

run=(run formation_containment_sine --out "$WORK/run")

export COHORT_PROGRESS_AFTER=0
if on_tty "$WORK/tty" "$COHORT" "${run[@]}"; then passes=$((passes + 1)); else
  echo "FAIL: the run on a terminal exited $?"; failures=$((failures + 1)); fi
expect_text 'step [0-9]+/3000 \([0-9]+%\)  t [0-9.]+/30 s  [0-9.]+k? steps/s  ETA [0-9.]+ s' \
  "$WORK/tty" "progress shows steps, simulated seconds, steps/s and ETA"
if [[ $(tr -cd '\r' <"$WORK/tty" | wc -c) -ge 2 ]]; then passes=$((passes + 1)); else
  echo "FAIL: the progress line is not redrawn in place (no carriage returns)"
  failures=$((failures + 1)); fi
expect_text '^formation_containment_sine: 3000 steps' <(tr '\r' '\n' <"$WORK/tty") \
  "the summary starts on a clean line after the progress"
expect_text 'results in' "$WORK/tty" "the summary follows"

on_tty "$WORK/tty-quiet" "$COHORT" "${run[@]}" --quiet
if [[ ! -s "$WORK/tty-quiet" ]]; then passes=$((passes + 1)); else
  echo "FAIL: --quiet on a terminal printed:"; head -c 300 "$WORK/tty-quiet"; echo
  failures=$((failures + 1)); fi

"$COHORT" "${run[@]}" >"$WORK/piped-out" 2>"$WORK/piped-err" </dev/null
if [[ ! -s "$WORK/piped-err" ]] && ! grep -q 'steps/s' "$WORK/piped-out"; then
  passes=$((passes + 1)); else
  echo "FAIL: piped output has progress:"; head -c 300 "$WORK/piped-err"; echo
  failures=$((failures + 1)); fi

# stdout piped, stderr still the terminal: silent too.
on_tty "$WORK/tty-stdout-piped" bash -c "\"$COHORT\" ${run[*]} >\"$WORK/out2\""
if ! grep -q 'steps/s' "$WORK/tty-stdout-piped"; then passes=$((passes + 1)); else
  echo "FAIL: progress while stdout is not a terminal"; failures=$((failures + 1)); fi

# The default: nothing for a run that takes well under a second.
unset COHORT_PROGRESS_AFTER
on_tty "$WORK/tty-short" "$COHORT" run formation_square --out "$WORK/short"
if ! grep -q 'steps/s' "$WORK/tty-short"; then passes=$((passes + 1)); else
  echo "FAIL: a run of a few milliseconds showed progress"; failures=$((failures + 1)); fi
finish
