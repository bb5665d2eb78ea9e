"""Learns a hover: augmented random search (Mania, Guy & Recht 2018, "Simple random search of
static linear policies is competitive for reinforcement learning", NeurIPS; their ARS V1-t, the
observation seen on fixed scales) of a linear policy on the controller's observation (the
wingbeat's means of its estimate from the onboard sensors: attitude, rate, velocity, position
from the reference), in numpy alone (pandas reads the master's CSV), each episode flown by the
FlightController's linear-policy law (law 3) in the project's master, so the policy learned is
the one any FMI host flies.

    python validation/ars_hover.py [--out DIR] [--budget SECONDS] [--iterations N] [--parameter-set MFI]

The task is vifs/Hover-v0's: hold the start for 1 s from the sensors (with their noise, a new
seed every episode; no gust), rewarded each wingbeat with 1 / (1 + (d / 5 mm)^2), d the distance
from the start, the episode ended by a contact or by d > 50 mm. The policy is
`u = trim + diag(s) M [(o - mu) / sigma; b]`: M the learned matrix, from 0 (the open-loop trim;
its last column the bias,
b = BIAS), mu = 0 (the observation is 0 at rest at the reference), sigma the observation's
fixed scales (SCALE), s the action scale (vifs.gym's); as law 3's parameters
`K = diag(s) M[:, :12] diag(1/sigma)`, `offset = mu` and `bias = b diag(s) M[:, 12]`. Writes
<out>/ars_hover.png (the learning curve), <out>/ars_hover_policy.ssv (the controller's
parameters: law 3 and the policy) and prints the evaluation: the largest distance over 1 s for
ten new seeds.
"""

import argparse
import concurrent.futures
import math
import os
import subprocess
import sys
import tempfile
import time

import numpy as np
import pandas

HERE = os.path.dirname(os.path.abspath(__file__))

# the law's observation and commands (crates/physics/src/policy.rs)
OBSERVATIONS = ["attitude.roll", "attitude.pitch", "attitude.yaw", "rate.x", "rate.y", "rate.z",
                "velocity.x", "velocity.y", "velocity.z", "position.x", "position.y", "position.z"]
COMMANDS = ["amplitude", "differential_amplitude", "offset", "split_cycle"]
HOLD = 0.005  # [m] the reward's length scale
LOST = 0.05  # [m] farther than this from the start, the episode ends (loss of control)
# the bias column's share of the action scale: a fifth, so that the search explores the trim's
# correction (a stroke offset of a degree tilts the body in a tenth of a second) more finely
BIAS = 0.2
# the observation's scales, by which the search sees it: the deviations that a full-scale command
# (an action of 1) answers in proportion -- a radian of attitude, 20 rad/s of rate, 0.5 m/s, 50 mm
# -- so that a stabilising policy has entries of M of a few tenths, the size the search's
# perturbations (--noise, 0.1) explore (on the hover's own spread, a tenth of a radian of tilt, its
# entries were a twentieth and the search stalled)
SCALE = np.array([1.0, 1.0, 1.0, 20.0, 20.0, 20.0, 0.5, 0.5, 0.5, 0.05, 0.05, 0.05])


def action_scale(trim):
    """What an action of 1 adds to the trim (vifs.gym's scale, the kinematic wings' limits): 0.3 of
    the trim amplitude, as much differentially, 30 deg of stroke offset and 0.3 of split cycle."""
    return np.array([0.3 * trim, 0.3 * trim, math.asin(0.5), 0.3])


def parameters(K, offset, bias=None):
    """law 3's parameters of the controller, by name."""
    p = {"law": 3}
    for j, o in enumerate(OBSERVATIONS):
        p[f"policy.offset.{o}"] = float(offset[j])
        for i, c in enumerate(COMMANDS):
            p[f"policy.gain.{c}.{o}"] = float(K[i, j])
    for i, c in enumerate(COMMANDS):
        p[f"policy.bias.{c}"] = 0.0 if bias is None else float(bias[i])
    return p


