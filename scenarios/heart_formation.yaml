# Report Figs 20-21: ten agents hold a heart-shaped formation around a virtual target and cross a
# dense field of obstacles. As the report says, they put avoidance first: the heart deforms among
# the obstacles and re-forms after the field.
name: heart_formation
description: "Figs 20-21: ten agents in a heart through a dense obstacle field, re-formed after it"
seed: 1
dt: 0.02
duration: 110
controller:
  k_f: 2.0
  gamma: 0.3
  switching: saturation
  boundary_layer: 0.05
apf:
  k_rep: 0.05
  d_safe: 0.1
  d_max: 0.8
kinds:
  robot: {radius: 0.2, u_max: 1.5, sensor_range: 3.0}
  projection: {radius: 0.1, u_max: 1.0, senses_obstacles: false, senses_agents: false}
agents:
  - id: T
    role: target
    kind: projection
    start: [0, 0]
    motion: {type: waypoints, speed: 0.4, waypoints: [[40, 0]]}
  # Each agent of the heart hears the target and its two neighbours along the curve.
  - {id: H0, role: leader, kind: robot, offset: [1.1, 0.0], hears: [T, H9, H1], start_region: {min: [0.8, -0.3], max: [1.4, 0.3]}}
  - {id: H1, role: leader, kind: robot, offset: [2.288, 0.715], hears: [T, H0, H2], start_region: {min: [1.988, 0.415], max: [2.588, 1.015]}}
  - {id: H2, role: leader, kind: robot, offset: [2.062, 3.028], hears: [T, H1, H3], start_region: {min: [1.762, 2.728], max: [2.362, 3.328]}}
  - {id: H3, role: leader, kind: robot, offset: [-0.418, 3.028], hears: [T, H2, H4], start_region: {min: [-0.718, 2.728], max: [-0.118, 3.328]}}
  - {id: H4, role: leader, kind: robot, offset: [-2.612, 0.715], hears: [T, H3, H5], start_region: {min: [-2.912, 0.415], max: [-2.312, 1.015]}}
  - {id: H5, role: leader, kind: robot, offset: [-3.74, 0.0], hears: [T, H4, H6], start_region: {min: [-4.04, -0.3], max: [-3.44, 0.3]}}
  - {id: H6, role: leader, kind: robot, offset: [-2.612, -0.715], hears: [T, H5, H7], start_region: {min: [-2.912, -1.015], max: [-2.312, -0.415]}}
  - {id: H7, role: leader, kind: robot, offset: [-0.418, -3.028], hears: [T, H6, H8], start_region: {min: [-0.718, -3.328], max: [-0.118, -2.728]}}
  - {id: H8, role: leader, kind: robot, offset: [2.062, -3.028], hears: [T, H7, H9], start_region: {min: [1.762, -3.328], max: [2.362, -2.728]}}
  - {id: H9, role: leader, kind: robot, offset: [2.288, -0.715], hears: [T, H8, H0], start_region: {min: [1.988, -1.015], max: [2.588, -0.415]}}
obstacles:
  - {id: O1, shape: cylinder, center: [12, 1.5], radius: 0.5}
  - {id: O2, shape: cylinder, center: [14, -2.0], radius: 0.6}
  - {id: O3, shape: cylinder, center: [16.5, 3.5], radius: 0.5}
  - {id: O4, shape: cylinder, center: [17, 0.0], radius: 0.4}
  - {id: O5, shape: cylinder, center: [19.5, -3.5], radius: 0.5}
  - {id: O6, shape: cylinder, center: [21, 2.0], radius: 0.6}
  - {id: O7, shape: cylinder, center: [23, -1.0], radius: 0.5}
  - {id: O8, shape: cylinder, center: [25.5, 3.0], radius: 0.4}
  - {id: O9, shape: cylinder, center: [26, -3.0], radius: 0.5}
  - {id: O10, shape: sphere, center: [28, 0.5], radius: 0.6}
expect:
  safety.collisions: {max: 0}
  formation.final_error: {max: 0.1}
  formation.max_error: {min: 0.5}
