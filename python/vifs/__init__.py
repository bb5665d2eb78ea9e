"""The Virtual Insect Flight Simulator for Python: the FMI 2.0 units and SSP systems it ships,
the Rust master (``simulate``) and design sweeps (``sweep``: on threads here, or on Dask).

The runs, the designs and their checks are the Rust master's (crates/master); this module only
converts types (paths, numbers, dicts, DataFrames).

    import fmpy, vifs
    fmpy.simulate_fmu(vifs.fmu_path("Aerodynamics"), stop_time=0.01)
    vifs.simulate("tunnel", parameters={"wind.gust.peak": 0.5}, stop_time=0.5)
    vifs.sweep("tethered", vary={"aero.wing.length": (0.009, 0.013, 5)}, stop_time=0.04)
"""

from __future__ import annotations

import atexit
import concurrent.futures
import fnmatch
import functools
import json
import numbers
import os
import tempfile
import warnings
from typing import Any, Iterable, Mapping, Optional, Sequence, Union

import numpy as np
import pandas as pd

from . import _native

__version__: str = _native.VERSION

_HERE = os.path.dirname(os.path.abspath(__file__))

__all__ = ["__version__", "fmu_path", "ssp_path", "units", "systems", "variables", "simulate", "sweep", "read_table",
           "RunEnded", "UnknownName", "Flight"]

PathLike = Union[str, "os.PathLike[str]"]
Number = Union[bool, int, float, np.number, np.bool_]


class UnknownName(KeyError):
    """A name the system or the package lacks (a component, a variable, a fact, an output, a
    system), with the nearest names it has: a ``KeyError`` whose text is its message as it is
    (a plain ``KeyError`` prints its message quoted, as the repr of a key)."""

    def __str__(self) -> str:
        return str(self.args[0]) if self.args else ""


class RunEnded(RuntimeError):
    """A unit ended a run of ``simulate`` before its stop time (the body touched a wall, the
    floor or the ceiling): ``component`` (e.g. "body"), ``time`` [s] and ``reason`` (what the
    unit logged, e.g. "the body touched the left wall at t = 0.8123 s, ..."), and ``results``,
    the outputs up to that instant as ``simulate`` returns them."""

    def __init__(self, component: str, time: float, reason: str, results: pd.DataFrame):
        super().__init__(f"{component} ended the run: {reason}")
        self.component, self.time, self.reason, self.results = component, time, reason, results


def _listed(folder: str, extension: str) -> list[str]:
    path = os.path.join(_HERE, folder)
    return sorted(f[: -len(extension)] for f in os.listdir(path) if f.endswith(extension)) if os.path.isdir(path) else []


def units() -> list[str]:
    """The units the package ships (Aerodynamics, BodyDynamics, ...)."""
    return _listed("fmu", ".fmu")


def systems() -> list[str]:
    """The SSP systems the package ships (free_flight, hover, tunnel, ...)."""
    return _listed("ssp", ".ssp")


def _nearest(name: str, names: Iterable[str]) -> str:
    """`` (did you mean ...?)`` with the nearest of ``names``, by the command line's rule."""
    return _native.did_you_mean(name, list(names))


def _shipped(folder: str, extension: str, name: str, names) -> str:
    path = os.path.join(_HERE, folder, name + extension)
    if not os.path.exists(path):
        raise UnknownName(f"vifs ships no {name}{extension}{_nearest(name, names())} (it has: {', '.join(names())})")
    return path


def fmu_path(unit: str) -> str:
    """The path of a unit's FMU, e.g. ``fmu_path("Aerodynamics")`` (for fmpy and other hosts)."""
    return _shipped("fmu", ".fmu", unit, units)


def ssp_path(system: str) -> str:
    """The path of a system's SSP package, e.g. ``ssp_path("tunnel")``."""
    return _shipped("ssp", ".ssp", system, systems)


def _package(package: PathLike) -> str:
    """A system's name or a path to an .ssp file, as a path."""
    package = os.fspath(package)
    return ssp_path(package) if os.sep not in package and not package.endswith(".ssp") else package


