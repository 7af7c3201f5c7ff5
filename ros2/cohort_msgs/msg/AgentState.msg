# What agent j sends its out-neighbours each step: the library's cohort::Message field for field,
# plus the step it belongs to. Topic /cohort/<agent id>/state.
int64 step            # world step the state was measured at
int32 sender          # agent index
uint8 role            # cohort::Role
uint8 control         # cohort::ControlLaw in use
geometry_msgs/Point position    # p_j, m
geometry_msgs/Vector3 velocity  # m/s
geometry_msgs/Vector3 offset    # h_j in use (0 for references), m
float64 stamp         # time the state was measured, s
float64 scale         # scaling command held (10)-(11)
float64 scale_heading # rad
float64 scale_stamp   # s; < 0 = none yet
float64[] heartbeats  # its heartbeat table (empty without heartbeats), s
