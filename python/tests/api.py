"""The Python face of the installed wheel, as a user tries it: numpy numbers and arrays where
numbers and lists go, one name where a list of names goes, units and integer types on the
DataFrames, the CLI's options, Python exceptions, resumable sweeps on threads, the version and
the `vifs` command. Run by tests/python.rs in a fresh venv, from a folder of its own."""

import os
import subprocess
import sys

import numpy as np
import pandas as pd

import vifs
from checks import raises

# the version is the package's metadata
from importlib.metadata import version

assert vifs.__version__ == version("vifs"), (vifs.__version__, version("vifs"))
assert os.path.exists(os.path.join(os.path.dirname(vifs.__file__), "py.typed"))

# numpy scalars as parameter values, one output by name (not split into characters)
frame = vifs.simulate("tethered", parameters={"aero.wing.length": np.float64(0.01), "wings.model": np.int64(1)},
                      stop_time=np.float64(0.004), variables="aero.force.z")
assert list(frame.columns) == ["time", "aero.force.z"], frame.columns
assert frame.attrs["units"] == {"time": "s", "aero.force.z": "N"}, frame.attrs
# the same run with plain Python numbers is the same run
plain = vifs.simulate("tethered", parameters={"aero.wing.length": 0.01, "wings.model": 1}, stop_time=0.004,
                      variables=["aero.force.z"])
assert frame.equals(plain)

# every n-th point
sparse = vifs.simulate("tethered", stop_time=0.004, variables="aero.force.z", output_interval=4)
full = vifs.simulate("tethered", stop_time=0.004, variables="aero.force.z")
assert len(full) == 41 and len(sparse) == 11, (len(full), len(sparse))
assert np.array_equal(sparse["aero.force.z"].to_numpy(), full["aero.force.z"].to_numpy()[::4])
# inputs held over each step (no input derivatives): another run, within 1% of the force's peak
# (free flight, where the body's motion feeds back into the aerodynamics)
smooth = vifs.simulate("free_flight", stop_time=0.01, variables="aero.force.z")
held = vifs.simulate("free_flight", stop_time=0.01, variables="aero.force.z", hold_inputs=True)
difference = (held["aero.force.z"] - smooth["aero.force.z"]).abs().max()
assert 0 < difference < 0.01 * smooth["aero.force.z"].abs().max(), difference

# names or shell patterns, as --variables takes them: each pattern's outputs in the system's
# order, the patterns in the order given, each output once
picked = vifs.simulate("tethered", stop_time=0.001, variables=["aero.force.z", "body.position.*", "aero.force.?"])
assert list(picked.columns) == ["time", "aero.force.z", "body.position.x", "body.position.y", "body.position.z",
                                "aero.force.x", "aero.force.y"], list(picked.columns)
assert picked.attrs["units"]["body.position.y"] == "m", picked.attrs["units"]
listed = vifs.simulate("tethered", stop_time=0.001, variables="aero.force.z, body.position.x")
assert list(listed.columns) == ["time", "aero.force.z", "body.position.x"], list(listed.columns)
raises(KeyError, lambda: vifs.simulate("tethered", stop_time=0.001, variables="body.nothing*"),
       "no output body.nothing*")
raises(KeyError, lambda: vifs.simulate("tunnel", stop_time=0.001, rate={"eye": 10}), "(did you mean eyes?)")

# Python exceptions: a mistyped output names the nearest, a mistyped system too
try:
    vifs.simulate("tethered", stop_time=0.001, variables="aero.force.zz")
    raise AssertionError("a mistyped output ran")
except KeyError as e:
    assert "(did you mean aero.force.z?)" in str(e), e
try:
    vifs.ssp_path("tunel")
    raise AssertionError("a mistyped system was found")
except KeyError as e:
    assert "(did you mean tunnel?)" in str(e), e
    assert isinstance(e, vifs.UnknownName) and not str(e).startswith(("'", '"')), repr(e)
