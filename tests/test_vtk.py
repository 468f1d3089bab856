import base64
import os
import time
import xml.etree.ElementTree as ET

import numpy as np
import pytest

from smsdem import vtk


def particles(n=50, seed=0):
    rng = np.random.default_rng(seed)
    x = rng.random((n, 2)) * 0.1 - 0.05
    r = 1e-3 * (0.5 + rng.random(n))
    fields = {
        "fixed": rng.random(n) < 0.3,
        "id": np.arange(n, dtype=np.int32) * 7 - 100,
        "big": np.array([2**62 - i for i in range(n)], dtype=np.int64),
        "pressure": rng.normal(size=n) * 1e6,
        "velocity": rng.normal(size=(n, 2)),
    }
    return x, r, fields


def piece(path):
    root = ET.parse(path).getroot()
    assert root.tag == "VTKFile" and root.get("type") == "PolyData"
    assert root.get("byte_order") == "LittleEndian" and root.get("header_type") == "UInt64"
    return root.find("PolyData/Piece")


def test_particles_round_trip_exact(tmp_path):
    x, r, fields = particles()
    path = tmp_path / "p.vtp"
    vtk.write_particles(path, x, r, fields)
    assert not os.path.exists(str(path) + ".tmp")
    x2, r2, f2 = vtk.read_particles(path)
    assert np.array_equal(x2, x) and np.array_equal(r2, r)
    assert set(f2) == set(fields)
    for name, a in fields.items():
        assert f2[name].shape == a.shape, name
        assert np.array_equal(f2[name], a), name
    assert f2["fixed"].dtype == bool
    assert f2["id"].dtype == np.int64 and f2["pressure"].dtype == np.float64


def test_particles_xml_structure(tmp_path):
    x, r, fields = particles(n=17)
    path = tmp_path / "p.vtp"
    vtk.write_particles(path, x, r, fields)
    p = piece(path)
    assert p.get("NumberOfPoints") == "17" and p.get("NumberOfVerts") == "17"
    assert p.get("NumberOfLines") == "0" and p.get("NumberOfPolys") == "0"
    pd = p.find("PointData")
    assert pd.get("Scalars") == "radius_m"
    types = {e.get("Name"): (e.get("type"), e.get("NumberOfComponents")) for e in pd.findall("DataArray")}
    assert types == {"radius_m": ("Float64", "1"), "fixed": ("UInt8", "1"), "id": ("Int64", "1"),
                     "big": ("Int64", "1"), "pressure": ("Float64", "1"), "velocity": ("Float64", "3")}
    # one base64 block: uint64 byte count + raw little-endian values
    el = next(e for e in pd.findall("DataArray") if e.get("Name") == "radius_m")
    assert el.get("format") == "binary"
    blob = base64.b64decode(el.text.strip())
    assert np.frombuffer(blob[:8], "<u8")[0] == 17 * 8 == len(blob) - 8
    assert np.array_equal(np.frombuffer(blob[8:], "<f8"), r)
    data = vtk.read_polydata(path)
    assert np.array_equal(data["points"][:, 2], np.zeros(17))
    assert np.array_equal(data["point_data"]["velocity"][:, 2], np.zeros(17))
    conn, off = data["Verts"]
    assert np.array_equal(conn, np.arange(17)) and np.array_equal(off, np.arange(1, 18))
    assert conn.dtype == np.int64


def test_bonds_connectivity(tmp_path):
    x, _, _ = particles(n=10)
    pairs = np.array([[0, 1], [1, 2], [3, 9], [4, 5]])
    intact = np.array([True, False, True, True])
    force = np.array([1.5, -2.0, 0.0, 3.25])
    path = tmp_path / "b.vtp"
    vtk.write_bonds(path, x, pairs, {"intact": intact, "force": force})
    p = piece(path)
    assert p.get("NumberOfPoints") == "10" and p.get("NumberOfLines") == "4" and p.get("NumberOfVerts") == "0"
    data = vtk.read_polydata(path)
    conn, off = data["Lines"]
    assert np.array_equal(off, [2, 4, 6, 8])
    assert np.array_equal(conn.reshape(-1, 2), pairs)
    assert np.array_equal(data["points"][:, :2], x)
    assert np.array_equal(data["cell_data"]["intact"], intact.astype(np.uint8))
    assert np.array_equal(data["cell_data"]["force"], force)
    vtk.write_bonds(tmp_path / "none.vtp", x, np.zeros((0, 2), int), {"intact": np.zeros(0, bool)})
    assert piece(tmp_path / "none.vtp").get("NumberOfLines") == "0"


