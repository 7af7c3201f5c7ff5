#!/usr/bin/env bash
# A free-running run says how it differed from lockstep (= `cohort run`): summary.json's `dds`
# block has the staleness of the commands applied (the age of the view each was decided from, in
# steps = control periods and in simulated s) and their latency (view sent to command received,
# wall s, and running free in control periods), and the console has one line saying the run was
# free-running and how stale and late it was. The figures must be present, finite and consistent:
# max >= p99 >= p90 >= p50 >= 0 and max >= mean >= 0, s = steps * dt, periods = latency * rate / dt,
# one staleness per agent-step that had a command in force; and in lockstep staleness is exactly 0.
source "$(dirname "$0")/lib.sh"
SCENARIO=${4:-formation_containment_sine}
RATE=2
sets=(--set duration=4)

# figures SUMMARY MODE RATE: checks the dds block of SUMMARY; prints what it found.
figures() {
  /usr/bin/python3 - "$@" <<'PY'
import json, math, sys
summary, mode, rate = sys.argv[1], sys.argv[2], float(sys.argv[3])
s = json.load(open(summary))
d = s["dds"]
dt = d["control_period_s"]
bad = []
def block(name):
    b = d.get(name)
    if not isinstance(b, dict):
        bad.append(f"{name}: missing ({b!r})"); return None
    keys = ["count", "mean", "p50", "p90", "p99", "max"]
    if any(k not in b or not isinstance(b[k], (int, float)) or not math.isfinite(b[k]) for k in keys):
        bad.append(f"{name}: not every figure is a finite number: {b}"); return None
    if not (b["max"] >= b["p99"] >= b["p90"] >= b["p50"] >= 0 and b["max"] >= b["mean"] >= 0):
        bad.append(f"{name}: out of order: {b}")
    if b["count"] <= 0: bad.append(f"{name}: no samples")
    return b
if d["mode"] != mode: bad.append(f"mode {d['mode']}, expected {mode}")
if not (isinstance(dt, float) and math.isfinite(dt) and dt > 0): bad.append(f"control period {dt!r}")
steps, steps_s = block("command_staleness_steps"), block("command_staleness_s")
lat = block("command_latency_s")
if steps and steps_s:
    for k in ["mean", "p50", "p90", "p99", "max"]:
        if abs(steps_s[k] - steps[k] * dt) > 1e-12 * max(1.0, steps[k]):
            bad.append(f"staleness {k}: {steps_s[k]} s is not {steps[k]} steps * {dt} s")
    for k in ["p50", "p90", "p99", "max"]:
        if steps[k] != int(steps[k]): bad.append(f"staleness {k} {steps[k]} is not a whole step")
    # One staleness per agent-step that had a command (nobody died here).
    dds = json.load(open(summary.replace("summary.json", "dds.json")))
    # (A command that outlived the delay its filter allowed for is not applied: the robot stops.)
    expected = (dds["steps"] * dds["agents"] - d["agent_steps_without_command"]
                - d["agent_steps_command_expired"])
    if steps["count"] != expected:
        bad.append(f"{steps['count']} staleness samples, expected {expected} "
                   "(steps x agents - held - expired)")
if mode == "lockstep":
    if steps and (steps["max"] != 0 or steps["mean"] != 0):
        bad.append(f"lockstep staleness is not exactly 0: {steps}")
    if d["command_latency_periods"] is not None: bad.append("lockstep has latency in periods")
    if d["agent_steps_without_command"] != 0: bad.append("lockstep held agents without a command")
else:
    per = block("command_latency_periods")
    if d["rate"] != rate: bad.append(f"rate {d['rate']}, expected {rate}")
    if per and lat:
        for k in ["mean", "p50", "p99", "max"]:
            if abs(per[k] - lat[k] * rate / dt) > 1e-9 * max(1.0, per[k]):
                bad.append(f"latency {k}: {per[k]} periods is not {lat[k]} s * {rate} / {dt}")
if bad:
    print("\n".join(bad)); sys.exit(1)
print(f"{mode}: staleness mean / p99 / max {steps['mean']:.3g} / {steps['p99']:g} / {steps['max']:g} steps, "
      f"command latency p50 / p99 {lat['p50'] * 1e3:.3g} / {lat['p99'] * 1e3:.3g} ms, {steps['count']} commands")
PY
}

for mode in free lockstep; do
  flag=(--rate "$RATE"); [[ $mode == lockstep ]] && flag=(--lockstep)
  expect_exit 0 "$mode: launch $SCENARIO" -- \
    "$COHORT" launch "$SCENARIO" "${flag[@]}" --domain "$DOMAIN" --out "$WORK/$mode" "${sets[@]}"
  cp "$WORK/stdout" "$WORK/$mode.stdout"; cp "$WORK/stderr" "$WORK/$mode.log"
  want=free-running; [[ $mode == lockstep ]] && want=lockstep
  if figures "$WORK/$mode/summary.json" "$want" "$RATE" >"$WORK/figures"; then
    passes=$((passes + 1)); cat "$WORK/figures"
  else
    failures=$((failures + 1)); sed "s/^/FAIL: $mode: /" "$WORK/figures"
  fi
  no_group_left "$mode: after the run" "$WORK/$mode.log"
done

# The console: running free says so, with the figures of its summary; lockstep does not.
line='free-running, so not lockstep.s \(= .cohort run..s\) run: commands acted on views [0-9.e+-]+ / [0-9.e+-]+ / [0-9.e+-]+ steps old'
expect_text "$line" "$WORK/free.stdout" "free: one console line says how the run differed"
max=$(/usr/bin/python3 -c 'import json,sys; print("%g" % json.load(open(sys.argv[1]))["dds"]["command_staleness_steps"]["max"])' "$WORK/free/summary.json")
expect_text " / $max steps old \(mean / p99 / max" "$WORK/free.stdout" "free: the console's max staleness is the summary's"
expect_text "ms after their view \(p50 / p99; [0-9.e+-]+ / [0-9.e+-]+ % of a step\)" "$WORK/free.stdout" \
  "free: the console has the latency, also as a share of a step"
if grep -q "free-running" "$WORK/lockstep.stdout"; then
  failures=$((failures + 1)); echo "FAIL: lockstep: the console says free-running"
else passes=$((passes + 1)); fi
finish
