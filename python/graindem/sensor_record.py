"""Read a graindem sensor record (.gdsn), the time series of a shock run's
in-situ sensors, as numpy arrays. The file is memory-mapped: a grid
quantity is read from it when asked for, so a record of hundreds of
megabytes opens at once.

    from graindem.sensor_record import read_record
    r = read_record("out/shock/sensors.gdsn")
    f = r.grid("force")          # samples x nz x ny, float32 [N]
    r.times, r.y_center, r.z_center, r.meta["speed"]

The file layout is that of include/graindem/analyze/sensor_record.hpp:
"GDSENSOR", u32 version, u32 byte-order mark, then blocks of u64 size,
payload, u64 FNV-1a 64 checksum: the header, then one block per sample.
"""
import math
import mmap
import struct

import numpy as np

MAGIC = b"GDSENSOR"
BYTE_ORDER_MARK = 0x01020304
VERSIONS = (1, 2, 3, 4)


def fnv1a64(data):
    """FNV-1a 64 of a bytes-like object (the record's block checksum)."""
    h = 0xCBF29CE484222325
    for b in bytes(data):
        h = ((h ^ b) * 0x100000001B3) & 0xFFFFFFFFFFFFFFFF
    return h


class RecordError(ValueError):
    """A file that is not a complete, intact sensor record, with where and why."""


class _Cursor:
    def __init__(self, buf, pos, end, what):
        self.buf, self.pos, self.end, self.what = buf, pos, end, what

    def take(self, n):
        if self.pos + n > self.end:
            raise RecordError(f"{self.what}: truncated at byte {self.pos}")
        p = self.pos
        self.pos += n
        return p

    def unpack(self, fmt):
        size = struct.calcsize(fmt)
        return struct.unpack_from(fmt, self.buf, self.take(size))

    def u64(self):
        return self.unpack("<Q")[0]

    def array(self, dtype):
        n = self.u64()
        dt = np.dtype(dtype)
        p = self.take(n * dt.itemsize)
        return np.frombuffer(self.buf, dtype=dt, count=n, offset=p)

    def string(self):
        n = self.u64()
        p = self.take(n)
        return bytes(self.buf[p:p + n]).decode("utf-8")


class SensorRecord:
    """A shock run's sensor record.

    grid(name)       samples x nz x ny values of one grid quantity (float32)
    quantities       the grid quantities, in the file's order
    times            sample times [s]
    y_center, z_center, column_center   bin and column centres [m]
    heights          samples x columns: mean top-layer height [m] (re-selected each sample)
    tracked          samples x columns: heights of the particles chosen at t = 0 (or None)
    tracked_authors  the same particles' heights under the authors' cut (version 4 on; else None)
    tracers          list per sample of (id, position, velocity, force, present)
    meta             the run's "key value" lines as a dict of strings
    """

    def __init__(self, path, verify=False, keep_complete=False):
        with open(path, "rb") as f:
            self._map = mmap.mmap(f.fileno(), 0, access=mmap.ACCESS_READ)
        buf = self._map
        self.path = path
        if len(buf) < 16 or buf[:8] != MAGIC:
            raise RecordError(f"{path}: not a graindem sensor record (no GDSENSOR header)")
        self.version, bom = struct.unpack_from("<II", buf, 8)
        if bom != BYTE_ORDER_MARK:
            raise RecordError(f"{path}: written with another byte order")
        if self.version not in VERSIONS:
            raise RecordError(f"{path}: version {self.version}; this reader knows {VERSIONS}")
        pos = 16
        header, pos = self._block(pos, "header", 0, verify)
        if header is None:
            raise RecordError(f"{path}: the header is truncated")
        self._read_header(header)
        nq, nb, nc = len(self.quantities), self.ny * self.nz, len(self.column_center)
        self.times = []
        grid_offsets, heights, tracked, tracked_authors, self.tracers = [], [], [], [], []
        k = 0
        while pos < len(buf):
            block, next_pos = self._block(pos, "sample", k, verify)
            if block is None:
                if keep_complete:
                    break
                raise RecordError(f"{path}: sample {k} at byte {pos} is truncated (keep_complete=True keeps the samples before it)")
            c = _Cursor(buf, block[0], block[1], f"{path}: sample {k}")
            self.times.append(c.unpack("<d")[0])
            n = c.u64()
            if n != nq * nb:
                raise RecordError(f"{path}: sample {k} holds {n} grid values, the header announces {nq * nb}")
            grid_offsets.append(c.take(4 * n))
            heights.append(c.array("<f4").copy())
            row = []
            for _ in self.tracer_ids:
                tid = c.unpack("<q")[0]
                v = c.unpack("<9d")
                present = c.unpack("<B")[0] != 0
                row.append((tid, v[0:3], v[3:6], v[6:9], present))
            self.tracers.append(row)
            if len(self.tracked_ids):
                tracked.append(c.array("<f4").copy())
                if self.version >= 4:
                    tracked_authors.append(c.array("<f4").copy())
            pos = next_pos
            k += 1
        self.times = np.array(self.times)
        self._grid_offsets = grid_offsets
        self.heights = np.array(heights, dtype=np.float32).reshape(len(self.times), nc)
        self.tracked = np.array(tracked, dtype=np.float32).reshape(len(self.times), nc) if tracked else None
        self.tracked_authors = (np.array(tracked_authors, dtype=np.float32).reshape(len(self.times), nc)
                                if tracked_authors else None)

    def close(self):
        """Releases the file (arrays from grid() are copies and stay valid)."""
        self._map.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def _block(self, pos, what, index, verify):
        buf = self._map
        if pos + 8 > len(buf):
            return None, pos
        (n,) = struct.unpack_from("<Q", buf, pos)
        start, end = pos + 8, pos + 8 + n
        if end + 8 > len(buf):
            return None, pos
        (stored,) = struct.unpack_from("<Q", buf, end)
        if verify and fnv1a64(buf[start:end]) != stored:
            raise RecordError(f"{self.path}: {what} {index} at byte {pos}: checksum mismatch, the file is corrupted")
        return (start, end), end + 8

    def _read_header(self, block):
        c = _Cursor(self._map, block[0], block[1], f"{self.path}: header")
        y_lo, y_hi, z_lo, z_hi, b, width = c.unpack("<6d")
        packing = c.unpack("<B")[0] != 0
        cy_lo, cy_hi, cbin, cwidth = c.unpack("<4d")
        self.column_top = c.u64()
        self.top = c.u64()
        self.tracer_ids = c.array("<q").copy()
        self.quantities = [c.string() for _ in range(c.u64())]
        self.meta_text = c.string()
        self.tracked_ids = c.array("<q").copy() if self.version >= 2 else np.zeros(0, dtype="<q")
        self.inside_bins = (c.unpack("<B")[0] != 0) if self.version >= 3 else False
        self.grid_spec = dict(y_lo=y_lo, y_hi=y_hi, z_lo=z_lo, z_hi=z_hi, bin=b, width=width, packing=packing)
        self.ny = int(math.ceil((y_hi - y_lo) / b - 1e-9))
        self.nz = int(math.ceil((z_hi - z_lo) / b - 1e-9))
        self.y_center = y_lo + (np.arange(self.ny) + 0.5) * b
        self.z_center = z_lo + (np.arange(self.nz) + 0.5) * b
        nc = int(math.ceil((cy_hi - cy_lo) / cbin - 1e-9))
        self.column_center = cy_lo + (np.arange(nc) + 0.5) * cbin
        self.meta = {}
        for line in self.meta_text.splitlines():
            key, _, value = line.partition(" ")
            if key:
                self.meta[key] = value

    def grid(self, name):
        """One grid quantity, samples x nz x ny (bin (k, j) is z_center[k], y_center[j])."""
        if name not in self.quantities:
            raise KeyError(f"no quantity '{name}'; the record has {', '.join(self.quantities)}")
        q = self.quantities.index(name)
        nb = self.ny * self.nz
        out = np.empty((len(self.times), self.nz, self.ny), dtype=np.float32)
        for k, off in enumerate(self._grid_offsets):
            out[k] = np.frombuffer(self._map, dtype="<f4", count=nb, offset=off + 4 * q * nb).reshape(self.nz, self.ny)
        return out


