#!/usr/bin/env python3
"""Render the outputs of examples/gp_prediction.

usage: gp_prediction.py <results dir> <figures dir>
writes gp_slice.png (truth and the two reconstructions) and
gp_lead_errors.png (relative prediction error by lead time and kernel).
"""
import csv
import os
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def slice_figure(res, out):
    rows = list(csv.DictReader(open(os.path.join(res, "slice.csv"))))
    x = np.array([float(r["x_m"]) for r in rows])
    z = np.array([float(r["z_m"]) for r in rows])
    m = int(round(np.sqrt(len(rows))))
    order = np.lexsort((z, x))
    grids = {}
    for key in ("wz_true_m_per_s", "wz_grid_m_per_s", "wz_lines_m_per_s"):
        v = np.array([float(r[key]) for r in rows])[order]
        grids[key] = v.reshape(m, m).T  # rows: z, columns: x
    samples = defaultdict(lambda: ([], []))
    for r in csv.DictReader(open(os.path.join(res, "slice_samples.csv"))):
        samples[r["set"]][0].append(float(r["x_m"]))
        samples[r["set"]][1].append(float(r["z_m"]))
    extent = [x.min(), x.max(), z.min(), z.max()]
    lim = np.abs(grids["wz_true_m_per_s"]).max()
    fig, axes = plt.subplots(1, 3, figsize=(12, 4.2), sharey=True)
    titles = [("wz_true_m_per_s", "field", None),
              ("wz_grid_m_per_s", "GP from a 24 x 24 grid", "grid"),
              ("wz_lines_m_per_s", "GP from 4 lines of 24", "lines")]
    for ax, (key, title, sset) in zip(axes, titles):
        im = ax.imshow(grids[key], origin="lower", extent=extent, cmap="RdBu_r",
                       vmin=-lim, vmax=lim)
        if sset:
            sx, sz = samples[sset]
            ax.plot(sx, sz, "k.", ms=1.5)
            err = np.sqrt(np.mean((grids[key] - grids["wz_true_m_per_s"]) ** 2)
                          / np.mean(grids["wz_true_m_per_s"] ** 2))
            title += f"\nrelative RMS error {err:.2f}"
        ax.set_title(title, fontsize=10)
        ax.set_xlabel("x [m]")
    axes[0].set_ylabel("z [m]")
    fig.colorbar(im, ax=axes, shrink=0.85, label=r"$w_z$ [m/s]")
    fig.savefig(os.path.join(out, "gp_slice.png"), dpi=120, bbox_inches="tight")


def lead_figure(res, out):
    data = defaultdict(list)
    for r in csv.DictReader(open(os.path.join(res, "lead_errors.csv"))):
        data[(r["kernel"], float(r["lead_s"]))].append(float(r["relative_error"]))
    leads = sorted({lead for _, lead in data})
    kernels = ["continuum", "lattice"]
    fig, ax = plt.subplots(figsize=(7, 4.2))
    width = 0.35
    for j, k in enumerate(kernels):
        pos = [i + (j - 0.5) * width for i in range(len(leads))]
        bp = ax.boxplot([data[(k, lead)] for lead in leads], positions=pos, widths=0.3,
                        patch_artist=True, showfliers=False, whis=(5, 95))
        for patch in bp["boxes"]:
            patch.set_facecolor(["tab:orange", "tab:blue"][j])
            patch.set_alpha(0.6)
        ax.plot([], [], "s", color=["tab:orange", "tab:blue"][j], alpha=0.6,
                label=f"{k} kernel")
    n = len(data[(kernels[0], leads[0])])
    ax.set_xticks(range(len(leads)))
    ax.set_xticklabels([f"{lead:g} s" for lead in leads])
    ax.set_xlabel("lead time")
    ax.set_ylabel(r"relative error $|\hat w - w| / |w|$")
    ax.set_yscale("log")
    ax.set_title(f"GP prediction error along random glides ({n} gliders, frozen fields)\n"
                 "boxes: quartiles, whiskers: 5-95%", fontsize=10)
    ax.legend(frameon=False, fontsize=9)
    ax.grid(True, axis="y", alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "gp_lead_errors.png"), dpi=120)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    slice_figure(sys.argv[1], sys.argv[2])
    lead_figure(sys.argv[1], sys.argv[2])
