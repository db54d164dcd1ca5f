#!/usr/bin/python3
"""Checks of the analysis scripts in reports/ against cases with known answers.

1. probe_spectrum.py on synthetic probe series (seeded): a 37 Hz tone in noise must be
   found within one frequency bin and carry most of the power; white noise must not.
2. womersley_linear_stability.py with no base flow: the disturbance obeys the Stokes
   equations, whose decay rate with no-slip walls exceeds nu k^2 (the Laplacian's
   lowest eigenvalue with clamped walls is above k^2), so ln(amplitude) must fall by
   at least nu k^2 t.
3. grid_convergence.py's formulas on f(h) = f0 + C h^2 (exactly second order): order 2,
   extrapolated value f0, GCI_12 = 1.25 |f2 - f1| / (|f1| (2^2 - 1)), asymptotic ratio f1 / f2
   (GCI_23 is relative to f2);
   on f0 + C h^0.3 (too slow to trust): Fs = 3 with the order clamped to 0.5;
   and on an oscillating sequence, flagged.
4. grid_convergence.py's filtered wall shear peak on a straight wall on each side of
   the axis (faces of length h, tau = 1 Pa plus a triangular bump of half-width 2h
   centred on a face): the face-centre sum of a piecewise-linear bump with nodes on
   the centres is its exact area A, so the filtered peak is 1 + A / (n h) with n the
   faces within half the width of the bump's face; the two sides must not mix.
6. wall_shear_corner.py: the Stokes-wedge exponent of a 270-degree fluid angle (a
   square plate corner) is mu = 0.5445 (Dean & Montagnon 1949, Moffatt 1964), of a
   knife edge (360 degrees) exactly 1/2, and none below 1 for a flat wall or a concave
   corner; on synthetic leaflets (square corner, tau = C s^-0.4555 along both faces,
   particles set to known multiples of it in bands of s) the corner, the fluid angle,
   the fitted exponent, each band's relative difference and the relative L2 from one
   particle spacing on come out exactly, the two leaflets not mixed. grid_convergence.py then takes mu as the formal order of a
   filtered peak at such a corner (the schemes' 2 on a flat wall): on f0 + C h^mu its
   GCI is trusted (Fs = 1.25) with order mu, while against the formal 2 the same
   sequence is doubtful (Fs = 3).
5. check_thresholds.py on a hand-made comparison.json: a check within its limit passes
   and one beyond fails (exit 1); `reference_gci` carries the mesh study's GCI of the
   named quantity into summary.json, and a quantity the study lacks is said so.
"""
import json
import math
import os
import subprocess
import sys
import tempfile

import numpy as np

reports = sys.argv[1]
tmp = tempfile.mkdtemp()
rng = np.random.default_rng(7)
t = np.arange(0, 4.0, 0.002)
tone = 0.05 * np.sin(2 * np.pi * 37.0 * t) + 0.01 * rng.standard_normal(t.size)
noise = 0.05 * rng.standard_normal(t.size)
csv = os.path.join(tmp, "probes.csv")
np.savetxt(csv, np.c_[t, tone, noise], delimiter=",", header="time_s,tone,noise", comments="")
out = os.path.join(tmp, "spectrum.json")
subprocess.run([sys.executable, os.path.join(reports, "probe_spectrum.py"), csv, "--columns", "tone", "noise",
                "--start", "0.5", "--json", out], check=True)
r = json.load(open(out))["columns"]
ok = True
df = r["tone"]["frequency_resolution_hz"]
if abs(r["tone"]["peak_frequency_hz"] - 37.0) > df:
    print(f"FAIL: tone peak {r['tone']['peak_frequency_hz']} Hz, expected 37 +- {df}"); ok = False
if r["tone"]["peak_power_share"] < 0.8:
    print(f"FAIL: tone carries only {r['tone']['peak_power_share']:.2f} of the power"); ok = False
if r["noise"]["peak_power_share"] > 0.2:
    print(f"FAIL: white noise shows a peak with {r['noise']['peak_power_share']:.2f} of the power"); ok = False

nu = 0.0035 / 1056.0
lx = 0.004
k = 2 * math.pi / lx
res = subprocess.run([sys.executable, os.path.join(reports, "womersley_linear_stability.py"), "--core-amplitude", "0",
                      "--points", "120", "--end-time", "0.1", "--dt", "1e-4", "--wavelength", str(lx)],
                     check=True, capture_output=True, text=True).stdout.strip().splitlines()
last = res[-1]
tt = float(last.split("t = ")[1].split(" s")[0])
growth = float(last.split("=")[-1])
bound = -nu * k * k * (tt - 0.025)
print(f"no base flow: ln amplitude {growth:+.3f} over {tt - 0.025:.3f} s; Stokes bound <= {bound:+.3f}")
if growth > bound:
    print("FAIL: decays slower than nu k^2"); ok = False
