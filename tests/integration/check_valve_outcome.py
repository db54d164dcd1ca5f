#!/usr/bin/python3
"""The paper's outcome of a flexible-valve run, read from its leaflets.csv.

usage: check_valve_outcome.py RUN_DIR CRITERION [CRITERION ...]
       CRITERION: opens, closes, reversed, slides, or one of them prefixed not_

The series (run/leaflet_series.cpp) holds the tip positions, the opening (the
smallest gap between the two leaflets' surfaces) and the flow rate Q through the
valve section. The geometry is read from RUN_DIR/scene.resolved.toml. Every
criterion is a fraction of the channel width 2Z or of the leaflet length L, and
is evaluated over the cycles after the first (the start-up from rest):

  opens      the largest opening during forward flow (Q > 0) is at least 40 % of
             2Z (the leaflets pushed back towards their walls; the rest gap is 10 % of
             2Z with the coarse level's 2 mm plates, 18 % with 1 mm)
  closes     during every backflow phase (Q < 0) the opening falls below 5 % of
             2Z (the leaflets meet: the contact keeps them about a spacing apart)
  reversed   during backflow a tip gets more than L/2 upstream of its own root
             (x_tip < x_root - L/2): the leaflet points upstream, turned inside out
             (a tip that only passes the root line, the leaflet standing about
             upright, is not)
  slides     the tips pass each other across the axis (upper tip below the lower
             one) at some time after the first cycle: the symmetric state is lost

Paper (Ariane et al. 2017, Figs 5-6): intermediate opens, closes, is not reversed;
soft is reversed by the backflow; hard does not open fully and its tips slide past
each other. The test asserts the criteria it is given and prints every measure;
where the step followed the leaflets' gap (metrics.json dt_apart_s), a valve that
closes must have taken some steps at the film step.
"""
import csv
import json
import math
import sys
import tomllib


CRITERIA = ("opens", "closes", "reversed", "slides")


def main(run_dir, wanted):
    with open(f"{run_dir}/scene.resolved.toml", "rb") as f:
        scene = tomllib.load(f)
    valve = scene["valve"]
    Z = scene["geometry"]["half_width"]
    L = valve["leaflet_length"]
    period = 1.0 / scene["forcing"]["frequency"]
    R = valve["chamber_radius"]
    length = scene["geometry"]["length"]
    # The root of the free leaflet: its outer face leaves the wall at the junction.
    x_root = 0.5 * length - math.sqrt(R * R - Z * Z)
    with open(f"{run_dir}/leaflets.csv") as f:
        rows = [{k: float(v) for k, v in r.items()} for r in csv.DictReader(f)]
    t_end = rows[-1]["time_s"]
    cycles = t_end / period
    if cycles < 1.99:
        sys.exit(f"FAIL: the run covers {cycles:.2f} cycles; the outcome needs at least 2")
    late = [r for r in rows if r["time_s"] >= period]
    fwd = [r for r in late if r["flow_rate_m2_per_s"] > 0]
    back = [r for r in late if r["flow_rate_m2_per_s"] < 0]
    if not fwd or not back:
        sys.exit("FAIL: no forward or no backward flow after the first cycle")
    w = 2 * Z
    max_open = max(r["opening_m"] for r in fwd) / w
    # Smallest opening in each backflow phase (phases split at gaps in time).
    phases, cur = [], [back[0]]
    for a, b in zip(back, back[1:]):
        if b["time_s"] - a["time_s"] > 0.1 * period:
            phases.append(cur)
            cur = []
        cur.append(b)
    phases.append(cur)
    min_open_back = [min(r["opening_m"] for r in p) / w for p in phases]
    upstream = max(max(x_root - r["upper_tip_x_m"], x_root - r["lower_tip_x_m"]) for r in back) / L
    overlap = max(r["lower_tip_y_m"] - r["upper_tip_y_m"] for r in late) / w
    asym = max(abs(r["upper_tip_y_m"] + r["lower_tip_y_m"]) for r in late) / w
    opens = max_open >= 0.40
    closes = all(m <= 0.05 for m in min_open_back)
    reversed_ = upstream > 0.5
    slides = overlap > 0
    print(f"{run_dir}: {cycles:.2f} cycles; after the first: max opening in forward flow {max_open:.3f} x 2Z; "
          f"min opening per backflow phase {', '.join(f'{m:.3f}' for m in min_open_back)} x 2Z; "
          f"tip upstream of its root by at most {upstream:.3f} L; tips across each other by {overlap:.3f} x 2Z; "
          f"largest left/right asymmetry |y_up + y_low| {asym:.3f} x 2Z")
    seen = {"opens": opens, "closes": closes, "reversed": reversed_, "slides": slides}
    print("  " + ", ".join(f"{k} {v}" for k, v in seen.items()))
    failed = [w for w in wanted if seen[w.removeprefix("not_")] == w.startswith("not_")]
    # The step regime (numerics.leaflet_gap_step): a valve that closes has had its two
    # leaflets within the film gap, so some steps must have been taken at the film step.
    with open(f"{run_dir}/metrics.json") as f:
        metrics = json.load(f)
    if "dt_apart_s" in metrics:
        fraction = metrics["film_step_fraction"]
        print(f"  step: {metrics['dt_s']:.4g} s within the film gap {metrics['film_gap_m']:.4g} m "
              f"({fraction:.3f} of the steps), {metrics['dt_apart_s']:.4g} s apart")
        if closes and not fraction > 0:
            failed.append("film step (the valve closed without a step at the film step)")
    if failed:
        sys.exit(f"FAIL: not as expected: {', '.join(failed)}")
    print("PASS: " + ", ".join(wanted))


if __name__ == "__main__":
    args = sys.argv[1:]
    if len(args) < 2 or any(a.removeprefix("not_") not in CRITERIA for a in args[1:]):
        sys.exit(__doc__)
    main(args[0], args[1:])
