#!/usr/bin/python3
"""Linear stability of plane Womersley flow to 2D disturbances of one wavelength.

Is a disturbance that grows in a particle run physical? Linearise the 2D
Navier-Stokes equations about the exact periodic channel flow
  U(y, t) = Re[ -(g0/omega) (1 - cosh(lam y)/cosh(lam Z)) e^{i omega t} ],  lam = sqrt(i omega / nu)
(forcing g0 sin(omega t)) and write the disturbance as a streamfunction
psi = phi(y, t) e^{i k x}:
  d/dt (D^2 - k^2) phi = -i k U (D^2 - k^2) phi + i k U'' phi + nu (D^2 - k^2)^2 phi,
with phi = phi' = 0 on the walls y = +-Z. Second-order finite differences in y,
Crank-Nicolson in time, a random start; prints ln of the disturbance amplitude
(energy^1/2) relative to its value after 0.025 s, every 0.025 s.

Defaults: blood (rho 1056, mu 0.0035), Z = 12.5 mm, f = 1 Hz, 0.9 m/s core amplitude
(the scene reference_cases/womersley.toml) and the 4 mm periodic box length.
Measured 2026-12-14: every box wavelength decays (4 mm: -9.6 /s, 8 mm: -3.2 /s)."""
import argparse

import numpy as np
from scipy.sparse import diags, identity
from scipy.sparse.linalg import splu


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--wavelength", type=float, default=0.004, help="disturbance wavelength [m]")
    ap.add_argument("--half-width", type=float, default=0.0125, help="Z [m]")
    ap.add_argument("--density", type=float, default=1056.0)
    ap.add_argument("--viscosity", type=float, default=0.0035)
    ap.add_argument("--frequency", type=float, default=1.0)
    ap.add_argument("--core-amplitude", type=float, default=0.9, help="g0 / omega [m/s]")
    ap.add_argument("--points", type=int, default=400, help="grid intervals across 2Z")
    ap.add_argument("--end-time", type=float, default=0.5)
    ap.add_argument("--dt", type=float, default=2e-5)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--start", choices=["periodic", "rest"], default="periodic",
                    help="base flow: the periodic state, or the start from rest (dU/dt = g0 sin(omega t) + nu U'', "
                         "U(y, 0) = 0, integrated on the same grid)")
    a = ap.parse_args()

    nu = a.viscosity / a.density
    Z = a.half_width
    w = 2 * np.pi * a.frequency
    g0 = a.core_amplitude * w
    y = np.linspace(-Z, Z, a.points + 1)
    h = y[1] - y[0]
    yi = y[1:-1]
    n = a.points - 1
    lam = np.sqrt(1j * w / nu)

    def base_flow(t):
        c = np.cosh(lam * yi) / np.cosh(lam * Z)
        e = np.exp(1j * w * t)
        return np.real((-g0 / w) * (1 - c) * e), np.real((g0 / w) * lam**2 * c * e)

    one = np.ones(n)
    D2 = diags([one[:-1], -2 * one, one[:-1]], [-1, 0, 1]) / h**2
    d0 = 6 * one
    d0[0] = d0[-1] = 7  # ghost phi_{-1} = phi_1 (phi' = 0), phi_0 = 0
    D4 = diags([one[:-2], -4 * one[:-1], d0, -4 * one[:-1], one[:-2]], [-2, -1, 0, 1, 2]) / h**4
    k = 2 * np.pi / a.wavelength
    I = identity(n)
    M = (D2 - k * k * I).tocsc()
    visc = nu * (D4 - 2 * k * k * D2 + k**4 * I)

    # Base flow started from rest: Crank-Nicolson for dU/dt = g0 sin(omega t) + nu D2 U.
    rest = {"t": 0.0, "U": np.zeros(n)}
    heat_lhs = splu((I - 0.5 * a.dt * nu * D2).tocsc())
    heat_rhs = (I + 0.5 * a.dt * nu * D2).tocsr()

    def rest_flow(t):
        while rest["t"] < t - 0.5 * a.dt:
            t0 = rest["t"]
            force = 0.5 * a.dt * g0 * (np.sin(w * t0) + np.sin(w * (t0 + a.dt)))
            rest["U"] = heat_lhs.solve(heat_rhs @ rest["U"] + force)
            rest["t"] = t0 + a.dt
        U = rest["U"]
        return U, D2 @ U

    def operator(t):
        U, Upp = base_flow(t) if a.start == "periodic" else rest_flow(t)
        return -1j * k * diags(U) @ M + 1j * k * diags(Upp) + visc

    def energy(p):
        full = np.concatenate([[0], p, [0]])
        dp = np.gradient(full, h)
        return np.sum(np.abs(dp) ** 2 + k * k * np.abs(full) ** 2) * h

    rng = np.random.default_rng(a.seed)
    phi = (rng.standard_normal(n) + 1j * rng.standard_normal(n)) * 1e-6
    every = int(round(0.025 / a.dt))
    t, E0 = 0.0, None
    for s in range(int(round(a.end_time / a.dt))):
        A = (M - 0.5 * a.dt * operator(t + a.dt)).tocsc()
        phi = splu(A).solve((M + 0.5 * a.dt * operator(t)) @ phi)
        t += a.dt
        if (s + 1) % every == 0:
            E = energy(phi)
            E0 = E if E0 is None else E0
            print(f"wavelength {a.wavelength * 1e3:.1f} mm  t = {t:.3f} s  ln(amplitude / amplitude(0.025 s)) = "
                  f"{0.5 * np.log(E / E0):+.2f}")


if __name__ == "__main__":
    main()
