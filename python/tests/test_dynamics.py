"""Glider and Sailplane steps and flights of the three glider kinds against
the C++ API (oracle: soaring_py_oracle), and argument checks."""

import math
import threading
import time

import numpy as np
import pytest

import soaring
from conftest import oracle, same_bits, track_values


def state_values(s, dynamics):
    return [*s.position, *s.velocity, s.bank, dynamics.lift_coefficient(s)]


@pytest.mark.parametrize("which", [0, 1])
def test_steps_equal_cpp(which):
    wind = soaring.FourierWind(soaring.WindParams(n=8, seed=6))
    if which == 0:
        d = soaring.Glider()
        s = soaring.GliderState([3.0, 4.0, 5.0], [0.9, 0.2, -0.05], 20 * math.pi / 180)
    else:
        d = soaring.Sailplane()
        s = soaring.SailplaneState([3.0, 4.0, 5.0], [2.5, 0.4, -0.05], -10 * math.pi / 180, 1.1)
    start = state_values(s, d)
    h = d.scales.time_to_nd(d.dt)
    out = []
    t = 0.0
    for _ in range(40):
        s = d.step(s, t, h, wind)
        t += h
        out += state_values(s, d)
    ref = oracle("step", which, 40, 8, 6, stdin=start)
    assert same_bits(out, ref["states"])


def test_dynamics_moves_and_energy():
    g = soaring.Glider()
    s = soaring.initial_state(g, 50.0, 3, 1)
    assert g.moves(s) == [-1, 0, 1]
    s.bank = g.params.bank_limit_deg * math.pi / 180
    assert g.moves(s) == [-1, 0] and g.hold(s, 1) == 0
    g.apply(s, -1)
    assert s.bank == pytest.approx(30 * math.pi / 180)
    with pytest.raises(ValueError, match="Glider move"):
        g.apply(s, 2)
    w = np.array([0.1, 0.0, 0.05])
    v = s.velocity - w
    assert g.energy(s, w) == pytest.approx(0.5 * v @ v + s.position[2], rel=1e-15)
    acc = g.accelerations(np.tile(s.velocity, (4, 1)), np.tile(w, (4, 1)), s.bank)
    assert same_bits(acc[2], g.acceleration(s, w))
    # constant wind and a callable wind give the same step
    h = g.scales.time_to_nd(g.dt)
    assert same_bits(g.step(s, 0.0, h, w).velocity, g.step(s, 0.0, h, lambda x, t: w).velocity)
    sp = soaring.Sailplane()
    start = soaring.initial_state(sp, 50.0, 3, 1, "reference")
    assert start.lift_coefficient == sp.start_lift_coefficient
    assert len(sp.moves(start)) == 9 and sp.all_moves() == list(range(-4, 5))
    assert soaring.Sailplane.move_code(1, -1) == -2


