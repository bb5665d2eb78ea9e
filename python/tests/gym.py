"""vifs.gym of the installed wheel, as a Gymnasium user meets it: the three environments made by
id for a parameter set and checked by Gymnasium's own env_checker with every warning an error,
seeding that repeats an episode, the vector environment made through make_vec, and bad input
answered with an exception that names the fix. Run by tests/python.rs in a fresh venv."""

import warnings

import numpy as np

warnings.simplefilter("error")  # any warning of Gymnasium's checker (or ours) fails the test

import gymnasium  # noqa: E402
from gymnasium.utils.env_checker import check_env  # noqa: E402

import vifs.gym  # noqa: E402
from checks import raises  # noqa: E402


for task, parameter_set in (("Hover", "MFI"), ("Tunnel", "RoboBee"), ("Goal", "Drosophila")):
    env = gymnasium.make(f"vifs/{task}-v0", parameter_set=parameter_set)
    # the checker's own samples of the action space, the same at every run
    env.unwrapped.action_space.seed(0)
    check_env(env.unwrapped, skip_render_check=True)
    assert env.action_space.shape == (4,) and env.observation_space.dtype == np.float64

# the actions at their ends stay within what the drive accepts (Drosophila's trim of 2.33 rad
# would reach 3.38 rad on one wing, past the drive's pi)
goal = gymnasium.make("vifs/Goal-v0", parameter_set="Drosophila").unwrapped
corners = np.array([[a, d, o, s] for a in (-1, 1) for d in (-1, 1) for o in (-1, 1) for s in (-1, 1)])
commands = goal.flights.commands(corners)
low, high = np.array(goal.flight.command_ranges()).T
assert np.all(commands >= low) and np.all(commands <= high), commands
amplitudes = commands[:, goal.flights._columns["stroke_amplitude"]]
assert np.max(amplitudes) == np.pi, "an amplitude at its end is clipped to the drive's pi"
for action in corners:
    goal.reset(seed=1)
    goal.step(action)
# a row's commands are the same bits whatever the rows beside it (the vector env's and the
# single env's flights the same)
many = np.random.default_rng(4).uniform(-1, 1, (64, 4))
together = goal.flights.commands(many)
assert all(np.array_equal(together[k], goal.flights.commands(a)[0]) for k, a in enumerate(many))
# and they are the documented map's, rounded as written there
u = goal.flights.scale() * many
columns = goal.flights._columns
(left, right), (offset, _), (split, _) = (columns[w] for w in ("stroke_amplitude", "stroke_offset", "split_cycle"))
written = {left: (goal.flights.trim + u[:, 0]) + 0.5 * u[:, 1], right: (goal.flights.trim + u[:, 0]) - 0.5 * u[:, 1],
           offset: u[:, 2], split: u[:, 3]}
for column, values in written.items():
    assert np.array_equal(together[:, column], np.clip(values, low[column], high[column])), column

env = gymnasium.make("vifs/Hover-v0", parameter_set="RoboBee")
assert "sensors.gyro.x" in env.unwrapped.observation_names  # the default: the readings
names = gymnasium.make("vifs/Hover-v0", observation="policy").unwrapped.observation_names
OBSERVED = ["attitude.roll", "attitude.pitch", "attitude.yaw", "rate.x", "rate.y", "rate.z",
            "velocity.x", "velocity.y", "velocity.z", "position.x", "position.y", "position.z"]
assert names == [f"controller.policy.observation.{o}" for o in OBSERVED], names
readings = gymnasium.make("vifs/Hover-v0", observation="sensors").unwrapped.observation_names
assert "sensors.gyro.x" in readings and not any(n.startswith("body.") for n in readings), readings

# a linear policy flown in the environment is the FlightController's law 3 with its gains: the
# same observation at the same instant, the same commands, the same flight
hover = gymnasium.make("vifs/Hover-v0", observation="policy").unwrapped
scale = hover.flights.scale()
K = np.zeros((4, 12))
K[2, 1], K[2, 4], K[2, 6], K[2, 9] = 0.3, 0.01, 0.5, 5.0  # stroke offset on pitch, rate, v_x, x
K[1, 0], K[1, 3] = -0.3, -0.01  # differential amplitude on roll and roll rate
K[0, 8], K[0, 11] = -2.0, -20.0  # amplitude on v_z and z
gains = {f"controller.policy.gain.{c}.{o}": K[i, j]
         for i, c in enumerate(["amplitude", "differential_amplitude", "offset", "split_cycle"])
         for j, o in enumerate(OBSERVED)}
