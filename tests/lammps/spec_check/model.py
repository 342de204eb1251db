import math
from math import sqrt, cbrt, fabs
MY_PI = 3.14159265358979323846
MY_2PI = 6.28318530717958647692
PI27SQ = 266.47931882941264802866
THREEROOT3 = 5.19615242270663202362
SIXROOT6 = 14.69693845669906728801
INVROOT6 = 0.40824829046386307274
TWOTHIRDS = 2.0/3.0
EPSILON = 1e-10

def powint(x, n):
    if x == 0.0: return 0.0
    nn = abs(n); ww = x; yy = 1.0
    while nn != 0:
        if nn & 1: yy *= ww
        nn >>= 1; ww *= ww
    return yy if n > 0 else 1.0/yy

def tsuji_pair(c):
    return (1.2728-4.2783*c+11.087*(c*c)-22.348*(c*c*c)+27.467*powint(c,4)-18.022*powint(c,5)+4.8218*powint(c,6))
def tsuji_wall(c):
    return (1.2728-4.2783*c+11.087*math.pow(c,2)-22.348*math.pow(c,3)+27.467*math.pow(c,4)-18.022*math.pow(c,5)+4.8218*math.pow(c,6))

def mixE(Ei,Ej,ni,nj): return 1/((1-ni*ni)/Ei+(1-nj*nj)/Ej)
def mixG(Ei,Ej,ni,nj): return 1/((2*(2-ni)*(1+ni)/Ei) + (2*(2-nj)*(1+nj)/Ej))
def mixgeom(a,b): return sqrt(a*b)

def parse(tokens, wall=False):
    """parse a pair_coeff model string (after types). returns dict of raw settings"""
    p = dict(normal=None, damping='viscoelastic', tangential=None, roll='none', twist='none', ld=False,
             nc=[None]*4, tc=[None]*3, rc=[None]*3, wc=[None]*3, E=None, nu=None)
    i = 0
    t = tokens
    while i < len(t):
        k = t[i]
        if k in ('hooke','hertz'):
            p['normal']=k; p['nc'][0]=float(t[i+1]); p['nc'][1]=float(t[i+2]); i+=3
        elif k == 'hertz/material':
            p['normal']=k; p['E']=float(t[i+1]); p['nc'][1]=float(t[i+2]); p['nu']=float(t[i+3]); i+=4
        elif k in ('dmt','jkr'):
            p['normal']=k; p['E']=float(t[i+1]); p['nc'][1]=float(t[i+2]); p['nu']=float(t[i+3]); p['nc'][3]=float(t[i+4]); i+=5
        elif k == 'damping':
            p['damping']=t[i+1]; i+=2
        elif k == 'tangential':
            m = t[i+1]; p['tangential']=m
            if m == 'linear_nohistory':
                p['tc']=[0.0, float(t[i+2]), float(t[i+3])]; i+=4
            else:
                kt = -1.0 if (t[i+2]=='NULL' and m.startswith('mindlin')) else float(t[i+2])
                p['tc']=[kt, float(t[i+3]), float(t[i+4])]; i+=5
        elif k == 'rolling':
            if t[i+1]=='none': i+=2
            else: p['roll']='sds'; p['rc']=[float(x) for x in t[i+2:i+5]]; i+=5
        elif k == 'twisting':
            if t[i+1]=='none': i+=2
            elif t[i+1]=='marshall': p['twist']='marshall'; i+=2
            else: p['twist']='sds'; p['wc']=[float(x) for x in t[i+2:i+5]]; i+=5
        elif k == 'limit_damping':
            p['ld']=True; i+=1
        else:
            break
    return p, i

def pair_coeffs(p):
    """per type pair stored coefficients from pair_coeff I I (coeff())"""
    c = dict(p)
    nc = list(p['nc'])
    if p['damping']=='tsuji': nc[1] = tsuji_pair(nc[1])
    if p['normal'] not in ('hooke','hertz'):
        nc[0] = 4.0/3.0*mixE(p['E'],p['E'],p['nu'],p['nu'])
    tc = list(p['tc'])
    if tc[0] == -1:
        tc[0] = 8*mixG(p['E'],p['E'],p['nu'],p['nu'])
    c['nc']=nc; c['tc']=tc
    return c

