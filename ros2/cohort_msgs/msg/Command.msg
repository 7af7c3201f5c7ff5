# Agent i's decision for step `step`: the velocity command the world integrates, and a record of
# the decision for the world's metrics (never read by another agent). Topic
# /cohort/<agent id>/command. An outside controller (`external: true`) fills step, agent and u;
# the rest may stay zero and empty.
int64 step
int32 agent
geometry_msgs/Vector3 u         # saturated velocity command (28), m/s
float64 xi_sq                   # |xi_i|^2, m^2
float64 zeta_sq                 # |zeta_i|^2, m^2
int32 apf_clamped
int32 filter                    # cohort::FilterOutcome: 0 unchanged, 1 projected, 2 infeasible, 3 relaxed
byte[] memory                   # its cohort::AgentMemory after the step (same build), for the record
int64 view_sent_ns              # sent_ns of the view it decided from
float64 valid_for               # s: acts only while its view is at most this old; 0 = no bound
