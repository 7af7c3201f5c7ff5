#!/usr/bin/env bash
# Every built-in scenario, mutated many ways (tests/cli/mutate.py): validate and a short run end
# with exit 0, 1 or 2 and a one-line error, never a signal, an abort, a timeout or a completed run
# with a non-finite number.
set -uo pipefail
here=$(cd "$(dirname "$0")" && pwd)
rm -rf "$2" && mkdir -p "$2"
/usr/bin/python3 "$here/mutate.py" "$1" "$here/../../scenarios" "$2"