def mix(ci, cj, fourthirds=False):
    c = dict(ci)
    nc = [None]*4
    if ci['normal'] in ('hooke','hertz'): nc[0] = mixgeom(ci['nc'][0], cj['nc'][0])
    else:
        nc[0] = mixE(ci['E'],cj['E'],ci['nu'],cj['nu'])
        if fourthirds: nc[0] *= 4.0/3.0
    nc[1] = mixgeom(ci['nc'][1], cj['nc'][1])
    if ci['normal'] in ('jkr','dmt'): nc[3] = mixgeom(ci['nc'][3], cj['nc'][3])
    c['nc']=nc
    c['tc']=[mixgeom(ci['tc'][k], cj['tc'][k]) for k in range(3)]
    if ci['roll']!='none': c['rc']=[mixgeom(ci['rc'][k], cj['rc'][k]) for k in range(3)]
    if ci['twist']=='sds': c['wc']=[mixgeom(ci['wc'][k], cj['wc'][k]) for k in range(3)]
    c['ld'] = False  # uninitialized in LAMMPS; assume 0
    return c

class Layout:
    def __init__(self, models, wall=False, jkr=False):
        th = any(m['tangential'] not in ('linear_nohistory',) for m in models)
        rh = any(m['roll']!='none' for m in models)
        wh = any(m['twist']!='none' for m in models)
        self.th, self.rh, self.wh = th, rh, wh
        self.size = 3*th + 3*rh + wh
        self.t = 0; self.r = 0; self.w = 0
        if rh: self.r = 3 if th else 0
        if wh: self.w = (6 if rh else 3) if th else (3 if rh else 0)
        resc = any(m['tangential'] in ('mindlin_rescale','mindlin_rescale/force') for m in models)
        if wall:
            if jkr: self.size += 1; self.t += 1; self.r += 1; self.w += 1
            if resc: self.size += 1; self.r += 1; self.w += 1
            self.a = self.t + 3
        else:
            if resc: self.size += 1; self.r += 1; self.w += 1
            self.a = 3

class Opts:
    coh_dmt = 0.0     # value used for 'coh' in DMT Fncrit (uninitialized in LAMMPS)

