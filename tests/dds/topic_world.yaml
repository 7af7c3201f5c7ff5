# An agent called world: as DDS topics it would be the world's own, rt/cohort/world/*.
name: topic_world
seed: 1
dt: 0.01
duration: 1
agents:
  - {id: world, role: leader, control: goal, radius: 0.2, u_max: 1.0, start: [0, 0], goal: [5, 0]}
  - {id: A_1, role: leader, control: goal, radius: 0.2, u_max: 1.0, start: [0, 2], goal: [5, 2]}
