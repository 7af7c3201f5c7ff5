# The generated field of swarms that `cohort bench` scales up: each swarm a virtual target on a
# sinusoid, four leaders in a square around it, five followers inside, one cylinder per lattice
# cell in the swarms' lane. Density is constant in the number of swarms (--set generate.swarms=N).
name: scale_swarms
description: "Scale: a lattice of formation-containment swarms among obstacles (cohort bench's scene)"
seed: 1
dt: 0.05
duration: 30
controller:
  k_f: 2.0
  gamma: 0.3
  k_c: 2.0
  mu: 0.2
  switching: saturation
  boundary_layer: 0.05
apf:
  k_rep: 0.05
  d_safe: 0.1
  d_max: 0.6
kinds:
  ugv: {radius: 0.2, u_max: 1.5, sensor_range: 2.0}
generate:
  swarms: 16
  leaders: 4
  followers: 5
  spacing: 12
  formation_radius: 2.5
  obstacle_radius: 0.6
  speed: 0.3
  amplitude: 1.0
  frequency: 0.05
  kind: ugv
expect:
  safety.collisions: {max: 0}
  containment.followers_inside: {min: 70}
