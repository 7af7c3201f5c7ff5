#!/usr/bin/env bash
# Installs what is missing, builds, and runs every test: the unit and conformance suites, every
# built-in scenario with --check, the CLI tests; then the same suite under AddressSanitizer and
# UndefinedBehaviorSanitizer (skip with COHORT_SKIP_SANITIZERS=1), then clang-format and clang-tidy.
# Each phase's wall time is printed at the end, so a slow CI run says where its time went.
set -euo pipefail
cd "$(dirname "$0")"

phases=()
phase() {  # phase NAME COMMAND...: runs COMMAND, records how long it took, returns its status
  local name=$1 start=$SECONDS status=0
  shift
  "$@" || status=$?
  local note=""
  [[ $status -eq 0 ]] || note=" (failed, exit $status)"
  phases+=("$(printf '%-12s %5d s%s' "$name" $((SECONDS - start)) "$note")")
  return "$status"
}
fuzz_pid=
report() {
  [[ -z "$fuzz_pid" ]] || kill "$fuzz_pid" 2>/dev/null || true
  printf 'test.sh: %s\n' "${phases[@]}" "$(printf '%-12s %5d s' total "$SECONDS")"
}
trap report EXIT

phase bootstrap env COHORT_LINT=1 scripts/bootstrap.sh

phase build scripts/build.sh
phase ctest ctest --test-dir build --output-on-failure --parallel "$(nproc)"

if [[ "${COHORT_SKIP_SANITIZERS:-0}" != 1 ]]; then
  # -O1: the sanitizers' own advice for usable reports, and about 40 % less compile time than
  # RelWithDebInfo's -O2 (the build is this script's longest phase). -g1 keeps the line tables, so
  # a report still names file and line, at about a fifth less compile time than full -g.
  phase asan-build env COHORT_BUILD_DIR=build-asan COHORT_BUILD_TYPE=RelWithDebInfo \
    scripts/build.sh -DCOHORT_SANITIZE=ON "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG"
  # Under the sanitizers: everything whose C++ is ours, except what only repeats it at length
  # (the browser and figure checks run no C++ of ours beyond a plain run; the rescue mission's
  # lockstep run is 17 processes for 12,000 steps, the same code paths as the shorter lockstep
  # runs). The Release suite above runs them all, and the Fast DDS test, which the sanitizer build
  # leaves out (tests/CMakeLists.txt).
  phase asan-ctest env ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    ctest --test-dir build-asan --output-on-failure --parallel "$(nproc)" \
    --label-exclude 'browser|figures' --exclude-regex '^dds\.lockstep_test\.rescue_mission$'
fi

# The libFuzzer target on the scenario loader, for a bounded time (skip with COHORT_SKIP_FUZZ=1).
# Its build is a phase of its own; the fuzzing itself (one core) runs beside the lint.
if [[ "${COHORT_SKIP_FUZZ:-0}" != 1 ]]; then
  phase fuzz-build scripts/fuzz.sh --build-only
  scripts/fuzz.sh --run-only >build-fuzz/fuzz.log 2>&1 &
  fuzz_pid=$!
fi

phase lint scripts/lint.sh

if [[ -n "$fuzz_pid" ]]; then
  pid=$fuzz_pid
  fuzz_pid=
  status=0
  phase fuzz-wait wait "$pid" || status=$?
  cat build-fuzz/fuzz.log
  [[ $status -eq 0 ]] || { echo "test.sh: the fuzzer failed (exit $status)" >&2; exit 1; }
fi
