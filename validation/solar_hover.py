"""How long the MFI hovers on its own power (solar_hover.ssp), and what sheet would keep it aloft.

Runs `vifs simulate target/ssp/solar_hover.ssp` (closed-loop hover under the electromechanical
drive, the power supply's store feeding the drive's bus) for the MFI with solar sheets of several
areas at full light, and RoboBee with its own; prints how long each hovered (until the body
touched the ground 100 mm below, or the whole 20 s), the drive's mean draw while the store held
charge, and the sheet area at which the sheet alone covers that draw (eta^2 P_sheet = P_drive:
the converter's efficiency eta both ways); writes solar_hover.png (the store's charge and the
altitude over time).

    python validation/solar_hover.py [--out target/validation]
"""

import os
import subprocess
import sys

import numpy as np
from fmpy.util import read_csv

import fmu

EFFICIENCY = 0.8  # PowerSupply's converter.efficiency
POWER_DENSITY = 200.0  # W/m2 at full light: 20 mW/cm2 (sheet.irradiance x sheet.efficiency)
RUNS = [("MFI", a) for a in (0.4e-4, 0.6e-4, 0.8e-4, 1.0e-4)] + [("RoboBee", None)]


def run(vifs, package, out, parameter_set, area):
    csv = os.path.join(out, f"solar_hover_{parameter_set}_{area}.csv")
    command = [vifs, "simulate", package, "--parameter-set", parameter_set, "--variables", "power.*",
               "--variables", "body.position.z", "--output", csv]
    if area is not None:
        command += ["--set", f"power.sheet.area={area}"]
    # exit 3: the flight ended in a contact (the store ran down), which is an answer here
    done = subprocess.run(command, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    if done.returncode not in (0, 3):
        sys.exit(done.stderr)
    return read_csv(csv)


def main():
    out, vifs, package = fmu.script(__doc__, "solar_hover")

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (charge, altitude) = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    print(f"{'set':10} {'sheet':>9} {'hovered':>9} {'drive draws':>12} {'sheet to sustain':>17}")
    for parameter_set, area in RUNS:
        r = run(vifs, package, out, parameter_set, area)
        t = r["time"]
        sheet = r["power.sheet.power"][1:]
        held = r["power.store.state_of_charge"][1:] > 0.2
        # the drive's draw from the store's balance: P_drive = eta (eta P_sheet - P_charging)
        draw = EFFICIENCY * (EFFICIENCY * sheet - r["power.store.charging_power"][1:])[held].mean()
        area_now = sheet.max() / POWER_DENSITY
        sustain = draw / (EFFICIENCY**2 * POWER_DENSITY)
        ended = t[-1] < 20.0 - 1e-9
        hovered = f"{t[-1]:.2f} s" if ended else "20 s+"
        label = f"{parameter_set}, {area_now * 1e4:.2f} cm2"
        print(f"{parameter_set:10} {area_now * 1e4:6.2f} cm2 {hovered:>9} {draw * 1e3:9.2f} mW {sustain * 1e4:13.2f} cm2")
        charge.plot(t, r["power.store.state_of_charge"], label=label)
        altitude.plot(t, 1e3 * r["body.position.z"], label=label)
    charge.set_ylabel("store charge [1]")
    charge.set_title("Hover on the solar sheet at full light (20 mW/cm2) through a 10 mF store")
    charge.legend(loc="center left", bbox_to_anchor=(1.0, 0.5), fontsize=8)
    altitude.set_ylabel("altitude [mm]")
    altitude.set_xlabel("time [s]")
    altitude.set_ylim(-105, 10)
    altitude.axhline(-100, color="0.5", lw=0.8)
    altitude.text(0.2, -97, "ground", color="0.4", fontsize=8)
    fig.tight_layout()
    path = os.path.join(out, "solar_hover.png")
    fig.savefig(path, dpi=120)
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
