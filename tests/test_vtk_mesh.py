"""`ldpmp mesh` end to end: the .vtu files open with VTK's own reader
(vtkXMLUnstructuredGridReader) with the counts of summary.txt and the
expected fields; bad input exits 2 naming the key, before any output.
Run through tests/run-python.sh with $PYTHON_VTK; needs $LDPMP. TAP."""
import os
import re
import shutil
import subprocess
import sys
import tempfile

import vtk
from vtk.util.numpy_support import vtk_to_numpy

n_test = 0
failed = 0


def ok(cond, msg):
    global n_test, failed
    n_test += 1
    if not cond:
        failed += 1
    print("%sok %d - %s" % ("" if cond else "not ", n_test, msg))
    sys.stdout.flush()


GOOD = """
specimen = { shape = "notched"; size = [0.045, 0.018, 0.012];
             notch_width = 0.002; notch_depth = 0.006; };
particles = { d_min = 1.5e-3; d_max = 4.0e-3; volume_fraction = 0.22; seed = 4; };
"""

BAD = [
    ("d_min >= d_max", 'specimen = { size = [0.03, 0.03, 0.03]; };\n'
     'particles = { d_min = 4e-3; d_max = 3e-3; };', "particles.d_min"),
    ("fraction 0.8", 'specimen = { size = [0.03, 0.03, 0.03]; };\n'
     'particles = { volume_fraction = 0.8; };', "particles.volume_fraction"),
    ("fraction 0", 'specimen = { size = [0.03, 0.03, 0.03]; };\n'
     'particles = { volume_fraction = 0.0; };', "particles.volume_fraction"),
    ("specimen smaller than d_max", 'specimen = { size = [0.03, 0.003, 0.03]; };\n'
     'particles = { d_max = 4e-3; };', "specimen.size"),
    ("cylinder shorter than d_max", 'specimen = { shape = "cylinder"; diameter = 0.03; height = 0.004; };',
     "specimen.height"),
    ("notch deeper than the beam", 'specimen = { shape = "notched"; size = [0.1, 0.02, 0.02];\n'
     'notch_width = 0.002; notch_depth = 0.025; };', "specimen.notch_depth"),
    ("unknown key", 'specimen = { size = [0.03, 0.03, 0.03]; };\n'
     'particles = { d_mni = 1e-3; };', "particles.d_mni"),
]


def read_vtu(path):
    r = vtk.vtkXMLUnstructuredGridReader()
    r.SetFileName(path)
    r.Update()
    return r.GetOutput()


def names(data):
    return set(data.GetArrayName(i) for i in range(data.GetNumberOfArrays()))


