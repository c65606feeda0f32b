# Injects (or clears) a rotor fault in the allocation and, if wanted, in the plant.
# rotor: paper numbering, 1..n. efficiency: 1 = healthy, 0 = failed, in between = weakened.
Header header
uint8 rotor                          # 1-based rotor index
float64 efficiency                   # [0, 1], fraction of nominal thrust and torque the rotor delivers
