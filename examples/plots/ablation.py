#!/usr/bin/env python3
"""The ablation table: every row's change of every cell against the baseline.

usage: ablation.py <ablation dir> [--baseline NAME] [--out table.md]

<ablation dir> holds one study output directory per row (baseline/,
reference/, n32/, ...; each with tasks/<id>.csv, written by the study
program). For every row and every cell (tau_c, kind, t_m) present in both the
row and the baseline, the change of the climb rate is the mean over the
gliders flown in both of (row - baseline), with its standard error SD / sqrt(n)
of those paired differences: the same fields and starts (the same seed, field
and glider index), so the field-to-field scatter shared by both cancels. The
kinds full-scalar and partial-lattice are compared with full and partial.
The first row of that table is the baseline's own climb rate. A second
table gives every row's own climb rate per cell (mean ± SE over its
gliders), from which a reader sees whether a change moves a conclusion (a
sign, an ordering) and not only a number. Rows without finished tasks are
skipped; a cell is marked with the number of pairs (or gliders) when it has
fewer than the baseline. Markdown on stdout (and into --out).
"""
import math
import os
import sys
from collections import defaultdict

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from claims import read_tasks  # noqa: E402  (the task files' reader, shared)

BASE_KIND = {"full-scalar": "full", "partial-lattice": "partial", "partial-se": "partial"}
# Row order and labels of the table (the others follow alphabetically).
ROWS = [
    ("replay", "replay: other planner noise"),
    ("reference", "preset reference"),
    ("playouts2000", "2000 playouts"),
    ("full-scalar", "full information: ScalarDecay"),
    ("lattice-kernel", "partial prior: LatticeKernel"),
    ("n32", "N = 32"),
    ("n128", "N = 128"),
    ("euler-maruyama", "field by Euler-Maruyama"),
    ("most-visited", "move: most visited"),
    ("reuse-subtree", "subtree reuse"),
    ("tree-proportional", "tree policy: proportional"),
    ("tree-flt-min", "tree policy: proportional, FLT_MIN start"),
]


def read_gliders(out):
    """{(tau, kind, t_m, field, glider): climb} from out/tasks/<id>.csv (claims.read_tasks),
    with full-scalar and partial-lattice named as the kinds they are paired with."""
    return {(tau, BASE_KIND.get(kind, kind), t_m, field, glider): v["climb_mps"]
            for (tau, kind, t_m), gliders in read_tasks(out).items()
            for (field, glider), v in gliders.items()}


def mean_se(values):
    n = len(values)
    m = sum(values) / n
    if n < 2:
        return m, math.nan
    var = sum((v - m) ** 2 for v in values) / (n - 1)
    return m, math.sqrt(var / n)


def cell_name(tau, kind, t_m):
    t = "frozen" if math.isinf(tau) else f"tau {tau:g}"
    return f"{t}, {kind}" + (f" {t_m:g} s" if kind == "partial" else "")


def main(argv):
    if len(argv) < 1:
        print(__doc__)
        return 2
    root = argv[0]
    baseline_name, out_file = "baseline", None
    i = 1
    while i < len(argv):
        if argv[i] == "--baseline":
            baseline_name = argv[i + 1]
            i += 2
        elif argv[i] == "--out":
            out_file = argv[i + 1]
            i += 2
        else:
            print(f"ablation.py: unknown argument {argv[i]}", file=sys.stderr)
            return 2
    base = read_gliders(os.path.join(root, baseline_name))
    if not base:
        print(f"ablation.py: no finished tasks in {os.path.join(root, baseline_name)}",
              file=sys.stderr)
        return 1
    cells = sorted({k[:3] for k in base}, key=lambda c: (not math.isinf(c[0]), c[0],
                                                         c[1] != "random", c[1] == "full", c[2]))
    labels = dict(ROWS)
    names = [r for r, _ in ROWS if r != baseline_name] + sorted(
        d for d in os.listdir(root)
        if os.path.isdir(os.path.join(root, d)) and d != baseline_name and d not in labels)
    header = ["| row | " + " | ".join(cell_name(*c) for c in cells) + " |",
              "| --- |" + " ---: |" * len(cells)]
    by_cell = defaultdict(list)
    for k, v in base.items():
        by_cell[k[:3]].append(v)

    def entry(values, c):
        if not values:
            return ""
        m, se = mean_se(values)
        mark = "" if len(values) == len(by_cell[c]) else f" (n = {len(values)})"
        return f"{m:+.3f} ± {se:.3f}{mark}"

    base_cells = " | ".join(entry(by_cell[c], c) for c in cells) + " |"
    changes = header + [f"| baseline (m/s) | {base_cells}"]
    absolute = header + [f"| baseline | {base_cells}"]
    for name in names:
        path = os.path.join(root, name)
        if not os.path.isdir(path):
            continue
        row = read_gliders(path)
        if not row:
            continue
        label = labels.get(name, name)
        changes.append(f"| {label} | " + " | ".join(
            entry([row[k] - base[k] for k in base if k[:3] == c and k in row], c)
            for c in cells) + " |")
        absolute.append(f"| {label} | " + " | ".join(
            entry([v for k, v in row.items() if k[:3] == c], c) for c in cells) + " |")
    text = ("Change of the climb rate against the baseline [m/s], mean ± SE of the "
            "paired differences (the baseline row: its climb rate):\n\n"
            + "\n".join(changes)
            + "\n\nClimb rate of each row [m/s], mean ± SE over its gliders:\n\n"
            + "\n".join(absolute) + "\n")
    sys.stdout.write(text)
    if out_file:
        with open(out_file, "w") as f:
            f.write(text)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
