#!/usr/bin/env bash
# Builds the libFuzzer target on the scenario loader with clang (AddressSanitizer and
# UndefinedBehaviorSanitizer on) into build-fuzz/ and runs it for COHORT_FUZZ_SECONDS (default 60)
# from the built-in scenarios as seeds: each input is loaded, compiled and stepped a few steps
# (fuzz/scenario_loader_fuzz.cpp). Fails on a crash, a leak, a sanitizer report or a timeout.
# --build-only and --run-only do one half (test.sh runs the fuzzing beside the lint).
set -euo pipefail
cd "$(dirname "$0")/.."
mode=${1:-all}
case "$mode" in
  all | --build-only | --run-only) ;;
  *) echo "usage: scripts/fuzz.sh [--build-only | --run-only]" >&2; exit 2 ;;
esac
seconds=${COHORT_FUZZ_SECONDS:-60}
if [[ "$mode" != --run-only ]]; then
  # -O1: libFuzzer's advice, and a quicker build than -O2; -g1 (line tables) names file and line
  # in a report without the cost of full debug information.
  cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ \
    "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG" \
    -DCOHORT_FUZZ=ON -DCOHORT_BUILD_TESTS=OFF -DCOHORT_BUILD_APPS=OFF -DCOHORT_BUILD_PYTHON=OFF >/dev/null
  cmake --build build-fuzz --parallel "$(nproc)" --target cohort_scenario_fuzz
fi
[[ "$mode" == --build-only ]] && exit 0
[[ -x build-fuzz/bin/cohort_scenario_fuzz ]] || { echo "fuzz: build it first (scripts/fuzz.sh --build-only)" >&2; exit 1; }
corpus=build-fuzz/corpus
mkdir -p "$corpus"
cp scenarios/*.yaml "$corpus"/
UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 ASAN_OPTIONS=detect_leaks=1 \
  build-fuzz/bin/cohort_scenario_fuzz -max_total_time="$seconds" -max_len=65536 -rss_limit_mb=2048 \
  -timeout=10 -print_final_stats=1 -artifact_prefix=build-fuzz/ "$corpus" 2>&1 | tail -n 12
