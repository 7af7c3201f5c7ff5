#!/usr/bin/env bash
# run.h5 (cohort run --format hdf5|both): read back from outside with h5py, it holds the same
# numbers as trajectory.csv, metrics.csv and agent_metrics.csv (NaN where a cell is empty), with
# units on every dataset; pandas takes its columns; the run folder's rules hold for it; the
# figures read it.
source "$(dirname "$0")/lib.sh"
PY=/usr/bin/python3

if ! "$COHORT" run formation_square --out "$WORK/probe" --format hdf5 --quiet 2>"$WORK/probe.err"; then
  if grep -q "built without HDF5" "$WORK/probe.err"; then
    # A build configured with -DCOHORT_WITH_HDF5=OFF: the refusal is the behaviour to check.
    expect_exit 2 "--format hdf5 without HDF5 is bad input" -- \
      "$COHORT" run formation_square --out "$WORK/none" --format hdf5 --quiet
    expect_text "built without HDF5" "$WORK/stderr" "says why"
    finish
    exit $?
  fi
fi

cat >"$WORK/car.yaml" <<'YAML'
name: h5_check
duration: 4
dt: 0.01
controller: {k_f: 1.5, gamma: 0.3, switching: tanh, boundary_layer: 0.05}
kinds:
  car: {radius: 0.2, u_max: 1.5, dynamics: {type: unicycle, lookahead: 0.25}}
agents:
  - {id: L, role: leader, control: path, start: [0, 0], motion: {type: velocity, velocity: [0.3, 0.1]}}
  - {id: C, role: follower, kind: car, control: formation, offset: [-1, 1], hears: [L], start: [-3, 2], heading: 2.5}
YAML

compare() {  # compare RUN_DIR: run.h5 against the CSV files of the same folder
  "$PY" - "$1" <<'PY'
import csv, math, sys
import h5py, numpy as np
d = sys.argv[1]
def rows(name):
    with open(f"{d}/{name}", newline="") as f:
        r = list(csv.reader(f))
    return r[0], r[1:]
def num(c):
    return float(c) if c else math.nan
def same(a, b, what):
    a = np.asarray(a, dtype=float); b = np.asarray(b, dtype=float)
    if a.shape != b.shape or not np.array_equal(a, b, equal_nan=True):
        sys.exit(f"{what}: run.h5 {a.shape} differs from the CSV {b.shape}")
with h5py.File(f"{d}/run.h5", "r") as f:
    assert f.attrs["format"] == "cohort-run/1", f.attrs["format"]
    ids = [s.decode() for s in f["agents/id"][()]]
    n = len(ids)
    head, body = rows("trajectory.csv")
    s = len(body) // n
    assert s * n == len(body) and s > 1
    assert [r[1] for r in body[:n]] == ids
    assert [s_.decode() for s_ in f["agents/role"][()]] == [r[2] for r in body[:n]]
    g = f["trajectory"]
    same(g["t"][()], [num(r[0]) for r in body[::n]], "t")
    for k, c in enumerate(("x", "y", "z", "vx", "vy", "vz", "yaw")):
        same(g[c][()], np.array([num(r[4 + k]) for r in body]).reshape(s, n), c)
        assert g[c].attrs["units"] == ("m" if k < 3 else "m/s" if k < 6 else "rad"), c
        assert g[c].chunks is not None and g[c].compression == "gzip", c
    head, body = rows("metrics.csv")
    metrics_rows = len(body)
    assert list(f["metrics"]) == sorted(head)
    for k, c in enumerate(head):
        same(f["metrics"][c][()], [num(r[k]) for r in body], c)
        assert f["metrics"][c].attrs["units"] in ("s", "m", "1"), c
    assert f["metrics/followers_inside"].dtype.kind == "i"
    # agent_metrics.csv: one row per agent that has a value, on the trajectory's times.
    _, body = rows("agent_metrics.csv")
    t = g["t"][()]
    for key, col in (("formation_error", 2), ("containment_error", 3)):
        grid = np.full((s, n), math.nan)
        for r in body:
            grid[int(np.searchsorted(t, float(r[0]))), ids.index(r[1])] = num(r[col])
        same(f["agent_metrics"][key][()], grid, key)
    # pandas: a DataFrame straight from the datasets.
    import pandas as pd
    m = pd.DataFrame({c: f["metrics"][c][()] for c in head})
    assert list(m.columns) == head and len(m) == metrics_rows
print("same")
PY
}

