#!/usr/bin/python3
"""Report section of a `dmhs similarity` study: collapse plots and the distance table.

Reads DIR/similarity.json and DIR/motion.csv (written by `dmhs similarity`) and
writes DIR/report/:
  collapse_tip.png      normalised tip displacement (y and x over L, upper and
                        mirrored lower tip) against t/T, one row per N_R group,
                        coloured by route;
  collapse_opening.png  opening over 2Z against t/T, one panel per group;
  distance.png          the tip-distance matrix (RMS over the analysed cycles, in L);
  distance_vs_nr.png    every pair's tip distance against its N_R ratio (log): if
                        the law holds, pairs at ratio 1 are close and distance
                        grows with the ratio; pairs with a thickness or a fluid
                        route are coloured;
  similarity.html       the figures (embedded), the members' groups, the distance
                        table, the within/between statistics and the verdict.

Example:
  reports/similarity_report.py out/similarity
"""
import argparse
import base64
import csv
import html
import json
import pathlib
import sys
from collections import defaultdict

import numpy as np
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_motion(path):
    runs = defaultdict(lambda: defaultdict(list))
    meta = {}
    with open(path) as f:
        for row in csv.DictReader(f):
            name = row["name"]
            meta[name] = (row["group"], row["route"])
            for k, v in row.items():
                if k not in ("name", "group", "route"):
                    runs[name][k].append(float(v))
    return {n: {k: np.array(v) for k, v in cols.items()} for n, cols in runs.items()}, meta