def writer_checks(tmp):
    """Files written by tests/test_geometry_vtk (every element type), read
    back with VTK: values must be bit-identical to what was written."""
    import numpy as np
    import xml.etree.ElementTree as ET
    prog = os.path.join(os.environ.get("top_builddir", "."), "tests", "test_geometry_vtk")
    d = os.path.join(tmp, "writer")
    p = subprocess.run([prog, d], capture_output=True, text=True)
    ok(p.returncode == 0, "test_geometry_vtk wrote its files (exit %d)" % p.returncode)
    g = read_vtu(os.path.join(d, "tets.vtu"))
    pts = vtk_to_numpy(g.GetPoints().GetData())
    conn = [[g.GetCell(c).GetPointId(k) for k in range(4)] for c in range(2)]
    ok(g.GetNumberOfPoints() == 5 and conn == [[0, 1, 2, 3], [1, 2, 3, 4]]
       and np.array_equal(pts, np.array([0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 1, 1.0]).reshape(5, 3)),
       "writer: tetra points and connectivity read back exactly")
    pd, cd = g.GetPointData(), g.GetCellData()
    vec = vtk_to_numpy(pd.GetArray("vector"))
    ok(np.array_equal(vtk_to_numpy(pd.GetArray("scalar")), [0.5, 1.5, 2.5, 3.5, 4.5])
       and vec.shape == (5, 3) and np.array_equal(vec.ravel(), np.arange(1, 16))
       and np.array_equal(vtk_to_numpy(pd.GetArray("int32 & <id>")), [-2, -1, 0, 1, 2])
       and pd.GetArray("int32 & <id>").GetDataType() == vtk.VTK_INT,
       "writer: Float64 scalar/vector and Int32 point data exact (escaped name)")
    ok(np.array_equal(vtk_to_numpy(cd.GetArray("volume")), [1 / 6.0, 1 / 3.0])
       and np.array_equal(vtk_to_numpy(cd.GetArray("id64")), [10000000000, -7])
       and np.array_equal(vtk_to_numpy(cd.GetArray("pair")), [[3, 4], [5, 6]])
       and np.array_equal(vtk_to_numpy(cd.GetArray("kind")), [0, 1]),
       "writer: Float64, Int64, 2-component size_t and UInt8 cell data exact")
    t = read_vtu(os.path.join(d, "tris.vtu"))
    ok(t.GetNumberOfCells() == 2 and t.GetCellType(1) == vtk.VTK_TRIANGLE
       and [t.GetCell(1).GetPointId(k) for k in range(3)] == [3, 4, 5],
       "writer: implicit triangle connectivity")
    root = ET.parse(os.path.join(d, "series.pvd")).getroot()
    sets = [(float(e.get("timestep")), int(e.get("part")), e.get("file"))
            for e in root.iter("DataSet")]
    readable = all(read_vtu(os.path.join(d, f)).GetNumberOfPoints() > 0 for _, _, f in sets)
    ok(root.get("type") == "Collection" and sets == [(0.0, 0, "tets.vtu"), (2.5, 0, "tris.vtu"),
                                                     (2.5, 1, "verts.vtu")] and readable,
       "writer: series.pvd lists 3 datasets at 2 times, each readable")