def test_cracks_including_zero(tmp_path):
    pts = np.array([[0.0, 1e-3], [2e-3, -1e-3]])
    fields = {"tensile": np.array([True, False]), "time": np.array([1e-5, 2e-5]), "step": np.array([10, 20])}
    vtk.write_cracks(tmp_path / "c.vtp", pts, fields)
    data = vtk.read_polydata(tmp_path / "c.vtp")
    assert np.array_equal(data["points"][:, :2], pts)
    assert data["point_data"]["tensile"].dtype == np.uint8
    assert np.array_equal(data["point_data"]["step"], [10, 20])
    empty = {"tensile": np.zeros(0, bool), "time": np.zeros(0), "step": np.zeros(0, np.int64)}
    for points in (np.zeros((0, 2)), []):
        vtk.write_cracks(tmp_path / "c0.vtp", points, empty)
        p = piece(tmp_path / "c0.vtp")
        assert p.get("NumberOfPoints") == "0" and p.get("NumberOfVerts") == "0"
        data = vtk.read_polydata(tmp_path / "c0.vtp")
        assert data["points"].shape == (0, 3)
        assert {k: a.shape for k, a in data["point_data"].items()} == {"tensile": (0,), "time": (0,), "step": (0,)}


def test_field_data_round_trip(tmp_path):
    """One number per name for the whole file, in every kind of file; none writes no block."""
    x, r, _ = particles(n=4)
    when = {"TimeValue": 1.25e-5, "distance_m": -0.0}
    vtk.write_particles(tmp_path / "p.vtp", x, r, field_data=when)
    vtk.write_bonds(tmp_path / "b.vtp", x, [[0, 1]], field_data=when)
    vtk.write_polygon(tmp_path / "t.vtp", x[:3], field_data=when)
    for name in ("p", "b", "t"):
        data = vtk.read_polydata(tmp_path / f"{name}.vtp")
        assert {k: a.tolist() for k, a in data["field_data"].items()} == {k: [v] for k, v in when.items()}, name
    vtk.write_particles(tmp_path / "bare.vtp", x, r)
    assert ET.parse(tmp_path / "bare.vtp").getroot().find("PolyData/FieldData") is None
    assert vtk.read_polydata(tmp_path / "bare.vtp")["field_data"] == {}


def test_polygon(tmp_path):
    wedge = np.array([[0.0, 0.0], [-1e-2, 2e-2], [1e-2, 2e-2]])
    vtk.write_polygon(tmp_path / "t.vtp", np.vstack([wedge, wedge[:1]]))  # closing vertex dropped
    p = piece(tmp_path / "t.vtp")
    assert p.get("NumberOfPoints") == "3" and p.get("NumberOfPolys") == "1"
    data = vtk.read_polydata(tmp_path / "t.vtp")
    assert np.array_equal(data["Polys"][0], [0, 1, 2]) and np.array_equal(data["Polys"][1], [3])
    assert np.array_equal(data["points"][:, :2], wedge)
    with pytest.raises(ValueError, match="vertices"):
        vtk.write_polygon(tmp_path / "bad.vtp", wedge[:2])


def test_collection(tmp_path):
    entries = []
    for k, t in enumerate([0.0, 1.25e-5, 2.5e-5]):
        for part, kind in enumerate(["particles", "bonds", "cracks", "cutter"]):
            entries.append((t, part, f"frames/{kind}_{k:04d}.vtp"))
    entries.append((3e-5, "frames/extra.vtp"))
    vtk.write_collection(tmp_path / "run.pvd", entries)
    root = ET.parse(tmp_path / "run.pvd").getroot()
    assert root.get("type") == "Collection"
    got = [(float(d.get("timestep")), int(d.get("part")), d.get("file")) for d in root.iter("DataSet")]
    assert got == entries[:-1] + [(3e-5, 0, "frames/extra.vtp")]
    with pytest.raises(ValueError, match="entries\\[0\\]"):
        vtk.write_collection(tmp_path / "bad.pvd", [(float("nan"), 0, "a.vtp")])
    with pytest.raises(ValueError, match="part"):
        vtk.write_collection(tmp_path / "bad.pvd", [(0.0, -1, "a.vtp")])
    assert not (tmp_path / "bad.pvd").exists()


def test_bad_inputs_name_the_field(tmp_path):
    x, r, fields = particles(n=8)
    out = tmp_path / "x.vtp"
    with pytest.raises(ValueError, match="'pressure'"):
        vtk.write_particles(out, x, r, {**fields, "pressure": np.zeros(7)})
    with pytest.raises(ValueError, match="'velocity'"):
        vtk.write_particles(out, x, r, {"velocity": np.zeros((8, 3))})
    with pytest.raises(ValueError, match="'label'"):
        vtk.write_particles(out, x, r, {"label": np.array(["a"] * 8)})
    with pytest.raises(ValueError, match="'radius_m'"):
        vtk.write_particles(out, x, r, {"radius_m": r})
    with pytest.raises(ValueError, match="'TimeValue'"):
        vtk.write_particles(out, x, r, field_data={"TimeValue": float("nan")})
    with pytest.raises(ValueError, match="radii"):
        vtk.write_particles(out, x, r[:-1])
    with pytest.raises(ValueError, match="positions"):
        vtk.write_particles(out, np.zeros((8, 3)), r)
    with pytest.raises(ValueError, match="pairs"):
        vtk.write_bonds(out, x, [[0, 8]])
    with pytest.raises(ValueError, match="pairs"):
        vtk.write_bonds(out, x, [[-1, 2]])
    with pytest.raises(ValueError, match="pairs"):
        vtk.write_bonds(out, x, [[0.0, 1.0]])
    with pytest.raises(ValueError, match="'intact'"):
        vtk.write_bonds(out, x, [[0, 1]], {"intact": np.array([True, False])})
    with pytest.raises(ValueError, match="'step'"):
        vtk.write_cracks(out, np.zeros((0, 2)), {"step": np.array([1])})
    assert not out.exists() and not (tmp_path / "x.vtp.tmp").exists()


