"""One-line console status of a running vehicle (formatting only, no ROS import).

The status node hands in the latest messages (hexa_msgs PlantState, PlantStatus,
AllocationStatus, ControllerStatus, or None when none arrived yet) and the wall time; this
module measures the real-time factor between two lines and formats them.
"""
import math

AXES = ("thrust", "roll", "pitch", "yaw")  # AllocationStatus.AXIS_* order


def _deg(rad):
    return math.degrees(rad)


def environment_parts(plant):
    """What the plant's environment is doing now (PlantStatus.environment etc., added later: a
    bag of an older run lacks them): nothing for a nominal run."""
    described = getattr(plant, "environment", "") if plant is not None else ""
    if not described or described.startswith("nominal"):
        return []
    parts = []
    w = plant.wind
    speed = math.sqrt(w.x * w.x + w.y * w.y + w.z * w.z)
    if "wind" in described:
        parts.append("wind %.1f m/s (%.1f %.1f %.1f)" % (speed, w.x, w.y, w.z))
    if "battery" in described:
        parts.append("supply %.1f %%" % (100.0 * plant.supply))
    if "sensors" in described:
        b = plant.gyro_bias
        parts.append("sensors on (state = measurement; gyro bias %.2f %.2f %.2f deg/s)" % (
            _deg(b.x), _deg(b.y), _deg(b.z)))
    return parts


class StatusLine(object):
    def __init__(self, label):
        self.label = label
        self._last = None  # (sim s, wall s) of the previous line

    def measure_rtf(self, sim, wall):
        """Sim seconds per wall second since the previous call (None on the first call)."""
        rtf = None
        if self._last is not None and wall > self._last[1]:
            rtf = (sim - self._last[0]) / (wall - self._last[1])
        self._last = (sim, wall)
        return rtf

    def format(self, wall, state, plant=None, alloc=None, controllers=()):
        if state is None:
            return "%s  waiting for the first state (is the plant running?)" % self.label
        sim = state.header.stamp.to_sec()
        rtf = self.measure_rtf(sim, wall)
        parts = [self.label, "t %.3f s" % sim]
        rate = "rtf %s" % ("%.2f" % rtf if rtf is not None else "-")
        if plant is not None:
            target = plant.target_real_time_factor
            rate += " (target %s%s)" % ("max" if target == 0 else "%g" % target,
                                        ", lockstep" if plant.lockstep else ", free-running")
        parts.append(rate)
        if rtf is not None and rtf == 0.0:
            if plant is not None and getattr(plant, "held", False):  # field added later
                parts.append("HELD at step %d (waiting for the scenario player's clearance)" % plant.step)
            else:
                parts.append("STALLED (no new state: lockstep waiting for motor_cmd?)")
        p = state.position
        e = state.euler
        parts.append("pos %.2f %.2f %.2f m" % (p.x, p.y, p.z))
        parts.append("rpy %.1f %.1f %.1f deg" % (_deg(e.x), _deg(e.y), _deg(e.z)))
        if state.on_ground:
            parts.append("ON GROUND")
        parts.extend(environment_parts(plant))
        if alloc is not None:
            parts.append("thrust %.1f/%.1f N" % (alloc.achieved_thrust, alloc.demanded_thrust))
            sat = [AXES[i] for i, s in enumerate(alloc.axis_saturated) if s and i < len(AXES)]
            rotors = [str(i + 1) for i, s in enumerate(alloc.rotor_saturated) if s]
            text = ",".join(sat) if sat else "-"
            if rotors:
                text += " rotors " + ",".join(rotors)
            parts.append("sat " + text)
            failed = ["%d(%.0f%%)" % (i + 1, 100.0 * eff)
                      for i, eff in enumerate(alloc.rotor_efficiency) if eff < 1.0]
            parts.append("failed " + (",".join(failed) if failed else "-"))
        else:
            parts.append("no allocation_status")
        drops = []
        if plant is not None:
            drops.append("cmd rejected %d clamped %d stale %d" % (
                plant.commands_rejected, plant.commands_clamped, plant.commands_stale))
            drops.append("missed %d timeouts %d" % (plant.deadlines_missed,
                                                    plant.lockstep_timeouts))
            # Fields added to PlantStatus later; a bag of an older run lacks them.
            refused = [(name, getattr(plant, field)) for name, field in
                       (("disturbances", "disturbances_rejected"), ("faults", "faults_rejected"))
                       if getattr(plant, field, 0)]
            if refused:
                drops.append("plant refused " + " ".join("%s %d" % r for r in refused))
        if alloc is not None:
            drops.append("alloc rejected %d" % alloc.rejected_inputs)
        for c in controllers:
            if c is not None:
                late = getattr(c, "late_setpoints", 0)  # field added later
                drops.append("%s rejected %d stale %d%s" % (c.stage, c.rejected_setpoints,
                                                            c.stale_states, " late %d" % late if late else ""))
        if drops:
            parts.append("| " + ", ".join(drops))
        return "  ".join(parts)
