#!/usr/bin/env python3
"""The surface of shock runs: Delta z against time (the paper's figure of
height against time, mean over the measurement region) and the at-rest
Delta z along the channel, one line per run directory.

usage: scripts/metre/plot_dilation.py OUT.png RUN_DIR[=LABEL] [RUN_DIR[=LABEL] ...]

Each RUN_DIR is a shock (or analyze) output folder holding height_vs_time.csv
and dilation.csv (docs/sensors.md).
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def columns(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        sys.exit(f"plot_dilation: {path} has no rows")
    return {k: [float(r[k]) for r in rows] for k in rows[0]}


def main(argv):
    if len(argv) < 3:
        sys.exit(__doc__)
    out, runs = argv[1], argv[2:]
    fig, (a, b) = plt.subplots(2, 1, figsize=(8, 7))
    # the columns at the piston are thrown out of the bed (tens of cm); the
    # lower panel's scale is that of the rest of the channel
    top = 0.0
    for run in runs:
        folder, _, label = run.partition("=")
        label = label or folder.rstrip("/").split("/")[-1]
        h = columns(f"{folder}/height_vs_time.csv")
        a.plot(h["t_s"], [1e3 * v for v in h["dz_mean_m"]], label=label)
        d = columns(f"{folder}/dilation.csv")
        b.plot(d["y_m"], [1e3 * v for v in d["dz_m"]], label=label)
        top = max([top] + [1e3 * abs(v) for y, v in zip(d["y_m"], d["dz_m"]) if y > 0.05])
    a.set_xlabel("t [s]")
    a.set_ylabel("mean Delta z over the region [mm]")
    a.set_title("surface height against time (the same top particles per column)")
    a.axhline(0, color="0.6", lw=0.5)
    a.legend()
    b.set_xlabel("y [m]")
    b.set_ylabel("at-rest Delta z [mm]")
    b.set_title("at-rest Delta z along the channel (mean over the last 0.2 s)")
    b.axhline(0, color="0.6", lw=0.5)
    if top > 0:
        b.set_ylim(-1.2 * top, 1.2 * top)
    b.legend()
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    print(f"plot_dilation: {out}")


if __name__ == "__main__":
    main(sys.argv)
