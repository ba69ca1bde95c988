#!/usr/bin/python3
"""A small study with the Python module: the deck's peak displacement against the abutment
stiffness, for model 1 (gap-spring) and model 2 (classical impact), on the example bridge,
with the exact integrator (the default: its answers do not depend on the step).

    cmake --build build                     # builds build/python/bridgepound*.so
    PYTHONPATH=build/python /usr/bin/python3 examples/python_study.py [--out DIR] [--points N]

Writes python_study.csv and, when matplotlib is there, python_study.png into DIR (default:
the current folder). matplotlib on Debian: sudo apt-get install python3-matplotlib.
Use Debian's /usr/bin/python3: the module is built for it (and NumPy from python3-numpy).
"""

import argparse
import os
import sys

try:
    import numpy as np
    import bridgepound as bp
except ImportError as e:
    sys.exit(f"python_study.py: {e}\n  build the module (cmake --build build), run with "
             "PYTHONPATH=build/python and Debian's /usr/bin/python3 (python3-numpy installed)")

HERE = os.path.dirname(os.path.abspath(__file__))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--bridge", default=os.path.join(HERE, "two-span-overcrossing.toml"),
                    help="bridge file (default: the example bridge)")
    ap.add_argument("--out", default=".", help="folder for python_study.csv and .png")
    ap.add_argument("--points", type=int, default=13, help="abutment stiffnesses, log-spaced")
    ap.add_argument("--kmin", type=float, default=1e7, help="lowest abutment stiffness, N/m")
    ap.add_argument("--kmax", type=float, default=1e10, help="highest abutment stiffness, N/m")
    ap.add_argument("--no-plot", action="store_true", help="write the table only")
    args = ap.parse_args()

    stiffness = np.geomspace(args.kmin, args.kmax, args.points)
    try:
        base = bp.load_bridge(args.bridge)
        peaks = {1: [], 2: []}
        integrator = None
        for k in stiffness:
            # Any bridge-file key can be varied as the command line's --set does it.
            bridge = bp.load_bridge(args.bridge, set=[f"abutments.stiffness={float(k)!r}"])
            for model in (1, 2):
                r = bp.run(bridge, model, history=False)
                peaks[model].append(r["summary"]["deck"]["peak_abs_displacement_m"])
                integrator = r["summary"]["integrator"]
        # With no abutments at all (gaps never close): the deck on its pier alone.
        free = bp.run(bp.load_bridge(args.bridge, set=["abutments.gap=100"]), 1, history=False)
        free_peak = free["summary"]["deck"]["peak_abs_displacement_m"]
    except bp.InputError as e:
        sys.exit(f"python_study.py: error: {e}")

    gap = base.to_dict()["right"]["gap_m"]
    os.makedirs(args.out, exist_ok=True)
    csv_path = os.path.join(args.out, "python_study.csv")
    with open(csv_path, "w") as f:
        f.write("abutment_stiffness_N_m,model1_peak_m,model2_peak_m\n")
        for k, p1, p2 in zip(stiffness, peaks[1], peaks[2]):
            f.write(f"{float(k)!r},{p1!r},{p2!r}\n")
    print(f"integrator: {integrator['name']} at dt = {integrator['dt_s']} s")
    print(f"{'k_abutment N/m':>14}  {'model 1 peak m':>14}  {'model 2 peak m':>14}")
    for k, p1, p2 in zip(stiffness, peaks[1], peaks[2]):
        print(f"{k:14.4g}  {p1:14.5f}  {p2:14.5f}")
    print(f"deck on its pier alone: {free_peak:.5f} m; gap {gap:.4f} m")
    print(f"table: {csv_path}")

    if args.no_plot:
        return
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib not found: no plot (Debian: sudo apt-get install python3-matplotlib)")
        return
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    ax.semilogx(stiffness, 1e3 * np.array(peaks[1]), "o-", label="model 1, gap spring")
    ax.semilogx(stiffness, 1e3 * np.array(peaks[2]), "s-", label="model 2, classical impact")
    ax.axhline(1e3 * free_peak, color="grey", ls="--", lw=1, label="no abutments")
    ax.axhline(1e3 * gap, color="grey", ls=":", lw=1, label="gap")
    ax.set_xlabel("abutment stiffness (N/m)")
    ax.set_ylabel("peak deck displacement (mm)")
    ax.set_title(base.title or os.path.basename(args.bridge), fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    png_path = os.path.join(args.out, "python_study.png")
    fig.savefig(png_path, dpi=120)
    print(f"plot: {png_path}")


if __name__ == "__main__":
    main()
