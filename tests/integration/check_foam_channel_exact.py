#!/usr/bin/python3
"""Check of a generated OpenFOAM plane-channel case (matched: cyclic ends) against the
exact solution of its drive, chosen from dmhs_case.json:

* flux-controlled (meanVelocityForce holding the mean velocity U): plane Poiseuille
  u(y) = 1.5 U (1 - y^2 / Z^2); shear stress mu 3 U |y| / Z^2; the driving force
  (status.json: rho g Lx) against g = 3 nu U / Z^2;
* constant g (the periodic pressure jump g Lx): u(y) = g (Z^2 - y^2) / (2 nu), shear
  stress rho g |y|, bulk velocity g Z^2 / (3 nu);
* sinusoidal g = g0 sin(omega t + phase) (periodic state from the start): the plane
  Womersley flow u(y, t) = Im[u_hat(y) e^{i (omega t + phase)}],
  u_hat = g0 / (i omega) (1 - cosh(k y) / cosh(k Z)), k = sqrt(i omega / nu), at every
  written time after the start, with errors relative to the amplitude profile |u_hat|,
  and the bulk velocity series against Im[<u_hat> e^{i (omega t + phase)}],
  <u_hat> = g0 / (i omega) (1 - tanh(k Z) / (k Z)), relative to |<u_hat>|.

Usage: check_foam_channel_exact.py CASE MAX_REL_ERROR
Prints the errors and exits 1 when one exceeds MAX_REL_ERROR."""
import json
import os
import sys

import numpy as np
import vtk
from vtk.util.numpy_support import vtk_to_numpy


def steps(case):
    """(time, internal.vtu path) of every VTK step, from foamToVTK's series file."""
    series = [f for f in os.listdir(os.path.join(case, "VTK")) if f.endswith(".vtm.series")]
    if not series:
        sys.exit(f"no VTK output under {case}/VTK")
    files = json.load(open(os.path.join(case, "VTK", series[0])))["files"]
    return [(f["time"], os.path.join(case, "VTK", f["name"][:-len(".vtm")], "internal.vtu")) for f in files]


def read(path):
    r = vtk.vtkXMLUnstructuredGridReader()
    r.SetFileName(path)
    r.Update()
    grid = r.GetOutput()
    centres = vtk.vtkCellCenters()
    centres.SetInputData(grid)
    centres.Update()
    y = vtk_to_numpy(centres.GetOutput().GetPoints().GetData())[:, 1]
    d = grid.GetCellData()
    tau = d.GetArray("shear_stress")
    return y, vtk_to_numpy(d.GetArray("U")), None if tau is None else vtk_to_numpy(tau)


def rel_l2(a, b, norm):
    return float(np.sqrt(np.sum((a - b) ** 2) / np.sum(norm ** 2)))


def main():
    case, limit = sys.argv[1], float(sys.argv[2])
    info = json.load(open(os.path.join(case, "dmhs_case.json")))
    status = json.load(open(os.path.join(case, "status.json")))
    Z, nu, rho, L = info["half_width_m"], info["nu_m2_per_s"], info["density_kg_per_m3"], info["periodic_length_m"]
    forcing = info.get("forcing", "flux_controlled")
    errors = {}
    all_steps = steps(case)
    t_last, last = all_steps[-1]
    if forcing in ("flux_controlled", "constant"):
        y, u, tau = read(last)
        if forcing == "flux_controlled":
            U = info["mean_velocity_m_per_s"]
            g = 3 * nu * U / Z ** 2
            drop = status["driving_pressure_drop_pa"]["mean"]
            errors["driving pressure drop"] = abs(drop / (rho * g * L) - 1)
        else:
            g = info["prescribed_g_m_per_s2"]["level"]
            U = g * Z ** 2 / (3 * nu)
            bulk = status["bulk_velocity_m_per_s"]["mean"]
            errors["bulk velocity"] = abs(bulk / U - 1)
        exact = 1.5 * U * (1 - (y / Z) ** 2)
        errors["u(y) relative L2"] = rel_l2(u[:, 0], exact, exact)
        errors["transverse rms / U"] = float(np.sqrt(np.mean(u[:, 1] ** 2)) / U)
        tau_exact = rho * g * np.abs(y)
        errors["shear stress relative L2"] = rel_l2(tau, tau_exact, tau_exact)
        print(f"{last} (t = {t_last:g} s): {len(y)} cells, {forcing}, exact bulk velocity {U:.6g} m/s")
    elif forcing == "sinusoidal":
        p = info["prescribed_g_m_per_s2"]
        g0, omega, phase = p["amplitude"], 2 * np.pi * p["frequency_hz"], p["phase_rad"]
        k = np.sqrt(1j * omega / nu)

        def u_hat(y):
            return g0 / (1j * omega) * (1 - np.cosh(k * y) / np.cosh(k * Z))

        worst = 0.0
        for t, path in all_steps[1:]:
            y, u, _ = read(path)
            amp = np.abs(u_hat(y))
            exact = np.imag(u_hat(y) * np.exp(1j * (omega * t + phase)))
            e = rel_l2(u[:, 0], exact, amp)
            worst = max(worst, e)
            print(f"t = {t:.5g} s: u(y) error {e:.3e} of the amplitude profile")
        errors["u(y, t) relative L2, worst time"] = worst
        b = np.genfromtxt(os.path.join(case, "postProcessing/dmhs/bulk_velocity.csv"), delimiter=",", names=True)
        bulk_hat = g0 / (1j * omega) * (1 - np.tanh(k * Z) / (k * Z))
        exact_bulk = np.imag(bulk_hat * np.exp(1j * (omega * b["time_s"] + phase)))
        errors["bulk velocity series, max / amplitude"] = float(
            np.max(np.abs(b["bulk_velocity_m_per_s"] - exact_bulk)) / abs(bulk_hat))
        y, u, _ = read(last)
        errors["transverse rms / amplitude"] = float(np.sqrt(np.mean(u[:, 1] ** 2)) / np.max(np.abs(u_hat(y))))
    else:
        sys.exit(f"unknown forcing {forcing!r} in dmhs_case.json")
    for k, v in errors.items():
        print(f"  {k}: {v:.3e}")
    worst = max(errors.values())
    print(f"largest error {worst:.3e} (limit {limit:g})")
    sys.exit(0 if worst <= limit else 1)


if __name__ == "__main__":
    main()
