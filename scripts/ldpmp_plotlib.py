"""Shared helpers of the ldpmp plot scripts (matplotlib, numpy; no VTK).

- require(): import the modules a script needs, or exit 3 with one clear
  line naming the missing module and the Debian package that provides it.
- read_csv(): an ldpmp CSV as {column: numpy array}.
- read_vtu(): the arrays of an ldpmp .vtu (raw appended binary, as ldpmp
  writes it) without VTK.
- time_unit(): seconds -> a unit a person reads (s, min, h, days, years).
- save(): write a PNG whose tEXt chunk "ldpmp:axes" records every axis's
  labels and scales as JSON, so tests (and users) can check a figure's
  axes without looking at it (read back with png_axes()).
"""
import json
import os
import struct
import sys
import zlib

PACKAGES = {"matplotlib": "python3-matplotlib", "numpy": "python3-numpy",
            "vtk": "python3-vtk9", "paraview": "paraview (pvpython)"}


def require(script, *modules):
    """Import @p modules; on failure print one line and exit 3."""
    got = []
    for m in modules:
        try:
            got.append(__import__(m))
        except ImportError as e:
            pkg = PACKAGES.get(m.split(".")[0], m)
            sys.stderr.write(
                "%s: the Python module '%s' is missing for %s (%s); install "
                "%s (Debian: apt-get install %s) or run the script with a "
                "Python that has it\n"
                % (script, m, sys.executable, e, pkg, pkg))
            sys.exit(3)
    return got


def fail(script, msg, code=1):
    sys.stderr.write("%s: %s\n" % (script, msg))
    sys.exit(code)


def read_csv(path):
    import numpy as np
    with open(path) as f:
        head = f.readline().strip().split(",")
        rows = [ln.strip().split(",") for ln in f if ln.strip()]
    cols = {}
    for i, h in enumerate(head):
        try:
            cols[h] = np.array([float(r[i]) for r in rows])
        except (ValueError, IndexError):
            cols[h] = np.array([r[i] if i < len(r) else "" for r in rows])
    return head, cols


_VTK_TYPES = {"Float64": "<f8", "Float32": "<f4", "Int64": "<i8",
              "Int32": "<i4", "UInt8": "u1", "UInt64": "<u8", "Int8": "i1"}


def read_vtu(path):
    """Point, cell and field arrays of a raw-appended .vtu:
    {'points': (n,3), 'connectivity', 'offsets', 'cell': {..},
     'point': {..}, 'field': {..}}."""
    import numpy as np
    import xml.etree.ElementTree as ET
    with open(path, "rb") as f:
        blob = f.read()
    k = blob.find(b"<AppendedData")
    start = blob.find(b"_", k) + 1
    root = ET.fromstring(blob[:k] + b"</VTKFile>"
                         if b"</UnstructuredGrid>" in blob[:k] else
                         blob[:k] + b"</UnstructuredGrid></VTKFile>")
    out = {"cell": {}, "point": {}, "field": {}}

    def arr(da):
        off = int(da.get("offset"))
        n = struct.unpack("<Q", blob[start + off:start + off + 8])[0]
        a = np.frombuffer(blob, dtype=_VTK_TYPES[da.get("type")],
                          count=n // np.dtype(_VTK_TYPES[da.get("type")]).itemsize,
                          offset=start + off + 8)
        nc = int(da.get("NumberOfComponents", "1"))
        return a.reshape(-1, nc) if nc > 1 else a

    for sect, key in (("CellData", "cell"), ("PointData", "point"),
                      ("FieldData", "field")):
        for s in root.iter(sect):
            for da in s.findall("DataArray"):
                out[key][da.get("Name")] = arr(da)
    for s in root.iter("Points"):
        out["points"] = arr(s.find("DataArray")).reshape(-1, 3)
    for s in root.iter("Cells"):
        for da in s.findall("DataArray"):
            out[da.get("Name")] = arr(da)
    return out


def read_pvd(path):
    """[(time, absolute .vtu path)] of a .pvd collection."""
    import xml.etree.ElementTree as ET
    d = os.path.dirname(path)
    return [(float(ds.get("timestep")), os.path.join(d, ds.get("file")))
            for ds in ET.parse(path).getroot().iter("DataSet")]


def time_unit(tmax):
    """(divisor, name) of a readable time unit for times up to tmax (s)."""
    for div, name, upto in ((1.0, "s", 300.0), (60.0, "min", 3 * 3600.0),
                            (3600.0, "h", 3 * 86400.0),
                            (86400.0, "days", 2 * 365.25 * 86400.0)):
        if tmax <= upto:
            return div, name
    return 365.25 * 86400.0, "years"


def axes_record(fig):
    rec = []
    for ax in fig.get_axes():
        if ax.get_label() in ("<colorbar>", "colorbar"):
            rec.append({"colorbar": ax.get_ylabel() or ax.get_xlabel()})
            continue
        r = {"title": ax.get_title(), "xlabel": ax.get_xlabel(),
             "ylabel": ax.get_ylabel(), "xscale": ax.get_xscale(),
             "yscale": ax.get_yscale()}
        if hasattr(ax, "get_zlabel"):
            r["zlabel"] = ax.get_zlabel()
        rec.append(r)
    return rec


def save(fig, path, kind, extra=None):
    """Save @p fig as PNG with the axes record (and @p extra) as metadata."""
    meta = {"kind": kind, "axes": axes_record(fig)}
    if extra:
        meta.update(extra)
    fig.savefig(path, metadata={"ldpmp:axes": json.dumps(meta)})
    return path


def png_axes(path):
    """The metadata save() wrote into a PNG (dict), or None."""
    with open(path, "rb") as f:
        data = f.read()
    pos = 8
    while pos < len(data):
        n, typ = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + n]
        if typ in (b"tEXt", b"iTXt", b"zTXt"):
            key, _, val = body.partition(b"\0")
            if key == b"ldpmp:axes":
                if typ == b"zTXt":
                    val = zlib.decompress(val[1:])
                elif typ == b"iTXt":
                    # compression flag, method, language\0, translated\0, text
                    flag = val[0]
                    rest = val[2:].split(b"\0", 2)[2]
                    val = zlib.decompress(rest) if flag else rest
                return json.loads(val.decode("utf-8"))
        pos += 12 + n
    return None
