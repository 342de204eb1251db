"""LAMMPS/LIGGGHTS `dump custom` text files (plain or gzip-compressed) as
numpy arrays: graindem's own dumps, LIGGGHTS' and LAMMPS' alike.

    from graindem.dump import read_dump, last_frame
    for f in read_dump("run/dump.*.gz"):     # one frame at a time
        f.timestep, f.time, f.box, f["x"], f["vx"]
    bed = last_frame("bed.dump")             # only the last is kept

Every header LAMMPS 2022 writes is read: ITEM: UNITS and ITEM: TIME (from
`dump_modify ... units yes / time yes`) before ITEM: TIMESTEP, the box with
its boundary flags; a triclinic box (xy xz yz) is refused, naming the file
and frame.
"""
import glob
import gzip
import io

import numpy as np


class DumpError(ValueError):
    """A dump that cannot be read as written, with the file, frame and line."""


class Frame:
    """One dump frame: timestep, time (None unless written), units (None
    unless written), box (3 x 2 lo/hi), boundary (three LAMMPS flags),
    columns, and data (atoms x columns, float64); frame[name] is a column."""

    def __init__(self, timestep, time, units, box, boundary, columns, data):
        self.timestep, self.time, self.units = timestep, time, units
        self.box, self.boundary, self.columns, self.data = box, boundary, columns, data

    def __len__(self):
        return self.data.shape[0]

    def __getitem__(self, name):
        try:
            return self.data[:, self.columns.index(name)]
        except ValueError:
            raise KeyError(f"no column '{name}'; the dump has {', '.join(self.columns)}") from None

    def ids(self):
        return self["id"].astype(np.int64)


def _open(path):
    with open(path, "rb") as f:
        gz = f.read(2) == b"\x1f\x8b"
    if gz:
        return io.TextIOWrapper(gzip.open(path, "rb"), encoding="utf-8")
    return open(path, "r", encoding="utf-8")


def _frames(path, keep):
    """Frames of one file; keep(k) says whether frame k's atoms are parsed."""
    with _open(path) as f:
        lineno = 0

        def line():
            nonlocal lineno
            s = f.readline()
            lineno += 1
            return s

        k = 0
        s = line()
        while s:
            units = time = None
            while s.startswith("ITEM: UNITS") or (s.startswith("ITEM: TIME") and not s.startswith("ITEM: TIMESTEP")):
                value = line().strip()
                if s.startswith("ITEM: UNITS"):
                    units = value
                else:
                    try:
                        time = float(value)
                    except ValueError:
                        raise DumpError(f"{path}:{lineno}: ITEM: TIME is '{value}', not a number") from None
                s = line()
            if not s.strip():
                s = line()
                continue
            if not s.startswith("ITEM: TIMESTEP"):
                raise DumpError(f"{path}:{lineno}: expected ITEM: TIMESTEP, found '{s.strip()[:60]}'")
            try:
                timestep = int(line().split()[0])
                if not line().startswith("ITEM: NUMBER OF ATOMS"):
                    raise DumpError(f"{path}:{lineno}: expected ITEM: NUMBER OF ATOMS")
                n = int(line().split()[0])
            except (ValueError, IndexError):
                raise DumpError(f"{path}:{lineno}: frame {k}: a timestep or atom count that is not a whole number") from None
            head = line()
            if not head.startswith("ITEM: BOX BOUNDS"):
                raise DumpError(f"{path}:{lineno}: expected ITEM: BOX BOUNDS")
            flags = head.split()[3:]
            if any(t in ("xy", "xz", "yz") for t in flags):
                raise DumpError(f"{path}:{lineno}: frame {k} (timestep {timestep}) has a triclinic box "
                                f"({' '.join(flags)}); graindem's channels are orthogonal boxes")
            boundary = flags[:3] if len(flags) >= 3 else ["pp", "pp", "pp"]
            box = np.array([[float(v) for v in line().split()[:2]] for _ in range(3)])
            atoms = line()
            if not atoms.startswith("ITEM: ATOMS"):
                raise DumpError(f"{path}:{lineno}: expected ITEM: ATOMS")
            columns = atoms.split()[2:]
            if keep(k):
                text = "".join(line() for _ in range(n))
                try:
                    data = np.loadtxt(io.StringIO(text), ndmin=2) if n else np.zeros((0, len(columns)))
                except ValueError as e:
                    raise DumpError(f"{path}: frame {k} (timestep {timestep}): the atom lines are not "
                                    f"{len(columns)} numbers each ({e})") from None
                if data.shape != (n, len(columns)):
                    raise DumpError(f"{path}: frame {k} (timestep {timestep}): {data.shape[0]} rows of "
                                    f"{data.shape[1] if data.ndim == 2 else 0} values, the header announces "
                                    f"{n} atoms of {len(columns)} columns")
                yield Frame(timestep, time, units, box, boundary, columns, data)
            else:
                for _ in range(n):
                    if not line():
                        raise DumpError(f"{path}: frame {k} (timestep {timestep}) is truncated")
                yield None
            k += 1
            s = line()


def _paths(pattern):
    paths = sorted(glob.glob(pattern)) if any(c in pattern for c in "*?[") else [pattern]
    if not paths:
        raise DumpError(f"no dump matches '{pattern}'")
    return paths


def read_dump(pattern):
    """Every frame of a dump file (or of the files a glob pattern matches,
    in name order), one at a time."""
    for p in _paths(pattern):
        yield from _frames(p, lambda k: True)


def last_frame(path):
    """The last frame of a dump, without holding the others."""
    count = sum(1 for _ in _frames(path, lambda k: False))
    if count == 0:
        raise DumpError(f"{path}: no frame")
    return next(f for f in _frames(path, lambda k: k == count - 1) if f is not None)
