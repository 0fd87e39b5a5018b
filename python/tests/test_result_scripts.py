"""examples/plots/ablation.py and claims.py, the scripts that turn a sweep's
task files into the ablation table and the checked claims, and
apps/study/paired.py, the paired comparison of two finished sweeps: their
numbers against NumPy on synthetic task files, their verdicts on data built
to pass or fail a claim, and their reading of a real sweep against the study
program's own summary.csv."""

import csv
import importlib.util
import math
import os
import subprocess

import numpy as np
import pytest

SOURCE = os.environ.get("SOARING_SOURCE_DIR",
                        os.path.join(os.path.dirname(__file__), "..", ".."))
HEADER = ["glider", "climb_mps", "energy_gain_mps", "drag_mps", "updraft_mps", "gust_mps"]


def _load(name, folder=("examples", "plots")):
    path = os.path.join(SOURCE, *folder, f"{name}.py")
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


claims = _load("claims")
ablation = _load("ablation")
paired = _load("paired", ("apps", "study"))


def _task_id(tau, kind, t_m, field):
    t = "frozen" if math.isinf(tau) else f"tau{tau:g}"
    return f"{t}_{kind}" + (f"_tm{t_m:g}" if t_m else "") + f"_f{field}"


def _write(out, tau, kind, t_m, field, climbs, updraft=None, gust=None):
    os.makedirs(os.path.join(out, "tasks"), exist_ok=True)
    with open(os.path.join(out, "tasks", _task_id(tau, kind, t_m, field) + ".csv"), "w") as f:
        w = csv.writer(f)
        w.writerow(HEADER)
        for g, c in enumerate(climbs):
            u = c + 0.8 if updraft is None else updraft[g]
            s = 0.1 if gust is None else gust[g]
            w.writerow([g, repr(c), repr(c), repr(-0.8), repr(u), repr(s)])


def _cells(rng, fields=3, gliders=5):
    """Climb rates per (tau, kind, t_m) and field, built so that every claim holds:
    partial climbs (0.3 m/s at t_m >= 10 s, more in the frozen field), the climb
    rises with tau_c, memory helps from 2 to 10 s and not beyond, full is 0.5 m/s
    above, random 0.8 m/s below. A per-(field, glider) offset is shared by all
    cells (as the same fields and starts would be), plus small independent noise."""
    offset = rng.normal(0, 0.3, (fields, gliders))
    means = {}
    for tau, lift in ((16.0, 0.0), (math.inf, 0.4)):
        means[(tau, "random", 0.0)] = -0.8
        means[(tau, "full", 0.0)] = 0.8 + lift
        for t_m, m in ((2.0, 0.0), (10.0, 0.3), (25.0, 0.3)):
            means[(tau, "partial", t_m)] = m + lift
    return {k: m + offset + rng.normal(0, 0.01, offset.shape) for k, m in means.items()}


def _write_cells(out, cells):
    for (tau, kind, t_m), climbs in cells.items():
        for field, row in enumerate(climbs):
            _write(out, tau, kind, t_m, field, list(row))


def test_claims_numbers_are_numpy_means_and_standard_errors(tmp_path):
    cells = _cells(np.random.default_rng(1))
    _write_cells(tmp_path, cells)
    read = claims.read_tasks(str(tmp_path))
    key = (16.0, "partial", 10.0)
    values = cells[key]
    s = claims.cell(read, key)
    # Oracle: NumPy over the same values; only the summation order differs (1e-12).
    assert s.n == values.size and s.fields == values.shape[0]
    assert s.mean == pytest.approx(values.mean(), rel=1e-12)
    assert s.se == pytest.approx(values.std(ddof=1) / math.sqrt(values.size), rel=1e-12)
    field_means = values.mean(axis=1)
    assert s.field_se == pytest.approx(field_means.std(ddof=1) / math.sqrt(field_means.size),
                                       rel=1e-12)
    # A paired difference is the statistic of the elementwise differences.
    d = claims.diff(read, (16.0, "full", 0.0), key)
    diffs = cells[(16.0, "full", 0.0)] - values
    assert d.mean == pytest.approx(diffs.mean(), rel=1e-12)
    assert d.se == pytest.approx(diffs.std(ddof=1) / math.sqrt(diffs.size), rel=1e-12)
    # The shared offset cancels in the pairing: the paired SE is the noise's
    # (0.01 sqrt(2) / sqrt(15) ~ 0.004), far below the cells' own (~0.08).
    assert d.se < 0.2 * s.se


