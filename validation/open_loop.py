"""Open-loop flight through the FMUs, chained by a small Gauss-Seidel master over fmpy's FMU2Slave:
WingActuator -> Aerodynamics -> BodyDynamics, and back (air and angular velocity).

Writes to target/validation/:
  tethered.png     lift and drag over wingbeats of a tethered insect (the seed's Fig. 7)
  free_flight.png  flight from rest: an oscillation at the wingbeat on top of a drift (Fig. 11)
  hover_trim.png   altitude over 20 wingbeats at the stroke amplitude whose mean lift is the weight

    python validation/open_loop.py [--fmus target/fmu] [--out target/validation]
"""

import math
import os

import numpy as np
from fmu import Unit, fmus_arguments

STEP = 1e-4
FREQUENCY = 150.0
WEIGHT = 1e-4 * 9.81
WING = [f"{side}.{n}" for side in ("left", "right") for n in ("stroke", "stroke_rate", "stroke_acceleration", "rotation", "rotation_rate", "rotation_acceleration")]
MOTION = ["air_velocity.x", "air_velocity.y", "air_velocity.z", "angular_velocity.x", "angular_velocity.y", "angular_velocity.z"]
WRENCH = ["force.x", "force.y", "force.z", "torque.x", "torque.y", "torque.z"]
RECORD = ["position.x", "position.z", "velocity.x", "velocity.z", "pitch"]


def run(fmus, steps, amplitude, tethered):
    wings = Unit(os.path.join(fmus, "WingActuator.fmu"), "wings")
    aero = Unit(os.path.join(fmus, "Aerodynamics.fmu"), "aero")
    body = Unit(os.path.join(fmus, "BodyDynamics.fmu"), "body")
    wings.slave.setReal(wings.refs(["cmd.left.stroke_amplitude", "cmd.right.stroke_amplitude"]), [amplitude, amplitude])
    body.slave.setBoolean(body.refs(["tethered"]), [tethered])
    for u in (wings, aero, body):
        u.slave.exitInitializationMode()
    rows = []
    for k in range(steps):
        t = k * STEP
        aero.slave.setReal(aero.refs(WING), wings.slave.getReal(wings.refs(WING)))
        aero.slave.setReal(aero.refs(MOTION), body.slave.getReal(body.refs(MOTION)))
        wrench = aero.slave.getReal(aero.refs(WRENCH))
        body.slave.setReal(body.refs(WRENCH), wrench)
        lift_drag = aero.slave.getReal(aero.refs(["left.lift", "left.drag"]))
        rows.append([t] + body.slave.getReal(body.refs(RECORD)) + wrench + lift_drag)
        for u in (wings, aero, body):
            u.slave.doStep(t, STEP)
    for u in (wings, aero, body):
        u.close()
    return np.array(rows)


def columns(r):
    return dict(t=r[:, 0], x=r[:, 1], z=r[:, 2], vx=r[:, 3], vz=r[:, 4], pitch=r[:, 5], fx=r[:, 6], fz=r[:, 8], lift=r[:, 12], drag=r[:, 13])


