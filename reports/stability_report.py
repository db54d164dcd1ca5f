#!/usr/bin/python3
"""Report page of `dmhs stability`: one chart per stability map and its table.

Reads DIR/stability.json (written by `dmhs stability`) and writes DIR/report/:
  map_NAME.png     the map's grid, x against y (log axes where the values span a
                   factor 10 or more): accurate (green circle), inaccurate (orange
                   square, error over threshold written beside it), unmeasured
                   (blue diamond), failed (red cross, labelled with the failure
                   mode and the kind of likely cause), refused (grey dot);
  stability.html   the charts (embedded), each map's note, its rows in words
                   (where the method fails and the guard's diagnoses) and a table
                   of every point.

Example:
  reports/stability_report.py out/stability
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

STYLE = {
    "accurate": dict(marker="o", color="#1a9850", label="accurate"),
    "inaccurate": dict(marker="s", color="#f46d43", label="inaccurate (error > threshold)"),
    "unmeasured": dict(marker="D", color="#4575b4", label="ran, error not measured"),
    "failed": dict(marker="X", color="#d73027", label="failed (guard's diagnosis)"),
    "refused": dict(marker=".", color="#999999", label="refused by the scene check"),
}
SHORT = {"density blow-up": "density", "leaflet blow-up": "leaflet", "wall penetration": "wall",
         "fluid crossing a leaflet": "crossing", "NaN": "NaN", "set-up": "set-up"}


def log_axis(values):
    v = [x for x in values if x > 0]
    return len(v) == len(values) and len(v) > 1 and max(v) / min(v) >= 10


def draw(m, path):
    pts = m["points"]
    has_y = bool(m.get("y"))
    fig, ax = plt.subplots(figsize=(7.5, 4.8 if has_y else 3.2))
    seen = set()
    for p in pts:
        s = STYLE.get(p["outcome"], STYLE["unmeasured"])
        y = p.get("y", 0.0)
        lab = s["label"] if p["outcome"] not in seen else None
        seen.add(p["outcome"])
        ax.scatter([p["x"]], [y], marker=s["marker"], color=s["color"], s=90, label=lab, zorder=3)
        if p["outcome"] == "failed":
            ax.annotate(f"{SHORT.get(p.get('mode', ''), p.get('mode', ''))}\n{p.get('cause', '')}", (p["x"], y),
                        textcoords="offset points", xytext=(0, 7), ha="center", fontsize=6.5, color="#a50026")
        elif p.get("error") is not None and p["outcome"] in ("inaccurate", "accurate"):
            ax.annotate(f"{p['error']:.2g}", (p["x"], y), textcoords="offset points", xytext=(0, -13),
                        ha="center", fontsize=6.5, color="#444")
    if log_axis(m["x"]["values"]):
        ax.set_xscale("log")
    ax.set_xlabel(m["x"]["label"])
    if has_y:
        if log_axis(m["y"]["values"]):
            ax.set_yscale("log")
        ax.set_ylabel(m["y"]["label"])
        ax.set_yticks(m["y"]["values"])
        ax.set_yticklabels([f"{v:g}" for v in m["y"]["values"]])
    else:
        ax.set_yticks([])
    ax.set_xticks(m["x"]["values"])
    ax.set_xticklabels([f"{v:g}" for v in m["x"]["values"]], rotation=30, fontsize=8)
    ax.minorticks_off()
    err = "exact-solution profile error" if m["accuracy"] == "exact" else "tip distance from the first-y run [L]"
    ax.set_title(f"{m['title']}\n(numbers: {err}; threshold {m['threshold']:g})", fontsize=9)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def outcomes_html(js):
    """What the outcomes mean, and how the points were run."""
    return ("<p>Particle points ran with numerics.beyond_limits = true, OpenFOAM points with a fixed time step. "
            "Outcomes: " + "; ".join(f"<b>{html.escape(k)}</b>: {html.escape(v)}" for k, v in js["outcomes"].items())
            + ".</p>")


def section(js, figdir):
    """HTML for every map; figures are written into figdir and embedded."""
    parts = []
    for m in js["maps"]:
        png = figdir / f"map_{m['name']}.png"
        draw(m, png)
        counts = ", ".join(f"{v} {k}" for k, v in sorted(m["counts"].items()))
        modes = ", ".join(f"{k} x {v}" for k, v in sorted(m["failure_modes"].items())) or "none"
        parts.append(f"<h3>{html.escape(m['title'])}</h3><p>{html.escape(m.get('note', ''))}</p>"
                     f"<p>Scene {html.escape(m['scene'])} with {html.escape(', '.join(m['set']))}. Points: "
                     f"{html.escape(counts)}. Failure modes (kind of cause): {html.escape(modes)}.</p>"
                     + embed(png, m['name']) +
                     "<ul>" + "".join(f"<li>{html.escape(r)}</li>" for r in m["rows"]) + "</ul>")
        rows = [[cell(p["x"]), cell(p.get("y")), cell(p["outcome"]), cell(p.get("error"), ".3g"),
                 cell(p.get("mode")), cell(p.get("cause")), cell(p.get("failed_at_s"), ".3g"),
                 cell(p["dt_over_limit"], ".3g"), cell(p["mach_design"], ".3g"), cell(p["chain_substeps"]),
                 cell(p["wall_time_s"], ".0f"), cell(p.get("detail", "")[:300])] for p in m["points"]]
        parts.append(table([m["x"]["key"], m["y"]["key"] if m.get("y") else "", "outcome", "error", "mode",
                            "cause", "failed at [s]", "dt / limit", "Mach", "chain sub-steps", "wall [s]",
                            "diagnosis"], rows))
    return "\n".join(parts)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("dir", type=pathlib.Path)
    a = ap.parse_args()
    js = json.loads((a.dir / "stability.json").read_text())
    out = a.dir / "report"
    out.mkdir(parents=True, exist_ok=True)
    body = "<h2>Stability maps</h2>" + outcomes_html(js) + section(js, out)
    write_page(out / "stability.html", "dmhs stability maps", body, cell_font="80%")
    print(f"stability_report: {out / 'stability.html'}")


if __name__ == "__main__":
    main()
