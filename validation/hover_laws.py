"""The two control laws of the FlightController through hover.ssp's side gust, for each parameter set.

Runs `vifs simulate target/ssp/hover.ssp` for MFI, Drosophila and RoboBee under `controller.law`
1 (PD) and 2 (LQR), sensor noise on, the 0.3 m/s side gust at 0.3-0.4 s; prints the largest
excursion from the start and the largest sideways distance from where the insect was at the
gust's onset, the PD's excursion over the LQR's (the MFI's is near 1: both laws sit near the
drift floor its sensors set in hover, docs/tutorial-lqr.md), and writes
hover_laws.png (sideways position and distance from the start over time). tests/closed_loop.rs
checks the same figures.

    python validation/hover_laws.py [--out target/validation]
"""

import os
import subprocess

import numpy as np
from fmpy.util import read_csv

import fmu

SETS = ("MFI", "Drosophila", "RoboBee")
LAWS = {1: "PD", 2: "LQR"}
GUST = (0.3, 0.4)  # s: hover.ssp's side gust


def run(vifs, package, out, parameter_set, law):
    csv = os.path.join(out, f"hover_{parameter_set}_law{law}.csv")
    subprocess.run(
        [vifs, "simulate", package, "--parameter-set", parameter_set, "--set", f"controller.law={law}",
         "--variables", "body.position.*", "--output", csv],
        check=True, stdout=subprocess.DEVNULL)
    return read_csv(csv)


def excursions(r):
    """The largest distance from the start along any axis, and the largest |y - y(onset)| after the onset."""
    t = r["time"]
    p = np.stack([r["body.position.x"], r["body.position.y"], r["body.position.z"]])
    onset = np.searchsorted(t, GUST[0] - 1e-9)
    return np.abs(p).max(), np.abs(p[1, onset:] - p[1, onset]).max()


def main():
    out, vifs, package = fmu.script(__doc__, "hover")

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(2, len(SETS), figsize=(12, 6), sharex=True)
    print("hover 1 s through the 0.3 m/s side gust, sensor noise on")
    print(f"  {'set':<11} {'law':<4} {'excursion [mm]':>15} {'sideways from the gust onset [mm]':>35}")
    for column, parameter_set in enumerate(SETS):
        largest = {}
        for law, name in LAWS.items():
            r = run(vifs, package, out, parameter_set, law)
            whole, gust = excursions(r)
            largest[name] = whole
            print(f"  {parameter_set:<11} {name:<4} {whole * 1e3:15.2f} {gust * 1e3:35.2f}")
            t = r["time"]
            distance = np.sqrt(r["body.position.x"] ** 2 + r["body.position.y"] ** 2 + r["body.position.z"] ** 2)
            label = f"{name}: {gust * 1e3:.2f} mm"
            axes[0, column].plot(t, r["body.position.y"] * 1e3, label=label)
            axes[1, column].plot(t, distance * 1e3, label=f"{name}: {distance.max() * 1e3:.2f} mm")
        ratio = largest["PD"] / largest["LQR"]
        print(f"  {parameter_set:<11} PD/LQR excursion {ratio:.1f}")
        axes[0, column].set_title(f"{parameter_set}: excursion PD/LQR {ratio:.1f}")
        for row in axes[:, column]:
            row.axvspan(*GUST, color="C3", alpha=0.12)
            row.legend(fontsize=8)
        axes[1, column].set_xlabel("time [s]")
    axes[0, 0].set_ylabel("y (along the gust) [mm]")
    axes[1, 0].set_ylabel("distance from the start [mm]")
    axes[0, 2].set_yscale("symlog", linthresh=1.0)
    axes[1, 2].set_yscale("symlog", linthresh=1.0)
    fig.suptitle("Hover through a 0.3 m/s side gust (shaded): PD loops against the LQR of the averaged model")
    fig.tight_layout()
    path = os.path.join(out, "hover_laws.png")
    fig.savefig(path, dpi=120)
    print(f"  wrote {path}")


if __name__ == "__main__":
    main()
