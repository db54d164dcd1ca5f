#!/usr/bin/python3
"""Sanity check of a generated OpenFOAM channel case (matched: cyclic ends +
meanVelocityForce): the last time's cell velocities against exact plane Poiseuille
flow of the same mean velocity, u(y) = 1.5 U (1 - y^2 / Z^2); the shear stress field
(dmhs foam run adds tau = mu sqrt(2 S:S)) against mu 3 U |y| / Z^2; the driving force
of meanVelocityForce (status.json: rho g Lx) against g = 3 nu U / Z^2.

Usage: check_foam_poiseuille.py CASE MAX_REL_L2
Reads CASE/dmhs_case.json (Z, U) and CASE/VTK (foamToVTK output), prints the relative
L2 error over the cells and exits 1 when it exceeds MAX_REL_L2."""
import glob
import json
import os
import re
import sys

import numpy as np
import vtk
from vtk.util.numpy_support import vtk_to_numpy


def main():
    case, limit = sys.argv[1], float(sys.argv[2])
    info = json.load(open(os.path.join(case, "dmhs_case.json")))
    Z, U = info["half_width_m"], info["mean_velocity_m_per_s"]
    steps = sorted(glob.glob(os.path.join(case, "VTK", "*_*", "internal.vtu")),
                   key=lambda p: int(re.search(r"_(\d+)/internal.vtu$", p).group(1)))
    if not steps:
        sys.exit(f"no VTK output under {case}/VTK")
    r = vtk.vtkXMLUnstructuredGridReader()
    r.SetFileName(steps[-1])
    r.Update()
    grid = r.GetOutput()
    centres = vtk.vtkCellCenters()
    centres.SetInputData(grid)
    centres.Update()
    y = vtk_to_numpy(centres.GetOutput().GetPoints().GetData())[:, 1]
    u = vtk_to_numpy(grid.GetCellData().GetArray("U"))
    exact = 1.5 * U * (1 - (y / Z) ** 2)
    nu, rho, L = info["nu_m2_per_s"], info["density_kg_per_m3"], info["periodic_length_m"]
    tau = vtk_to_numpy(grid.GetCellData().GetArray("shear_stress"))
    tau_exact = rho * nu * 3 * U * np.abs(y) / Z ** 2
    tau_err = np.sqrt(np.sum((tau - tau_exact) ** 2) / np.sum(tau_exact ** 2))
    status = json.load(open(os.path.join(case, "status.json")))
    drop = status["driving_pressure_drop_pa"]["mean"]
    drop_exact = rho * 3 * nu * U / Z ** 2 * L
    drop_err = abs(drop / drop_exact - 1)
    err = np.sqrt(np.sum((u[:, 0] - exact) ** 2) / np.sum(exact ** 2))
    transverse = np.sqrt(np.mean(u[:, 1] ** 2)) / U
    print(f"{steps[-1]}: {len(y)} cells, relative L2 error of u(y) {err:.3e} (limit {limit:g}), "
          f"transverse rms / U {transverse:.2e}, shear stress relative L2 {tau_err:.3e}, "
          f"driving pressure drop {drop:.6g} Pa (exact {drop_exact:.6g}, error {drop_err:.2e})")
    sys.exit(0 if max(err, transverse, tau_err, drop_err) <= limit else 1)


if __name__ == "__main__":
    main()
