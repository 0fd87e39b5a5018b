#!/usr/bin/env python3
"""Render the output of examples/trajectory.

usage: trajectory.py <results dir> <figures dir>
writes trajectory.png: the glider's path coloured by the vertical wind w_z
it met (top view x-y and side view y-z), with the tree of MCTS paths it
considered at one decision (grey, darker = more playouts; the path of the
best-mean children in black).
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import LineCollection  # noqa: E402


def main(res, figs):
    path = list(csv.DictReader(open(os.path.join(res, "path.csv"))))
    t = np.array([float(r["t_s"]) for r in path])
    xyz = np.array([[float(r["x_m"]), float(r["y_m"]), float(r["z_m"])] for r in path])
    wz = np.array([float(r["wz_mps"]) for r in path])
    tree = list(csv.DictReader(open(os.path.join(res, "tree.csv"))))
    node = {int(r["node"]): r for r in tree}
    pos = {k: np.array([float(r["x_m"]), float(r["y_m"]), float(r["z_m"])])
           for k, r in node.items()}
    visits = {k: int(r["visits"]) for k, r in node.items()}
    value = {k: float(r["value_m"]) for k, r in node.items()}
    children = {}
    for k, r in node.items():
        children.setdefault(int(r["parent"]), []).append(k)
    # The best-mean line from the root.
    best = [0]
    while best[-1] in children:
        best.append(max(children[best[-1]], key=lambda c: value[c]))

    lim = max(np.abs(wz).max(), 1e-9)
    fig, axes = plt.subplots(1, 3, figsize=(16, 5.2))
    views = [(0, 1, "top view"), (0, 1, "top view near the decision: the MCTS tree"),
             (1, 2, "side view")]
    for ax, (a, b, title) in zip(axes, views):
        la, lb = "xyz"[a], "xyz"[b]
        segs, alphas = [], []
        vmax = np.log1p(max(visits.values()))
        for k, r in node.items():
            p = int(r["parent"])
            if p < 0:
                continue
            segs.append([pos[p][[a, b]], pos[k][[a, b]]])
            alphas.append(0.08 + 0.7 * np.log1p(visits[k]) / vmax)
        lc = LineCollection(segs, colors=[(0.4, 0.4, 0.4, al) for al in alphas], linewidths=0.6)
        ax.add_collection(lc)
        bl = np.array([pos[k][[a, b]] for k in best])
        ax.plot(bl[:, 0], bl[:, 1], "k-", lw=1.5, label="best-mean plan")
        pts = xyz[:, [a, b]]
        line = LineCollection(np.stack([pts[:-1], pts[1:]], axis=1), cmap="RdBu_r",
                              norm=plt.Normalize(-lim, lim), linewidths=2.2)
        line.set_array(0.5 * (wz[:-1] + wz[1:]))
        ax.add_collection(line)
        ax.plot(*pos[0][[a, b]], "ko", ms=5, label=f"decision at {t[np.argmin(np.linalg.norm(xyz - pos[0], axis=1))]:.1f} s")
        ax.plot(*pts[0], "g^", ms=7, label="start")
        ax.autoscale()
        if "near" in title:
            tree_pts = np.array([pos[k][[a, b]] for k in pos])
            lo, hi = tree_pts.min(axis=0), tree_pts.max(axis=0)
            centre, half = 0.5 * (lo + hi), 0.5 * max(hi - lo) + 10.0
            ax.set_xlim(centre[0] - half, centre[0] + half)
            ax.set_ylim(centre[1] - half, centre[1] + half)
        if b != 2:
            ax.set_aspect("equal", adjustable="datalim" if "near" not in title else "box")
        ax.set_xlabel(f"{la} [m]")
        ax.set_ylabel(f"{lb} [m]")
        ax.set_title(title)
        ax.legend(loc="best", fontsize=8)
    cb = fig.colorbar(line, ax=axes, shrink=0.85)
    cb.set_label("vertical wind $w_z$ at the glider [m/s]")
    fig.suptitle("partial-information glider (GP memory, MCTS) in a frozen N = 64 field")
    os.makedirs(figs, exist_ok=True)
    fig.savefig(os.path.join(figs, "trajectory.png"), dpi=130, bbox_inches="tight")


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
