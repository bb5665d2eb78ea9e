"""The headline figures the documentation quotes, recomputed from runs of the FMUs.

Writes docs/figures.json: one value per key, in the unit the key names. A page quotes a figure
by key, `<!--fig:tunnel.peak_offset_mm-->3.2 mm`, and tests/docs.rs fails when a quoted number
is not the table's value at the precision quoted. `--check` recomputes every figure and fails
when the table differs (after a change of the physics: run this script and see which quotes the
docs test then names).

    python validation/figures.py [--check]
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile

import numpy as np
from fmpy.util import read_csv

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.join(HERE, "..")
TABLE = os.path.join(ROOT, "docs", "figures.json")
VIFS = os.path.join(ROOT, "target", "release", "vifs")
SSP = os.path.join(ROOT, "target", "ssp")
RELATIVE = 1e-6  # the runs are deterministic; this only absorbs the last digits of the text


def simulate(system, folder, *arguments):
    csv = os.path.join(folder, f"{system}-{len(os.listdir(folder))}.csv")
    subprocess.run([VIFS, "simulate", os.path.join(SSP, f"{system}.ssp"), "--output", csv, *arguments],
                   check=True, stdout=subprocess.DEVNULL)
    return read_csv(csv)


def tunnel(folder):
    import tunnel

    r = simulate("tunnel", folder, "--variables", "body.position.*,body.velocity.*")
    t, y, worst, _ = tunnel.summary(r)
    return {
        "tunnel.peak_offset_mm": abs(y[worst]) * 1e3,
        "tunnel.peak_offset_half_width_pct": abs(y[worst]) / tunnel.HALF_WIDTH * 100,
        "tunnel.mean_speed_m_s": r["body.velocity.x"][t > 0.5].mean(),
        **tunnel_lqr(folder),
    }


def tunnel_lqr(folder):
    import tunnel

    r = simulate("tunnel", folder, "--set", "controller.law=2", "--variables", "body.position.*,body.velocity.*")
    t, y, worst, _ = tunnel.summary(r)
    return {
        "tunnel.LQR.peak_offset_mm": abs(y[worst]) * 1e3,
        "tunnel.LQR.mean_speed_m_s": r["body.velocity.x"][t > 0.5].mean(),
    }


def hover(folder):
    import hover_laws

    figures = {}
    for parameter_set in hover_laws.SETS:
        for law, name in hover_laws.LAWS.items():
            r = simulate("hover", folder, "--parameter-set", parameter_set, "--set", f"controller.law={law}",
                         "--variables", "body.position.*")
            whole, gust = hover_laws.excursions(r)
            key = f"hover.{parameter_set}.{name}"
            figures[f"{key}.excursion_mm"] = whole * 1e3
            figures[f"{key}.sideways_mm"] = gust * 1e3
    return figures


def coupling():
    import coupling_error

    comments, rows = coupling_error.table(None)
    # "# reference: displacement 1.616644e-2 m after 0.1 s; ..."
    displacement = float(comments[0].split("displacement ")[1].split()[0])
    figures = {"coupling.displacement_mm": displacement * 1e3}
    for r in rows[rows["method"] != "monolithic"]:
        key = f"coupling.{r['method']}.{r['step']:.0e}"
        figures[f"{key}.position_pct"] = r["position_error"] * 100
        figures[f"{key}.attitude_deg"] = r["attitude_error_deg"]
    return figures


def published():
    import published

    fmu = os.path.join(ROOT, "target", "fmu", "Aerodynamics.fmu")
    figures = {}
    for case in published.CASES:
        force, _ = published.simulate(fmu, case)
        simulated = published.value(case, force)
        figures[f"published.{case['name']}.simulated"] = simulated
        figures[f"published.{case['name']}.ratio"] = simulated / case["published"]
    return figures


def robofly():
    import robofly_wingbeat

    fmu = os.path.join(ROOT, "target", "fmu", "Aerodynamics.fmu")
    full, translational, _, mean_closed = robofly_wingbeat.wingbeat(fmu)
    return {
        "robofly.lift_mN": full[:, 1].mean() * 1e3,
        # both wings over the MFI's 100 mg weight
        "robofly.lift_weight": 2 * full[:, 1].mean() / (100e-6 * 9.81),
        "robofly.translational_lift_mN": translational[:, 1].mean() * 1e3,
        "robofly.closed_form_lift_mN": mean_closed * 1e3,
    }


def compute():
    sys.path.insert(0, HERE)
    with tempfile.TemporaryDirectory(prefix="vifs-figures-") as folder:
        figures = {**tunnel(folder), **hover(folder)}
    figures.update(coupling())
    figures.update(published())
    figures.update(robofly())
    return {key: float(f"{value:.6g}") for key, value in sorted(figures.items())}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true", help="recompute and compare with docs/figures.json")
    args = parser.parse_args()
    if not (os.path.exists(VIFS) and os.path.isdir(SSP) and os.path.isdir(os.path.join(ROOT, "target", "fmu"))):
        sys.exit("build and package first: cargo build --release -p vifs-cli && target/release/vifs package")
    figures = compute()
    if not args.check:
        with open(TABLE, "w") as f:
            json.dump(figures, f, indent=1)
            f.write("\n")
        print(f"wrote {TABLE}: {len(figures)} figures")
        return
    with open(TABLE) as f:
        table = json.load(f)
    differ = [f"{key}: the table says {table.get(key)}, the runs give {value}" for key, value in figures.items()
              if key not in table or not np.isclose(table[key], value, rtol=RELATIVE, atol=0)]
    differ += [f"{key}: in the table, not computed" for key in table if key not in figures]
    if differ:
        sys.exit("docs/figures.json is stale (run python validation/figures.py):\n" + "\n".join(differ))
    print(f"docs/figures.json: {len(figures)} figures as the runs give them")


if __name__ == "__main__":
    main()
