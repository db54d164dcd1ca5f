#!/usr/bin/python3
"""The wall shear stress next to the leaflets' corners, where it is singular.

A leaflet of the fixed valve is a plate with square corners. Next to a corner the
flow is Stokes flow (the local Reynolds number r |u| / nu goes to zero with r), and
the stream function of flow in a wedge of fluid angle 2 alpha between two no-slip
walls is psi ~ r^(1 + mu) f(theta) (Dean & Montagnon 1949, Moffatt 1964), with mu
the smallest positive root of
    sin(2 alpha mu) = -mu sin(2 alpha)    (psi even about the bisector: flow round the corner)
    sin(2 alpha mu) = +mu sin(2 alpha)    (psi odd).
Velocity grows like r^mu and the wall shear stress like r^(mu - 1): singular for
mu < 1, i.e. for a fluid angle above pi (a convex corner of the solid). A 90-degree
plate corner has 2 alpha = 3 pi / 2 and mu = 0.5445, tau ~ r^-0.4555; a knife edge
(2 alpha = 2 pi) mu = 1/2. The per-face peak of the mesh therefore grows without
bound as the mesh is refined, and any average over a length w that includes the
corner converges only like h^mu; a particle method smooths the corner over its
kernel support.

This tool reads a `dmhs compare` result's DIR/wall_shear.vtp and, for each leaflet
side (upper, lower), takes the face with the mesh's largest per-face value, finds
the corner it ends at (the intersection of its boundary line with that of the
nearest face of another direction), solves the eigenvalue equation above for the
corner's fluid angle, fits the mesh's local exponent d ln tau / d ln s along the
peak face's line (s = distance from the corner; the corner face itself, which carries
a cell average, is left out) and compares the particles' values with the mesh's in
bands of s, and over s from one particle spacing on (relative L2 and largest
relative difference per face: where the particles can resolve the stress). It
writes DIR/wall_shear_corner.json (or --json) and, with --figure, a log-log figure
of tau(s).

Example:
  reports/wall_shear_corner.py out/validate/compare_valve_0.2 --figure corner.png
"""
import argparse
import json
import math
import os
import sys

import numpy as np


def corner_exponent(fluid_angle):
    """Smallest positive mu of the two Stokes-wedge eigenvalue equations for the fluid
    angle 2 alpha [rad] (real roots; None when both are >= 1, no singular shear)."""
    s2a = math.sin(fluid_angle)
    best = None
    for sign in (-1.0, 1.0):
        def g(mu):
            return math.sin(fluid_angle * mu) - sign * mu * s2a
        # Scan (0, 1] for a sign change, then bisect (mu = 0 is the trivial root).
        grid = np.linspace(1e-6, 1.0, 4001)
        vals = [g(m) for m in grid]
        for k in range(len(grid) - 1):
            if vals[k] == 0.0 or vals[k] * vals[k + 1] < 0:
                lo, hi = grid[k], grid[k + 1]
                for _ in range(80):
                    mid = 0.5 * (lo + hi)
                    if g(lo) * g(mid) <= 0:
                        hi = mid
                    else:
                        lo = mid
                mu = 0.5 * (lo + hi)
                if mu < 1.0 - 1e-9 and (best is None or mu < best[0]):
                    best = (mu, "even" if sign < 0 else "odd")
                break
    return best


def read_wall_shear(vtp):
    import vtk
    from vtk.util.numpy_support import vtk_to_numpy
    r = vtk.vtkXMLPolyDataReader()
    r.SetFileName(vtp)
    r.Update()
    pd = r.GetOutput()
    if pd is None or pd.GetNumberOfPoints() == 0:
        sys.exit(f"wall_shear_corner: cannot read {vtp}")
    xy = vtk_to_numpy(pd.GetPoints().GetData())[:, :2].astype(float)
    arr = {pd.GetPointData().GetArrayName(i): vtk_to_numpy(pd.GetPointData().GetArray(i)).astype(float)
           for i in range(pd.GetPointData().GetNumberOfArrays())}
    return xy, arr