def read_record(path, verify=False, keep_complete=False):
    return SensorRecord(path, verify=verify, keep_complete=keep_complete)


# The unit of each grid quantity (docs/sensors.md).
UNITS = {
    "count": "particles", "count_in": "particles",
    "force": "N", "force_y": "N", "force_in": "N", "force_y_in": "N",
    "overlap": "m", "overlap_pp": "m", "overlap_in": "m", "overlap_pp_in": "m",
    "vx": "m/s", "vy": "m/s", "vz": "m/s", "speed": "m/s",
    "vx_in": "m/s", "vy_in": "m/s", "vz_in": "m/s", "speed_in": "m/s",
    "sxx": "N m", "syy": "N m", "szz": "N m", "sxy": "N m", "sxz": "N m", "syz": "N m",
    "phi": "1",
}


def to_hdf5(record, path, compression="gzip"):
    """Writes a record to HDF5 (h5py): /grid/<quantity> (samples x nz x ny,
    with its unit), /time, /y_center, /z_center, /columns/{center,height,
    tracked}, /tracers/{id,position,velocity,force,present}, and the run's
    meta lines as attributes of the root. MATLAB reads it with h5read."""
    import h5py

    with h5py.File(path, "w") as h:
        h.attrs["graindem_record_version"] = record.version
        h.attrs["source"] = str(record.path)
        for key, value in record.meta.items():
            h.attrs["meta." + key] = value
        for key, value in record.grid_spec.items():
            h.attrs["grid." + key] = value
        h.create_dataset("time", data=record.times).attrs["unit"] = "s"
        h.create_dataset("y_center", data=record.y_center).attrs["unit"] = "m"
        h.create_dataset("z_center", data=record.z_center).attrs["unit"] = "m"
        g = h.create_group("grid")
        for name in record.quantities:
            d = g.create_dataset(name, data=record.grid(name), compression=compression)
            d.attrs["unit"] = UNITS.get(name, "")
            d.attrs["dimensions"] = "time, z, y"
        c = h.create_group("columns")
        c.create_dataset("center", data=record.column_center).attrs["unit"] = "m"
        c.create_dataset("height", data=record.heights).attrs["unit"] = "m"
        if record.tracked is not None:
            c.create_dataset("tracked", data=record.tracked).attrs["unit"] = "m"
            c.create_dataset("tracked_ids", data=record.tracked_ids)
        if record.tracked_authors is not None:
            c.create_dataset("tracked_authors", data=record.tracked_authors).attrs["unit"] = "m"
        if len(record.tracer_ids):
            t = h.create_group("tracers")
            t.create_dataset("id", data=record.tracer_ids)
            for k, name in enumerate(("position", "velocity", "force"), start=1):
                arr = np.array([[row[k] for row in sample] for sample in record.tracers])
                t.create_dataset(name, data=arr).attrs["unit"] = ("m", "m/s", "N")[k - 1]
            t.create_dataset("present", data=np.array([[row[4] for row in s] for s in record.tracers]))
    return path
