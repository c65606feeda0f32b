# Rotor speeds, paper numbering (index 0 = rotor 1). Always >= 0; spin direction is airframe data.
Header header
uint64 step                          # step of the state this command answers
float64[] speeds                     # rad/s
