"""The catalogue from Python (docs/concepts.md#the-catalogue): the registered
names, and every way of naming a kind, a model or a kernel against an
equivalent that must give the same flight bit for bit (a kind that is
another kind with a fixed kernel, a model by name against the object, a
kernel by name against its table), or another flight (another prior)."""

import pytest

import soaring
from soaring.env import BaselinePolicy, SoaringEnv
from conftest import same_bits, track_values

WIND = soaring.WindParams(n=8, tau_c=16.0, seed=5)
PLANNER = soaring.MctsParams(playouts=40, depth=5)


def flown(**kw):
    # 12 s of 40-playout planning: long enough that two priors differ in some move.
    args = dict(gliders=2, duration=12.0, planner=PLANNER, memory_samples=8)
    args.update(kw)
    return soaring.fly(WIND, **args)


def same_flights(a, b):
    return all(same_bits(track_values(x), track_values(y)) for x, y in zip(a, b)) and len(a) == len(b)


def test_registered_names():
    kinds = soaring.glider_kinds()
    for k in ("random", "partial", "full", "partial-lattice", "full-scalar"):
        assert k in kinds
    assert soaring.dynamics_names()[:2] == ["glider", "sailplane"]
    assert soaring.kernel_names()[0] == "kolmogorov"
    cat = soaring.catalogue()
    assert set(cat) == {"kinds", "dynamics", "kernels"}
    assert list(cat["kinds"]) == kinds
    assert all(isinstance(d, str) and d for d in cat["kernels"].values())


def test_a_kind_is_another_kind_with_its_kernel():
    # partial-lattice is partial with the lattice kernel: the same flight.
    lattice = flown(kinds=["partial-lattice"])["partial-lattice"]
    assert same_flights(flown(kinds=["partial"], kernel="lattice")["partial"], lattice)
    # The kernel's table given as an object is the kernel given by name.
    table = soaring.kernel_table("lattice", WIND, 8, PLANNER)
    assert same_flights(flown(kinds=["partial"], kernel=table)["partial"], lattice)
    # Another prior, other flights.
    kolmogorov = flown(kinds=["partial"])["partial"]
    assert not same_flights(kolmogorov, lattice)
    assert not same_flights(flown(kinds=["partial"], kernel="squared-exponential")["partial"],
                            kolmogorov)


def test_a_model_by_name_is_the_model():
    by_name = flown(kinds=["random", "full"], dynamics="sailplane")
    by_object = flown(kinds=["random", "full"], dynamics=soaring.Sailplane())
    for k in ("random", "full"):
        assert same_flights(by_name[k], by_object[k])
    assert (by_name["random"][0]["lift"] != 1.0).any()  # the sailplane's c_L levels, not the glider's


def test_bad_names_are_refused_by_name():
    with pytest.raises(ValueError, match="kinds"):
        flown(kinds=["greedy"])
    with pytest.raises(ValueError, match="fly kinds: expected a list"):
        flown(kinds="random")
    with pytest.raises(ValueError, match="kernel"):
        flown(kinds=["partial"], kernel="von-karman-x")
    with pytest.raises(ValueError, match="dynamics"):
        flown(kinds=["random"], dynamics="balloon")
    with pytest.raises(ValueError, match="tree-policy"):
        flown(kinds=["partial"], tree_policy="best")
    with pytest.raises(ValueError, match="fly gliders"):
        flown(kinds=["random"], gliders=-1)


def test_the_environment_flies_any_registered_kind_as_a_baseline():
    env = SoaringEnv(wind=WIND, episode_seconds=3.0, fields=2, planner=PLANNER, memory_samples=8,
                     history=3)
    obs, _ = env.reset(options={"field": 1, "glider": 0})
    lattice = BaselinePolicy(env, "partial-lattice")
    done = False
    while not done:
        obs, _, _, done, _ = env.step(lattice(obs))
    # Flown through the environment, it is the study's glider of that kind.
    fs = soaring.field_seed(1, 1)
    study = soaring.fly(WIND.replace(seed=fs), kinds=["partial-lattice"], gliders=1, duration=3.0,
                        planner=PLANNER, memory_samples=8)["partial-lattice"][0]
    assert same_bits(track_values(env.track()), track_values(study))
    with pytest.raises(ValueError, match="BaselinePolicy kind"):
        BaselinePolicy(env, "greedy")
