#!/usr/bin/env bash
# clang-format check on every C++ file; with no argument also clang-tidy (needs build/ configured).
set -euo pipefail
cd "$(dirname "$0")/.."
mapfile -t files < <(git ls-files '*.cpp' '*.hpp')
clang-format --dry-run -Werror "${files[@]}"
echo "lint: clang-format clean (${#files[@]} files)"
[[ "${1:-}" == --format-only ]] && exit 0
mapfile -t sources < <(git ls-files 'src/*.cpp' 'apps/*.cpp')
clang-tidy -p build --quiet "${sources[@]}"
echo "lint: clang-tidy clean (${#sources[@]} files)"
