"""Bad input at every Python entry point, table-driven: each case must raise
before any work, with one message naming its parameter (soaring.InvalidArgument
or ValueError), and the environments' step() must take exactly the actions
their action_space contains. The functions, methods and constructors refuse an
argument of another type, or out of its C++ type's range, as
soaring.InvalidArgument naming the function, the parameter, the value and the
allowed range (BAD_ARGUMENTS); values far outside a range that crashed or
hung the library are refused or answered. Also Ctrl-C in a long flight, the
vector environment's autoreset, the environments' spec, the message of an
interpreter without NumPy, and a short run of the conversions' fuzz driver
(fuzz_conversions.py)."""

import decimal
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


def field():
    return soaring.FourierWind(WIND)


def flight():
    f = soaring.Flight(field(), soaring.Glider())
    f.add("random")
    return f


def env_core():
    return soaring.EnvCore(WIND, soaring.Glider(), history=2, memory_samples=4, planner=PLANNER)


def started_core():
    core = env_core()
    core.reset(1, [0])
    return core


ZEROS3 = np.zeros(3)
SE = soaring.SquaredExponentialKernel()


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


# Arguments of another type or beyond their C++ type's range: (name, call, text
# the message must contain: the function and the parameter, the exception's
# .parameter). Each raised pybind11's TypeError of several lines, or was taken
# (segment_map=2 as True, MctsChoice(5) as a member that is none, a seed of
# -1 in reset()), or gave a message of two lines.
BAD_ARGUMENTS = [
    ("flight_add_seed_negative", lambda: flight().add("random", seed=-1), "Flight.add seed", "seed"),
    ("flight_add_segment_map_number", lambda: flight().add("random", segment_map=2),
     "Flight.add segment_map = 2 (allowed: True or False)", "segment_map"),
    ("flight_add_kind_newline", lambda: flight().add("ran\ndom"), "kinds = ran\\ndom", "kinds"),
    ("flight_run_text", lambda: flight().run("x"), "Flight.run duration = 'x' (allowed: a number)",
     "duration"),
    ("flight_track_negative", lambda: flight().track(-1), "Flight.track i", "i"),
    ("flight_params_none", lambda: soaring.Flight(field(), soaring.Glider(), None),
     "Flight params = None (allowed: a FlightParams)", "params"),
    ("wind_params_none", lambda: soaring.FourierWind(None), "FourierWind params", "params"),
    ("wind_advance_text", lambda: field().advance("1"), "FourierWind.advance dt", "dt"),
    ("wind_coefficient_huge", lambda: field().coefficient(component=10**30, nx=0, ny=0, nz=0),
     "FourierWind.coefficient component = 1000000000000000000000000000000 (allowed: an integer "
     "in [-2147483648, 2147483647])", "component"),
    ("wind_lattice_float", lambda: field().lattice(oversample=1.5), "FourierWind.lattice oversample",
     "oversample"),
    ("wind_mode_variance_bool", lambda: field().mode_variance(True, 0, 0),
     "FourierWind.mode_variance nx", "nx"),
    ("scales_from_gravity_text", lambda: soaring.Scales.from_gravity("9.81"), "Scales.from_gravity g",
     "g"),
    ("scales_length_huge", lambda: soaring.Scales().length_to_nd(10**400), "Scales.length_to_nd x",
     "Scales.length_to_nd x"),
    ("kolmogorov_params_none", lambda: soaring.KolmogorovKernel(None), "KolmogorovKernel params",
     "params"),
    ("kernel_call_huge", lambda: soaring.KolmogorovKernel(WIND)(10**400, 0.0), "KolmogorovKernel r",
     "KolmogorovKernel r"),
    ("kernel_time_scale_text", lambda: soaring.KolmogorovKernel(WIND).time_scale("1"),
     "KolmogorovKernel.time_scale k", "k"),
    ("lattice_kernel_params_text", lambda: soaring.LatticeKernel("n=8"), "LatticeKernel params",
     "params"),
    ("tabulated_cells_float", lambda: soaring.TabulatedKernel(SE, 1.0, 1.0, r_cells=64.0),
     "TabulatedKernel r_cells", "r_cells"),
    ("tabulated_kernel_call_huge", lambda: soaring.TabulatedKernel(SE, 1.0, 1.0)(0.0, -10**400),
     "TabulatedKernel t", "TabulatedKernel t"),
    ("kernel_table_memory_float", lambda: soaring.kernel_table("kolmogorov", WIND, 4.5),
     "kernel_table memory_samples", "memory_samples"),
    ("partial_kernel_table_wind_none", lambda: soaring.partial_kernel_table(None, 4),
     "partial_kernel_table wind", "wind"),
    ("gp_params_none", lambda: soaring.GaussianProcess(SE, None), "GaussianProcess params", "params"),
    ("gp_observe_time_text", lambda: soaring.GaussianProcess(SE).observe("0", ZEROS3, ZEROS3),
     "GaussianProcess.observe t", "t"),
    ("gp_predict_time_huge", lambda: soaring.GaussianProcess(SE).predict(10**400, ZEROS3),
     "GaussianProcess.predict t", "GaussianProcess.predict t"),
    ("glider_params_none", lambda: soaring.Glider(None), "Glider params", "params"),
    ("glider_state_bank_text", lambda: soaring.GliderState(bank="0"), "GliderState bank", "bank"),
    ("glider_apply_move_float", lambda: soaring.Glider().apply(soaring.GliderState(), 1.0),
     "Glider.apply move", "move"),
    ("glider_step_state_none", lambda: soaring.Glider().step(None, 0.0, 0.05, ZEROS3),
     "Glider.step state = None (allowed: a GliderState)", "state"),
    ("sailplane_move_code_range", lambda: soaring.Sailplane.move_code(2, 0),
     "Sailplane.move_code bank = 2 (allowed: an integer in [-1, 1])", "bank"),
    ("sailplane_bank_move_huge", lambda: soaring.Sailplane.bank_move(2**31),
     "Sailplane.bank_move move", "move"),
    ("initial_state_seed_negative", lambda: soaring.initial_state(soaring.Glider(), 50.0, -1, 0),
     "initial_state seed", "seed"),
    ("initial_state_dynamics_text", lambda: soaring.initial_state("glider", 50.0, 1, 0),
     "initial_state dynamics", "dynamics"),
    ("mcts_choice_value", lambda: soaring.MctsChoice(5), "MctsChoice = 5", "MctsChoice"),
    ("validate_for_text", lambda: soaring.FlightParams().validate_for("0.05"),
     "FlightParams.validate_for dt", "dt"),
    ("climb_rate_t0_text", lambda: soaring.climb_rate([0.0, 1.0], [0.0, 1.0], "0", 1.0),
     "climb_rate t0", "t0"),
    ("field_seed_negative", lambda: soaring.field_seed(-1, 0), "field_seed seed", "seed"),
    ("study_cli_string", lambda: soaring._soaring.study_cli("--help"),
     "study_cli args = '--help' (allowed: a list, each item a string)", "args"),
    ("study_cli_nul", lambda: soaring._soaring.study_cli(["--no-such-key\0x"]), "study_cli args",
     "args"),
    ("threads_float", lambda: soaring.set_num_threads(1.5), "set_num_threads n", "n"),
    ("threads_bool", lambda: soaring.set_num_threads(True), "set_num_threads n", "n"),
    ("threads_decimal", lambda: soaring.set_num_threads(decimal.Decimal("1.5")), "set_num_threads n",
     "n"),
    ("threads_array", lambda: soaring.set_num_threads(np.zeros((3, 3))), "set_num_threads n", "n"),
    ("env_core_history_text", lambda: soaring.EnvCore(WIND, "glider", history="8"),
     "EnvCore history", "history"),
    ("env_core_field_cache_negative", lambda: soaring.EnvCore(WIND, "glider", field_cache=-1),
     "EnvCore field_cache", "field_cache"),
    ("env_core_reset_seed_negative", lambda: env_core().reset(-1, [0]), "EnvCore.reset field_seed",
     "field_seed"),
    ("env_core_step_float", lambda: started_core().step([1.5]),
     "EnvCore.step moves = [1.5] (allowed: a list, each item an integer", "moves"),
    ("env_core_plan_none", lambda: started_core().plan(None), "EnvCore.plan kind", "kind"),
    ("env_core_state_huge", lambda: started_core().state(2**64), "EnvCore.state g", "g"),
    ("env_history_huge", lambda: small_env(history=10**30), "SoaringEnv history", "history"),
    ("env_history_float", lambda: small_env(history=2.5), "SoaringEnv history", "history"),
    ("env_wind_number", lambda: small_env(wind=5), "SoaringEnv wind", "wind"),
    ("env_fields_huge", lambda: small_env(fields=10**7), "fields", "fields"),
    ("env_seed_text", lambda: small_env(seed="1"), "SoaringEnv seed", "seed"),
    ("env_reset_seed_negative", lambda: small_env().reset(seed=-1), "SoaringEnv reset seed",
     "reset seed"),
    ("env_reset_options_unknown", lambda: small_env().reset(options={"feld": 1}),
     "SoaringEnv reset options", "options"),
    ("vector_env_episode_text", lambda: SoaringVectorEnv(num_gliders=2, wind=WIND,
                                                         episode_seconds="1"),
     "episode_seconds", "episode_seconds"),
    ("fly_wind_number", lambda: soaring.fly(5, kinds=["random"]), "fly wind", "wind"),
]