def _verdicts(text):
    return [line for line in text.splitlines() if line.startswith("Verdict:")]


def test_claims_verdicts_follow_the_data(tmp_path, capsys):
    cells = _cells(np.random.default_rng(2))
    good = tmp_path / "good"
    _write_cells(good, cells)
    assert claims.main([str(good), "--energy-memory", "10", "--out", str(tmp_path / "c.md")]) == 0
    text = capsys.readouterr().out
    assert open(tmp_path / "c.md").read() == text
    verdicts = _verdicts(text)
    assert len(verdicts) == 5
    assert all("**supported**" in v for v in verdicts), verdicts

    # Break two claims: full below every partial cell at tau_c = 16 s; memory still
    # helping past 10 s in the frozen field.
    bad = tmp_path / "bad"
    cells[(16.0, "full", 0.0)] = cells[(16.0, "partial", 2.0)] - 0.2
    cells[(math.inf, "partial", 25.0)] = cells[(math.inf, "partial", 10.0)] + 0.3
    _write_cells(bad, cells)
    assert claims.main([str(bad), "--energy-memory", "10"]) == 0
    verdicts = _verdicts(capsys.readouterr().out)
    assert "**supported**" in verdicts[0] and "**supported**" in verdicts[1]
    assert "partly supported** (1 of 2)" in verdicts[2]   # memory: only tau_c = 16 s saturates
    assert "partly supported** (3 of 6)" in verdicts[3]   # full: all of tau_c = 16 s fail
    assert "**supported**" in verdicts[4]


def test_ablation_table_is_the_paired_change(tmp_path, capsys):
    rng = np.random.default_rng(3)
    base = _cells(rng, fields=2, gliders=10)
    shift = rng.normal(0.05, 0.02, (2, 10))
    _write_cells(tmp_path / "baseline", base)
    _write_cells(tmp_path / "n32", {k: v + shift for k, v in base.items() if k[1] != "random"})
    # full-scalar is paired with the baseline's full.
    _write(tmp_path / "full-scalar", 16.0, "full-scalar", 0.0, 0, list(base[(16.0, "full", 0.0)][0] - 1.0))
    assert ablation.main([str(tmp_path)]) == 0
    # Two markdown tables: the paired changes, then each row's own climb rate.
    tables = [[line for line in block.splitlines() if line.startswith("|")]
              for block in capsys.readouterr().out.split("\n\n") if block.startswith("|")]
    assert len(tables) == 2
    header = [c.strip() for c in tables[0][0].strip("|").split("|")]
    rows, own = ({r.split("|")[1].strip(): [c.strip() for c in r.strip("|").split("|")[1:]]
                  for r in t[2:]} for t in tables)
    n32 = rows["N = 32"]
    i = header.index("tau 16, partial 10 s") - 1
    d = shift.ravel()
    # Each entry is "+mean ± SE" rounded to 3 decimals: compare at that rounding.
    assert n32[i] == f"{d.mean():+.3f} ± {d.std(ddof=1) / math.sqrt(d.size):.3f}"
    assert n32[header.index("frozen, random") - 1] == ""  # not run in that row
    full = header.index("tau 16, full") - 1
    assert rows["full information: ScalarDecay"][full] == "-1.000 ± 0.000 (n = 10)"
    # The second table: the row's own mean and SE over its gliders, not the change.
    v = (base[(16.0, "partial", 10.0)] + shift).ravel()
    assert own["N = 32"][i] == f"{v.mean():+.3f} ± {v.std(ddof=1) / math.sqrt(v.size):.3f}"
    b = base[(16.0, "partial", 10.0)].ravel()
    assert own["baseline"][i] == f"{b.mean():+.3f} ± {b.std(ddof=1) / math.sqrt(b.size):.3f}"
    assert own["full information: ScalarDecay"][full].endswith("(n = 10)")


def _write_gliders(path, rows):
    """A gliders.csv as the study program writes it, from (tau, kind, t_m, field,
    glider, climb, updraft) tuples."""
    os.makedirs(path, exist_ok=True)
    with open(os.path.join(path, "gliders.csv"), "w") as f:
        w = csv.writer(f)
        w.writerow(["tau_c_s", "kind", "t_m_s", "memory", "field", "glider", "climb_mps",
                    "energy_gain_mps", "drag_mps", "updraft_mps", "gust_mps"])
        for tau, kind, t_m, field, glider, climb, updraft in rows:
            w.writerow([tau, kind, t_m, int(2 * t_m), field, glider, repr(climb), repr(climb),
                        repr(-0.8), repr(updraft), repr(0.1)])


