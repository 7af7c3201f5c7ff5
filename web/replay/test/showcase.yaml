# The browser test's scenario: every thing the replay draws in a few seconds of simulation. A
# virtual target on a sinusoid, four leaders in a square around it, two followers inside their hull
# (one a UAV at altitude), obstacles of each shape (a yawed box, a sphere that moves), a follower
# that fails, a link cut for a while, a unicycle driving to a goal (its yaw turns it), and a
# description that tries to close the data's <script>.
name: replay_showcase
description: "Replay test: target, leaders, followers, obstacles of every shape </script><!-- & more"
seed: 3
dt: 0.02
duration: 8
controller: {k_f: 3.0, gamma: 0.6, k_c: 3.0, mu: 0.3, switching: saturation, boundary_layer: 0.05}
apf: {k_rep: 0.05, d_safe: 0.1, d_max: 0.6}
kinds:
  ugv: {radius: 0.2, u_max: 2.5, sensor_range: 3.0}
  uav: {radius: 0.15, u_max: 2.5, sensor_range: 3.0, planar: false, senses_obstacles: false}
  projection: {radius: 0.1, u_max: 1.0, senses_obstacles: false, senses_agents: false}
  car: {radius: 0.2, u_max: 1.0, sensor_range: 3.0, dynamics: {type: unicycle, lookahead: 0.2}}
agents:
  - {id: T, role: target, kind: projection, start: [0, 0],
     motion: {type: sinusoid, speed: 0.5, amplitude: 1.0, frequency: 0.1}}
  - {id: L1, role: leader, kind: ugv, start: [2, 2],   offset: [2, 2],   hears: [T, L4]}
  - {id: L2, role: leader, kind: ugv, start: [-2, 2],  offset: [-2, 2],  hears: [L1]}
  - {id: L3, role: leader, kind: ugv, start: [-2, -2], offset: [-2, -2], hears: [T, L2]}
  - {id: L4, role: leader, kind: ugv, start: [2, -2],  offset: [2, -2],  hears: [L3]}
  - {id: F1, role: follower, kind: ugv, start: [0.5, 1], hears: [L1, L2, F2]}
  - {id: F2, role: follower, kind: uav, start: [-0.5, -1, 2], hears: [L3, L4, F1]}
  - {id: C, role: leader, kind: car, control: goal, goal: [7, 1], start: [5, -4], heading: 2.5}
obstacles:
  - {id: rock, shape: sphere, center: [3, 7, 0], radius: 0.8}
  - {id: drone_cage, shape: sphere, center: [-4, 6, 1], radius: 0.5,
     motion: {type: velocity, velocity: [0.5, 0, 0]}}
  - {id: post, shape: cylinder, center: [6, -6, 0], radius: 0.4}
  - {id: tank, shape: cylinder, center: [-5, -6, 0.5], radius: 0.6, height: 1.0}
  - {id: wall, shape: box, center: [8, 7, 0.5], half_extents: [2, 0.2, 0.5], yaw: 0.5}
faults:
  - {agent: F1, at: 6, mode: stop}
network:
  outages:
    - {from: L1, to: L2, start: 2, end: 3}
output: {trajectory_every: 2}