def test_overwrite_is_atomic_replacement(tmp_path):
    x, r, fields = particles(n=5)
    path = tmp_path / "p.vtp"
    vtk.write_particles(path, x, r)
    vtk.write_particles(path, x + 1.0, r, fields)
    assert np.array_equal(vtk.read_particles(path)[0], x + 1.0)
    assert os.listdir(tmp_path) == ["p.vtp"]


def test_large_snapshot_is_fast_and_compact(tmp_path):
    x, r, fields = particles(n=25_000)
    t0 = time.perf_counter()
    vtk.write_particles(tmp_path / "big.vtp", x, r, fields)
    elapsed = time.perf_counter() - t0
    assert elapsed < 2.0
    # raw bytes per particle: fields 8+1+8+8+8+24, radius 8, points 24, verts 16; base64 adds 1/3
    assert os.path.getsize(tmp_path / "big.vtp") < 25_000 * 105 * 4 / 3 * 1.02
    assert np.array_equal(vtk.read_particles(tmp_path / "big.vtp")[1], r)


def test_read_with_vtk_package(tmp_path):
    """Kitware's own reader (ParaView's) opens every kind of file a run writes, with its arrays."""
    import vtk as pyvtk
    from vtk.util.numpy_support import vtk_to_numpy

    x, r, fields = particles(n=20)
    vtk.write_particles(tmp_path / "p.vtp", x, r, fields)
    vtk.write_bonds(tmp_path / "b.vtp", x, [[0, 1], [2, 3]], {"intact": np.array([True, False])})
    reader = pyvtk.vtkXMLPolyDataReader()
    reader.SetFileName(str(tmp_path / "p.vtp"))
    reader.Update()
    out = reader.GetOutput()
    assert out.GetNumberOfPoints() == 20 and out.GetNumberOfVerts() == 20
    assert np.array_equal(vtk_to_numpy(out.GetPointData().GetArray("radius_m")), r)
    assert np.array_equal(vtk_to_numpy(out.GetPointData().GetArray("id")), fields["id"])
    assert out.GetPointData().GetScalars().GetName() == "radius_m"
    # 2D vectors go out with a zero z, as ParaView's glyphs and its Calculator expect.
    velocity = vtk_to_numpy(out.GetPointData().GetArray("velocity"))
    assert np.array_equal(velocity[:, :2], fields["velocity"]) and not velocity[:, 2].any()
    assert np.array_equal(vtk_to_numpy(out.GetPoints().GetData())[:, :2], x)
    reader.SetFileName(str(tmp_path / "b.vtp"))
    reader.Update()
    assert reader.GetOutput().GetNumberOfLines() == 2
    vtk.write_cracks(tmp_path / "c.vtp", x[:3], {"mode": np.array([0, 1, 0], dtype=np.int32)},
                     {"TimeValue": 2.5e-3, "distance_m": 1e-3})
    reader.SetFileName(str(tmp_path / "c.vtp"))
    reader.Update()
    # A frame's time, read the way ParaView reads it: FieldData's TimeValue.
    field = reader.GetOutput().GetFieldData()
    assert vtk_to_numpy(field.GetArray("TimeValue")).tolist() == [2.5e-3]
    assert vtk_to_numpy(field.GetArray("distance_m")).tolist() == [1e-3]
    vtk.write_cracks(tmp_path / "none.vtp", np.zeros((0, 2)), {"mode": np.zeros(0, dtype=np.int32)})
    vtk.write_polygon(tmp_path / "tool.vtp", [[0, 0], [1, 0], [1, 1], [0, 0]])
    counts = {}
    for name in ("c", "none", "tool"):
        reader.SetFileName(str(tmp_path / f"{name}.vtp"))
        reader.Update()
        out = reader.GetOutput()
        counts[name] = (out.GetNumberOfPoints(), out.GetNumberOfVerts(), out.GetNumberOfPolys())
    assert counts == {"c": (3, 3, 0), "none": (0, 0, 0), "tool": (3, 0, 1)}
    assert reader.GetErrorCode() == 0

