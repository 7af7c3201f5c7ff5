#!/usr/bin/env bash
# What a person reads in the terminal: numbers with 3-4 significant digits and units, times on
# the step grid, every "none" said with its meaning, columns that line up, sorted eigenvalues,
# and a command line that names the nearest command or option.
source "$(dirname "$0")/lib.sh"

# Seven or more significant digits: binary noise like 0.35000000000000003 or a full double.
long_number='[1-9][0-9.]{6,}'

expect_exit 0 "run formation_containment_sine" -- "$COHORT" run formation_containment_sine \
  --set duration=6 --out "$WORK/sine" --no-replay
cp "$WORK/stdout" "$WORK/sine.txt"
expect_text '^formation_containment_sine: 600 steps, 6 s simulated in [0-9.]+ s$' "$WORK/sine.txt" "steps and times"
expect_text '^  formation   error final [0-9.]+ m, max [0-9.]+ m, settled within 0\.1 m at [0-9]+(\.[0-9]{1,2})? s$' \
  "$WORK/sine.txt" "formation line: units, settling time on the 0.01 s grid"
expect_text '^  containment 2/2 followers inside their leaders. hull, distance to it at the end [0-9.e-]+ m$' \
  "$WORK/sine.txt" "containment line says of what"
expect_text 'min margin to obstacles - \(no obstacles\), between agents [0-9.]+ m$' "$WORK/sine.txt" \
  "no obstacles said, not n/a"
expect_text 'inside the margin d_safe: 0 agent-obstacle pairs, 0 agent pairs; collisions 0$' \
  "$WORK/sine.txt" "violations say of what"
if grep -Eq "$long_number|n/a" "$WORK/sine.txt"; then
  echo "FAIL: long numbers or a bare n/a in the run summary"; grep -E "$long_number|n/a" "$WORK/sine.txt"
  failures=$((failures + 1)); else passes=$((passes + 1)); fi
# The data files keep full precision.
expect_text '"final_error": [0-9]\.[0-9]{8,}' "$WORK/sine/summary.json" "summary.json at full precision"

# No followers: no containment line. Never settled: said with its tolerance.
expect_exit 0 "run formation_hexagon, too short to settle" -- "$COHORT" run formation_hexagon \
  --set duration=0.35 --out "$WORK/hex" --no-replay
cp "$WORK/stdout" "$WORK/hex.txt"
expect_text '^formation_hexagon: 35 steps, 0\.35 s simulated' "$WORK/hex.txt" "0.35, not 0.35000000000000003"
expect_text 'never settled within 0\.1 m$' "$WORK/hex.txt" "never settled, with its meaning"
if grep -q containment "$WORK/hex.txt"; then
  echo "FAIL: a containment line without followers"; failures=$((failures + 1)); else passes=$((passes + 1)); fi
if grep -Eq "$long_number|n/a" "$WORK/hex.txt"; then
  echo "FAIL: long numbers or a bare n/a"; cat "$WORK/hex.txt"; failures=$((failures + 1)); else passes=$((passes + 1)); fi

# A negative coordinate of a start prints as -0.7, not -0.7000000000000001.
expect_exit 0 "validate with a negative start" -- "$COHORT" validate formation_hexagon \
  --set agents.L.start=[-0.7000000000000001,0.1]
cp "$WORK/stdout" "$WORK/validate.txt"
expect_text '^L +leader +[a-z-]+ +[a-z]+ +\[-0\.7, 0\.1, 0\] ' "$WORK/validate.txt" "start to 4 digits"
# Columns: every row of the agent table starts its columns at the header's positions.
/usr/bin/python3 - "$WORK/validate.txt" <<'PY' >"$WORK/columns" 2>&1
import re, sys
lines = open(sys.argv[1]).read().split("\n")
head = next(i for i, l in enumerate(lines) if l.startswith("id "))
starts = [m.start() for m in re.finditer(r"\S+", lines[head])]
rows = lines[head + 1:lines.index("", head)]
for row in rows:
    for s in starts[1:]:
        assert row[s - 1] == " " and row[s] != " ", (row, s)