def _text(value: Any) -> str:
    """A value as the master reads it: numpy scalars as the Python numbers they hold, floats in
    the shortest text that reads back to the same double, as the master writes Reals."""
    if isinstance(value, np.ndarray) and value.ndim == 0:
        value = value.item()
    if isinstance(value, (bool, np.bool_)):
        return "true" if value else "false"
    if isinstance(value, numbers.Integral):
        return str(int(value))
    if isinstance(value, numbers.Real):
        return repr(float(value))
    if isinstance(value, str):
        return value
    raise TypeError(f"{value!r} is not a number, a bool or a text")


def _assignments(parameters: Optional[Mapping[str, Any]]) -> list[str]:
    return [f"{name}={_text(value)}" for name, value in (parameters or {}).items()]


def _names(names: Union[None, str, Iterable[str]]) -> Optional[list[str]]:
    """One name or many, as a list (a lone text is one name, not its characters)."""
    if names is None:
        return None
    return [names] if isinstance(names, str) else [str(n) for n in names]


@functools.lru_cache(maxsize=32)
def _described(package: str, replace: tuple = ()) -> tuple:
    return tuple(_native.describe(package, list(replace)))


def variables(package: PathLike) -> pd.DataFrame:
    """Every variable of a system's components: name (``component.variable``), type, causality,
    variability, unit and description, one row each."""
    rows = _described(_package(package))
    return pd.DataFrame(list(rows), columns=["name", "type", "causality", "variability", "unit", "description"])


def read_table(path: PathLike) -> pd.DataFrame:
    """A table as vifs writes it, CSV or Parquet by its name: a run's results (``vifs simulate
    --output``) or a sweep's table, read by the reader ``vifs plot`` and ``vifs animate`` use
    (whole-number columns as int64, numbers as float64, anything else as text)."""
    columns = {}
    for name, dtype, data in _native.read_table(os.fspath(path)):
        columns[name] = data if dtype == "str" else np.frombuffer(data, dtype=dtype).copy()
    return pd.DataFrame(columns)


def _in_own_dtypes(table: pd.DataFrame, package: str, names: Iterable[str], replace: tuple = ()) -> pd.DataFrame:
    """The table with its columns ``names`` that are Integer or Boolean variables of the package
    in their own dtypes (the master hands every value over as a float)."""
    kinds = {name: kind for name, kind, *_ in _described(package, replace)}
    for name in names:
        if kinds.get(name) == "Integer":
            table[name] = table[name].astype("int64")
        elif kinds.get(name) == "Boolean":
            table[name] = table[name].astype(bool)
    return table


def _frame(package: str, columns: dict, replace: tuple = ()) -> pd.DataFrame:
    """The columns as a DataFrame, each with its unit in ``attrs["units"]`` and Integer and
    Boolean variables in their own dtypes."""
    frame = pd.DataFrame(columns)
    _in_own_dtypes(frame, package, frame.columns, replace)
    units = {name: unit for name, _, _, _, unit, _ in _described(package, replace)}
    frame.attrs["units"] = {"time": "s", **{n: units[n] for n in frame.columns if n in units}}
    return frame


def _check_outputs(package: str, names: Optional[list[str]], replace: tuple = ()) -> None:
    """Each of `names` (a name or a shell pattern) is, or matches, an output of the package."""
    if names is None:
        return
    outputs = [n for n, _, causality, _, _, _ in _described(package, replace) if causality == "output"]
    for name in names:
        if not any(fnmatch.fnmatchcase(output, name) for output in outputs):
            raise UnknownName(f"the system has no output {name}{_nearest(name, outputs)}")


