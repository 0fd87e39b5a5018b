#!/usr/bin/env python3
"""Paired comparison of two study runs over the same fields and starts.

usage: paired.py <run A dir> <run B dir>

Both directories are outputs of apps/study with the same configuration
apart from the planner (same seed, fields, gliders, kinds). For every glider
kind and memory present in both, prints the mean climb rate of A and of B,
the mean and standard error of the per-glider difference B - A, and the
difference in units of that standard error, as a Markdown table.
"""
import csv
import math
import os
import sys


def read(path):
    rows = {}
    with open(os.path.join(path, "gliders.csv"), newline="") as f:
        for r in csv.DictReader(f):
            key = (r["tau_c_s"], r["kind"], r["t_m_s"], r["field"], r["glider"])
            rows[key] = float(r["climb_mps"])
    return rows


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    a, b = read(sys.argv[1]), read(sys.argv[2])
    common = sorted(set(a) & set(b))
    if not common:
        sys.exit("paired.py: the two runs share no glider")
    groups = {}
    for k in common:
        groups.setdefault(k[:3], []).append(k)
    print("| tau_c | kind | t_m | gliders | climb A [m/s] | climb B [m/s] "
          "| mean B - A [m/s] | SE of B - A | (B - A) / SE |")
    print("| --- | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: |")
    for (tau, kind, tm), keys in sorted(groups.items()):
        n = len(keys)
        ca = [a[k] for k in keys]
        cb = [b[k] for k in keys]
        d = [y - x for x, y in zip(ca, cb)]
        mean = sum(d) / n
        se = math.sqrt(sum((x - mean) ** 2 for x in d) / (n - 1) / n) if n > 1 else float("nan")
        z = mean / se if se > 0 else float("nan")
        tau_text = "frozen" if tau in ("inf", "frozen") else tau + " s"
        print(f"| {tau_text} | {kind} | {tm} | {n} | {sum(ca) / n:.3f} | {sum(cb) / n:.3f} "
              f"| {mean:+.3f} | {se:.3f} | {z:+.2f} |")


if __name__ == "__main__":
    main()
