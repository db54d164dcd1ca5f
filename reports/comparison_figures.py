#!/usr/bin/python3
"""Figures of one `dmhs compare` result (like the paper's Figs 3 and 4, side by side).

Reads DIR/comparison.vtu and DIR/comparison.json and writes, into DIR (or --out):
  velocity.png      |u| from the particles, from the mesh (same colour scale) and
                    their difference, with velocity vectors on the first two panels;
  shear_stress.png  the shear stress tau from both and the difference;
  profiles.png      u(y) from both at the profile stations (the cells whose centroid
                    lies within half a cell width, sqrt(area)/2, of the station line,
                    the comparator's rule);
  wall_shear.png    the wall shear stress along the upper leaflet's axis-side face and
                    along the upper wall against x (DIR/wall_shear.vtp): the mesh's, raw
                    and averaged over the comparator's filter width, and the particles'
                    (MLS-extrapolated field averaged the same way, and the traction of the
                    walls' viscous force where the snapshots carry it);
each panel with labelled units. The cells are drawn as their x-y polygons.

Example:
  reports/comparison_figures.py out/validate/compare_valve_0.2
"""
import argparse
import json
import os
import sys

import numpy as np
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.collections import PolyCollection  # noqa: E402
import vtk  # noqa: E402
from vtk.util.numpy_support import vtk_to_numpy  # noqa: E402


def read_cells(vtu):
    r = vtk.vtkXMLUnstructuredGridReader()
    r.SetFileName(vtu)
    r.Update()
    g = r.GetOutput()
    if g is None or g.GetNumberOfCells() == 0:
        sys.exit(f"comparison_figures: cannot read {vtu}")
    pts = vtk_to_numpy(g.GetPoints().GetData())
    polys = []
    for c in range(g.GetNumberOfCells()):
        ids = g.GetCell(c).GetPointIds()
        p = np.array([pts[ids.GetId(k)] for k in range(ids.GetNumberOfIds())])
        low = p[p[:, 2] < 0.5 * (p[:, 2].min() + p[:, 2].max())][:, :2]
        m = low.mean(axis=0)
        order = np.argsort(np.arctan2(low[:, 1] - m[1], low[:, 0] - m[0]))
        polys.append(low[order])
    cd = g.GetCellData()
    arrays = {cd.GetArrayName(i): vtk_to_numpy(cd.GetArray(i)) for i in range(cd.GetNumberOfArrays())}
    centres, areas = [], []
    for p in polys:  # polygon centroid and area (shoelace), as the comparator computes them
        q = np.roll(p, -1, axis=0)
        cr = p[:, 0] * q[:, 1] - q[:, 0] * p[:, 1]
        a = 0.5 * cr.sum()
        centres.append([((p[:, 0] + q[:, 0]) * cr).sum() / (6 * a), ((p[:, 1] + q[:, 1]) * cr).sum() / (6 * a)])
        areas.append(a)
    return polys, np.array(centres), np.array(areas), arrays


def panel(ax, polys, values, title, unit, vmin, vmax, cmap):
    pc = PolyCollection(polys, array=np.ma.masked_invalid(values), cmap=cmap, edgecolors="none")
    pc.set_clim(vmin, vmax)
    ax.add_collection(pc)
    ax.autoscale_view()
    ax.set_aspect("equal")
    ax.set_title(title, fontsize=9)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    plt.colorbar(pc, ax=ax, label=unit, shrink=0.8)


def quiver(ax, centres, vel, every):
    k = np.arange(0, len(centres), every)
    ax.quiver(centres[k, 0], centres[k, 1], vel[k, 0], vel[k, 1], color="k", width=0.002, scale_units="xy",
              angles="xy", scale=np.nanmax(np.hypot(vel[:, 0], vel[:, 1])) / 0.004)


