# cohort_msgs as a ROS 2 interface package: build it in a ROS 2 workspace (colcon build) to
# decode and publish cohort's topics from ROS 2 nodes and tools (docs/distributed.md, "ROS 2").
# rosidl generates from these .msg files exactly the DDS types cohort's runtime uses
# (cohort_msgs::msg::dds_::AgentState_ and so on, tests/ros2/msg_idl_test.py checks it field by
# field). Not part of cohort's own build.
cmake_minimum_required(VERSION 3.16)
project(cohort_msgs)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(builtin_interfaces REQUIRED)
find_package(geometry_msgs REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/AgentState.msg"
  "msg/SensedObstacle.msg"
  "msg/SensedAgent.msg"
  "msg/SensorView.msg"
  "msg/Command.msg"
  "msg/Heartbeat.msg"
  "msg/WorldStatus.msg"
  DEPENDENCIES builtin_interfaces geometry_msgs)

ament_export_dependencies(rosidl_default_runtime)
ament_package()
