"""The snapshots' VTK XML files read back by readers the project did not write (meshio, and
VTK's own XML reader where ParaView's or Debian's VTK Python is installed), against the CSV
files of the same snapshot: grain count, positions, shapes, every contact's line and forces,
and the collection over the run."""
import csv
import json
import os
import subprocess
import xml.etree.ElementTree as ET

import numpy as np
import pytest

BIN = os.environ["OVALLAB_BIN"]
TINY = os.path.join(os.environ["OVALLAB_TESTDATA"], "tiny.toml")
meshio = pytest.importorskip("meshio", reason="python3-meshio is missing (bash tools/install-deps.sh --test)")


def run_tiny(out, fmt):
    subprocess.run([BIN, "run", TINY, "--out", str(out), "--set", f"output.vtk_format=\"{fmt}\"",
                    "--quiet", "--no-figures", "--no-frames"], check=True)
    return sorted((out / "snapshots").iterdir(), key=lambda d: int(d.name))


def read_csv(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}


def check_snapshot(snap, grains, contacts, cell_mesh):
    p = read_csv(snap / "particles.csv")
    c = read_csv(snap / "contacts.csv")
    cell = json.load(open(snap / "cell.json"))
    H = np.array(cell["H_m"])
    n = len(p["id"])
    # grains: one vertex each, the same positions and shapes to the bit (17 digits round-trip)
    assert len(grains.points) == n and len(grains.cells_dict["vertex"]) == n
    assert np.array_equal(grains.points[:, 0], p["x"]) and np.array_equal(grains.points[:, 1], p["y"])
    assert not grains.points[:, 2].any()
    g = grains.point_data
    for k in ("a", "b", "r_end", "theta", "omega", "torque"):
        assert np.array_equal(g[k], p[k]), k
    assert np.array_equal(g["n_contacts"], p["n_contacts"])
    assert np.array_equal(g["force"][:, :2], np.column_stack([p["fx"], p["fy"]]))
    assert np.allclose(g["orientation"][:, 0], np.cos(p["theta"]), atol=1e-6)
    assert np.allclose(g["half_axes"][:, :2], np.column_stack([p["a"], p["b"]]), rtol=1e-7)
    # contacts: a line each, from the centre of i to the image of j that touches it
    lines = contacts.cells_dict["line"]
    m = len(c["i"])
    assert m > 0 and len(lines) == m
    d = contacts.cell_data_dict
    ij = d["ij"]["line"]
    assert np.array_equal(ij[:, 0], c["i"]) and np.array_equal(ij[:, 1], c["j"])
    for k in ("fn", "ft", "overlap"):
        assert np.array_equal(d[k]["line"], c[k]), k
    assert np.array_equal(d["image_shift"]["line"], np.column_stack([c["image_x"], c["image_y"]]))
    assert np.array_equal(d["contact_point"]["line"][:, :2], np.column_stack([c["cx"], c["cy"]]))
    x = np.column_stack([p["x"], p["y"]])
    i, j = c["i"].astype(int), c["j"].astype(int)
    start = contacts.points[lines[:, 0], :2]
    end = contacts.points[lines[:, 1], :2]
    assert np.array_equal(start, x[i])
    shift = np.column_stack([c["image_x"], c["image_y"]]) @ H.T
    assert np.allclose(end, x[j] + shift, rtol=0, atol=1e-15 * np.abs(H).max())
    crossing = (c["image_x"] != 0) | (c["image_y"] != 0)
    assert crossing.any(), "a snapshot of a periodic packing has contacts across the boundary"
    assert np.array_equal(d["crosses_boundary"]["line"].astype(bool), crossing)
    # the force on j: fn along the normal, ft along the tangent
    f = d["force"]["line"]
    nx, ny = c["nx"], c["ny"]
    assert np.allclose(f[:, 0], c["fn"] * nx - c["ft"] * ny, rtol=1e-15, atol=1e-12)
    assert np.allclose(f[:, 1], c["fn"] * ny + c["ft"] * nx, rtol=1e-15, atol=1e-12)
    # the cell: a quadrilateral spanned by H's columns, its matrix and the snapshot's time
    assert np.allclose(cell_mesh.points[2, :2], H[:, 0] + H[:, 1], rtol=1e-15)
    assert np.array_equal(cell_mesh.field_data["H_m"].reshape(2, 2), H)
    assert grains.field_data["TimeValue"][0] == cell["time_s"]
    assert int(grains.field_data["step"][0]) == cell["step"] == int(snap.name)


@pytest.mark.parametrize("fmt", ["xml", "xml+zlib"])
def test_meshio_reads_the_snapshots_as_the_csv_says(tmp_path, fmt):
    out = tmp_path / "run"
    snaps = run_tiny(out, fmt)
    assert len(snaps) >= 3
    for snap in snaps:
        with open(snap / "grains.vtu", "rb") as f:
            head = f.read(400)
        assert b'header_type="UInt64"' in head and (b"vtkZLibDataCompressor" in head) == (fmt == "xml+zlib")
        check_snapshot(snap, meshio.read(snap / "grains.vtu"), meshio.read(snap / "contacts.vtu"),
                       meshio.read(snap / "cell.vtu"))
    # the collection: every snapshot's three parts, at its time, in order
    root = ET.parse(out / "snapshots.pvd").getroot()
    sets = root.find("Collection").findall("DataSet")
    assert len(sets) == 3 * len(snaps)
    for k, snap in enumerate(snaps):
        t = json.load(open(snap / "cell.json"))["time_s"]
        for part, name in enumerate(("grains.vtu", "contacts.vtu", "cell.vtu")):
            s = sets[3 * k + part]
            assert float(s.get("timestep")) == t and int(s.get("part")) == part
            assert (out / s.get("file")) == snap / name and (out / s.get("file")).exists()


def test_vtk_reads_the_snapshots_as_the_csv_says(tmp_path):
    vtk = pytest.importorskip("vtkmodules.vtkIOXML", reason="no VTK Python (python3-vtk9 or paraview)")
    from vtkmodules.util.numpy_support import vtk_to_numpy

    snaps = run_tiny(tmp_path / "run", "xml+zlib")
    snap = snaps[-1]
    r = vtk.vtkXMLUnstructuredGridReader()
    r.SetFileName(str(snap / "contacts.vtu"))
    r.Update()
    grid = r.GetOutput()
    c = read_csv(snap / "contacts.csv")
    assert grid.GetNumberOfCells() == len(c["i"])
    assert np.array_equal(vtk_to_numpy(grid.GetCellData().GetArray("fn")), c["fn"])
    assert np.array_equal(vtk_to_numpy(grid.GetCellData().GetArray("ft")), c["ft"])
    r = vtk.vtkXMLUnstructuredGridReader()
    r.SetFileName(str(snap / "grains.vtu"))
    r.Update()
    p = read_csv(snap / "particles.csv")
    pts = vtk_to_numpy(r.GetOutput().GetPoints().GetData())
    assert len(pts) == len(p["x"]) and np.array_equal(pts[:, 0], p["x"]) and np.array_equal(pts[:, 1], p["y"])


def test_legacy_form_writes_no_xml(tmp_path):
    snaps = run_tiny(tmp_path / "run", "legacy")
    assert (snaps[-1] / "grains.vtk").exists() and not (snaps[-1] / "grains.vtu").exists()
    assert not (tmp_path / "run" / "snapshots.pvd").exists()
