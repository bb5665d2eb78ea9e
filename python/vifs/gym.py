"""Gymnasium environments of the simulator (the ``gym`` extra: ``pip install 'vifs[gym]'``): importing this module
registers ``vifs/Hover-v0``, ``vifs/Tunnel-v0`` and ``vifs/Goal-v0``, each for any parameter set:

    import gymnasium, vifs.gym
    env = gymnasium.make("vifs/Hover-v0", parameter_set="RoboBee")
    observation, info = env.reset(seed=1)
    observation, reward, terminated, truncated, info = env.step(env.action_space.sample())

One step is one wingbeat, flown by the Rust master (``vifs.Flight`` with the FlightController's
commands connected to nothing; the unit left out altogether where its observation is not asked
for, the readings the same bit for bit): the action is handed to the wing drive at the end of the step in
which the FlightController updates (the first communication point a sixteenth of a wingbeat or
more before the wingbeat's end), taken up at the next wingbeat's start and held over it: the
unit's schedule.

Observation (``observation="sensors"``, the default): the onboard sensors' readings at the
instant the unit reads them (gyro, accelerometer, ocelli, compass, the eyes' responses;
``env.unwrapped.observation_names``, units in ``observation_units``); ``observation="policy"``:
the FlightController's own observation of the wingbeat just flown, from the onboard sensors alone
(the wingbeat's means of its estimate: attitude, rate, velocity, position from the target), the
input of its linear-policy law (``controller.law = 3``), so a linear policy learned on it flies
as that law in any FMI host; with ``true_state=True`` the body's state (position, velocity,
attitude quaternion, angular velocity) instead.

Action: four numbers in [-1, 1], the wingbeat parameters about the model's trim (the hover's
stroke amplitude, level and symmetric): stroke amplitude ``trim + 0.3 trim a0``, differential
amplitude (left minus right) ``0.3 trim a1``, stroke offset ``30 deg a2``, split cycle ``0.3 a3``
(left wing; the right's is its negative): the kinematic wing drive's limits, which the
FlightController's law applies to its own commands. An action outside [-1, 1] is refused.

Reward, each wingbeat: ``1 / (1 + (d / 5 mm)^2)``, d the distance from the target (Hover: the start;
Goal: a point 50 mm from the start in a random direction, drawn from the seed, in
``info["target"]``; Tunnel: the midline at the start's height, along y and z). Terminated: a
contact with the floor, the ceiling or a wall, or a loss of control (d > 50 mm; Goal: 100 mm).
Truncated: the time limit (Hover and Goal 1 s, Tunnel 1.5 s). Hover and Tunnel fly without the
gust their systems carry. ``reset(seed=...)`` seeds the sensors' noise (and Goal's target) from
the environment's ``np_random``, as Gymnasium specifies.

``gymnasium.make_vec(id, num_envs=N, vectorization_mode="vector_entry_point")`` returns a
:class:`FlightVectorEnv`: N flights stepped in one call on Rust threads, the GIL released.
"""

from __future__ import annotations

import math
from typing import Any, Optional

import numpy as np

try:
    import gymnasium
    from gymnasium import spaces
    from gymnasium.vector import VectorEnv
    from gymnasium.vector.utils import batch_space
except ImportError as e:  # pragma: no cover - the optional extra
    raise ImportError("vifs.gym needs Gymnasium: pip install 'vifs[gym]'") from e

from . import UnknownName, _native, _assignments, _package

__all__ = ["FlightEnv", "FlightVectorEnv", "TASKS", "ACTIONS", "HOLD", "OBSERVATIONS"]

ACTIONS = ("stroke_amplitude", "differential_amplitude", "stroke_offset", "split_cycle")
HOLD = 0.005  # [m] the reward's length scale
# what an environment observes: the FlightController's observation of the wingbeat (the linear-
# policy law's input), the onboard sensors' readings, or (true_state=True) the body's state
OBSERVATIONS = ("policy", "sensors")

# per task: the system, its fixed parameters, the time limit [s], the loss-of-control distance [m];
# the FlightController on its linear-policy law (control.law = 3): its observation is that law's
# input (the other laws also correct the estimate from the eyes), its trim the action's zero
CALM = {"wind.gust.peak": 0.0, "control.law": 3}
TASKS: dict[str, dict[str, Any]] = {
    "Hover": {"system": "hover", "parameters": CALM, "time_limit": 1.0, "lost": 0.05},
    "Tunnel": {"system": "tunnel", "parameters": CALM, "time_limit": 1.5, "lost": 0.05},
    "Goal": {"system": "hover", "parameters": CALM, "time_limit": 1.0, "lost": 0.1},
}
GOAL_DISTANCE = 0.05  # [m]

