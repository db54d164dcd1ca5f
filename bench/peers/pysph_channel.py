#!/usr/bin/python3
"""Side-by-side peer run on issue 8's benchmark channel: PySPH (Debian python3-pysph,
transport-velocity formulation, TVFScheme) and dmhs on the same scene file
(bench/channel_steady_error.toml: 40 Z periodic, 50 across, blood, u_max 0.01 m/s,
c0 = 10 u_max), the same developed start and end time, one after the other in this
one run with the same thread count; PySPH with dmhs's kernel and with its own.

PySPH set-up (the scene's numbers, nothing tuned): fluid on a dx lattice, as many
layers of wall particles each side as the support has spacings, rounded up (TVF's
solid walls, "channel"), periodic in x; the kernel either dmhs's (WendlandQuintic =
Wendland C2, support 2h, h = 1.3 dx) or PySPH's own default for the scheme
(QuinticSpline, h = dx, support 3 dx: measured far more accurate in PySPH, 0.19 %
against 1.1 % after 5 s in the 4 Z box); rho0 and nu of the scene; body
force g of the scene; c0 of the scene; background pressure pb = p0 = rho0 c0^2 (the
TVF paper's choice, as PySPH's own Poiseuille example); the time step of that
example's rules, dt = min(0.25 h / (c0 + u_max), 0.125 h^2 / nu, 0.25 sqrt(h / g));
PECIntegrator (two force evaluations per step); initial u = the exact profile.

Prints for each code: particles, steps, wall time, simulated s per wall s,
particle-steps per second and the relative L2 error of u(y) over all fluid particles
against u(y) = g (Z^2 - y^2) / (2 nu) at the end, then the ratios.

  bench/peers/pysph_channel.py [--threads N] [--tf T] [--pysph-kernels wendland quintic] [--scene F]
                               [--length L] [--dmhs build/dmhs/dmhs] [--json OUT]
"""
import argparse
import json
import math
import os
import pathlib
import subprocess
import sys
import tempfile
import time
import tomllib

import numpy as np

HERE = pathlib.Path(__file__).resolve().parent
SUPPORT_DX = 2.6  # kernel support in particle spacings (issue 8's benchmark)


def scene_numbers(path):
    s = tomllib.loads(pathlib.Path(path).read_text())
    Z = s["geometry"]["half_width"]
    rho = s["fluid"]["density"]
    nu = s["fluid"]["viscosity"] / rho
    g = s["forcing"]["acceleration"]
    return dict(Z=Z, L=s["geometry"]["length"], n=s["resolution"]["particles_across"], rho=rho, nu=nu, g=g,
                c0=s["numerics"]["sound_speed"], umax=g * Z * Z / (2 * nu))


def exact(y, sc):
    return sc["g"] * (sc["Z"] ** 2 - y * y) / (2 * sc["nu"])


def pysph_app(sc, tf, out_dir, kernel="wendland"):
    """The PySPH application for the scene (imported here: PySPH is only needed for its side).
    kernel "wendland": WendlandQuintic (Wendland C2) with support 2.6 dx, as dmhs;
    "quintic": PySPH's own default for the scheme, QuinticSpline with h = dx (support 3 dx)."""
    from pysph.base.kernels import QuinticSpline, WendlandQuintic
    from pysph.base.nnps import DomainManager
    from pysph.base.utils import get_particle_array
    from pysph.solver.application import Application
    from pysph.sph.scheme import TVFScheme

    dx = 2 * sc["Z"] / sc["n"]
    h, support = (0.5 * SUPPORT_DX * dx, SUPPORT_DX) if kernel == "wendland" else (dx, 3.0)
    layers = math.ceil(support)
    p0 = sc["rho"] * sc["c0"] ** 2
    dt = min(0.25 * h / (sc["c0"] + sc["umax"]), 0.125 * h * h / sc["nu"], 0.25 * math.sqrt(h / sc["g"]))

    class Channel(Application):
        def create_scheme(self):
            return TVFScheme(["fluid"], ["channel"], dim=2, rho0=sc["rho"], c0=sc["c0"], nu=sc["nu"], p0=p0, pb=p0,
                             h0=h, gx=sc["g"])

        def configure_scheme(self):
            k = WendlandQuintic(dim=2) if kernel == "wendland" else QuinticSpline(dim=2)
            self.scheme.configure_solver(kernel=k, tf=tf, dt=dt, pfreq=10 ** 9)

        def create_domain(self):
            return DomainManager(xmin=0, xmax=sc["L"], periodic_in_x=True)

        def create_particles(self):
            xs = np.arange(0.5 * dx, sc["L"], dx)
            yf = -sc["Z"] + dx * (np.arange(sc["n"]) + 0.5)
            yw = np.r_[sc["Z"] + dx * (np.arange(layers) + 0.5), -sc["Z"] - dx * (np.arange(layers) + 0.5)]
            fx, fy = (a.ravel() for a in np.meshgrid(xs, yf))
            wx, wy = (a.ravel() for a in np.meshgrid(xs, yw))
            fluid = get_particle_array(name="fluid", x=fx, y=fy)
            wall = get_particle_array(name="channel", x=wx, y=wy)
            self.scheme.setup_properties([fluid, wall])
            for pa in (fluid, wall):
                pa.m[:] = dx * dx * sc["rho"]
                pa.rho[:] = sc["rho"]
                pa.V[:] = 1.0 / (dx * dx)
                pa.h[:] = h
            fluid.u[:] = exact(fluid.y, sc)
            fluid.uhat[:] = fluid.u
            return [fluid, wall]

    app = Channel(fname="pysph_channel")
    app.args = ["-d", str(out_dir), "--openmp", "--disable-output"]
    return app, dt


