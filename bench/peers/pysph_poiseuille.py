#!/usr/bin/python3
"""Side-by-side peer run: PySPH's Poiseuille example (Debian python3-pysph, TVF
scheme) against dmhs on the same channel, resolution and end time.

Prints, for each code: particles, steps, wall time, particle-steps per second
(total and per thread) and the relative L2 error of u(y) against the steady
exact profile at the end, then the throughput ratio.

  bench/peers/pysph_poiseuille.py [--threads N] [--tf T] [--dmhs build/dmhs/dmhs]
"""
import argparse
import json
import os
import pathlib
import re
import subprocess
import sys
import tempfile
import time

import numpy as np

HERE = pathlib.Path(__file__).resolve().parent
D, NU, RE = 0.5, 0.01, 0.0125
VMAX = NU * RE / (2 * D)
FX = VMAX * 2 * NU / D**2


def exact(y):  # PySPH coordinates: walls at y = 0 and y = 1
    return 0.5 * FX / NU * y * (2 * D - y)


def run_pysph(tf, threads, work):
    env = dict(os.environ, OMP_NUM_THREADS=str(threads))
    cmd = [sys.executable, "-m", "pysph.examples.poiseuille", "--tf", str(tf), "--pfreq", "100000000",
           "-d", str(work / "pysph"), "--openmp"]
    t0 = time.time()
    out = subprocess.run(cmd, env=env, capture_output=True, text=True, check=True).stdout
    wall_total = time.time() - t0
    run = float(re.search(r"Run took: ([0-9.]+) secs", out).group(1))
    dt = float(re.search(r"dt = ([0-9.eE+-]+)", out).group(1))
    m = re.search(r"nfluid = (\d+), nchannel=(\d+)", out)
    total = int(m.group(1)) + int(m.group(2))  # real particles (the log's Total adds periodic ghosts)
    from pysph.solver.utils import get_files, load
    data = load(get_files(str(work / "pysph"))[-1])
    fluid = data["arrays"]["fluid"]
    ue = exact(fluid.y)
    err = float(np.sqrt(np.sum((fluid.u - ue) ** 2) / np.sum(ue**2)))
    steps = round(tf / dt)
    return dict(code="PySPH TVF", particles=total, steps=steps, wall_s=run, wall_with_setup_s=wall_total,
                particle_steps_per_s=total * steps / run, rel_l2=err, t=float(data["solver_data"]["t"]))


def run_dmhs(dmhs, tf, threads, work):
    out = work / "dmhs"
    subprocess.run([dmhs, "run", str(HERE / "pysph_poiseuille.toml"), "--out", str(out), "--overwrite", "--quiet",
                    "--threads", str(threads), "--set", f"run.end_time={tf}", "--set", f"reference.times=[{tf}]"],
                   check=True)
    m = json.loads((out / "metrics.json").read_text())
    return dict(code="dmhs", particles=m["particles"]["total"], steps=m["steps"], wall_s=m["wall_time_s"],
                particle_steps_per_s=m["particle_steps_per_second"],
                rel_l2=m["reference"]["profiles"][-1]["rel_l2"], t=m["simulated_time_s"])


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--tf", type=float, default=100.0, help="end time (100 = one viscous time D^2/nu)")
    ap.add_argument("--dmhs", default=str(HERE.parents[1] / "build" / "dmhs" / "dmhs"))
    ap.add_argument("--json", type=pathlib.Path)
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        work = pathlib.Path(tmp)
        rows = [run_pysph(args.tf, args.threads, work), run_dmhs(args.dmhs, args.tf, args.threads, work)]
    print(f"Poiseuille channel, Re = {RE}, dx = 1/60, t_end = {args.tf}, {args.threads} thread(s)")
    print(f"{'code':10s} {'particles':>9s} {'steps':>8s} {'wall [s]':>9s} {'p-steps/s':>11s} "
          f"{'per thread':>11s} {'rel L2':>9s}")
    for r in rows:
        print(f"{r['code']:10s} {r['particles']:9d} {r['steps']:8d} {r['wall_s']:9.2f} "
              f"{r['particle_steps_per_s']:11.3e} {r['particle_steps_per_s'] / args.threads:11.3e} {r['rel_l2']:9.2e}")
    ratio = rows[1]["particle_steps_per_s"] / rows[0]["particle_steps_per_s"]
    print(f"throughput ratio dmhs / PySPH = {ratio:.1f}  (target >= 10 at equal or better error)")
    print(f"error: dmhs {rows[1]['rel_l2']:.2e} vs PySPH {rows[0]['rel_l2']:.2e}")
    if args.json:
        args.json.write_text(json.dumps({"threads": args.threads, "rows": rows, "ratio": ratio}, indent=2))


if __name__ == "__main__":
    main()
