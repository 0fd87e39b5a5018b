"""Wind bindings against the C++ API (oracle: soaring_py_oracle, the same
headers and flags), and their argument checks."""

import copy
import math
import threading

import numpy as np
import pytest

import soaring
from conftest import oracle, same_bits


def random_points(n, box, seed=1):
    rng = np.random.default_rng(seed)
    return rng.uniform(-0.2 * box, 1.2 * box, size=(n, 3))


@pytest.mark.parametrize("n,tau_c,advances", [(16, 32.0, 0), (16, 16.0, 3), (8, math.inf, 2)])
def test_velocities_and_jets_equal_cpp(n, tau_c, advances):
    params = soaring.WindParams(n=n, tau_c=tau_c, sigma=0.7, box_size=420.0, seed=11)
    wind = soaring.FourierWind(params)
    for _ in range(advances):
        wind.advance(0.5)
    pts = random_points(37, wind.box_length)
    ref = oracle("wind", n, tau_c, 0.7, 420.0, 11, 0.5, advances, stdin=pts)
    assert same_bits(wind.velocities(pts).ravel(), ref["velocities"])
    w, jac = wind.jets(pts)
    jets = ref["jets"].reshape(-1, 4, 3)  # wind, dx, dy, dz per point
    assert same_bits(w, jets[:, 0])
    # jacobian[i, c, a] = d w_c / d x_a
    assert same_bits(jac, np.transpose(jets[:, 1:], (0, 2, 1)))
    # A single point: the same as in the batch (the library's guarantee).
    assert same_bits(wind.velocity(pts[5]), wind.velocities(pts)[5])
    assert same_bits(wind.velocities(pts[5]), wind.velocities(pts)[5])


def test_results_do_not_depend_on_threads():
    """The oracle on two OpenMP threads gives the module's values (one or two)."""
    params = soaring.WindParams(n=32, seed=4)
    wind = soaring.FourierWind(params)
    wind.advance(0.5)
    pts = random_points(40, wind.box_length, seed=2)  # 40 points: the batch forks
    ref = oracle("wind", 32, 32.0, 1.0, 500.0, 4, 0.5, 1, stdin=pts, env={"OMP_NUM_THREADS": "2"})
    assert same_bits(wind.velocities(pts).ravel(), ref["velocities"])


def test_lattice_and_spectrum_equal_cpp():
    wind = soaring.FourierWind(soaring.WindParams(n=8, seed=5))
    for oversample in (1, 2):
        lat = wind.lattice(oversample)
        m = 8 * oversample
        assert lat.shape == (3, m, m, m)
        ref = oracle("lattice", 8, 5, oversample)
        assert same_bits(lat.ravel(), ref["lattice"])
    # lattice point (i, j, k) is the field at (i, j, k) * box / M, to rounding
    lat = wind.lattice(1)
    h = wind.box_length / 8
    pts = np.array([[1, 2, 3], [7, 0, 5]], dtype=float) * h
    direct = wind.velocities(pts)
    assert np.allclose(lat[:, 1, 2, 3], direct[0], atol=1e-12)
    assert np.allclose(lat[:, 7, 0, 5], direct[1], atol=1e-12)
    spec = wind.shell_spectrum()
    ref = oracle("spectrum", 8, 5)
    assert same_bits(spec["k"], ref["k"]) and same_bits(spec["energy"], ref["energy"])
    assert np.array_equal(spec["modes"], ref["modes"].astype(np.int64))


def test_advance_copy_and_time():
    wind = soaring.FourierWind(soaring.WindParams(n=8, seed=2))
    twin = wind.copy()
    pts = random_points(5, wind.box_length)
    wind.advance(0.25)
    assert wind.time == 0.25 and wind.steps == 1 and twin.time == 0.0
    twin.advance(0.25)
    assert same_bits(wind.velocities(pts), twin.velocities(pts))
    assert same_bits(copy.deepcopy(wind).velocities(pts), wind.velocities(pts))


