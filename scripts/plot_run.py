#!/usr/bin/env python3
"""Figures of an `ldpmp run` output folder, chosen by the kind of test.

usage: plot_run.py RUN_DIR [--kind KIND] [--out DIR]

RUN_DIR holds run.csv (and run.json, facets.pvd from the same run). KIND is
tension, compression, creep, relaxation, bending or multiaxial; default:
run.json's "kind", else guessed from the histories in run.csv. Written:

  curve.png         tension/compression: nominal stress (MPa) against
                    nominal strain, compression as positive magnitudes,
                    the peak marked; creep: strain (or displacement)
                    against log time; relaxation: stress (or force) against
                    log time; bending: load against load-point displacement;
                    multiaxial: every channel
                    with `ldpmp run --error-estimate`, creep and relaxation
                    curves carry the estimated global error as a band, and
                    a panel below shows that band around zero (at tight
                    tolerances it is thinner than the curve's line)
  compliance.png    creep: J(t) = eps(t)/sigma (1/GPa) against log time
  modulus.png       relaxation: E_rel(t) = sigma(t)/eps (GPa) against log time
  damage.png        cracked facets (count, area) and the largest crack
                    opening against time
  crack_widths.png  histogram of the crack openings at the last step

Every figure records its axes in the PNG's "ldpmp:axes" text chunk
(ldpmp_plotlib.png_axes). Needs matplotlib and numpy only.
"""
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import ldpmp_plotlib as L  # noqa: E402

ME = "plot_run.py"
CRACK_DAMAGE = 0.95  # facet damage from which a facet counts as cracked


def channels(head):
    """[(name, disp column, force column, stress column, strain column)]"""
    out = []
    for h in head:
        if "_disp_" in h:
            base, unit = h.split("_disp_")
            f = [c for c in head if c.startswith(base + "_force_")]
            out.append({"name": base, "disp": h, "rot": unit == "rad",
                        "force": f[0] if f else None,
                        "stress": base + "_stress_Pa"
                        if base + "_stress_Pa" in head else None,
                        "strain": base + "_strain"
                        if base + "_strain" in head else None})
    return out


