# One body in an agent's sensor range (an element of SensorView.agents).
int32 index
geometry_msgs/Point position    # m
float64 radius                  # m
float64 speed                   # how fast it can move, m/s: for the safety filter
bool shares_barrier             # it runs the same filter (each takes half of their condition)
