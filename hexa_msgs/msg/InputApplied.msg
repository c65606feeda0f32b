# A stage received an asynchronous input (a user's or the scenario player's setpoint, a rotor
# fault) and first computed with it at `step`. Published on `inputs_applied`, once per input
# message, in the order the stage received them; the recorder keeps it. The order of topics in a
# bag is the order they reached the recorder, not the stage, so `replay` feeds each input from
# this record, before the step it took effect at.
Header header      # stamp = the stamp of that step's state (sim time)
uint64 step        # the first step computed after the input arrived
string node        # the stage that used it ("attitude", "rate", "position", "allocation")
string topic       # base name of the input topic, e.g. "attitude_setpoint"
string type        # message type, e.g. "hexa_msgs/AttitudeSetpoint"
uint8[] data       # the input message as it arrived (ROS serialization)
