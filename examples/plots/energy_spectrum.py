#!/usr/bin/env python3
"""Render the shell energy spectrum written by examples/wind_spectrum.

usage: energy_spectrum.py <spectrum.csv> <output.png>
"""
import csv
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(path, out):
    curves = defaultdict(lambda: ([], []))
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            key = (int(row["n"]), float(row["time_s"]))
            curves[key][0].append(float(row["k_rad_per_m"]))
            curves[key][1].append(float(row["energy_m3_per_s2"]))
    ns = sorted({n for n, _ in curves})
    times = sorted({t for _, t in curves})
    cmap = plt.get_cmap("viridis")
    fig, ax = plt.subplots(figsize=(6.4, 4.6))
    for i, n in enumerate(ns):
        colour = cmap(i / max(1, len(ns) - 1))
        for j, t in enumerate(times):
            if (n, t) not in curves:
                continue
            k, e = curves[(n, t)]
            ax.loglog(k, e, color=colour, lw=1.2, ls="-" if j == 0 else "--",
                      label=f"N = {n}" if j == 0 else None)
    # k^(-5/3) reference through the N = 64 (or first) curve at its 4th shell
    ref_n = 64 if (64, times[0]) in curves else ns[0]
    k, e = curves[(ref_n, times[0])]
    k0, e0 = k[3], e[3]
    kk = [min(min(c[0]) for c in curves.values()), max(max(c[0]) for c in curves.values())]
    ax.loglog(kk, [3 * e0 * (x / k0) ** (-5.0 / 3.0) for x in kk], "k:", lw=1.0,
              label=r"$k^{-5/3}$")
    ax.set_xlabel(r"wavenumber $k$ [rad/m]")
    ax.set_ylabel(r"shell energy $E(k)$ [m$^3$/s$^2$]")
    style = "solid: t = %g s, dashed: t = %g s" % (times[0], times[-1]) if len(times) > 1 else ""
    ax.set_title("Energy spectrum of the Fourier-mode wind\n" + style, fontsize=10)
    ax.legend(fontsize=8, frameon=False)
    ax.grid(True, which="major", alpha=0.3)
    fig.tight_layout()
    fig.savefig(out, dpi=130)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
