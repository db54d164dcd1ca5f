#!/usr/bin/python3
"""Report page of `dmhs sweep`: speed against accuracy, both methods on the same axes.

Reads DIR/sweep.json (written by `dmhs sweep`) and writes DIR/report/:
  sweep_FAMILY.png  per scene family, log-log: error against wall time (left) and
                    against cost (particle-steps for dmhs, cell-steps for OpenFOAM;
                    right), one series per method labelled with its observed order
                    of convergence (fit of error against spacing / cell size), each
                    point labelled with its resolution, the family's Pareto front
                    (no other point is both faster and more accurate) drawn as a
                    grey step line, the map's error threshold dashed;
  sweep.html        the charts (embedded), the fits and a table of every point.

Example:
  reports/sweep_report.py out/sweep
"""
import argparse
import html
import json
import pathlib
import sys

import matplotlib

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from html_parts import cell, embed, table, write_page  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

COLOURS = {"dmhs": "#d62728", "openfoam": "#1f77b4"}
MARKERS = {"dmhs": "o", "openfoam": "s"}


def ran(p):
    return p["outcome"] in ("accurate", "inaccurate") and p.get("error", 0) > 0


def error_label(maps):
    """The y axis: the exact profile's error, or |u| against the family's reference mesh level."""
    ref = next((m["reference"] for m in maps if m.get("accuracy") == "mesh" and m.get("reference")), None)
    if ref is None:
        return "relative L2 error of u(y)"
    axis = next((m["x"]["key"].split(".")[-1] for m in maps if m["name"] == ref["map"]), "")
    return (f"rel. L2 error of |u|, {ref['window_s'][0]:g}-{ref['window_s'][1]:g} s, "
            f"against OpenFOAM {axis} {ref['x']:g}")


def draw(family, maps, fits, front, path):
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.4))
    for ax, key, label in ((axes[0], "wall_time_s", "wall time [s]"),
                           (axes[1], "cost", "cost [particle-steps or cell-steps]")):
        for m in maps:
            pts = [p for p in m["points"] if ran(p) and p.get(key, 0) > 0]
            if not pts:
                continue
            fit = fits.get(m["name"])
            lab = f"{m['solver']} ({m['x']['key'].split('.')[-1]})"
            if fit:
                lab += f", observed order {fit['observed_order']:.2f}"
            xs, ys = [p[key] for p in pts], [p["error"] for p in pts]
            ax.plot(xs, ys, marker=MARKERS.get(m["solver"], "^"), color=COLOURS.get(m["solver"], "k"), label=lab)
            for p in pts:
                ax.annotate(f"{p['x']:g}", (p[key], p["error"]), textcoords="offset points", xytext=(4, 4),
                            fontsize=7)
        if key == "wall_time_s" and front:
            fp = sorted(front, key=lambda p: p[key])
            ax.step([p[key] for p in fp], [p["error"] for p in fp], where="post", color="#888", lw=3, alpha=0.4,
                    label="Pareto front")
        th = min(m["threshold"] for m in maps)
        ax.axhline(th, ls="--", color="#555", lw=0.8, label=f"threshold {th:g}")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel(label)
        ax.set_ylabel(error_label(maps))
        ax.grid(True, which="both", alpha=0.3)
    axes[0].legend(fontsize=7)
    fig.suptitle(f"Speed against accuracy: {family}", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def section(js, figdir):
    fits = {f["map"]: f for f in js["fits"]}
    families = sorted({m["family"] for m in js["maps"]})
    parts = []
    for fam in families:
        maps = [m for m in js["maps"] if m["family"] == fam]
        names = set(js["pareto_front"].get(fam, []))
        front = [p for m in maps for p in m["points"] if f"{m['name']}/{p['name']}" in names]
        png = figdir / f"sweep_{fam}.png"
        draw(fam, maps, fits, front, png)
        parts.append(f"<h3>{html.escape(fam)}</h3><p>Error: {html.escape(error_label(maps))}.</p>{embed(png, fam)}")
        rows = []
        for m in maps:
            f = fits.get(m["name"])
            rows.append([cell(m["name"]), cell(m["solver"]), cell(f and f["observed_order"], ".2f"),
                         cell(f and f["wall_s_vs_h"]["exponent"], ".2f"),
                         cell(f and f["cost_vs_h"] and f["cost_vs_h"]["exponent"], ".2f"), cell(f and f["error_vs_h"]["points"])])
        parts.append(table(["map", "method", "observed order (e ~ h^p)", "wall ~ h^q", "cost ~ h^q", "points"], rows))
        prow = [[cell(m["solver"]), cell(p["x"]), cell(p.get("h_m"), ".3g"), cell(p["outcome"]), cell(p.get("error"), ".3g"),
                 cell(p["wall_time_s"], ".3g"), cell(p.get("cost"), ".3g"), cell(p["particles"]),
                 "yes" if f"{m['name']}/{p['name']}" in names else ""] for m in maps for p in m["points"]]
        parts.append(table(["method", "resolution", "h [m]", "outcome", "error", "wall [s]", "cost",
                            "particles / cells", "Pareto"], prow))
    return "\n".join(parts)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("dir", type=pathlib.Path)
    a = ap.parse_args()
    js = json.loads((a.dir / "sweep.json").read_text())
    out = a.dir / "report"
    out.mkdir(parents=True, exist_ok=True)
    body = "<h2>Speed against accuracy</h2>" + section(js, out)
    write_page(out / "sweep.html", "dmhs sweep", body, cell_font="80%")
    print(f"sweep_report: {out / 'sweep.html'}")


if __name__ == "__main__":
    main()