sys.path.insert(0, reports)
from grid_convergence import observed_order  # noqa: E402
f0, C = 2.5, 0.8
f1, f2, f3 = f0 + C * 0.01 ** 2, f0 + C * 0.02 ** 2, f0 + C * 0.04 ** 2
g = observed_order(f1, f2, f3)
gci = 1.25 * abs(f2 - f1) / (abs(f1) * 3)
print(f"grid convergence on f0 + C h^2: order {g['order']:.6f}, extrapolated {g['extrapolated']:.9f}, "
      f"GCI {g['gci_fine']:.3e} (expected {gci:.3e}), asymptotic ratio {g['asymptotic_ratio']:.6f}")
if abs(g["order"] - 2) > 1e-9 or abs(g["extrapolated"] - f0) > 1e-12 or abs(g["gci_fine"] - gci) > 1e-15 \
        or abs(g["asymptotic_ratio"] - f1 / f2) > 1e-9 or g["oscillatory"]:
    print("FAIL: grid convergence formulas"); ok = False
# A slowly converging quantity (order 0.3, far from the formal 2): not trusted, so the
# GCI takes Fs = 3 and the order clamped to 0.5 -- a band wider than the observed
# order alone would give.
s1, s2, s3 = f0 + C * 0.01 ** 0.3, f0 + C * 0.02 ** 0.3, f0 + C * 0.04 ** 0.3
w = observed_order(s1, s2, s3)
gci_slow = 3 * abs(s2 - s1) / (abs(s1) * (2 ** 0.5 - 1))
print(f"slow convergence (order 0.3): observed {w['order']:.6f}, reliable {w['reliable']}, GCI {w['gci_fine']:.4e} "
      f"(expected {gci_slow:.4e})")
if abs(w["order"] - 0.3) > 1e-9 or w["reliable"] or abs(w["gci_fine"] - gci_slow) > 1e-12 or not g["reliable"]:
    print("FAIL: doubtful-order GCI"); ok = False
if not observed_order(1.0, 1.1, 0.95)["oscillatory"]:
    print("FAIL: oscillatory convergence not flagged"); ok = False
from grid_convergence import filtered_peaks  # noqa: E402
h, width = 1e-4, 1.05e-3  # (no face centre on the window edge)
xc = np.arange(100) * h
xy = np.r_[np.c_[xc, np.full(100, 0.01)], np.c_[xc, np.full(100, -0.01)]]
length = np.full(200, h)
bump = lambda x, x0, a: a * np.clip(1 - np.abs(x - x0) / (2 * h), 0, None)  # noqa: E731
tau = np.r_[1 + bump(xc, 50 * h, 5.0), 1 + bump(xc, 30 * h, 3.0)]
pk = filtered_peaks(xy, length, tau, width)
n = 2 * int(0.5 * width / h) + 1
want = {"upper": 1 + 5.0 * 2 * h / (n * h), "lower": 1 + 3.0 * 2 * h / (n * h)}
print(f"filtered wall shear peaks {pk} (expected {want})")
if any(abs(pk[k] - want[k]) > 1e-12 for k in want):
    print("FAIL: filtered wall shear peak"); ok = False
from wall_shear_corner import analyse, corner_exponent  # noqa: E402
mu270, mu360 = corner_exponent(1.5 * math.pi), corner_exponent(2 * math.pi)
print(f"Stokes corner exponents: 270 deg {mu270}, 360 deg {mu360}, 180 deg {corner_exponent(math.pi)}, "
      f"90 deg {corner_exponent(0.5 * math.pi)}")
if abs(mu270[0] - 0.5445) > 5e-5 or mu270[1] != "even" or abs(mu360[0] - 0.5) > 1e-9 or \
        corner_exponent(math.pi) is not None or corner_exponent(0.5 * math.pi) is not None:
    print("FAIL: Stokes corner exponents"); ok = False
e, h, c0, yl = mu270[0] - 1.0, 1e-4, 0.02, 0.0115
pts, nrm, tau_c, mls, trac, patch = [], [], [], [], [], []
for side, f_mls in ((1, 0.1), (-1, 0.2)):
    for k in range(160):  # the face towards the axis, from the corner downstream
        s = (k + 0.5) * h
        pts.append([c0 + s, side * yl]); nrm.append([0, -side]); tau_c.append(0.3 * s ** e)
        mls.append(tau_c[-1] * (0.5 if s < 2e-4 else 1 + f_mls)); trac.append(tau_c[-1] * 0.9)
    for k in range(10):  # the upstream face, from the corner out to the wall
        s = (k + 0.5) * h
        pts.append([c0, side * (yl + s)]); nrm.append([-1, 0]); tau_c.append(0.2 * s ** e)
        mls.append(tau_c[-1]); trac.append(tau_c[-1])
    patch += [1] * 170
arr = {"mesh": np.array(tau_c), "normal": np.array(nrm, float), "patch": np.array(patch, float),
       "face_length_m": np.full(len(tau_c), h), "particle_mls": np.array(mls), "particle_traction": np.array(trac)}
