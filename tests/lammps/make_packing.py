#!/usr/bin/env python3
"""Writes packing_setup.in: 36 spheres (R 0.4-0.5, types 1 and 2) on a
jittered 3 x 3 x 4 lattice above the floor z = 0 of a 3.2-wide box, with
small random velocities and spins; gravity 1 (lj units) lets them fall and
settle into a small packing against the floor and the side walls. Seeded:
the same file every time."""
import random
rng = random.Random(11)
L = ["# written by make_packing.py", "units lj", "atom_style sphere", "boundary f f f",
     "atom_modify map array sort 0 0.0", "region box block -2 2 -2 2 -1 8", "create_box 2 box"]
atoms = []
for k in range(4):
    for j in range(3):
        for i in range(3):
            r = rng.uniform(0.4, 0.5)
            p = (-1.05 + 1.05 * i + rng.uniform(-0.04, 0.04), -1.05 + 1.05 * j + rng.uniform(-0.04, 0.04),
                 0.6 + 1.05 * k + rng.uniform(-0.04, 0.04))
            atoms.append((p, r))
for n, (p, r) in enumerate(atoms, 1):
    L.append("create_atoms %d single %.6f %.6f %.6f" % (1 + n % 2, *p))
for n, (p, r) in enumerate(atoms, 1):
    m = 1.9 * 4.0 / 3.0 * 3.141592653589793 * r ** 3
    L.append("set atom %d diameter %.6f" % (n, 2 * r))
    L.append("set atom %d mass %.6f" % (n, m))
    L.append("set atom %d vx %.6f vy %.6f vz %.6f" % (n, *[rng.uniform(-0.1, 0.1) for _ in range(3)]))
    L.append("set atom %d omega %.6f %.6f %.6f" % (n, *[rng.uniform(-1, 1) for _ in range(3)]))
open("packing_setup.in", "w").write("\n".join(L) + "\n")
