"""soaring.env: an API check equivalent to gymnasium's check_env (written
here: spaces, dtypes, return types, seeding gives identical episodes, the
reward is the energy change), and the baselines against the study's gliders
(oracle: soaring.fly, i.e. Flight with the study's pilots, itself checked
bit for bit against the C++ API in test_dynamics.py)."""

import math
import os
import subprocess
import sys

import numpy as np
import pytest

import soaring
from soaring.env import MctsPolicy, RandomPolicy, SoaringEnv, SoaringVectorEnv, evaluate
from conftest import same_bits, track_values

WIND = soaring.WindParams(n=8, tau_c=16.0)
PLANNER = soaring.MctsParams(playouts=60, depth=6)


def small_env(**kw):
    args = dict(wind=WIND, episode_seconds=5.0, fields=3, planner=PLANNER, memory_samples=10,
                history=4)
    args.update(kw)
    return SoaringEnv(**args)


def rollout(env, actions, seed=None, options=None):
    obs, info = env.reset(seed=seed, options=options)
    out = [(obs, 0.0, False, False, info)]
    for a in actions:
        out.append(env.step(a))
        if out[-1][3]:
            break
    return out


def test_spaces_and_return_types():
    for dynamics, n in ((soaring.Glider(), 3), (soaring.Sailplane(), 9)):
        env = small_env(dynamics=dynamics, gp_points=[[10.0, 0.0, 0.0], [10.0, 10.0, 0.0]])
        assert env.action_space.n == n
        assert env.observation_space.dtype == np.float32
        assert env.observation_space.shape == (len(env.observation_names),) == (6 + 6 * 4 + 4 * 2,)
        obs, info = env.reset(seed=0)
        assert isinstance(info, dict) and obs.dtype == np.float32
        assert env.observation_space.contains(obs) and obs in env.observation_space
        steps = 0
        while True:
            a = env.action_space.sample()
            assert env.action_space.contains(a)
            obs, reward, terminated, truncated, info = env.step(a)
            steps += 1
            assert obs.dtype == np.float32 and obs.shape == env.observation_space.shape
            assert np.all(np.isfinite(obs)) and env.observation_space.contains(obs)
            assert isinstance(reward, float) and isinstance(terminated, bool) and isinstance(truncated, bool)
            assert not terminated
            if truncated:
                break
        assert steps == env.episode_steps == 10 and info["t"] == pytest.approx(5.0)
        with pytest.raises(RuntimeError, match="reset"):
            env.step(0)
        assert not env.action_space.contains(n) and not env.action_space.contains(-1)
        assert not env.action_space.contains(0.5)


def test_seeding_gives_identical_episodes():
    env = small_env()
    actions = [0, 2, 2, 1, 0, 0, 1, 2, 1, 0]
    a = rollout(env, actions, seed=42)
    b = rollout(env, actions, seed=42)
    assert a[0][4]["field"] == b[0][4]["field"] and a[0][4]["glider"] == b[0][4]["glider"]
    for x, y in zip(a, b):
        assert same_bits(x[0], y[0]) and x[1] == y[1] and x[3] == y[3]
    # a second environment, same seed: the same
    c = rollout(small_env(), actions, seed=42)
    assert all(same_bits(x[0], y[0]) for x, y in zip(a, c))
    # reset() without a seed continues the generator: another episode
    env.reset(seed=7)
    choices = {(env.field, env.glider_ids[0])}
    for _ in range(6):
        env.reset()
        choices.add((env.field, env.glider_ids[0]))
    assert len(choices) > 1
    # action_space.sample() is seeded by reset(seed)
    env.reset(seed=5)
    s1 = [env.action_space.sample() for _ in range(10)]
    env.reset(seed=5)
    assert s1 == [env.action_space.sample() for _ in range(10)]