@pytest.mark.parametrize("name,call,text,parameter", BAD_ARGUMENTS,
                         ids=[c[0] for c in BAD_ARGUMENTS])
def test_bad_argument_is_refused_by_name(name, call, text, parameter, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    with pytest.raises(soaring.InvalidArgument) as e:
        call()
    message = str(e.value)
    assert "\n" not in message, message
    assert text in message, message
    assert e.value.parameter == parameter
    assert not os.listdir(tmp_path), "work started"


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


@pytest.mark.parametrize("value", [1, np.int64(1), np.int8(1), np.array(1), np.uint64(1)], ids=repr)
def test_an_integer_parameter_takes_integers(value):
    soaring.set_num_threads(value)
    soaring.set_num_threads(1)


@pytest.mark.parametrize("value", [1.0, True, np.bool_(True), decimal.Decimal(1), np.array(1.0),
                                   "1", None, [1]], ids=repr)
def test_an_integer_parameter_refuses_other_numbers(value):
    with pytest.raises(soaring.InvalidArgument, match=r"set_num_threads n = .* \(allowed: an "
                                                      r"integer in \[-2147483648, 2147483647\]\)"):
        soaring.set_num_threads(value)


def test_number_and_flag_parameters():
    wind = field()
    for dt in (1, 0.5, np.float32(0.5), np.int64(1), np.array(0.25)):
        wind.advance(dt)
    for dt in (True, np.bool_(False), "0.5", 1j, None):
        with pytest.raises(soaring.InvalidArgument, match="allowed: a number"):
            wind.advance(dt)
    f = flight()
    assert f.add("random", segment_map=True) == 1
    for flag in (1, 0, None, np.bool_(True), "True"):
        with pytest.raises(soaring.InvalidArgument, match="allowed: True or False"):
            f.add("random", segment_map=flag)
    assert len(f) == 2


def test_a_call_that_does_not_fit_raises_pybind11s_type_error():
    # An unknown keyword, a missing or an extra argument name no parameter's
    # value: the TypeError lists the signature.
    for call in (lambda: soaring.set_num_threads(m=1), lambda: soaring.set_num_threads(),
                 lambda: soaring.set_num_threads(1, 2), lambda: flight().add("random", None, 1, 0,
                                                                             PLANNER)):
        with pytest.raises(TypeError, match="incompatible function arguments") as e:
            call()
        assert not isinstance(e.value, ValueError)


def test_checked_functions_keep_their_signatures():
    assert soaring.set_num_threads.__doc__.startswith("set_num_threads(n: int) -> None\n")
    assert soaring.Flight.add.__doc__.startswith(
        "add(self: soaring._soaring.Flight, kind: str, start: object = None, seed: int = 1, "
        "glider: int = 0, *, planner: soaring._soaring.MctsParams")
    assert "Returns its index" in soaring.Flight.add.__doc__
    assert soaring.FourierWind.__init__.__doc__.startswith(
        "FourierWind(params: soaring._soaring.WindParams) -> soaring._soaring.FourierWind")
    assert soaring.Sailplane.move_code.__doc__.startswith("move_code(bank: int, lift: int) -> int")


def test_scales_compare_unequal_to_other_types():
    assert soaring.Scales() == soaring.Scales.paper()
    assert (soaring.Scales() == 1) is False
    assert soaring.Scales() != None  # noqa: E711


def test_enum_constructors_take_a_member_name_or_value():
    assert soaring.MctsChoice("most_visited") == soaring.MctsChoice(1) == soaring.MctsChoice.most_visited
    assert soaring.GustTerm(np.int64(0)) == soaring.GustTerm.residual
    for value in (2, -1, 1.0, True, None, "best", np.zeros(2), np.array(1.5)):
        with pytest.raises(soaring.InvalidArgument, match="MctsChoice = .*allowed: 'best_mean', "
                                                          "'most_visited'"):
            soaring.MctsChoice(value)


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


def test_fuzz_driver_runs_clean_for_three_seconds():
    script = os.path.join(os.path.dirname(os.path.abspath(__file__)), "fuzz_conversions.py")
    out = subprocess.run([sys.executable, script, "--seconds", "3", "--seed", "20240601"],
                         capture_output=True, text=True, timeout=240)
    assert out.returncode == 0, out.stdout + out.stderr
    calls = int(out.stdout.split("fuzz_conversions: ")[1].split()[0])
    assert calls > 1000, out.stdout
