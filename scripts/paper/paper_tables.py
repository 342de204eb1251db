"""Reading the seed paper's tables (data/paper/*.csv) and graindem's CSVs:
comment lines start with #, and a cell that is not a number reads as NaN."""
import csv
import math


def read_rows(path):
    with open(path) as f:
        lines = [l for l in f if not l.startswith("#") and l.strip()]
    return list(csv.DictReader(lines))


def number(text):
    try:
        return float(text)
    except (TypeError, ValueError):
        return math.nan
