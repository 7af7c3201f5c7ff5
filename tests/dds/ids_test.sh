#!/usr/bin/env bash
# Agent ids are unique after they become topic names: two ids that map to one name (F-1 and F_1),
# or an agent that would take the world's topics, are a load error naming both, exit 2, for
# launch, world and agent alike; the simulator itself is not concerned (topics are DDS's).
source "$(dirname "$0")/lib.sh"
DIR=$(dirname "$0")
for cmd in launch world "agent --id 0"; do
  # shellcheck disable=SC2086
  expect_exit 2 "$cmd: ids A-1 and A_1" -- "$COHORT" $cmd "$DIR/topic_ids.yaml" --domain "$DOMAIN"
  expect_text "topic_ids.yaml:8:[0-9]+: .*agent ids 'A-1' and 'A_1' both become DDS topics rt/cohort/A_1/\*" \
    "$WORK/stderr" "$cmd: the error names both agents, the topic and where"
  [[ $(wc -l <"$WORK/stderr") -eq 1 ]] && passes=$((passes + 1)) ||
    { failures=$((failures + 1)); echo "FAIL: $cmd: more than one line of error"; cat "$WORK/stderr"; }
done
expect_exit 2 "an agent called world" -- "$COHORT" launch "$DIR/topic_world.yaml" --domain "$DOMAIN"
expect_text "topic_world.yaml:7:[0-9]+: .*agent id 'world' becomes DDS topics rt/cohort/world/\*, the world's own" \
  "$WORK/stderr" "the error says the world owns those topics"
expect_exit 0 "cohort run is not concerned" -- "$COHORT" run "$DIR/topic_ids.yaml" --quiet --out "$WORK/run"
finish
