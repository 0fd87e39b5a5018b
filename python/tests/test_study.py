"""soaring.study: the study driver from Python against the C++ `study` program
(its path in SOARING_STUDY_PROGRAM): the same files byte for byte for the same
keys; the summary's climb rate against the mean of gliders.csv; a run stopped
and resumed; bad keys raise InvalidArgument with the program's message."""

import math
import os
import subprocess

import numpy as np
import pytest

import soaring
import soaring.study

# A tiny sweep (the study program tests' size): N = 8, 2 tau_c x (random,
# partial t_m = 2 s, full) x 2 fields of 2 gliders, 12 s with the fit 4-12 s.
TINY = dict(n=8, gliders=2, fields=2, duration=12, t0=4, t1=12, playouts=40, depth=4,
            tau_c=[16, math.inf], memory=[2], kinds=["random", "partial", "full"], seed=3,
            threads=1)
TINY_FLAGS = ["--n", "8", "--gliders", "2", "--fields", "2", "--duration", "12", "--t0", "4",
              "--t1", "12", "--playouts", "40", "--depth", "4", "--tau-c", "16,inf",
              "--memory", "2", "--kinds", "random,partial,full", "--seed", "3",
              "--threads", "1"]


def _program():
    path = os.environ.get("SOARING_STUDY_PROGRAM")
    if not path or not os.path.exists(path):
        pytest.skip("SOARING_STUDY_PROGRAM is not set (run the tests through ctest)")
    return path


def _files(out):
    """Every file under `out` but runs.log (wall times), relative path -> bytes;
    config.toml without its run-settings line (it names the directory)."""
    files = {}
    for root, _, names in os.walk(out):
        for name in names:
            if name == "runs.log":
                continue
            path = os.path.join(root, name)
            with open(path, "rb") as f:
                data = f.read()
            if name == "config.toml":
                data = b"\n".join(l for l in data.split(b"\n") 
                                 if not l.startswith(b"# run settings"))
            files[os.path.relpath(path, out)] = data
    return files


def test_same_files_as_the_program(tmp_path):
    program = _program()
    summary = soaring.study.run(out=tmp_path / "py", **TINY)
    subprocess.run([program, "--out", str(tmp_path / "cpp")] + TINY_FLAGS, check=True,
                   capture_output=True)
    py, cpp = _files(tmp_path / "py"), _files(tmp_path / "cpp")
    assert sorted(py) == sorted(cpp)
    assert any(name.endswith(".series.csv") for name in py)  # the time series too
    for name in py:
        assert py[name] == cpp[name], name
    # The returned summary is summary.csv's: 2 tau_c x 3 configurations.
    assert list(summary["kind"]) == ["random", "partial", "full"] * 2
    assert np.array_equal(summary["tau_c_s"], [16.0] * 3 + [math.inf] * 3)


def test_summary_climb_is_the_mean_of_the_gliders(tmp_path):
    summary = soaring.study.run(out=tmp_path, **TINY)
    gliders = soaring.study.read_gliders(tmp_path)
    for i in range(len(summary["kind"])):
        rows = ((gliders["kind"] == summary["kind"][i]) &
                (gliders["tau_c_s"] == summary["tau_c_s"][i]))
        climbs = gliders["climb_mps"][rows]
        assert summary["gliders"][i] == climbs.size == 4
        # The summary's mean and SE are computed in C++ from the same numbers
        # (17 significant digits in the files): equal to a few ulps.
        assert summary["climb_mps"][i] == pytest.approx(climbs.mean(), rel=1e-12, abs=1e-15)
        se = climbs.std(ddof=1) / math.sqrt(climbs.size)
        assert summary["climb_se_mps"][i] == pytest.approx(se, rel=1e-10)
    # The efficiency of partial information is (c - c_random) / (c_full - c_random).
    for tau in (16.0, math.inf):
        c = {k: summary["climb_mps"][(summary["kind"] == k) & (summary["tau_c_s"] == tau)][0]
             for k in ("random", "partial", "full")}
        e = summary["efficiency"][(summary["kind"] == "partial") & (summary["tau_c_s"] == tau)][0]
        assert e == pytest.approx((c["partial"] - c["random"]) / (c["full"] - c["random"]),
                                  rel=1e-9)


