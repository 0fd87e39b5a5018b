#!/usr/bin/env python3
"""Render the output of examples/polar.

usage: polar.py <polar.csv> <out.png>
writes the still-air polars: sink rate against airspeed of the Glider (its
straight glide and steady turns, c_L = 1) and of the Sailplane (every lift
level, straight and in a turn), with the sailplane's best glide (tangent from
the origin) and minimum sink marked.
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def main(path, out):
    rows = list(csv.DictReader(open(path)))

    def pick(model, straight):
        sel = [r for r in rows if r["model"] == model and (float(r["bank_deg"]) == 0) == straight]
        return sel, np.array([float(r["airspeed_mps"]) for r in sel]), np.array(
            [float(r["sink_mps"]) for r in sel])

    fig, ax = plt.subplots(figsize=(7.6, 4.8))
    g0, gv0, gs0 = pick("glider", True)
    gt, gvt, gst = pick("glider", False)
    ax.plot(gv0, gs0, "ks", ms=7, label="Glider, straight (c_L = 1, c_D = 1/15)")
    ax.plot(gvt, gst, "o--", color="0.45", ms=5, label="Glider, steady turns")
    for r, v, s in zip(gt, gvt, gst):
        ax.annotate(f"{float(r['bank_deg']):.0f}°", (v, s), textcoords="offset points",
                    xytext=(6, -3), fontsize=8, color="0.35")

    s0, sv0, ss0 = pick("sailplane", True)
    st, svt, sst = pick("sailplane", False)
    bank = float(st[0]["bank_deg"]) if st else 0.0
    ax.plot(sv0, ss0, "o-", color="tab:blue", ms=4, label="Sailplane, straight")
    ax.plot(svt, sst, "o-", color="tab:orange", ms=4, label=f"Sailplane, {bank:.0f}° bank")
    for r, v, s in zip(s0, sv0, ss0):
        cl = float(r["lift_coefficient"])
        if any(abs(cl - c) < 1e-6 for c in (0.4, 0.6, 0.8, 1.0, 1.4)):
            ax.annotate(f"c_L {cl:.1f}", (v, s), textcoords="offset points", xytext=(0, 7),
                        ha="center", fontsize=7, color="tab:blue")
    # Best glide: the tangent from the origin touches the level of largest V/sink.
    ratio = np.sqrt(sv0**2 - ss0**2) / ss0
    b = int(np.argmax(ratio))
    vmax = max(sv0.max(), svt.max() if len(svt) else 0.0, gv0.max()) * 1.04
    ax.plot([0, vmax], [0, vmax * ss0[b] / sv0[b]], ":", color="tab:blue", lw=1)
    cl_b = float(s0[b]["lift_coefficient"])
    ax.annotate(f"best glide {ratio[b]:.1f} at {sv0[b]:.1f} m/s (c_L {cl_b:.1f})",
                (sv0[b], ss0[b]), textcoords="offset points", xytext=(40, 22), fontsize=8,
                color="tab:blue", arrowprops=dict(arrowstyle="-", color="tab:blue", lw=0.6))
    m = int(np.argmin(ss0))
    cl_m = float(s0[m]["lift_coefficient"])
    ax.annotate(f"min sink {ss0[m]:.2f} m/s at {sv0[m]:.1f} m/s (c_L {cl_m:.1f})",
                (sv0[m], ss0[m]), textcoords="offset points", xytext=(-40, 26), ha="right",
                fontsize=8, color="tab:blue",
                arrowprops=dict(arrowstyle="-", color="tab:blue", lw=0.6))

    ax.set_xlim(0, vmax)
    ax.set_ylim(max(gst.max(), sst.max(), ss0.max()) * 1.15, 0)  # sink downwards
    ax.set_xlabel("airspeed [m/s]")
    ax.set_ylabel("sink rate [m/s]")
    ax.set_title("Still-air polars (steady flight, RK4; closed forms agree)")
    ax.grid(alpha=0.3)
    ax.legend(loc="lower left", fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=130)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
