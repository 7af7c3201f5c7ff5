# For tests/dds/kill_test.sh: the `reconfiguration` scenario without its scheduled faults. The test
# SIGKILLs agent processes during the run; the world sees the missed heartbeats and stops the
# robot, the others notice the silence in their heartbeat tables and re-form (Algorithm 1).
name: kill_reconfigure
description: "The reconfiguration hexagon with no scheduled fault: a test kills agent processes for real"
seed: 1
dt: 0.02
duration: 45
controller:
  k_f: 1.5
  gamma: 0.2
  switching: saturation
  boundary_layer: 0.05
apf:
  k_rep: 0.03
  d_safe: 0.1
  d_max: 0.5
resilience:
  heartbeat_timeout: 0.5
  reconfigure: true
  # H_r: entry k is the formation for k + 1 followers; every one a regular polygon of
  # circumradius 2 with the leader at its vertex 0.
  formations:
    - [[-4, 0]]
    - [[-3, 1.7320508], [-3, -1.7320508]]
    - [[-2, 2], [-4, 0], [-2, -2]]
    - [[-1.381966, 1.902113], [-3.618034, 1.175571], [-3.618034, -1.175571], [-1.381966, -1.902113]]
    - [[-1, 1.7320508], [-3, 1.7320508], [-4, 0], [-3, -1.7320508], [-1, -1.7320508]]
kinds:
  robot: {radius: 0.2, u_max: 1.5, sensor_range: 3.0}
agents:
  - id: L
    role: leader
    kind: robot
    control: path
    hears: [F1, F3, F5]
    start: [0, 0]
    motion: {type: waypoints, speed: 0.3, waypoints: [[12, 0]]}
  # Each follower hears the leader and both ring neighbours, so losing two keeps the rest linked.
  - {id: F1, role: follower, kind: robot, control: formation, offset: [-1, 1.7320508], hears: [L, F5, F2], start_region: {min: [-1.5, 1.2], max: [-0.5, 2.2]}}
  - {id: F2, role: follower, kind: robot, control: formation, offset: [-3, 1.7320508], hears: [L, F1, F3], start_region: {min: [-3.5, 1.2], max: [-2.5, 2.2]}}
  - {id: F3, role: follower, kind: robot, control: formation, offset: [-4, 0], hears: [L, F2, F4], start_region: {min: [-4.5, -0.5], max: [-3.5, 0.5]}}
  - {id: F4, role: follower, kind: robot, control: formation, offset: [-3, -1.7320508], hears: [L, F3, F5], start_region: {min: [-3.5, -2.2], max: [-2.5, -1.2]}}
  - {id: F5, role: follower, kind: robot, control: formation, offset: [-1, -1.7320508], hears: [L, F4, F1], start_region: {min: [-1.5, -2.2], max: [-0.5, -1.2]}}
# What must hold once the test has killed F2 and F4 (`cohort launch --check`).
expect:
  faults.injected: {equals: "2"}
  faults.detected: {equals: "2"}
  faults.reconfigurations: {min: 1}
  faults.false_alarms: {max: 0}
  formation.final_error: {max: 0.1}
  safety.collisions: {max: 0}
