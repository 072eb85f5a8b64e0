#!/usr/bin/env python3
"""Crack pattern of one step of an `ldpmp run` as PNG (off-screen).

usage: render_cracks.py FACETS.pvd OUT.png [STEP] [THRESHOLD_M]

STEP is an index into the .pvd collection (default -1: the last one).
Facets whose crack opening exceeds THRESHOLD_M (default: 2 % of the largest
opening of that step, at least 1e-9 m) are drawn as triangles coloured by
the opening (micrometres); the others only contribute the grey outline of
the specimen. The .vtu is read with VTK's own XML reader (python3-vtk9);
the picture is drawn with matplotlib (Agg) because VTK's OpenGL render
window needs an X server, which a headless machine does not have.
"""
import os
import sys
import xml.etree.ElementTree as ET

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
from mpl_toolkits.mplot3d.art3d import Poly3DCollection
import vtk
from vtk.util.numpy_support import vtk_to_numpy


def main(argv):
    if len(argv) < 3:
        print(__doc__, file=sys.stderr)
        return 2
    pvd, out = argv[1], argv[2]
    step = int(argv[3]) if len(argv) > 3 else -1
    sets = ET.parse(pvd).getroot().findall(".//DataSet")
    if not sets:
        print("render_cracks.py: no datasets in " + pvd, file=sys.stderr)
        return 1
    ds = sets[step]
    path = os.path.join(os.path.dirname(pvd), ds.get("file"))
    r = vtk.vtkXMLUnstructuredGridReader()
    r.SetFileName(path)
    r.Update()
    g = r.GetOutput()
    pts = vtk_to_numpy(g.GetPoints().GetData())
    w = vtk_to_numpy(g.GetCellData().GetArray("crack_opening"))
    nf = g.GetNumberOfCells()
    tri = pts.reshape(nf, 3, 3) if pts.shape[0] == 3 * nf else None
    if tri is None:
        conn = vtk_to_numpy(g.GetCells().GetConnectivityArray()).reshape(nf, 3)
        tri = pts[conn]
    wmax = float(w.max()) if nf else 0.0
    thr = float(argv[4]) if len(argv) > 4 else max(0.02 * wmax, 1e-9)
    sel = w > thr
    fig = plt.figure(figsize=(6.4, 6.0), dpi=120)
    ax = fig.add_subplot(111, projection="3d")
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    # specimen bounding box as a grey outline
    import itertools
    for a, b in itertools.combinations(itertools.product(*zip(lo, hi)), 2):
        if sum(x != y for x, y in zip(a, b)) == 1:
            ax.plot(*[[1e3 * a[i], 1e3 * b[i]] for i in range(3)], color="0.6", lw=0.8)
    if sel.any():
        norm = matplotlib.colors.Normalize(vmin=0.0, vmax=1e6 * w[sel].max())
        cmap = matplotlib.cm.inferno_r
        pc = Poly3DCollection(1e3 * tri[sel], facecolors=cmap(norm(1e6 * w[sel])),
                              edgecolors="none", alpha=0.9)
        ax.add_collection3d(pc)
        sm = matplotlib.cm.ScalarMappable(norm=norm, cmap=cmap)
        sm.set_array([])
        fig.colorbar(sm, ax=ax, shrink=0.6, label="crack opening (um)")
    ax.set_xlim(1e3 * lo[0], 1e3 * hi[0])
    ax.set_ylim(1e3 * lo[1], 1e3 * hi[1])
    ax.set_zlim(1e3 * lo[2], 1e3 * hi[2])
    ax.set_box_aspect(hi - lo)
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm)")
    ax.set_zlabel("z (mm)")
    ax.set_title("t = %s s: %d of %d facets open > %.2g um"
                 % (ds.get("timestep"), int(sel.sum()), nf, 1e6 * thr))
    fig.tight_layout()
    fig.savefig(out)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
