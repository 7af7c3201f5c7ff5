# Report Simulation 1 (Figs 2-3), four agents: three followers form a square with a leader that
# then moves. F2 and F3 never hear the leader; its state reaches them through F1 (Assumption 2).
# Each follower starts at a random point of a 3 m box on its own side of the square: starts drawn
# anywhere let two followers meet head-on on one line, the APF deadlock of the report's §1.5.
name: formation_square
description: "Sim 1: three followers from random starts form a square with a moving leader"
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
  - id: L
    role: leader
    kind: robot
    control: path
    start: [0, 0]
    motion: {type: waypoints, speed: 0.3, waypoints: [[0, 0], [6, 0], [6, 4]]}
  - {id: F1, role: follower, kind: robot, control: formation, offset: [2, 0], hears: [L],
     start_region: {min: [1.5, -3.5], max: [4.5, -0.5]}}
  - {id: F2, role: follower, kind: robot, control: formation, offset: [2, 2], hears: [F1],
     start_region: {min: [1.5, 1.5], max: [4.5, 4.5]}}
  - {id: F3, role: follower, kind: robot, control: formation, offset: [0, 2], hears: [F2, F1],
     start_region: {min: [-2.5, 1.5], max: [0.5, 4.5]}}
expect:
  formation.final_error: {max: 0.1}
  formation.settling_time: {max: 15}
  safety.collisions: {max: 0}
