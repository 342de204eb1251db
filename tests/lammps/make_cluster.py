#!/usr/bin/env python3
"""Writes cluster_setup.in: 20 spheres (R 0.4-0.5, types 1 and 2) placed at
random without overlap in a 2.6-wide cube and thrown towards its centre with
random spins, so that they collide many at a time. Seeded: the same file
every time."""
import random
rng = random.Random(7)
atoms = []
while len(atoms) < 20:
    r = rng.uniform(0.4, 0.5)
    p = [rng.uniform(-1.3, 1.3) for _ in range(3)]
    if all(sum((p[k] - q[k]) ** 2 for k in range(3)) > (r + s + 0.02) ** 2 for q, s in atoms):
        atoms.append((p, r))
L = ["# written by make_cluster.py", "units lj", "atom_style sphere", "boundary f f f",
     "atom_modify map array sort 0 0.0", "region box block -6 6 -6 6 -6 6", "create_box 2 box"]
for n, (p, r) in enumerate(atoms, 1):
    L.append("create_atoms %d single %.6f %.6f %.6f" % (1 + n % 2, *p))
for n, (p, r) in enumerate(atoms, 1):
    m = 1.9 * 4.0 / 3.0 * 3.141592653589793 * r ** 3
    v = [-0.6 * x + rng.uniform(-0.1, 0.1) for x in p]
    w = [rng.uniform(-3, 3) for _ in range(3)]
    L.append("set atom %d diameter %.6f" % (n, 2 * r))
    L.append("set atom %d mass %.6f" % (n, m))
    L.append("set atom %d vx %.6f vy %.6f vz %.6f" % (n, *v))
    L.append("set atom %d omega %.6f %.6f %.6f" % (n, *w))
open("cluster_setup.in", "w").write("\n".join(L) + "\n")
