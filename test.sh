#!/usr/bin/env bash
# Installs what is missing, builds, and runs every test: the unit and conformance suites, every
# built-in scenario with --check, the CLI tests; then the same suite under AddressSanitizer and
# UndefinedBehaviorSanitizer (skip with COHORT_SKIP_SANITIZERS=1), then clang-format and clang-tidy.
set -euo pipefail
cd "$(dirname "$0")"
COHORT_LINT=1 scripts/bootstrap.sh

scripts/build.sh
ctest --test-dir build --output-on-failure --parallel "$(nproc)"

if [[ "${COHORT_SKIP_SANITIZERS:-0}" != 1 ]]; then
  COHORT_BUILD_DIR=build-asan COHORT_BUILD_TYPE=RelWithDebInfo scripts/build.sh -DCOHORT_SANITIZE=ON
  ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    ctest --test-dir build-asan --output-on-failure --parallel "$(nproc)"
fi

# The libFuzzer target on the scenario loader, for a bounded time (skip with COHORT_SKIP_FUZZ=1).
if [[ "${COHORT_SKIP_FUZZ:-0}" != 1 ]]; then scripts/fuzz.sh; fi

scripts/lint.sh
