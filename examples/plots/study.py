#!/usr/bin/env python3
"""Render the outputs of apps/study (a sweep's output directory).

usage: study.py <study out dir> <figures dir> [--prefix NAME]
writes, when the sweep holds the data for them:
  <prefix>_altitude.png   mean altitude against time per memory (and the random
                          and full-information gliders) in the frozen field
  <prefix>_climb.png      one column per tau_c: climb rate against t_m with the
                          random and full-information climb rates as bands
                          (+- 1 SE), and both efficiencies (c_min the random
                          glider, and the steady glide) against t_m
  <prefix>_energy.png     the three energy components (drag, updraft, gust, in
                          m/s) by tau_c for one memory (t_m = 20 s, M = 40, if run)
  <prefix>_topviews.png   top views (100 m x 100 m) of partial-information
                          trajectories in the dynamic fields
"""
import csv
import glob
import math
import os
import re
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

ID = re.compile(r"^(frozen|tau([0-9.eE+-]+))_(random|full|partial)(?:_tm([0-9.eE+-]+))?_f([0-9]+)$")


def tau_label(tau):
    return "frozen" if math.isinf(tau) else f"$\\tau_c$ = {tau:g} s"


def read_summary(out):
    rows = list(csv.DictReader(open(os.path.join(out, "summary.csv"))))
    for r in rows:
        r["tau"] = float("inf") if r["tau_c_s"] in ("inf", "frozen") else float(r["tau_c_s"])
        r["t_m"] = float(r["t_m_s"]) if r["t_m_s"] else 0.0
        for k in ("climb_mps", "climb_se_mps", "efficiency", "efficiency_se", "energy_gain_mps",
                  "drag_mps", "updraft_mps", "gust_mps", "efficiency_glide",
                  "efficiency_glide_se"):
            r[k] = float(r[k]) if r.get(k, "") not in ("", None) else float("nan")
    return rows


def series_files(out):
    for path in sorted(glob.glob(os.path.join(out, "tasks", "*.series.csv"))):
        m = ID.match(os.path.basename(path)[: -len(".series.csv")])
        if not m:
            continue
        tau = float("inf") if m.group(1) == "frozen" else float(m.group(2))
        yield path, tau, m.group(3), float(m.group(4)) if m.group(4) else 0.0, int(m.group(5))


def read_series(path):
    by_glider = defaultdict(list)
    for r in csv.DictReader(open(path)):
        by_glider[int(r["glider"])].append((float(r["t_s"]), float(r["x_m"]), float(r["y_m"]),
                                            float(r["z_m"])))
    return {g: np.array(v) for g, v in by_glider.items()}


def label(kind, t_m):
    return {"random": "random", "full": "full information"}.get(kind, f"$t_m$ = {t_m:g} s")


def altitude_figure(out, figs, prefix):
    curves = defaultdict(list)  # (kind, t_m) -> [z(t) per glider]
    t_axis = None
    for path, tau, kind, t_m, _ in series_files(out):
        if not math.isinf(tau):
            continue
        for g, a in read_series(path).items():
            t_axis = a[:, 0]
            curves[(kind, t_m)].append(a[:, 3] - a[0, 3])
    if not curves:
        return False
    fig, ax = plt.subplots(figsize=(7, 4.5))
    order = sorted(curves, key=lambda k: ({"random": 0, "partial": 1, "full": 2}[k[0]], k[1]))
    for key in order:
        z = np.array(curves[key])
        mean = z.mean(axis=0)
        se = z.std(axis=0, ddof=1) / np.sqrt(len(z)) if len(z) > 1 else 0 * mean
        style = {"random": "k--", "full": "k-"}.get(key[0], "-")
        line, = ax.plot(t_axis, mean, style, label=f"{label(*key)} ({len(z)} gliders)")
        ax.fill_between(t_axis, mean - se, mean + se, color=line.get_color(), alpha=0.15)
    ax.set_xlabel("time [s]")
    ax.set_ylabel("altitude change [m] (mean $\\pm$ SE)")
    ax.set_title("frozen field")
    ax.legend(fontsize=8)
    fig.savefig(os.path.join(figs, f"{prefix}_altitude.png"), dpi=130, bbox_inches="tight")
    return True