# a mistyped parameter: a KeyError with the nearest by the same rule as the command line's,
# in Python's words (no command-line flag); a value out of range a ValueError
try:
    vifs.simulate("tethered", parameters={"aero.wing.lenght": 0.01}, stop_time=0.001)
    raise AssertionError("a mistyped parameter ran")
except KeyError as e:
    assert "(did you mean aero.wing.length?)" in str(e) and "--set" not in str(e), e
    # the message as it is, not quoted as a key's repr
    assert isinstance(e, vifs.UnknownName) and not str(e).startswith(("'", '"')), repr(e)
try:
    vifs.simulate("tethered", parameters={"aero.wing.length": -1.0}, stop_time=0.001)
    raise AssertionError("a negative wing length ran")
except ValueError as e:
    assert "wing.length" in str(e) and "--set" not in str(e), e
try:
    vifs.simulate("tethered", stop_time=0.001, output_interval=0)
    raise AssertionError("output_interval 0 ran")
except ValueError as e:
    assert "output_interval" in str(e), e
# a message that asks for a setting names the keyword argument, not the command line's option
for call, words in [
    (lambda: vifs.simulate("tethered", stop_time=1.0, max_steps=10), ["or max_steps"]),
    (lambda: vifs.sweep("tethered", vary={"aero.wing.length": (0.009, 0.011)}, stop_time=0.01), ["give samples"]),
    (lambda: vifs.sweep("tethered", vary={"aero.wing.length": np.linspace(0.009, 0.011, 3)}, stop_time=0.01,
                        max_runs=2), ["more than max_runs 2", "give a larger max_runs"]),
]:
    e = raises(ValueError, call, *words)
    assert "--" not in str(e), e
# so does a failed run's error in a sweep's table
failed = vifs.sweep("tethered", vary={"aero.wing.length": [0.01]}, stop_time=0.02, max_steps=3)
assert list(failed["status"]) == ["failed"] and "or max_steps" in failed["error"][0], failed["error"][0]
# counts and choices checked in Python, named by their keywords
for call, words in [
    (lambda: vifs.sweep("tethered", vary={"aero.wing.length": (0.009, 0.011)}, samples=-1), ["samples=-1", "1 or more"]),
    (lambda: vifs.sweep("tethered", vary={"aero.wing.length": (0.009, 0.011)}, samples=4, sampling="sobol"),
     ["sampling='sobol'", '"lhs"', '"mc"']),
    (lambda: vifs.sweep("tethered", vary={"aero.wing.length": [0.01]}, seed=-2), ["seed=-2", "0 or more"]),
    (lambda: vifs.simulate("tethered", stop_time=0.001, max_steps=-1), ["max_steps=-1", "1 or more"]),
]:
    raises(ValueError, call, *words)

# the variables of a system, with units
variables = vifs.variables("tethered")
assert variables.set_index("name").loc["body.mass", "unit"] == "kg"

# a sweep over a numpy array and an Integer factor, on threads, then resumed from its table
vary = {"aero.wing.length": np.linspace(0.009, 0.011, 2), "wings.model": np.array([1, 2])}
threads = vifs.sweep("tethered", vary=vary, stop_time=0.02, jobs=2)
assert len(threads) == 4 and (threads["status"] == "ok").all(), threads
assert threads["wings.model"].dtype == np.int64, threads.dtypes
assert threads.attrs["units"]["aero.wing.length"] == "m" and threads.attrs["units"]["wall_time"] == "s", threads.attrs
assert "wings.model" not in threads.attrs["units"] and "status" not in threads.attrs["units"], threads.attrs
stem = os.path.join(os.getcwd(), "sweep")
written = vifs.sweep("tethered", vary=vary, stop_time=0.02, output=stem)
pd.testing.assert_frame_equal(written.drop(columns="wall_time"), threads.drop(columns="wall_time"))
assert os.path.exists(stem + ".csv") and os.path.exists(stem + ".parquet")
# again: every row is in the table already, so nothing runs and the table is the same
resumed = vifs.sweep("tethered", vary=vary, stop_time=0.02, output=stem)
pd.testing.assert_frame_equal(resumed, written)
# the master's one reader reads the table the same from either file
pd.testing.assert_frame_equal(vifs.read_table(stem + ".parquet"), vifs.read_table(stem + ".csv"))

