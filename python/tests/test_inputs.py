"""Bad input at every Python entry point, table-driven: each case must raise
before any work, with one message naming its parameter (soaring.InvalidArgument
or ValueError), and the environments' step() must take exactly the actions
their action_space contains. Also Ctrl-C in a long flight, the vector
environment's autoreset, the environments' spec, and the message of an
interpreter without NumPy, and values far outside a range that crashed or
hung the library."""

import os
import signal
import subprocess
import sys
import textwrap
import time

import numpy as np
import pytest

import soaring
import soaring.study
from soaring.env import SoaringEnv, SoaringVectorEnv

WIND = soaring.WindParams(n=8, tau_c=16.0)
PLANNER = soaring.MctsParams(playouts=20, depth=3)


def small_env(**kw):
    args = dict(wind=WIND, episode_seconds=2.0, fields=2, planner=PLANNER, memory_samples=4,
                history=2)
    args.update(kw)
    return SoaringEnv(**args)


# (name, call, text the message must contain: the parameter)
BAD = [
    ("wind_seed_negative", lambda: soaring.WindParams(seed=-1), "WindParams.seed"),
    ("wind_n_float", lambda: soaring.WindParams(n=4.0), "WindParams.n"),
    ("wind_n_text", lambda: soaring.WindParams(n="64"), "WindParams.n"),
    ("wind_n_huge", lambda: soaring.WindParams(n=10**30), "WindParams.n"),
    ("wind_n_odd", lambda: soaring.WindParams(n=7), "WindParams.n"),
    ("mcts_bool_as_number", lambda: soaring.MctsParams(reuse_subtree=2), "MctsParams.reuse_subtree"),
    ("mcts_playouts_huge", lambda: soaring.MctsParams(playouts=10**7), "MctsParams.playouts"),
    ("glider_params_text", lambda: soaring.GliderParams(dt="0.05"), "GliderParams.dt"),
    ("threads_huge", lambda: soaring.set_num_threads(100000), "n ="),
    ("threads_zero", lambda: soaring.set_num_threads(0), "n ="),
    ("fly_gliders_negative", lambda: soaring.fly(WIND, gliders=-1), "fly gliders"),
    ("fly_kinds_string", lambda: soaring.fly(WIND, kinds="random"), "fly kinds"),
    ("fly_duration_huge", lambda: soaring.fly(WIND, kinds=["random"], duration=1e12), "fly duration"),
    ("fly_kind_unknown", lambda: soaring.fly(WIND, kinds=["greedy"]), "kinds"),
    ("flight_run_huge",
     lambda: soaring.Flight(soaring.FourierWind(WIND), soaring.Glider()).run(1e7),
     "Flight::run duration"),
    ("flight_run_not_multiple",
     lambda: soaring.Flight(soaring.FourierWind(WIND), soaring.Glider()).run(0.01),
     "Flight::run duration"),
    ("env_episode_huge", lambda: small_env(episode_seconds=1e7), "episode_seconds"),
    ("vector_autoreset_unknown", lambda: SoaringVectorEnv(num_gliders=2, autoreset_mode="same_step",
                                                          wind=WIND, episode_seconds=1.0),
     "autoreset_mode"),
    ("study_threads_huge", lambda: soaring.study.run(out="unused_out", threads=100000), "threads"),
    ("study_tau_c_empty_item", lambda: soaring.study.run(out="unused_out", tau_c="16,,32"), "tau-c"),
    ("study_kinds_empty_item", lambda: soaring.study.run(out="unused_out", kinds="random,,full"),
     "kinds"),
    ("study_sigma_huge", lambda: soaring.study.run(out="unused_out", sigma=1e300), "sigma"),
    ("study_wind_grid_tiny", lambda: soaring.study.run(out="unused_out", wind_grid=1e-3),
     "wind-grid"),
]


