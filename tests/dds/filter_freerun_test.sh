#!/usr/bin/env bash
# The safety filter running free (docs/safety.md, "Delay"; docs/distributed.md, "The filter
# running free"): with `safety.filter: cbf` and no APF, a free-running launch at 5x real time
# keeps (5) and (6) - no agent enters the margin d_safe - because each command is filtered for the
# age of its view plus the hold and acts no longer than that. With --hold 0 a command is valid only
# for the age its view had when decided, so every command still in force a step later expires:
# the world stops those robots and counts it (dds.agent_steps_command_expired > 0), and (5)-(6)
# still hold. Both runs: the staleness samples and the expired agent-steps add up to every
# agent-step that had a command.
source "$(dirname "$0")/lib.sh"
SCENARIO=${4:-apf_single_agent}
shift $(($# < 4 ? $# : 4))
sets=()
for s in "$@"; do sets+=(--set "$s"); done

# safe SUMMARY HOLD: (5)-(6) kept, the expired count there (and > 0 with hold 0), counts add up.
safe() {
  /usr/bin/python3 - "$@" <<'PY'
import json, sys
summary, hold = sys.argv[1], float(sys.argv[2])
s = json.load(open(summary))
sa, d = s["safety"], s["dds"]
dds = json.load(open(summary.replace("summary.json", "dds.json")))
bad = []
if d["mode"] != "free-running": bad.append(f"mode {d['mode']}")
if sa["filter"] != "cbf": bad.append(f"filter {sa['filter']}")
if sa["obstacle_violations"] != 0 or sa["agent_violations"] != 0 or sa["collisions"] != 0:
    bad.append(f"(5)/(6) broken: {sa['obstacle_violations']} / {sa['agent_violations']} "
               f"violations, {sa['collisions']} collisions")
if sa["filter_infeasible"] != 0: bad.append(f"the filter found no command {sa['filter_infeasible']} times")
expired = d.get("agent_steps_command_expired")
if not isinstance(expired, int) or expired < 0: bad.append(f"expired agent-steps {expired!r}")
elif hold == 0 and expired == 0: bad.append("with --hold 0 no command expired")
st = d["command_staleness_steps"]
total = dds["steps"] * dds["agents"] - d["agent_steps_without_command"]
if st["count"] + (expired or 0) != total:
    bad.append(f"{st['count']} applied + {expired} expired != {total} agent-steps with a command")
if bad:
    print("\n".join(bad)); sys.exit(1)
fmt = lambda x: "-" if x is None else f"{x:.3f}"
print(f"hold {hold:g}: margins {fmt(sa['min_obstacle_margin'])} / {fmt(sa['min_agent_margin'])} m, "
      f"{expired} agent-steps expired of {total}, staleness max {st['max']:g} steps")
PY
}

for hold in 0.2 0; do
  expect_exit 0 "hold $hold: launch $SCENARIO --rate 5" -- \
    "$COHORT" launch "$SCENARIO" --rate 5 --hold "$hold" --domain "$DOMAIN" --out "$WORK/h$hold" \
    --set safety.filter=cbf --set apf.enabled=false "${sets[@]}"
  cp "$WORK/stdout" "$WORK/h$hold.stdout"; cp "$WORK/stderr" "$WORK/h$hold.log"
  if safe "$WORK/h$hold/summary.json" "$hold" >"$WORK/safe"; then
    passes=$((passes + 1)); cat "$WORK/safe"
  else
    failures=$((failures + 1)); sed "s/^/FAIL: hold $hold: /" "$WORK/safe"
  fi
  no_group_left "hold $hold: after the run" "$WORK/h$hold.log"
done
expect_text "agent-steps stopped, their command older than its filter allowed for" "$WORK/h0.stdout" \
  "hold 0: the console says robots stopped on expired commands"
finish