def embed(png):
    return "data:image/png;base64," + base64.b64encode(png.read_bytes()).decode()


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("dir", type=pathlib.Path)
    a = ap.parse_args()
    js = json.loads((a.dir / "similarity.json").read_text())
    motion, meta = read_motion(a.dir / "motion.csv")
    out = a.dir / "report"
    out.mkdir(parents=True, exist_ok=True)
    groups = []
    for m in js["members"]:
        if m["group"] not in groups:
            groups.append(m["group"])
    routes = sorted({r for _, r in meta.values()} | {m["route"] for m in js["members"]})
    colour = {r: plt.cm.tab10(i % 10) for i, r in enumerate(routes)}
    nr = {m["name"]: m["n_r"] for m in js["members"]}

    if motion:
        fig, axes = plt.subplots(len(groups), 2, figsize=(11, 2.8 * len(groups)), squeeze=False, sharex=True)
        for gi, g in enumerate(groups):
            for name, (grp, route) in meta.items():
                if grp != g:
                    continue
                q = motion[name]
                for ax, key in ((axes[gi][0], "dy"), (axes[gi][1], "dx")):
                    ax.plot(q["tau"], q[f"upper_{key}_over_L"], color=colour[route], label=f"{name} ({route})")
                    ax.plot(q["tau"], q[f"lower_{key}_over_L"], color=colour[route], ls="--", lw=0.8)
            axes[gi][0].set_ylabel(f"{g}\ntip dy / L")
            axes[gi][1].set_ylabel("tip dx / L")
            axes[gi][0].legend(fontsize=7, loc="best")
            axes[gi][0].set_title(f"{g}: N_R = " + ", ".join(f"{nr[n]:.3g}" for n, (gg, _) in meta.items() if gg == g),
                                  fontsize=8)
        for ax in axes[-1]:
            ax.set_xlabel("t / T after the start-up")
        fig.suptitle("Tip displacement from rest over L (solid: upper tip, dashed: lower tip mirrored)")
        fig.tight_layout()
        fig.savefig(out / "collapse_tip.png", dpi=110)
        plt.close(fig)

        fig, axes = plt.subplots(1, len(groups), figsize=(4 * len(groups), 3.2), squeeze=False, sharey=True)
        for gi, g in enumerate(groups):
            ax = axes[0][gi]
            for name, (grp, route) in meta.items():
                if grp == g:
                    ax.plot(motion[name]["tau"], motion[name]["opening_over_2Z"], color=colour[route],
                            label=f"{name} ({route})")
            ax.set_title(g)
            ax.set_xlabel("t / T after the start-up")
            ax.legend(fontsize=7)
        axes[0][0].set_ylabel("opening / 2Z")
        fig.tight_layout()
        fig.savefig(out / "collapse_opening.png", dpi=110)
        plt.close(fig)

    names = js["distance"]["names"]
    if names:
        d = np.array(js["distance"]["tip_rms_over_L"])
        fig, ax = plt.subplots(figsize=(1.0 + 0.6 * len(names), 0.6 + 0.6 * len(names)))
        im = ax.imshow(d, cmap="viridis")
        ax.set_xticks(range(len(names)), names, rotation=70, fontsize=7)
        ax.set_yticks(range(len(names)), names, fontsize=7)
        for i in range(len(names)):
            for j in range(len(names)):
                ax.text(j, i, f"{d[i, j]:.3f}", ha="center", va="center", fontsize=6, color="w")
        fig.colorbar(im, ax=ax, label="RMS tip distance / L")
        fig.tight_layout()
        fig.savefig(out / "distance.png", dpi=110)
        plt.close(fig)

    if names:
        d = np.array(js["distance"]["tip_rms_over_L"])
        nr = {m["name"]: m["n_r"] for m in js["members"]}
        route = {m["name"]: m["route"] for m in js["members"]}
        fig, ax = plt.subplots(figsize=(6.4, 4.2))
        marks = {}
        for i in range(len(names)):
            for j in range(i + 1, len(names)):
                a, b = names[i], names[j]
                ratio = max(nr[a], nr[b]) / min(nr[a], nr[b])
                kinds = {route[a], route[b]}
                label = ("a thickness route" if "thickness" in kinds else
                         "a fluid route" if "fluid" in kinds else "other routes")
                if label not in marks:
                    marks[label] = {"a thickness route": "tab:red", "a fluid route": "tab:blue"}.get(label, "tab:gray")
                ax.scatter(ratio, d[i, j], color=marks[label], s=18, label=label, alpha=0.8)
        handles, labels = ax.get_legend_handles_labels()
        uniq = dict(zip(labels, handles))
        ax.legend(uniq.values(), uniq.keys(), fontsize=7, title="pair includes", title_fontsize=7, loc="upper left")
        ax.set_xscale("symlog", linthresh=1.0)
        ax.set_xlim(left=0.9)
        ax.set_xlabel("N_R ratio of the pair (larger / smaller)")
        ax.set_ylabel("RMS tip distance / L")
        ax.set_title("Distance against N_R ratio", fontsize=9)
        ax.grid(alpha=0.3)
        fig.tight_layout()
        fig.savefig(out / "distance_vs_nr.png", dpi=110)
        plt.close(fig)

    route_rows = "".join(
        f"<tr><td>{html.escape(r['route'])}</td><td>{html.escape(r['name'])}</td><td>{html.escape(r['against'])}</td>"
        f"<td>{r['tip_rms_over_L']:.3f} / {r['opening_rms_over_2Z']:.3f}</td>"
        f"<td>{r['tip_amplitude_over_L']:.3f} / {r['base_tip_amplitude_over_L']:.3f}</td><td>{r['relative_to_motion']:.2f}</td>"
        f"<td>{html.escape(r['nearest_other'])} (N_R x {r['nearest_other_n_r_ratio']:.3g})</td>"
        f"<td>{r['nearest_other_tip_rms_over_L']:.3f}</td><td>{'collapses' if r['collapses'] else 'breaks'}</td></tr>"
        for r in js.get("routes", []))
    route_table = (
        "<table><tr><th>route</th><th>run</th><th>group base</th><th>distance to base (tip L / opening 2Z)</th>"
        "<th>tip motion, run / base [L]</th><th>distance / larger motion</th>"
        "<th>nearest run of clearly different N_R</th><th>its tip distance [L]</th><th>outcome</th></tr>"
        f"{route_rows}</table>") if route_rows else "<p>No route compared.</p>"

    rows = "".join(
        f"<tr><td>{html.escape(m['name'])}</td><td>{html.escape(m['group'])}</td><td>{html.escape(m['route'])}</td>"
        f"<td>{m['reynolds']:.4g}</td><td>{m['n_f']:.4g}</td><td>{m['n_r']:.4g}</td><td>{m['lambda']:.3g}</td>"
        f"<td>{m['womersley']:.3g}</td><td>{m['wall_time_s']:.0f}</td><td>{html.escape(m['status'][:120])}</td></tr>"
        for m in js["members"])
    dist = ""
    if names:
        d = np.array(js["distance"]["tip_rms_over_L"])
        o = np.array(js["distance"]["opening_rms_over_2Z"])
        head = "".join(f"<th>{html.escape(n)}</th>" for n in names)
        body = "".join(
            "<tr><th>" + html.escape(n) + "</th>" +
            "".join(f"<td>{d[i, j]:.3f} / {o[i, j]:.3f}</td>" for j in range(len(names))) + "</tr>"
            for i, n in enumerate(names))
        dist = f"<table><tr><th></th>{head}</tr>{body}</table>"
    figs = "".join(f'<p><img src="{embed(out / f)}" alt="{f}"></p>'
                   for f in ("collapse_tip.png", "collapse_opening.png", "distance.png", "distance_vs_nr.png") if (out / f).exists())
    findings = "".join(f"<li>{html.escape(f)}</li>" for f in js["findings"])
    stats = html.escape(json.dumps({"within_groups": js["within_groups"], "between_groups": js["between_groups"]},
                                   indent=1))
    page = f"""<!DOCTYPE html><html><head><meta charset="utf-8"><title>N_R similarity</title>
<style>body{{font-family:sans-serif;max-width:1200px;margin:auto}} td,th{{border:1px solid #ccc;padding:2px 5px;font-size:12px}}
table{{border-collapse:collapse}} img{{max-width:100%}}</style></head><body>
<h1>N_R similarity study</h1>
<p>Level <b>{html.escape(js['level'])}</b> ({html.escape(', '.join(js['level_set']))}); {js['startup_cycles']:g} start-up
cycle(s) left out, {js['cycles']:g} cycle(s) compared. Time over the forcing period T, tip displacement from rest over
the leaflet length L, opening over the channel width 2Z. Distances are RMS over the compared cycles (both tips).</p>
<h2>Verdict: {html.escape(js['verdict'])}</h2><ul>{findings}</ul>
<h2>Routes</h2><p>Each run against its N_R group's base run and against the nearest run whose N_R differs by a factor
3 or more: a route collapses when its run is closer to its own base than to that run, and less than half the larger
of the two motions (RMS tip displacement from rest) away from its base.</p>{route_table}
<h2>Runs</h2><table><tr><th>run</th><th>group</th><th>route</th><th>Re</th><th>N_f</th><th>N_R</th><th>Lambda</th>
<th>Womersley</th><th>wall time [s]</th><th>status</th></tr>{rows}</table>
<h2>Figures</h2>{figs}
<h2>Distances (tip [L] / opening [2Z])</h2>{dist}
<h2>Within and between groups</h2><pre>{stats}</pre>
</body></html>"""
    (out / "similarity.html").write_text(page)
    print(f"similarity_report: wrote {out / 'similarity.html'}")


if __name__ == "__main__":
    sys.exit(main())
