# The fastdds test's scene (tests/dds/fastdds_test.sh): formation_containment_sine's seven agents
# plus X, a static target far from them (nobody hears or senses it) whose commands come from
# outside cohort over DDS (`external: true`).
name: fastdds_external
description: "formation_containment_sine plus an externally driven agent X"
seed: 1
dt: 0.01
duration: 3
controller:
  k_f: 3.0      # leaders settle in ~1.5 s
  gamma: 0.6    # per-axis sgn term covers the target's speed (0.5 m/s in x)
  k_c: 3.0
  mu: 0.3
  switching: sign
apf:
  k_rep: 0.05
  d_safe: 0.1
  d_max: 0.6
kinds:
  ugv: {radius: 0.2, u_max: 2.5, sensor_range: 3.0}
  projection: {radius: 0.1, u_max: 1.0, senses_obstacles: false, senses_agents: false}
agents:
  - {id: T, role: target, kind: projection, start: [0, 0],
     motion: {type: sinusoid, speed: 0.5, amplitude: 2.0, frequency: 0.05}}
  # Topology of Fig 8: the target feeds L1 and L3; the leaders pass it around a ring; each
  # follower hears two leaders and the other follower.
  - {id: L1, role: leader, kind: ugv, start_region: {min: [-4, -4], max: [4, 4]}, offset: [2, 2],  hears: [T, L4]}
  - {id: L2, role: leader, kind: ugv, start_region: {min: [-4, -4], max: [4, 4]}, offset: [-2, 2], hears: [L1]}
  - {id: L3, role: leader, kind: ugv, start_region: {min: [-4, -4], max: [4, 4]}, offset: [-2, -2], hears: [T, L2]}
  - {id: L4, role: leader, kind: ugv, start_region: {min: [-4, -4], max: [4, 4]}, offset: [2, -2], hears: [L3]}
  - {id: F1, role: follower, kind: ugv, start_region: {min: [-4, -4], max: [4, 4]}, hears: [L1, L2, F2]}
  - {id: F2, role: follower, kind: ugv, start_region: {min: [-4, -4], max: [4, 4]}, hears: [L3, L4, F1]}
  - {id: X, role: target, kind: projection, start: [40, 40], motion: {type: static},
     external: true}
