"""A graindem checkpoint (.gdck): its sections, the run's metadata, and the
particles of its simulation section as numpy arrays.

    from graindem.checkpoint import read_checkpoint
    ck = read_checkpoint("out/prepare/bed.gdck")
    ck.meta["world.density"], ck.dt, ck.particles["z"], ck.particles["id"]

The layout is that of include/graindem/io/checkpoint.hpp (a checksummed
header, then named sections) and of the simulation's save_state: the run's
time step and skin, the material table, then the particles with every field
(x y z vx vy vz wx wy wz fx fy fz tx ty tz radius mass), type, id, groups,
motion flag and attached fields. The rest of the section (neighbour list,
contact history, walls) is not read here.
"""
import struct

import numpy as np

from .sensor_record import fnv1a64

MAGIC = b"GDCKPT\r\n"
FIELDS = ["x", "y", "z", "vx", "vy", "vz", "wx", "wy", "wz", "fx", "fy", "fz", "tx", "ty", "tz", "radius", "mass"]
MOTION = {0: "integrated", 1: "driven"}


class CheckpointError(ValueError):
    """A file that is not an intact graindem checkpoint, with why."""


class _Reader:
    def __init__(self, data, what):
        self.data, self.pos, self.what = data, 0, what

    def take(self, n):
        if self.pos + n > len(self.data):
            raise CheckpointError(f"{self.what}: truncated at byte {self.pos}")
        p = self.pos
        self.pos += n
        return p

    def get(self, fmt):
        return struct.unpack_from(fmt, self.data, self.take(struct.calcsize(fmt)))

    def u64(self):
        return self.get("<Q")[0]

    def string(self):
        n = self.u64()
        p = self.take(n)
        return bytes(self.data[p:p + n]).decode("utf-8")

    def tag(self, name):
        t = self.string()
        if t != name:
            raise CheckpointError(f"{self.what}: expected block '{name}', found '{t[:40]}'")

    def array(self, dtype):
        n = self.u64()
        dt = np.dtype(dtype)
        p = self.take(n * dt.itemsize)
        return np.frombuffer(self.data, dtype=dt, count=n, offset=p).copy()


class Checkpoint:
    """sections (name -> bytes), meta (dict of the "meta" section's lines, if
    any), dt, skin, materials, coefficients (the contact law's, name -> types x
    types array; None in files from before they were stored), particles (dict
    of numpy arrays of the stored particles), next_id, attached (name ->
    values x components), groups."""

    def __init__(self, path, verify=True):
        self.path = path
        with open(path, "rb") as f:
            raw = f.read()
        if len(raw) < 32:
            raise CheckpointError(f"{path}: {len(raw)} bytes is too short for a checkpoint header (truncated?)")
        if raw[:8] != MAGIC:
            raise CheckpointError(f"{path} is not a graindem checkpoint (wrong magic bytes)")
        version, order, size, checksum = struct.unpack_from("<IIQQ", raw, 8)
        if order != 0x01020304:
            raise CheckpointError(f"{path} was written on a machine of the other byte order")
        if version != 1:
            raise CheckpointError(f"{path} has checkpoint format version {version}; this reader reads version 1")
        payload = memoryview(raw)[32:]
        if size != len(payload):
            raise CheckpointError(f"{path}: the header announces {size} bytes of content, the file holds {len(payload)}")
        if verify and fnv1a64(payload) != checksum:
            raise CheckpointError(f"{path}: checksum mismatch, the file is corrupted")
        r = _Reader(payload, path)
        self.sections = {}
        for _ in range(r.u64()):
            name = r.string()
            n = r.u64()
            self.sections[name] = payload[r.take(n):r.pos]
        self.meta = {}
        if "meta" in self.sections:
            text = _Reader(self.sections["meta"], f"{path}: meta").string()
            for line in text.splitlines():
                key, _, value = line.partition(" ")
                if key:
                    self.meta[key] = value
        if "simulation" not in self.sections:
            raise CheckpointError(f"{path}: no simulation section")
        self._read_simulation(_Reader(self.sections["simulation"], f"{path}: simulation"))

    def _read_simulation(self, r):
        r.tag("simulation")
        self.history_size, self.external_count = r.u64(), r.u64()
        self.dt, self.skin = r.get("<2d")
        self.sort_every = r.u64()
        self.force_loop = r.get("<i")[0]
        (n,) = r.get("<i")
        # -2 marks the material table followed by the contact law's
        # coefficient table (files without it are read too)
        with_coefficients = n == -2
        if with_coefficients:
            (n,) = r.get("<i")
        if not 1 <= n <= 4096:
            raise CheckpointError(f"{r.what}: {n} material types is not plausible")
        types = [dict(zip(("youngs_modulus", "poisson_ratio"), r.get("<2d"))) for _ in range(n)]
        names = ("restitution", "friction", "rolling_friction", "rolling_damping", "cohesion_energy_density")
        pairs = [[dict(zip(names, r.get("<5d"))) for _ in range(n)] for _ in range(n)]
        self.materials = {"types": types, "interactions": pairs}
        # the law's coefficients by name ("hertz.youngs_effective", ...), each
        # an n x n array over the pairs of types; None for older files
        self.coefficients = None
        if with_coefficients:
            (tn,) = r.get("<i")
            fields = r.u64()
            if not (1 <= tn <= 4096 and fields <= 4096):
                raise CheckpointError(f"{r.what}: a coefficient table of {fields} fields for {tn} types is not plausible")
            keys = [r.string() for _ in range(fields)]
            values = r.array("<f8")
            if values.size != fields * tn * tn:
                raise CheckpointError(f"{r.what}: the coefficient table holds {values.size} values, not "
                                      f"{fields} for each of {tn} x {tn} type pairs")
            table = values.reshape(tn, tn, fields)
            self.coefficients = {k: table[:, :, q].copy() for q, k in enumerate(keys)}
        r.tag("particles")
        count = r.u64()
        self.next_id = r.get("<q")[0]
        p = {}
        for name in FIELDS:
            p[name] = r.array("<f8")[:count]
        p["type"] = r.array("<i4")[:count]
        p["id"] = r.array("<i8")[:count]
        p["groups"] = r.array("<u4")[:count]
        p["motion"] = r.array("<u1")[:count]
        self.particles = p
        self.attached = {}
        for _ in range(r.u64()):
            name = r.string()
            comps = r.u64()
            values = r.array("<f8")
            self.attached[name] = values[: count * comps].reshape(count, comps) if comps else values
        self.group_names = [r.string() for _ in range(32)]

    def __len__(self):
        return len(self.particles["id"])

    def group(self, name):
        """The particles in the named group (a boolean mask)."""
        if name not in self.group_names:
            raise KeyError(f"no group '{name}'; the checkpoint has {', '.join(g for g in self.group_names if g)}")
        bit = 1 << self.group_names.index(name)
        return (self.particles["groups"] & bit) != 0


def read_checkpoint(path, verify=True):
    return Checkpoint(path, verify=verify)
