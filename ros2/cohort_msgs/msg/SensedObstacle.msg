# One obstacle in an agent's sensor range (an element of SensorView.obstacles).
int32 obstacle
float64 distance                # signed distance to the surface, m
geometry_msgs/Vector3 normal    # unit vector from the surface to the agent
float64 speed                   # how fast it can move (0 = static), m/s: for the safety filter
