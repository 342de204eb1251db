#!/usr/bin/env python3
"""Runs beside the seed paper's tables, each run against the row it reproduces.

usage: compare_runs.py MANIFEST.csv [--paper DIR] [--check] > comparison.md

MANIFEST.csv (comment lines start with #) has the columns
  run    a folder, relative to the manifest, holding the run's summary.csv
  label  what was run, in words
  table  the paper's table it is compared with, a file of --paper DIR
         (default: data/paper of this checkout)
  row    the paper's row: column=value pairs separated by ';', numbers
         compared as numbers (bed=L;n=1, height_cm=10;vp_m_s=10)
A run may appear in several rows, against several tables. Every quantity the
paper's table and the run's summary.csv share is given as graindem's value,
the paper's mean +- sigma and the difference in the paper's sigma; Delta z
of a run that had not come to rest is marked so. A quantity graindem could
not measure (NaN: an unreliable fit) is shown as "--".

--check exits 1 unless every run has its summary.csv and every row matches
exactly one row of its table (for the test that keeps the manifest honest).
"""
import math
import os
import sys

from paper_tables import number, read_rows

# (paper column, its sigma column, graindem column, scale to the paper's unit, label, unit)
QUANTITIES = [
    ("cw_mean", "cw_sigma", "cw_mean", 1.0, "c_w", "m/s"),
    ("cp_mean", "cp_sigma", "cp_mean", 1.0, "c_p", "m/s"),
    ("vm_mm_s", "vm_sigma", "vm_mm_s", 1.0, "v_m", "mm/s"),
    ("delta_m_um", "delta_m_sigma", "delta_m_um", 1.0, "delta_m", "um"),
    ("vm_over_cp_e3", None, "vm_over_cp_e3", 1.0, "v_m/c_p x 1e3", ""),
    ("dz_mm", "dz_sigma_mm", "dz_mm", 1.0, "Delta z", "mm"),
    ("mu_dz_cm", "sigma_dz_cm", "dz_mm", 0.1, "Delta z", "cm"),
    ("drho_pct", None, "drho_pct", 1.0, "Delta rho", "%"),
]


def same(a, b):
    x, y = number(a), number(b)
    if math.isnan(x) or math.isnan(y):
        return str(a).strip() == str(b).strip()
    return abs(x - y) <= 1e-9 * max(1.0, abs(y))


def select(table, row_spec):
    wanted = [kv.split("=", 1) for kv in row_spec.split(";") if kv.strip()]
    return [r for r in table if all(k in r and same(r[k], v) for k, v in wanted)]


def fmt(x):
    return "--" if math.isnan(x) else f"{x:.4g}"


def main(argv):
    args = argv[1:]
    if not args or args[0] in ("-h", "--help"):
        sys.stdout.write(__doc__)
        return 0 if args else 2
    manifest = args[0]
    check = "--check" in args
    here = os.path.dirname(os.path.abspath(__file__))
    paper_dir = args[args.index("--paper") + 1] if "--paper" in args else os.path.join(here, "..", "..", "data", "paper")
    base = os.path.dirname(os.path.abspath(manifest))
    problems = []
    out = ["# graindem's runs beside the seed paper's tables", "",
           f"Made by `scripts/paper/compare_runs.py {os.path.relpath(manifest)}` from each run's summary.csv "
           "and the paper's tables (`data/paper/`). The difference is (graindem - paper) / paper's sigma.", "",
           "| run | paper's row | quantity | graindem | paper | difference [paper sigma] |",
           "|---|---|---|---|---|---|"]
    tables = {}
    entries = read_rows(manifest)
    if not entries:
        problems.append(f"{manifest}: no runs")
    for entry in entries:
        absent = [c for c in ("run", "label", "table", "row") if not entry.get(c)]
        if absent:
            problems.append(f"{manifest}: a row without {', '.join(absent)}: {entry}")
            continue
        summary_path = os.path.join(base, entry["run"], "summary.csv")
        if not os.path.isfile(summary_path):
            problems.append(f"{entry['run']}: no summary.csv at {summary_path}")
            continue
        ours = read_rows(summary_path)
        if len(ours) != 1:
            problems.append(f"{summary_path}: {len(ours)} rows, one run expected")
            continue
        ours = ours[0]
        table = entry["table"]
        if table not in tables:
            path = os.path.join(paper_dir, table)
            if not os.path.isfile(path):
                problems.append(f"{entry['run']}: the paper's table {path} does not exist")
                continue
            tables[table] = read_rows(path)
        match = select(tables[table], entry["row"])
        if len(match) != 1:
            problems.append(f"{entry['run']}: {len(match)} rows of {table} match '{entry['row']}', one expected")
            continue
        p = match[0]
        at_rest = ours.get("at_rest", "1").strip() != "0"
        where = f"{table.removesuffix('.csv')}: {entry['row'].replace(';', ', ')}"
        for pc, ps, gc, scale, label, unit in QUANTITIES:
            if pc not in p or gc not in ours:
                continue
            g, pm = number(ours[gc]) * scale, number(p[pc])
            s = number(p[ps]) if ps else math.nan
            gtext = fmt(g)
            if label == "Delta z" and not at_rest and not math.isnan(g):
                gtext += " (not at rest)"
            ptext = fmt(pm) + (f" +- {fmt(s)}" if ps else "")
            diff = "--" if math.isnan(g) or math.isnan(s) or s == 0 else f"{(g - pm) / s:+.1f}"
            unit_text = f" [{unit}]" if unit else ""
            out.append(f"| {entry['label']} | {where} | {label}{unit_text} | {gtext} | {ptext} | {diff} |")
    for why in problems:
        sys.stderr.write(f"compare_runs: {why}\n")
    print("\n".join(out))
    return 1 if check and problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