def run_pysph(sc, tf, threads, work, kernel):
    # PySPH reads OMP_NUM_THREADS when it builds its OpenMP extension's runtime.
    os.environ["OMP_NUM_THREADS"] = str(threads)
    app, dt = pysph_app(sc, tf, work / f"pysph_{kernel}", kernel)
    t_setup = time.time()
    app.setup(app.args)  # builds and compiles the kernels (not timed as running)
    t0 = time.time()
    app.solver.solve(show_progress=False)
    wall = time.time() - t0
    fluid = next(pa for pa in app.particles if pa.name == "fluid")
    wall_pa = next(pa for pa in app.particles if pa.name == "channel")
    ue = exact(fluid.y, sc)
    err = float(np.sqrt(np.sum((fluid.u - ue) ** 2) / np.sum(ue ** 2)))
    steps = int(app.solver.count)
    total = fluid.num_real_particles + wall_pa.num_real_particles  # (without the periodic ghost copies)
    t = float(app.solver.t)
    name = "PySPH TVF, Wendland C2 2.6 dx" if kernel == "wendland" else "PySPH TVF, quintic 3 dx"
    return dict(code=name, particles=total, steps=steps, dt_s=dt, wall_s=wall, setup_s=t0 - t_setup,
                sim_s_per_wall_s=t / wall, particle_steps_per_s=total * steps / wall, rel_l2=err, t=t)


def run_dmhs(dmhs, scene, length, tf, threads, work):
    out = work / "dmhs"
    subprocess.run([dmhs, "run", str(scene), "--out", str(out), "--overwrite", "--quiet", "--threads", str(threads),
                    "--set", f"run.end_time={tf}", "--set", f"reference.times=[{tf}]", "--set", "output.snapshots=1",
                    "--set", "run.checkpoint_interval=0",
                    "--set", f"geometry.length={length!r}"], check=True)
    m = json.loads((out / "metrics.json").read_text())
    return dict(code="dmhs, Wendland C2 2.6 dx", particles=m["particles"]["total"], steps=m["steps"], wall_s=m["wall_time_s"],
                sim_s_per_wall_s=m["simulated_time_s"] / m["wall_time_s"],
                particle_steps_per_s=m["particle_steps_per_second"],
                rel_l2=m["reference"]["profiles"][-1]["rel_l2"], t=m["simulated_time_s"])


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--tf", type=float, default=20.0, help="simulated time [s] from the developed start (the "
                    "slowest mode of the approach to dmhs's discrete steady state decays in 19 s)")
    ap.add_argument("--scene", default=str(HERE.parent / "channel_steady_error.toml"))
    ap.add_argument("--pysph-kernels", nargs="+", choices=["wendland", "quintic"], default=["wendland", "quintic"],
                    help="PySPH runs: the same kernel and support as dmhs (wendland), and PySPH's own default for "
                    "the scheme (quintic spline, h = dx)")
    ap.add_argument("--length", type=float, help="periodic length [m] for both codes (default: the scene's; a "
                    "short box for a quick check of the set-up)")
    ap.add_argument("--dmhs", default=str(HERE.parents[1] / "build" / "dmhs" / "dmhs"))
    ap.add_argument("--json", type=pathlib.Path)
    args = ap.parse_args()
    if not args.tf > 0:
        sys.exit(f"pysph_channel.py: --tf must be > 0 s (got {args.tf})")
    sc = scene_numbers(args.scene)
    if args.length is not None:
        if not args.length > 0:
            sys.exit(f"pysph_channel.py: --length must be > 0 m (got {args.length})")
        sc["L"] = args.length
    with tempfile.TemporaryDirectory() as tmp:
        work = pathlib.Path(tmp)
        rows = [run_pysph(sc, args.tf, args.threads, work, k) for k in args.pysph_kernels]
        rows.append(run_dmhs(args.dmhs, args.scene, sc["L"], args.tf, args.threads, work))
    print(f"channel {sc['L'] / sc['Z']:.0f} Z long, {sc['n']} across, u_max {sc['umax']:.3g} m/s, c0 {sc['c0']:g} m/s, "
          f"support {SUPPORT_DX} dx, t_end {args.tf:g} s from the developed start, {args.threads} thread(s), double")
    print(f"{'code':32s} {'particles':>9s} {'steps':>7s} {'wall [s]':>9s} {'sim s/s':>8s} {'p-steps/s':>10s} "
          f"{'rel L2':>9s}")
    for r in rows:
        print(f"{r['code']:32s} {r['particles']:9d} {r['steps']:7d} {r['wall_s']:9.2f} {r['sim_s_per_wall_s']:8.4f} "
              f"{r['particle_steps_per_s']:10.3e} {r['rel_l2']:9.2e}")
    d = rows[-1]
    ratios = {r["code"]: d["sim_s_per_wall_s"] / r["sim_s_per_wall_s"] for r in rows[:-1]}
    for code, ratio in ratios.items():
        print(f"simulated time per wall time, dmhs / ({code}) = {ratio:.2f}")
    if args.json:
        args.json.write_text(json.dumps({"threads": args.threads, "tf_s": args.tf, "rows": rows,
                                         "speed_ratios": ratios}, indent=2) + "\n")


if __name__ == "__main__":
    main()
