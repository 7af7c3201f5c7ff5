#!/usr/bin/env bash
# examples/custom_controller against the installed package: installs the build tree into a
# scratch prefix, builds the example as a project of its own (find_package(cohort), cohort::cli),
# runs its scenario with its own command line and checks what the law achieves from the outside.
# $1 the build tree, $2 a scratch folder, $3 the CMake generator, $4 the C++ compiler, $5 a
# compiler launcher (may be empty), $6 the source tree.
set -uo pipefail
build=$1 work=$2 generator=$3 cxx=$4 launcher=${5:-} source=$6
example=$source/examples/custom_controller
prefix=$work/prefix
rm -rf "$work" && mkdir -p "$work/run"
set -e
cmake --install "$build" --prefix "$prefix" >"$work/install.log"
cmake -S "$example" -B "$work/build" -G "$generator" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_CXX_COMPILER="$cxx" ${launcher:+-DCMAKE_CXX_COMPILER_LAUNCHER="$launcher"} \
  -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF >"$work/configure.log"
cmake --build "$work/build" >"$work/build.log"
set +e
# The helpers of the CLI tests, on the example's own command line.
source "$source/tests/cli/lib.sh" "$work/build/my_cohort" "$work/checks"
cd "$work/run"

# Its command line knows the law and its parameter table, besides the built-ins.
expect_exit 0 "laws" -- "$COHORT" laws
expect_text '^distance_formation ' "$WORK/stdout" "laws lists the registered law"
expect_text '^    k = 0.5  \[0, 100\]' "$WORK/stdout" "laws lists its parameter k"
expect_text '^formation ' "$WORK/stdout" "laws lists the built-in formation law"

# The scenario meets its `expect:` (xi_norm of the law, no collision).
expect_exit 0 "run --check" -- "$COHORT" run "$example/distance_pentagon.yaml" --check --quiet \
  --out "$work/run/pentagon"
# From the outside: every one of the 10 inter-agent distances within 1 cm of the pentagon's at
# the end (side 2.3511 m, diagonal 3.8042 m for circumradius 2 m), computed from trajectory.csv.
if /usr/bin/python3 - "$work/run/pentagon/trajectory.csv" <<'PY'; then
import csv, math, sys
rows = list(csv.DictReader(open(sys.argv[1])))
last = float(rows[-1]["t"])
p = {r["id"]: (float(r["x"]), float(r["y"])) for r in rows if float(r["t"]) == last}
h = {"A": (0.0, 2.0), "B": (-1.9021, 0.618), "C": (-1.1756, -1.618), "D": (1.1756, -1.618),
     "E": (1.9021, 0.618)}
worst = max(abs(math.dist(p[i], p[j]) - math.dist(h[i], h[j]))
            for i in h for j in h if i < j)
print(f"largest final distance error {worst:.2e} m at t = {last}")
sys.exit(0 if worst < 0.01 else 1)
PY
  passes=$((passes + 1))
else
  echo "FAIL: the final inter-agent distances are not the pentagon's"; failures=$((failures + 1))
fi
# The resolved scenario names the law and its parameters, and runs again to the same bytes.
expect_text 'control: \{law: distance_formation, params: \{k: 0.3\}\}' \
  "$work/run/pentagon/scenario.resolved.yaml" "resolved scenario keeps the law"
expect_exit 0 "rerun resolved" -- "$COHORT" run "$work/run/pentagon/scenario.resolved.yaml" \
  --quiet --no-replay --out "$work/run/again"
cmp -s "$work/run/pentagon/trajectory.csv" "$work/run/again/trajectory.csv" &&
  passes=$((passes + 1)) || { echo "FAIL: the resolved scenario runs differently"; failures=$((failures + 1)); }

# Bad input: exit 2, one line with file:line:col, key and the nearest name.
sed 's/params: {k: 0.3}/params: {kk: 0.3}/' "$example/distance_pentagon.yaml" >bad_param.yaml
expect_exit 2 "unknown parameter" -- "$COHORT" validate bad_param.yaml
expect_text "^error: bad_param.yaml:[0-9]+:[0-9]+: kinds.robot.control.params.kk: unknown parameter 'kk'.*did you mean 'k'\?" \
  "$WORK/stderr" "unknown parameter names file:line:col and suggests k"
sed 's/params: {k: 0.3}/params: {k: -1}/' "$example/distance_pentagon.yaml" >bad_range.yaml
expect_exit 2 "parameter out of range" -- "$COHORT" validate bad_range.yaml
expect_text "^error: bad_range.yaml:[0-9]+:[0-9]+: kinds.robot.control.params.k: .*\[0, 100\]" \
  "$WORK/stderr" "out-of-range parameter names its range"
sed 's/law: distance_formation/law: distance_fromation/' "$example/distance_pentagon.yaml" >bad_law.yaml
expect_exit 2 "unknown law" -- "$COHORT" run bad_law.yaml --out bad
expect_text "unknown control law 'distance_fromation'; did you mean 'distance_formation'\?" \
  "$WORK/stderr" "unknown law suggests the registered one"
# A law the registry refuses (here: a built-in's name), handed to cohort::cli::main: one error
# line and exit 1, not an exception escaping main (which would abort with 134).
mkdir -p "$work/taken"
cat >"$work/taken/main.cpp" <<'CPP'
#include <cohort/cli.hpp>
int main(int argc, char** argv) {
  cohort::Law law;
  law.name = "formation";
  law.decide = [](const cohort::LawInput&, cohort::AgentMemory&) { return cohort::LawOutput{}; };
  return cohort::cli::main(argc, argv, {law});
}
CPP
cat >"$work/taken/CMakeLists.txt" <<'CMAKE'
cmake_minimum_required(VERSION 3.22)
project(taken LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(cohort 0.1 CONFIG REQUIRED)
add_executable(taken main.cpp)
target_link_libraries(taken PRIVATE cohort::cli)
CMAKE
if cmake -S "$work/taken" -B "$work/taken/build" -G "$generator" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_CXX_COMPILER="$cxx" ${launcher:+-DCMAKE_CXX_COMPILER_LAUNCHER="$launcher"} \
  -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF >"$work/taken.log" 2>&1 &&
  cmake --build "$work/taken/build" >>"$work/taken.log" 2>&1; then
  expect_exit 1 "refused law" -- "$work/taken/build/taken" list
  expect_text "^error: .*control law 'formation'" "$WORK/stderr" "the refused law is named"
else
  echo "FAIL: the refused-law program did not build (see $work/taken.log)"; failures=$((failures + 1))
fi
# The plain cohort command line does not know the example's law.
expect_exit 2 "cohort without the law" -- "$prefix/bin/cohort" validate "$example/distance_pentagon.yaml"
expect_text "unknown control law 'distance_formation'" "$WORK/stderr" "cohort does not know it"
finish