# Eigenvalues sorted by real part, real ones without an imaginary part, no rounding noise.
eig = next(l for l in lines if l.startswith("Laplacian eigenvalues:")).split(":")[1].split()
reals = [float(re.match(r"-?[0-9.]+", e).group()) for e in eig]
assert reals == sorted(reals), eig
assert eig[0] == "0", eig
assert not any("e-" in e for e in eig), eig
print("columns aligned")
PY
expect_text "columns aligned" "$WORK/columns" "validate columns and eigenvalues"
expect_text '^assumptions of the report \(holds \| does not apply' "$WORK/validate.txt" "every status explained"
# In the report's order: 2, 3, 4.
order=$(grep -o '^  [a-z ,A-Z]* *Assumption [0-9]' "$WORK/validate.txt" | grep -o '[0-9]$' | tr -d '\n')
if [[ "$order" == "234" ]]; then passes=$((passes + 1)); else
  echo "FAIL: assumptions in the order $order, expected 234"; failures=$((failures + 1)); fi
expect_exit 0 "validate without followers" -- "$COHORT" validate formation_hexagon
expect_text '^  does not apply +Assumption 3' "$WORK/stdout" "an assumption that does not apply says so"

# list: descriptions start in one column.
expect_exit 0 "list" -- "$COHORT" list
columns=$(awk '{ match($0, /  +[^ ]/); print RSTART + RLENGTH - 1 }' "$WORK/stdout" | sort -u | wc -l)
if [[ $columns -eq 1 ]]; then passes=$((passes + 1)); else
  echo "FAIL: cohort list descriptions start in $columns different columns"; failures=$((failures + 1)); fi

# The command line.
expect_exit 2 "a mistyped command" -- "$COHORT" runn formation_hexagon
expect_text "^error: unknown command 'runn'; did you mean run\?$" "$WORK/stderr" "runn -> run"
expect_exit 2 "an unknown command" -- "$COHORT" frobnicate
expect_text "the commands are list, laws, validate, run" "$WORK/stderr" "the commands listed"
expect_exit 0 "--version" -- "$COHORT" --version
expect_text '^cohort [0-9]+\.[0-9]+\.[0-9]+$' "$WORK/stdout" "the version"
expect_exit 2 "run --seed 3" -- "$COHORT" run formation_hexagon --seed 3
expect_text "write --set seed=3$" "$WORK/stderr" "--seed suggests --set seed=3"
expect_exit 2 "a mistyped option" -- "$COHORT" run formation_hexagon --qiet
expect_text "did you mean --quiet\?" "$WORK/stderr" "--qiet -> --quiet"
expect_exit 2 "sweep --seeds 0" -- "$COHORT" sweep formation_hexagon --seeds 0
expect_text "at least 1" "$WORK/stderr" "--seeds 0"

# run --plots on a terminal says the figures are being made (matplotlib takes seconds); piped,
# stdout stays the list of what was written.
if command -v script >/dev/null && /usr/bin/python3 -c 'import matplotlib' 2>/dev/null; then
  script -qec "$(printf '%q ' "$COHORT" run formation_hexagon --set duration=1 --no-replay \
    --out "$WORK/plots" --plots)" /dev/null >"$WORK/plots.tty" 2>&1
  expect_text "making the figures of .*plots \(matplotlib\)" "$WORK/plots.tty" "--plots shows progress"
  expect_exit 0 "plot piped" -- "$COHORT" plot "$WORK/plots"
  if grep -q "making the figures" "$WORK/stdout" "$WORK/stderr"; then
    echo "FAIL: progress when not on a terminal"; failures=$((failures + 1)); else passes=$((passes + 1)); fi
fi
finish
