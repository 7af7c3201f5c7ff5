# The report's case study (§4, Figs 13-16): 15 robots. Two UAV explorers fly at 8 m; their ground
# projections E1, E2 are the virtual targets. Ten UGV rescuers are allocated at t = 0 to the two
# explorers by minimum total distance (Hungarian) and form pentagons around them. Each explorer
# sweeps its half of the field in lanes with its own sensor until it sees a lost robot, leads its
# swarm to it, and the lost robot - no obstacle sensor, a short radio - starts hearing rescuers
# only when they come near and is drawn into their hull by containment; L3's radio pairs with its
# three nearest rescuers only, so it settles at their centroid. After its last lane each explorer
# brings its swarm and the robots it found back to the safe zone. Obstacles throughout, one moving.
# The lost robots have no obstacle sensor: those who carry them keep them clear (docs/scenarios.md,
# "The rescue mission"): the explorer steers its swarm by the obstacle margin of each robot it
# carries, takes a second robot in on the side away from the first, and the homes are far enough
# apart that a lost robot hears only its own swarm there.
name: rescue_mission
description: "§4: two UAV explorers and ten rescuers find three lost robots and bring them home"
seed: 1
dt: 0.05
duration: 600
# The run ends when both explorers are done (else it idles in the safe zone until 600 s).
stop:
  mission_done: true
controller:
  k_f: 1.5
  gamma: 0.3
  k_c: 1.5
  mu: 0.2
  k_att: 0.5
  switching: saturation
  boundary_layer: 0.05
apf:
  k_rep: 0.05
  d_safe: 0.1
  d_max: 0.8
  # A rescuer whose slot lies behind a lost robot (or an obstacle) stalls on the straight line to
  # it; the escape walks it round (docs/safety.md). Only big pulls count, so a settled formation
  # pushed a little by its neighbours is not taken for a stall.
  escape: true
  stall_pull: 2.0
# The safety filter keeps (5)-(6) at every step (docs/safety.md). Run here it never has to change
# a command (the APF keeps the margins first), but a robot that runs free over DDS acts on views
# a few steps old, and then the filter's delay margin is what keeps every pair and obstacle
# clear (docs/distributed.md, "The rescue mission running free"). A robot cannot stop the world:
# where no command meets every condition (a rescuer between the moving obstacle and another, both
# margins possibly short), it takes the one that falls short by the least (docs/safety.md).
safety:
  filter: cbf
  infeasible: relax
mission:
  explorers: [E1, E2]
  rescuers: [R1, R2, R3, R4, R5, R6, R7, R8, R9, R10]
  lost: [L1, L2, L3]
  allocation: auto
  formation_radius: 2.5
  search: sweep
  area: {min: [0, -12], max: [40, 12]}
  lane_spacing: 8
  safe_zone: [-8, 0]
  safe_radius: 6
  settle_error: 0.5
  rescued_hold: 2.0
kinds:
  # The explorer's projection: no body; its radius is the swarm's: the pentagon's inradius
  # (2.5 cos 36 = 2.02 m) plus a rescuer's radius and d_safe, rounded up, so the APF that steers it
  # keeps every slot, the hull and the lost robots carried inside it clear of obstacles, with
  # room for a few steps of stale commands. Its sensor is the UAV's camera footprint.
  projection: {radius: 2.5, u_max: 0.4, sensor_range: 6.0}
  # Sensor ranges of 3.5 m: over DDS a view may be ~0.5 s old with its hold, and the filter can
  # trust it only while nothing it cannot see could have come within reach (safety/barrier.hpp,
  # sensed_delay_limit: 0.35 s for a UAV, 0.55 s for a rescuer, 0.64 s for a lost robot).
  uav: {radius: 0.3, u_max: 3.0, planar: false, senses_obstacles: false, sensor_range: 3.5}
  ugv: {radius: 0.25, u_max: 1.2, sensor_range: 3.5}
  lost: {radius: 0.2, u_max: 0.8, sensor_range: 3.5, senses_obstacles: false, comm_range: 4.5}
agents:
  - {id: E1, role: target, kind: projection, control: mission, start: [-6, 3]}
  - {id: E2, role: target, kind: projection, control: mission, start: [-6, -3]}
  # The UAVs hold 8 m above their projections: a formation slot straight up.
  - {id: U1, role: leader, kind: uav, control: formation, offset: [0, 0, 8], hears: [E1], start: [-6, 3, 8]}
  - {id: U2, role: leader, kind: uav, control: formation, offset: [0, 0, 8], hears: [E2], start: [-6, -3, 8]}
  - {id: R1, role: leader, kind: ugv, start_region: {min: [-13, -7], max: [-3, 7]}}
  - {id: R2, role: leader, kind: ugv, start_region: {min: [-13, -7], max: [-3, 7]}}
  - {id: R3, role: leader, kind: ugv, start_region: {min: [-13, -7], max: [-3, 7]}}
  - {id: R4, role: leader, kind: ugv, start_region: {min: [-13, -7], max: [-3, 7]}}
  - {id: R5, role: leader, kind: ugv, start_region: {min: [-13, -7], max: [-3, 7]}}
  - {id: R6, role: leader, kind: ugv, start_region: {min: [-13, -7], max: [-3, 7]}}
  - {id: R7, role: leader, kind: ugv, start_region: {min: [-13, -7], max: [-3, 7]}}
  - {id: R8, role: leader, kind: ugv, start_region: {min: [-13, -7], max: [-3, 7]}}
  - {id: R9, role: leader, kind: ugv, start_region: {min: [-13, -7], max: [-3, 7]}}
  - {id: R10, role: leader, kind: ugv, start_region: {min: [-13, -7], max: [-3, 7]}}
  - {id: L1, role: follower, kind: lost, start_region: {min: [6, 4], max: [14, 10]}}
  - {id: L2, role: follower, kind: lost, start_region: {min: [26, -10], max: [34, -4]}}
  - {id: L3, role: follower, kind: lost, comm_nearest_leaders: 3, start_region: {min: [26, 2], max: [34, 8]}}
obstacles:
  - {id: O1, shape: cylinder, center: [9, -5], radius: 1.0, height: 4}
  - {id: O2, shape: cylinder, center: [19, 7], radius: 1.2, height: 4}
  - {id: O3, shape: cylinder, center: [23, -6], radius: 1.0, height: 4}
  - {id: O4, shape: box, center: [37, 0, 1], half_extents: [0.6, 2, 1], yaw: 0.4}
  - {id: O5, shape: cylinder, center: [2, 9], radius: 0.8, height: 4}
  # A moving obstacle crossing the middle of the field.
  - {id: M1, shape: cylinder, center: [16, -8], radius: 0.8, height: 4,
     motion: {type: waypoints, speed: 0.2, waypoints: [[16, 8], [16, -8]], loop: true}}
graph:
  # The lost robots hear nobody until rescuers come within their radio's range.
  allow: [leader_reachable, hull]
expect:
  mission.success: {equals: "true"}
  mission.rescued: {min: 3}
  safety.collisions: {max: 0}
