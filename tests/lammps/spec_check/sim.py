import sys, math
from model import *
from readdump import read_dump
import gen

def run(name, pair_i_first=True, fourthirds=False, coh_dmt=0.0, nsteps=None, verbose=True, boundaries=(), retsuji=True, dumpname=None, sortfreq=0, sortbin=1.0, negate='all', wiggle=None, shear=None, q2=True):
    frames = read_dump((dumpname or name) + '.dump')
    s0, a0 = frames[0]
    ids = sorted(a0)
    A = {i: dict(a0[i]) for i in ids}
    X = {i: [A[i]['x'], A[i]['y'], A[i]['z']] for i in ids}
    V = {i: [A[i]['vx'], A[i]['vy'], A[i]['vz']] for i in ids}
    W = {i: [A[i]['omegax'], A[i]['omegay'], A[i]['omegaz']] for i in ids}
    R = {i: A[i]['radius'] for i in ids}; M = {i: A[i]['mass'] for i in ids}
    T = {i: A[i]['type'] for i in ids}
    dt = 1e-4
    opts = Opts(); opts.dt = dt; opts.coh_dmt = coh_dmt
    wall = name.startswith('W')
    if not wall:
        specs = gen.PAIR[name]
        coeffs = {}
        for sline in specs:
            tk = sline.split()
            p, _ = parse(tk[2:])
            c = pair_coeffs(p)
            if tk[0] == '*':
                for a in (1,2):
                    for b in (1,2): coeffs[(a,b)] = c
            else:
                coeffs[(int(tk[0]),int(tk[1]))] = c
        if (1,2) not in coeffs:
            coeffs[(1,2)] = coeffs[(2,1)] = mix(coeffs[(1,1)], coeffs[(2,2)], fourthirds)
            if q2:  # observed: model enums of a mixed pair are 0 (uninitialised memory), see spec Q2
                m = dict(coeffs[(1,2)])
                m.update(normal='hooke', damping='velocity', tangential='linear_nohistory', roll='none', twist='none', ld=False)
                m['nc'] = [mixgeom(coeffs[(1,1)]['nc'][0], coeffs[(2,2)]['nc'][0]), m['nc'][1], None, None]
                coeffs[(1,2)] = coeffs[(2,1)] = m
        L = Layout(list(coeffs.values()))
        hist = [0.0]*L.size; touch = [0]
    else:
        tk = gen.WALL[name].split()[1:]
        p, _ = parse(tk, wall=True)
        cw = dict(p); nc = list(p['nc'])
        if p['normal'] not in ('hooke','hertz'):
            nc[0] = p['E']/(2*(1-p['nu']))*1.333333333333333
        tc = list(p['tc'])
        if tc[0] == -1: tc[0] = p['E']/4*(2-p['nu'])*(1+p['nu'])
        if p['damping'] == 'tsuji': nc[1] = tsuji_wall(nc[1])
        cw['nc'] = nc; cw['tc'] = tc
        L = Layout([cw], wall=True, jkr=(p['normal']=='jkr'))
        hist = [0.0]*L.size
    def forces(setup):
        opts.historyupdate = not setup
        F = {i: [0.0,0.0,0.0] for i in ids}; TQ = {i: [0.0,0.0,0.0] for i in ids}
        if not wall:
            i, j = owner[0]
            c = coeffs[(T[i],T[j])]
            d = (X[i][0]-X[j][0], X[i][1]-X[j][1], X[i][2]-X[j][2])
            rsq = d[0]*d[0]+d[1]*d[1]+d[2]*d[2]
            radsum = R[i]+R[j]
            E = c['nc'][0]; Reff = R[i]*R[j]/radsum
            if c['normal'] == 'jkr':
                E *= 0.75
                if touch[0]:
                    R2 = Reff*Reff; coh = c['nc'][3]
                    a = cbrt(9.0*MY_PI*coh*R2/(4*E))
                    dp = a*a/Reff - 2*sqrt(MY_PI*coh*a/E)
                    dist = radsum - dp
                    tf = rsq < dist*dist
                else: tf = rsq < radsum*radsum
            else: tf = rsq < radsum*radsum
            if not tf:
                touch[0] = 0
                for k in range(L.size): hist[k] = 0.0
                return F, TQ
            touch[0] = 1
            vr = (V[i][0]-V[j][0], V[i][1]-V[j][1], V[i][2]-V[j][2])
            wv = tuple(R[i]*W[i][k] + R[j]*W[j][k] for k in range(3))
            rr = tuple(W[i][k] - W[j][k] for k in range(3))
            meff = M[i]*M[j]/(M[i]+M[j])
            (fx,fy,fz), tor, tw, rl, delta = contact(c, L, hist, d, vr, wv, rr, R[i], meff, Reff, radsum, opts=opts)
            F[i] = [F[i][0]+fx, F[i][1]+fy, F[i][2]+fz]
            dtc = R[i]-0.5*delta
            TQ[i] = [TQ[i][k] - dtc*tor[k] for k in range(3)]
            if tw: TQ[i] = [TQ[i][k] + tw[k] for k in range(3)]
            if rl: TQ[i] = [TQ[i][k] + rl[k] for k in range(3)]
            F[j] = [F[j][0]-fx, F[j][1]-fy, F[j][2]-fz]
            dtc = R[j]-0.5*delta
            TQ[j] = [TQ[j][k] - dtc*tor[k] for k in range(3)]
            if tw: TQ[j] = [TQ[j][k] - tw[k] for k in range(3)]
            if rl: TQ[j] = [TQ[j][k] - rl[k] for k in range(3)]
        else:
            i = ids[0]; c = cw
            wlo = -5.0; whi = 1.0e20
            vwall = [0.0, 0.0, 0.0]
            if wiggle:
                ax, A, per = wiggle
                om = 2.0*MY_PI/per
                arg = om*(curstep[0])*dt
                if ax == 2:
                    wlo = -5.0 + A - A*math.cos(arg); whi = 1.0e20 + A - A*math.cos(arg)
                vwall[ax] = A*om*math.sin(arg)
            elif shear:
                vwall[shear[0]] = shear[1]
            del1 = X[i][2] - wlo; del2 = whi - X[i][2]
            dz = del1 if del1 < del2 else -del2
            d = (0.0, 0.0, dz)
            rsq = dz*dz
            rad = R[i]
            if c['normal'] == 'jkr':
                coh = c['nc'][3]; E = c['nc'][0]*0.75
                a = cbrt(9*MY_PI*coh*R[i]/(4*E))
                rad = R[i] + (a*a/R[i] - 2*sqrt(MY_PI*coh*a/E))
            if rsq > rad*rad:
                for k in range(L.size): hist[k] = 0.0
                return F, TQ
            if c['normal'] == 'jkr' and hist[0] == 0 and rsq > R[i]*R[i]:
                for k in range(L.size): hist[k] = 0.0
                return F, TQ
            vr = (V[i][0]-vwall[0], V[i][1]-vwall[1], V[i][2]-vwall[2])
            wv = tuple(R[i]*W[i][k] for k in range(3))
            rr = tuple(W[i])
            (fx,fy,fz), tor, tw, rl, delta = contact(c, L, hist, d, vr, wv, rr, R[i], M[i], R[i], R[i], wall=True, opts=opts)
            F[i] = [F[i][0]+fx, F[i][1]+fy, F[i][2]+fz]
            TQ[i] = [TQ[i][k] - R[i]*tor[k] for k in range(3)]
            if tw: TQ[i] = [TQ[i][k] + tw[k] for k in range(3)]
            if rl: TQ[i] = [TQ[i][k] + rl[k] for k in range(3)]
        return F, TQ
    curstep = [0]
    owner = [((ids[0], ids[1]) if pair_i_first else (ids[1], ids[0])) if len(ids) > 1 else None]
    nswap = [0]
    def sortorder():
        def ibin(i):
            ix = int((X[i][0]+5.0)*(1.0/sortbin)); iy = int((X[i][1]+5.0)*(1.0/sortbin)); iz = int((X[i][2]+5.0)*(1.0/sortbin))
            nb = int(10.0/sortbin)
            return iz*nb*nb + iy*nb + ix
        return sorted(ids, key=lambda i: (ibin(i), order.index(i)))
    order = list(ids)
    if sortfreq:
        order = sortorder(); owner[0] = (order[0], order[1])
    F, TQ = forces(True)
    dtf = 0.5*dt*1.0; dtfrot = dtf/0.4
    keys = ['x','y','z','vx','vy','vz','omegax','omegay','omegaz','fx','fy','fz','tqx','tqy','tqz']
    def compare(step, fr):
        bad = []
        for i in ids:
            mine = X[i]+V[i]+W[i]+F[i]+TQ[i]
            for k, mv in zip(keys, mine):
                if fr[i][k] != mv: bad.append((i, k, fr[i][k], mv))
        return bad
    nbad = 0; first = None; contact_steps = 0
    b = compare(0, a0)
    if b: nbad += 1; first = first or (0, b)
    for n, (step, fr) in enumerate(frames[1:], 1):
        if nsteps and n > nsteps: break
        for i in ids:
            dtfm = dtf/M[i]
            for k in range(3): V[i][k] += dtfm*F[i][k]
            for k in range(3): X[i][k] += dt*V[i][k]
            dti = dtfrot/(R[i]*R[i]*M[i])
            for k in range(3): W[i][k] += dti*TQ[i][k]
        curstep[0] = step
        if sortfreq and step % sortfreq == 0:
            neworder = sortorder()
            order[:] = neworder
            if (neworder[0], neworder[1]) != owner[0]:
                owner[0] = (neworder[0], neworder[1]); nswap[0] += 1
                for k in range(L.size):
                    if negate == 'all' or (negate == 'tangential' and k < 3):
                        hist[k] = -hist[k]
        F, TQ = forces(False)
        if any(F[i] != [0.0,0.0,0.0] for i in ids): contact_steps += 1
        for i in ids:
            dtfm = dtf/M[i]
            for k in range(3): V[i][k] += dtfm*F[i][k]
            dti = dtfrot/(R[i]*R[i]*M[i])
            for k in range(3): W[i][k] += dti*TQ[i][k]
        b = compare(step, fr)
        if b:
            nbad += 1
            if first is None: first = (step, b)
        if step in boundaries:
            if wall and retsuji and cw['damping'] == 'tsuji':
                cw['nc'][1] = tsuji_wall(cw['nc'][1])
            F, TQ = forces(True)
    if verbose:
        print(name, 'swaps', nswap[0], 'frames', len(frames), 'contact steps', contact_steps, 'mismatched frames', nbad, 'first', first if first is None else (first[0], first[1][:3]))
    return nbad

if __name__ == '__main__':
    kw = {}
    for a in sys.argv[2:]:
        k, v = a.split('='); kw[k] = eval(v)
    run(sys.argv[1], **kw)
