#!/usr/bin/env bash
# Quick start: installs what is missing, builds, and runs `cohort ARGS...` (default: `run`, the
# built-in default scenario).
set -euo pipefail
cd "$(dirname "$0")"
scripts/bootstrap.sh
scripts/build.sh
if [[ $# -eq 0 ]]; then set -- run; fi
exec build/bin/cohort "$@"
