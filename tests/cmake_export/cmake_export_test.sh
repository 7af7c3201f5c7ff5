#!/usr/bin/env bash
# Installs the build tree into a scratch prefix, builds tests/cmake_export against it as a
# separate project, and runs it and the installed CLI from a folder outside both trees.
# $1 the build tree, $2 a scratch folder, $3 the CMake generator, $4 the C++ compiler, $5 a
# compiler launcher (may be empty).
set -euo pipefail
build=$1 work=$2 generator=$3 cxx=$4 launcher=${5:-}
here=$(cd "$(dirname "$0")" && pwd)
rm -rf "$work" && mkdir -p "$work/run"
prefix=$work/prefix

cmake --install "$build" --prefix "$prefix" >"$work/install.log"
cmake -S "$here" -B "$work/build" -G "$generator" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_CXX_COMPILER="$cxx" ${launcher:+-DCMAKE_CXX_COMPILER_LAUNCHER="$launcher"} \
  -DCMAKE_PREFIX_PATH="$prefix" -DCOHORT_EXPECTED_PREFIX="$prefix" \
  -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF >"$work/configure.log"
cmake --build "$work/build" >"$work/build.log"

cd "$work/run"
"$work/build/downstream"
# The installed CLI runs a built-in scenario with its checks.
"$prefix/bin/cohort" run formation_square --check --quiet --out "$work/run/formation_square"
test -f "$work/run/formation_square/replay.html"
echo "installed cohort ran formation_square"
# With DDS, the installed cohort becomes the installed cohort-dds for the DDS commands.
if [[ -x "$prefix/bin/cohort-dds" ]]; then
  help=$("$prefix/bin/cohort" world --help)  # whole, so grep -q cannot cut the pipe (pipefail)
  grep -q -- --lockstep <<<"$help"
  echo "installed cohort world --help answered through cohort-dds"
fi
