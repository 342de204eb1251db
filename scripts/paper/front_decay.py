#!/usr/bin/env python3
"""How a wave's force front moves and weakens along the channel, from a shock
run's sensor record: for each depth row asked for and each position y, the
time mean |F| of the bin first reaches RATIO times its t = 0 value, the time
and height (in F0) of the first local maximum at or above it (the paper's
arrival), and the largest ratio of the record; then the front's speed
between successive positions (from the first crossings, the rows' median).

usage: front_decay.py SENSORS.gdsn [--z 0.05,0.10,0.15] [--y 0.05,0.15,0.3,0.4,0.5,0.6] [--ratio 10]

Reads the record with python/graindem (PYTHONPATH=python); numpy only.
"""
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "python"))
from graindem import read_record  # noqa: E402


def option(args, name, default):
    if name in args:
        return args[args.index(name) + 1]
    return default


def main(argv):
    args = argv[1:]
    if not args or args[0] in ("-h", "--help"):
        sys.stdout.write(__doc__)
        return 0 if args else 2
    r = read_record(args[0], keep_complete=True)
    zs = [float(v) for v in option(args, "--z", "0.05,0.10,0.15").split(",")]
    ys = [float(v) for v in option(args, "--y", "0.05,0.15,0.3,0.4,0.5,0.6").split(",")]
    ratio_at = float(option(args, "--ratio", "10"))
    f = r.grid("force_in")
    t = np.asarray(r.times)
    print(f"record {args[0]}: v_p = {r.meta.get('speed', '?')} m/s, {len(t)} samples to {t[-1]:.4g} s; "
          f"threshold {ratio_at:g} F0")
    crossings = {}
    for zc in zs:
        k = int(np.argmin(abs(r.z_center - zc)))
        print(f"row z = {r.z_center[k]:.4f} m")
        print("  y [m]   first >= thr [s]   first max >= thr [s] (F/F0)   largest F/F0 (at [s])")
        for y in ys:
            j = int(np.argmin(abs(r.y_center - y)))
            s = f[:, k, j].astype(float)
            if not s[0] > 0:
                print(f"  {r.y_center[j]:.4f}  (no force at t = 0)")
                continue
            ratio = s / s[0]
            above = np.nonzero(ratio >= ratio_at)[0]
            first = t[above[0]] if len(above) else np.nan
            peaks = [i for i in range(1, len(s) - 1) if s[i] >= s[i - 1] and s[i] >= s[i + 1] and ratio[i] >= ratio_at]
            pk, pr = (t[peaks[0]], ratio[peaks[0]]) if peaks else (np.nan, np.nan)
            g = int(np.argmax(ratio))
            crossings.setdefault(y, []).append(first)
            print(f"  {r.y_center[j]:.4f}  {first:10.4f}        {pk:10.4f} ({pr:8.1f})          {ratio[g]:9.1f} ({t[g]:.4f})")
    print("front speed between positions (first crossings, median over the rows):")
    for a, b in zip(ys, ys[1:]):
        gaps = np.array(crossings[b]) - np.array(crossings[a])
        gaps = gaps[~np.isnan(gaps)]
        dt = np.median(gaps) if len(gaps) else np.nan
        print(f"  {a:.3f} to {b:.3f} m: " + (f"{(b - a) / dt:.2f} m/s" if dt > 0 else "no front crossed both"))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
