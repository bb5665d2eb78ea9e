"""vifs.Flight of the installed wheel, as a user steps it: observations as float64 arrays with
names and units, a reset that flies the same flight again, state and restore (an exact replay),
the Python controller given the unit's own commands, a contact as termination, and bad input
answered with a Python exception that names the fix. Run by tests/python.rs in a fresh venv."""

import numpy as np

import vifs
from checks import raises


flight = vifs.Flight("tunnel", true_state=True)
first = flight.reset()
assert first.dtype == np.float64 and first.shape == (len(flight.observation_names),), first
assert len(flight.observation_units) == len(flight.observation_names)
assert "sensors.gyro.x" in flight.observation_names and "body.position.z" in flight.observation_names
assert flight.observation_units[flight.observation_names.index("sensors.gyro.x")] == "rad/s"
assert "wings.cmd.left.stroke_amplitude" in flight.command_names, flight.command_names
# each command's range as the drive declares it: a stroke amplitude from 0 to pi
ranges = dict(zip(flight.command_names, flight.command_ranges))
assert ranges["wings.cmd.left.stroke_amplitude"] == (0.0, np.pi), ranges
flown = np.array([flight.step() for _ in range(10)])
assert abs(flight.time - 10 * flight.wingbeat_steps * flight.step_size) < 1e-12, flight.time
assert not flight.terminated and flight.termination is None
# a reset flies the same flight again, bit for bit
assert np.array_equal(flight.reset(), first)
again = np.array([flight.step() for _ in range(10)])
assert np.array_equal(flown, again)
# base steps instead of wingbeats
flight.step(steps=3)
# state and restore: the flight replays from the state, bit for bit, each time it is restored
snapshot = flight.state()
went_on = flight.step(wingbeats=4)
flight.restore(snapshot)
assert np.array_equal(flight.step(wingbeats=4), went_on)
flight.step(wingbeats=2)
flight.restore(snapshot)
assert np.array_equal(flight.step(wingbeats=4), went_on)
# a seed gives other noise, the same seed the same
seven = flight.reset(seed=7)
a = flight.step(wingbeats=3)
flight.reset(seed=7)
assert np.array_equal(flight.step(wingbeats=3), a)
assert not np.array_equal(a, again[2])

# the Python controller given the unit's own commands flies the unit's flight
unit = vifs.Flight("tunnel", true_state=True)
mine = vifs.Flight("tunnel", controller="python", true_state=True, start_commands=unit.commands)
for _ in range(200):
    commands = unit.commands
    assert np.allclose(unit.step(steps=1), mine.step(commands, steps=1), rtol=0, atol=1e-9)

# a contact with a wall ends the flight
narrow = vifs.Flight("tunnel", parameters={"controller.tunnel.width": 1.0})
while not narrow.terminated and narrow.time < 2.0:
    narrow.step()
assert narrow.terminated and "touched" in narrow.termination, narrow.termination
raises(ValueError, narrow.step, "reset")
narrow.reset()
narrow.step()

# bad input names the fix
raises(ValueError, lambda: vifs.Flight("tunnel", controller="pid"), "unit", "python")
raises(ValueError, lambda: mine.step([1.0, 2.0]), "shape", "command_names")
raises(ValueError, lambda: mine.step(np.zeros((2, len(mine.command_names)))), "shape")
nan = unit.commands
nan[1] = np.nan
raises(ValueError, lambda: mine.step(nan), "finite")
beyond = unit.commands
beyond[mine.command_names.index("wings.cmd.left.stroke_amplitude")] = 3.5
raises(ValueError, lambda: mine.step(beyond), "outside its range")
raises(ValueError, lambda: unit.step(unit.commands), "external")
raises(KeyError, lambda: unit.reset(parameters={"body.mas": 1e-4}), "body.mass")
raises(ValueError, lambda: unit.step(wingbeats=0), "1 or more")
raises(ValueError, lambda: unit.step(wingbeats=2, steps=3), "give one of them")
raises(ValueError, lambda: mine.step(unit.commands + 1j), "complex")
raises(TypeError, lambda: unit.reset(seed=1.5), "whole number")
unit.step()
print("python flight: ok")
