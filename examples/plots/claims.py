#!/usr/bin/env python3
"""The study's qualitative claims, checked against a sweep's task files.

usage: claims.py <study out dir> [--energy-memory T_M] [--out claims.md]

Reads <out>/tasks/<id>.csv (written by the study program as tasks finish, so
a sweep in progress can be checked; the cells' glider counts are printed), or
<out>/gliders.csv of a finished sweep without task files, and
writes markdown: one section per claim with the numbers it rests on and a
verdict by the rule stated in the section.

Standard errors. Every number is a mean over gliders. "SE" is the standard
error over the gliders (as in the study's tables: SD / sqrt(n)); but the
gliders of one field share it, so they are not independent; the field SE,
the standard error of the field means (SD of the per-field means /
sqrt(number of fields)), accounts for that but is itself uncertain with few
fields (one degree of freedom with two). The verdicts use the larger of the
two, "the verdict SE". Differences between two
cells are paired: the cells fly the same fields and the same starts (field
k's seed and glider g's start depend only on the seed, k and g, not on tau_c,
the kind or the memory), so a difference is the mean over the common
(field, glider) pairs of (a - b), and its SEs are those of the paired
differences. A claim "x > 0" holds when x > 2 verdict SE, "x ~ 0" when
|x| < 2 verdict SE.
"""
import csv
import glob
import math
import os
import re
import sys
from collections import defaultdict

ID = re.compile(r"^(frozen|tau([0-9.eE+-]+))_([a-z][a-z0-9-]*)(?:_tm([0-9.eE+-]+))?_f([0-9]+)$")
COLUMNS = ("climb_mps", "energy_gain_mps", "drag_mps", "updraft_mps", "gust_mps")


def read_gliders_csv(path):
    """The same from a finished sweep's gliders.csv."""
    cells = defaultdict(dict)
    with open(path) as f:
        for row in csv.DictReader(f):
            tau = math.inf if row["tau_c_s"] in ("inf", "frozen") else float(row["tau_c_s"])
            key = (tau, row["kind"], float(row["t_m_s"] or 0))
            cells[key][(int(row["field"]), int(row["glider"]))] = {c: float(row[c]) for c in COLUMNS}
    return cells


def read_tasks(out):
    """{(tau, kind, t_m): {(field, glider): {column: value}}} from out/tasks/<id>.csv,
    or from out/gliders.csv when there are no task files."""
    if not glob.glob(os.path.join(out, "tasks", "*.csv")) and \
            os.path.exists(os.path.join(out, "gliders.csv")):
        return read_gliders_csv(os.path.join(out, "gliders.csv"))
    cells = defaultdict(dict)
    for path in glob.glob(os.path.join(out, "tasks", "*.csv")):
        name = os.path.basename(path)[:-4]
        m = ID.match(name)
        if not m or name.endswith(".series"):
            continue
        tau = math.inf if m.group(1) == "frozen" else float(m.group(2))
        t_m = float(m.group(4)) if m.group(4) else 0.0
        field = int(m.group(5))
        with open(path) as f:
            for row in csv.DictReader(f):
                cells[(tau, m.group(3), t_m)][(field, int(row["glider"]))] = {
                    c: float(row[c]) for c in COLUMNS}
    return cells


class Stat:
    """Mean of per-glider values keyed by (field, glider), with the glider SE and the field SE."""

    def __init__(self, values):
        self.n = len(values)
        vals = list(values.values())
        self.mean = sum(vals) / self.n if self.n else math.nan
        self.se = _se(vals)
        by_field = defaultdict(list)
        for (field, _), v in values.items():
            by_field[field].append(v)
        self.fields = len(by_field)
        self.field_se = _se([sum(v) / len(v) for v in by_field.values()])

    @property
    def verdict_se(self):
        return max(v for v in (self.se, self.field_se, 0.0) if not math.isnan(v))

    def positive(self):
        return self.n > 1 and self.mean > 2 * self.verdict_se

    def null(self):
        return self.n > 1 and abs(self.mean) < 2 * self.verdict_se

    def text(self):
        if not self.n:
            return "n/a"
        return (f"{self.mean:+.3f} ± {self.se:.3f} (field SE {self.field_se:.3f}; "
                f"{self.fields} × {self.n // max(self.fields, 1)})")


