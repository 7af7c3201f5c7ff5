# Report Simulation 4 (Fig 12): agents cross to the opposite side and avoid each other with the
# agent-agent field (23)-(25), each reacting only to what its own sensor sees. Each pair meets
# head-on with lanes 0.6 m apart, closer than the bodies plus buffers need, so both swerve; the
# second pair crosses the first pair's path after it has passed. (A perfectly symmetric four-way
# crossing is an APF local minimum: all four stop at the centre.)
name: apf_reciprocal
description: "Sim 4: four agents swap sides and avoid each other reciprocally"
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
kinds:
  robot: {radius: 0.25, u_max: 1.0, sensor_range: 3.0}
agents:
  - {id: A1, role: leader, kind: robot, control: goal, start: [-5, 0.3], goal: [5, 0.3]}
  - {id: A2, role: leader, kind: robot, control: goal, start: [5, -0.3], goal: [-5, -0.3]}
  - {id: A3, role: leader, kind: robot, control: goal, start: [-0.3, -9], goal: [-0.3, 5]}
  - {id: A4, role: leader, kind: robot, control: goal, start: [0.3, 9], goal: [0.3, -5]}
expect:
  navigation.reached: {min: 4}
  safety.agent_violations: {max: 0}
  safety.collisions: {max: 0}
