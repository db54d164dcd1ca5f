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
