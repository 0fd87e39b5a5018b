#!/usr/bin/env python3
"""Render the covariance-kernel figures written by examples/kernel_correlation.

usage: kernel_correlation.py <csv directory> <figure directory>

Reads kernel_map.csv, kernel_empirical.csv, kernel_empirical_curves.csv and
kernel_time.csv and writes
kernel_map.png, kernel_empirical.png and kernel_time.png. Run with Debian's
python (/usr/bin/python3), which has matplotlib.
"""
import csv
import os
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def plot_map(rows, out):
    rs = sorted({float(r["r_m"]) for r in rows})
    ts = sorted({float(r["t_s"]) for r in rows})
    index_r = {r: i for i, r in enumerate(rs)}
    index_t = {t: j for j, t in enumerate(ts)}
    kc = [[0.0] * len(rs) for _ in ts]
    kl = [[0.0] * len(rs) for _ in ts]
    for row in rows:
        i, j = index_r[float(row["r_m"])], index_t[float(row["t_s"])]
        kc[j][i] = float(row["k_continuum"])
        kl[j][i] = float(row["k_lattice"])
    tau = float(rows[0]["tau_c_s"])
    fig, ax = plt.subplots(figsize=(6.4, 4.6))
    mesh = ax.pcolormesh(rs, ts, kc, shading="auto", cmap="viridis", vmin=-0.05, vmax=1.0)
    levels = [0.05, 0.1, 0.2, 0.3, 0.5, 0.7, 0.9]
    cs = ax.contour(rs, ts, kc, levels=levels, colors="white", linewidths=0.9)
    ax.clabel(cs, fmt="%.2f", fontsize=7)
    ax.contour(rs, ts, kl, levels=levels, colors="black", linewidths=0.7, linestyles="--")
    fig.colorbar(mesh, ax=ax, label=r"$K(r, t)$")
    ax.set_xlabel(r"separation $r$ [m]")
    ax.set_ylabel(r"time lag $t$ [s]")
    ax.set_title(r"Kolmogorov kernel $K(r,t)$, $\tau_c$ = %g s" % tau
                 + "\nwhite: continuum (the paper's), dashed black: lattice field's own",
                 fontsize=10)
    fig.tight_layout()
    fig.savefig(out, dpi=130)
    plt.close(fig)


def plot_empirical(rows, curve_rows, out):
    tau = float(rows[0]["tau_c_s"])
    fields, points = rows[0]["fields"], rows[0]["points"]
    lags = sorted({float(r["lag_s"]) for r in rows})
    fig, ax = plt.subplots(figsize=(6.4, 4.6))
    colours = ["tab:blue", "tab:red", "tab:green"]
    for n, lag in enumerate(lags):
        c = colours[n % len(colours)]
        curve = sorted((float(r["r_m"]), float(r["k_continuum"]), float(r["k_lattice"]))
                       for r in curve_rows if float(r["lag_s"]) == lag)
        ax.plot([p[0] for p in curve], [p[1] for p in curve], color=c, lw=1.3,
                label=r"continuum $K(r, %g\,\mathrm{s})$" % lag)
        ax.plot([p[0] for p in curve], [p[2] for p in curve], color=c, lw=1.3, ls="--",
                label=r"lattice $K(r, %g\,\mathrm{s})$" % lag)
        pts = sorted((float(r["r_m"]), float(r["empirical"]), float(r["standard_error"]))
                     for r in rows if float(r["lag_s"]) == lag)
        ax.errorbar([p[0] for p in pts], [p[1] for p in pts], yerr=[p[2] for p in pts],
                    fmt="o", ms=4, color=c, capsize=2,
                    label="simulated, lag %g s" % lag)
    ax.axhline(0.0, color="0.6", lw=0.6)
    ax.set_xlabel(r"separation $r$ [m]")
    ax.set_ylabel("correlation")
    ax.set_title("Kernel against %s simulated fields x %s random points\n"
                 r"($\tau_c$ = %g s, error bars: standard error over fields)"
                 % (fields, points, tau), fontsize=10)
    ax.legend(fontsize=8, frameon=False)
    ax.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(out, dpi=130)
    plt.close(fig)


def plot_time(rows, out):
    curves = defaultdict(list)
    for r in rows:
        curves[float(r["tau_c_s"])].append(
            (float(r["r_m"]), float(r["k_continuum"]), float(r["k_lattice"])))
    lag = float(rows[0]["t_s"])
    cmap = plt.get_cmap("viridis")
    taus = sorted(curves)
    fig, ax = plt.subplots(figsize=(6.4, 4.6))
    for n, tau in enumerate(taus):
        c = cmap(n / max(1, len(taus) - 1))
        pts = sorted(curves[tau])
        ax.plot([p[0] for p in pts], [p[1] for p in pts], color=c, lw=1.3,
                label=r"$\tau_c$ = %g s" % tau)
        ax.plot([p[0] for p in pts], [p[2] for p in pts], color=c, lw=1.0, ls="--")
    ax.axhline(0.0, color="0.6", lw=0.6)
    ax.set_xlabel(r"separation $r$ [m]")
    ax.set_ylabel(r"$K(r, %g\,\mathrm{s})$" % lag)
    ax.set_title("Kernel at a %g s lag (solid: continuum, dashed: lattice)" % lag, fontsize=10)
    ax.legend(fontsize=8, frameon=False)
    ax.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(out, dpi=130)
    plt.close(fig)


def main(src, dst):
    os.makedirs(dst, exist_ok=True)
    map_rows = read(os.path.join(src, "kernel_map.csv"))
    plot_map(map_rows, os.path.join(dst, "kernel_map.png"))
    plot_empirical(read(os.path.join(src, "kernel_empirical.csv")),
                   read(os.path.join(src, "kernel_empirical_curves.csv")),
                   os.path.join(dst, "kernel_empirical.png"))
    plot_time(read(os.path.join(src, "kernel_time.csv")), os.path.join(dst, "kernel_time.png"))


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
