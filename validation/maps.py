"""Design maps from `vifs sweep`, each one command, timed:

    python validation/maps.py tunnel   # gust strength x centring gain -> peak offset, recovery time
    python validation/maps.py hover    # wing length x wingbeat frequency -> lift/weight, trim line

tunnel: the tunnel flight (tunnel.ssp) with the side gust's peak speed and the controller's
centring gain varied; the gain is set through controller.tunnel.width, the width the controller
assumes (its centring gain goes with 1/width; the eyes still see the 0.1 m tunnel).
hover: lift over weight of the tethered MFI (tethered.ssp, whole wingbeats) over wing length and
wingbeat frequency; the trim line is lift = weight, beside the quasi-steady law f^2 R^3 through the
MFI's own trim.

Writes <out>/<study>.png and the table <out>/<study>.csv/.parquet; prints the wall time of the
sweep on every core, and of the same sweep through vifs.sweep on a Dask LocalCluster when the vifs
wheel is installed (`--dask`).
"""

import argparse
import os
import subprocess
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.join(HERE, "..")

STUDIES = {
    "tunnel": dict(
        package="tunnel",
        vary={"wind.gust.peak": "0.25:1.25:5", "controller.tunnel.width": "0.05:0.2:4"},
        metrics=["tunnel"],
        x="controller.tunnel.width",
        y="wind.gust.peak",
        panels=[("peak_offset", 1e3, "peak offset [mm]"), ("recovery_time", 1.0, "recovery time [s]")],
        stop_time=None,
    ),
    "hover": dict(
        package="tethered",
        vary={"aero.wing.length": "0.008:0.014:7", "wings.cmd.frequency": "100:200:6"},
        metrics=["tethered"],
        x="aero.wing.length",
        y="wings.cmd.frequency",
        panels=[("lift_weight", 1.0, "lift / weight")],
        stop_time=0.04,
    ),
}


def sweep_cli(study, stem):
    vifs = os.path.join(ROOT, "target", "release", "vifs")
    package = os.path.join(ROOT, "target", "ssp", study["package"] + ".ssp")
    if not (os.path.exists(vifs) and os.path.exists(package)):
        sys.exit("build and package first: cargo build --release -p vifs-cli && target/release/vifs package")
    for ext in (".csv", ".parquet"):
        if os.path.exists(stem + ext):
            os.remove(stem + ext)  # a full run, to time it
    args = [vifs, "sweep", package, "--output", stem]
    for name, levels in study["vary"].items():
        args += ["--vary", f"{name}={levels}"]
    for m in study["metrics"]:
        args += ["--metric", m]
    if study["stop_time"]:
        args += ["--stop-time", str(study["stop_time"])]
    start = time.perf_counter()
    subprocess.run(args, check=True, stdout=subprocess.DEVNULL)
    return time.perf_counter() - start


def sweep_dask(study):
    """The same sweep through vifs.sweep on a LocalCluster as vifs.sweep makes one (threads in
    this process, one per core); returns the seconds to start the cluster, of the sweep, and the
    table."""
    import vifs
    from dask.distributed import Client, LocalCluster

    start = time.perf_counter()
    with LocalCluster(n_workers=1, threads_per_worker=os.cpu_count() or 1, processes=False) as cluster, \
            Client(cluster) as client:
        started = time.perf_counter()
        table = vifs.sweep(study["package"], vary=study["vary"], metrics=study["metrics"],
                           stop_time=study["stop_time"], client=client)
        return started - start, time.perf_counter() - started, table


def plot(study, table, path, name):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    xs, ys = np.unique(table[study["x"]]), np.unique(table[study["y"]])
    fig, axes = plt.subplots(1, len(study["panels"]), figsize=(5.5 * len(study["panels"]), 4.2), squeeze=False)
    for ax, (metric, scale, label) in zip(axes[0], study["panels"]):
        grid = table.pivot(index=study["y"], columns=study["x"], values=metric).reindex(index=ys, columns=xs)
        mesh = ax.pcolormesh(xs, ys, grid.to_numpy() * scale, shading="nearest", cmap="viridis")
        fig.colorbar(mesh, ax=ax, label=label)
        if metric == "lift_weight":
            ax.contour(xs, ys, grid.to_numpy(), levels=[1.0], colors="w", linewidths=2)
            # quasi-steady law through the measured trim at the MFI's 11 mm: f^2 R^3 = const
            column = grid[min(xs, key=lambda x: abs(x - 0.011))].to_numpy()
            f_trim = np.interp(1.0, column, ys) if column.min() < 1 < column.max() else None
            if f_trim:
                R = np.linspace(xs[0], xs[-1], 50)
                law = f_trim * (0.011 / R) ** 1.5
                keep = (law >= ys[0]) & (law <= ys[-1])
                ax.plot(R[keep], law[keep], "r--", label="f² R³ = trim")
                ax.legend(fontsize=8, loc="upper right")
            ax.set_title("lift = weight (white)")
        ax.set_xlabel(study["x"])
        ax.set_ylabel(study["y"])
    fig.suptitle(f"vifs sweep: {name} map ({len(table)} runs)")
    fig.tight_layout()
    fig.savefig(path, dpi=120)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("study", choices=sorted(STUDIES))
    parser.add_argument("--out", default=os.path.join(ROOT, "target", "validation"))
    parser.add_argument("--dask", action="store_true", help="time the same sweep through vifs.sweep on Dask")
    args = parser.parse_args()
    os.makedirs(args.out, exist_ok=True)
    study = STUDIES[args.study]
    stem = os.path.join(args.out, f"{args.study}_map")
    wall = sweep_cli(study, stem)
    import pandas as pd

    table = pd.read_parquet(stem + ".parquet")
    ok = (table["status"] == "ok").sum()
    print(f"{args.study} map: {len(table)} runs ({ok} ok) by `vifs sweep` on {os.cpu_count()} cores in {wall:.1f} s")
    if args.dask:
        cluster_wall, dask_wall, dask_table = sweep_dask(study)
        same = all(np.array_equal(dask_table[c].to_numpy(), table[c].to_numpy(), equal_nan=True)
                   for c in table.columns if c not in ("wall_time", "status", "error"))
        print(f"  through vifs.sweep on a Dask LocalCluster: {dask_wall:.1f} s (and {cluster_wall:.1f} s to start"
              f" the cluster), the same table: {same}")
    for metric, scale, label in study["panels"]:
        values = table[metric] * scale
        print(f"  {label}: {values.min():.3g} to {values.max():.3g}")
    plot(study, table, stem + ".png", args.study)
    print(f"  {stem}.png")


if __name__ == "__main__":
    main()
