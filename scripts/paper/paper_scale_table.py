#!/usr/bin/env python3
"""The paper-geometry runs beside the seed paper's tables, each quantity by
both measurements: graindem's analysis (the run's analysis/summary.csv) and
the authors' MATLAB rules (the "the authors' MATLAB, rule by rule" row of its
analysis/choices.csv), with the difference in the paper's sigma.

usage: paper_scale_table.py MANIFEST.csv [--paper DIR] [--csv OUT.csv] [--check TABLE.md] > table.md

MANIFEST.csv (comment lines start with #): run, label, table, row as in
compare_runs.py (run: a folder relative to the manifest holding analysis/);
for sound_speed.csv the runs are the acoustic ones, joined by "+": c0 is the
mean of their c_w (the paper's rule: the c_w of the waves with v_p <= 0.1 m/s)
and E_bulk = rho_bulk c0^2 with rho_bulk from the bed's phi_0 and the grains'
2500 kg/m^3 (the paper's table has no sigma for either);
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
GRAIN_DENSITY = 2500.0  # [kg/m^3], the paper's (bed_parameters.csv)


def sound_speed_rows(runs, paper_row):
    """c0 and E_bulk of the acoustic runs `runs` (summary, authors' choices row)."""
    g_cw = [number(s.get("cw_mean")) for s, _ in runs]
    a_cw = [number(a.get("cw_mean")) for _, a in runs]
    phi = sum(number(s.get("phi0_pct")) for s, _ in runs) / len(runs)
    mean = lambda v: sum(v) / len(v) if v and not any(math.isnan(x) for x in v) else math.nan
    g, a = mean(g_cw), mean(a_cw)
    rho = GRAIN_DENSITY * phi / 100
    return [("c0", "m/s", g, a, number(paper_row["c0_m_s"])),
            ("E_bulk", "kPa", rho * g * g / 1e3, rho * a * a / 1e3, number(paper_row["E_bulk_kPa"]))]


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
    def measured(name):
        run = os.path.join(base, name)
        summary = read_rows(os.path.join(run, "analysis", "summary.csv"))[0]
        choices = {r["definition"]: r for r in read_rows(os.path.join(run, "analysis", "choices.csv"))}
        return run, summary, next((r for k, r in choices.items() if k.startswith(AUTHORS)), {})

    for entry in read_rows(manifest):
        if entry["table"] == "sound_speed.csv":
            matches = select(read_rows(os.path.join(paper, entry["table"])), entry["row"])
            if len(matches) != 1:
                sys.stderr.write(f"{entry['run']}: {len(matches)} rows of {entry['table']} match {entry['row']}\n")
                return 1
            runs = [measured(name)[1:] for name in entry["run"].split("+")]
            for label, unit, g, a, paper_value in sound_speed_rows(runs, matches[0]):
                lines.append(f"| {entry['label']} | {entry['table'].removesuffix('.csv')}: {entry['row']} | "
                             f"{label} [{unit}] | {cell(g, math.nan, math.nan)} ({100 * (g / paper_value - 1):+.0f} %) | "
                             f"{cell(a, math.nan, math.nan)} ({100 * (a / paper_value - 1):+.0f} %) | {paper_value:.4g} |")
                rows_csv.append(",".join(str(x) for x in [
                    entry["run"], f"\"{entry['label']}\"", entry["table"], entry["row"], label, unit, g, a,
                    paper_value, math.nan, math.nan, math.nan, math.nan, 1]))
            continue
        run, summary, authors = measured(entry["run"])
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
