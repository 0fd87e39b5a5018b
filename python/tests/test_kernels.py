"""Kernels and the Gaussian process against the C++ API (oracle:
soaring_py_oracle), vectorised evaluation, and argument checks."""

import math

import numpy as np
import pytest

import soaring
from conftest import oracle, same_bits


def rt_pairs(n, seed=3):
    rng = np.random.default_rng(seed)
    r = rng.uniform(0.0, 30.0, n)
    t = rng.uniform(-20.0, 20.0, n)
    r[:3] = [0.0, 0.0, 5.0]
    t[:3] = [0.0, 4.0, 0.0]
    return r, t


@pytest.mark.parametrize("kind,name", [(0, "KolmogorovKernel"), (1, "LatticeKernel"), (2, "table")])
def test_kernels_equal_cpp(kind, name):
    params = soaring.WindParams(n=16, tau_c=24.0, box_size=400.0)
    if kind == 0:
        k = soaring.KolmogorovKernel(params)
    elif kind == 1:
        k = soaring.LatticeKernel(params)
    else:
        k = soaring.partial_kernel_table(params, 20)
    r, t = rt_pairs(25)
    ref = oracle("kernel", kind, 16, 24.0, 400.0, stdin=np.stack([r, t], axis=1))
    values = k(r, t)
    assert values.shape == (25,)
    assert same_bits(values, ref["values"])
    assert same_bits(k(float(r[4]), float(t[4])), ref["values"][4])


def test_kernel_broadcasting_and_grid():
    params = soaring.WindParams(n=16, tau_c=32.0)
    k = soaring.LatticeKernel(params)
    rs = np.linspace(0.0, 20.0, 7)
    ts = np.array([0.0, 2.0, 10.0])
    grid = k(rs[:, None], ts[None, :])
    assert grid.shape == (7, 3)
    assert same_bits(grid[:, 1], k(rs, 2.0))
    assert np.allclose(k.evaluate_grid(rs, ts), grid, rtol=0, atol=1e-13)
    assert k(0.0, 0.0) == pytest.approx(1.0, abs=1e-15)  # normalised numerically
    kol = soaring.KolmogorovKernel(params)
    assert same_bits(kol.time_decay(ts), kol(0.0 * ts, ts))
    assert abs(kol.evaluate_grid(rs, ts) - kol(rs[:, None], ts[None, :])).max() < 1e-13
    with pytest.raises(ValueError, match="do not broadcast"):
        k(np.zeros(3), np.zeros(4))
    # NaN in, NaN out; empty in, empty out
    assert math.isnan(kol(math.nan, 1.0)) and math.isnan(k(math.nan, 0.0))
    assert kol(np.zeros(0), 1.0).shape == (0,)
    assert k.evaluate_grid([], [1.0]).shape == (0, 1)
    tab = soaring.partial_kernel_table(params, 10)
    assert tab.max_error < 1e-4
    assert math.isnan(tab(math.nan, 0.0))


def test_table_and_kernel_errors():
    params = soaring.WindParams(n=16)
    k = soaring.KolmogorovKernel(params)
    with pytest.raises(ValueError, match="Tabulated r_max"):
        soaring.TabulatedKernel(k, -1.0, 10.0)
    with pytest.raises(ValueError, match="TableOptions.r_cells"):
        soaring.TabulatedKernel(k, 10.0, 10.0, r_cells=1)
    with pytest.raises(ValueError, match="SquaredExponentialKernel.length"):
        soaring.SquaredExponentialKernel(length=0.0)
    with pytest.raises(ValueError, match="TabulatedKernel kernel"):
        soaring.TabulatedKernel(soaring.GpParams(), 10.0, 10.0)
    with pytest.raises(ValueError, match="kernel"):
        soaring.kernel_table("von-karman-x", soaring.WindParams(n=8), 10)
    with pytest.raises(ValueError, match="KolmogorovKernel::evaluate_grid r"):
        k.evaluate_grid([math.inf], [0.0])


