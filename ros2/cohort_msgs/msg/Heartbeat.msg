# Process liveness, on a wall clock, independent of the steps. Topic /cohort/<agent id>/heartbeat
# (the world: /cohort/world/heartbeat).
int32 sender                    # agent index; -1 = the world
uint32 seq
int64 step                      # the last step it worked on
builtin_interfaces/Time stamp
uint64 written                  # samples this process has written so far (for the rates)
uint64 received                 # samples it has taken so far
uint64 rejected                 # samples it dropped before use (docs/security.md)
