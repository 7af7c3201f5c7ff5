#!/usr/bin/env bash
# `pip install .` offline: into a venv that sees Debian's setuptools, wheel and numpy
# (--system-site-packages), without build isolation (which would fetch setuptools from an index),
# reusing the configured build tree $3 for the extension. Then the installed package runs a
# scenario from a folder outside the source tree.
# $1 the Python interpreter, $2 the source tree, $3 the build tree, $4 a scratch folder.
set -euo pipefail
python=$1 source=$2 build=$3 work=$4
rm -rf "$work" && mkdir -p "$work"
"$python" -m venv --system-site-packages "$work/venv"
COHORT_CMAKE_BUILD_DIR=$build "$work/venv/bin/pip" install --no-index --no-build-isolation \
  --quiet --disable-pip-version-check "$source"
cd "$work"
"$work/venv/bin/python" - "$work/venv" <<'PY'
import pathlib, sys
import cohort
venv = pathlib.Path(sys.argv[1]).resolve()
where = pathlib.Path(cohort.__file__).resolve()
assert venv in where.parents, f"imported {where}, not the venv's copy"
summary = cohort.Simulation(cohort.Scenario.load("containment_static")).run()
assert summary["status"] == "completed" and summary["expect"]["passed"], summary["expect"]
print(f"pip install: cohort {cohort.__version__} from {where.parent.name}/, containment_static ran")
PY
