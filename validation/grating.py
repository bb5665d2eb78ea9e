"""The seed's Fig. 13 through the FMUs: a fixed insect watches a grating drift along the left wall.

Runs target/ssp/grating.ssp with the project's master for leftward and rightward drift and plots
the left eye's summed EMD response: positive for leftward motion, negative for rightward, with an
onset transient that rings at the stimulus temporal frequency. Writes target/validation/grating.png.

    python validation/grating.py [--vifs target/release/vifs] [--out target/validation]
"""

import argparse
import os
import subprocess
import sys

import numpy as np
from fmpy.util import read_csv

PERIOD = 0.02  # m, the OpticFlow default
SPEED = 0.16  # m/s: 8 Hz temporal frequency


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--vifs", default=os.path.join(here, "..", "target", "release", "vifs"))
    parser.add_argument("--out", default=os.path.join(here, "..", "target", "validation"))
    args = parser.parse_args()
    package = os.path.join(here, "..", "target", "ssp", "grating.ssp")
    if not (os.path.exists(args.vifs) and os.path.exists(package)):
        sys.exit("build and package first: cargo build --release -p vifs-cli && target/release/vifs package")
    os.makedirs(args.out, exist_ok=True)
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7, 4))
    for label, speed in (("leftward", -SPEED), ("rightward", SPEED)):
        csv = os.path.join(args.out, f"grating_{label}.csv")
        subprocess.run([args.vifs, "simulate", package, "--set", f"eyes.left_wall.drift_speed={speed}", "--output", csv], check=True, stdout=subprocess.DEVNULL)
        r = read_csv(csv)
        response = r["eyes.left_eye.response"]
        steady = response[r["time"] > 0.5].mean()
        print(f"{label} drift ({abs(speed) / PERIOD:g} Hz): steady left-eye response {steady:+.3f}, onset peak {response[np.argmax(np.abs(response))]:+.3f}")
        ax.plot(r["time"], response, label=f"{label} drift, {abs(speed) / PERIOD:g} Hz")
    ax.axhline(0, color="0.7", lw=0.8)
    ax.set_xlabel("time [s] (the grating starts drifting at 0)")
    ax.set_ylabel("left eye summed EMD response [L0^2]")
    ax.set_title("Drifting grating, fixed insect: the seed's Fig. 13 analogue")
    ax.legend(fontsize=8)
    fig.tight_layout()
    path = os.path.join(args.out, "grating.png")
    fig.savefig(path, dpi=120)
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
