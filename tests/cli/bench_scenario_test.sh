#!/usr/bin/env bash
# cohort bench --scenario: a scenario without `generate:` is timed as written (its own agents, one
# row per thread count, whatever --agents says); one with it is still scaled to --agents.
source "$(dirname "$0")/lib.sh"
PY=/usr/bin/python3

expect_exit 0 "bench rescue_mission" -- "$COHORT" bench --scenario rescue_mission --agents 5000 \
  --threads 1 2 --steps 30 --warmup 2 --json
cp "$WORK/stdout" "$WORK/rescue.json"
# Its own agent count (as `cohort validate` reports it: 17), not 5000; ns per step = ns per
# agent-step x agents, for the total and for each phase.
agents=$("$COHORT" validate rescue_mission | grep -Eo '^agents [0-9]+' | grep -Eo '[0-9]+')
if $PY - "$WORK/rescue.json" "$agents" <<'PYEOF'
import json, sys
rows = json.load(open(sys.argv[1]))
n = int(sys.argv[2])
assert len(rows) == 2, f"{len(rows)} rows, expected one per thread count"
for r in rows:
    assert r["scenario"] == "rescue_mission", r["scenario"]
    assert r["agents"] == n, (r["agents"], n)
    assert r["steps"] == 30, r["steps"]
    assert abs(r["ns_per_step"] - r["ns_per_agent_step"] * n) <= 1e-6 * r["ns_per_step"]
    per_step, per_agent = r["phase_ns_per_step"], r["phase_ns_per_agent_step"]
    assert set(per_step) == {"index", "decide", "act", "measure"}
    for k in per_step:
        assert per_step[k] >= 0 and abs(per_step[k] - per_agent[k] * n) <= 1e-6 * max(per_step[k], 1)
assert [r["threads"] for r in rows] == [1, 2]
PYEOF
then passes=$((passes + 1)); else echo "FAIL: the rescue_mission rows"; failures=$((failures + 1)); fi

# The generated field still follows --agents: 100 agents = 10 swarms of 10.
expect_exit 0 "bench generated field" -- "$COHORT" bench --agents 100 --threads 1 --steps 2 \
  --warmup 1 --json
expect_text '"agents": 100,' "$WORK/stdout" "the generated field at N = 100"
expect_text '"scenario": "scale_swarms"' "$WORK/stdout" "names its scenario"

# A scenario that ends inside the warm-up has nothing to time; a bad name is bad input.
expect_exit 2 "bench past the end" -- "$COHORT" bench --scenario formation_square --threads 1 \
  --warmup 1000000 --steps 5
expect_text "nothing left to time" "$WORK/stderr" "says why"
expect_exit 2 "bench of a bad scenario" -- "$COHORT" bench --scenario no_such --threads 1
finish
