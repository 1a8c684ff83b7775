#!/usr/bin/env python3
"""Sweep the Hugoniot slope S1 and the Johnson-Cook yield stress Ajc of the seed copper in uniaxial strain
and plot the family of stress-strain curves (longitudinal stress -sxx against the compression 1 - F11).

    PYTHONPATH=build/python /usr/bin/python3 examples/sweep_s1_ajc.py -o sweep_s1_ajc.png

Runs headless (matplotlib's Agg backend); --check exits 1 unless the PNG was written.
"""
import argparse
import os
import pathlib
import sys

import matplotlib
matplotlib.use("Agg")  # headless: no display needed
import matplotlib.pyplot as plt
import numpy as np

import mgdriver

HERE = pathlib.Path(__file__).resolve().parent


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--path", default=str(HERE.parent / "paths" / "copper_uniaxial_strain_1e3.path"))
    ap.add_argument("-o", "--output", default="sweep_s1_ajc.png")
    ap.add_argument("--s1", default="1.3:1.7:5", help="S1 values, START:STOP:COUNT")
    ap.add_argument("--ajc", default="60:120:3", help="Ajc values (MPa), START:STOP:COUNT")
    ap.add_argument("--check", action="store_true", help="exit 1 unless the PNG is written")
    a = ap.parse_args()

    if os.path.exists(a.output):
        os.remove(a.output)  # --check must see this run's figure
    s = mgdriver.sweep(a.path, {"S1": a.s1, "Ajc": a.ajc}, keep_runs=True)
    if s.failed:
        print("failed members:", s.columns["reason"][~s.ok], file=sys.stderr)
        return 1
    s1_values = np.unique(s.values[:, 0])
    ajc_values = np.unique(s.values[:, 1])
    colors = plt.cm.viridis(np.linspace(0, 0.9, len(s1_values)))
    styles = ["-", "--", ":", "-."]

    fig, (ax, bx) = plt.subplots(1, 2, figsize=(11, 4.8))
    for (s1, ajc), run in zip(s.values, s.runs):
        i, j = np.searchsorted(s1_values, s1), np.searchsorted(ajc_values, ajc)
        style = dict(color=colors[i], ls=styles[j % len(styles)], lw=1.2)
        eta = 1.0 - run["F11"]
        ax.plot(eta, -run["sxx_MPa"] / 1e3, label="S1 = %.2f" % s1 if j == 0 else None, **style)
        bx.plot(eta, run["seq_MPa"], **style)
    for j, ajc in enumerate(ajc_values):
        ax.plot([], [], color="gray", ls=styles[j % len(styles)], label="Ajc = %g MPa" % ajc)
    ax.set_xlabel("compression 1 - F11")
    ax.set_ylabel("longitudinal stress -sxx (GPa)")
    ax.set_title("pressure and strength: S1 fans out")
    ax.legend(fontsize=8, ncol=2)
    bx.set_xlabel("compression 1 - F11")
    bx.set_ylabel("von Mises stress seq (MPa)")
    bx.set_title("flow stress: Ajc shifts it, S1 hardly")
    for a_ in (ax, bx):
        a_.grid(alpha=0.3)
    fig.suptitle("Seed copper, uniaxial strain at 1e3 /s: %d members (S1 x Ajc)" % len(s))
    fig.tight_layout()
    fig.savefig(a.output, dpi=120)
    print("wrote %s (%d members, peak -sxx %.3g..%.3g GPa)"
          % (a.output, len(s), s.columns["peak_abs_sxx_MPa"].min() / 1e3, s.columns["peak_abs_sxx_MPa"].max() / 1e3))
    if a.check and not (os.path.isfile(a.output) and os.path.getsize(a.output) > 10000):
        print("no PNG written", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
