"""The catalogue's extension examples (examples/extending/, registered only in
the test-only package <build>/python/extending) flown from Python: the kernel
von-karman, the kind persistence and the model agile-glider, each against an
oracle. Each check runs in a fresh interpreter with that package first on its
path (one interpreter cannot import two packages named soaring)."""

import os
import subprocess
import sys
import textwrap

import pytest

EXTENDING = os.environ.get("SOARING_PY_EXTENDING", "")

pytestmark = pytest.mark.skipif(
    not os.path.isdir(os.path.join(EXTENDING, "soaring")),
    reason="the test-only package with the extension examples is not built")


def run(code):
    env = dict(os.environ)
    env["PYTHONPATH"] = EXTENDING
    # cwd: `python -c` puts the working directory first on sys.path, and the
    # tests run where the other package is.
    out = subprocess.run([sys.executable, "-c", textwrap.dedent(code)], env=env, cwd=EXTENDING,
                         capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    return out.stdout


def test_the_examples_are_registered_there_only():
    run("""
        import soaring
        assert "von-karman" in soaring.kernel_names()
        assert "persistence" in soaring.glider_kinds()
        assert "agile-glider" in soaring.dynamics_names()
    """)
    import soaring  # the package of the other tests: the examples are not in it
    assert "von-karman" not in soaring.kernel_names()
    assert "persistence" not in soaring.glider_kinds()


def test_von_karman_kernel_is_the_partial_gliders_prior():
    run("""
        import math
        import numpy as np
        import soaring
        from scipy.special import gamma, kv
        wind = soaring.WindParams(n=8, tau_c=16.0, seed=3)
        table = soaring.kernel_table("von-karman", wind, 8, soaring.MctsParams(depth=5))
        # Oracle: SciPy's Bessel function. K(53.3 m, 0) = 1/2 by construction
        # (to the 4 digits of L = 120.8 m), and the table is within its
        # measured error of the closed form (twice it: points between checks).
        sc = wind.scales
        L, T = sc.length_to_nd(120.8), sc.time_to_nd(16.0)
        for r_m in (5.0, 53.3, 200.0):
            for t_s in (0.0, 3.0):
                x = sc.length_to_nd(r_m) / L
                exact = 2 * (x / 2) ** (1 / 3) * kv(1 / 3, x) / gamma(1 / 3) * math.exp(-sc.time_to_nd(t_s) / T)
                got = float(table(sc.length_to_nd(r_m), sc.time_to_nd(t_s)))
                assert abs(got - exact) <= 2 * table.max_error + 1e-12, (r_m, t_s, got, exact)
        assert abs(float(table(sc.length_to_nd(53.3), 0.0)) - 0.5) < 1e-3
        planner = soaring.MctsParams(playouts=40, depth=5)
        a = soaring.fly(wind, kinds=["partial"], gliders=2, duration=4.0, planner=planner,
                        memory_samples=8, kernel="von-karman")["partial"]
        b = soaring.fly(wind, kinds=["partial"], gliders=2, duration=4.0, planner=planner,
                        memory_samples=8, kernel=table)["partial"]
        c = soaring.fly(wind, kinds=["partial"], gliders=2, duration=4.0, planner=planner,
                        memory_samples=8)["partial"]
        assert all(np.array_equal(x["z"], y["z"]) for x, y in zip(a, b))  # name == its table
        assert not all(np.array_equal(x["bank"], y["bank"]) for x, y in zip(a, c))  # another prior
    """)


def test_persistence_kind_plans_on_the_last_sample():
    run("""
        import numpy as np
        import soaring
        # Oracle: in still air the persistence forecast (the last sample, 0)
        # is the exact wind, as the full-information glider's: with the same
        # planner streams, the two fly the same path.
        wind = soaring.WindParams(n=8, tau_c=float("inf"), sigma=0.0, seed=4)
        planner = soaring.MctsParams(playouts=40, depth=5)
        out = soaring.fly(wind, kinds=["persistence", "full"], gliders=2, duration=6.0,
                          planner=planner)
        for p, f in zip(out["persistence"], out["full"]):
            assert np.array_equal(p["z"], f["z"])
        # In turbulence it is another glider.
        wind = soaring.WindParams(n=8, tau_c=16.0, seed=4)
        out = soaring.fly(wind, kinds=["persistence", "full"], gliders=2, duration=6.0,
                          planner=planner)
        assert not all(np.array_equal(p["bank"], f["bank"]) for p, f in zip(out["persistence"], out["full"]))
    """)


def test_agile_glider_banks_two_steps_and_flies_the_environment():
    run("""
        import numpy as np
        import soaring
        from soaring.env import BaselinePolicy, SoaringEnv
        wind = soaring.WindParams(n=8, tau_c=16.0, seed=6)
        tracks = soaring.fly(wind, kinds=["random"], gliders=4, duration=20.0,
                             dynamics="agile-glider")["random"]
        # A row per decision (0.5 s), recorded after the move: consecutive
        # rows differ by one move.
        steps = np.concatenate([np.abs(np.diff(t["bank"])) for t in tracks])
        step = soaring.GliderParams().bank_step_deg
        # Oracle: the Glider's moves change the bank by at most one step; the
        # agile glider's random moves include two-step changes, never more.
        assert np.all(steps <= 2 * step + 1e-9)
        assert np.any(np.abs(steps - 2 * step) < 1e-9)
        # The environment of the model: five actions.
        env = SoaringEnv(wind=wind, dynamics="agile-glider", episode_seconds=2.0, fields=1,
                         planner=soaring.MctsParams(playouts=20, depth=3), memory_samples=4)
        assert env.action_space.n == 5
        obs, _ = env.reset(options={"field": 0, "glider": 0})
        obs, *_ = env.step(BaselinePolicy(env, "partial")(obs))
    """)
