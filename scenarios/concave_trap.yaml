# A local minimum of the potential field (SPEC "Beyond the report"): the goal lies behind a
# U-shaped obstacle whose open side faces the agent. With the report's field alone, the
# attraction and the repulsion of the cup's bottom cancel and the agent stands still inside the
# cup (run it with --set apf.escape=false). With apf.escape the agent detects the stall, walks
# along the walls out of the cup and round it, and reaches the goal.
name: concave_trap
description: "APF local minimum in a U-shaped obstacle; apf.escape walks out and round it"
seed: 1
dt: 0.01
duration: 60
stop: {goals_reached: true}
controller:
  k_att: 0.8
apf:
  k_rep: 0.1
  d_safe: 0.1
  d_max: 1.0
  escape: true
  stall_speed: 0.05
  stall_time: 1.0
agents:
  - {id: A, role: leader, control: goal, radius: 0.2, u_max: 1.0, sensor_range: 2.5,
     start_region: {min: [-1, -0.5], max: [0, 0.5]}, goal: [10, 0], goal_tolerance: 0.1}
obstacles:
  - {id: bottom, shape: box, center: [5, 0], half_extents: [0.2, 2.2, 1]}
  - {id: side_left, shape: box, center: [3.6, 2], half_extents: [1.2, 0.2, 1]}
  - {id: side_right, shape: box, center: [3.6, -2], half_extents: [1.2, 0.2, 1]}
expect:
  navigation.reached: {min: 1}
  safety.obstacle_violations: {max: 0}
  safety.collisions: {max: 0}
