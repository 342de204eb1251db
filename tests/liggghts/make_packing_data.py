#!/usr/bin/env python3
"""Writes packing.data: 300 non-overlapping spheres (R = 1.25 mm) at random
positions in a cell periodic in x and y (1.5 cm x 1.5 cm) above a floor,
with random velocities and spins, as a LAMMPS data file (atom_style
granular). Deterministic: the seed is fixed."""
import math
import random

rng = random.Random(20261213)
L, zlo, zhi, R, n = 0.015, 0.0013, 0.045, 0.00125, 300
pts = []
while len(pts) < n:
    p = (rng.uniform(0, L), rng.uniform(0, L), rng.uniform(zlo, zhi))
    ok = True
    for q in pts:
        dx = p[0] - q[0]; dx -= L * round(dx / L)
        dy = p[1] - q[1]; dy -= L * round(dy / L)
        dz = p[2] - q[2]
        if dx * dx + dy * dy + dz * dz < (2 * R * 1.02) ** 2:
            ok = False
            break
    if ok:
        pts.append(p)
with open("packing.data", "w") as f:
    f.write("300 spheres for the packing reference case\n\n")
    f.write(f"{n} atoms\n1 atom types\n\n")
    f.write(f"0 {L!r} xlo xhi\n0 {L!r} ylo yhi\n0 0.06 zlo zhi\n\nAtoms # granular\n\n")
    for i, p in enumerate(pts, 1):
        f.write(f"{i} 1 {2 * R!r} 2500 {p[0]!r} {p[1]!r} {p[2]!r}\n")
    f.write("\nVelocities\n\n")
    for i in range(1, n + 1):
        v = [rng.uniform(-0.3, 0.3) for _ in range(3)]
        v[2] -= 0.5
        w = [rng.uniform(-100, 100) for _ in range(3)]
        f.write(f"{i} " + " ".join(repr(c) for c in v + w) + "\n")
