#!/usr/bin/env bash
# clang-format check on every C++ file; with no argument also clang-tidy on the library, CLI and
# Python binding sources (needs build/ configured, for compile_commands.json).
set -euo pipefail
cd "$(dirname "$0")/.."
mapfile -t files < <(git ls-files '*.cpp' '*.hpp')
clang-format --dry-run -Werror "${files[@]}"
echo "lint: clang-format clean (${#files[@]} files)"
[[ "${1:-}" == --format-only ]] && exit 0
mapfile -t sources < <(git ls-files 'src/*.cpp' 'apps/*.cpp' 'python/src/*.cpp' 'runtime/*.cpp')
# GCC-only warning flags in the compile commands are unknown to clang: not a finding.
set +e
printf '%s\n' "${sources[@]}" |
  xargs -P "$(nproc)" -n 4 clang-tidy -p build --quiet --extra-arg=-Wno-unknown-warning-option \
  >build/clang-tidy.log 2>&1
status=$?
set -e
grep -v -E '^[0-9]+ warnings( and [0-9]+ errors?)? generated|^Suppressed|^Use -header-filter' build/clang-tidy.log || true
[[ $status -eq 0 ]] || { echo "lint: clang-tidy found problems" >&2; exit 1; }
echo "lint: clang-tidy clean (${#sources[@]} files)"
