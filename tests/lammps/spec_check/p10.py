import subprocess
L = """units lj
atom_style sphere
boundary f f f
atom_modify map array sort 10 1.0
region box block -5 5 -5 5 -5 5
create_box 1 box
create_atoms 1 single -0.449 0.0 0.5
create_atoms 1 single 0.449 0.0 0.5
set atom 1 diameter 0.9
set atom 2 diameter 0.9
set atom 1 mass 0.4
set atom 2 mass 0.4
set atom 1 vx 0.0 vy -2.0 vz 0.0
set atom 2 vx 0.0 vy 2.0 vz 0.0
set atom 1 omega 0.3 -1.0 1.0
set atom 2 omega -0.2 0.5 6.0
pair_style granular
pair_coeff * * jkr 1e5 0.3 0.3 10 tangential linear_history 2000 1.0 0.5 rolling sds 500 200 0.3 twisting sds 10 5 0.2
comm_modify vel yes
neighbor 0.2 bin
neigh_modify every 1 delay 0 check no binsize 20.0
fix 1 all nve/sphere
timestep 0.0001
dump d all custom 1 P10.dump id type radius mass x y z vx vy vz omegax omegay omegaz fx fy fz tqx tqy tqz
dump_modify d format float %.17g sort id
thermo 1000
run 12000
"""
open('P10.in','w').write(L)
subprocess.run(['lmp','-in','P10.in','-log','P10.log','-screen','none'])
