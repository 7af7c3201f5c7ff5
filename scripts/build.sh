#!/usr/bin/env bash
# Configures and builds into build/ (or $COHORT_BUILD_DIR) with CMake and Ninja.
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${COHORT_BUILD_DIR:-build}
cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE="${COHORT_BUILD_TYPE:-Release}" "$@" >/dev/null
cmake --build "$build_dir" --parallel "$(nproc)"
