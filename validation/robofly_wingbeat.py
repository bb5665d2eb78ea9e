"""RoboFly-like wingbeat through the Aerodynamics FMU (the seed's Fig. 7 analogue).

Drives the packaged FMU with fmpy's FMU2Slave: a sinusoidal stroke and a rotation that flips
smoothly at stroke reversal (45 deg angle of attack at mid-stroke), for the unit's default MFI wing.
Plots one wing's lift and drag over the wingbeat beside the quasi-steady closed form 1/2 rho
C(alpha) S R^2 r2^2 phi_dot^2 at constant alpha (docs/physics.md, Aerodynamics), and prints the
means.

    python validation/robofly_wingbeat.py [--fmu target/fmu/Aerodynamics.fmu] [--out target/validation]
"""

import math
import os

import numpy as np
from fmu import Unit, aerodynamics_arguments

FREQUENCY = 150.0  # Hz, the MFI's wingbeat (Deng et al. 2006)
AMPLITUDE = math.radians(120.0)  # stroke, peak to peak
ALPHA = math.radians(45.0)  # angle of attack at mid-stroke
SHARPNESS = 3.0  # tanh shaping: the rotation takes about a fifth of the cycle
STEPS = 400  # per wingbeat


def kinematics(t, frequency=FREQUENCY, amplitude=AMPLITUDE, alpha=ALPHA):
    """phi = Phi/2 cos(wt); psi = pi/2 + (pi/2 - alpha) tanh(C sin wt) / tanh(C), with rates."""
    w = 2 * math.pi * frequency
    s, c = math.sin(w * t), math.cos(w * t)
    phi = 0.5 * amplitude * np.array([c, -w * s, -w * w * c])
    u, du, ddu = SHARPNESS * s, SHARPNESS * w * c, -SHARPNESS * w * w * s
    g, sech2 = math.tanh(u), 1 - math.tanh(u) ** 2
    k = (math.pi / 2 - alpha) / math.tanh(SHARPNESS)
    psi = np.array([math.pi / 2 + k * g, k * sech2 * du, k * sech2 * (ddu - 2 * g * du * du)])
    return np.concatenate([phi, psi])


WING = ["stroke", "stroke_rate", "stroke_acceleration", "rotation", "rotation_rate", "rotation_acceleration"]


def run(fmu, parameters):
    unit = Unit(fmu, "robofly")
    unit.set(parameters)
    unit.slave.exitInitializationMode()
    slave, vr, start = unit.slave, unit.vr, unit.start
    inputs = [vr[f"{side}.{n}"] for side in ("left", "right") for n in WING]
    outputs = [vr[n] for n in ("left.lift", "left.drag", "left.angle_of_attack")]
    h = 1.0 / (FREQUENCY * STEPS)
    rows = []
    for k in range(STEPS):
        t = (k + 0.5) * h  # sample at mid-step so the mean is a midpoint rule
        wing = kinematics(t)
        slave.setReal(inputs, list(wing) + list(wing))
        rows.append([t] + slave.getReal(outputs) + [wing[1]])
        slave.doStep(k * h, h)
    unit.close()
    return np.array(rows), {name: start[name] for name in ("air_density", "wing.length", "wing.mean_chord", "wing.r2")}


def dickinson(alpha):
    a = math.degrees(alpha)
    return 0.225 + 1.58 * math.sin(math.radians(2.13 * a - 7.20)), 1.92 - 1.55 * math.cos(math.radians(2.04 * a - 9.82))


def wingbeat(fmu):
    """The wingbeat of the full model and of the translational force alone, the closed form along
    it, and the closed form's mean lift."""
    full, p = run(fmu, {})
    translational, _ = run(fmu, {"rotational_force": False, "added_mass": False})
    c_l, c_d = dickinson(ALPHA)
    area_moment = p["wing.length"] * p["wing.mean_chord"] * p["wing.length"] ** 2 * p["wing.r2"] ** 2
    q = 0.5 * p["air_density"] * area_moment * full[:, 4] ** 2
    closed = np.stack([c_l * q, c_d * q], axis=1)
    mean_closed = 0.5 * p["air_density"] * c_l * area_moment * (math.pi * FREQUENCY * AMPLITUDE) ** 2 / 2
    return full, translational, closed, mean_closed


def main():
    args = aerodynamics_arguments(__doc__)

    full, translational, closed, mean_closed = wingbeat(args.fmu)

    weight = 100e-6 * 9.81
    print(f"one wing, {FREQUENCY:g} Hz, stroke {math.degrees(AMPLITUDE):g} deg, alpha {math.degrees(ALPHA):g} deg at mid-stroke")
    print(f"  mean lift, full model        {full[:, 1].mean() * 1e3:8.4f} mN   (both wings / 100 mg weight: {2 * full[:, 1].mean() / weight:.2f})")
    print(f"  mean lift, translational     {translational[:, 1].mean() * 1e3:8.4f} mN")
    print(f"  mean lift, closed form       {mean_closed * 1e3:8.4f} mN   (constant alpha = 45 deg)")
    print(f"  mean drag, full model        {full[:, 2].mean() * 1e3:8.4f} mN")
    print(f"  mean drag, closed form       {closed[:, 1].mean() * 1e3:8.4f} mN")

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    phase = full[:, 0] * FREQUENCY
    fig, axes = plt.subplots(3, 1, figsize=(7, 8), sharex=True)
    for ax, column, label, closed_column in ((axes[0], 1, "lift", 0), (axes[1], 2, "drag", 1)):
        ax.plot(phase, full[:, column] * 1e3, label="FMU: translational + rotational + added mass")
        ax.plot(phase, translational[:, column] * 1e3, "--", label="FMU: translational only")
        ax.plot(phase, closed[:, closed_column] * 1e3, ":", color="k", label="closed form, alpha = 45 deg")
        ax.set_ylabel(f"{label} [mN]")
        ax.axvline(0.5, color="0.8", lw=0.8)
        ax.legend(fontsize=8, loc="upper right")
    axes[0].set_title("Left wing over one wingbeat (MFI, 150 Hz): the seed's Fig. 7 analogue")
    axes[2].plot(phase, np.degrees(full[:, 3]))
    axes[2].set_ylabel("angle of attack at R r2 [deg]")
    axes[2].set_xlabel("wingbeat phase [1] (stroke reversal at 0.5)")
    fig.tight_layout()
    path = os.path.join(args.out, "robofly_wingbeat.png")
    fig.savefig(path, dpi=120)
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