def write_ssv(path, p, name):
    """The controller's parameters as an SSP parameter set (SSV)."""
    lines = ['<?xml version="1.0" encoding="UTF-8"?>',
             '<ssv:ParameterSet xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" '
             f'version="1.0" name="{name}">', "  <ssv:Parameters>"]
    for k, v in p.items():
        value = f'<ssv:Integer value="{v}"/>' if isinstance(v, int) else f'<ssv:Real value="{v!r}"/>'
        lines.append(f'    <ssv:Parameter name="{k}">{value}</ssv:Parameter>')
    lines += ["  </ssv:Parameters>", "</ssv:ParameterSet>", ""]
    with open(path, "w") as f:
        f.write("\n".join(lines))


class Hover:
    """Episodes of the hover system flown by law 3 in the project's master (`vifs simulate`)."""

    def __init__(self, vifs, package, parameter_set, work):
        self.vifs, self.package, self.parameter_set, self.work = vifs, package, parameter_set, work
        self.count = 0
        first = self.episode(np.zeros((4, 12)), np.zeros(12), seed=1, stop_time=0.01)
        self.trim = first["trim"]

    def episode(self, K, offset, seed, bias=None, stop_time=1.0, every_step=False):
        """One flight: its return (a reward a wingbeat), the largest distance from the start (over
        the rows: one a wingbeat, or every step)."""
        self.count += 1
        csv = os.path.join(self.work, f"episode-{seed}-{self.count}-{os.getpid()}.csv")
        # a row every 67 base steps (the MFI's wingbeat is 66.7): one a wingbeat, near enough
        command = [self.vifs, "simulate", self.package, "--parameter-set", self.parameter_set,
                   "--stop-time", str(stop_time), "--set", "wind.gust.peak=0", "--set", f"sensors.seed={seed}",
                   "--output", csv, "--output-interval", "1" if every_step else "67",
                   "--variables", "body.position.*,controller.cmd.left.stroke_amplitude,controller.cmd.frequency"]
        for k, v in parameters(K, offset, bias).items():
            command += ["--set", f"controller.{k}={v}"]
        out = subprocess.run(command, capture_output=True, text=True)
        if out.returncode not in (0, 3):  # 3: a contact ended the flight, the rows up to it written
            raise RuntimeError(out.stderr)
        data = pandas.read_csv(csv, engine="c")
        os.remove(csv)
        t = data["time"].to_numpy()
        d = np.sqrt(sum(data[f"body.position.{a}"].to_numpy() ** 2 for a in "xyz"))
        lost = np.nonzero(d > LOST)[0]
        n = lost[0] if len(lost) else len(d)
        wingbeats = d[1:n:67] if every_step else d[1:n]
        reward = 1.0 / (1.0 + (wingbeats / HOLD) ** 2)
        held = n == len(d) and out.returncode == 0 and t[-1] >= stop_time - 0.01
        return {"return": float(reward.sum()), "max_distance": float(d[:n].max()) if held else math.inf,
                "reached": float(t[n - 1]), "held": held,
                "trim": float(data["controller.cmd.left.stroke_amplitude"][0])}


def law(M, scale, offset, spread):
    """K, offset and bias of law 3 for the policy M (its last column on a constant 1: the bias)."""
    K = scale[:, None] * M[:, :-1] / spread[None, :]
    return K, offset, BIAS * scale * M[:, -1]


