"""VTK XML PolyData (.vtp) and collection (.pvd) writers for DEM snapshots, readable by ParaView.

Data are inline base64 binary (``format="binary"``, ``header_type="UInt64"``, little-endian): each
DataArray is one base64 block of an 8-byte byte count followed by the raw values. Files are written
to ``path + ".tmp"`` and renamed, so an interrupted run never leaves a half-written file.

Field arrays map to VTK types as: bool -> UInt8, integer -> Int64, float -> Float64; an (n, 2)
array becomes a 3-component vector with z = 0. In ParaView, apply Glyph (sphere, scale by
"radius_m", scale factor 2) to a particles file to see the particles at their true size.

Each file may carry FieldData: one value per name for the whole file. "TimeValue" is the name
ParaView and VTK's readers take as the file's time, so one frame opened alone still knows it.
"""

from __future__ import annotations

import base64
import contextlib
import math
import os
import xml.etree.ElementTree as ET
from xml.sax.saxutils import quoteattr

import numpy as np

_HEADER = np.dtype("<u8")
_READ_TYPES = {"Int8": "<i1", "UInt8": "<u1", "Int16": "<i2", "UInt16": "<u2", "Int32": "<i4",
               "UInt32": "<u4", "Int64": "<i8", "UInt64": "<u8", "Float32": "<f4", "Float64": "<f8"}
_CELL_KINDS = ("Verts", "Lines", "Strips", "Polys")
#: The particles' radius array, m: the writer's own, and the Scalars ParaView's Glyph scales by.
RADIUS = "radius_m"


def _points(name, value, min_count=0):
    a = np.asarray(value, dtype=float)
    if a.size == 0:
        a = a.reshape(0, 2)
    if a.ndim != 2 or a.shape[1] != 2:
        raise ValueError(f"{name} must have shape (n, 2), got {a.shape}")
    if len(a) < min_count:
        raise ValueError(f"{name} needs at least {min_count} points, got {len(a)}")
    if not np.all(np.isfinite(a)):
        raise ValueError(f"{name} must be finite")
    return a


def _field(name, value, n):
    """(VTK type, little-endian array (n,) or (n, 3)) for one field of n entries."""
    if not isinstance(name, str) or not name.strip():
        raise ValueError(f"field names must be non-empty strings, got {name!r}")
    a = np.asarray(value)
    if a.ndim == 0 or len(a) != n or a.ndim > 2 or (a.ndim == 2 and a.shape[1] != 2):
        raise ValueError(f"field {name!r} must have shape ({n},) or ({n}, 2), got {a.shape}")
    if a.dtype == bool:
        vtype, a = "UInt8", a.astype("<u1")
    elif np.issubdtype(a.dtype, np.integer):
        if a.size and np.issubdtype(a.dtype, np.unsignedinteger) and a.max() > np.iinfo(np.int64).max:
            raise ValueError(f"field {name!r} has values too large for Int64")
        vtype, a = "Int64", a.astype("<i8")
    elif np.issubdtype(a.dtype, np.floating):
        vtype, a = "Float64", a.astype("<f8")
    else:
        raise ValueError(f"field {name!r} must be bool, integer or float, got dtype {a.dtype}")
    if a.ndim == 2:
        a = np.column_stack([a, np.zeros(n, a.dtype)])
    return vtype, a


def _fields(fields, n, reserved=()):
    if bad := [name for name in (fields or {}) if name in reserved]:
        raise ValueError(f"field {bad[0]!r} is reserved (written by the writer itself)")
    return {name: _field(name, value, n) for name, value in (fields or {}).items()}


def _data_array(vtype, a, name, tuples=False):
    """One binary DataArray; `tuples` states its length, as FieldData's arrays must."""
    a = np.ascontiguousarray(a)
    comps = 1 if a.ndim == 1 else a.shape[1]
    raw = a.tobytes()
    payload = base64.b64encode(np.array(len(raw), _HEADER).tobytes() + raw).decode("ascii")
    count = f' NumberOfTuples="{len(a)}"' if tuples else ""
    return (f'<DataArray type="{vtype}" Name={quoteattr(name)} NumberOfComponents="{comps}"{count} '
            f'format="binary">{payload}</DataArray>\n')


def _attribute_block(tag, arrays, scalars=None):
    attrs = f" Scalars={quoteattr(scalars)}" if scalars else ""
    vectors = [k for k, (_, a) in arrays.items() if a.ndim == 2 and a.shape[1] == 3]
    if vectors:
        attrs += f" Vectors={quoteattr(vectors[0])}"
    body = "".join(_data_array(t, a, k) for k, (t, a) in arrays.items())
    return f"<{tag}{attrs}>\n{body}</{tag}>\n"


