#!/usr/bin/env python3
"""The sha256 of a checkpoint's particle state, independent of who made the
file: the arrays id, type, radius, mass, x y z, v, omega, f, torque, in id
order, as little-endian doubles (ids as int64). A checkpoint's own bytes
also hold its provenance (program, version, commit), so two runs that agree
to the bit on different commits give different file checksums but the same
state checksum.

usage: state_checksum.py CHECKPOINT.gdck [...]
"""
import hashlib
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "python"))
from graindem import read_checkpoint  # noqa: E402

FIELDS = ["type", "radius", "mass", "x", "y", "z", "vx", "vy", "vz", "wx", "wy", "wz", "fx", "fy", "fz",
          "tx", "ty", "tz"]


def state_checksum(path):
    p = read_checkpoint(path).particles
    order = np.argsort(p["id"], kind="stable")
    h = hashlib.sha256()
    h.update(np.asarray(p["id"], dtype="<i8")[order].tobytes())
    for name in FIELDS:
        h.update(np.asarray(p[name], dtype="<f8")[order].tobytes())
    return h.hexdigest(), len(order)


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    for path in sys.argv[1:]:
        digest, n = state_checksum(path)
        print(f"{digest}  {path} ({n} particles)")


if __name__ == "__main__":
    main()