def triple(polys, centres, a, b, diff, name, unit, path, label, vel=None):
    finite = np.concatenate([a[np.isfinite(a)], b[np.isfinite(b)]])
    vmax = float(finite.max()) if finite.size else 1.0
    dmax = float(np.nanmax(np.abs(diff))) if np.isfinite(diff).any() else 1.0
    fig, axes = plt.subplots(3, 1, figsize=(9, 11))
    panel(axes[0], polys, a, f"particles: {name} ({label})", unit, 0.0, vmax, "viridis")
    panel(axes[1], polys, b, f"mesh (OpenFOAM): {name}", unit, 0.0, vmax, "viridis")
    panel(axes[2], polys, diff, f"difference particles - mesh: {name}", unit, -dmax, dmax, "RdBu_r")
    if vel is not None:
        every = max(1, len(centres) // 900)
        quiver(axes[0], centres, vel[0], every)
        quiver(axes[1], centres, vel[1], every)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("dir")
    ap.add_argument("--out", default=None)
    a = ap.parse_args()
    out = a.out or a.dir
    os.makedirs(out, exist_ok=True)
    with open(os.path.join(a.dir, "comparison.json")) as f:
        j = json.load(f)
    polys, centres, areas, arr = read_cells(os.path.join(a.dir, "comparison.vtu"))
    pv, mv = arr["particle_velocity"], arr["mesh_velocity"]
    pmag, mmag = np.hypot(pv[:, 0], pv[:, 1]), np.hypot(mv[:, 0], mv[:, 1])
    label = {"time": f"t = {j.get('time_s')} s", "window": f"mean over {j.get('window_s')} s",
             "phase": f"phase {(j.get('phase') or {}).get('phase')}",
             "steady": "time average"}[j["mode"]]
    triple(polys, centres, pmag, mmag, pmag - mmag, "|u|", "m/s", os.path.join(out, "velocity.png"), label,
           vel=(pv, mv))
    pt, mt = arr["particle_shear_stress"], arr["mesh_shear_stress"]
    triple(polys, centres, pt, mt, pt - mt, "shear stress", "Pa", os.path.join(out, "shear_stress.png"), label)
    stations = [(s["name"], s["x_m"]) for s in j.get("stations", [])]
    if stations:
        fig, axes = plt.subplots(1, len(stations), figsize=(3.2 * len(stations), 4.2), sharey=True)
        for ax, (name, xs) in zip(np.atleast_1d(axes), stations):
            k = np.abs(centres[:, 0] - xs) < 0.5 * np.sqrt(areas)
            order = np.argsort(centres[k, 1])
            y = centres[k, 1][order]
            ax.plot(mv[k, 0][order], y, "k-", label="mesh (OpenFOAM)")
            ax.plot(pv[k, 0][order], y, "o", ms=3, color="C1", label="particles")
            ax.set_title(f"{name.replace('_', ' ')}, x = {xs:.4f} m", fontsize=9)
            ax.set_xlabel("u [m/s]")
        np.atleast_1d(axes)[0].set_ylabel("y [m]")
        np.atleast_1d(axes)[0].legend(fontsize=8)
        fig.suptitle(f"velocity profiles ({label})", fontsize=10)
        fig.tight_layout()
        fig.savefig(os.path.join(out, "profiles.png"), dpi=110)
        plt.close(fig)
    wrote = ["velocity.png", "shear_stress.png"] + (["profiles.png"] if stations else [])
    if wall_shear_figure(a.dir, os.path.join(out, "wall_shear.png"), label):
        wrote.append("wall_shear.png")
    print(f"comparison_figures: {', '.join(wrote)} in {out}")


def wall_shear_figure(comp_dir, path, label):
    """Wall shear stress along the upper leaflet (axis-side face) and the upper wall."""
    vtp = os.path.join(comp_dir, "wall_shear.vtp")
    if not os.path.exists(vtp):
        return False
    from wall_shear_corner import read_wall_shear
    xy, arr = read_wall_shear(vtp)
    n = arr["normal"]
    panels = [("upper leaflet, axis-side face", (arr["patch"] == 1) & (xy[:, 1] > 0) & (n[:, 1] < -0.9)),
              ("upper wall", (arr["patch"] == 0) & (xy[:, 1] > 0))]
    panels = [(t, k) for t, k in panels if k.any()]
    if not panels:
        return False
    fig, axes = plt.subplots(1, len(panels), figsize=(6.2 * len(panels), 3.8))
    for ax, (title, k) in zip(np.atleast_1d(axes), panels):
        order = np.argsort(xy[k, 0])
        x = xy[k, 0][order]
        ax.plot(x, arr["mesh"][k][order], "-", color="0.6", lw=1, label="mesh (OpenFOAM), per face")
        ax.plot(x, arr["mesh_filtered"][k][order], "k-", lw=1.5, label="mesh, averaged")
        ax.plot(x, arr["particle_mls_filtered"][k][order], "--", color="C0", label="particles: MLS field, averaged")
        if "particle_traction" in arr:
            ax.plot(x, arr["particle_traction"][k][order], "-", color="C1", label="particles: traction, averaged")
        ax.set_title(title, fontsize=9)
        ax.set_xlabel("x [m]")
        ax.set_ylabel("wall shear stress [Pa]")
    np.atleast_1d(axes)[0].legend(fontsize=7)
    fig.suptitle(f"wall shear stress ({label})", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return True


if __name__ == "__main__":
    main()