# a component varied among FMUs (a list of paths, labelled by their stems; or {label: path}),
# crossed with a factor: the label in its column, the same unit the same flight under any name
import shutil

copy = shutil.copy(vifs.fmu_path("FlightController"), os.path.join(os.getcwd(), "Copy.fmu"))
units = vifs.sweep("hover", vary={"controller": [vifs.fmu_path("FlightController"), copy],
                                  "wind.gust.peak": [0.0, 0.3]}, metrics="final:body.position.y", stop_time=0.01)
assert list(units.columns[:3]) == ["run", "controller", "wind.gust.peak"], units.columns
assert list(units["controller"]) == ["FlightController"] * 2 + ["Copy"] * 2, units
assert (units["status"] == "ok").all(), units
assert list(units["final:body.position.y"][:2]) == list(units["final:body.position.y"][2:]), units
assert units.attrs["units"]["final:body.position.y"] == "m", units.attrs
labelled = vifs.sweep("hover", vary={"controller": {"a": copy, "b": copy}}, metrics="final:body.position.y",
                      stop_time=0.01)
assert list(labelled["controller"]) == ["a", "b"], labelled

# the vifs command from the wheel, both ways
for command in (["vifs", "--help"], [sys.executable, "-m", "vifs", "--help"]):
    if command[0] == "vifs":
        command[0] = os.path.join(os.path.dirname(sys.executable), "vifs")
    out = subprocess.run(command, capture_output=True, text=True, check=True).stdout
    assert "simulate" in out and "sweep" in out, out
info = subprocess.run([sys.executable, "-m", "vifs", "info", vifs.fmu_path("Wind")], capture_output=True, text=True,
                      check=True).stdout
assert "Wind" in info, info
# the installed systems by name, as vifs.simulate takes them
info = subprocess.run([sys.executable, "-m", "vifs", "info", "tunnel"], capture_output=True, text=True,
                      check=True).stdout
assert "parameter sets: Drosophila, MFI, RoboBee" in info, info
# the wheel's vifs plays a flight in the viewer page the wheel carries
assert os.path.isfile(os.path.join(os.path.dirname(vifs.__file__), "viewer", "viewer.html"))
vifs_command = [sys.executable, "-m", "vifs"]
subprocess.run(vifs_command + ["simulate", "hover", "--stop-time", "0.01", "--output", "flight.csv"], check=True,
               capture_output=True)
subprocess.run(vifs_command + ["animate", "flight.csv", "--package", vifs.ssp_path("hover"), "--output", "flight.glb",
                               "--html", "flight.html"], check=True, capture_output=True)
with open("flight.html") as page:
    assert 'id="vifs-flight"' in page.read()
# what the master mends on its own comes through Python's logging: a damaged entry of a cache of
# this test's own, unpacked again
import glob
import logging

os.environ["VIFS_CACHE"] = os.path.join(os.getcwd(), "cache")
vifs.simulate("tethered", stop_time=0.001)
library = glob.glob(os.path.join(os.environ["VIFS_CACHE"], "*", "files", "binaries", "linux64", "BodyDynamics.so"))[0]
with open(library, "r+b") as f:
    f.seek(1000)
    byte = f.read(1)
    f.seek(1000)
    f.write(bytes([byte[0] ^ 1]))
records = []
handler = logging.Handler()
handler.emit = records.append
logging.getLogger("vifs_master").addHandler(handler)
again = vifs.simulate("tethered", stop_time=0.001)
warnings = [r.getMessage() for r in records if r.levelno == logging.WARNING]
assert any("in the cache of unpacked FMUs was damaged" in w and "BodyDynamics.so changed" in w for w in warnings), warnings
assert len(again) == 11, again
del os.environ["VIFS_CACHE"]
print("python api: ok")
