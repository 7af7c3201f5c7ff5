# Report Fig 18 with the corridor measured rather than preset (SPEC "Resilience", (10)-(11)): a
# leader and a hexagon of six followers drive through a corridor narrower than the formation.
# The leader's own sensor measures the free width ahead, it sends the factor that fits the
# formation to the followers (relayed around the ring), they close up across the heading, and the
# factor returns to 1 after the passage.
name: scaling_corridor
description: "Fig 18: a hexagon shrinks across its heading to pass a corridor it measures, then regrows"
seed: 1
dt: 0.02
duration: 70
controller:
  k_f: 2.0
  gamma: 0.3
  switching: saturation
  boundary_layer: 0.05
apf:
  k_rep: 0.02
  d_safe: 0.1
  d_max: 0.4
scaling:
  enabled: true
  look_ahead: 3.0
  stations: 7
  margin: 0.15
  min_factor: 0.2
  rate: 0.5
kinds:
  robot: {radius: 0.2, u_max: 1.5, sensor_range: 4.0}
agents:
  - id: L
    role: leader
    kind: robot
    control: path
    start: [0, 0]
    motion: {type: waypoints, speed: 0.5, waypoints: [[32, 0]]}
  # Hexagon of circumradius 2 around the leader; F1 and F4 lie on the heading, the rest across.
  - {id: F1, role: follower, kind: robot, control: formation, offset: [2, 0], hears: [L, F6], start_region: {min: [1.5, -0.5], max: [2.5, 0.5]}}
  - {id: F2, role: follower, kind: robot, control: formation, offset: [1, 1.7320508075688772], hears: [F1], start_region: {min: [0.5, 1.2], max: [1.5, 2.2]}}
  - {id: F3, role: follower, kind: robot, control: formation, offset: [-1, 1.7320508075688772], hears: [F2], start_region: {min: [-1.5, 1.2], max: [-0.5, 2.2]}}
  - {id: F4, role: follower, kind: robot, control: formation, offset: [-2, 0], hears: [L, F3], start_region: {min: [-2.5, -0.5], max: [-1.5, 0.5]}}
  - {id: F5, role: follower, kind: robot, control: formation, offset: [-1, -1.7320508075688772], hears: [F4], start_region: {min: [-1.5, -2.2], max: [-0.5, -1.2]}}
  - {id: F6, role: follower, kind: robot, control: formation, offset: [1, -1.7320508075688772], hears: [F5], start_region: {min: [0.5, -2.2], max: [1.5, -1.2]}}
obstacles:
  # A corridor 2.4 m wide from x = 12 to x = 20: the hexagon is 3.9 m wide with its bodies.
  - {id: wall_left, shape: box, center: [16, 2.2, 0], half_extents: [4, 1.0, 1]}
  - {id: wall_right, shape: box, center: [16, -2.2, 0], half_extents: [4, 1.0, 1]}
expect:
  safety.collisions: {max: 0}
  scaling.events: {min: 1}
  scaling.min_factor: {max: 0.6}
  formation.final_error: {max: 0.1}
