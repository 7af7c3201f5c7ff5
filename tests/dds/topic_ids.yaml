# Two agents whose ids differ only in '-' and '_': as DDS topics both would be rt/cohort/A_1/*.
name: topic_ids
seed: 1
dt: 0.01
duration: 1
agents:
  - {id: A-1, role: leader, control: goal, radius: 0.2, u_max: 1.0, start: [0, 0], goal: [5, 0]}
  - {id: A_1, role: leader, control: goal, radius: 0.2, u_max: 1.0, start: [0, 2], goal: [5, 2]}