def train(hover, iterations, directions=8, top=4, step_size=0.05, noise=0.1, seed=0, jobs=2,
          stop_time=1.0, budget=math.inf, log=print):
    """ARS V1-t from M = 0 (the open-loop trim): per iteration `directions` perturbations of M,
    each flown +/- (a fresh sensor seed per pair), M moved along the `top` best by their return
    differences over the returns' spread; stops after `iterations` or `budget` seconds."""
    rng = np.random.default_rng(seed)
    scale = action_scale(hover.trim)
    M = np.zeros((4, 13))
    offset, spread = np.zeros(12), SCALE
    curve = []
    started = time.perf_counter()
    pool = concurrent.futures.ThreadPoolExecutor(jobs)
    for it in range(iterations):
        if time.perf_counter() - started > budget:
            break
        deltas = rng.standard_normal((directions, 4, 13))
        seeds = rng.integers(1, 2**31 - 1, size=directions)
        jobs_ = []
        for k in range(directions):
            for sign in (1, -1):
                K, _, bias = law(M + sign * noise * deltas[k], scale, offset, spread)
                jobs_.append(pool.submit(hover.episode, K, offset, int(seeds[k]), bias, stop_time))
        results = [j.result() for j in jobs_]
        returns = np.array([r["return"] for r in results]).reshape(directions, 2)
        best = np.argsort(-returns.max(axis=1))[:top]
        sigma_r = returns[best].std() or 1.0
        M = M + step_size / (top * sigma_r) * np.einsum("k,kij->ij", returns[best, 0] - returns[best, 1], deltas[best])
        curve.append(float(returns.mean()))
        log(f"iteration {it + 1:3d} ({time.perf_counter() - started:4.0f} s): mean return {curve[-1]:7.2f} "
            f"(best {returns.max():6.2f} of {round(150 * stop_time)})")
    return (*law(M, scale, offset, spread), curve)


def evaluate(hover, K, offset, bias, seeds):
    """1 s flights, every step recorded."""
    return [hover.episode(K, offset, seed=int(s), bias=bias, every_step=True) for s in seeds]


def tools():
    """The `vifs` command and the hover package: the build tree's (`target/`), else the installed
    wheel's."""
    vifs = os.path.join(HERE, "..", "target", "release", "vifs")
    package = os.path.join(HERE, "..", "target", "ssp", "hover.ssp")
    if os.path.exists(vifs) and os.path.exists(package):
        return vifs, package
    try:
        import vifs as wheel
    except ImportError:
        sys.exit("build and package first (cargo build --release -p vifs-cli && target/release/vifs package), "
                 "or install the vifs wheel")
    return os.path.join(os.path.dirname(wheel.__file__), "bin", "vifs"), wheel.ssp_path("hover")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default=os.path.join(HERE, "..", "target", "validation"))
    parser.add_argument("--iterations", type=int, default=200)
    parser.add_argument("--budget", type=float, default=480.0, help="training time at most [s]")
    parser.add_argument("--episode", type=float, default=1.0, help="training episodes' length [s]")
    parser.add_argument("--parameter-set", default="MFI")
    parser.add_argument("--step-size", type=float, default=0.05)
    parser.add_argument("--noise", type=float, default=0.1)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    # the figure's library before the training, not after it
    try:
        import matplotlib
    except ImportError:
        sys.exit("the learning curve needs matplotlib: pip install matplotlib")
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    os.makedirs(args.out, exist_ok=True)
    vifs, package = tools()
    started = time.perf_counter()
    with tempfile.TemporaryDirectory() as work:
        hover = Hover(vifs, package, args.parameter_set, work)
        K, offset, bias, curve = train(hover, args.iterations, step_size=args.step_size, noise=args.noise,
                                       seed=args.seed, stop_time=args.episode, budget=args.budget)
        trained = time.perf_counter() - started
        flights = evaluate(hover, K, offset, bias, seeds=range(1001, 1011))
    write_ssv(os.path.join(args.out, "ars_hover_policy.ssv"), parameters(K, offset, bias), f"ARS hover ({args.parameter_set})")
    fig, ax = plt.subplots(figsize=(6, 3.5))
    ax.plot(np.arange(1, len(curve) + 1), curve)
    ax.axhline(150 * args.episode * 0.5, color="gray", ls="--", label="every wingbeat at 5 mm")
    ax.set_xlabel("ARS iteration")
    ax.set_ylabel(f"mean return (of {round(150 * args.episode)})")
    ax.set_title(f"ARS on the {args.parameter_set} hover, linear policy on the estimate")
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(args.out, "ars_hover.png"), dpi=120)
    worst = max(f["max_distance"] for f in flights)
    held = all(f["held"] for f in flights)
    print(f"trained in {trained:.0f} s ({len(curve)} iterations, {hover.count} flights)")
    print(f"evaluation, 10 new sensor seeds: largest distance over 1 s {1000 * worst:.2f} mm, "
          f"every flight to 1 s: {held}")


if __name__ == "__main__":
    main()
