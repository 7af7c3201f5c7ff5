# Five robots take a regular pentagon (circumradius 2 m) with the distance_formation law of this
# project: each hears every other robot and knows only their relative positions and the desired
# distances |h_i - h_j|. No leader, no reference, no common frame: the pentagon ends up wherever
# and however turned the starts lead it. The APF and the safety margins are cohort's as ever.
name: distance_pentagon
description: "Distance-based formation (gradient law on inter-agent distances): five robots to a pentagon"
seed: 3
dt: 0.01
duration: 30
apf:
  k_rep: 0.05
  d_safe: 0.1
  d_max: 0.6
kinds:
  robot:
    radius: 0.2
    u_max: 1.0
    sensor_range: 3.0
    control: {law: distance_formation, params: {k: 0.3}}
agents:
  - {id: A, role: follower, kind: robot, offset: [0.0, 2.0], hears: [B, C, D, E],
     start_region: {min: [-1, 1], max: [1, 3]}}
  - {id: B, role: follower, kind: robot, offset: [-1.9021, 0.618], hears: [A, C, D, E],
     start_region: {min: [-3, -0.5], max: [-1, 1.5]}}
  - {id: C, role: follower, kind: robot, offset: [-1.1756, -1.618], hears: [A, B, D, E],
     start_region: {min: [-2.5, -3], max: [-0.5, -1]}}
  - {id: D, role: follower, kind: robot, offset: [1.1756, -1.618], hears: [A, B, C, E],
     start_region: {min: [0.5, -3], max: [2.5, -1]}}
  - {id: E, role: follower, kind: robot, offset: [1.9021, 0.618], hears: [A, B, C, D],
     start_region: {min: [1, -0.5], max: [3, 1.5]}}
expect:
  formation.final_xi_norm: {max: 0.001}
  safety.collisions: {max: 0}
