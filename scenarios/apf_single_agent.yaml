# Report Simulation 4 (Fig 11): one agent with no map reaches its goal through static obstacles,
# attracted to the goal and repelled by what its own sensor sees (19)-(22), (26)-(27).
name: apf_single_agent
description: "Sim 4: one agent reaches a goal through static obstacles with APF"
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
agents:
  - {id: A, role: leader, control: goal, radius: 0.2, u_max: 1.0, sensor_range: 2.5,
     start: [0, 0.3], goal: [14, 0], goal_tolerance: 0.1}
obstacles:
  - {id: O1, shape: sphere, center: [3, 0], radius: 0.8}
  - {id: O2, shape: cylinder, center: [6, 1.8], radius: 0.7}
  - {id: O3, shape: cylinder, center: [7, -1.2], radius: 0.9}
  - {id: O4, shape: sphere, center: [10.5, 0.4], radius: 1.0}
  - {id: O5, shape: box, center: [8.5, 4], half_extents: [1.5, 0.4, 1], yaw: 0.3}
expect:
  navigation.reached: {min: 1}
  safety.obstacle_violations: {max: 0}
  safety.collisions: {max: 0}