# the observation space's bounds by unit, beyond any flight under control (the readings of a body
# tumbling at 100 rad/s stay within them); other units within 1e6
BOUNDS = {"rad/s": 1e4, "m/s2": 1e5, "rad": 2 * math.pi, "m": 100.0, "m/s": 1e3}

# the FlightController's update: the first communication point at least this fraction of a
# wingbeat before the wingbeat's end (vifs_physics::pilot::LEAD)
LEAD = 1.0 / 16.0


class _Flights:
    """What every environment of a task needs: the system's package, the trim, the schedule."""

    def __init__(self, task: str, parameter_set: Optional[str], parameters, true_state: bool):
        if task not in TASKS:
            raise UnknownName(f"no task {task!r}: one of {', '.join(TASKS)}")
        spec = TASKS[task]
        self.task, self.spec = task, spec
        self.package = _package(spec["system"])
        self.parameter_set = parameter_set
        given = dict(spec["parameters"])
        given.update(parameters or {})
        self.assignments = _assignments(given)
        unit = self.open(external=False, true_state=False)
        self.trim_commands = list(unit.commands())
        names = unit.command_names()
        self.command_names = names
        # what the wing drive accepts of each command (its inputs' declared ranges): the commands
        # an action maps to are clipped to them (an amplitude of 1.45 trims passes pi for Drosophila)
        self.command_low, self.command_high = np.array(unit.command_ranges()).T
        self.trim = self.trim_commands[names.index(self._name("left.stroke_amplitude"))]
        self.frequency = self.trim_commands[names.index(self._name("frequency"))]
        self.true_state = true_state
        # the commands' columns an action sets: (left, right) amplitude, offset, split cycle
        self._columns = {what: [names.index(self._name(f"{side}.{what}")) for side in ("left", "right")]
                         for what in ("stroke_amplitude", "stroke_offset", "split_cycle")}
        # the commands of actions a (a row each): _zero + the sum of (scale a)_j _map[j], the
        # action's zero the hover's amplitude, level and symmetric; the left amplitude A + dA/2,
        # the right A - dA/2, one offset for both wings, the split cycle +s left and -s right
        (left, right), columns = self._columns["stroke_amplitude"], self._columns
        self._zero = np.asarray(self.trim_commands)[None].copy()
        self._zero[0, left] = self._zero[0, right] = self.trim
        self._zero[0, columns["stroke_offset"] + columns["split_cycle"]] = 0.0
        self._map = np.zeros((len(ACTIONS), len(names)))
        self._map[0, [left, right]] = 1.0
        self._map[1, [left, right]] = 0.5, -0.5
        self._map[2, columns["stroke_offset"]] = 1.0
        self._map[3, columns["split_cycle"]] = 1.0, -1.0
        self._scale = self.scale()[None]

    def _name(self, tail: str) -> str:
        for n in self.command_names:
            if n.endswith("cmd." + tail):
                return n
        raise UnknownName(f"the system's wing drive has no cmd.{tail} input")

    def open(self, external: bool, true_state: bool, leave_out_controller: bool = False):
        stop = self.spec["time_limit"] + 0.05
        try:
            return _native.Flight(self.package, self.parameter_set, self.assignments, external, true_state,
                                  None, stop, self.trim_commands if external else None,
                                  leave_out_controller)
        except (KeyError, ValueError, RuntimeError) as e:
            raise type(e)(f"{e} (vifs/{self.task}-v0 with parameter_set={self.parameter_set!r}: "
                          f"check the parameter names and values given)") from None

    def scale(self) -> np.ndarray:
        return np.array([0.3 * self.trim, 0.3 * self.trim, math.asin(0.5), 0.3])

    def commands(self, actions: np.ndarray) -> np.ndarray:
        """The wing drive's inputs (one row per action) for normalised actions (one a row)."""
        u = self._scale * np.atleast_2d(actions)
        # added term by term, elementwise: the same bits for a row whatever the number of rows
        # (a matrix product's rounding depends on it)
        commands = self._zero + u[:, :1] * self._map[0]
        for j in range(1, len(ACTIONS)):
            commands += u[:, j:j + 1] * self._map[j]
        return np.clip(commands, self.command_low, self.command_high)

    def schedule(self, step: float, updates: int) -> list[int]:
        """The base steps between the FlightController's updates: each chunk ends at the end of
        the step in which the unit updates (the step from t where t + h >= t_end - LEAD T), where
        its observation of the wingbeat is read and its commands handed over."""
        period = 1.0 / self.frequency
        points, at, next_update = [], 0, period
        for _ in range(updates):
            k = at
            while not ((k * step) + step >= next_update - LEAD * period - 1e-12):
                k += 1
            points.append(k + 1 - at)
            at, next_update = k + 1, next_update + period
        return points


