"""Wingbeats per second of vifs/Hover-v0's vector environment (N flights stepped on Rust threads in
one call), the trim's action every wingbeat, autoreset included.

    python validation/gym_bench.py [--envs 8] [--seconds 10] [--parameter-set MFI]
    python validation/gym_bench.py --against <a build's vifs> <its target/ssp> [--pairs 4]

`--against` alternates each run of the vector environment with the stepping alone of that build
(`vifs sweep` of its hover.ssp on every core, as many 1 s MFI hovers as fill `--seconds`), and
prints their ratio: the machine is shared, so only figures measured side by side compare.
"""

import argparse
import pathlib
import resource
import subprocess
import tempfile
import time

import gymnasium
import numpy as np

import vifs.gym  # noqa: F401  (registers the environments)


def vector_env(envs, seconds):
    """(wingbeats a second, wingbeats a CPU second) of `envs` stepped for `seconds`."""
    envs.reset(seed=0)
    action = np.zeros(envs.action_space.shape)
    wingbeats, started, cpu = 0, time.perf_counter(), time.process_time()
    while time.perf_counter() - started < seconds:
        envs.step(action)
        wingbeats += envs.num_envs
    elapsed, cpu = time.perf_counter() - started, time.process_time() - cpu
    # the CPU time of every thread of the process: on a shared machine, the cost less the waits
    return wingbeats / elapsed, wingbeats / cpu


def children_cpu():
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def stepping_alone(vifs_command, ssp, flights, wingbeats_per_flight, folder):
    """(wingbeats a second, wingbeats a CPU second) of `flights` hovers swept by another build's
    `vifs` on every core."""
    table = pathlib.Path(folder) / "hover.csv"
    table.unlink(missing_ok=True)
    started, cpu = time.perf_counter(), children_cpu()
    subprocess.run([vifs_command, "sweep", str(pathlib.Path(ssp) / "hover.ssp"), "--stop-time", "1",
                    "--vary", "wind.gust.peak=0.2:0.4", "--samples", str(flights), "--output", str(table)],
                   check=True, stdout=subprocess.DEVNULL)
    wingbeats = flights * wingbeats_per_flight
    return wingbeats / (time.perf_counter() - started), wingbeats / (children_cpu() - cpu)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--envs", type=int, default=8)
    parser.add_argument("--seconds", type=float, default=10.0)
    parser.add_argument("--parameter-set", default="MFI")
    parser.add_argument("--against", nargs=2, metavar=("VIFS", "SSP_FOLDER"),
                        help="alternate with that build's stepping alone (its hover.ssp swept)")
    parser.add_argument("--pairs", type=int, default=1, help="runs (with --against: pairs of runs)")
    args = parser.parse_args()
    if args.against and args.parameter_set != "MFI":
        parser.error("--against sweeps the MFI's hover: leave --parameter-set at MFI")
    envs = gymnasium.make_vec("vifs/Hover-v0", num_envs=args.envs, vectorization_mode="vector_entry_point",
                              parameter_set=args.parameter_set)
    wingbeats_per_flight = round(envs.envs_[0].flights.frequency)  # 1 s of hover
    flights = None
    with tempfile.TemporaryDirectory() as folder:
        for _ in range(args.pairs):
            rate, per_cpu = vector_env(envs, args.seconds)
            line = (f"vifs/Hover-v0 ({args.parameter_set}), {args.envs} flights: {rate:,.0f} wingbeats/s "
                    f"({per_cpu:,.0f} per CPU second)")
            if args.against:
                # about as long as the vector environment's run
                flights = flights or max(2, round(rate * args.seconds / wingbeats_per_flight))
                alone, alone_per_cpu = stepping_alone(*args.against, flights, wingbeats_per_flight, folder)
                line += (f"; {args.against[0]}, stepping alone: {alone:,.0f} wingbeats/s ({alone_per_cpu:,.0f} per "
                         f"CPU second); ratio {rate / alone:.2f} ({per_cpu / alone_per_cpu:.2f} per CPU second)")
            print(line, flush=True)


if __name__ == "__main__":
    main()
