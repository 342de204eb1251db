def read_dump(fn):
    frames = []
    with open(fn) as f:
        lines = f.read().split('\n')
    i = 0
    while i < len(lines):
        if lines[i].startswith('ITEM: TIMESTEP'):
            step = int(lines[i+1]); n = int(lines[i+3])
            cols = lines[i+8].split()[2:]
            atoms = {}
            for k in range(n):
                vals = lines[i+9+k].split()
                d = {c: (float(v) if c not in ('id','type') else int(v)) for c, v in zip(cols, vals)}
                atoms[d['id']] = d
            frames.append((step, atoms))
            i += 9 + n
        else:
            i += 1
    return frames