law3 = vifs.Flight("hover", parameters={"wind.gust.peak": 0.0, "controller.law": 3, **gains}, true_state=True)
o, info = hover.reset(seed=5)
law3.reset(seed=hover.noise_seed)
law3.step(steps=hover._steps[0])
observed = [law3.observation_names.index(n) for n in names]
position = [law3.observation_names.index(f"body.position.{a}") for a in "xyz"]
mine = [hover.flight.observation_names().index(f"body.position.{a}") for a in "xyz"]
apart, largest = 0.0, 0.0
for k in range(1, 60):
    assert np.allclose(o, law3.observation[observed], rtol=1e-9, atol=1e-12), (k, o, law3.observation[observed])
    action = (K @ o) / scale
    assert np.all(np.abs(action) < 1), action
    o, _, terminated, truncated, info = hover.step(action)
    law3.step(steps=hover._steps[k])
    ours = np.asarray(hover.flight.observation())[mine]
    apart = max(apart, np.linalg.norm(ours - law3.observation[position]))
    largest = max(largest, info["distance"])
    assert not terminated, info
assert apart < 1e-9 and 0 < largest, (apart, largest)


def episode(env, seed, action):
    observation, info = env.reset(seed=seed)
    rewards, observations = [], [observation]
    while True:
        observation, reward, terminated, truncated, info = env.step(action)
        rewards.append(reward)
        observations.append(observation)
        if terminated or truncated:
            return np.array(rewards), np.array(observations), terminated, truncated, info


# the same seed, the same noise: the same episode; another seed, another
a = episode(env, 7, np.zeros(4))
b = episode(env, 7, np.zeros(4))
c = episode(env, 8, np.zeros(4))
assert np.array_equal(a[1], b[1]) and not np.array_equal(a[1][:5], c[1][:5])
# the open-loop trim tips over: terminated (lost control or a contact) before the 1 s limit
assert a[2] and not a[3] and len(a[0]) < 150, (a[2], a[3], len(a[0]), a[4])
assert 0.0 < a[0].sum() < len(a[0]) and np.all((a[0] >= 0) & (a[0] <= 1))

# the true state instead of the sensors
truth = gymnasium.make("vifs/Hover-v0", true_state=True)
assert truth.unwrapped.observation_names == [f"body.{group}.{a}" for group, axes in (
    ("position", "xyz"), ("velocity", "xyz"), ("quaternion", "wxyz"), ("angular_velocity", "xyz")) for a in axes]
assert truth.unwrapped.observation_units == ["m"] * 3 + ["m/s"] * 3 + ["1"] * 4 + ["rad/s"] * 3
o, _ = truth.reset(seed=1)
assert abs(o[truth.unwrapped.observation_names.index("body.position.z")]) < 1e-3

# Goal: a target 50 mm from the start, drawn from the seed
goal = gymnasium.make("vifs/Goal-v0")
_, info = goal.reset(seed=3)
assert abs(np.linalg.norm(info["target"]) - 0.05) < 1e-12, info["target"]

# bad input: the message names the fix
env.reset(seed=1)
raises(ValueError, lambda: env.unwrapped.step(np.zeros(3)), "shape", "(4,)")
raises(ValueError, lambda: env.unwrapped.step(np.array([0, 0, 1.5, 0])), "outside [-1, 1]", "clip")
raises(ValueError, lambda: env.unwrapped.step(np.array([0, np.nan, 0, 0])), "not finite", "np.clip leaves NaN")
raises(ValueError, lambda: env.unwrapped.step(np.array([0, 0.5j, 0, 0])), "complex")
raises(ValueError, lambda: env.reset(options={"parameters": {"insect.wing.length": 0.01}}), "no options",
       "gymnasium.make(..., parameters=")