def analyse_side(xy, arr, sel, width, bands, spacing=None):
    """Corner analysis of the faces `sel` (one leaflet side); with the particle spacing,
    also the agreement beyond one spacing from the corner (up to the last band edge),
    where the particles can resolve the wall shear stress."""
    idx = np.where(sel)[0]
    if idx.size < 4:
        return None
    n = arr["normal"][:, :2]
    h = arr["face_length_m"]
    p = idx[np.argmax(arr["mesh"][idx])]              # the mesh's per-face peak
    same = idx[np.abs(n[idx] @ n[p] - 1.0) < 1e-3]     # faces on the peak face's line (same normal)
    other = idx[np.abs(n[idx] @ n[p] - 1.0) >= 1e-3]
    if other.size == 0:
        return None
    t = np.array([-n[p][1], n[p][0]])                  # tangent of the peak face's line
    # The nearest face of another direction, and the corner where the two lines meet:
    # c = x_p + a t with (c - x_q) . n_q = 0.
    q = other[np.argmin(np.linalg.norm(xy[other] - xy[p], axis=1))]
    denom = t @ n[q]
    if abs(denom) < 1e-6:
        return None
    a = -((xy[p] - xy[q]) @ n[q]) / denom
    corner = xy[p] + a * t
    # Fluid angle: pi + theta for a convex corner of the solid (the other face lies on
    # the solid side of the peak face's line: (x_q - c) . n_p < 0), pi - theta else.
    theta = math.acos(max(-1.0, min(1.0, float(n[p] @ n[q]))))
    convex = (xy[q] - corner) @ n[p] < 0
    fluid_angle = math.pi + theta if convex else math.pi - theta
    root = corner_exponent(fluid_angle)
    # Along the peak face's line, on the peak face's side of the corner.
    direction = np.sign((xy[p] - corner) @ t)
    s_all = ((xy[same] - corner) @ t) * direction
    keep = s_all > 0
    line, s = same[keep], s_all[keep]
    order = np.argsort(s)
    line, s = line[order], s[order]
    mesh = arr["mesh"][line]
    out = {"corner_m": corner.tolist(), "fluid_angle_deg": math.degrees(fluid_angle), "convex": bool(convex),
           "peak_face_m": xy[p].tolist(), "peak_face_normal": n[p].tolist(),
           "mesh_peak_face_pa": float(arr["mesh"][p]), "face_length_m": float(h[p])}
    if root is not None:
        out["theory"] = {"mu": root[0], "mode": root[1], "shear_exponent": root[0] - 1.0}
    # Fit ln tau = e ln s + c over s in [1.5 h, w / 2]: past the corner face, within the
    # singular zone (half the leaflet thickness by default).
    lo, hi = 1.5 * h[p], 0.5 * width
    fit = (s >= lo) & (s <= hi) & (mesh > 0)
    if fit.sum() >= 3:
        e, c = np.polyfit(np.log(s[fit]), np.log(mesh[fit]), 1)
        out["mesh_fit"] = {"exponent": float(e), "s_range_m": [float(lo), float(hi)], "faces": int(fit.sum())}
    rows = []
    for b0, b1 in zip(bands[:-1], bands[1:]):
        k = (s >= b0) & (s < b1)  # face centres in the band
        if not k.any():
            continue
        row = {"s_m": [float(b0), float(b1)], "faces": int(k.sum()), "mesh_pa": float(mesh[k].mean())}
        for name, key in (("particle_mls", "particle_mls"), ("particle_traction", "particle_traction")):
            if key in arr:
                v = float(arr[key][line][k].mean())
                row[name + "_pa"] = v
                row[name + "_rel_difference"] = v / row["mesh_pa"] - 1.0 if row["mesh_pa"] > 0 else None
        rows.append(row)
    out["bands"] = rows
    if spacing:
        k = (s >= spacing) & (s < bands[-1])
        if k.any():
            far = {"s_m": [float(spacing), float(bands[-1])], "faces": int(k.sum())}
            for key in ("particle_mls", "particle_traction"):
                if key in arr:
                    d = arr[key][line][k] - mesh[k]
                    far[key + "_rel_l2"] = float(np.linalg.norm(d) / np.linalg.norm(mesh[k]))
                    far[key + "_max_rel"] = float(np.max(np.abs(d) / mesh[k]))
            out["beyond_one_spacing"] = far
    out["profile"] = {"s_m": s.tolist(), "mesh_pa": mesh.tolist(),
                      **{k: arr[k][line].tolist() for k in ("particle_mls", "particle_traction") if k in arr}}
    return out


def analyse(xy, arr, width, spacing=None):
    """Both sides of the leaflets (patch 1): upper (y > 0) and lower (y < 0), bands of
    s at width x (0, 1/5, 1/2, 1, 2, 4); beyond one particle spacing if given."""
    bands = [width * f for f in (0.0, 0.2, 0.5, 1.0, 2.0, 4.0)]
    leaflet = arr["patch"] == 1
    return {"width_m": width, "particle_spacing_m": spacing, "sides": {
        "upper": analyse_side(xy, arr, leaflet & (xy[:, 1] > 0), width, bands, spacing),
        "lower": analyse_side(xy, arr, leaflet & (xy[:, 1] < 0), width, bands, spacing)}}