def test_reward_is_the_energy_change():
    env = small_env(gp_points=[[15.0, -5.0, 0.0]])
    obs, info = env.reset(options={"field": 1, "glider": 3})
    energies = [info["energy"]]
    rewards = []
    done = False
    while not done:
        obs, r, _, done, info = env.step(2)
        rewards.append(r)
        energies.append(info["energy"])
    assert same_bits(rewards, np.diff(energies))
    track = env.track()
    # energy height V^2/(2g) + z of the recorded rows (one per decision here)
    assert same_bits(track["energy"], energies)
    assert sum(rewards) == pytest.approx(track["energy"][-1] - track["energy"][0], abs=1e-9)
    # the observation's latest sample is the wind at the glider (the row's wind)
    i = env.obs_index("s0_wx")
    assert np.allclose(obs[i:i + 3], [track["wx"][-1], track["wy"][-1], track["wz"][-1]], rtol=1e-6)
    assert np.allclose(obs[env.obs_index("s0_dx"):i], 0.0)
    assert obs[env.obs_index("bank_deg")] == pytest.approx(track["bank"][-1])
    assert obs[env.obs_index("gp0_var")] > 0.0


def test_actions_beyond_the_limit_are_held():
    env = small_env()
    env.reset(seed=3)
    for _ in range(8):
        _, _, _, _, _ = env.step(2)  # +1 bank step each time
    assert env.track()["bank"][-1] == pytest.approx(40.0)
    with pytest.raises(ValueError, match="step action"):
        env.step(3)
    with pytest.raises(ValueError, match="step action"):
        env.step(1.5)


@pytest.mark.parametrize("kind", ["random", "partial", "full"])
@pytest.mark.parametrize("sailplane", [False, True])
def test_baselines_are_the_study_gliders(kind, sailplane):
    """Flying a baseline through the environment gives the study's flight of
    that glider, bit for bit (soaring.fly keys glider g by (field seed, g))."""
    dynamics = soaring.Sailplane() if sailplane else soaring.Glider()
    env = small_env(dynamics=dynamics, history=3)
    policy = RandomPolicy(env) if kind == "random" else MctsPolicy(env, kind)
    field, glider = 2, 1
    obs, info = env.reset(options={"field": field, "glider": glider})
    done = False
    while not done:
        obs, _, _, done, _ = env.step(policy(obs))
    fs = soaring.field_seed(1, field)
    assert info["field_seed"] == fs
    study = soaring.fly(WIND.replace(seed=fs), kinds=[kind], gliders=glider + 1, duration=5.0,
                        dynamics=dynamics, planner=PLANNER, memory_samples=10)[kind][glider]
    assert same_bits(track_values(env.track()), track_values(study))


def test_vector_env_equals_single_gliders():
    venv = SoaringVectorEnv(num_gliders=3, wind=WIND, episode_seconds=3.0, fields=2, planner=PLANNER,
                            memory_samples=10, history=4)
    assert venv.single_action_space.n == 3 and venv.num_envs == 3
    # The batch's action space: one Discrete(3) per glider, as gymnasium batches it.
    assert np.array_equal(venv.action_space.nvec, [3, 3, 3]) and venv.action_space.shape == (3,)
    venv.action_space.seed(4)
    samples = np.array([venv.action_space.sample() for _ in range(300)])
    assert samples.dtype == np.int64 and set(np.unique(samples)) == {0, 1, 2}
    assert all(venv.action_space.contains(a) for a in samples)
    assert not venv.action_space.contains(np.array([0, 3, 1]))
    assert not venv.action_space.contains(np.array([0, 1]))
    assert not venv.action_space.contains(np.array([0.0, 1.0, 2.0]))
    obs, info = venv.reset(options={"field": 1, "gliders": [0, 2, 5]})
    assert obs.shape == (3, len(venv.observation_names)) and obs.dtype == np.float32
    actions = np.array([[0, 1, 2], [2, 2, 0], [1, 1, 1], [0, 0, 0], [2, 1, 0], [1, 0, 2]])
    rewards = []
    for a in actions:
        obs, r, term, trunc, info = venv.step(a)
        assert r.shape == (3,) and term.shape == trunc.shape == (3,)
        rewards.append(r)
    assert np.all(trunc)
    single = small_env(episode_seconds=3.0, fields=2)
    for i, g in enumerate([0, 2, 5]):
        steps = rollout(single, actions[:, i], options={"field": 1, "glider": g})
        assert same_bits(steps[-1][0], obs[i])
        assert same_bits([s[1] for s in steps[1:]], np.array(rewards)[:, i])
    with pytest.raises(ValueError, match="step action"):
        venv.reset(seed=1)
        venv.step([0, 1])
    moves = MctsPolicy(venv, "partial")(obs)
    assert moves.shape == (3,)