def gp_data(seed=9, samples=30, queries=12):
    rng = np.random.default_rng(seed)
    t = 0.5 * np.arange(samples)
    x = np.cumsum(rng.normal(0.0, 0.5, size=(samples, 3)), axis=0)
    w = rng.normal(0.0, 0.1, size=(samples, 3))
    qt = rng.uniform(0.0, 20.0, queries)
    qx = x[-1] + rng.normal(0.0, 3.0, size=(queries, 3))
    return t, x, w, qt, qx


@pytest.mark.parametrize("memory_samples", [8, 50])
def test_gaussian_process_equals_cpp(memory_samples):
    """The partial-information glider's GP (the partial_kernel_table kernel):
    filled (50 samples kept > 30 observed) and sliding (8 kept)."""
    params = soaring.WindParams(n=16, tau_c=32.0)
    gp = soaring.GaussianProcess(soaring.partial_kernel_table(params, memory_samples),
                                 soaring.GpParams(memory_samples=memory_samples))
    t, x, w, qt, qx = gp_data()
    gp.observe_many(t[:10], x[:10], w[:10])
    for i in range(10, len(t)):
        gp.observe(t[i], x[i], w[i])
    stdin = np.concatenate([np.column_stack([t, x, w]).ravel(), np.column_stack([qt, qx]).ravel()])
    ref = oracle("gp", 16, 32.0, memory_samples, len(t), stdin=stdin)
    assert same_bits(gp.predict(qt, qx).ravel(), ref["mean"])
    assert same_bits(gp.variance(qt, qx), ref["variance"])
    assert same_bits(gp.predict(qt[3], qx[3]), ref["mean"][9:12])
    assert gp.variance(float(qt[3]), qx[3]) == ref["variance"][3]
    assert len(gp) == min(memory_samples, len(t))
    window = gp.samples()
    assert same_bits(window["t"], t[-len(gp):])
    assert same_bits(window["x"], x[-len(gp):])
    # one point at many times
    many = gp.predict(qt, qx[0])
    assert many.shape == (len(qt), 3) and same_bits(many[3], gp.predict(qt[3], qx[0]))
    clone = gp.copy()
    gp.observe(100.0, x[0], w[0])
    assert same_bits(clone.predict(qt, qx).ravel(), ref["mean"])


def test_gaussian_process_checks():
    gp = soaring.GaussianProcess(soaring.SquaredExponentialKernel(length=2.0, time=10.0, sigma2=0.01),
                                 soaring.GpParams(memory_samples=5))
    with pytest.raises(ValueError, match="GpParams.memory_samples"):
        soaring.GpParams(memory_samples=0)
    with pytest.raises(ValueError, match="GaussianProcess::observe t"):
        gp.observe(math.nan, [0, 0, 0], [0, 0, 0])
    with pytest.raises(ValueError, match="GaussianProcess::observe w"):
        gp.observe(0.0, [0, 0, 0], [0, math.inf, 0])
    assert len(gp) == 0
    assert gp.variance(0.0, [0.0, 0.0, 0.0]) == pytest.approx(0.01)
    assert same_bits(gp.predict(0.0, np.zeros((2, 3))), np.zeros((2, 3)))
    with pytest.raises(ValueError, match=r"GaussianProcess.observe x: expected an array of shape \(3,\)"):
        gp.observe(0.0, [0, 0], [0, 0, 0])
    with pytest.raises(ValueError, match=r"GaussianProcess.predict t: expected a number or an array of shape \(2,\)"):
        gp.predict(np.zeros(3), np.zeros((2, 3)))
    with pytest.raises(ValueError, match="same number of samples"):
        gp.observe_many(np.zeros(2), np.zeros((3, 3)), np.zeros((3, 3)))
    with pytest.raises(ValueError, match="GaussianProcess kernel: expected"):
        soaring.GaussianProcess(object())
    gp.observe(0.0, [0.0, 0.0, 0.0], [0.1, 0.0, 0.0])
    assert gp.predict(0.0, np.zeros((0, 3))).shape == (0, 3)
    assert np.all(np.isnan(gp.predict(math.nan, [0.0, 0.0, 0.0])))
