#!/usr/bin/env python3
"""graindem's wave sweep beside the seed paper's table.

usage: compare_sweep.py SWEEP.csv PAPER_WAVE_SWEEP.csv BED(L|M|C) [--title TEXT] > comparison.md

SWEEP.csv is what examples/channel/sweep writes (sweep.csv), or one shock
run's summary.csv; the paper's table
is data/paper/wave_sweep.csv (2 m x 20 cm beds). For every v_p of the sweep
that the paper also ran (same log10 v_p to 0.01), each quantity is given as
graindem's value, the paper's mean +- sigma, and the difference in units of
the paper's sigma. A quantity graindem could not measure (an unreliable fit)
is shown as "--". Exit status 2 when no v_p matches.
"""
import math
import sys

from paper_tables import number, read_rows


# (paper column, its sigma column, graindem column, label, unit)
QUANTITIES = [
    ("cw_mean", "cw_sigma", "cw_mean", "c_w", "m/s"),
    ("cp_mean", "cp_sigma", "cp_mean", "c_p", "m/s"),
    ("vm_mm_s", "vm_sigma", "vm_mm_s", "v_m", "mm/s"),
    ("delta_m_um", "delta_m_sigma", "delta_m_um", "delta_m", "um"),
    ("vm_over_cp_e3", None, "vm_over_cp_e3", "v_m/c_p x 1e3", ""),
    ("dz_mm", "dz_sigma_mm", "dz_mm", "Delta z", "mm"),
]


def main(argv):
    if len(argv) < 4:
        sys.stderr.write(__doc__)
        return 2
    ours, paper, bed = read_rows(argv[1]), read_rows(argv[2]), argv[3]
    title = argv[argv.index("--title") + 1] if "--title" in argv else argv[1]
    paper = [r for r in paper if r["bed"] == bed]
    out = [f"### {title}", "",
           "| v_p [m/s] | quantity | graindem | paper (bed %s) | difference [paper sigma] |" % bed,
           "|---|---|---|---|---|"]
    matched = 0
    for r in ours:
        # a sweep.csv row has n = log10 v_p; a shock run's summary.csv has v_p
        n = number(r["n"]) if "n" in r else math.log10(number(r["v_p_m_s"]))
        match = [p for p in paper if abs(number(p["n"]) - n) < 0.01]
        if not match:
            continue
        matched += 1
        p = match[0]
        for pc, ps, gc, label, unit in QUANTITIES:
            g, pm = number(r.get(gc)), number(p[pc])
            s = number(p[ps]) if ps else math.nan
            gtext = "--" if math.isnan(g) else f"{g:.3f}"
            ptext = f"{pm:.2f}" + (f" +- {s:.2f}" if ps else "")
            diff = "--" if math.isnan(g) or math.isnan(s) or s == 0 else f"{(g - pm) / s:+.1f}"
            if label == "Delta z" and r.get("at_rest", "1").strip() == "0":
                gtext += " (not at rest)"
            out.append(f"| {10 ** n:.3g} | {label} {('[' + unit + ']') if unit else ''} | {gtext} | {ptext} | {diff} |")
    if not matched:
        sys.stderr.write("compare_sweep: no v_p of %s is in the paper's table for bed %s\n" % (argv[1], bed))
        return 2
    print("\n".join(out))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