def figure(result, path, label):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    sides = [(k, v) for k, v in result["sides"].items() if v]
    fig, axes = plt.subplots(1, len(sides), figsize=(5.6 * len(sides), 4.0), squeeze=False)
    for ax, (side, r) in zip(axes[0], sides):
        pr = r["profile"]
        s = np.array(pr["s_m"])
        ax.loglog(s * 1e3, pr["mesh_pa"], "ko-", ms=3, lw=1, label="mesh (OpenFOAM), per face")
        if "particle_mls" in pr:
            ax.loglog(s * 1e3, pr["particle_mls"], "--", color="C0", label="particles: MLS field")
        if "particle_traction" in pr:
            ax.loglog(s * 1e3, pr["particle_traction"], "-", color="C1", label="particles: traction")
        if "theory" in r and "mesh_fit" in r:
            e = r["theory"]["shear_exponent"]
            lo, hi = r["mesh_fit"]["s_range_m"]
            k = (s >= lo) & (s <= hi)
            if k.any():
                c = np.exp(np.mean(np.log(np.array(pr["mesh_pa"])[k]) - e * np.log(s[k])))
                ss = np.geomspace(s[0], min(s[-1], 2 * result["width_m"]), 50)  # near the corner only
                ax.loglog(ss * 1e3, c * ss ** e, ":", color="0.4",
                          label=f"Stokes corner: s^{e:.3f} (fluid angle {r['fluid_angle_deg']:.0f} deg); "
                                f"mesh fit s^{r['mesh_fit']['exponent']:.3f}")
        ax.set_xlabel("distance s from the corner along the face [mm]")
        ax.set_ylabel("wall shear stress [Pa]")
        ax.set_title(f"{side} leaflet, corner at ({r['corner_m'][0]:.4g}, {r['corner_m'][1]:.4g}) m", fontsize=9)
        ax.legend(fontsize=7)
    fig.suptitle(f"wall shear stress next to the leaflet corner ({label})", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("dir", help="a dmhs compare output directory (wall_shear.vtp, comparison.json)")
    ap.add_argument("--json", help="output JSON (default DIR/wall_shear_corner.json)")
    ap.add_argument("--figure", help="write the log-log figure here (PNG)")
    ap.add_argument("--width", type=float,
                    help="the singular zone's scale w [m] (default: the comparator's filter width, the leaflet "
                         "thickness); bands of s at w x (0, 1/5, 1/2, 1, 2, 4), fit over [1.5 h, w/2]")
    ap.add_argument("--spacing", type=float, help="particle spacing dx [m] (default: comparison.json's "
                    "interpolation.particle_spacing_m): the agreement is also given over s in [dx, 4 w)")
    a = ap.parse_args()
    vtp = os.path.join(a.dir, "wall_shear.vtp")
    if not os.path.exists(vtp):
        sys.exit(f"wall_shear_corner: no {vtp} (a valve comparison writes it)")
    width, spacing = a.width, a.spacing
    label = a.dir
    comp = os.path.join(a.dir, "comparison.json")
    if os.path.exists(comp):
        with open(comp) as f:
            j = json.load(f)
        lf = (j.get("wall_shear_stress") or {}).get("leaflets") or {}
        width = width or lf.get("filter_width_m")
        spacing = spacing or (j.get("interpolation") or {}).get("particle_spacing_m")
        label = j.get("particles", label) if isinstance(j.get("particles"), str) else label
    if not width or width <= 0:
        sys.exit("wall_shear_corner: no filter width in comparison.json; give --width (m, > 0)")
    xy, arr = read_wall_shear(vtp)
    for k in ("mesh", "normal", "patch", "face_length_m"):
        if k not in arr:
            sys.exit(f"wall_shear_corner: {vtp} has no '{k}' array")
    result = {"source": vtp, **analyse(xy, arr, width, spacing)}
    if not any(result["sides"].values()):
        sys.exit(f"wall_shear_corner: no leaflet corner found in {vtp}")
    out = a.json or os.path.join(a.dir, "wall_shear_corner.json")
    with open(out, "w") as f:
        json.dump(result, f, indent=1)
    for side, r in result["sides"].items():
        if not r:
            continue
        th = r.get("theory", {})
        fit = r.get("mesh_fit", {})
        print(f"{side}: corner {r['corner_m'][0]:.5g} {r['corner_m'][1]:.5g} m, fluid angle {r['fluid_angle_deg']:.1f} deg, "
              f"Stokes exponent {th.get('shear_exponent', float('nan')):.4f}, mesh fit {fit.get('exponent', float('nan')):.4f}")
        for b in r["bands"]:
            diffs = ", ".join(f"{k[:-len('_rel_difference')].replace('particle_', '')} {100 * v:+.1f} %"
                              for k, v in b.items() if k.endswith("_rel_difference") and v is not None)
            print(f"  s {1e3 * b['s_m'][0]:.2f}-{1e3 * b['s_m'][1]:.2f} mm: mesh {b['mesh_pa']:.4g} Pa; {diffs}")
        far = r.get("beyond_one_spacing")
        if far:
            l2 = ", ".join(f"{k[len('particle_'):-len('_rel_l2')]} rel L2 {100 * v:.1f} %" for k, v in far.items()
                           if k.endswith("_rel_l2"))
            print(f"  beyond one particle spacing (s {1e3 * far['s_m'][0]:.3f}-{1e3 * far['s_m'][1]:.2f} mm, "
                  f"{far['faces']} faces): {l2}")
    if a.figure:
        figure(result, a.figure, label)
    print(f"wall_shear_corner: {out}")


if __name__ == "__main__":
    main()
