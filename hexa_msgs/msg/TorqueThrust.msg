# Wrench demand handed to the control allocation.
Header header
uint64 step                          # step of the state this demand answers
geometry_msgs/Vector3 torque         # N m, body frame FLU (tau_x roll, tau_y pitch, tau_z yaw)
float64 thrust                       # N, total thrust along body +z
PlantState state                     # the state this demand answers (from the rate stage; passed on to rotor_speed_cmd for the motor controller)
