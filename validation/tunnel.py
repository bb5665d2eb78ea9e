"""The seed's Fig. 14 through the FMUs: flight down a striped tunnel, pushed off the midline by a
side gust, re-centring on the two eyes' motion detectors.

Reads the CSV of `vifs simulate target/ssp/tunnel.ssp` (or runs it), prints a one-screen summary
(the offset from the midline over time, the largest offset, the time to recover to within 10% of
the half-width) and writes tunnel.png (top view with the walls, and the offset over time).

    python validation/tunnel.py [--csv results.csv] [--out target/validation]
"""

import argparse
import os
import subprocess
import sys

import numpy as np
from fmpy.util import read_csv

HALF_WIDTH = 0.05  # m: tunnel.ssp's 0.1 m tunnel
GUST = (0.3, 0.5)  # s: tunnel.ssp's side gust


def summary(r):
    t, y = r["time"], r["body.position.y"]
    after = t >= GUST[0]
    worst = np.argmax(np.abs(y) * after)
    inside = np.abs(y) < 0.1 * HALF_WIDTH
    # recovered: from this sample on, within 10% of the half-width until the end (at the gust's
    # onset where the flight never left that band)
    outside_after = np.nonzero(~inside & (t >= GUST[0]))[0]
    if not len(outside_after):
        recovered = GUST[0]
    elif outside_after[-1] + 1 < len(t):
        recovered = t[outside_after[-1] + 1]
    else:
        recovered = None
    return t, y, worst, recovered


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--csv")
    parser.add_argument("--out", default=os.path.join(here, "..", "target", "validation"))
    args = parser.parse_args()
    os.makedirs(args.out, exist_ok=True)
    csv = args.csv or os.path.join(args.out, "tunnel.csv")
    if not args.csv:
        vifs = os.path.join(here, "..", "target", "release", "vifs")
        package = os.path.join(here, "..", "target", "ssp", "tunnel.ssp")
        if not (os.path.exists(vifs) and os.path.exists(package)):
            sys.exit("build and package first: cargo build --release -p vifs-cli && target/release/vifs package")
        subprocess.run([vifs, "simulate", package, "--output", csv], check=True, stdout=subprocess.DEVNULL)
    r = read_csv(csv)
    t, y, worst, recovered = summary(r)
    x, v = r["body.position.x"], r["body.velocity.x"]
    print(f"tunnel flight: {t[-1]:.2f} s, {x[-1]:.3f} m down a {2 * HALF_WIDTH * 1e3:.0f} mm wide tunnel at {v[t > 0.5].mean():.2f} m/s (side gust {GUST[0]}-{GUST[1]} s)")
    print("  time [s]  offset from the midline [mm]   (+ toward the left wall)")
    for k in np.searchsorted(t, np.arange(0.0, t[-1] + 1e-9, 0.1)):
        bar = int(round(y[k] / HALF_WIDTH * 20))
        print(f"  {t[k]:7.2f}  {y[k] * 1e3:+7.2f}  |{' ' * (20 + min(bar, 0))}{'#' * abs(bar)}{' ' * (20 - max(bar, 0))}|")
    print(f"  largest offset {y[worst] * 1e3:+.2f} mm at {t[worst]:.2f} s ({abs(y[worst]) / HALF_WIDTH:.0%} of the half-width)")
    if recovered is None:
        print("  did not recover to within 10% of the half-width")
    else:
        print(f"  back within 10% of the half-width ({0.1 * HALF_WIDTH * 1e3:.0f} mm) from {recovered:.2f} s: {recovered - GUST[0]:.2f} s after the gust began")

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(2, 1, figsize=(7, 6))
    ax[0].fill_between([x.min(), x.max()], HALF_WIDTH * 1e3, HALF_WIDTH * 1e3 + 5, color="0.6")
    ax[0].fill_between([x.min(), x.max()], -HALF_WIDTH * 1e3 - 5, -HALF_WIDTH * 1e3, color="0.6")
    ax[0].plot(x, y * 1e3)
    gust = (t >= GUST[0]) & (t < GUST[1])
    ax[0].plot(x[gust], y[gust] * 1e3, color="C3", lw=2, label="side gust")
    ax[0].axhline(0, color="0.8", ls=":")
    ax[0].set_xlabel("x along the tunnel [m]")
    ax[0].set_ylabel("y [mm]")
    ax[0].set_title("Tunnel centring on the eyes' EMD outputs: the seed's Fig. 14 analogue")
    ax[0].legend(fontsize=8)
    ax[1].plot(t, y * 1e3)
    ax[1].axhspan(-0.1 * HALF_WIDTH * 1e3, 0.1 * HALF_WIDTH * 1e3, color="C2", alpha=0.15, label="10% of the half-width")
    ax[1].axvspan(*GUST, color="C3", alpha=0.15, label="side gust")
    ax[1].set_xlabel("time [s]")
    ax[1].set_ylabel("offset from the midline [mm]")
    ax[1].legend(fontsize=8)
    fig.tight_layout()
    path = os.path.join(args.out, "tunnel.png")
    fig.savefig(path, dpi=120)
    print(f"  wrote {path}")


if __name__ == "__main__":
    main()