env.reset(seed=1, options={})
raises(KeyError, lambda: gymnasium.make("vifs/Hover-v0", parameters={"controller.no_such": 1.0}), "no_such")
raises(ValueError, lambda: gymnasium.make("vifs/Hover-v0", parameter_set="Bumblebee"), "Bumblebee", "MFI")
env.reset(seed=1)
while True:
    *_, terminated, truncated, _ = env.unwrapped.step(np.zeros(4))
    if terminated or truncated:
        break
raises(RuntimeError, lambda: env.unwrapped.step(np.zeros(4)), "reset()")

# the vector environment: N flights in one call, each the single environment's flight
vec = gymnasium.make_vec("vifs/Hover-v0", num_envs=3, vectorization_mode="vector_entry_point")
assert isinstance(vec, vifs.gym.FlightVectorEnv), type(vec)
observations, _ = vec.reset(seed=7)
assert observations.shape == (3, len(readings)), observations.shape
flown = [observations[0]]
for _ in range(5):
    observations, rewards, terminated, truncated, _ = vec.step(np.zeros((3, 4)))
    flown.append(observations[0])
mfi = gymnasium.make("vifs/Hover-v0")
whole = episode(mfi, 7, np.zeros(4))
assert np.array_equal(np.array(flown), whole[1][:6]), "the vector env's first flight is the single env's"
# a whole episode: the single env's rewards and its end at the same step, then the autoreset
# (the next seed of the flight's own generator, as the single env's reset() draws it)
# and its info: the single env's, as an array per key with its "_key" mask
_, info = vec.reset(seed=7)
_, alone = mfi.reset(seed=7)
assert all(np.array_equal(info[k][0], alone[k]) and info["_" + k].all() for k in alone), (info, alone)
rewards, ends = [], []
for _ in range(len(whole[0])):
    observations, r, terminated, truncated, info = vec.step(np.zeros((3, 4)))
    rewards.append(r[0])
    ends.append((bool(terminated[0]), bool(truncated[0])))
assert np.array_equal(rewards, whole[0]), "the vector env's rewards are the single env's"
assert ends[-1] == (whole[2], whole[3]) and not any(any(e) for e in ends[:-1]), ends
last = whole[4]
assert set(last) == {"time", "distance", "target", "termination"}, last
assert all(np.array_equal(info[k][0], last[k]) and info["_" + k][0] for k in ("time", "distance", "target"))
assert info["termination"][0] == last["termination"] and info["_termination"][0], (info, last)
observations, r, terminated, truncated, info = vec.step(np.zeros((3, 4)))
assert r[0] == 0.0 and not terminated[0] and not truncated[0], (r, terminated, truncated)
observation, alone = mfi.reset()
assert np.array_equal(observations[0], observation), "the autoreset starts the next episode"
assert all(np.array_equal(info[k][0], alone[k]) for k in alone), "with the reset's info"
# actions of every size: each flight of the vector env the single env's flight bit for bit
# (its commands computed with the others' rows, the single env's alone)
actions = np.random.default_rng(3).uniform(-0.5, 0.5, (8, 3, 4))
vec.reset(seed=7)
flown = np.array([vec.step(a)[0] for a in actions])
for i in range(3):
    mfi.reset(seed=7 + i)
    alone = np.array([mfi.step(a[i])[0] for a in actions])
    assert np.array_equal(flown[:, i], alone), f"flight {i} of the vector env is not the single env's"
raises(ValueError, lambda: vec.reset(seed=[1, 2]), "2 seeds for 3 flights")
raises(ValueError, lambda: vec.step(np.zeros((2, 4))), "shape", "(3, 4)")
raises(ValueError, lambda: vec.step(np.full((3, 4), 2.0)), "outside [-1, 1]")
raises(ValueError, lambda: vec.step(np.full((3, 4), np.nan)), "not finite")
raises(ValueError, lambda: vec.step(np.full((3, 4), 0.5j)), "complex")
raises(ValueError, lambda: vec.reset(options={"seed": 1}), "no options")
vec.close()
raises(RuntimeError, lambda: vec.step(np.zeros((3, 4))), "closed")
raises(RuntimeError, lambda: vec.reset(seed=1), "closed")
print("vifs.gym: ok")
