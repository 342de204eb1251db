#!/usr/bin/env python3
"""How the paper's arrival rule sees a weak wave: per bin along one row, the
bin's mean |F| over its t = 0 value, the time it first reaches tenfold, and
the bed's own events (bins moving before the wave: the fastest bin beyond
a distance at each time, and where the tenfold rule fires first there).

Then c_p over the window [--cp-window] per depth row of the run's depth.csv
(beside the record) by two readings of the tenfold rule: the time a bin's
mean |F| first reaches ten times its t = 0 value, interpolated between the
samples around it (the front) and the
analysis's picked arrival, the first local maximum at or above it
(arrivals.csv); y fitted against t, the mean and spread over the rows.

The front reading is also the analysis's own rule: `analyze --record
RECORD.gdsn --arrival front` (and a row of `analyze --choices`) gives c_w,
c_p and the rest with it; this script adds the per-bin view and the bed's
own events.

usage: weak_front.py RECORD.gdsn [--z 0.0475] [--y 0.15,0.20,0.25,0.30] [--beyond 0.6] [--cp-window 0.15,0.25]
(numbers of docs/metre.md's weak-wave discussion)
"""
import argparse
import csv
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "python"))
from graindem import read_record  # noqa: E402


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("record")
    ap.add_argument("--z", type=float, default=0.0475)
    ap.add_argument("--y", default="0.15,0.20,0.25,0.30")
    ap.add_argument("--beyond", type=float, default=0.6)
    ap.add_argument("--until", type=float, default=0.065)
    ap.add_argument("--cp-window", default="0.15,0.25")
    a = ap.parse_args()
    r = read_record(a.record)
    t = r.times
    f = r.grid("force_in").astype(float)
    k = int(np.argmin(abs(r.z_center - a.z)))
    upto = t <= a.until + 1e-12
    print(f"record {a.record}: v_p = {r.meta.get('speed')} m/s, row z = {r.z_center[k]:.4f} m")
    print("mean |F| / its t = 0 value (wholly-inside particles), every 2.5 ms:")
    for y in [float(v) for v in a.y.split(",")]:
        j = int(np.argmin(abs(r.y_center - y)))
        ratio = f[:, k, j] / f[0, k, j]
        hit = np.nonzero(ratio >= 10)[0]
        first = f"{t[hit[0]]:.4f} s" if len(hit) else "never"
        row = " ".join(f"{ratio[i]:.1f}" for i in np.nonzero(upto)[0][::5])
        print(f"  y = {r.y_center[j]:.4f} m (F0 = {f[0, k, j]:.3g} N), tenfold first at {first}: {row}")
    # the whole row's low point: the residual's own oscillation
    row_ratio = f[:, k, :] / f[0, k, :]
    far = r.y_center > 0.3
    med = np.nanmedian(row_ratio[:, far], axis=1)
    i = int(np.argmin(np.where(upto, med, np.inf)))
    print(f"median over y > 0.3 m of mean |F| / F0: lowest {med[i]:.2f} at {t[i]:.4f} s, "
          f"{med[int(np.argmin(abs(t - 0.022)))]:.2f} at 0.022 s")
    speed = r.grid("speed_in").astype(float)
    vz = r.grid("vz_in").astype(float)
    beyond = r.y_center > a.beyond
    print(f"the fastest bin beyond y = {a.beyond} m (mean |v| of its wholly-inside particles):")
    for ti in [0.0, 0.01, 0.02, 0.03, 0.033, 0.036, 0.04, 0.05]:
        i = int(np.argmin(abs(t - ti)))
        s = np.where(beyond[None, :], speed[i], -1)
        kk, jj = np.unravel_index(int(np.argmax(s)), s.shape)
        print(f"  t = {t[i]:.4f} s: y = {r.y_center[jj]:.4f} m, z = {r.z_center[kk]:.4f} m, "
              f"|v| {1e3 * speed[i, kk, jj]:.3f} mm/s, v_z {1e3 * vz[i, kk, jj]:.3f} mm/s, "
              f"mean |F| {f[i, kk, jj]:.3g} N")
    print("arrivals by the tenfold rule along the row beyond 0.65 m:")
    for y in (0.70, 0.75, 0.80, 0.85, 0.90):
        j = int(np.argmin(abs(r.y_center - y)))
        hit = np.nonzero(f[:, k, j] / f[0, k, j] >= 10)[0]
        print(f"  y = {r.y_center[j]:.4f} m: first tenfold at {t[hit[0]]:.4f} s" if len(hit) else f"  y = {y}: never")


    crossing_speeds(r, f, a)


def crossing_speeds(r, f, a):

    folder = os.path.dirname(os.path.abspath(a.record))
    with open(os.path.join(folder, "depth.csv"), newline="") as fh:
        rows = [float(x["z_m"]) for x in csv.DictReader(fh)]
    with open(os.path.join(folder, "arrivals.csv"), newline="") as fh:
        picked = {(round(float(x["y_m"]), 5), round(float(x["z_m"]), 5)): float(x["arrival_s"]) for x in csv.DictReader(fh)}
    lo, hi = (float(v) for v in a.cp_window.split(","))
    t = r.times
    cols = [j for j in range(r.ny) if lo <= r.y_center[j] <= hi]
    fits = {"front (first reaches tenfold, interpolated)": [], "picked (first maximum at or above it)": []}
    for z in rows:
        k = int(np.argmin(abs(r.z_center - z)))
        front, peak, ys = [], [], []
        for j in cols:
            s = f[:, k, j] / f[0, k, j]
            hit = np.nonzero(s >= 10)[0]
            if not len(hit) or hit[0] == 0:
                continue
            ys.append(r.y_center[j])
            q = hit[0]
            w = (10 - s[q - 1]) / (s[q] - s[q - 1]) if s[q] > s[q - 1] else 1.0
            front.append(t[q - 1] + min(max(w, 0.0), 1.0) * (t[q] - t[q - 1]))
            peak.append(picked.get((round(r.y_center[j], 5), round(r.z_center[k], 5)), np.nan))
        ys = np.array(ys)
        for name, times in zip(fits, (np.array(front), np.array(peak))):
            ok = np.isfinite(times)
            if ok.sum() >= 5:
                fits[name].append(np.polyfit(times[ok], ys[ok], 1)[0])
    print(f"c_p over y in [{lo}, {hi}] m, y fitted against t per depth row ({len(rows)} rows of depth.csv):")
    for name, c in fits.items():
        c = np.array(c)
        print(f"  {name}: {c.mean():.3f} +- {c.std(ddof=1):.3f} m/s over {len(c)} rows")


if __name__ == "__main__":
    main()
