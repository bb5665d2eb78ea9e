"""A hover law of its own for the MFI, written in Python and packed as an FMU by pythonfmu: the
FlightController's sensor ports in, its wingbeat commands out, so `--replace controller=` flies it.

Once a wingbeat it averages the sensors over the wingbeat just flown (the wingbeat's ripple would
read as a steady deviation), then commands the next wingbeat:
- attitude: roll and pitch from the ocelli, their rates from the gyro, a PD on each; roll by the
  difference of the two wings' stroke amplitudes (more stroke lifts that side), pitch by the
  mean stroke angle (the centre of lift moved ahead of the centre of mass pitches the nose up);
- height: the accelerometer's vertical specific force less gravity, integrated twice (dead
  reckoning), a PD on the climb and the height through the stroke amplitude, lift going with
  its square.
"""
import math

from pythonfmu import Fmi2Causality, Fmi2Slave, Fmi2Variability, Real

SENSORS = ["gyro.x", "gyro.y", "gyro.z", "accelerometer.x", "accelerometer.y",
           "accelerometer.z", "ocelli.roll", "ocelli.pitch"]
WING = ["stroke_amplitude", "stroke_offset", "split_cycle", "angle_of_attack", "rotation_timing"]


class PyFlightController(Fmi2Slave):
    author = "VIFS-FMI"
    description = "A PD hover law in Python: the FlightController's sensor ports and commands"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.values = {name: 0.0 for name in SENSORS}
        self.parameters = {
            # the MFI's wingbeat and the stroke amplitude whose lift carries its weight
            "frequency": 150.0,
            "trim_amplitude": 1.8083,
            "angle_of_attack": math.pi / 4,
            "gravity": 9.81,
            # attitude PD: stroke difference or offset [rad] per rad of angle, derivative time [s]
            "attitude.gain": 0.3,
            "attitude.derivative_time": 0.03,
            # height PD on the dead-reckoned height [1/s^2] and climb [1/s]
            "height.stiffness": 100.0,
            "height.damping": 20.0,
        }
        self.commands = {"cmd.frequency": 150.0}
        for side in ("left", "right"):
            self.commands.update({f"cmd.{side}.{w}": 0.0 for w in WING})
        for name in SENSORS:
            self.register_variable(Real(name, causality=Fmi2Causality.input, start=0.0,
                                        getter=lambda n=name: self.values[n],
                                        setter=lambda v, n=name: self.values.__setitem__(n, v)))
        for name, start in self.parameters.items():
            self.register_variable(Real(name, causality=Fmi2Causality.parameter,
                                        variability=Fmi2Variability.tunable, start=start,
                                        getter=lambda n=name: self.parameters[n],
                                        setter=lambda v, n=name: self.parameters.__setitem__(n, v)))
        for name in self.commands:
            self.register_variable(Real(name, causality=Fmi2Causality.output,
                                        getter=lambda n=name: self.commands[n]))
        self.sums = {name: 0.0 for name in SENSORS}
        self.elapsed = 0.0
        self.climb = 0.0
        self.height = 0.0
        self.command(0.0, 0.0, 0.0)

    def exit_initialization_mode(self):
        self.command(0.0, 0.0, 0.0)

    def command(self, thrust_ratio, difference, offset):
        p = self.parameters
        amplitude = p["trim_amplitude"] * math.sqrt(max(0.3, 1.0 + thrust_ratio))
        self.commands["cmd.frequency"] = p["frequency"]
        for side, sign in (("left", 1.0), ("right", -1.0)):
            self.commands[f"cmd.{side}.stroke_amplitude"] = amplitude + sign * difference / 2
            self.commands[f"cmd.{side}.stroke_offset"] = offset
            self.commands[f"cmd.{side}.angle_of_attack"] = p["angle_of_attack"]

    def do_step(self, current_time, step_size):
        for name in SENSORS:
            self.sums[name] += self.values[name] * step_size
        self.elapsed += step_size
        period = 1.0 / self.parameters["frequency"]
        # the commands for the next wingbeat, a sixteenth of a wingbeat before its start
        end = current_time + step_size
        if self.elapsed < period * 15 / 16 or (end % period) < period * 15 / 16 - 1e-12:
            return True
        mean = {name: s / self.elapsed for name, s in self.sums.items()}
        p = self.parameters
        self.climb += (mean["accelerometer.z"] - p["gravity"]) * self.elapsed
        self.height += self.climb * self.elapsed
        self.sums = {name: 0.0 for name in SENSORS}
        self.elapsed = 0.0
        k, td = p["attitude.gain"], p["attitude.derivative_time"]
        difference = -k * (mean["ocelli.roll"] + td * mean["gyro.x"])
        offset = k * (mean["ocelli.pitch"] + td * mean["gyro.y"])
        thrust_ratio = -(p["height.stiffness"] * self.height + p["height.damping"] * self.climb) / p["gravity"]
        self.command(thrust_ratio, difference, offset)
        return True