def test_evaluate_reports_the_study_statistic():
    env = small_env(episode_seconds=4.0)
    res = evaluate(env, RandomPolicy(env), [(0, 0), (1, 1)], 1.0, 4.0)
    assert res["climb"].shape == (2,) and np.isfinite(res["climb_se"])
    track = soaring.fly(WIND.replace(seed=soaring.field_seed(1, 1)), kinds=["random"], gliders=2,
                        duration=4.0)["random"][1]
    assert res["climb"][1] == soaring.glider_climb_rate(track, 1.0, 4.0)


def test_configuration_errors():
    with pytest.raises(ValueError, match="episode_seconds"):
        small_env(episode_seconds=1.2)
    with pytest.raises(ValueError, match="gp_points"):
        small_env(memory_samples=0, gp_points=[[10.0, 0.0, 0.0]])
    with pytest.raises(ValueError, match="GpParams.memory_samples"):
        small_env(memory_samples=5000)
    with pytest.raises(ValueError, match="history"):
        small_env(history=0)
    with pytest.raises(ValueError, match="FlightParams.sample_interval"):
        small_env(flight=soaring.FlightParams(sample_interval=0.3))
    with pytest.raises(ValueError, match="fields"):
        small_env(fields=0)
    with pytest.raises(ValueError, match="MctsPolicy information"):
        MctsPolicy(small_env(), "clairvoyant")
    env = small_env(memory_samples=0)
    env.reset(seed=1)
    with pytest.raises(ValueError, match="memory_samples"):
        MctsPolicy(env, "partial")(None)
    with pytest.raises(RuntimeError, match="reset"):
        small_env().step(0)


GYMNASIUM_STUB = """
# A stand-in for gymnasium (Debian does not ship it): what soaring.env uses.
registered = {}
class Env:
    pass
def register(id, entry_point, **kwargs):
    if id in registered:
        raise RuntimeError("already registered")
    registered[id] = entry_point
class _Spaces:
    pass
spaces = _Spaces()
from soaring import spaces as _s
spaces.Discrete, spaces.Box, spaces.MultiDiscrete = _s.Discrete, _s.Box, _s.MultiDiscrete
"""


def test_registered_with_gymnasium_when_importable(tmp_path):
    # In a child interpreter with a gymnasium stand-in first on the path:
    # SoaringEnv derives from gymnasium.Env and soaring/Soaring-v0 names it.
    (tmp_path / "gymnasium.py").write_text(GYMNASIUM_STUB)
    check = (
        "import importlib, gymnasium, soaring.env as e\n"
        "assert issubclass(e.SoaringEnv, gymnasium.Env)\n"
        "ep = gymnasium.registered['soaring/Soaring-v0']\n"
        "module, name = ep.split(':')\n"
        "assert getattr(importlib.import_module(module), name) is e.SoaringEnv\n"
        "importlib.reload(e)  # registering twice is not an error\n"
        "print('ok')\n")
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(tmp_path), env.get("PYTHONPATH", "")])
    out = subprocess.run([sys.executable, "-c", check], env=env, capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "ok"