def test_stopped_and_resumed_gives_the_same_summary(tmp_path):
    whole = soaring.study.run(out=tmp_path / "whole", **TINY)
    assert soaring.study.run(out=tmp_path / "part", stop_after=3, **TINY) is None
    done = len([n for n in os.listdir(tmp_path / "part" / "tasks") if n.endswith("_f0.csv") or
                n.endswith("_f1.csv")])
    assert done == 3  # three finished tasks were kept
    resumed = soaring.study.run(out=tmp_path / "part", resume=True, **TINY)
    for column in whole:
        a, b = whole[column], resumed[column]
        assert np.array_equal(a, b) or (a.dtype.kind == "f" and np.array_equal(a, b, equal_nan=True))


def test_config_file_and_keys_override_it(tmp_path):
    config = tmp_path / "run.toml"
    config.write_text("n = 8\nfields = 1\ngliders = 1\nduration = 12\nt0 = 4\nt1 = 12\n"
                      "playouts = 20\ndepth = 3\ntau-c = [\"inf\"]\nkinds = [\"random\"]\n"
                      f"out = \"{tmp_path / 'from_file'}\"\n")
    s = soaring.study.run(config)  # out from the file
    assert list(s["kind"]) == ["random"] and s["gliders"][0] == 1
    s = soaring.study.run(config, out=tmp_path / "flag", gliders=3)
    assert s["gliders"][0] == 3
    assert (tmp_path / "flag" / "summary.csv").exists()


def test_bad_keys_raise_with_the_programs_message(tmp_path):
    with pytest.raises(soaring.InvalidArgument, match="memory"):
        soaring.study.run(out=tmp_path / "a", memory=[-1], **{k: v for k, v in TINY.items()
                                                              if k != "memory"})
    with pytest.raises(ValueError, match="fields"):
        soaring.study.run(out=tmp_path / "b", fields=0)
    with pytest.raises(ValueError, match="no-such-key"):
        soaring.study.run(out=tmp_path / "c", no_such_key=1)
    with pytest.raises(ValueError, match="tau-c"):
        soaring.study.run(out=tmp_path / "d", tau_c=[])
    with pytest.raises(TypeError, match="seed"):
        soaring.study.run(out=tmp_path / "e", seed={"a": 1})
    # Nothing was run: no task files were written.
    assert not (tmp_path / "a" / "tasks").exists() or not os.listdir(tmp_path / "a" / "tasks")


def test_field_seed_and_gliders_are_the_programs(tmp_path):
    # The study's field k flies in WindParams(seed=field_seed(seed, k)) and its
    # glider g is soaring.fly's glider g in that field: the climb rates of
    # gliders.csv (17 significant digits: the doubles exactly) equal
    # glider_climb_rate of fly's tracks bit for bit.
    summary = soaring.study.run(out=tmp_path, **TINY)
    gliders = soaring.study.read_gliders(tmp_path)
    planner = soaring.MctsParams(playouts=40, depth=4)
    memory_samples = int(summary["memory"][summary["kind"] == "partial"][0])
    for tau in (16.0, math.inf):
        for field in (0, 1):
            wind = soaring.WindParams(n=8, tau_c=tau, seed=soaring.field_seed(3, field))
            tracks = soaring.fly(wind, gliders=2, duration=12.0, planner=planner,
                                 memory_samples=memory_samples)
            for kind, runs in tracks.items():
                for g, track in enumerate(runs):
                    row = ((gliders["kind"] == kind) & (gliders["tau_c_s"] == tau) &
                           (gliders["field"] == field) & (gliders["glider"] == g))
                    assert row.sum() == 1
                    assert soaring.glider_climb_rate(track, 4.0, 12.0) == \
                        gliders["climb_mps"][row][0], (kind, tau, field, g)
