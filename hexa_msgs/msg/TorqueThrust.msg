# Wrench demand handed to the control allocation.
Header header
uint64 step                          # step of the state this demand answers
geometry_msgs/Vector3 torque         # N m, body frame FLU (tau_x roll, tau_y pitch, tau_z yaw)
float64 thrust                       # N, total thrust along body +z
