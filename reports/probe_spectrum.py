#!/usr/bin/python3
"""Is a flow steady, periodic (shedding) or broadband? Spectra of probe time series.

Reads a dmhs `probes.csv` (or any CSV with a time_s column), takes the columns asked
for over a time window, removes the mean and a linear trend, and computes a Welch
power spectrum (Hann windows, 50 % overlap). For each column it prints the rms, the
frequency of the highest spectral peak, its share of the fluctuation power within
+-2 frequency bins (a clean shedding tone carries most of the power in one peak,
broadband noise spreads it) and, with --length and --velocity, the Strouhal number
f L / U. Optionally writes a figure of the time series and spectra.

Example:
  reports/probe_spectrum.py out/valve_fixed_0.9/probes.csv --start 1.0 \
      --columns upper_tip_v_m_per_s lower_tip_v_m_per_s chamber_centre_v_m_per_s \
      --length 0.001 --velocity 0.9 --figure out/valve_fixed_0.9/probe_spectrum.png
"""
import argparse
import json
import sys

import numpy as np


def welch(x, dt, segments):
    n = len(x)
    nseg = max(8, n // max(1, segments))
    step = nseg // 2
    win = np.hanning(nseg)
    acc, count = None, 0
    for s in range(0, n - nseg + 1, step):
        seg = x[s:s + nseg] * win
        p = np.abs(np.fft.rfft(seg)) ** 2
        acc = p if acc is None else acc + p
        count += 1
    if acc is None:
        raise SystemExit(f"probe_spectrum: only {n} samples in the window; need at least 8")
    freq = np.fft.rfftfreq(nseg, dt)
    return freq, acc / count


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("csv")
    ap.add_argument("--columns", nargs="+", required=True)
    ap.add_argument("--start", type=float, default=0.0, help="window start [s]")
    ap.add_argument("--end", type=float, default=None, help="window end [s]")
    ap.add_argument("--segments", type=int, default=4, help="Welch segments over the window")
    ap.add_argument("--length", type=float, default=None, help="length scale L for the Strouhal number [m]")
    ap.add_argument("--velocity", type=float, default=None, help="velocity scale U [m/s]")
    ap.add_argument("--figure", default=None, help="write a PNG of the series and spectra")
    ap.add_argument("--json", default=None, help="write the results as JSON")
    ap.add_argument("--fmax", type=float, default=None, help="upper frequency of the figure's spectrum [Hz]")
    a = ap.parse_args()

    data = np.genfromtxt(a.csv, delimiter=",", names=True)
    t = data["time_s"]
    sel = (t >= a.start) & (t <= (a.end if a.end is not None else t[-1]))
    if sel.sum() < 8:
        sys.exit(f"probe_spectrum: the window [{a.start}, {a.end}] s holds {sel.sum()} samples; need at least 8")
    tw = t[sel]
    dt = float(np.median(np.diff(tw)))
    # Unevenly spaced samples (an adjustable time step, e.g. OpenFOAM's probes.csv):
    # linear interpolation onto a uniform grid at the median interval.
    uneven = float(np.max(np.abs(np.diff(tw) - dt))) > 0.01 * dt
    if uneven:
        tu = np.arange(tw[0], tw[-1] + 0.5 * dt, dt)
        tu = tu[tu <= tw[-1]]
    results = {"window_s": [float(tw[0]), float(tw[-1])], "sample_interval_s": dt, "columns": {}}
    spectra = {}
    for c in a.columns:
        if c not in data.dtype.names:
            sys.exit(f"probe_spectrum: no column '{c}' in {a.csv}; columns: {', '.join(data.dtype.names)}")
        x = data[c][sel]
        if uneven:
            x = np.interp(tu, tw, x)
        tx = tu if uneven else tw
        x = x - np.polyval(np.polyfit(tx, x, 1), tx)
        f, p = welch(x, dt, a.segments)
        k = 1 + int(np.argmax(p[1:]))
        share = float(p[max(1, k - 2):k + 3].sum() / p[1:].sum())
        r = {"rms": float(np.sqrt(np.mean(x ** 2))), "peak_frequency_hz": float(f[k]), "peak_power_share": share,
             "frequency_resolution_hz": float(f[1])}
        if a.length and a.velocity:
            r["strouhal"] = float(f[k] * a.length / a.velocity)
        results["columns"][c] = r
        spectra[c] = (f, p, x)
        print(f"{c}: rms {r['rms']:.4g}, peak {r['peak_frequency_hz']:.3g} Hz "
              f"(resolution {r['frequency_resolution_hz']:.2g} Hz), {100 * share:.0f} % of the power within +-2 bins"
              + (f", St = {r['strouhal']:.3g}" if "strouhal" in r else ""))
    if a.json:
        with open(a.json, "w") as fh:
            json.dump(results, fh, indent=1)
    if a.figure:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(2, 1, figsize=(9, 7))
        for c, (f, p, x) in spectra.items():
            ax[0].plot(tu if uneven else tw, x, lw=0.7, label=c)
            ax[1].semilogy(f[1:], p[1:], lw=0.9, label=c)
        ax[0].set_xlabel("t [s]")
        ax[0].set_ylabel("fluctuation (mean and trend removed)")
        if a.fmax:
            ax[1].set_xlim(0, a.fmax)
            shown = np.concatenate([p[1:][f[1:] <= a.fmax] for f, p, _ in spectra.values()])
            if shown.size:
                ax[1].set_ylim(0.5 * shown.min(), 2 * shown.max())
        ax[1].set_xlabel("f [Hz]")
        ax[1].set_ylabel("power (Welch)")
        ax[0].legend(fontsize=7)
        fig.tight_layout()
        fig.savefig(a.figure, dpi=110)


if __name__ == "__main__":
    main()
