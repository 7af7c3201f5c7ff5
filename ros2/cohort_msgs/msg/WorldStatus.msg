# The world's progress. Topic /cohort/world/status.
int64 step
float64 t                       # s
bool lockstep
bool done                       # the run is over: agents exit