def _atomic_write(path, text):
    path = os.fspath(path)
    tmp = path + ".tmp"
    try:
        with open(tmp, "w", encoding="utf-8", newline="\n") as f:
            f.write(text)
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(OSError):
            os.remove(tmp)
        raise


def _field_data(values):
    """The FieldData block of {name: one finite number} (empty without any)."""
    if not values:
        return ""
    arrays = []
    for name, value in values.items():
        v = float(value)
        if not math.isfinite(v):
            raise ValueError(f"field data {name!r} must be finite, got {value!r}")
        arrays.append(_data_array("Float64", np.array([v], "<f8"), name, tuples=True))
    return "<FieldData>\n" + "".join(arrays) + "</FieldData>\n"


def _write_polydata(path, xy, cells, point_data=None, cell_data=None, scalars=None, field_data=None):
    """cells: {"Verts"|"Lines"|"Polys": (connectivity, offsets)}; None means one vertex per point;
    field_data: {name: number} for the whole file ("TimeValue": its time, s)."""
    cells = cells or {"Verts": (np.arange(len(xy)), np.arange(1, len(xy) + 1))}
    xyz = np.column_stack([xy, np.zeros(len(xy))])
    counts = {k: len(cells[k][1]) if k in cells else 0 for k in _CELL_KINDS}
    piece = " ".join([f'NumberOfPoints="{len(xy)}"'] + [f'NumberOf{k}="{c}"' for k, c in counts.items()])
    parts = ['<?xml version="1.0"?>\n',
             '<VTKFile type="PolyData" version="1.0" byte_order="LittleEndian" header_type="UInt64">\n',
             "<PolyData>\n", _field_data(field_data), f"<Piece {piece}>\n",
             _attribute_block("PointData", point_data or {}, scalars),
             _attribute_block("CellData", cell_data or {}),
             "<Points>\n", _data_array("Float64", xyz, "Points"), "</Points>\n"]
    for kind in _CELL_KINDS:
        conn, off = cells.get(kind, (np.zeros(0, np.int64), np.zeros(0, np.int64)))
        parts += [f"<{kind}>\n", _data_array("Int64", np.asarray(conn, "<i8"), "connectivity"),
                  _data_array("Int64", np.asarray(off, "<i8"), "offsets"), f"</{kind}>\n"]
    parts.append("</Piece>\n</PolyData>\n</VTKFile>\n")
    _atomic_write(path, "".join(parts))


def write_particles(path, positions, radii, fields=None, field_data=None):
    """One vertex per particle at `positions` ((N, 2) m), with PointData "radius_m" (`radii`, (N,)
    m; the active Scalars) plus `fields`, and FieldData `field_data` ({name: number}, e.g.
    "TimeValue")."""
    x = _points("positions", positions)
    r = np.asarray(radii, dtype=float)
    if r.shape != (len(x),):
        raise ValueError(f"radii must have shape ({len(x)},), got {r.shape}")
    if not np.all(np.isfinite(r)) or np.any(r <= 0):
        raise ValueError("radii must be finite and positive")
    data = {RADIUS: ("Float64", r.astype("<f8"))}
    data.update(_fields(fields, len(x), reserved=(RADIUS,)))
    _write_polydata(path, x, None, point_data=data, scalars=RADIUS, field_data=field_data)


def write_bonds(path, positions, pairs, fields=None, field_data=None):
    """One line cell per bond between the particles at `positions` ((N, 2) m; `pairs` (m, 2)
    indices into them) with CellData `fields` and FieldData `field_data`."""
    x = _points("positions", positions)
    p = np.asarray(pairs)
    if p.size == 0:
        p = np.zeros((0, 2), np.int64)
    if p.ndim != 2 or p.shape[1] != 2 or not (np.issubdtype(p.dtype, np.integer) or p.dtype == bool):
        raise ValueError(f"pairs must be an integer array of shape (m, 2), got {p.dtype} {p.shape}")
    if p.size and (p.min() < 0 or p.max() >= len(x)):
        raise ValueError(f"pairs index out of range for {len(x)} positions")
    m = len(p)
    cells = {"Lines": (p.astype(np.int64).ravel(), 2 * np.arange(1, m + 1))}
    _write_polydata(path, x, cells, cell_data=_fields(fields, m), field_data=field_data)


def write_cracks(path, points, fields=None, field_data=None):
    """One vertex per crack at `points` (m, 2) with PointData `fields` and FieldData
    `field_data`; m may be 0."""
    x = _points("points", points)
    _write_polydata(path, x, None, point_data=_fields(fields, len(x)), field_data=field_data)


def write_polygon(path, vertices, field_data=None):
    """A closed polygon (e.g. the cutter) as one Polys cell, with FieldData `field_data`; a
    repeated closing vertex is dropped."""
    v = _points("vertices", vertices, min_count=3)
    if len(v) > 3 and np.array_equal(v[0], v[-1]):
        v = v[:-1]
    _write_polydata(path, v, {"Polys": (np.arange(len(v)), [len(v)])}, field_data=field_data)


