# What the world's sensors give agent i at step `step` (cohort::Observation less what the agent
# receives from its neighbours and its own heartbeat table). Topic /cohort/<agent id>/sensors.
int64 step
float64 t                       # s
int32 agent
bool alive                      # false: its scheduled fault has struck (it goes silent)
geometry_msgs/Point position    # own p_i, m
geometry_msgs/Vector3 velocity  # own velocity, m/s
SensedObstacle[] obstacles
SensedAgent[] agents
float64 corridor_left           # look-ahead sensor (scaling leaders), m
float64 corridor_right
bool corridor_constrained
# The radio: the senders whose state reaches agent i this step (in range and live), ascending.
# In lockstep mode the agent waits for exactly these.
int32[] senders
int64 sent_ns                   # world's clock when sent (for latency), ns