def _se(vals):
    n = len(vals)
    if n < 2:
        return math.nan
    m = sum(vals) / n
    return math.sqrt(sum((v - m) ** 2 for v in vals) / (n - 1) / n)


def cell(cells, key, column="climb_mps"):
    return Stat({k: v[column] for k, v in cells.get(key, {}).items()})


def diff(cells, a, b, column="climb_mps"):
    """Paired difference a - b over the (field, glider) pairs both cells have."""
    ca, cb = cells.get(a, {}), cells.get(b, {})
    return Stat({k: ca[k][column] - cb[k][column] for k in ca if k in cb})


def tau_name(tau):
    return "frozen" if math.isinf(tau) else f"{tau:g} s"


def verdict(hits, total):
    if total == 0:
        return "**not checkable yet** (no cells)"
    if hits == total:
        return f"**supported** ({hits} of {total})"
    if hits == 0:
        return f"**not supported** (0 of {total})"
    return f"**partly supported** ({hits} of {total})"


def main(argv):
    if not argv:
        print(__doc__)
        return 2
    out, energy_memory, out_file = argv[0], 20.0, None
    i = 1
    while i < len(argv):
        if argv[i] == "--energy-memory":
            energy_memory = float(argv[i + 1])
            i += 2
        elif argv[i] == "--out":
            out_file = argv[i + 1]
            i += 2
        else:
            print(f"claims.py: unknown argument {argv[i]}", file=sys.stderr)
            return 2
    cells = read_tasks(out)
    if not cells:
        print(f"claims.py: no finished tasks in {os.path.join(out, 'tasks')}", file=sys.stderr)
        return 1
    taus = sorted({k[0] for k in cells})
    dynamic = [t for t in taus if not math.isinf(t)]
    memories = sorted({k[2] for k in cells if k[1] == "partial"})
    lines = [f"Checked from the {sum(len(v) for v in cells.values())} gliders of "
             f"{len(cells)} cells in `{out}`. Values: mean ± glider SE (field SE; "
             "fields × gliders per field), climb rates in m/s.", ""]

    # 1. Partial information climbs in a frozen field and at long tau_c.
    long_taus = [t for t in taus if math.isinf(t)] + dynamic[-1:]
    lines += ["### Partial information climbs in a frozen field and at long tau_c", "",
              "Rule: the partial-information climb rate > 2 verdict SE, for t_m >= 10 s, "
              "in the frozen field and at the longest tau_c run.", "",
              "| tau_c | t_m | climb rate |", "| --- | ---: | --- |"]
    hits = total = 0
    for tau in long_taus:
        for t_m in memories:
            s = cell(cells, (tau, "partial", t_m))
            if not s.n:
                continue
            lines.append(f"| {tau_name(tau)} | {t_m:g} s | {s.text()} |")
            if t_m >= 10:
                total += 1
                hits += s.positive()
    lines += ["", "Verdict: " + verdict(hits, total), ""]

    # 2. Climb rate rises with tau_c.
    lines += ["### The climb rate rises with tau_c", "",
              "Rule: per memory, the paired change from the shortest to the longest "
              "tau_c run (the frozen field, if run) > 2 verdict SE; the climb rate at each tau_c is listed.", "",
              "| t_m | " + " | ".join(tau_name(t) for t in taus) +
              " | change shortest to longest tau_c |",
              "| --- |" + " ---: |" * (len(taus) + 1)]
    hits = total = 0
    for t_m in memories:
        row = [cell(cells, (t, "partial", t_m)) for t in taus]
        change = Stat({})
        if len(taus) >= 2:
            change = diff(cells, (taus[-1], "partial", t_m), (taus[0], "partial", t_m))
        lines.append(f"| {t_m:g} s | " + " | ".join(
            f"{s.mean:+.3f} ± {s.se:.3f}" if s.n else "" for s in row) +
            f" | {change.text()} |")
        if change.n:
            total += 1
            hits += change.positive()
    lines += ["", "Verdict: " + verdict(hits, total), ""]

    # 3. Memory helps up to about 10 s and then saturates.
    lines += ["### Memory helps up to about 10 s and then saturates", "",
              "Rule: per tau_c, the paired change from the shortest memory to t_m = 10 s "
              "> 2 verdict SE, and the change from 10 s to the longest memory ~ 0 "
              "(within 2 verdict SE).", "",
              "| tau_c | shortest memory to 10 s | 10 s to longest memory |",
              "| --- | --- | --- |"]
    hits = total = 0
    if 10.0 in memories and memories[0] < 10 and memories[-1] > 10:
        for tau in taus:
            up = diff(cells, (tau, "partial", 10.0), (tau, "partial", memories[0]))
            flat = diff(cells, (tau, "partial", memories[-1]), (tau, "partial", 10.0))
            if not (up.n and flat.n):
                continue
            lines.append(f"| {tau_name(tau)} | {up.text()} | {flat.text()} |")
            total += 1
            hits += up.positive() and flat.null()
    if total:
        lines += ["", f"(memories {memories[0]:g} s, 10 s and {memories[-1]:g} s)"]
    lines += ["", "Verdict: " + verdict(hits, total), ""]

    # 4. Full information bounds partial from above everywhere.
    lines += ["### Full information bounds partial information from above", "",
              "Rule: in every cell, the paired difference full - partial > 2 verdict SE.", "",
              "| tau_c | " + " | ".join(f"t_m = {t:g} s" for t in memories) + " |",
              "| --- |" + " ---: |" * len(memories)]
    hits = total = 0
    for tau in taus:
        entries = []
        for t_m in memories:
            d = diff(cells, (tau, "full", 0.0), (tau, "partial", t_m))
            entries.append(f"{d.mean:+.3f} ± {d.verdict_se:.3f}" if d.n else "")
            if d.n:
                total += 1
                hits += d.positive()
        lines.append(f"| {tau_name(tau)} | " + " | ".join(entries) + " |")
    lines += ["", "(full - partial, ± verdict SE)", "", "Verdict: " + verdict(hits, total), ""]

    # 5. The updraft term carries most of the gain.
    lines += [f"### The updraft term carries the gain (partial information, t_m = {energy_memory:g} s)",
              "", "Rule: per tau_c, the updraft term (the integral of w_z) > 2 verdict SE and "
              "larger than the gust term (paired, > 2 verdict SE).", "",
              "| tau_c | energy gain | drag | updraft | gust | updraft - gust |",
              "| --- | ---: | ---: | ---: | ---: | ---: |"]
    hits = total = 0
    for tau in taus:
        key = (tau, "partial", energy_memory)
        if key not in cells:
            continue
        parts = [cell(cells, key, c) for c in COLUMNS[1:]]
        lead = Stat({k: v["updraft_mps"] - v["gust_mps"] for k, v in cells[key].items()})
        lines.append(f"| {tau_name(tau)} | " + " | ".join(
            f"{s.mean:+.3f} ± {s.verdict_se:.3f}" for s in parts + [lead]) + " |")
        total += 1
        hits += parts[2].positive() and lead.positive()
    lines += ["", "(m/s of energy height, ± verdict SE)", "", "Verdict: " + verdict(hits, total), ""]

    text = "\n".join(lines)
    sys.stdout.write(text)
    if out_file:
        with open(out_file, "w") as f:
            f.write(text)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