def climb_figure(rows, figs, prefix):
    """One column per tau_c: the climb rate (top) and the efficiency (bottom)
    against t_m, with the random and full-information climb rates as bands
    (mean +- 1 SE) and, below, both efficiencies (c_min random; c_min the
    steady glide, when summary.csv has it)."""
    taus = sorted({r["tau"] for r in rows})
    if not taus:
        return False
    fig, axes = plt.subplots(2, len(taus), figsize=(3.2 * len(taus) + 1.0, 6.4), squeeze=False,
                             sharex=True, sharey="row", constrained_layout=True)
    for i, tau in enumerate(taus):
        top, bottom = axes[0][i], axes[1][i]
        part = sorted((r for r in rows if r["tau"] == tau and r["kind"] == "partial"),
                      key=lambda r: r["t_m"])
        bounds = {r["kind"]: r for r in rows if r["tau"] == tau and r["kind"] != "partial"}
        for kind, color in (("random", "0.5"), ("full", "C0")):
            if kind in bounds:
                b = bounds[kind]
                c, se = b["climb_mps"], b["climb_se_mps"]
                top.axhspan(c - se, c + se, color=color, alpha=0.25, lw=0,
                            label=f"{label(kind, 0)} ($\\pm$ SE)")
                top.axhline(c, color=color, lw=1)
        if part:
            tm = [r["t_m"] for r in part]
            top.errorbar(tm, [r["climb_mps"] for r in part], [r["climb_se_mps"] for r in part],
                         fmt="o-", color="C3", capsize=3, label="partial information")
            eff = np.array([100 * r["efficiency"] for r in part])
            if np.isfinite(eff).any():  # needs the random and full columns
                bottom.errorbar(tm, eff, [100 * r["efficiency_se"] for r in part], fmt="o-",
                                color="C3", capsize=3, label="$\\eta$, $c_{min}$: random glider")
            glide = np.array([100 * r["efficiency_glide"] for r in part])
            if np.isfinite(glide).any():
                bottom.errorbar(tm, glide, [100 * r["efficiency_glide_se"] for r in part],
                                fmt="s--", color="C1", mfc="none", capsize=3,
                                label="$\\eta$, $c_{min}$: steady glide")
        top.axhline(0.0, color="k", lw=0.5)
        top.set_title(tau_label(tau))
        bottom.axhspan(0.0, 100.0, color="0.9", lw=0)
        bottom.set_xlabel("memory $t_m$ [s]")
    axes[0][0].set_ylabel("climb rate [m/s] ($\\pm$ SE)")
    axes[1][0].set_ylabel("efficiency $\\eta$ [%] ($\\pm$ SE)")
    # One legend below the panels, so that it hides no data point whatever
    # the climb rates are.
    handles, labels = [], []
    for ax in (axes[0][-1], axes[1][-1]):
        h, lab = ax.get_legend_handles_labels()
        handles += h
        labels += lab
    fig.legend(handles, labels, fontsize=8, loc="upper center", bbox_to_anchor=(0.5, 0.0),
               ncol=len(labels), frameon=False)
    fig.savefig(os.path.join(figs, f"{prefix}_climb.png"), dpi=130, bbox_inches="tight")
    return True


def energy_figure(rows, figs, prefix, t_m=20.0):
    sel = [r for r in rows if r["kind"] == "partial" and abs(r["t_m"] - t_m) < 1e-9]
    if not sel:
        mems = sorted({r["t_m"] for r in rows if r["kind"] == "partial"})
        if not mems:
            return False
        t_m = mems[-1]
        sel = [r for r in rows if r["kind"] == "partial" and abs(r["t_m"] - t_m) < 1e-9]
    sel.sort(key=lambda r: r["tau"])
    x = np.arange(len(sel))
    fig, ax = plt.subplots(figsize=(7, 4.5))
    w = 0.25
    for j, (key, name) in enumerate((("drag_mps", "drag"), ("updraft_mps", "updraft $w_z$"),
                                     ("gust_mps", "gust"))):
        ax.bar(x + (j - 1) * w, [r[key] for r in sel], w, label=name)
    ax.plot(x, [r["energy_gain_mps"] for r in sel], "ko", label="total (energy gain)")
    ax.set_xticks(x, [tau_label(r["tau"]) for r in sel])
    ax.axhline(0.0, color="grey", lw=0.5)
    ax.set_ylabel("mean rate [m/s] (energy height)")
    ax.set_title(f"energy components, partial information $t_m$ = {t_m:g} s")
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.0, 1.0))
    fig.savefig(os.path.join(figs, f"{prefix}_energy.png"), dpi=130, bbox_inches="tight")
    return True


def topview_figure(out, figs, prefix, panels=4, window=100.0):
    picks = []
    for path, tau, kind, t_m, field in series_files(out):
        if kind == "partial" and not math.isinf(tau):
            picks.append((path, tau, t_m, field))
    if not picks:
        return False
    picks.sort(key=lambda p: (-p[2], p[1], p[3]))
    path, tau, t_m, field = picks[0]
    tracks = read_series(path)
    count = min(panels, len(tracks))
    fig, axes = plt.subplots(1, count, figsize=(4.4 * count, 4.4), squeeze=False,
                             constrained_layout=True)
    for ax, (g, a) in zip(axes[0], sorted(tracks.items())):
        # The last part of the flight that fits the window, centred.
        keep = a[a[:, 0] >= a[-1, 0] - 100.0]
        cx, cy = np.median(keep[:, 1]), np.median(keep[:, 2])
        sc = ax.scatter(keep[:, 1], keep[:, 2], c=keep[:, 3], s=3, cmap="viridis")
        ax.set_xlim(cx - window / 2, cx + window / 2)
        ax.set_ylim(cy - window / 2, cy + window / 2)
        ax.set_aspect("equal")
        ax.set_title(f"glider {g}, last 100 s", fontsize=9)
        ax.set_xlabel("x [m]")
        ax.set_ylabel("y [m]")
        fig.colorbar(sc, ax=ax, shrink=0.8, label="z [m]")
    fig.suptitle(f"partial information, $t_m$ = {t_m:g} s, {tau_label(tau)}, field {field}")
    fig.savefig(os.path.join(figs, f"{prefix}_topviews.png"), dpi=130, bbox_inches="tight")
    return True


def main(argv):
    if len(argv) not in (3, 5):
        sys.exit(__doc__)
    out, figs = argv[1], argv[2]
    prefix = argv[4] if len(argv) == 5 and argv[3] == "--prefix" else "study"
    os.makedirs(figs, exist_ok=True)
    rows = read_summary(out)
    made = []
    if altitude_figure(out, figs, prefix):
        made.append("altitude")
    if climb_figure(rows, figs, prefix):
        made.append("climb")
    if energy_figure(rows, figs, prefix):
        made.append("energy")
    if topview_figure(out, figs, prefix):
        made.append("topviews")
    print("wrote", ", ".join(f"{prefix}_{m}.png" for m in made), "to", figs)


if __name__ == "__main__":
    main(sys.argv)