def _real(action, what: str) -> np.ndarray:
    """`action` as float64, refused where a conversion would drop a part of it."""
    a = np.asarray(action)
    if np.iscomplexobj(a):
        raise ValueError(f"{what} is complex: give real numbers in [-1, 1]")
    return a.astype(np.float64)


def _check_action(space: spaces.Box, action, what: str = "action") -> np.ndarray:
    a = _real(action, what)
    if a.shape != space.shape:
        raise ValueError(f"{what} has shape {a.shape}: give {space.shape} numbers ({', '.join(ACTIONS)}) in [-1, 1]")
    if not np.all(np.isfinite(a)):
        raise ValueError(f"{what} {a.tolist()} is not finite: give finite numbers in [-1, 1] "
                         "(np.clip leaves NaN as it is)")
    if np.any(np.abs(a) > 1.0):
        raise ValueError(f"{what} {a.tolist()} is outside [-1, 1]: clip it (np.clip(action, -1, 1)) or scale the policy's output")
    return a


def _lost_control(time: float, d: float) -> tuple:
    """The termination of an episode that ended `d` [m] from its target: as a unit's, (who, when,
    why)."""
    return ("control", time, f"{1000 * d:.1f} mm from the target: lost control")


def _check_options(options) -> None:
    """Gymnasium's `reset(options=...)`: these environments take none (a parameter is given to
    `gymnasium.make`), so that a parameter given here is not silently ignored."""
    if options:
        raise ValueError(f"reset(options={options!r}): vifs environments take no options; give parameters "
                         "to gymnasium.make(..., parameters={...}) (or parameter_set=...)")


class FlightEnv(gymnasium.Env):
    """A flight of one of :data:`TASKS` as a Gymnasium environment (see the module's documentation)."""

    metadata = {"render_modes": []}

    def __init__(self, task: str = "Hover", parameter_set: Optional[str] = None, parameters=None,
                 true_state: bool = False, observation: str = "sensors", render_mode=None):
        if observation not in OBSERVATIONS:
            raise ValueError(f"observation={observation!r}: one of {', '.join(map(repr, OBSERVATIONS))}")
        self.flights = _Flights(task, parameter_set, parameters, true_state)
        # the FlightController runs for its observation alone: left out where it is not observed
        self.flight = self.flights.open(external=True, true_state=True,
                                        leave_out_controller=true_state or observation != "policy")
        names = self.flight.observation_names()
        units = self.flight.observation_units()
        kinds = {"state": [], "policy": [], "sensors": []}
        for i, n in enumerate(names):
            kind = "state" if n.startswith("body.") else "policy" if ".policy.observation." in n else "sensors"
            kinds[kind].append(i)
        self._columns = kinds["state" if true_state else observation]
        # the policy's position is the controller's estimate less its reference, the start: less
        # the target instead
        self._target_columns = [k for k, i in enumerate(self._columns)
                                if ".policy.observation.position." in names[i]]
        self._position = [names.index(f"body.position.{a}") for a in "xyz"]
        self.observation_names = [names[i] for i in self._columns]
        self.observation_units = [units[i] for i in self._columns]
        bound = np.array([BOUNDS.get(u, 1e6) for u in self.observation_units])
        self.observation_space = spaces.Box(-bound, bound, dtype=np.float64)
        self.action_space = spaces.Box(-1.0, 1.0, shape=(4,), dtype=np.float64)
        self.time_limit = self.flights.spec["time_limit"]
        self._steps = self.flights.schedule(self.flight.step_size(), int(self.time_limit * self.flights.frequency))
        self._k = 0
        self._done = True
        self.start = self.target = np.zeros(3)
        self.noise_seed = None

    def _observe(self, values) -> tuple[np.ndarray, float, float]:
        observations, rewards, d = self._observe_all(np.asarray(values)[None], self.target[None], self.start[None])
        return observations[0], float(rewards[0]), float(d[0])

    def _observe_all(self, values: np.ndarray, targets: np.ndarray, starts: np.ndarray):
        """Per row of `values` (a flight's observation as the master gives it): the observation,
        the reward and the distance from the target."""
        error = values[:, self._position] - targets
        if self.flights.task == "Tunnel":
            error[:, 0] = 0.0
        d = np.sqrt(np.einsum("ij,ij->i", error, error))
        observations = values[:, self._columns]
        if self._target_columns:
            observations[:, self._target_columns] -= targets - starts
        return observations, 1.0 / (1.0 + (d / HOLD) ** 2), d

    def reset(self, *, seed: Optional[int] = None, options: Optional[dict] = None):
        _check_options(options)
        super().reset(seed=seed)
        # the sensors' noise seed of this episode (vifs.Flight.reset(seed=...) flies it again)
        self.noise_seed = int(self.np_random.integers(1, 2**31 - 1))
        start = np.asarray(self.flight.reset(self.noise_seed, []))
        self.start = start[self._position].copy()
        self.target = self.start.copy()
        if self.flights.task == "Goal":
            direction = self.np_random.standard_normal(3)
            self.target = self.target + GOAL_DISTANCE * direction / np.linalg.norm(direction)
        # to the first update: the trim flown until the controller would first act
        values, _ = self.flight.step(None, self._steps[0]) if self._steps[0] else (start, None)
        self._k, self._done = 1, False
        observation, _, d = self._observe(values)
        return observation, {"time": self.flight.time(), "distance": d, "target": self.target.copy()}

    def step(self, action):
        if self._done:
            raise RuntimeError("the episode has ended (terminated or truncated): call reset() before step()")
        a = _check_action(self.action_space, action)
        values, ended = self.flight.step(self.flights.commands(a)[0].tolist(), self._steps[self._k])
        self._k += 1
        observation, reward, d = self._observe(values)
        terminated = ended is not None or d > self.flights.spec["lost"]
        truncated = not terminated and self._k >= len(self._steps)
        self._done = terminated or truncated
        info = {"time": self.flight.time(), "distance": d, "target": self.target.copy()}
        if ended is not None:
            info["termination"] = ended
        elif terminated:
            info["termination"] = _lost_control(self.flight.time(), d)
        return observation, (0.0 if ended is not None else reward), terminated, truncated, info