def simulate(
    package: PathLike,
    parameters: Optional[Mapping[str, Any]] = None,
    stop_time: Optional[float] = None,
    step: Optional[float] = None,
    variables: Union[None, str, Iterable[str]] = None,
    parameter_set: Optional[str] = None,
    output_interval: int = 1,
    rate: Optional[Mapping[str, int]] = None,
    hold_inputs: bool = False,
    max_steps: Optional[int] = None,
    replace: Optional[Mapping[str, PathLike]] = None,
) -> pd.DataFrame:
    """Runs a system (a name such as "tunnel" or an .ssp path) with the Rust master and returns
    its outputs as a DataFrame: a ``time`` column, then ``component.variable`` columns (all Real
    outputs, or ``variables``: names or shell patterns such as ``"body.position.*"``, a list or
    one text with commas, as ``--variables`` takes them; each pattern's outputs in the system's
    order), with their units in ``frame.attrs["units"]``.

    ``parameters`` maps names (``component.variable``, or a fact such as ``insect.mass``, which
    sets every unit that states it) to values (numbers, numpy scalars, bools, texts), applied over
    the parameter set (``parameter_set``: one the package carries, or an .ssv path).
    ``output_interval``: keep every n-th communication point. ``rate``: ``{component: n}``, the
    component steps every n-th point. ``hold_inputs``: send no input derivatives (every input
    held over a step, as fmpy, libcosim and OMSimulator run the units). ``max_steps``: the most
    steps the run may take. ``replace``: ``{component: "path.fmu"}``, components replaced by FMUs
    of one's own, checked against the component's connections before the run (``ValueError``
    where one does not fit); what the check notes (units converted, inputs and parameters the
    new unit lacks, skipped) comes as ``warnings.warn``. A run that a unit ends before the stop
    time (a contact) raises ``RunEnded``, which carries the results up to that instant."""
    path = _package(package)
    names = _names(variables)
    if names is not None:
        names = [part.strip() for name in names for part in name.split(",")]
    replaced = _replacements(replace)
    for note in _native.check(path, parameter_set, _assignments(parameters), list(replaced)):
        warnings.warn(note, stacklevel=2)
    _check_outputs(path, names, replaced)
    if int(output_interval) < 1:
        raise ValueError(f"output_interval is {output_interval}: keep every n-th point, n 1 or more")
    rates = [f"{component}={int(n)}" for component, n in (rate or {}).items()]
    names, columns, ended = _native.simulate(
        path, _assignments(parameters), _float(stop_time), _float(step), parameter_set, names,
        int(output_interval), rates, bool(hold_inputs), _whole("max_steps", max_steps, 1),
        list(replaced),
    )
    results = _frame(path, {n: np.frombuffer(c, dtype=np.float64) for n, c in zip(names, columns)}, replaced)
    if ended is not None:
        raise RunEnded(*ended, results)
    return results


def _replacements(replace: Optional[Mapping[str, PathLike]]) -> tuple:
    """``component=path`` texts, as the master reads them."""
    return tuple(f"{component}={os.fspath(fmu)}" for component, fmu in (replace or {}).items())


def _float(value: Optional[Number]) -> Optional[float]:
    return None if value is None else float(value)


def _whole(name: str, value: Any, least: int) -> Optional[int]:
    """``value`` (a keyword argument ``name``) as a whole number of ``least`` or more, None kept."""
    if value is None:
        return None
    if isinstance(value, bool) or not isinstance(value, numbers.Integral) or value < least:
        raise ValueError(f"{name}={value!r}: give a whole number, {least} or more")
    return int(value)


def _levels(levels: Any) -> str:
    """A factor's levels as the master reads them: "start:stop:n", "v1,v2,..." or "low:high";
    a tuple (start, stop, n) or (low, high), or any sequence or numpy array of values; a
    component's FMUs as a sequence of paths or a mapping {label: path}."""
    if isinstance(levels, (str, os.PathLike)):
        return os.fspath(levels)
    if isinstance(levels, Mapping):
        return ",".join(f"{label}={os.fspath(fmu)}" for label, fmu in levels.items())
    if isinstance(levels, tuple) and len(levels) in (2, 3):
        return ":".join(_text(x) for x in levels)
    values = np.asarray(levels).ravel().tolist() if isinstance(levels, np.ndarray) else list(levels)
    return ",".join(os.fspath(x) if isinstance(x, os.PathLike) else _text(x) for x in values)


