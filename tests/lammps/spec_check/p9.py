import subprocess, gen
L = open('P1.in').read()
L = L.replace("create_atoms 1 single 0 0 0\ncreate_atoms 2 single 0.3 0.2 0.85\n",
   "create_atoms 1 single 0 0 0\ncreate_atoms 1 single 0.3 0.2 0.85\ncreate_atoms 2 single 3 0 0\ncreate_atoms 2 single 3.3 0.2 0.85\n")
L = L.replace("set atom 1 diameter 1.0\nset atom 2 diameter 0.8\nset atom 1 mass 0.52\nset atom 2 mass 0.61\n",
   "".join("set atom %d diameter %s\nset atom %d mass %s\n" % (i, "1.0" if i%2 else "0.8", i, "0.52" if i%2 else "0.61") for i in (1,2,3,4)))
L = L.replace("set atom 1 vx 0.2 vy 0.0 vz 0.5\nset atom 2 vx -0.1 vy 0.3 vz -0.5\n",
   "".join("set atom %d %s\n" % (i, "vx 0.2 vy 0.0 vz 0.5" if i%2 else "vx -0.1 vy 0.3 vz -0.5") for i in (1,2,3,4)))
L = L.replace("set atom 1 omega 1.0 -2.0 3.0\nset atom 2 omega -0.5 4.0 1.5\n",
   "".join("set atom %d %s\n" % (i, "omega 1.0 -2.0 3.0" if i%2 else "omega -0.5 4.0 1.5") for i in (1,2,3,4)))
import re
L = re.sub(r"pair_coeff .*\n", "pair_coeff 1 1 jkr 1e5 0.3 0.3 10 tangential mindlin/force NULL 1.0 0.3\npair_coeff 2 2 dmt 1e5 0.5 0.3 5 tangential mindlin/force NULL 1.0 0.3\npair_coeff 1 2 dmt 1e5 0.5 0.3 5 tangential mindlin/force NULL 1.0 0.3\n", L, count=1)
L = L.replace("P1.dump", "P9.dump")
open('P9.in','w').write(L)
subprocess.run(['lmp','-in','P9.in','-log','P9.log','-screen','none'])
# extract atoms 3,4 -> P9b.dump as ids 1,2 types 1,2
out = []
lines = open('P9.dump').read().split('\n')
i = 0
while i < len(lines):
    if lines[i].startswith('ITEM: TIMESTEP'):
        hdr = lines[i:i+9]; hdr[3] = '2'
        at = lines[i+9:i+13]
        out += hdr
        for k, ln in enumerate(at[2:]):
            v = ln.split(); v[0] = str(k+1); v[1] = str(k+1); out.append(' '.join(v))
        i += 13
    else: i += 1
open('P9b.dump','w').write('\n'.join(out)+'\n')
