# The paper's DI rate loop as printed (Zhao, Wang & Dong 2016, eqs. 18-23): the rate stage hands
# the allocation the controller's yaw torque as is, without the rotor-dynamics term
# (hexa_control README "Rotor dynamics"). Use: sim.launch settings:=$(rospack find hexa_bringup)/settings/di_as_printed.yaml
rate: {rotor_dynamics: false}