def main():
    ldpmp = os.environ.get("LDPMP")
    if not ldpmp or not os.path.exists(ldpmp):
        print("1..0 # SKIP $LDPMP not set")
        return 0
    print("1..%d" % (13 + 2 * len(BAD) + 6 + 1))
    tmp = tempfile.mkdtemp(prefix="ldpmp-vtk-")
    cfg = os.path.join(tmp, "beam.cfg")
    with open(cfg, "w") as f:
        f.write(GOOD)
    out = os.path.join(tmp, "out")
    p = subprocess.run([ldpmp, "mesh", "-q", "-o", out, cfg],
                       capture_output=True, text=True)
    ok(p.returncode == 0, "ldpmp mesh exits 0 (stderr: %s)" % p.stderr.strip()[:200])
    d = os.path.join(out, "beam")
    summary = open(os.path.join(d, "summary.txt")).read()

    def count(label):
        m = re.search(r"^%s\s*:\s*(\d+)" % label, summary, re.M)
        return int(m.group(1)) if m else -1

    nodes, tets, facets, parts = (count("nodes"), count("tetrahedra"),
                                  count("facets"), count("particles"))
    ok(nodes > 0 and tets > 0 and facets == 12 * tets,
       "summary: %d nodes, %d tets, %d facets = 12 tets" % (nodes, tets, facets))

    png = os.path.join(d, "psd.png")
    head = open(png, "rb").read(8) if os.path.exists(png) else b""
    ok(head == b"\x89PNG\r\n\x1a\n" and os.path.exists(os.path.join(d, "psd.csv")),
       "psd.csv and psd.png (size distribution vs target) written")

    g = read_vtu(os.path.join(d, "particles.vtu"))
    ok(g.GetNumberOfPoints() == nodes and g.GetNumberOfCells() == nodes,
       "particles.vtu: %d points / vertex cells (summary %d)"
       % (g.GetNumberOfPoints(), nodes))
    pn = names(g.GetPointData())
    ok({"radius", "diameter", "kind", "cell_volume", "node_id"} <= pn,
       "particles.vtu point data: %s" % sorted(pn))
    kind = vtk_to_numpy(g.GetPointData().GetArray("kind"))
    ok(int((kind == 0).sum()) == parts, "particles.vtu: %d particle nodes (summary %d)"
       % (int((kind == 0).sum()), parts))

    g = read_vtu(os.path.join(d, "facets.vtu"))
    ok(g.GetNumberOfCells() == facets and g.GetNumberOfPoints() == 3 * facets
       and g.GetCellType(0) == vtk.VTK_TRIANGLE,
       "facets.vtu: %d triangles (summary %d)" % (g.GetNumberOfCells(), facets))
    cn = names(g.GetCellData())
    ok({"area", "projected_area", "length", "normal", "nodes", "tet"} <= cn,
       "facets.vtu cell data: %s" % sorted(cn))
    area = vtk_to_numpy(g.GetCellData().GetArray("area"))
    gam = vtk_to_numpy(g.GetCellData().GetArray("projected_area"))
    ln = vtk_to_numpy(g.GetCellData().GetArray("length"))
    tet = vtk_to_numpy(g.GetCellData().GetArray("tet"))
    ok(area.min() > 0 and (abs(gam) <= area * (1 + 1e-12)).all() and tet.max() == tets - 1,
       "facets.vtu: areas > 0, |Gamma| <= area, tet ids 0..%d" % (tets - 1))
    # VTK's own triangle areas equal the written ones
    q = vtk.vtkCellSizeFilter()
    q.SetInputData(g)
    q.ComputeAreaOn()
    q.Update()
    va = vtk_to_numpy(q.GetOutput().GetCellData().GetArray("Area"))
    ok(abs(va - area).max() <= 1e-9 * area.max(),
       "facets.vtu: VTK's triangle areas equal the written areas (max diff %.2e m^2)"
       % abs(va - area).max())

    g = read_vtu(os.path.join(d, "tets.vtu"))
    ok(g.GetNumberOfCells() == tets and g.GetNumberOfPoints() == nodes
       and g.GetCellType(0) == vtk.VTK_TETRA,
       "tets.vtu: %d tetrahedra on %d points" % (g.GetNumberOfCells(), g.GetNumberOfPoints()))
    vol = vtk_to_numpy(g.GetCellData().GetArray("volume"))
    q = vtk.vtkCellSizeFilter()
    q.SetInputData(g)
    q.ComputeVolumeOn()
    q.Update()
    vv = vtk_to_numpy(q.GetOutput().GetCellData().GetArray("Volume"))
    ok(abs(vv - vol).max() <= 1e-9 * vol.max() and vv.min() > 0,
       "tets.vtu: VTK's tet volumes equal the written ones and are > 0 (orientation)")
    exact = 0.045 * 0.018 * 0.012 - 0.002 * 0.006 * 0.012
    ok(abs(vol.sum() - exact) <= 1e-3 * exact,
       "tets.vtu: volumes sum to %.6e m^3 (beam minus notch %.6e)" % (vol.sum(), exact))

    # same input, same bits; --seed changes the mesh
    def run(name, extra):
        subprocess.run([ldpmp, "mesh", "-q", "--no-plot", "-o", out, "-n", name] + extra + [cfg],
                       check=True, capture_output=True)
        return open(os.path.join(out, name, "facets.vtu"), "rb").read()
    a, b, c = run("again", []), run("again2", []), run("seed5", ["--seed", "5"])
    ok(a == open(os.path.join(d, "facets.vtu"), "rb").read() and a == b and a != c,
       "same input gives byte-identical facets.vtu; --seed 5 gives a different one")

    for label, text, key in BAD:
        bcfg = os.path.join(tmp, "bad.cfg")
        with open(bcfg, "w") as f:
            f.write(text + "\n")
        bout = os.path.join(tmp, "bad_out")
        p = subprocess.run([ldpmp, "mesh", "-o", bout, bcfg],
                           capture_output=True, text=True)
        ok(p.returncode == 2 and (key + ":") in p.stderr and "bad.cfg:" in p.stderr,
           "bad input (%s): exit %d, message names %s: %s"
           % (label, p.returncode, key, p.stderr.strip().replace("\n", " ")[:160]))
        ok(not os.path.exists(bout), "bad input (%s): nothing written" % label)
    writer_checks(tmp)
    shutil.rmtree(tmp, ignore_errors=True)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
