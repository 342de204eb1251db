import sys, subprocess, os
# two-particle pair tests and one-particle wall tests
PAIR = {
 'P1': ['* * hertz/material 1e5 0.3 0.3 tangential mindlin NULL 1.0 0.5 rolling sds 500 200 0.3 twisting marshall'],
 'P2': ['* * hooke 1000 50 tangential linear_history 500 1.0 0.4 damping mass_velocity limit_damping'],
 'P3': ['* * hertz 1000 50 tangential mindlin_rescale 800 0.5 0.3 damping velocity twisting sds 10 5 0.2 rolling sds 50 2 0.1'],
 'P4': ['* * jkr 1e5 0.3 0.3 10 tangential mindlin_rescale/force NULL 1.0 0.5 damping tsuji rolling sds 500 200 0.3 twisting marshall'],
 'P5': ['* * dmt 1e5 0.5 0.3 5 tangential mindlin/force NULL 1.0 0.3'],
 'P6': ['1 1 hertz/material 1e5 0.3 0.3 tangential mindlin NULL 1.0 0.5 rolling sds 500 200 0.3',
        '2 2 hertz/material 3e5 0.4 0.2 tangential mindlin NULL 0.8 0.3 rolling sds 300 100 0.2'],
 'P7': ['* * hertz/material 1e5 0.3 0.3 tangential linear_nohistory 1.0 0.5 damping tsuji'],
 'P8': ['* * jkr 1e5 0.3 0.3 10 tangential linear_history 800 1.0 0.5 damping viscoelastic twisting sds 10 5 0.2'],
}
WALL = {
 'W1': 'granular hertz/material 1e5 0.3 0.3 tangential mindlin NULL 1.0 0.5 damping tsuji rolling sds 500 200 0.3 twisting marshall',
 'W2': 'granular jkr 1e5 0.3 0.3 10 tangential mindlin_rescale NULL 1.0 0.5 rolling sds 500 200 0.3 twisting sds 10 5 0.2',
 'W3': 'granular hooke 1000 50 tangential linear_nohistory 1.0 0.4 damping mass_velocity limit_damping',
 'W4': 'granular dmt 1e5 0.5 0.3 5 tangential mindlin_rescale/force 2000 1.0 0.3 damping velocity',
}
def write(name, nsteps=3000, dt=1e-4, wiggle=''):
    L = []
    L.append('units lj\natom_style sphere\nboundary f f f\natom_modify map array sort 0 0.0\n')
    L.append('region box block -5 5 -5 5 -5 5\ncreate_box 2 box\n')
    if name.startswith('P'):
        L.append('create_atoms 1 single 0 0 0\ncreate_atoms 2 single 0.3 0.2 0.85\n')
        L.append('set atom 1 diameter 1.0\nset atom 2 diameter 0.8\nset atom 1 mass 0.52\nset atom 2 mass 0.61\n')
        L.append('set atom 1 vx 0.2 vy 0.0 vz 0.5\nset atom 2 vx -0.1 vy 0.3 vz -0.5\n')
        L.append('set atom 1 omega 1.0 -2.0 3.0\nset atom 2 omega -0.5 4.0 1.5\n')
        L.append('pair_style granular\n')
        for c in PAIR[name]: L.append('pair_coeff %s\n' % c)
    else:
        L.append('create_atoms 1 single 0.1 0.2 -4.45\n')
        L.append('set atom 1 diameter 1.0\nset atom 1 mass 0.52\n')
        L.append('set atom 1 vx 0.3 vy -0.2 vz -0.6\nset atom 1 omega 1.0 -2.0 3.0\n')
        L.append('pair_style zero 1.0\npair_coeff * *\n')
        L.append('fix w all wall/gran %s zplane -5.0 NULL %s\n' % (WALL[name], wiggle))
    L.append('comm_modify vel yes\nneighbor 0.2 bin\nneigh_modify every 1 delay 0 check yes\n')
    L.append('fix 1 all nve/sphere\ntimestep %g\n' % dt)
    L.append('dump d all custom 1 %s.dump id type radius mass x y z vx vy vz omegax omegay omegaz fx fy fz tqx tqy tqz\n' % name)
    L.append('dump_modify d format float %.17g sort id\n')
    L.append('thermo 1000\nrun %d\n' % nsteps)
    open(name+'.in','w').write(''.join(L))
if __name__ == '__main__':
  names = sys.argv[1:] or list(PAIR)+list(WALL)
  for n in names:
    write(n)
    r = subprocess.run(['lmp','-in',n+'.in','-log',n+'.log','-screen','none'])
    print(n, r.returncode)
