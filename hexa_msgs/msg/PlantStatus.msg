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
uint64 disturbances_rejected             # disturbance wrenches refused (non-finite, beyond the plant's bounds, stamped too far ahead)
uint64 faults_rejected                   # rotor_fault messages refused (rotor out of range, efficiency outside [0, 1], stamped too far ahead)
uint64 inputs_pending                    # disturbance / rotor_fault messages stamped ahead of sim time, waiting for their step
bool wait_for_clearance                  # true = the plant only steps as far as the scenario player's clearance
uint64 clearance                         # wait_for_clearance: last step the plant may publish
bool held                                # wait_for_clearance: holding at `step` (its command used) until the clearance moves on
# The environment (hexa_model README "Environment"): what is on, and its state now.
string environment                       # "nominal ..." or the models on (wind, battery, sensors, seeds)
geometry_msgs/Vector3 wind               # m/s, world ENU, the wind of the last step (mean + turbulence)
float64 supply                           # motor supply as a fraction of nominal (battery drain), 1 = nominal
geometry_msgs/Vector3 gyro_bias          # rad/s, body, the sensor model's gyro bias now
