"""Wingbeats per second of vifs/Hover-v0's vector environment (N flights stepped on Rust threads in
one call), the trim's action every wingbeat, autoreset included.

    python validation/gym_bench.py [--envs 8] [--seconds 10] [--parameter-set MFI]
"""

import argparse
import time

import gymnasium
import numpy as np

import vifs.gym  # noqa: F401  (registers the environments)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--envs", type=int, default=8)
    parser.add_argument("--seconds", type=float, default=10.0)
    parser.add_argument("--parameter-set", default="MFI")
    args = parser.parse_args()
    envs = gymnasium.make_vec("vifs/Hover-v0", num_envs=args.envs, vectorization_mode="vector_entry_point",
                              parameter_set=args.parameter_set)
    envs.reset(seed=0)
    action = np.zeros(envs.action_space.shape)
    wingbeats, started, cpu = 0, time.perf_counter(), time.process_time()
    while time.perf_counter() - started < args.seconds:
        envs.step(action)
        wingbeats += args.envs
    elapsed, cpu = time.perf_counter() - started, time.process_time() - cpu
    # the CPU time of every thread of the process: on a shared machine, the cost less the waits
    print(f"vifs/Hover-v0 ({args.parameter_set}), {args.envs} flights: {wingbeats / elapsed:,.0f} wingbeats/s "
          f"({wingbeats} wingbeats in {elapsed:.1f} s; {wingbeats / cpu:,.0f} per CPU second)")


if __name__ == "__main__":
    main()
