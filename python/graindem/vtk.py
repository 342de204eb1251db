"""ParaView files graindem writes: VTK XML PolyData (.vtp, binary appended,
raw, UInt64 block headers) and the .pvd series that indexes them.

    frame = read_vtp("out/shock/dump_0.002000.vtp")
    frame["Points"]        # (n, 3) float64
    frame["id"], frame["velocity"], frame.time
    for time, part, path in read_pvd("out/shock/frames.pvd"): ...
"""
import os
import xml.etree.ElementTree as ET

import numpy as np


class VtkError(ValueError):
    pass


_TYPES = {"Float64": "f8", "Float32": "f4", "Int64": "i8", "Int32": "i4", "UInt64": "u8", "UInt8": "u1"}


class PolyData(dict):
    """The arrays of one .vtp file by name (Points, connectivity, offsets
    and the point, cell and field data), each (n,) or (n, components);
    `time` is the TimeValue field (None when absent)."""

    def __init__(self, arrays, points, verts, polys, time):
        super().__init__(arrays)
        self.points, self.verts, self.polys, self.time = points, verts, polys, time


def read_vtp(path):
    with open(path, "rb") as f:
        raw = f.read()
    marker = b'<AppendedData encoding="raw">'
    at = raw.find(marker)
    if at < 0:
        raise VtkError(f"{path}: no raw appended data (graindem writes binary appended .vtp files)")
    underscore = raw.find(b"_", at + len(marker))
    # the XML before the appended section, its VTKFile element closed
    head = raw[:at].decode("utf-8") + "</VTKFile>"
    try:
        root = ET.fromstring(head)
    except ET.ParseError as e:
        raise VtkError(f"{path}: the XML before the appended data does not parse: {e}") from e
    if root.get("type") != "PolyData":
        raise VtkError(f"{path}: a VTK {root.get('type')} file, not PolyData")
    if root.get("header_type", "UInt32") != "UInt64":
        raise VtkError(f"{path}: block headers of {root.get('header_type', 'UInt32')}, graindem writes UInt64")
    order = "<" if root.get("byte_order") == "LittleEndian" else ">"
    data = raw[underscore + 1:]
    arrays = {}
    for a in root.iter("DataArray"):
        offset = int(a.get("offset"))
        size = int(np.frombuffer(data, dtype=order + "u8", count=1, offset=offset)[0])
        kind = _TYPES.get(a.get("type"))
        if kind is None:
            raise VtkError(f"{path}: array {a.get('Name')} of type {a.get('type')}")
        values = np.frombuffer(data, dtype=order + kind, count=size // np.dtype(kind).itemsize, offset=offset + 8)
        components = int(a.get("NumberOfComponents", "1"))
        arrays[a.get("Name")] = values.reshape(-1, components) if components > 1 else values
    piece = root.find("PolyData/Piece")
    time = arrays.get("TimeValue")
    return PolyData(arrays, int(piece.get("NumberOfPoints")), int(piece.get("NumberOfVerts")),
                    int(piece.get("NumberOfPolys")), float(time[0]) if time is not None else None)


def read_pvd(path):
    """[(time, part, file path)], the paths made absolute from the .pvd's folder."""
    root = ET.parse(path).getroot()
    if root.get("type") != "Collection":
        raise VtkError(f"{path}: not a VTK Collection")
    folder = os.path.dirname(os.path.abspath(path))
    return [(float(d.get("timestep")), int(d.get("part", "0")), os.path.join(folder, d.get("file")))
            for d in root.iter("DataSet")]