cr = analyse(np.array(pts), arr, 1e-3, spacing=2e-4)["sides"]
for side, f_mls in (("upper", 0.1), ("lower", 0.2)):
    r = cr[side]
    b = {round(x["s_m"][0] * 1e4): x for x in r["bands"]}
    print(f"corner {side}: at {r['corner_m']}, {r['fluid_angle_deg']:.3f} deg, fit {r['mesh_fit']['exponent']:.9f}, "
          f"bands mls {[round(x['particle_mls_rel_difference'], 9) for x in r['bands']]}")
    want_y = yl if side == "upper" else -yl
    if abs(r["corner_m"][0] - c0) > 1e-12 or abs(r["corner_m"][1] - want_y) > 1e-12 or not r["convex"] or \
            abs(r["fluid_angle_deg"] - 270) > 1e-9 or abs(r["mesh_fit"]["exponent"] - e) > 1e-9 or \
            abs(b[0]["particle_mls_rel_difference"] + 0.5) > 1e-12 or \
            abs(b[2]["particle_mls_rel_difference"] - f_mls) > 1e-12 or \
            abs(b[10]["particle_traction_rel_difference"] + 0.1) > 1e-12 or b[0]["faces"] != 2 or \
            abs(r["beyond_one_spacing"]["particle_mls_rel_l2"] - f_mls) > 1e-12 or \
            abs(r["beyond_one_spacing"]["particle_traction_max_rel"] - 0.1) > 1e-12:
        print(f"FAIL: wall shear corner analysis ({side})"); ok = False
from grid_convergence import peak_formal_order  # noqa: E402
mu = mu270[0]
sel_up = np.array(pts)[:, 1] > 0
po, src = peak_formal_order(np.array(pts)[sel_up], arr["face_length_m"][sel_up], arr["normal"][sel_up],
                            arr["mesh"][sel_up], 1, 1e-3)
flat = peak_formal_order(xy, length, np.tile([0.0, -1.0], (len(xy), 1)) * np.sign(xy[:, 1:2]), tau, 1, width)
print(f"formal order at the corner {po} ({src}); on a flat wall {flat}")
if abs(po - mu) > 1e-12 or flat[0] != 2.0:
    print("FAIL: formal order of a filtered peak"); ok = False
c1, c2, c3 = (f0 + C * hh ** mu for hh in (0.01, 0.02, 0.04))
gm, g2 = observed_order(c1, c2, c3, formal=mu), observed_order(c1, c2, c3)
want = 1.25 * abs(c2 - c1) / (abs(c1) * (2 ** mu - 1))
print(f"f0 + C h^mu: against mu order {gm['order']:.6f} reliable {gm['reliable']} GCI {gm['gci_fine']:.4e} "
      f"(expected {want:.4e}); against 2 reliable {g2['reliable']} Fs {g2['safety_factor']}")
if abs(gm["order"] - mu) > 1e-9 or not gm["reliable"] or abs(gm["gci_fine"] - want) > 1e-12 or \
        g2["reliable"] or g2["safety_factor"] != 3.0 or abs(g2["order_used"] - mu) > 1e-9:
    print("FAIL: GCI with a corner's formal order"); ok = False
res_dir = os.path.join(tmp, "results")
os.makedirs(os.path.join(res_dir, "cmp"))
json.dump({"wall_shear_stress": {"leaflets": {"upper": {"filtered": {"peak_rel_difference": -0.15}}}},
           "errors": {"fluid": {"rel_l2": 0.01}},
           "reference_uncertainty": {"scalars": {"peak [Pa]": {"gci_fine": 0.12, "reliable": False}}}},
          open(os.path.join(res_dir, "cmp", "comparison.json"), "w"))
spec = os.path.join(tmp, "thresholds.toml")
open(spec, "w").write("""
[[check]]
name = "peak"
case = "cmp"
file = "comparison.json"
metric = "wall_shear_stress.leaflets.upper.filtered.peak_rel_difference"
max = 0.10
reference_gci = "peak [Pa]"
source = "test"
[[check]]
name = "l2"
case = "cmp"
file = "comparison.json"
metric = "errors.fluid.rel_l2"
max = 0.02
reference_gci = "absent [Pa]"
source = "test"
""")
summ = os.path.join(tmp, "summary.json")
rc = subprocess.run([sys.executable, os.path.join(reports, "check_thresholds.py"), "--results", res_dir,
                     "--thresholds", spec, "--summary", summ], capture_output=True, text=True).returncode
rows = {r["name"]: r for r in json.load(open(summ))["checks"]}
print(f"check_thresholds: exit {rc}; peak {rows['peak']['passed']} {rows['peak']['reference_gci']}; "
      f"l2 {rows['l2']['passed']} {rows['l2']['reference_gci']}")
if rc != 1 or rows["peak"]["passed"] or not rows["l2"]["passed"] or \
        rows["peak"]["reference_gci"].get("gci_fine") != 0.12 or rows["peak"]["reference_gci"]["reliable"] or \
        "no such quantity" not in rows["l2"]["reference_gci"].get("note", ""):
    print("FAIL: check_thresholds verdicts or reference GCI"); ok = False
sys.exit(0 if ok else 1)
