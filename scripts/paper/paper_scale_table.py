#!/usr/bin/env python3
"""The paper-geometry runs beside the seed paper's tables, each quantity by
both measurements: graindem's analysis (the run's analysis/summary.csv) and
the authors' MATLAB rules (the "the authors' MATLAB, rule by rule" row of its
analysis/choices.csv), with the difference in the paper's sigma.

usage: paper_scale_table.py MANIFEST.csv [--paper DIR] [--csv OUT.csv] [--check TABLE.md] > table.md

MANIFEST.csv (comment lines start with #): run, label, table, row as in
compare_runs.py (run: a folder relative to the manifest holding analysis/);
a run whose record ends before the bed is at rest has its Delta z marked,
and the simulated time its record reaches is given. --check prints the
table and exits 1 unless TABLE.md holds exactly it (the docs stay the runs').
"""
import math
import os
import sys

from compare_runs import select
from paper_tables import number, read_rows

# (label, unit, paper mean, paper sigma, summary column, choices column, choices sigma column, scale)
QUANTITIES = [
    ("c_w", "m/s", "cw_mean", "cw_sigma", "cw_mean", "cw_mean", "cw_sigma", 1.0),
    ("c_p", "m/s", "cp_mean", "cp_sigma", "cp_mean", "cp_mean", "cp_sigma", 1.0),
    ("v_m", "mm/s", "vm_mm_s", "vm_sigma", "vm_mm_s", "vm_mm_s", "vm_sigma_mm_s", 1.0),
    ("delta_m", "um", "delta_m_um", "delta_m_sigma", "delta_m_um", "delta_m_um", "delta_m_sigma_um", 1.0),
    ("Delta z", "mm", "dz_mm", "dz_sigma_mm", "dz_mm", "dz_mm", "dz_sigma_mm", 1.0),
    ("Delta z", "cm", "mu_dz_cm", "sigma_dz_cm", "dz_mm", "dz_mm", "dz_sigma_mm", 0.1),
]
AUTHORS = "the authors' MATLAB, rule by rule"


def cell(value, mean, sigma):
    if math.isnan(value):
        return "--"
    if math.isnan(mean) or math.isnan(sigma) or sigma <= 0:
        return f"{value:.4g}"
    return f"{value:.4g} ({(value - mean) / sigma:+.1f})"


def main(argv):
    args = argv[1:]
    if not args or args[0] in ("-h", "--help"):
        sys.stdout.write(__doc__)
        return 0 if args else 2
    manifest = args[0]
    paper = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "data", "paper")
    csv_out = None
    if "--paper" in args:
        paper = args[args.index("--paper") + 1]
    if "--csv" in args:
        csv_out = args[args.index("--csv") + 1]
    base = os.path.dirname(os.path.abspath(manifest))
    lines = ["| run | paper's row | quantity | graindem [paper sigma] | authors' rules [paper sigma] | paper |",
             "|---|---|---|---|---|---|"]
    rows_csv = ["run,label,table,row,quantity,unit,graindem,authors_rules,paper_mean,paper_sigma,"
                "graindem_sigmas,authors_sigmas,record_end_s,at_rest"]
    for entry in read_rows(manifest):
        run = os.path.join(base, entry["run"])
        summary = read_rows(os.path.join(run, "analysis", "summary.csv"))[0]
        choices = {r["definition"]: r for r in read_rows(os.path.join(run, "analysis", "choices.csv"))}
        authors = next((r for k, r in choices.items() if k.startswith(AUTHORS)), {})
        end = math.nan
        report = os.path.join(run, "analysis", "report.txt")
        if os.path.exists(report):
            for line in open(report):
                if "samples over" in line:
                    end = number(line.split("samples over")[1].split()[0])
        at_rest = number(summary.get("at_rest")) == 1
        matches = select(read_rows(os.path.join(paper, entry["table"])), entry["row"])
        if len(matches) != 1:
            sys.stderr.write(f"{entry['run']}: {len(matches)} rows of {entry['table']} match {entry['row']}\n")
            return 1
        p = matches[0]
        for label, unit, pm, ps, sc, cc, _, scale in QUANTITIES:
            if pm not in p:
                continue
            mean, sigma = number(p[pm]), number(p[ps])
            g, a = number(summary.get(sc)) * scale, number(authors.get(cc)) * scale
            name = f"{label} [{unit}]"
            note = ""
            if label == "Delta z" and not at_rest:
                note = f" (not at rest: {end:.3g} s)"
            lines.append(f"| {entry['label']} | {entry['table'].removesuffix('.csv')}: {entry['row']} | {name} | "
                         f"{cell(g, mean, sigma)}{note} | {cell(a, mean, sigma)}{note} | {mean:.4g} +- {sigma:.3g} |")
            diff = lambda v: (v - mean) / sigma if sigma > 0 and not math.isnan(v) else math.nan
            rows_csv.append(",".join(str(x) for x in [
                entry["run"], f"\"{entry['label']}\"", entry["table"], entry["row"], label, unit, g, a, mean, sigma,
                diff(g), diff(a), end, int(at_rest)]))
    text = "\n".join(lines) + "\n"
    sys.stdout.write(text)
    if "--check" in args:
        with open(args[args.index("--check") + 1]) as f:
            if f.read() != text:
                sys.stderr.write("the table differs from the runs' summaries: make it again with this script\n")
                return 1
    if csv_out:
        with open(csv_out, "w") as f:
            f.write("\n".join(rows_csv) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