class FlightVectorEnv(VectorEnv):
    """``num_envs`` flights of a task stepped together in one call on Rust threads (the GIL
    released); autoreset ``NEXT_STEP`` (the step after an episode's end resets that flight)."""

    metadata = {"autoreset_mode": gymnasium.vector.AutoresetMode.NEXT_STEP}

    def __init__(self, num_envs: int, task: str = "Hover", parameter_set: Optional[str] = None,
                 parameters=None, true_state: bool = False, observation: str = "sensors",
                 threads: Optional[int] = None, **kwargs):
        if int(num_envs) < 1:
            raise ValueError(f"num_envs is {num_envs}: one or more")
        self.envs_ = [FlightEnv(task, parameter_set, parameters, true_state, observation)
                      for _ in range(int(num_envs))]
        first = self.envs_[0]
        self.num_envs = int(num_envs)
        self.single_observation_space = first.observation_space
        self.single_action_space = first.action_space
        self.observation_space = batch_space(first.observation_space, self.num_envs)
        self.action_space = batch_space(first.action_space, self.num_envs)
        self.batch = _native.FlightBatch([e.flight for e in self.envs_], threads)
        self._autoreset = np.zeros(self.num_envs, dtype=bool)
        # each episode's count of updates flown, start and target, kept here (taken from the
        # flight's environment at its reset, whose own are not kept up after), so that a step is
        # a few operations on arrays of every flight
        self._k = np.zeros(self.num_envs, dtype=np.intp)
        self._starts = np.zeros((self.num_envs, 3))
        self._targets = np.zeros((self.num_envs, 3))
        self._schedule = np.asarray(first._steps, dtype=np.intp)
        self._indices = np.arange(self.num_envs)
        self._distances = np.zeros(self.num_envs)
        # the mask of keys every flight has, shared by every info (read only)
        self._every = np.ones(self.num_envs, dtype=bool)
        self._every.flags.writeable = False
        # the time after an episode's k-th update, as the flight computes it (start + steps * h)
        self._clock = first.flight.time() + np.cumsum(self._schedule).astype(np.float64) * first.flight.step_size()

    def _reset(self, i: int, seed=None) -> np.ndarray:
        env = self.envs_[i]
        observation, info = env.reset(seed=seed)
        self._k[i], self._starts[i], self._targets[i] = env._k, env.start, env.target
        self._distances[i] = info["distance"]
        return observation

    def _info(self, time: np.ndarray, terminations=None) -> dict:
        """The single environment's info of every flight, as Gymnasium's vector environments give
        it: an array per key, and under "_key" which flights have it."""
        every = self._every
        info = {"time": time, "_time": every, "distance": self._distances.copy(), "_distance": every,
                "target": self._targets.copy(), "_target": every}
        if terminations is not None:
            info["termination"] = terminations
            info["_termination"] = np.array([t is not None for t in terminations])
        return info

    def _check_open(self):
        if self.closed:
            raise RuntimeError("the vector environment is closed: make a new one")

    def close_extras(self, **kwargs):
        self.batch = None  # its threads end with it

    def reset(self, *, seed=None, options=None):
        self._check_open()
        _check_options(options)
        seeds = [None] * self.num_envs if seed is None else (
            [seed + i for i in range(self.num_envs)] if isinstance(seed, int) else list(seed))
        if len(seeds) != self.num_envs:
            raise ValueError(f"{len(seeds)} seeds for {self.num_envs} flights: give one per flight, "
                             "an int (seed + i for flight i) or None")
        observations = [self._reset(i, s) for i, s in enumerate(seeds)]
        self._autoreset[:] = False
        return np.stack(observations), self._info(self._clock[self._k - 1])

    def step(self, actions):
        self._check_open()
        actions = _real(actions, "actions")
        if actions.shape != self.action_space.shape:
            raise ValueError(f"actions have shape {actions.shape}: give {self.action_space.shape} (one action of "
                             f"{len(ACTIONS)} numbers per flight) in [-1, 1]")
        observations = np.zeros(self.observation_space.shape)
        rewards = np.zeros(self.num_envs)
        terminated = np.zeros(self.num_envs, dtype=bool)
        truncated = np.zeros(self.num_envs, dtype=bool)
        # the flights whose episode ended the step before are reset instead of stepped (their
        # actions ignored); the others' rows taken by a slice where there are none such (most
        # steps). The actions are checked first: a refused step resets nothing.
        resetting = np.flatnonzero(self._autoreset)
        stepping = np.flatnonzero(~self._autoreset) if resetting.size else slice(None)
        # NaN and the infinities fail the comparison as well
        within = (np.abs(actions[stepping]) <= 1.0).all(axis=1)
        if not within.all():
            i = self._indices[stepping][np.argmin(within)]
            _check_action(self.single_action_space, actions[i], f"action {i}")
        for i in resetting:
            observations[i] = self._reset(i)
        indices = self._indices[stepping].tolist()
        ended = self._step(stepping, indices, actions[stepping], observations, rewards, terminated, truncated) \
            if len(indices) else []
        self._autoreset = terminated | truncated
        time = self._clock[self._k - 1]
        terminations = None
        if terminated.any():
            # the single environment's: the unit's reason, or the loss of control
            terminations = np.full(self.num_envs, None, dtype=object)
            for i, e in zip(indices, ended):
                if e is not None:
                    terminations[i], time[i] = e, e[1]
                elif terminated[i]:
                    terminations[i] = _lost_control(float(time[i]), self._distances[i])
        return observations, rewards, terminated, truncated, self._info(time, terminations)

    def _step(self, stepping, indices, actions, observations, rewards, terminated, truncated) -> list:
        """Steps the flights `indices` (their episodes running; their rows `stepping`) one wingbeat
        on the batch's threads; their rows of the step's arrays. Their terminations (None where
        running on)."""
        first = self.envs_[0]
        data, ended = self.batch.step(indices, first.flights.commands(actions).tobytes(),
                                      self._schedule[self._k[stepping]].tolist())
        values = np.frombuffer(data).reshape(len(indices), -1)
        observed, reward, d = first._observe_all(values, self._targets[stepping], self._starts[stepping])
        contact = np.array([e is not None for e in ended])
        observations[stepping] = observed
        self._distances[stepping] = d
        rewards[stepping] = np.where(contact, 0.0, reward)
        terminated[stepping] = contact | (d > first.flights.spec["lost"])
        self._k[stepping] += 1
        truncated[stepping] = ~terminated[stepping] & (self._k[stepping] >= len(first._steps))
        return ended


def _register():
    for task in TASKS:
        env_id = f"vifs/{task}-v0"
        if env_id in gymnasium.registry:
            continue
        gymnasium.register(
            id=env_id,
            entry_point=FlightEnv,
            vector_entry_point=FlightVectorEnv,
            kwargs={"task": task},
            max_episode_steps=None,
            disable_env_checker=False,
        )


_register()
