#!/usr/bin/python3
"""The validation report: one self-contained HTML page from a scripts/validate folder.

Reads RESULTS/summary.json (reports/check_thresholds.py), every RESULTS/<case>/metrics.json
(particle runs) and every RESULTS/<case>/comparison.json (dmhs compare), makes the
comparison figures (reports/comparison_figures.py) and writes OUT/index.html with the
figures embedded (base64 PNG) and copied beside it:
  * the threshold table (value, limit, pass/fail, where the limit comes from);
  * per comparison: |u| with vectors and shear stress from both methods side by side
    with a difference panel, velocity profiles at the stations, the error table per
    region and station (relative L2 and maximum errors), the interpolation error alone
    for both methods on exact fields, the coverage, the reference's uncertainty (GCI)
    and the run costs of both sides; for a valve also the wall shear stress next to
    the leaflet corners against the Stokes corner singularity (wall_shear_corner.py);
  * per particle run: status, simulated time, wall time, particle-steps per second;
  * with --similarity DIR (a `dmhs similarity` output folder): the N_R similarity
    verdict, its findings, the routes table and the distance-against-N_R figure,
    linking the study's own page (DIR/report/similarity.html);
  * with --stability DIR (a `dmhs stability` output folder): the stability maps of
    both methods, each chart with its outcomes, failure modes and rows in words
    (reports/stability_report.py), linking the maps' own page;
  * with --sweep DIR (a `dmhs sweep` output folder): speed against accuracy, error
    against wall time and cost for both methods with the Pareto front and observed
    orders (reports/sweep_report.py).

Example:
  reports/make_report.py --results out/validate --out out/validate/report
"""
import argparse
import html
import json
import os
import pathlib
import subprocess
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from html_parts import embed, table, write_page  # noqa: E402

HERE = pathlib.Path(__file__).resolve().parent


def fmt(v, spec=".4g"):
    if v is None:
        return "n/a"
    if isinstance(v, (int, float)):
        return format(v, spec)
    if isinstance(v, list) and all(isinstance(x, (int, float)) for x in v):
        return "(" + ", ".join(format(x, ".4g") for x in v) + ")"
    return html.escape(str(v))


def checks_section(summary):
    rows = []
    for c in summary["checks"]:
        limit = f"&le; {c['max']:g}" if c.get("max") is not None else f"&ge; {c['min']:g}"
        verdict = '<b class="pass">pass</b>' if c["passed"] else f'<b class="fail">FAIL</b> {fmt(c.get("error", ""))}'
        gci = fmt(c["reference_gci"]["text"]) if c.get("reference_gci") else ""
        rows.append([fmt(c["name"]), fmt(c["case"]), fmt(c.get("value")), limit, verdict, gci, fmt(c.get("source"))])
    n, failed = len(summary["checks"]), summary["failed"]
    head = f"<p>{n - failed} of {n} checks passed (level <code>{html.escape(summary['level'])}</code>). " \
        "Reference GCI: the mesh study's relative uncertainty of the quantity a check measures, where it " \
        "names one.</p>"
    return head + table(["check", "case", "value", "limit", "result", "reference GCI", "source of the limit"], rows)


