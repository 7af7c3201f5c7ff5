# Report Simulation 2 (Fig 5): static leaders span an irregular hull; each follower hears only
# its three nearest leaders (and not the other follower), so (14) drives it to their centroid.
name: containment_static
description: "Sim 2: two followers settle at the centroids of their three nearest static leaders"
seed: 1
dt: 0.01
duration: 20
controller:
  k_c: 1.0
  mu: 0.05
apf:
  k_rep: 0.05
  d_safe: 0.1
  d_max: 0.6
kinds:
  robot: {radius: 0.2, u_max: 2.0, sensor_range: 3.0}
agents:
  - {id: L1, role: leader, kind: robot, control: none, start: [0, 0]}
  - {id: L2, role: leader, kind: robot, control: none, start: [6, -1]}
  - {id: L3, role: leader, kind: robot, control: none, start: [9, 3]}
  - {id: L4, role: leader, kind: robot, control: none, start: [7, 8]}
  - {id: L5, role: leader, kind: robot, control: none, start: [2, 9]}
  - {id: L6, role: leader, kind: robot, control: none, start: [-2, 4]}
  - {id: F1, role: follower, kind: robot, hears: [L1, L2, L6], start_region: {min: [-6, -5], max: [-3, -2]}}
  - {id: F2, role: follower, kind: robot, hears: [L3, L4, L5], start_region: {min: [10, 9], max: [13, 12]}}
expect:
  containment.followers_inside: {min: 2}
  containment.final_error: {max: 0.000001}
  containment.per_follower.0.centroid_distance: {max: 0.01}
  containment.per_follower.1.centroid_distance: {max: 0.01}
  safety.collisions: {max: 0}
