#!/usr/bin/env python3
"""Paired comparison of two study runs over the same fields and starts.

usage: paired.py [--column NAME] <run A dir> <run B dir>

Both directories are outputs of apps/study whose gliders fly the same fields
from the same starts (same seed, fields and gliders per field), differing in
one setting: the planner, the wind amplitude, ... For every glider kind and
memory present in both, prints the mean of the column over the gliders of A
and of B, their ratio B / A, the mean and standard error of the per-glider
difference B - A, and the difference in units of that standard error, as a
Markdown table.

--column picks the per-glider quantity of gliders.csv to compare, in m/s:
climb_mps (the default), energy_gain_mps, drag_mps, updraft_mps or gust_mps.
"""
import os
import sys

# gliders.csv's reader, its columns and the SE are those of the claims check.
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..",
                                "examples", "plots"))
from claims import COLUMNS, _se, read_gliders_csv, tau_name  # noqa: E402


def read(path, column):
    """{(tau, kind, t_m, field, glider): value of the column} from path/gliders.csv."""
    return {cell + glider: values[column]
            for cell, gliders in read_gliders_csv(os.path.join(path, "gliders.csv")).items()
            for glider, values in gliders.items()}


def table(a, b, column):
    """The Markdown table of the paired comparison of two runs' {key: value}."""
    common = sorted(set(a) & set(b))
    if not common:
        sys.exit("paired.py: the two runs share no glider")
    groups = {}
    for k in common:
        groups.setdefault(k[:3], []).append(k)
    lines = [f"| tau_c | kind | t_m | gliders | {column} A | {column} B | B / A "
             "| mean B - A [m/s] | SE of B - A | (B - A) / SE |",
             "| --- | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |"]
    for (tau, kind, tm), keys in sorted(groups.items()):
        n = len(keys)
        ma = sum(a[k] for k in keys) / n
        mb = sum(b[k] for k in keys) / n
        d = [b[k] - a[k] for k in keys]
        mean = sum(d) / n
        se = _se(d)
        z = mean / se if se > 0 else float("nan")
        ratio = mb / ma if ma != 0 else float("nan")
        lines.append(f"| {tau_name(tau)} | {kind} | {tm:g} | {n} | {ma:.3f} | {mb:.3f} | {ratio:.2f} "
                     f"| {mean:+.3f} | {se:.3f} | {z:+.2f} |")
    return "\n".join(lines)


def main(argv):
    column = "climb_mps"
    if len(argv) == 4 and argv[0] == "--column":
        column, argv = argv[1], argv[2:]
    if len(argv) != 2:
        sys.exit(__doc__)
    if column not in COLUMNS:
        sys.exit(f"paired.py: --column is {column!r}; allowed: {', '.join(COLUMNS)}")
    for run in argv:
        if not os.path.isfile(os.path.join(run, "gliders.csv")):
            sys.exit(f"paired.py: {run} has no gliders.csv (the study program writes it "
                     "when the sweep has finished)")
    print(table(read(argv[0], column), read(argv[1], column), column))


if __name__ == "__main__":
    main(sys.argv[1:])