def corner_section(comp_dir, fig_dir):
    """The wall shear stress next to the leaflet corners (reports/wall_shear_corner.py):
    the Stokes-wedge exponent, the mesh's fitted one, and particles against mesh by
    distance from the corner."""
    if not (comp_dir / "wall_shear.vtp").exists():
        return ""
    cj, png = fig_dir / "wall_shear_corner.json", fig_dir / "wall_shear_corner.png"
    run = subprocess.run([sys.executable, str(HERE / "wall_shear_corner.py"), str(comp_dir), "--json", str(cj),
                          "--figure", str(png)], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    if run.returncode != 0 or not cj.exists():
        return ("<h3>Wall shear stress next to the leaflet corner</h3><p>Not analysed: " +
                html.escape(run.stderr.strip().splitlines()[-1] if run.stderr.strip() else "no output") + "</p>")
    c = json.loads(cj.read_text())
    rows = []
    for side, r in c["sides"].items():
        if not r:
            continue
        for b in r["bands"]:
            rows.append([side, f"{1e3 * b['s_m'][0]:.2f} - {1e3 * b['s_m'][1]:.2f}", fmt(b["faces"], "d"),
                         fmt(b["mesh_pa"]), fmt(b.get("particle_mls_rel_difference")),
                         fmt(b.get("particle_traction_rel_difference"))])
        far = r.get("beyond_one_spacing")
        if far:
            rows.append([side, f"{1e3 * far['s_m'][0]:.3f} - {1e3 * far['s_m'][1]:.2f} (one particle spacing on; "
                         "relative L2 per face)", fmt(far["faces"], "d"), "",
                         fmt(far.get("particle_mls_rel_l2")), fmt(far.get("particle_traction_rel_l2"))])
    fits = "; ".join(f"{side}: corner at {fmt(r['corner_m'])} m, fluid angle {r['fluid_angle_deg']:.0f} deg, "
                     f"Stokes exponent {fmt((r.get('theory') or {}).get('shear_exponent'))}, mesh fit "
                     f"{fmt((r.get('mesh_fit') or {}).get('exponent'))}" for side, r in c["sides"].items() if r)
    return ("<h3>Wall shear stress next to the leaflet corner</h3><p>At a square corner of a leaflet the "
            "wall shear stress of Stokes flow grows like s^(mu - 1) with the distance s from the corner "
            "(mu from sin(2 alpha mu) = -mu sin(2 alpha), fluid angle 2 alpha; Dean &amp; Montagnon 1949, "
            "Moffatt 1964): the per-face peak grows without bound under refinement and a peak averaged over a "
            "length that contains the corner converges only like h^mu, on both sides. Along the face that "
            f"carries the mesh's peak: {fits}. Relative differences of the particles' values (per face, "
            "not averaged) from the mesh's in bands of s:</p>" +
            table(["side", "s [mm]", "faces", "mesh [Pa]", "MLS field rel. diff.", "traction rel. diff."], rows) +
            (embed(png, "wall shear stress against the distance from the corner") if png.exists() else ""))


def comparison_section(case, comp_dir, out_dir, checks):
    j = json.loads((comp_dir / "comparison.json").read_text())
    fig_dir = out_dir / case
    fig_dir.mkdir(parents=True, exist_ok=True)
    subprocess.run([sys.executable, str(HERE / "comparison_figures.py"), str(comp_dir), "--out", str(fig_dir)],
                   check=True, stdout=subprocess.DEVNULL)
    ph = j.get("phase") or {}
    when = {"time": f"at t = {j.get('time_s')} s", "window": f"averaged over {j.get('window_s')} s",
            "phase": f"phase {ph.get('phase')} of cycles of {ph.get('period_s')} s over {j.get('window_s')} s",
            "steady": "time averages (statistically steady)"}[j["mode"]]
    mi, ip = j["mesh_info"], j["interpolation"]
    parts = [f"<h2>{html.escape(case)}</h2>",
             f"<p>Particles <code>{html.escape(j['particles'])}</code> against the mesh "
             f"<code>{html.escape(j['mesh'])}</code> ({mi['cells']} cells, level {mi['level']}, "
             f"{html.escape(str(mi['boundary']))} boundary), {when}; particle samples at "
             f"{fmt(j['particle_sample_times_s'])} s, mesh samples at {fmt(j['mesh_sample_times_s'])} s. "
             f"Interpolation {ip['method']} (support {ip['support_m']:.3g} m, particle spacing "
             f"{ip['particle_spacing_m']:.3g} m); coverage {100 * j['coverage']['fraction']:.1f} % of the cells "
             f"({j['coverage']['cells'] - j['coverage']['cells_covered']} flagged, not filled).</p>"]
    mine = [c for c in checks if c["case"] == case]
    if mine:
        parts.append("<h3>Thresholds</h3>" + table(
            ["check", "value", "limit", "result"],
            [[fmt(c["name"]), fmt(c.get("value")),
              f"&le; {c['max']:g}" if c.get("max") is not None else f"&ge; {c['min']:g}",
              '<b class="pass">pass</b>' if c["passed"] else '<b class="fail">FAIL</b>'] for c in mine]))
    for png, alt in [("velocity.png", "velocity magnitude and vectors"), ("shear_stress.png", "shear stress"),
                     ("profiles.png", "velocity profiles at the stations"),
                     ("wall_shear.png", "wall shear stress along the upper leaflet and wall")]:
        if (fig_dir / png).exists():
            parts.append(f"<h3>{alt}</h3>" + embed(fig_dir / png, alt))
    rows = []
    for region, e in j["errors"].items():
        rows.append([fmt(region), fmt(e["velocity_magnitude"]["rel_l2"]), fmt(e["velocity_magnitude"]["rel_max"]),
                     fmt(e["u"]["rel_l2"]), fmt(e["v"]["rel_l2"]), fmt(e["shear_stress"]["rel_l2"]),
                     fmt(e["shear_stress"]["rel_max"]), fmt(e["pressure_less_mean"].get("rel_l2")),
                     fmt(e["velocity_magnitude"]["points"], "d")])
    parts.append("<h3>Errors of the particle fields against the mesh (relative)</h3>" + table(
        ["region", "|u| L2", "|u| max", "u L2", "v L2", "tau L2", "tau max", "p - mean L2", "cells"], rows))
    ws = j.get("wall_shear_stress") or {}
    rows = []
    for patch, w in ws.items():
        if "errors" not in w:
            continue
        l2 = {"raw": (w.get("errors") or {}).get("rel_l2"), "traction": (w.get("traction_errors") or {}).get("rel_l2")}
        for side in ("upper", "lower"):
            for kind in ("raw", "filtered", "traction"):
                q = w[side].get(kind)
                if q is None:
                    continue
                pp, mp = q.get("particle_peak") or {}, q.get("mesh_peak") or {}
                rows.append([fmt(patch), side, kind, fmt(pp.get("value_pa")), fmt(pp.get("at_m")),
                             fmt(mp.get("value_pa")), fmt(mp.get("at_m")), fmt(q.get("peak_rel_difference")),
                             fmt(q.get("peak_distance_m")), fmt(l2.get(kind))])
    if rows:
        width = next((w.get("filter_width_m") for w in ws.values() if "filter_width_m" in w), None)
        parts.append("<h3>Wall shear stress on the walls and leaflets</h3><p>Mesh: |wallShearStress| of each "
                     "boundary face. Particles, 'raw' and 'filtered': their shear stress mu sqrt(2 S:S) "
                     "extrapolated to each face by first-order MLS from the fluid on the face's side; "
                     "'traction': the walls' viscous force on the fluid (the solver's own pair operator) summed "
                     "onto the nearest faces, i.e. the momentum the fluid gives the wall, with no kernel "
                     "smoothing of the stress. Raw peaks sit on corners where the wall shear stress is singular "
                     f"(resolution-dependent); 'filtered' and 'traction' average over {fmt(width)} m along the "
                     "boundary and are compared with the mesh's average over the same length.</p>" +
                     table(["patch", "side", "peak", "particle peak [Pa]", "at [m]", "mesh peak [Pa]", "at [m]",
                            "peak rel. diff.", "peak distance [m]", "rel L2 along patch"], rows))
    corner = corner_section(comp_dir, fig_dir)
    if corner:
        parts.append(corner)
    vc = j.get("vortex_centres") or {}
    rows = [[cap, fmt(c["particles_m"]), fmt(c["particles_swirl_m_per_s"]), fmt(c["mesh_m"]),
             fmt(c["mesh_swirl_m_per_s"]), fmt(c["distance_m"])] for cap, c in vc.items() if c]
    if rows:
        parts.append("<h3>Vortex centres in the chamber caps</h3><p>The strongest rotation centre of each cap "
                     "(every quadrant of a ring of one to two leaflet thicknesses turning the same way about a "
                     "slow centre; swirl = smallest quadrant-mean tangential velocity, + counter-clockwise).</p>" +
                     table(["cap", "particles [m]", "swirl [m/s]", "mesh [m]", "swirl [m/s]", "distance [m]"], rows))
    rows = []
    for field, by_method in j["interpolation_error"].items():
        for method, e in by_method.items():
            rows.append([fmt(field), fmt(method), fmt(e["rel_l2"]), fmt(e["rel_max"]), fmt(e["points"], "d")])
    parts.append("<h3>Interpolation error alone</h3><p>Exact fields sampled at the particle positions and "
                 "interpolated onto the same cells: the part of the errors above that the interpolation "
                 "contributes.</p>" + table(["exact field", "method", "rel L2", "rel max", "cells"], rows))
    ru = j.get("reference_uncertainty")
    if ru:
        rows = []
        if "velocity_stations" in ru:
            vs = ru["velocity_stations"]
            rows.append(["|U| at the velocity stations", f"median {fmt(vs['median_gci_fine'])}, "
                         f"max {fmt(vs['max_gci_fine'])} ({vs['points']} points)", ""])
        for name, q in ru.get("scalars", {}).items():
            rows.append([fmt(name), fmt(q["gci_fine"]), "reliable" if q.get("reliable") else "not asymptotic"])
        parts.append(f"<h3>Uncertainty of the mesh reference (GCI, fine level; {fmt(ru.get('kind'))}, levels "
                     f"{fmt(ru.get('levels'))})</h3>" + table(["quantity", "GCI (relative)", "note"], rows))
    c = j["costs"]
    parts.append("<h3>Run costs</h3>" + table(
        ["side", "wall time [s]", "steps", "size"],
        [["particles", fmt(c.get("particle_wall_s")), fmt(c.get("particle_steps")),
          fmt((c.get("particles") or {}).get("total")) + " particles"],
         ["mesh (OpenFOAM)", fmt(c.get("mesh_solver_wall_s")), fmt(c.get("mesh_time_steps")),
          f"{mi['cells']} cells"]]))
    return "\n".join(parts)


def overview_section(comparisons):
    """One row per comparison: the numbers a reader compares across resolutions and set-ups."""
    rows = []
    for case, j in comparisons:
        e = j["errors"]
        lf = ((j.get("wall_shear_stress") or {}).get("leaflets") or {})
        # the traction route where the snapshots carry the wall forces, else the filtered MLS field
        kind = "traction" if "traction" in lf.get("upper", {}) else "filtered"
        peaks = [lf.get(s, {}).get(kind, {}).get("peak_rel_difference") for s in ("upper", "lower")]
        dist = [lf.get(s, {}).get(kind, {}).get("peak_distance_m") for s in ("upper", "lower")]
        pk = [p for p in peaks if p is not None]
        dk = [d for d in dist if d is not None]
        rows.append([fmt(case), fmt(j["mode"]), fmt(j["mesh_info"]["boundary"]), fmt(j["mesh_info"]["level"]),
                     fmt(j["interpolation"]["particle_spacing_m"], ".3g"), fmt(j["interpolation"]["method"]),
                     fmt(e["fluid"]["velocity_magnitude"]["rel_l2"]),
                     fmt((e.get("channel") or e["fluid"])["velocity_magnitude"]["rel_l2"]),
                     fmt(e["fluid"]["shear_stress"]["rel_l2"]),
                     fmt(max(pk, key=abs) if pk else None), fmt(max(dk) if dk else None), kind,
                     fmt(j["coverage"]["fraction"])])
    return "<h2>All comparisons</h2><p>Relative errors of the particle fields against the mesh; leaflet wall " \
        "shear stress peak averaged over one leaflet thickness (worse side; route: 'traction' = the walls' " \
        "viscous force on the fluid summed along the boundary, 'filtered' = the MLS-extrapolated shear " \
        "stress field).</p>" + table(
            ["comparison", "mode", "mesh boundary", "mesh level", "particle dx [m]", "interpolation",
             "|u| L2 fluid", "|u| L2 channel", "tau L2 fluid", "leaflet WSS peak diff.", "peak distance [m]",
             "WSS route", "coverage"], rows)


def runs_section(results):
    rows = []
    for d in sorted(p for p in results.iterdir() if (p / "metrics.json").exists()):
        m = json.loads((d / "metrics.json").read_text())
        note = (d / "REUSED.txt").read_text().strip() if (d / "REUSED.txt").exists() else ""
        rows.append([fmt(d.name), fmt(m.get("status")), fmt(m.get("simulated_time_s")), fmt(m.get("wall_time_s")),
                     fmt((m.get("particles") or {}).get("total")), fmt(m.get("particle_steps_per_second"), ".3g"),
                     fmt(m.get("threads")), fmt(note)])
    return "<h2>Particle runs</h2>" + table(
        ["case", "status", "simulated [s]", "wall [s]", "particles", "particle-steps/s", "threads", "note"], rows)


def similarity_section(study, out_dir):
    js = json.loads((study / "similarity.json").read_text())
    parts = [f"<h2>N_R similarity study (level {html.escape(js['level'])})</h2>",
             f"<p>Verdict: <b>{html.escape(js['verdict'])}</b>.</p><ul>" +
             "".join(f"<li>{html.escape(f)}</li>" for f in js["findings"]) + "</ul>"]
    rows = [[fmt(r["route"]), fmt(r["name"]), fmt(r["against"]), fmt(r["tip_rms_over_L"], ".3f"),
             fmt(r["relative_to_motion"], ".2f"),
             fmt(f"{r['nearest_other']} (N_R x {r['nearest_other_n_r_ratio']:.3g})"),
             fmt(r["nearest_other_tip_rms_over_L"], ".3f"), "collapses" if r["collapses"] else "breaks"]
            for r in js.get("routes", [])]
    if rows:
        parts.append(table(["route", "run", "group base", "tip distance to base [L]", "/ larger motion",
                            "nearest run of clearly different N_R", "its distance [L]", "outcome"], rows))
    fig = study / "report" / "distance_vs_nr.png"
    if fig.exists():
        parts.append(embed(fig, "tip distance against N_R ratio"))
    page = study / "report" / "similarity.html"
    if page.exists():
        parts.append(f'<p>Collapse plots and the distance matrix: <a href="{html.escape(os.path.relpath(page, out_dir))}">'
                     f"{html.escape(str(page))}</a></p>")
    return "\n".join(parts)


def stability_section(maps_dir, out_dir):
    import stability_report
    js = json.loads((maps_dir / "stability.json").read_text())
    figs = out_dir / "stability"
    figs.mkdir(parents=True, exist_ok=True)
    parts = ["<h2>Stability maps: where each method fails</h2>", stability_report.outcomes_html(js),
             stability_report.section(js, figs)]
    page = maps_dir / "report" / "stability.html"
    if page.exists():
        parts.append(f'<p>The maps\' own page: <a href="{html.escape(os.path.relpath(page, out_dir))}">'
                     f"{html.escape(str(page))}</a></p>")
    return "\n".join(parts)


def sweep_section(sweep_dir, out_dir):
    import sweep_report
    js = json.loads((sweep_dir / "sweep.json").read_text())
    figs = out_dir / "sweep"
    figs.mkdir(parents=True, exist_ok=True)
    return "<h2>Speed against accuracy: both methods</h2>" + sweep_report.section(js, figs)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--results", required=True, type=pathlib.Path)
    ap.add_argument("--out", type=pathlib.Path, default=None)
    ap.add_argument("--similarity", type=pathlib.Path, default=None,
                    help="a `dmhs similarity` output folder to add as a section")
    ap.add_argument("--stability", type=pathlib.Path, default=None,
                    help="a `dmhs stability` output folder to add as a section")
    ap.add_argument("--sweep", type=pathlib.Path, default=None, help="a `dmhs sweep` output folder to add as a section")
    a = ap.parse_args()
    if a.sweep and not (a.sweep / "sweep.json").exists():
        sys.exit(f"make_report: {a.sweep / 'sweep.json'} not found (run `dmhs sweep` first)")
    if a.stability and not (a.stability / "stability.json").exists():
        sys.exit(f"make_report: {a.stability / 'stability.json'} not found (run `dmhs stability` first)")
    if a.similarity and not (a.similarity / "similarity.json").exists():
        sys.exit(f"make_report: {a.similarity / 'similarity.json'} not found (run `dmhs similarity` first)")
    out = a.out or a.results / "report"
    summary_file = a.results / "summary.json"
    if not summary_file.exists():
        sys.exit(f"make_report: {summary_file} not found (run reports/check_thresholds.py first)")
    summary = json.loads(summary_file.read_text())
    out.mkdir(parents=True, exist_ok=True)
    body = ["<h1>dmhs validation report</h1>", checks_section(summary)]
    comps = sorted(p for p in a.results.iterdir() if (p / "comparison.json").exists())
    if len(comps) > 1:
        body.append(overview_section([(d.name, json.loads((d / "comparison.json").read_text())) for d in comps]))
    for d in comps:
        body.append(comparison_section(d.name, d, out, summary["checks"]))
    body.append(runs_section(a.results))
    if a.similarity:
        body.append(similarity_section(a.similarity, out))
    if a.sweep:
        body.append(sweep_section(a.sweep, out))
    if a.stability:
        body.append(stability_section(a.stability, out))
    write_page(out / "index.html", "dmhs validation report", "\n".join(body),
               extra_css=" .pass{color:#070} .fail{color:#b00}")
    print(f"make_report: {out / 'index.html'}")


if __name__ == "__main__":
    main()
