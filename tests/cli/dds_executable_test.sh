#!/usr/bin/env bash
# With the DDS runtime built, cohort runs every command but the DDS ones itself and becomes
# cohort-dds (next to it) for those, so that run, sweep, bench and validate start without loading
# the DDS library. From outside it must read as one program: the same help, the same usage errors,
# the same exit codes, whichever of the two answers.
source "$(dirname "$0")/lib.sh"
DDS="$(dirname "$COHORT")/cohort-dds"
if [[ ! -x "$DDS" ]]; then
  echo "built without DDS: no cohort-dds, nothing to check"
  finish
  exit
fi

# The point of the split: cohort does not link the DDS library, cohort-dds does. (ldd's output is
# read whole first: under pipefail, grep -q closing the pipe early could fail ldd with SIGPIPE.)
cohort_libs=$(ldd "$COHORT")
dds_libs=$(ldd "$DDS")
if grep -q libddsc <<<"$cohort_libs"; then
  echo "FAIL: cohort links libddsc"; failures=$((failures + 1))
else passes=$((passes + 1)); fi
if grep -q libddsc <<<"$dds_libs"; then passes=$((passes + 1)); else
  echo "FAIL: cohort-dds does not link libddsc"; failures=$((failures + 1)); fi

# same CODE DESCRIPTION ARGS...: cohort ARGS and cohort-dds ARGS (started under cohort's name,
# which the usage lines quote) exit with CODE and print the same bytes on stdout and stderr.
same() {
  local code=$1 what=$2
  shift 2
  expect_exit "$code" "$what (cohort)" -- "$COHORT" "$@" || return
  mv "$WORK/stdout" "$WORK/one.out" && mv "$WORK/stderr" "$WORK/one.err"
  expect_exit "$code" "$what (cohort-dds)" -- bash -c 'exec -a "$0" "$@"' "$COHORT" "$DDS" "$@" ||
    return
  if cmp -s "$WORK/one.out" "$WORK/stdout" && cmp -s "$WORK/one.err" "$WORK/stderr"; then
    passes=$((passes + 1))
  else
    echo "FAIL: $what: cohort and cohort-dds print differently"
    diff "$WORK/one.out" "$WORK/stdout" | head -5; diff "$WORK/one.err" "$WORK/stderr" | head -5
    failures=$((failures + 1))
  fi
}

same 0 "help" --help
expect_text '^  world ' "$WORK/stdout" "the help lists world"
expect_text '^  launch ' "$WORK/stdout" "the help lists launch"
same 0 "world's help" world --help
expect_text '--lockstep' "$WORK/stdout" "world's help has its options"
same 2 "no command"
same 2 "a misspelt DDS command" wrld rescue_mission
expect_text "did you mean world" "$WORK/stderr" "the hint names world"
same 2 "a DDS command without its scenario" launch
same 2 "an option world does not have" world rescue_mission --no-such-flag
same 0 "version" --version
same 0 "laws" laws
same 2 "run's usage error" run rescue_mission --seed 3
expect_text "write --set seed=3" "$WORK/stderr" "run's hint"

# Without its sibling, cohort still runs everything but the DDS commands, and says why those fail.
mkdir -p "$WORK/alone"
cp "$COHORT" "$WORK/alone/cohort"
expect_exit 2 "world without cohort-dds" -- "$WORK/alone/cohort" world rescue_mission
expect_text "cannot start .*cohort-dds" "$WORK/stderr" "the missing executable is named"
expect_exit 0 "run without cohort-dds" -- "$WORK/alone/cohort" run rescue_mission --quiet \
  --set duration=1 --out "$WORK/alone-run"
finish