def _spec(package, vary, metrics, samples, seed, sampling, parameters, parameter_set, stop_time, step, hold_inputs,
          max_steps, replace=None, max_runs=None) -> dict:
    if sampling not in ("lhs", "mc"):
        raise ValueError(f'sampling={sampling!r}: give "lhs" (a Latin hypercube) or "mc" (independent uniform samples)')
    return {
        "package": os.fspath(package),
        "vary": [f"{name}={_levels(levels)}" for name, levels in (vary or {}).items()],
        "metrics": _names(metrics) or [],
        "samples": _whole("samples", samples, 1),
        "seed": _whole("seed", seed, 0),
        "sampling": sampling,
        "stop_time": _float(stop_time),
        "step": _float(step),
        "parameter_set": parameter_set,
        "assignments": _assignments(parameters),
        "hold_inputs": bool(hold_inputs),
        "max_steps": _whole("max_steps", max_steps, 1),
        "replace": list(_replacements(replace)),
        "max_runs": _whole("max_runs", max_runs, 1),
    }


@functools.lru_cache(maxsize=8)
def _sweep(spec_json: str):
    """The checked sweep, kept per process: it unpacks its package's FMUs at its first run and
    shares them with every later run here, until it is dropped."""
    return _native.Sweep(spec_json)


# dropped before the interpreter ends, so their unpacked FMUs leave no temporary folders behind
atexit.register(_sweep.cache_clear)


def _resolved(spec: dict) -> str:
    """The spec with its package resolved on this machine: a system's name is looked up in the
    vifs installed here (a Dask worker's own), a path taken as it is."""
    return json.dumps(dict(spec, package=_package(spec["package"])), sort_keys=True)


def run_point(spec: dict, index: int) -> list:
    """One design point of a sweep: its row (run, parameters..., metrics..., status, crash_time,
    crash_surface, error, wall_time). What every Dask task calls."""
    run, fmus, parameters, metrics, *last = _sweep(_resolved(spec)).run_point(index)
    return [run, *fmus, *parameters, *metrics, *last]


def sweep(
    package: PathLike,
    vary: Optional[Mapping[str, Any]] = None,
    metrics: Union[None, str, Iterable[str]] = None,
    samples: Optional[int] = None,
    seed: int = 0,
    sampling: str = "lhs",
    parameters: Optional[Mapping[str, Any]] = None,
    parameter_set: Optional[str] = None,
    stop_time: Optional[float] = None,
    step: Optional[float] = None,
    client: Any = None,
    jobs: Optional[int] = None,
    output: Optional[PathLike] = None,
    hold_inputs: bool = False,
    max_steps: Optional[int] = None,
    replace: Optional[Mapping[str, PathLike]] = None,
    max_runs: Optional[int] = None,
) -> pd.DataFrame:
    """Runs a design of experiments and returns its table, the same as ``vifs sweep`` writes: one
    row per run with the parameters, the metrics, status ("ok", "crashed" where the body touched a
    surface and the run ended there, "failed"), crash_time, crash_surface, error and wall_time;
    the parameters', metrics' and times' units in ``frame.attrs["units"]``.

    ``vary`` maps names to levels: ``(start, stop, n)`` a grid, a list or numpy array of values,
    ``(low, high)`` a range sampled ``samples`` times (``sampling`` "lhs" or "mc", from ``seed``),
    or the command line's text. ``metrics``: texts such as ``"max:body.position.y"`` (a time
    window at the end: ``"absmax:body.position.z@0.2"`` after 0.2 s, ``"mean:body.velocity.x@1:2"``)
    or a scenario's name (default: the system's).

    Where it runs: with ``client`` None, on ``jobs`` threads of this process (default: every
    core; a run holds no GIL, the runs share the units unpacked once, and a run flies on the
    units an earlier one loaded, each unit reset). With ``output`` (a
    path stem), the table is also written to ``<output>.csv`` and ``<output>.parquet`` as each
    run ends, and the same call again resumes: it runs only the points not yet in the table.
    ``client``: a ``dask.distributed.Client`` or a scheduler address ("tcp://host:8786"); a
    system given by name is found in each worker's own vifs, so the workers need the wheel.
    ``replace``: ``{component: "path.fmu"}`` under every run, as in ``simulate``. A component
    varied among FMUs, ``vary={"controller": ["a.fmu", "b.fmu"]}`` (or ``{label: path}``), flies
    as each in turn, crossed with the other factors; its column holds the FMU's label (default:
    the file's stem). Each FMU is checked once, before any run; its notes come as warnings.
    ``max_runs``: the most runs the design may have (default a million; a larger design is
    refused as a count more likely mistyped than meant)."""
    spec = _spec(package, vary, metrics, samples, seed, sampling, parameters, parameter_set, stop_time, step,
                 hold_inputs, max_steps, replace, max_runs)
    design = _sweep(_resolved(spec))  # checked here, before any run
    for note in design.notes():
        warnings.warn(note, stacklevel=2)
    path = _package(package)
    last = ("run", "status", "crash_time", "crash_surface", "error", "wall_time")
    names = [n for n in design.columns() if n not in last]
    if client is None:
        if output is not None:
            csv = design.run(os.fspath(output), None if jobs is None else int(jobs))
            table = read_table(csv)
        else:
            with concurrent.futures.ThreadPoolExecutor(max_workers=jobs or os.cpu_count() or 1) as pool:
                rows = list(pool.map(lambda i: run_point(spec, i), range(len(design))))
            table = pd.DataFrame(rows, columns=design.columns())
        return _sweep_table(table, path, names, design)
    if output is not None or jobs is not None:
        raise ValueError("output and jobs are for a sweep on this machine (client=None); a Dask client sets its own")
    from dask.distributed import Client

    owned = []
    if isinstance(client, str):
        owned = [Client(client)]
        client = owned[0]
    try:
        # pure: a task's key follows from its arguments, so a rerun on a lost worker is the same task
        futures = client.map(run_point, [spec] * len(design), range(len(design)), pure=True)
        rows = client.gather(futures)
    finally:
        for thing in owned:
            thing.close()
    return _sweep_table(pd.DataFrame(rows, columns=design.columns()), path, names, design)


