"""The CSV tables graindem's programs write (summary.csv, depth.csv,
arrivals.csv, dilation.csv, profile.csv, height_vs_time.csv, sweep.csv) and
the paper's tables (data/paper/*.csv), as a dict of numpy columns.

    from graindem.tables import read_table
    depth = read_table("out/shock/depth.csv")
    depth["cw_m_s"], depth.names

Lines starting with '#' are comments; "nan" is NaN; a column whose every
value is a number is float64, any other (a bed's label) stays text.
"""
import csv

import numpy as np


class Table(dict):
    """Columns by name, in the file's order (names)."""

    def __init__(self, names, columns, path):
        super().__init__(zip(names, columns))
        self.names = names
        self.path = path

    def __len__(self):
        return len(next(iter(self.values()))) if self.names else 0

    def rows(self):
        return [dict(zip(self.names, values)) for values in zip(*(self[n] for n in self.names))]


def _column(values):
    try:
        return np.array([float(v) for v in values], dtype=np.float64)
    except ValueError:
        return np.array(values, dtype=object)


def read_table(path):
    with open(path, newline="") as f:
        lines = [line for line in f if line.strip() and not line.lstrip().startswith("#")]
    reader = csv.reader(lines)
    try:
        names = [n.strip() for n in next(reader)]
    except StopIteration:
        raise ValueError(f"{path}: no header line") from None
    body = list(reader)
    for k, row in enumerate(body):
        if len(row) != len(names):
            raise ValueError(f"{path}: row {k + 1} has {len(row)} values, the header names {len(names)}")
    columns = [_column([row[c].strip() for row in body]) for c in range(len(names))]
    return Table(names, columns, path)