def test_dynamics_parameter_errors():
    with pytest.raises(ValueError, match="GliderParams.drag_coefficient") as e:
        soaring.GliderParams(drag_coefficient=0.0)
    assert e.value.parameter == "GliderParams.drag_coefficient"
    with pytest.raises(ValueError, match="GliderParams.bank_limit_deg"):
        soaring.GliderParams(bank_limit_deg=35.0)
    with pytest.raises(ValueError, match="GliderParams.decision_interval"):
        soaring.GliderParams(decision_interval=0.52)
    with pytest.raises(ValueError, match="SailplaneParams.lift_coefficient_max"):
        soaring.SailplaneParams(lift_coefficient_max=1.45)
    with pytest.raises(ValueError, match="MctsParams.depth"):
        soaring.MctsParams(depth=0)
    with pytest.raises(ValueError, match=r"MctsParams\.choice = best \(allowed: .best_mean., .most_visited.\)"):
        soaring.MctsParams(choice="best")
    assert soaring.MctsParams(choice="most_visited").choice == soaring.MctsChoice.most_visited
    with pytest.raises(ValueError, match="FlightParams.sample_interval"):
        soaring.FlightParams(sample_interval=-0.5)
    with pytest.raises(ValueError, match="initial"):
        soaring.initial_state(soaring.Glider(), 50.0, 1, 0, "upside-down")
    g = soaring.Glider()
    bad = soaring.GliderState([0, 0, 0], [1, 0, 0], 0.1)
    with pytest.raises(ValueError, match="GliderState.bank"):
        g.validate(bad)
    with pytest.raises(ValueError, match=r"GliderState position: expected an array of shape \(3,\)"):
        soaring.GliderState([0, 0], [1, 0, 0])
    with pytest.raises(ValueError, match="Glider.accelerations bank"):
        g.accelerations(np.zeros((3, 3)), np.zeros((3, 3)), np.zeros(2))
    # NaN state: validation names it; a flight refuses it
    nan_state = soaring.GliderState([math.nan, 0, 0], [1, 0, 0], 0.0)
    with pytest.raises(ValueError, match="GliderState.position"):
        g.validate(nan_state)
    f = soaring.Flight(soaring.FourierWind(soaring.WindParams(n=8)), g)
    with pytest.raises(ValueError, match="GliderState.position"):
        f.add("random", nan_state, 1, 0)
    with pytest.raises(ValueError, match="kind"):
        f.add("clever", soaring.initial_state(g, 50.0, 1, 0), 1, 0)
    with pytest.raises(ValueError, match="start = a state of another model"):
        f.add("random", soaring.SailplaneState(), 1, 0)
    with pytest.raises(ValueError, match="Flight wind: expected a FourierWind"):
        soaring.Flight(soaring.WindParams(), g)
    with pytest.raises(ValueError, match="dynamics = balloon"):
        soaring.Flight(soaring.FourierWind(soaring.WindParams(n=8)), "balloon")
    with pytest.raises(ValueError, match="Flight dynamics: expected a Glider, a Sailplane or"):
        soaring.Flight(soaring.FourierWind(soaring.WindParams(n=8)), 3.0)


@pytest.mark.parametrize("dynamics,kind", [(0, 0), (0, 1), (0, 2), (1, 2), (1, 0)])
def test_flights_equal_cpp(dynamics, kind):
    """A short flight of each kind (few playouts), bit for bit against the
    same flight written with the C++ API."""
    names = ("random", "full", "partial")
    n, tau_c, seed, duration, gliders, playouts, depth, memory_samples = 8, 16.0, 21, 5.0, 2, 60, 6, 10
    wp = soaring.WindParams(n=n, tau_c=tau_c, seed=seed)
    d = soaring.Glider() if dynamics == 0 else soaring.Sailplane()
    planner = soaring.MctsParams(playouts=playouts, depth=depth)
    tracks = soaring.fly(wp, kinds=[names[kind]], gliders=gliders, duration=duration, dynamics=d,
                         planner=planner, memory_samples=memory_samples)[names[kind]]
    ref = oracle("flight", dynamics, kind, n, tau_c, seed, duration, gliders, playouts, depth,
                 memory_samples)
    assert len(tracks) == gliders
    for g, track in enumerate(tracks):
        assert track.dtype == soaring.FLIGHT_ROW_DTYPE
        assert len(track) == int(duration / 0.5) + 1
        assert same_bits(track_values(track).ravel(), ref[f"track{g}"])


def test_flight_object_and_gil():
    wind = soaring.FourierWind(soaring.WindParams(n=16, seed=2))
    g = soaring.Glider()
    f = soaring.Flight(wind, g)
    for i in range(3):
        f.add("random", soaring.initial_state(g, wind.box_length, 2, i), 2, i)
    stamps = []
    worker = threading.Thread(target=f.run, args=(20.0,))
    begin = time.perf_counter()
    worker.start()
    while worker.is_alive():
        stamps.append(time.perf_counter())
    worker.join()
    duration = time.perf_counter() - begin
    assert f.time == pytest.approx(20.0) and wind.time == pytest.approx(20.0)
    assert max(np.diff(stamps)) < 0.5 * duration
    d = f.track_dict(1)
    assert same_bits(d["z"], f.track(1)["z"]) and len(d["t"]) == 41
    assert set(f.budget(0)) == {"drag", "updraft", "gust"}
    with pytest.raises(IndexError):
        f.track(3)
    with pytest.raises(ValueError, match="Flight::add"):
        f.add("random", soaring.initial_state(g, wind.box_length, 2, 5), 2, 5)
    with pytest.raises(ValueError, match="Flight::run duration"):
        f.run(0.03)
    climb = soaring.glider_climb_rate(f.track(0), 5.0, 20.0)
    assert climb == soaring.climb_rate(f.track(0)["t"], f.track(0)["z"], 4.75, 20.25)