def write_collection(path, entries):
    """A ParaView .pvd collection; entries are (time_s, part, file) or (time_s, file) (part 0).

    `file` should be relative to the .pvd's folder. Several parts may share a timestep.
    """
    lines = ['<?xml version="1.0"?>\n',
             '<VTKFile type="Collection" version="0.1" byte_order="LittleEndian">\n<Collection>\n']
    for i, entry in enumerate(entries):
        if len(entry) == 2:
            (time, file), part = entry, 0
        elif len(entry) == 3:
            time, part, file = entry
        else:
            raise ValueError(f"entries[{i}] must be (time, part, file) or (time, file)")
        time = float(time)
        if not math.isfinite(time):
            raise ValueError(f"entries[{i}] time must be finite, got {time}")
        if isinstance(part, bool) or int(part) != part or part < 0:
            raise ValueError(f"entries[{i}] part must be a non-negative integer, got {part!r}")
        if not (name := os.fspath(file).replace(os.sep, "/")):
            raise ValueError(f"entries[{i}] file must not be empty")
        lines.append(f'<DataSet timestep="{time!r}" group="" part="{int(part)}" file={quoteattr(name)}/>\n')
    lines.append("</Collection>\n</VTKFile>\n")
    _atomic_write(path, "".join(lines))


def _decode(el, header_dtype):
    dtype = np.dtype(_READ_TYPES[el.get("type")])
    comps = int(el.get("NumberOfComponents", "1"))
    text = "".join((el.text or "").split())
    if el.get("format", "ascii") == "ascii":
        a = np.array((el.text or "").split(), dtype=dtype.newbyteorder("="))
    elif el.get("format") == "binary":
        hn = header_dtype.itemsize
        hchars = 4 * -(-hn // 3)
        if hn % 3 and text[:hchars].endswith("="):  # header and data encoded as separate blocks
            nbytes = int(np.frombuffer(base64.b64decode(text[:hchars]), header_dtype)[0])
            raw = base64.b64decode(text[hchars:])[:nbytes]
        else:
            blob = base64.b64decode(text)
            nbytes = int(np.frombuffer(blob[:hn], header_dtype)[0])
            raw = blob[hn:hn + nbytes]
        a = np.frombuffer(raw, dtype).astype(dtype.newbyteorder("="))
    else:
        raise ValueError(f"unsupported DataArray format {el.get('format')!r} (appended data)")
    return a.reshape(-1, comps) if comps > 1 else a


def read_polydata(path):
    """Parse a .vtp written by this module (or any inline, uncompressed one).

    Returns a dict: "points" (n, 3), "point_data" and "cell_data" {name: array}, "field_data"
    {name: array of its tuples}, and for each of "Verts", "Lines", "Strips", "Polys":
    (connectivity, offsets).
    """
    root = ET.parse(os.fspath(path)).getroot()
    if root.get("type") != "PolyData" or root.get("compressor"):
        raise ValueError(f"{os.fspath(path)} is not an uncompressed VTK PolyData file")
    if root.get("byte_order") == "BigEndian":
        raise ValueError("BigEndian files are not supported")
    header = np.dtype("<u8" if root.get("header_type") == "UInt64" else "<u4")
    piece = root.find("PolyData/Piece")
    out = {"points": _decode(piece.find("Points/DataArray"), header).reshape(-1, 3),
           "field_data": {e.get("Name"): _decode(e, header) for e in root.findall("PolyData/FieldData/DataArray")}}
    for tag, key in (("PointData", "point_data"), ("CellData", "cell_data")):
        out[key] = {e.get("Name"): _decode(e, header) for e in piece.findall(f"{tag}/DataArray")}
    empty = np.zeros(0, np.int64)
    for kind in _CELL_KINDS:
        arrays = {e.get("Name"): _decode(e, header) for e in piece.findall(f"{kind}/DataArray")}
        out[kind] = (arrays.get("connectivity", empty), arrays.get("offsets", empty))
    return out


def read_particles(path):
    """(positions (N, 2), radii (N,), fields) from a write_particles file.

    UInt8 arrays come back as bool, 3-component vectors as (N, 2) (z dropped).
    """
    data = read_polydata(path)
    fields = data["point_data"]
    if RADIUS not in fields:
        raise ValueError(f"{os.fspath(path)} has no {RADIUS!r} point array")
    radii = fields.pop(RADIUS)
    for name, a in fields.items():
        if a.dtype == np.uint8:
            fields[name] = a.astype(bool)
        elif a.ndim == 2:
            fields[name] = a[:, :2].copy()
    return data["points"][:, :2].copy(), radii, fields