def guess_kind(cols, chans, meta):
    np = L.np
    if meta.get("kind"):
        return meta["kind"]
    t = cols["time"]
    if len(chans) > 1:
        return "multiaxial"
    c = chans[0]
    d, f = cols[c["disp"]], cols[c["force"]]
    dt = np.diff(np.concatenate([[0.0], t]))
    if len(t) > 4 and dt.min() > 0 and dt.max() / dt.min() > 50:
        half = slice(len(t) // 2, None)
        vf = np.ptp(f[half]) / max(np.abs(f).max(), 1e-300)
        vd = np.ptp(d[half]) / max(np.abs(d).max(), 1e-300)
        return "creep" if vf < vd else "relaxation"
    if not c["stress"]:
        return "bending"
    i = int(np.argmax(np.abs(f)))
    return "compression" if f[i] < 0 or d[i] < 0 else "tension"


def mark_peak(ax, x, y, fmt, unit):
    np = L.np
    i = int(np.argmax(y))
    ax.plot([x[i]], [y[i]], "o", ms=8, mfc="none", mec="C3", mew=1.5,
            label="peak " + fmt % y[i] + " " + unit)
    return i


def stress_strain(plt, cols, chans, kind):
    np = L.np
    fig, ax = plt.subplots(figsize=(6.4, 4.4), dpi=120)
    extra = {}
    for k, c in enumerate(chans):
        s, e = cols[c["stress"]], cols[c["strain"]]
        sign = -1.0 if kind == "compression" else 1.0
        if kind == "multiaxial":
            sign = -1.0 if s[np.argmax(np.abs(s))] < 0 else 1.0
        x = np.concatenate([[0.0], sign * e])
        y = np.concatenate([[0.0], sign * 1e-6 * s])
        lab = c["name"].replace("_", " ") + (" (compression)" if sign < 0
                                             and kind == "multiaxial" else "")
        ax.plot(x, y, "-", lw=1.5, color="C%d" % k, label=lab)
        i = mark_peak(ax, x, y, "%.3g", "MPa")
        extra.setdefault("peaks_MPa", []).append(float(y[i]))
    word = {"compression": "compressive ", "tension": "tensile "}.get(kind, "")
    ax.set_xlabel("nominal %sstrain (-)" % word)
    ax.set_ylabel("nominal %sstress (MPa)" % word)
    ax.set_xlim(left=0)
    ax.set_ylim(bottom=0) if kind != "multiaxial" else None
    ax.set_title({"tension": "Uniaxial tension", "compression":
                  "Unconfined compression (magnitudes)",
                  "multiaxial": "Every loaded channel (magnitudes)"}[kind])
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    return fig, extra


def load_displacement(plt, cols, chans, title):
    np = L.np
    fig, ax = plt.subplots(figsize=(6.4, 4.4), dpi=120)
    for k, c in enumerate(chans):
        d, f = cols[c["disp"]], cols[c["force"]]
        sign = -1.0 if f[np.argmax(np.abs(f))] < 0 else 1.0
        x = np.concatenate([[0.0], sign * d * (1.0 if c["rot"] else 1e3)])
        moment = c["force"].endswith("_N_m")
        y = np.concatenate([[0.0], sign * f * (1.0 if moment else 1e-3)])
        ax.plot(x, y, "-", lw=1.5, color="C%d" % k,
                label=c["name"].replace("_", " "))
        mark_peak(ax, x, y, "%.3g", "N m" if moment else "kN")
    c = chans[0]
    ax.set_xlabel("load-point rotation (rad)" if c["rot"] else
                  "load-point displacement (mm)")
    ax.set_ylabel("moment (N m)" if c["force"].endswith("_N_m") else
                  "load (kN)")
    ax.set_xlim(left=0)
    ax.set_ylim(bottom=0)
    ax.set_title(title)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    return fig


def error_column(cols, c, kind):
    """the global_error_* column of channel @p c (--error-estimate), or None"""
    unit = ("rad" if c["rot"] else "m") if kind == "creep" else \
        ("N_m" if c["rot"] else "N")
    col = "global_error_%s_%s" % (c["name"], unit)
    return col if col in cols else None


def error_band(ax, cols, c, kind, y, t, keep, div, k, ax_err=None):
    """`ldpmp run --error-estimate`: the estimated global error of the
    plotted quantity (global_error_* columns) as a band y +- |error|, and,
    since at tight tolerances that band is thinner than the line, the band
    -|error| .. +|error| itself on @p ax_err (same units). Returns the
    largest error over the value, or None without the column."""
    np = L.np
    col = error_column(cols, c, kind)
    if col is None:
        return None
    raw = cols[c["disp"] if kind == "creep" else c["force"]]
    # the plotted quantity is linear in the raw one (strain = disp/length,
    # stress = force/area, or a unit change)
    big = np.abs(raw) > 0
    scale = np.zeros_like(raw)
    scale[big] = np.abs(y[big] / raw[big])
    e = np.abs(cols[col]) * scale
    rel = (e[keep & big] / np.abs(y[keep & big])).max() if (keep & big).any() \
        else 0.0
    ax.fill_between(t[keep] / div, (y - e)[keep], (y + e)[keep],
                    color="C%d" % k, alpha=0.3, lw=0,
                    label="estimated error (up to %.1e of the value)" % rel)
    if ax_err is not None:
        ax_err.fill_between(t[keep] / div, -e[keep], e[keep],
                            color="C%d" % k, alpha=0.3, lw=0)
        ax_err.plot(t[keep] / div, (cols[col] * scale)[keep], "-", lw=0.8,
                    color="C%d" % k)
    return rel


def hold_figures(plt, cols, chans, kind):
    """creep / relaxation: main curve and J(t) or E_rel(t), log time."""
    np = L.np
    t = cols["time"]
    keep = t > 0
    div, unit = L.time_unit(t.max())
    figs = []
    ax_err = None
    if any(error_column(cols, c, kind) for c in chans):
        fig, (ax, ax_err) = plt.subplots(
            2, 1, sharex=True, figsize=(6.4, 5.6), dpi=120,
            gridspec_kw={"height_ratios": [3, 1.3]})
    else:
        fig, ax = plt.subplots(figsize=(6.4, 4.4), dpi=120)
    fig2, ax2 = plt.subplots(figsize=(6.4, 4.4), dpi=120)
    have2 = False
    rels = []
    for k, c in enumerate(chans):
        d, f = cols[c["disp"]], cols[c["force"]]
        sign = -1.0 if f[np.argmax(np.abs(f))] < 0 else 1.0
        lab = c["name"].replace("_", " ")
        if kind == "creep":
            if c["strain"]:
                y, yl = sign * cols[c["strain"]], "nominal strain (-)"
            else:
                y, yl = sign * 1e3 * d, "displacement (mm)"
        else:
            if c["stress"]:
                y, yl = sign * 1e-6 * cols[c["stress"]], "nominal stress (MPa)"
            else:
                y, yl = sign * 1e-3 * f, "force (kN)"
        ax.semilogx(t[keep] / div, y[keep], "o-", ms=3, lw=1.2,
                    color="C%d" % k, label=lab)
        rel = error_band(ax, cols, c, kind, y, t, keep, div, k, ax_err)
        if rel is not None:
            rels.append(rel)
        ax.set_ylabel(("creep " if kind == "creep" else "relaxing ") + yl)
        if ax_err is not None:
            ax_err.set_ylabel("estimated\nerror " + yl[yl.rfind("("):])
        if c["stress"] and c["strain"]:
            s, e = cols[c["stress"]], cols[c["strain"]]
            ok = keep & (np.abs(s) > 0) & (np.abs(e) > 0)
            if kind == "creep":
                ax2.semilogx(t[ok] / div, 1e9 * e[ok] / s[ok], "o-", ms=3,
                             color="C%d" % k, label=lab)
            else:
                ax2.semilogx(t[ok] / div, 1e-9 * s[ok] / e[ok], "o-", ms=3,
                             color="C%d" % k, label=lab)
            have2 = True
    ax.set_xlabel("" if ax_err is not None else
                  "time (%s, log scale)" % unit)
    ax.set_title("Creep under constant load" if kind == "creep"
                 else "Relaxation under held displacement")
    if ax_err is not None:
        # the figure's record keeps the main axes first (ax[0]); the error
        # panel says the largest error over the value in its title
        ax_err.set_xlabel("time (%s, log scale)" % unit)
        ax_err.set_title("estimated global error (--error-estimate): up to "
                         "%.1e of the value" % max(rels + [0.0]), fontsize=8)
        ax_err.axhline(0.0, color="0.5", lw=0.6)
        ax_err.grid(True, which="both", alpha=0.3)
        ax_err.ticklabel_format(axis="y", style="sci", scilimits=(-2, 3))
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    figs.append(("curve.png", fig))
    if have2:
        ax2.set_xlabel("time (%s, log scale)" % unit)
        if kind == "creep":
            ax2.set_ylabel("creep compliance J(t) = eps/sigma (1/GPa)")
            ax2.set_title("Creep compliance")
        else:
            ax2.set_ylabel("relaxation modulus E(t) = sigma/eps (GPa)")
            ax2.set_title("Relaxation modulus")
        ax2.grid(True, which="both", alpha=0.3)
        ax2.legend(fontsize=8)
        fig2.tight_layout()
        figs.append(("compliance.png" if kind == "creep" else "modulus.png",
                     fig2))
    else:
        plt.close(fig2)
        sys.stderr.write("%s: no nominal stress/strain columns in run.csv; "
                         "no %s figure\n" % (ME, "compliance" if kind ==
                                             "creep" else "modulus"))
    return figs


def facet_area(v):
    """areas of the facet triangles of a facets .vtu"""
    np = L.np
    p = v["points"]
    tri = p[v["connectivity"].reshape(-1, 3)]
    return 0.5 * np.linalg.norm(np.cross(tri[:, 1] - tri[:, 0],
                                         tri[:, 2] - tri[:, 0]), axis=1)


def damage_series(run_dir, cols):
    """(t, count, area_m2, max_opening_m, source) from run.csv's columns or,
    in runs written before they existed, from the facet frames."""
    np = L.np
    if "cracked_facets" in cols:
        return (cols["time"], cols["cracked_facets"], cols["cracked_area_m2"],
                cols["max_crack_opening_m"], "every step (run.csv)")
    pvd = os.path.join(run_dir, "facets.pvd")
    if not os.path.exists(pvd):
        return None
    ts, n, a, w = [], [], [], []
    area = None
    for t, path in L.read_pvd(pvd):
        v = L.read_vtu(path)
        if area is None:
            area = v["cell"].get("area_m2")
            if area is None:
                area = facet_area(v)
        cd = v["cell"]
        d = cd["damage"]
        op = cd.get("crack_opening_m", cd.get("crack_opening"))
        sel = d >= CRACK_DAMAGE
        ts.append(t)
        n.append(sel.sum())
        a.append(area[sel].sum())
        w.append(op.max() if len(op) else 0.0)
    return (np.array(ts), np.array(n), np.array(a), np.array(w),
            "VTK frames (facets.pvd)")


def damage_figure(plt, series, kind):
    np = L.np
    t, n, a, w, src = series
    logt = kind in ("creep", "relaxation")
    div, unit = L.time_unit(max(t.max(), 1e-300))
    fig, axs = plt.subplots(3, 1, figsize=(6.4, 7.0), dpi=120, sharex=True)
    plot = (lambda ax, x, y: ax.semilogx(x[x > 0], y[x > 0], "o-", ms=3)) \
        if logt else (lambda ax, x, y: ax.plot(x, y, "o-", ms=3))
    plot(axs[0], t / div, n)
    axs[0].set_ylabel("cracked facets (count)")
    plot(axs[1], t / div, 1e6 * a)
    axs[1].set_ylabel("cracked facet area (mm^2)")
    plot(axs[2], t / div, 1e6 * w)
    axs[2].set_ylabel("largest crack opening (um)")
    axs[2].set_xlabel("time (%s%s)" % (unit, ", log scale" if logt else ""))
    axs[0].set_title("Damage evolution: facets with damage >= %.2f (%s)"
                     % (CRACK_DAMAGE, src), fontsize=9)
    for ax in axs:
        ax.grid(True, alpha=0.3)
    fig.tight_layout()
    return fig


def crack_width_figure(plt, run_dir):
    np = L.np
    pvd = os.path.join(run_dir, "facets.pvd")
    if not os.path.exists(pvd):
        return None
    frames = L.read_pvd(pvd)
    t, path = frames[-1]
    v = L.read_vtu(path)
    cd = v["cell"]
    op = cd.get("crack_opening_m", cd.get("crack_opening"))
    sel = cd["damage"] >= CRACK_DAMAGE
    fig, ax = plt.subplots(figsize=(6.4, 4.4), dpi=120)
    div, unit = L.time_unit(max(t, 1e-300))
    if sel.any():
        ax.hist(1e6 * op[sel], bins=40, color="C1", edgecolor="k", lw=0.4)
        ax.set_title("Crack openings at the last step (t = %.4g %s): %d "
                     "cracked facets" % (t / div, unit, int(sel.sum())),
                     fontsize=9)
    else:
        ax.text(0.5, 0.5, "no fracture in this run\n(no facet with damage "
                ">= %.2f at t = %.4g %s)" % (CRACK_DAMAGE, t / div, unit),
                ha="center", va="center", transform=ax.transAxes)
        ax.set_title("Crack openings at the last step", fontsize=9)
    ax.set_xlabel("crack opening (um)")
    ax.set_ylabel("cracked facets (count)")
    ax.grid(True, alpha=0.3)
    fig.tight_layout()
    return fig


def main(argv):
    args = argv[1:]
    if not args or args[0] in ("-h", "--help"):
        sys.stdout.write(__doc__)
        return 0 if args else 2
    run_dir, kind, out = args[0], None, None
    i = 1
    while i < len(args):
        if args[i] == "--kind" and i + 1 < len(args):
            kind = args[i + 1]
            i += 2
        elif args[i] == "--out" and i + 1 < len(args):
            out = args[i + 1]
            i += 2
        else:
            L.fail(ME, "unknown argument %r (see --help)" % args[i], 2)
    mpl, np = L.require(ME, "matplotlib", "numpy")
    L.np = np
    mpl.use("Agg")
    import matplotlib.pyplot as plt
    out = out or run_dir
    os.makedirs(out, exist_ok=True)
    csv = os.path.join(run_dir, "run.csv")
    if not os.path.exists(csv):
        L.fail(ME, "no run.csv in %s (is it an `ldpmp run` output folder?)"
               % run_dir)
    head, cols = L.read_csv(csv)
    if not len(cols.get("time", [])):
        L.fail(ME, "%s has no data rows" % csv)
    meta = {}
    mp = os.path.join(run_dir, "run.json")
    if os.path.exists(mp):
        with open(mp) as f:
            meta = json.load(f)
    chans = channels(head)
    if not chans:
        L.fail(ME, "%s has no *_disp_* columns" % csv)
    kind = kind or guess_kind(cols, chans, meta)
    kinds = ("tension", "compression", "creep", "relaxation", "bending",
             "multiaxial", "pull-out")
    if kind not in kinds:
        L.fail(ME, "unknown test kind %r (one of %s)" % (kind, ", ".join(kinds)),
               2)
    written = []
    if kind in ("creep", "relaxation"):
        for name, fig in hold_figures(plt, cols, chans, kind):
            written.append(L.save(fig, os.path.join(out, name), kind))
    elif kind in ("tension", "compression", "multiaxial") and \
            all(c["stress"] and c["strain"] for c in chans):
        fig, extra = stress_strain(plt, cols, chans, kind)
        written.append(L.save(fig, os.path.join(out, "curve.png"), kind, extra))
    else:
        if kind not in ("bending", "pull-out"):
            sys.stderr.write("%s: no nominal stress/strain columns in run.csv;"
                             " plotting load against displacement\n" % ME)
        fig = load_displacement(plt, cols, chans, {
            "bending": "Bending: load against load-point displacement",
            "pull-out": "Pull-out: rod force against slip"}.get(
                kind, "Load against displacement (magnitudes)"))
        written.append(L.save(fig, os.path.join(out, "curve.png"), kind))
    series = damage_series(run_dir, cols)
    if series is not None:
        written.append(L.save(damage_figure(plt, series, kind),
                              os.path.join(out, "damage.png"), kind))
    fig = crack_width_figure(plt, run_dir)
    if fig is not None:
        written.append(L.save(fig, os.path.join(out, "crack_widths.png"), kind))
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main(sys.argv))
    except (OSError, ValueError, KeyError) as e:
        L.fail(ME, "cannot make the figures: %s" % e)