for scenario in formation_containment_sine "$WORK/car.yaml"; do
  name=$(basename "$scenario" .yaml)
  expect_exit 0 "$name --format both" -- "$COHORT" run "$scenario" --out "$WORK/$name-both" \
    --format both --quiet
  compare "$WORK/$name-both" >"$WORK/cmp" 2>&1
  expect_text '^same$' "$WORK/cmp" "$name: run.h5 holds the CSV's numbers"
done

# --format hdf5: run.h5 instead of the three CSV files, the rest as with CSV.
expect_exit 0 "--format hdf5" -- "$COHORT" run formation_containment_sine --out "$WORK/h5" \
  --format hdf5 --quiet
for f in trajectory.csv metrics.csv agent_metrics.csv; do
  if [[ -e $WORK/h5/$f ]]; then
    echo "FAIL: --format hdf5 wrote $f"
    failures=$((failures + 1))
  else
    passes=$((passes + 1))
  fi
done
expect_text '"run.h5"' "$WORK/h5/.cohort-run.json" "the manifest lists run.h5"
for f in links.csv obstacles.csv scene.json replay.html; do
  if cmp -s "$WORK/h5/$f" "$WORK/formation_containment_sine-both/$f"; then
    passes=$((passes + 1))
  else
    echo "FAIL: $f differs between --format hdf5 and both"
    failures=$((failures + 1))
  fi
done
"$PY" - "$WORK/h5/run.h5" "$WORK/formation_containment_sine-both/run.h5" >"$WORK/same" 2>&1 <<'PY'
import sys, h5py, numpy as np
a, b = (h5py.File(p, "r") for p in sys.argv[1:])
names = []
a.visit(names.append)
for k in names:
    if isinstance(a[k], h5py.Dataset):
        x, y = a[k][()], b[k][()]
        assert x.dtype == y.dtype and (np.array_equal(x, y, equal_nan=True) if x.dtype.kind == "f"
                                       else np.array_equal(x, y)), k
print("identical", len(names))
PY
expect_text '^identical [0-9]+$' "$WORK/same" "hdf5 and both write the same run.h5"

# The folder's rules: a CSV run over it removes run.h5 (cohort wrote it), keeps a user's file.
echo mine >"$WORK/h5/notes.txt"
expect_exit 0 "csv over an hdf5 run" -- "$COHORT" run formation_containment_sine \
  --out "$WORK/h5" --quiet
if [[ ! -e $WORK/h5/run.h5 && -e $WORK/h5/trajectory.csv && -e $WORK/h5/notes.txt ]]; then
  passes=$((passes + 1))
else
  echo "FAIL: a CSV run over an hdf5 run: $(ls "$WORK/h5" | tr '\n' ' ')"
  failures=$((failures + 1))
fi

expect_exit 2 "--format parquet is a usage error" -- "$COHORT" run formation_square \
  --out "$WORK/bad" --format parquet
expect_text "format" "$WORK/stderr" "names the flag"

# The figures from run.h5 alone, when matplotlib is there.
if "$PY" -c "import matplotlib" 2>/dev/null; then
  expect_exit 0 "a unicycle run as run.h5 only" -- "$COHORT" run "$WORK/car.yaml" \
    --out "$WORK/car-h5" --format hdf5 --quiet
  expect_exit 0 "cohort plot reads run.h5" -- "$COHORT" plot "$WORK/car-h5" --quiet
  expect_text '"errors.png"|errors' "$WORK/car-h5/.cohort-run.json" "the figures are listed"
fi
finish