def test_invalid_parameters_raise_value_error_naming_them():
    cases = [
        (dict(n=3), "WindParams.n", "soaring: invalid WindParams.n = 3 (allowed: an even integer in [4, 512])"),
        (dict(n=514), "WindParams.n", None),
        (dict(box_size=-1.0), "WindParams.box_size", None),
        (dict(sigma=math.nan), "WindParams.sigma", None),
        (dict(tau_c=0.0), "WindParams.tau_c", None),
    ]
    for kwargs, name, message in cases:
        with pytest.raises(ValueError) as e:
            soaring.WindParams(**kwargs)
        assert isinstance(e.value, soaring.InvalidArgument)
        assert e.value.parameter == name
        assert name in str(e.value)
        if message:
            assert str(e.value) == message
    # Set afterwards: FourierWind validates, as in C++.
    p = soaring.WindParams()
    p.n = 7
    with pytest.raises(ValueError, match=r"WindParams\.n = 7"):
        soaring.FourierWind(p)
    with pytest.raises(TypeError, match="unexpected keyword argument 'tau'"):
        soaring.WindParams(tau=3.0)
    wind = soaring.FourierWind(soaring.WindParams(n=8))
    for dt in (0.0, -1.0, math.nan, math.inf):
        with pytest.raises(ValueError, match="FourierWind::advance dt"):
            wind.advance(dt)
    assert wind.time == 0.0
    with pytest.raises(ValueError, match="oversample"):
        wind.lattice(5)
    with pytest.raises(ValueError, match="Scales.velocity"):
        soaring.Scales(velocity=-1.0)
    # replace(): a validated copy
    q = soaring.WindParams(n=8).replace(tau_c=soaring.WindParams.frozen)
    assert q.is_frozen and q.n == 8
    with pytest.raises(ValueError, match="WindParams.n"):
        q.replace(n=5)


def test_bad_shapes_nan_and_empty_arrays():
    wind = soaring.FourierWind(soaring.WindParams(n=8))
    for bad in (np.zeros((4, 2)), np.zeros(4), np.zeros((2, 3, 1)), np.zeros((0,))):
        with pytest.raises(ValueError, match=r"FourierWind\.velocities points: expected an array of shape \(n, 3\)"):
            wind.velocities(bad)
        with pytest.raises(ValueError, match=r"FourierWind\.jets points"):
            wind.jets(bad)
    for bad in ("abc", None, [[1j, 2, 3]], [[object(), 1, 2]]):
        with pytest.raises(ValueError, match="FourierWind.velocities points"):
            wind.velocities(bad)
    with pytest.raises(ValueError, match=r"FourierWind\.velocity x: expected an array of shape \(3,\)"):
        wind.velocity([1.0, 2.0])
    assert wind.velocities(np.zeros((0, 3))).shape == (0, 3)
    w, j = wind.jets(np.zeros((0, 3)))
    assert w.shape == (0, 3) and j.shape == (0, 3, 3)
    out = wind.velocities([[np.nan, 0, 0], [0, np.inf, 0], [1.0, 2.0, 3.0]])
    assert np.all(np.isnan(out[:2])) and np.all(np.isfinite(out[2]))
    # integers and lists are converted; non-contiguous views too
    pts = random_points(6, wind.box_length)
    assert same_bits(wind.velocities(pts.tolist()), wind.velocities(pts))
    fortran = np.asfortranarray(pts)
    assert same_bits(wind.velocities(fortran), wind.velocities(pts))
    assert same_bits(wind.velocities(np.ones((2, 3), dtype=np.int32)), wind.velocities(np.ones((2, 3))))


def test_scales_conversions():
    s = soaring.Scales.standard()
    x = np.array([[1.0, 2.0], [3.0, 4.0]])
    assert np.array_equal(s.length_to_nd(x), x / s.length)
    assert s.length_to_si(2.0) == 2.0 * s.length
    assert isinstance(s.time_to_nd(3.0), float)
    assert soaring.Scales.paper() == soaring.Scales(velocity=10.0, time=1.0)


def test_gil_is_released_during_batches():
    """While one thread evaluates a long batch, the interpreter keeps running
    another (the largest pause of a Python loop stays far below the call's
    duration), and two concurrent batches give the serial result."""
    import time

    wind = soaring.FourierWind(soaring.WindParams(n=32, seed=8))
    pts = random_points(30000, wind.box_length)
    start = time.perf_counter()
    serial = wind.velocities(pts)
    duration = time.perf_counter() - start
    results = [None, None]

    def work(i):
        results[i] = wind.velocities(pts)

    threads = [threading.Thread(target=work, args=(i,)) for i in range(2)]
    for t in threads:
        t.start()
    stamps = [time.perf_counter()]
    while any(t.is_alive() for t in threads):
        stamps.append(time.perf_counter())
    for t in threads:
        t.join()
    assert same_bits(results[0], serial) and same_bits(results[1], serial)
    assert max(np.diff(stamps)) < 0.5 * duration, (max(np.diff(stamps)), duration)