def _sweep_table(table: pd.DataFrame, package: str, names: Iterable[str], design) -> pd.DataFrame:
    """The sweep's table as ``sweep`` returns it: the parameters in their own dtypes, each column's
    unit in ``attrs["units"]`` (those that have one), and the failed runs' errors in Python's words
    (a setting named by its keyword argument, as the exceptions name it)."""
    table = _in_own_dtypes(table, package, names).astype({"run": "int64"})
    table["error"] = [_native.python_terms(e) if isinstance(e, str) else e for e in table["error"]]
    table.attrs["units"] = {name: unit for name, unit in zip(design.columns(), design.units()) if unit}
    return table


class Flight:
    """A flight held open and stepped from Python, in the Rust master: ``system`` (a name such
    as "tunnel" or an .ssp path) under ``parameter_set`` and ``parameters`` (as ``simulate``).

    ``controller="unit"``: the system's FlightController flies; ``"python"``: its commands are
    connected to nothing (it still runs on the sensors) and the commands given to ``step`` go
    to the wing drive's inputs it fed (``command_names``, in
    ``command_units``, within ``command_ranges``), which the drive takes up at its next wingbeat
    and holds over it.
    ``start_commands`` (with ``"python"``): what the drive starts with (default: its start
    values; the unit's trim is ``Flight(system).commands``). ``true_state``: the body's state
    after the sensors in the observation (position and velocity in the world frame, attitude
    quaternion, angular velocity in the body frame). ``step``, ``stop_time``: the base step and the latest
    time [s] (default: the package's).

    The observation (a float64 array; ``observation_names``, ``observation_units``) is what the
    controller reads: gyro, accelerometer, ocelli, compass, the eyes' responses; then the
    controller's observation of the last wingbeat (``controller.policy.observation.*``, its
    linear-policy law's input). A contact with
    a wall, the floor or the ceiling ends the flight: ``terminated`` is then true and
    ``termination`` says what happened; ``reset`` starts again, reusing the loaded units."""

    def __init__(self, system: PathLike, parameter_set: Optional[str] = None,
                 parameters: Optional[Mapping[str, Any]] = None, controller: str = "unit",
                 true_state: bool = False, step: Optional[float] = None, stop_time: Optional[float] = None,
                 start_commands: Optional[Sequence[float]] = None):
        if controller not in ("unit", "python"):
            raise ValueError(f"controller={controller!r}: give \"unit\" (the system's FlightController flies) "
                             "or \"python\" (your commands to step() fly)")
        start = None if start_commands is None else np.asarray(start_commands, dtype=np.float64).ravel().tolist()
        self._flight = _native.Flight(_package(system), parameter_set, _assignments(parameters),
                                      controller == "python", bool(true_state), _float(step), _float(stop_time),
                                      start)
        self.observation_names: tuple = tuple(self._flight.observation_names())
        self.observation_units: tuple = tuple(self._flight.observation_units())
        self.command_names: tuple = tuple(self._flight.command_names())
        self.command_units: tuple = tuple(self._flight.command_units())
        # each command's range as the drive declares it (min, max): a command outside is refused
        self.command_ranges: tuple = tuple(self._flight.command_ranges())
        self.controller = controller

    def reset(self, seed: Optional[int] = None, parameters: Optional[Mapping[str, Any]] = None) -> np.ndarray:
        """Back to the start; returns the observation there. Without a seed or parameters the
        units' saved initial states come back (the same flight again, bit for bit); a ``seed``
        goes to every noise seed and ``parameters`` over the flight's own, for this reset and
        those without arguments after it. An unknown name raises ``KeyError`` with the nearest."""
        if seed is not None and not isinstance(seed, numbers.Integral):
            raise TypeError(f"seed={seed!r}: give a whole number or None")
        assignments = [(name, _text(value)) for name, value in (parameters or {}).items()]
        return np.array(self._flight.reset(None if seed is None else int(seed), assignments), dtype=np.float64)

    def step(self, commands: Optional[Sequence[float]] = None, wingbeats: Optional[int] = None,
             steps: Optional[int] = None) -> np.ndarray:
        """Flies ``wingbeats`` wingbeats (``wingbeat_steps`` base steps each; default 1), or
        ``steps`` base steps, and returns the observation reached (at the contact, if the flight
        ended in it). ``commands`` (with ``controller="python"``): one value per
        ``command_names``, given to the wing drive first; None holds the last ones. The GIL is
        released while stepping."""
        if steps is None:
            steps = (_whole("wingbeats", wingbeats, 1) or 1) * self.wingbeat_steps
        elif wingbeats is not None:
            raise ValueError(f"wingbeats={wingbeats!r} and steps={steps!r}: give one of them")
        else:
            steps = _whole("steps", steps, 1)
        given = None
        if commands is not None:
            if np.iscomplexobj(commands):
                raise ValueError("commands are complex: give real numbers, one per command_names")
            given = np.asarray(commands, dtype=np.float64)
            if given.shape != (len(self.command_names),):
                raise ValueError(f"commands of shape {given.shape}: give {len(self.command_names)} values, one per "
                                 f"command_names ({', '.join(self.command_names)})")
            given = given.tolist()
        observation, _ = self._flight.step(given, int(steps))
        return np.array(observation, dtype=np.float64)

    @property
    def observation(self) -> np.ndarray:
        """The observation at the point reached."""
        return np.array(self._flight.observation(), dtype=np.float64)

    @property
    def commands(self) -> np.ndarray:
        """What the wing drive's command inputs hold (the unit's commands, or the last given)."""
        return np.array(self._flight.commands(), dtype=np.float64)

    @property
    def wingbeat_steps(self) -> int:
        """Base steps per wingbeat (the drive's frequency, in whole steps)."""
        return self._flight.wingbeat_steps()

    @property
    def time(self) -> float:
        """The time reached [s]."""
        return self._flight.time()

    @property
    def step_size(self) -> float:
        """The base step [s]."""
        return self._flight.step_size()

    @property
    def stop_time(self) -> float:
        """The latest time the flight may reach [s]."""
        return self._flight.stop_time()

    @property
    def terminated(self) -> bool:
        """Whether a unit ended the flight (a contact)."""
        return self._flight.termination() is not None

    @property
    def termination(self) -> Optional[str]:
        """What ended the flight (the unit's reason, e.g. "the body touched the left wall at
        ..."), or None."""
        ended = self._flight.termination()
        return None if ended is None else ended[2]

    def state(self):
        """The flight's state (every unit's FMU state and the master's), for ``restore``."""
        return self._flight.state()

    def restore(self, state) -> None:
        """Back to a ``state()`` of this flight: it steps on from there as it did the first time,
        bit for bit."""
        self._flight.restore(state)
