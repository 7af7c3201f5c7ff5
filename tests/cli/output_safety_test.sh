#!/usr/bin/env bash
# Outputs never destroy what cohort did not write, and a run that stops early keeps what it did
# (README "Output folders"; docs/ARCHITECTURE.md "The run folder"). Sentinel files in a scratch
# folder: refused targets keep them byte for byte, an earlier run is replaced file by file with
# the sentinels kept, concurrent runs never mix, SIGKILL at any moment leaves the target absent or
# one complete run, SIGINT/SIGTERM write an interrupted run, a failed run writes its folder.
source "$(dirname "$0")/lib.sh"
SCENARIO=formation_square
COHORT=$(realpath "$COHORT")
pass() { passes=$((passes + 1)); }
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
check() { if eval "$1"; then pass; else fail "$2"; fi; }
json() { /usr/bin/python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print(eval(sys.argv[2]))" "$@"; }
# No staging folder of a live or dead run shown as a result: nothing but what the test made.
visible_extra() { find "$1" -mindepth 1 -maxdepth 1 ! -name '.*' -printf '%f\n' | grep -v -x -F -f <(printf '%s\n' "${@:2}"); }

# Two reference runs, one per seed, to tell a complete run of either from a mix.
for s in 11 12; do
  "$COHORT" run $SCENARIO --set seed=$s --out "$WORK/ref$s" --quiet || fail "reference run seed $s"
done
# complete DIR: the manifest lists files that are all there, and every one is the run of the
# summary's seed (the same bytes as that seed's reference run).
complete() {
  local dir=$1 seed f
  [[ -f $dir/.cohort-run.json && -f $dir/summary.json ]] || return 1
  seed=$(json "$dir/summary.json" 'd["seed"]') || return 1
  [[ $(json "$dir/.cohort-run.json" 'd["seed"]') == "$seed" ]] || return 1
  for f in $(json "$dir/.cohort-run.json" '" ".join(d["files"])'); do
    [[ -e $dir/$f ]] || return 1
    [[ $f == summary.json || ! -e $WORK/ref$seed/$f ]] && continue
    cmp -s "$dir/$f" "$WORK/ref$seed/$f" || return 1
  done
}
check 'complete "$WORK/ref11" && complete "$WORK/ref12"' "the reference runs are complete runs"
check '! cmp -s "$WORK/ref11/trajectory.csv" "$WORK/ref12/trajectory.csv"' "seeds 11 and 12 differ"

# ---- refused before the run starts: exit 2, the path named, the sentinels untouched

mkdir -p "$WORK/notes" && echo "mine" >"$WORK/notes/keep.txt"
expect_exit 2 "a folder of other files" -- "$COHORT" run $SCENARIO --out "$WORK/notes"
expect_text "$WORK/notes: is a folder with 1 entry .*no cohort run wrote" "$WORK/stderr" \
  "the refusal names the folder and says why"
check '[[ $(cat "$WORK/notes/keep.txt") == mine && $(ls -A "$WORK/notes") == keep.txt ]]' \
  "the folder of other files is untouched"
echo "precious" >"$WORK/file.txt"
expect_exit 2 "a regular file" -- "$COHORT" run $SCENARIO --out "$WORK/file.txt"
expect_text "file.txt: is a file, not a folder" "$WORK/stderr" "a file is refused as a file"
check '[[ -f "$WORK/file.txt" && $(cat "$WORK/file.txt") == precious ]]' "the file is untouched"
safe_binary=$([[ -f $WORK/file.txt ]] && echo yes)
if mknod "$WORK/device" c 1 3 2>/dev/null; then
  expect_exit 2 "a device node" -- "$COHORT" run $SCENARIO --out "$WORK/device"
  expect_text "device: is a device" "$WORK/stderr" "a device is refused as a device"
  check '[[ -c "$WORK/device" ]]' "the device node is still a device"
else
  echo "skip: mknod refused here, no device node test"
fi
mkdir -p "$WORK/elsewhere" && echo "theirs" >"$WORK/elsewhere/keep.txt"
ln -s "$WORK/elsewhere" "$WORK/link"
expect_exit 2 "a symlink to another folder" -- "$COHORT" run $SCENARIO --out "$WORK/link"
expect_text "link: is a symbolic link" "$WORK/stderr" "a symlink is refused as a link"
check '[[ -L "$WORK/link" && $(ls -A "$WORK/elsewhere") == keep.txt ]]' \
  "the link and the folder it leads to are untouched"
mkdir -p "$WORK/here" && echo "cwd" >"$WORK/here/keep.txt"
expect_exit 2 "--out . with other content" -- bash -c "cd '$WORK/here' && '$COHORT' run $SCENARIO --out ."
expect_text "is the current folder" "$WORK/stderr" "the current folder is refused"
check '[[ $(ls -A "$WORK/here") == keep.txt ]]' "the current folder is untouched"
if [[ $safe_binary == yes ]]; then  # only a binary that refused a file is trusted with /
  expect_exit 2 "--out /" -- "$COHORT" run $SCENARIO --out /
  expect_text "^error: /: is the root folder" "$WORK/stderr" "/ is refused"
fi
expect_exit 2 "a path under a file" -- "$COHORT" run $SCENARIO --out "$WORK/file.txt/run"
check '[[ -z $(visible_extra "$WORK" ref11 ref12 notes file.txt device elsewhere link here stdout stderr) ]]' \
  "no refused run left a folder behind"
check '[[ -z $(find "$WORK" -maxdepth 1 -name ".*.cohort-*") ]]' "no refused run left a staging folder"
expect_exit 2 "sweep into a folder of other files" -- "$COHORT" sweep $SCENARIO --seeds 2 --out "$WORK/notes"
expect_exit 2 "plot into a folder of other files" -- "$COHORT" plot "$WORK/ref11" --out "$WORK/notes"
check '[[ $(ls -A "$WORK/notes") == keep.txt ]]' "sweep and plot left the folder of other files alone"

# ---- accepted: an empty folder, and an earlier run (its files replaced, the others kept)

mkdir -p "$WORK/empty"
expect_exit 0 "an empty folder" -- "$COHORT" run $SCENARIO --set seed=11 --out "$WORK/empty" --quiet
check 'complete "$WORK/empty"' "a complete run in the empty folder"
cp -r "$WORK/ref11" "$WORK/prev"
echo "notes" >"$WORK/prev/notes.txt" && mkdir "$WORK/prev/mine" && echo "x" >"$WORK/prev/mine/x"
inode=$(stat -c %i "$WORK/prev/notes.txt")
expect_exit 0 "replace an earlier run" -- \
  "$COHORT" run $SCENARIO --set seed=12 --no-replay --out "$WORK/prev" --quiet
check '[[ ! -e "$WORK/prev/replay.html" ]]' "the earlier run's replay.html (not in the new run) is gone"
check 'cmp -s "$WORK/prev/trajectory.csv" "$WORK/ref12/trajectory.csv"' "the new run's trajectory is in place"
check '[[ $(json "$WORK/prev/summary.json" "d[\"seed\"]") == 12 ]]' "the summary is the new run's"
check '[[ $(cat "$WORK/prev/notes.txt") == notes && $(stat -c %i "$WORK/prev/notes.txt") == "$inode" ]]' \
  "a file cohort did not write stays, the same file"
check '[[ $(cat "$WORK/prev/mine/x") == x ]]' "a folder cohort did not write stays"
check '[[ $(json "$WORK/prev/.cohort-run.json" "\"notes.txt\" in d[\"files\"]") == False ]]' \
  "the manifest lists only the run's files"
expect_exit 2 "an earlier run whose manifest is not one" -- bash -c \
  "echo '{}' >'$WORK/prev/.cohort-run.json' && '$COHORT' run $SCENARIO --out '$WORK/prev'"
expect_text "not a cohort manifest" "$WORK/stderr" "a broken manifest is named"

# ---- concurrent runs to one folder: always one complete run, never a mix

for trial in 1 2 3 4 5 6 7 8; do
  out="$WORK/race$trial"
  "$COHORT" run $SCENARIO --set seed=11 --out "$out" --quiet 2>"$WORK/race$trial-11.err" &
  a=$!
  "$COHORT" run $SCENARIO --set seed=12 --out "$out" --quiet 2>"$WORK/race$trial-12.err" &
  b=$!
  wait $a; ca=$?
  wait $b; cb=$?
  check '[[ $ca -eq 0 && $cb -eq 0 ]]' "race $trial: both runs succeed (exit $ca, $cb)"
  check 'complete "$out"' "race $trial: the folder holds one complete run"
done
check '[[ -z $(find "$WORK" -maxdepth 1 -name ".race*.cohort-*") ]]' "the races left no staging folder"

# ---- SIGKILL at random moments: the target absent or a complete run, the sentinels intact

RANDOM=7
mkdir -p "$WORK/kill"
for trial in 1 2 3 4 5 6 7 8 9 10; do
  out="$WORK/kill/run$trial"
  if ((trial % 2 == 0)); then  # half of them over an earlier run with a sentinel
    cp -r "$WORK/ref11" "$out" && echo "sentinel" >"$out/sentinel.txt"
  fi
  "$COHORT" run $SCENARIO --set seed=12 --out "$out" --quiet 2>/dev/null &
  pid=$!
  sleep "0.$(printf '%03d' $((RANDOM % 400)))"
  kill -9 $pid 2>/dev/null
  wait $pid 2>/dev/null
  if ((trial % 2 == 0)); then
    check 'complete "$out" && [[ $(cat "$out/sentinel.txt") == sentinel ]]' \
      "kill $trial: a complete run (of seed 11 or 12) and the sentinel"
  else
    check '[[ ! -e $out ]] || complete "$out"' "kill $trial: the target is absent or a complete run"
  fi
done
check '[[ -z $(find "$WORK/kill" -mindepth 1 -maxdepth 1 ! -name ".*" ! -name "run*") ]]' \
  "no stray folder shown as a result"
"$COHORT" run $SCENARIO --set seed=11 --out "$WORK/kill/run1" --quiet
check '[[ -z $(find "$WORK/kill" -maxdepth 1 -name ".run1.cohort-*") ]]' \
  "the next run removes the staging folders of killed runs"

# ---- SIGINT and SIGTERM: the step finishes, the run is written as interrupted, exit 130

for sig in INT TERM; do
  out="$WORK/interrupted-$sig"
  "$COHORT" run $SCENARIO --set duration=100000 --no-replay --out "$out" --quiet 2>"$WORK/$sig.err" &
  pid=$!
  sleep 1
  kill -$sig $pid
  wait $pid
  code=$?
  check '[[ $code -eq 130 ]]' "SIG$sig: exit $code, expected 130"
  check '[[ $(json "$out/summary.json" "d[\"status\"], d[\"reason\"], d[\"stopped\"]") == "('"'"'interrupted'"'"', '"'"'interrupted by SIG$sig'"'"', '"'"'signal'"'"')" ]]' \
    "SIG$sig: summary says interrupted, by what"
  t=$(json "$out/summary.json" 'd["sim_time"]')
  steps=$(json "$out/summary.json" 'd["steps"]')
  check '[[ $(json "$out/summary.json" "0 < d[\"sim_time\"] < 100000 and d[\"stopped_at\"] == d[\"sim_time\"]") == True ]]' \
    "SIG$sig: the time reached ($t s) is in the summary"
  check '[[ $(($(wc -l <"$out/metrics.csv") - 1)) -eq $((steps + 1)) ]]' \
    "SIG$sig: metrics.csv has a row for every step up to the stop ($steps)"
  last=$(tail -1 "$out/trajectory.csv" | cut -d, -f1)
  check '[[ $(json "$out/summary.json" "d[\"sim_time\"] == float(\"$last\")") == True ]]' \
    "SIG$sig: trajectory.csv ends at the time reached"
  check '[[ $(json "$out/.cohort-run.json" "d[\"status\"]") == interrupted ]]' "SIG$sig: the manifest too"
done
grep -q "interrupted (SIGINT) at t = " "$WORK/INT.err" && pass || fail "SIGINT: the message says so"
expect_exit 0 "plot an interrupted run" -- "$COHORT" plot "$WORK/interrupted-INT" --quiet
check '[[ -f "$WORK/interrupted-INT/errors.png" ]] && [[ $(json "$WORK/interrupted-INT/.cohort-run.json" "\"errors.png\" in d[\"files\"] and \"metrics.csv\" in d[\"files\"]") == True ]]' \
  "the figures of an interrupted run are added to its manifest"

# ---- a run the safety filter stops writes its folder as failed (exit 1)

cat >"$WORK/run_down.yaml" <<'EOF'
name: run_down
dt: 0.05
duration: 10
apf: {enabled: false}
safety: {filter: cbf}
agents:
  - {id: A, role: follower, control: goal, u_max: 0.5, sensor_range: 3, start: [0, 0], goal: [0, 0]}
obstacles:
  - {id: ram, shape: sphere, center: [6, 0, 0], radius: 0.5, motion: {type: velocity, velocity: [-2, 0, 0]}}
EOF
expect_exit 1 "a run the filter stops" -- "$COHORT" run "$WORK/run_down.yaml" --out "$WORK/failed" --quiet
expect_text "safety filter: no command within u_max" "$WORK/stderr" "the error says why"
check '[[ $(json "$WORK/failed/summary.json" "d[\"status\"], d[\"stopped\"], \"safety filter\" in d[\"reason\"], d[\"sim_time\"] < 10") == "('"'"'failed'"'"', '"'"'error'"'"', True, True)" ]]' \
  "the failed run's summary: status failed, the reason, the time"
check '[[ -s "$WORK/failed/trajectory.csv" && -f "$WORK/failed/replay.html" ]]' "the failed run's files are there"

# With safety.infeasible: relax the same run goes on to its end: the console and the summary say
# how many agent-steps had no command that kept (5)-(6), and the collision is still reported.
expect_exit 0 "a relaxed run goes on" -- \
  "$COHORT" run "$WORK/run_down.yaml" --set safety.infeasible=relax --no-replay --out "$WORK/relaxed"
expect_text "agent-steps and took the one that falls short by the least" "$WORK/stdout" "the console says the filter relaxed"
check '[[ $(json "$WORK/relaxed/summary.json" "d[\"status\"], d[\"sim_time\"], d[\"safety\"][\"filter_relaxed\"] > 0, d[\"safety\"][\"filter_infeasible\"], d[\"safety\"][\"collisions\"] > 0") == "('"'"'completed'"'"', 10.0, True, 0, True)" ]]' \
  "the relaxed run's summary: completed at 10 s, relaxed steps counted, the collision reported"
check '[[ $(grep -c "infeasible: relax" "$WORK/relaxed/scenario.resolved.yaml") == 1 ]]' \
  "the resolved scenario says relax"

# ---- stop: mission_done ends the rescue when its mission is done

expect_exit 0 "rescue_mission --check" -- "$COHORT" run rescue_mission --no-replay --out "$WORK/rescue" --quiet --check
check '[[ $(json "$WORK/rescue/summary.json" "d[\"status\"], d[\"stopped\"], d[\"stopped_at\"] == [p[\"t\"] for p in d[\"mission\"][\"phases\"] if p[\"name\"] == \"done\"][0], d[\"sim_time\"] < 600") == "('"'"'completed'"'"', '"'"'mission_done'"'"', True, True)" ]]' \
  "the rescue stops at its mission's done, completed"
expect_exit 0 "the stop can be switched off" -- \
  "$COHORT" run rescue_mission --no-replay --set stop.mission_done=false --set duration=400 --out "$WORK/rescue-on" --quiet
check '[[ $(json "$WORK/rescue-on/summary.json" "d[\"stopped\"], d[\"sim_time\"]") == "('"'"'duration'"'"', 400.0)" ]]' \
  "without the stop the rescue runs its duration"

# ---- sweep: the same rules; its files in a manifest

expect_exit 0 "sweep" -- "$COHORT" sweep $SCENARIO --seeds 2 --out "$WORK/sweep"
check '[[ $(json "$WORK/sweep/.cohort-run.json" "d[\"command\"], d[\"files\"]") == "('"'"'sweep'"'"', ['"'"'sweep.csv'"'"', '"'"'totals.json'"'"'])" ]]' \
  "sweep's folder has a manifest of its two files"
echo "mine" >"$WORK/sweep/notes.txt"
expect_exit 0 "sweep again" -- "$COHORT" sweep $SCENARIO --seeds 3 --out "$WORK/sweep"
check '[[ $(wc -l <"$WORK/sweep/sweep.csv") -eq 4 && $(cat "$WORK/sweep/notes.txt") == mine ]]' \
  "a second sweep replaces the first and keeps the other file"

# ---- sweep interrupted: the runs in flight finish their step and are written, exit 130

"$COHORT" sweep $SCENARIO --seeds 4 --jobs 2 --set duration=100000 --out "$WORK/sweep-int" \
  2>"$WORK/sweep-int.err" &
pid=$!
sleep 1
kill -INT $pid
wait $pid
code=$?
check '[[ $code -eq 130 ]]' "sweep SIGINT: exit $code, expected 130"
check '[[ $(json "$WORK/sweep-int/totals.json" "d[\"status\"], d[\"runs\"]") == "('"'"'interrupted'"'"', 2)" ]]' \
  "sweep SIGINT: totals say interrupted, with the 2 runs that had started"
check '[[ $(cut -d, -f7 "$WORK/sweep-int/sweep.csv" | tail -n +2 | sort -u) == interrupted ]]' \
  "sweep SIGINT: each row says its run was interrupted"

finish