@pytest.mark.parametrize("name,call,names", BAD, ids=[c[0] for c in BAD])
def test_bad_input_is_refused_by_name(name, call, names, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    with pytest.raises(ValueError) as e:
        call()
    message = str(e.value)
    assert "\n" not in message.strip()
    assert names in message, message
    assert not os.path.exists(tmp_path / "unused_out" / "tasks"), "work started"


@pytest.mark.parametrize("action", [1.0, [1], np.array([1]), True, np.bool_(True), -1, 3, "1"],
                         ids=repr)
def test_step_takes_exactly_what_action_space_contains(action):
    env = small_env()
    env.reset(seed=1)
    assert not env.action_space.contains(action)
    with pytest.raises(ValueError, match="step action"):
        env.step(action)
    for good in (1, np.int64(2), np.array(0)):
        assert env.action_space.contains(good)
        env.reset(seed=1)
        env.step(good)


def test_vector_step_takes_exactly_what_action_space_contains():
    venv = SoaringVectorEnv(num_gliders=2, wind=WIND, episode_seconds=1.0, fields=2,
                            planner=PLANNER, memory_samples=4, history=2)
    venv.reset(seed=3)
    for bad in ([0, 3], [0.0, 1.0], [True, False], [0], np.array([[0, 1]])):
        assert not venv.action_space.contains(bad)
        with pytest.raises(ValueError, match="step actions"):
            venv.step(bad)
    assert venv.action_space.contains([0, 2])
    venv.step([0, 2])


def test_vector_env_autoresets_on_the_next_step():
    kw = dict(num_gliders=2, wind=WIND, episode_seconds=1.0, fields=3, planner=PLANNER,
              memory_samples=4, history=2)
    venv = SoaringVectorEnv(**kw)
    venv.reset(seed=5)
    assert venv.spec.max_episode_steps == venv.episode_steps == 2
    for _ in range(2):
        obs, reward, terminated, truncated, info = venv.step([1, 1])
    assert truncated.all() and not terminated.any()
    # The next step resets: its actions are ignored, the rewards are zero,
    # no flag is set and the observation is a first one (decision 0).
    obs, reward, terminated, truncated, info = venv.step([0, 2])
    assert info["decision"] == 0 and np.all(reward == 0.0)
    assert not truncated.any() and not terminated.any()
    # It is the reset the environment's generator draws next: the same as an
    # explicit reset() of an environment seeded alike, at the same point.
    twin = SoaringVectorEnv(**kw)
    twin.reset(seed=5)
    twin.step([1, 1])
    twin.step([1, 1])
    obs2, info2 = twin.reset()
    assert np.array_equal(obs, obs2) and info["field"] == info2["field"]
    assert info["gliders"] == info2["gliders"]
    # Disabled: stepping past the end is an error, as for SoaringEnv.
    off = SoaringVectorEnv(autoreset_mode="disabled", **kw)
    off.reset(seed=5)
    off.step([1, 1])
    off.step([1, 1])
    with pytest.raises(RuntimeError, match="the episode has ended"):
        off.step([1, 1])


def test_environments_have_a_spec():
    env = small_env()
    assert env.spec.id == "soaring/Soaring-v0"
    assert env.spec.entry_point == "soaring.env:SoaringEnv"
    assert env.spec.max_episode_steps == 4  # 2 s of 0.5 s decisions
    assert env.spec.kwargs["episode_seconds"] == 2.0


def test_ctrl_c_stops_a_long_flight():
    # A flight of 10^5 s would run for many minutes; SIGALRM after 0.5 s
    # raises KeyboardInterrupt from the flight's signal check.
    def interrupt(signum, frame):
        raise KeyboardInterrupt
    flight = soaring.Flight(soaring.FourierWind(WIND), soaring.Glider())
    for g in range(4):
        flight.add("random", None, 1, g)
    old = signal.signal(signal.SIGALRM, interrupt)
    try:
        signal.setitimer(signal.ITIMER_REAL, 0.5)
        start = time.monotonic()
        with pytest.raises(KeyboardInterrupt):
            flight.run(1e5)
        assert time.monotonic() - start < 10.0
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, old)
    assert 0.0 < flight.time < 1e5


def test_an_interpreter_without_numpy_is_told_so(tmp_path):
    # A numpy package that cannot be imported, first on the path.
    fake = tmp_path / "numpy"
    fake.mkdir()
    (fake / "__init__.py").write_text("raise ImportError('no NumPy here')\n")
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(tmp_path)] + env.get("PYTHONPATH", "").split(os.pathsep))
    out = subprocess.run([sys.executable, "-c", "import soaring"], env=env, cwd=tmp_path,
                         capture_output=True, text=True)
    assert out.returncode != 0
    assert "soaring needs NumPy" in out.stderr, out.stderr
    assert "python3-numpy" in out.stderr


def run_python(code, timeout=120):
    """Runs `code` in a fresh interpreter (a crash or a hang is its own)."""
    return subprocess.run([sys.executable, "-c", textwrap.dedent(code)], capture_output=True,
                          text=True, timeout=timeout)


def test_values_far_outside_a_range_do_not_crash():
    # A bank of -2^31 steps indexed 2^31 entries before the bank table (a
    # segmentation fault in step()); |n|^2 of a lattice vector overflowed an
    # int to a negative shell index (mode_variance(46341, 0, 0)).
    out = run_python("""
        import math, soaring
        g = soaring.Glider()
        s = soaring.GliderState(bank=-2147483648 * math.radians(g.params.bank_step_deg))
        assert g.moves(s) == [] and not g.allowed(s, 0)
        print(g.step(s, 0.0, 0.05, (0.0, 0.0, 0.0)).bank == s.bank)
        assert not g.allowed(soaring.GliderState(), -2**31)
        w = soaring.FourierWind(soaring.WindParams(n=8))
        print(w.mode_variance(46341, 0, 0), w.mode_variance(2**31 - 1, 2**31 - 1, -2**31))
        print(w.mode_time_scale(46341, 46341, 0) == w.mode_time_scale(4, 4, 4))
        print(w.coefficient(0, -2**31, 0, 0))
    """)
    assert out.returncode == 0, out.stderr
    assert out.stdout.split() == ["True", "0.0", "0.0", "True", "0j"]


def test_kolmogorov_separations_beyond_its_limit_are_refused():
    # The quadrature split the integral at every zero of sinc(k r): at
    # r = 1e300 its loop never ended, and an exception inside the OpenMP loop
    # over an array aborted the interpreter.
    out = run_python("""
        import numpy as np, soaring
        k = soaring.KolmogorovKernel(soaring.WindParams(n=8))
        for call in (lambda: k(1e300, 0.0), lambda: k.quadrature(np.full(40, 1e300), 0.0),
                     lambda: k.evaluate_grid([1e300], [0.0]),
                     lambda: k(np.array([0.5, 2 * k.max_separation]), 0.0)):
            try:
                call()
            except soaring.InvalidArgument as e:
                print(e.parameter)
        print(k(np.inf, 0.0), abs(k.quadrature(0.5, 0.0) - k(0.5, 0.0)) < 1e-15)
    """, timeout=60)
    assert out.returncode == 0, out.stderr
    assert out.stdout.split() == ["KolmogorovKernel::quadrature", "r"] * 2 + [
        "KolmogorovKernel::spectral_rule", "r_limit", "KolmogorovKernel::quadrature", "r", "0.0",
        "True"]
