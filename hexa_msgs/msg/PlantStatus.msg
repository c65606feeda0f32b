# Health of the plant's time loop, published at a low rate.
Header header
uint64 step                              # current step index
float64 sim_time                         # s
float64 real_time_factor                 # measured sim-time / wall-time over the last status period
float64 target_real_time_factor          # 0 = as fast as possible
bool lockstep                            # true = waits for the motor command answering each state
uint64 commands_accepted                 # motor commands used
uint64 commands_rejected                 # motor commands refused (NaN/Inf, wrong length)
uint64 commands_clamped                  # motor commands with entries clamped into [0, 1]
uint64 commands_stale                    # commands whose step did not match the awaited one (dropped)
uint64 deadlines_missed                  # free-running: steps taken with the previous command held (zero-order hold)
uint64 lockstep_timeouts                 # lockstep: warnings issued while waiting for a command
uint64 disturbances_rejected             # disturbance wrenches refused (non-finite or beyond the plant's bounds)
uint64 faults_rejected                   # rotor_fault messages refused (rotor out of range, efficiency outside [0, 1])