def test_paired_is_the_mean_and_se_of_per_glider_differences(tmp_path, capsys):
    rng = np.random.default_rng(5)
    keys = [(tau, kind, t_m, f, g) for tau, kind, t_m in (("16", "partial", "10"), ("inf", "full", "0"))
            for f in range(2) for g in range(6)]
    a = rng.normal(0.2, 0.3, len(keys))
    b = a + rng.normal(-0.1, 0.05, len(keys))
    ua, ub = rng.uniform(0.5, 1.5, len(keys)), rng.uniform(0.2, 0.8, len(keys))
    _write_gliders(tmp_path / "a", [k + (x, u) for k, x, u in zip(keys, a, ua)])
    # Run B lacks one glider of the frozen cell: only the gliders in both are paired.
    _write_gliders(tmp_path / "b", [k + (x, u) for k, x, u in zip(keys[:-1], b, ub)])
    for column, va, vb in (("climb_mps", a, b), ("updraft_mps", ua, ub)):
        paired.main(["--column", column, str(tmp_path / "a"), str(tmp_path / "b")])
        lines = capsys.readouterr().out.splitlines()
        assert lines[0].split("|")[5].strip() == f"{column} A"
        rows = {tuple(c.strip() for c in r.strip("|").split("|")[:2]): [c.strip() for c in r.strip("|").split("|")]
                for r in lines[2:]}
        assert set(rows) == {("16 s", "partial"), ("frozen", "full")}
        for cell, sl in ((("16 s", "partial"), slice(0, 12)), (("frozen", "full"), slice(12, 23))):
            x, y = va[sl], vb[sl]
            d = y - x
            se = d.std(ddof=1) / math.sqrt(d.size)
            # Printed at 3 decimals (2 for the ratio and the z-score): compare at that rounding.
            assert rows[cell][3:] == [str(d.size), f"{x.mean():.3f}", f"{y.mean():.3f}",
                                      f"{y.mean() / x.mean():.2f}", f"{d.mean():+.3f}", f"{se:.3f}",
                                      f"{d.mean() / se:+.2f}"]
    with pytest.raises(SystemExit, match="allowed: climb_mps"):
        paired.main(["--column", "climb", str(tmp_path / "a"), str(tmp_path / "b")])
    with pytest.raises(SystemExit, match="has no gliders.csv"):
        paired.main([str(tmp_path / "a"), str(tmp_path / "missing")])


def test_claims_reads_a_real_sweep_as_the_study_summarises_it(tmp_path):
    program = os.environ.get("SOARING_STUDY_PROGRAM")
    if not program or not os.path.exists(program):
        pytest.skip("SOARING_STUDY_PROGRAM is not set (run the tests through ctest)")
    out = tmp_path / "sweep"
    subprocess.run([program, "--n", "8", "--gliders", "3", "--fields", "2", "--duration", "12",
                    "--t0", "4", "--t1", "12", "--playouts", "40", "--depth", "4",
                    "--tau-c", "16,inf", "--memory", "2", "--kinds", "random,partial,full",
                    "--seed", "5", "--threads", "1", "--series", "false", "--out", str(out)],
                   check=True, capture_output=True)
    from_tasks = claims.read_tasks(str(out))
    from_gliders = claims.read_gliders_csv(str(out / "gliders.csv"))
    assert from_tasks == from_gliders  # the same numbers from either file
    with open(out / "summary.csv") as f:
        summary = list(csv.DictReader(f))
    assert len(summary) == len(from_tasks) == 6
    for row in summary:
        tau = math.inf if row["tau_c_s"] in ("inf", "frozen") else float(row["tau_c_s"])
        s = claims.cell(from_tasks, (tau, row["kind"], float(row["t_m_s"] or 0)))
        # The program's mean and SE of the same six gliders (summation order: 1e-12).
        assert s.n == int(row["gliders"])
        assert s.mean == pytest.approx(float(row["climb_mps"]), rel=1e-12, abs=1e-15)
        assert s.se == pytest.approx(float(row["climb_se_mps"]), rel=1e-10)
