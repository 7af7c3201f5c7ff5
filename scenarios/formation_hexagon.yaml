# Report Simulation 1 (Fig 3), six agents: five followers form a hexagon with the leader from
# random starts, then track it as it moves. Only F1 and F5 hear the leader; the others hear
# their neighbours on the ring (the distributed case of Assumption 2). Each follower starts at a
# random point of a 3 m box on its own side of the hexagon, about twice as far out as its slot:
# starts drawn anywhere let two followers meet head-on on one line, the APF deadlock of §1.5.
name: formation_hexagon
description: "Sim 1: a leader and five followers form a hexagon, then track the moving leader"
seed: 1
dt: 0.01
duration: 30
controller:
  k_f: 2.0
  gamma: 0.4
apf:
  k_rep: 0.05
  d_safe: 0.1
  d_max: 0.6
kinds:
  robot: {radius: 0.2, u_max: 2.0, sensor_range: 3.0}
agents:
  # Hexagon of circumradius 2 with the leader at its vertex 0: h_k = v_k - v_0.
  - id: L
    role: leader
    kind: robot
    control: path
    start: [0, 0]
    motion: {type: waypoints, speed: 0.4, waypoints: [[0, 0], [0, 0], [8, 3]]}
  - {id: F1, role: follower, kind: robot, control: formation, offset: [-1, 1.7320508075688772], hears: [L], start_region: {min: [-1.5, 2], max: [1.5, 5]}}
  - {id: F2, role: follower, kind: robot, control: formation, offset: [-3, 1.7320508075688772], hears: [F1], start_region: {min: [-5.5, 2], max: [-2.5, 5]}}
  - {id: F3, role: follower, kind: robot, control: formation, offset: [-4, 0], hears: [F2, F4], start_region: {min: [-7.5, -1.5], max: [-4.5, 1.5]}}
  - {id: F4, role: follower, kind: robot, control: formation, offset: [-3, -1.7320508075688772], hears: [F5], start_region: {min: [-5.5, -5], max: [-2.5, -2]}}
  - {id: F5, role: follower, kind: robot, control: formation, offset: [-1, -1.7320508075688772], hears: [L], start_region: {min: [-1.5, -5], max: [1.5, -2]}}
expect:
  formation.final_error: {max: 0.1}
  formation.settling_time: {max: 20}
  safety.collisions: {max: 0}