def main():
    args = fmus_arguments(__doc__, "BodyDynamics.fmu")
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    beat = int(round(1 / (FREQUENCY * STEP)))  # steps per wingbeat (67 at 150 Hz, 10 kHz)
    default = 2 * math.pi / 3

    # Tethered: Fig. 7
    c = columns(run(args.fmus, 3 * beat, default, True))
    print(f"tethered, stroke 120 deg: mean lift of both wings {c['fz'][beat:].mean() * 1e3:.3f} mN = {c['fz'][beat:].mean() / WEIGHT:.2f} x weight, mean thrust {c['fx'][beat:].mean() * 1e3:.4f} mN")
    fig, ax = plt.subplots(2, 1, figsize=(7, 5), sharex=True)
    ax[0].plot(c["t"] * FREQUENCY, c["lift"] * 1e3, label="left wing lift")
    ax[0].plot(c["t"] * FREQUENCY, c["fz"] * 1e3, label="total vertical force")
    ax[0].axhline(WEIGHT * 1e3, color="k", ls=":", label="weight (100 mg)")
    ax[1].plot(c["t"] * FREQUENCY, c["drag"] * 1e3, label="left wing drag")
    ax[1].plot(c["t"] * FREQUENCY, c["fx"] * 1e3, label="total thrust (force.x)")
    for a, label in zip(ax, ("lift [mN]", "drag [mN]")):
        a.set_ylabel(label)
        a.legend(fontsize=8)
    ax[1].set_xlabel("time [wingbeats]")
    ax[0].set_title("Tethered MFI, open loop (WingActuator -> Aerodynamics -> BodyDynamics)")
    fig.tight_layout()
    fig.savefig(os.path.join(args.out, "tethered.png"), dpi=120)

    # Free flight from rest: Fig. 11
    c = columns(run(args.fmus, 30 * beat, default, False))
    print(f"free flight, 30 wingbeats from rest: climbed {c['z'][-1] * 1e3:.2f} mm, moved {c['x'][-1] * 1e3:.2f} mm forward, pitch {math.degrees(c['pitch'][-1]):.1f} deg")
    fig, ax = plt.subplots(3, 1, figsize=(7, 7), sharex=True)
    ax[0].plot(c["t"] * 1e3, c["z"] * 1e3, label="z (up)")
    ax[0].plot(c["t"] * 1e3, c["x"] * 1e3, label="x (forward)")
    ax[0].set_ylabel("position [mm]")
    ax[1].plot(c["t"] * 1e3, c["vz"], label="v_z")
    ax[1].plot(c["t"] * 1e3, c["vx"], label="v_x")
    ax[1].set_ylabel("velocity [m/s]")
    ax[2].plot(c["t"] * 1e3, np.degrees(c["pitch"]))
    ax[2].set_ylabel("pitch [deg] (+ nose down)")
    ax[2].set_xlabel("time [ms]")
    for a in ax[:2]:
        a.legend(fontsize=8)
    ax[0].set_title("Free flight from rest, open loop: wingbeat oscillation on a drift")
    fig.tight_layout()
    fig.savefig(os.path.join(args.out, "free_flight.png"), dpi=120)

    # Hover trim: the stroke amplitude whose tethered mean lift is the weight (secant)
    def excess(a):
        return columns(run(args.fmus, 3 * beat, a, True))["fz"][beat:].mean() - WEIGHT

    a0, a1 = 1.5, 2.0
    f0, f1 = excess(a0), excess(a1)
    while abs(f1) > 1e-4 * WEIGHT:
        a0, a1, f0 = a1, a1 - f1 * (a1 - a0) / (f1 - f0), f1
        f1 = excess(a1)
    c = columns(run(args.fmus, 20 * beat, a1, False))
    print(f"hover trim: stroke amplitude {math.degrees(a1):.2f} deg; altitude change over 20 wingbeats {c['z'][-1] * 1e3:.3f} mm")
    fig, ax = plt.subplots(figsize=(7, 3.5))
    ax.plot(c["t"] * FREQUENCY, c["z"] * 1e3, label=f"trimmed, stroke {math.degrees(a1):.1f} deg")
    ax.plot(c["t"] * FREQUENCY, -0.5 * 9.81 * c["t"] ** 2 * 1e3, ":", label="free fall")
    ax.set_ylim(-5, 5)
    ax.set_xlabel("time [wingbeats]")
    ax.set_ylabel("altitude [mm]")
    ax.legend(fontsize=8)
    ax.set_title("Hover trim, open loop")
    fig.tight_layout()
    fig.savefig(os.path.join(args.out, "hover_trim.png"), dpi=120)
    print(f"wrote tethered.png, free_flight.png, hover_trim.png to {os.path.abspath(args.out)}")


if __name__ == "__main__":
    main()