def contact(c, L, h, d, vr, wvec, relrot, ri, meff, Reff, radsum_or_radius, wall=False, touch=None, opts=Opts):
    """common part. d = (delx,dely,delz) with rsq; returns (fx,fy,fz, tor(for arm), twist vec, roll vec, delta)"""
    delx, dely, delz = d
    rsq = delx*delx + dely*dely + delz*delz
    r = sqrt(rsq); rinv = 1.0/r
    nx = delx*rinv; ny = dely*rinv; nz = delz*rinv
    vr1, vr2, vr3 = vr
    vnnr = vr1*nx + vr2*ny + vr3*nz
    vn1 = nx*vnnr; vn2 = ny*vnnr; vn3 = nz*vnnr
    nm = c['normal']
    E = c['nc'][0]
    delta = radsum_or_radius - r
    dR = delta*Reff
    coh = None
    if nm == 'jkr':
        if wall: h[0] = 1.0
        E *= 0.75
        R2 = Reff*Reff
        coh = c['nc'][3]
        dR2 = dR*dR
        t0 = coh*coh*R2*R2*E
        t1 = PI27SQ*t0
        t2 = 8*dR*dR2*E*E*E
        t3 = 4*dR2*E
        sqrt1 = max0(t0*(t1+2*t2))
        t4 = cbrt(t1+t2+THREEROOT3*MY_PI*sqrt(sqrt1))
        t5 = t3/t4 + t4/E
        sqrt2 = max0(2*dR + t5)
        t6 = sqrt(sqrt2)
        sqrt3 = max0(4*dR - t5 + SIXROOT6*coh*MY_PI*R2/(E*t6))
        a = INVROOT6*(t6 + sqrt(sqrt3))
        a2 = a*a
        knfac = c['nc'][0]*a
        TP = 6.28318530717959 if wall else MY_2PI
        Fne = knfac*a2/Reff - TP*a2*sqrt(4*coh*E/(MY_PI*a))
    else:
        knfac = E
        Fne = knfac*delta
        a = sqrt(dR)
        if nm != 'hooke':
            Fne *= a; knfac *= a
        if nm == 'dmt':
            Fne -= 4*MY_PI*c['nc'][3]*Reff
    dm = c['damping']
    if dm == 'velocity': damp_normal = 1
    elif dm == 'mass_velocity': damp_normal = meff
    elif dm == 'viscoelastic': damp_normal = a*meff
    elif dm == 'tsuji': damp_normal = sqrt(meff*knfac)
    pref = c['nc'][1]*damp_normal
    Fdamp = -pref*vnnr
    Fntot = Fne + Fdamp
    if c['ld'] and Fntot < 0.0: Fntot = 0.0
    vt1 = vr1 - vn1; vt2 = vr2 - vn2; vt3 = vr3 - vn3
    wr1, wr2, wr3 = wvec
    vtr1 = vt1 - (nz*wr2-ny*wr3)
    vtr2 = vt2 - (nx*wr3-nz*wr1)
    vtr3 = vt3 - (ny*wr1-nx*wr2)
    vrel = vtr1*vtr1 + vtr2*vtr2 + vtr3*vtr3
    vrel = sqrt(vrel)
    if nm == 'jkr':
        F_pulloff = 3*MY_PI*coh*Reff; Fncrit = fabs(Fne + 2*F_pulloff)
    elif nm == 'dmt':
        cc = rsq if opts.coh_dmt == 'rsq' else opts.coh_dmt
        F_pulloff = 4*MY_PI*cc*Reff; Fncrit = fabs(Fne + 2*F_pulloff)
    else:
        Fncrit = fabs(Fntot)
    tm = c['tangential']
    k_t = c['tc'][0]
    damp_t = c['tc'][1]*pref
    Fscrit = c['tc'][2]*Fncrit
    t0i = L.t
    hu = opts.historyupdate
    DISP = tm in ('linear_history','mindlin','mindlin_rescale')
    FORCE = tm in ('mindlin/force','mindlin_rescale/force')
    if L.th:
        if tm in ('mindlin','mindlin/force'): k_t *= a
        elif tm in ('mindlin_rescale','mindlin_rescale/force'):
            k_t *= a
            if a < h[L.a]:
                factor = a/h[L.a]
                h[t0i] *= factor; h[t0i+1] *= factor; h[t0i+2] *= factor
        if hu:
            rsht = h[t0i]*nx + h[t0i+1]*ny + h[t0i+2]*nz
            if FORCE: fu = fabs(rsht) > EPSILON*Fscrit
            else: fu = fabs(rsht)*k_t > EPSILON*Fscrit
            if fu:
                shrmag = sqrt(h[t0i]*h[t0i] + h[t0i+1]*h[t0i+1] + h[t0i+2]*h[t0i+2])
                h[t0i] -= rsht*nx; h[t0i+1] -= rsht*ny; h[t0i+2] -= rsht*nz
                prjmag = sqrt(h[t0i]*h[t0i] + h[t0i+1]*h[t0i+1] + h[t0i+2]*h[t0i+2])
                scalefac = shrmag/prjmag if prjmag > 0 else 0
                h[t0i] *= scalefac; h[t0i+1] *= scalefac; h[t0i+2] *= scalefac
            if DISP:
                h[t0i] += vtr1*opts.dt; h[t0i+1] += vtr2*opts.dt; h[t0i+2] += vtr3*opts.dt
            else:
                h[t0i] -= k_t*vtr1*opts.dt; h[t0i+1] -= k_t*vtr2*opts.dt; h[t0i+2] -= k_t*vtr3*opts.dt
            if tm in ('mindlin_rescale','mindlin_rescale/force'): h[L.a] = a
        if DISP:
            fs1 = -k_t*h[t0i] - damp_t*vtr1; fs2 = -k_t*h[t0i+1] - damp_t*vtr2; fs3 = -k_t*h[t0i+2] - damp_t*vtr3
        else:
            fs1 = h[t0i] - damp_t*vtr1; fs2 = h[t0i+1] - damp_t*vtr2; fs3 = h[t0i+2] - damp_t*vtr3
        fs = sqrt(fs1*fs1 + fs2*fs2 + fs3*fs3)
        if fs > Fscrit:
            shrmag = sqrt(h[t0i]*h[t0i] + h[t0i+1]*h[t0i+1] + h[t0i+2]*h[t0i+2])
            if shrmag != 0.0:
                if DISP:
                    h[t0i] = -1.0/k_t*(Fscrit*fs1/fs + damp_t*vtr1)
                    h[t0i+1] = -1.0/k_t*(Fscrit*fs2/fs + damp_t*vtr2)
                    h[t0i+2] = -1.0/k_t*(Fscrit*fs3/fs + damp_t*vtr3)
                else:
                    h[t0i] = Fscrit*fs1/fs + damp_t*vtr1
                    h[t0i+1] = Fscrit*fs2/fs + damp_t*vtr2
                    h[t0i+2] = Fscrit*fs3/fs + damp_t*vtr3
                fs1 *= Fscrit/fs; fs2 *= Fscrit/fs; fs3 *= Fscrit/fs
            else: fs1 = fs2 = fs3 = 0.0
    else:
        fs = damp_t*vrel
        Ft = min(Fscrit, fs)/vrel if vrel != 0.0 else 0.0
        fs1 = -Ft*vtr1; fs2 = -Ft*vtr2; fs3 = -Ft*vtr3
    rr1, rr2, rr3 = relrot
    roll = None
    if c['roll'] != 'none':
        vrl1 = Reff*(rr2*nz - rr3*ny); vrl2 = Reff*(rr3*nx - rr1*nz); vrl3 = Reff*(rr1*ny - rr2*nx)
        r0 = L.r
        k_roll, damp_roll = c['rc'][0], c['rc'][1]
        Frcrit = c['rc'][2]*Fncrit
        if hu:
            rolldotn = h[r0]*nx + h[r0+1]*ny + h[r0+2]*nz
            if fabs(rolldotn)*k_roll > EPSILON*Frcrit:
                rollmag = sqrt(h[r0]*h[r0] + h[r0+1]*h[r0+1] + h[r0+2]*h[r0+2])
                h[r0] -= rolldotn*nx; h[r0+1] -= rolldotn*ny; h[r0+2] -= rolldotn*nz
                prjmag = sqrt(h[r0]*h[r0] + h[r0+1]*h[r0+1] + h[r0+2]*h[r0+2])
                scalefac = rollmag/prjmag if prjmag > 0 else 0
                h[r0] *= scalefac; h[r0+1] *= scalefac; h[r0+2] *= scalefac
            h[r0] += vrl1*opts.dt; h[r0+1] += vrl2*opts.dt; h[r0+2] += vrl3*opts.dt
        fr1 = -k_roll*h[r0] - damp_roll*vrl1; fr2 = -k_roll*h[r0+1] - damp_roll*vrl2; fr3 = -k_roll*h[r0+2] - damp_roll*vrl3
        fr = sqrt(fr1*fr1 + fr2*fr2 + fr3*fr3)
        if fr > Frcrit:
            rollmag = sqrt(h[r0]*h[r0] + h[r0+1]*h[r0+1] + h[r0+2]*h[r0+2])
            if rollmag != 0.0:
                h[r0] = -1.0/k_roll*(Frcrit*fr1/fr + damp_roll*vrl1)
                h[r0+1] = -1.0/k_roll*(Frcrit*fr2/fr + damp_roll*vrl2)
                h[r0+2] = -1.0/k_roll*(Frcrit*fr3/fr + damp_roll*vrl3)
                fr1 *= Frcrit/fr; fr2 *= Frcrit/fr; fr3 *= Frcrit/fr
            else: fr1 = fr2 = fr3 = 0.0
        roll = (Reff*(ny*fr3 - nz*fr2), Reff*(nz*fr1 - nx*fr3), Reff*(nx*fr2 - ny*fr1))
    twist = None
    if c['twist'] != 'none':
        magtwist = rr1*nx + rr2*ny + rr3*nz
        if c['twist'] == 'marshall':
            k_tw = 0.5*k_t*a*a; d_tw = 0.5*damp_t*a*a; mu_tw = TWOTHIRDS*a*c['tc'][2]
        else:
            k_tw, d_tw, mu_tw = c['wc']
        if hu: h[L.w] += magtwist*opts.dt
        mtt = -k_tw*h[L.w] - d_tw*magtwist
        sg = (magtwist > 0) - (magtwist < 0)
        Mtcrit = mu_tw*Fncrit
        if fabs(mtt) > Mtcrit:
            h[L.w] = 1.0/k_tw*(Mtcrit*sg - d_tw*magtwist)
            mtt = -Mtcrit*sg
        twist = (mtt*nx, mtt*ny, mtt*nz)
    fx = nx*Fntot + fs1; fy = ny*Fntot + fs2; fz = nz*Fntot + fs3
    tor = (ny*fs3 - nz*fs2, nz*fs1 - nx*fs3, nx*fs2 - ny*fs1)
    return (fx,fy,fz), tor, twist, roll, delta

def max0(x):
    return 0 if 0 > x else x
