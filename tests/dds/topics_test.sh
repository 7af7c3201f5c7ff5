#!/usr/bin/env bash
# What a ROS 2 system would see of a run: every topic under rt/ with a type of ROS 2's DDS mapping
# (`cohort topics`, listening to DDS discovery like `ros2 topic list -t`), and a pose topic read
# with ROS 2's default QoS (reliable, volatile, keep last 10) like `ros2 topic echo`.
source "$(dirname "$0")/lib.sh"
SCENARIO=formation_containment_sine

"$COHORT" launch "$SCENARIO" --domain "$DOMAIN" --set duration=8 --out "$WORK/run" >"$WORK/launch.log" 2>&1 &
launch=$!
expect_exit 0 "cohort topics" -- "$COHORT" topics --domain "$DOMAIN" --seconds 4 --echo /cohort/L1/pose
cp "$WORK/stdout" "$WORK/topics.txt"
wait $launch || { failures=$((failures + 1)); echo "FAIL: launch"; cat "$WORK/launch.log"; }
expect_text '^rt/cohort/L1/pose geometry_msgs::msg::dds_::PoseStamped_  ros2: /cohort/L1/pose geometry_msgs/msg/PoseStamped$' \
  "$WORK/topics.txt" "L1's pose as a geometry_msgs/msg/PoseStamped topic"
expect_text '^rt/cohort/F2/state cohort_msgs::msg::dds_::AgentState_  ros2: /cohort/F2/state cohort_msgs/msg/AgentState$' \
  "$WORK/topics.txt" "F2's state as cohort_msgs/msg/AgentState"
for t in sensors command heartbeat; do
  expect_text "^rt/cohort/T/$t cohort_msgs::msg::dds_::" "$WORK/topics.txt" "T's $t topic"
done
expect_text '^rt/cohort/world/status cohort_msgs::msg::dds_::WorldStatus_' "$WORK/topics.txt" "the world's status"
# Every topic of the run is a ROS 2 topic (rt/ prefix, pkg::msg::dds_::Type_).
if [[ -n $(grep -v '^pose ' "$WORK/topics.txt" | grep -v '  ros2: /') ]]; then
  failures=$((failures + 1)); echo "FAIL: topics outside ROS 2's mapping:"; grep -v '^pose ' "$WORK/topics.txt" | grep -v '  ros2: /'
else passes=$((passes + 1)); fi
# The pose samples arrived, with a stamp, the frame and finite numbers.
if [[ $(grep -cE '^pose [0-9]+\.[0-9]{9} world -?[0-9]' "$WORK/topics.txt") -ge 10 ]]; then passes=$((passes + 1))
else failures=$((failures + 1)); echo "FAIL: too few pose samples:"; grep '^pose' "$WORK/topics.txt" | head -3; fi
# Nothing published: said, with exit 1 (the ROS 2 name mapped to its DDS topic).
expect_exit 1 "echo with nothing published" -- "$COHORT" topics --domain "$DOMAIN" --seconds 1 --echo /cohort/L1/pose
expect_text '^cohort topics: no samples on rt/cohort/L1/pose in 1 s: nobody publishes it on domain' \
  "$WORK/stderr" "an echo that hears nothing says so"
no_group_left "after the run" "$WORK/launch.log"
finish
