#!/usr/bin/env python3
"""Fuzz driver of the Python module's argument conversions (docs/python.md#limits).

    PYTHONPATH=<build>/python python3 python/tests/fuzz_conversions.py --seconds 30 [--seed S]

For the given time it calls entry points of soaring chosen at random (the
parameter structs' constructors and replace(), the functions, methods and
constructors of the module, the environments' constructors, reset() and
step()) with arguments drawn from a pool: small valid values, negative and
huge integers, NaN, infinities and -0.0, booleans, strings (with a newline, a
NUL, long text), bytes, None, lists, tuples, dicts, NumPy scalars and arrays
of odd shapes and dtypes, and objects of other types (some whose __repr__,
__index__ or __float__ raise). Most arguments of a call are valid ones, so
that the one that is not reaches the conversion it tests.

Every call must return or raise soaring.InvalidArgument, ValueError,
TypeError or IndexError (a call that may raise something else says so in its
entry: RuntimeError for the environments' step() after the episode's end,
PoolError when a hostile pool object raises from its own methods).
InvalidArgument and ValueError messages must be one line, and an
InvalidArgument must carry its `parameter`. Anything else is a failure: the
call is printed and the driver exits 1, as it does when a call crashes the
interpreter or runs longer than --call-timeout seconds (the calls run in a
child process, which writes each call's description to a file before making
it). Valid calls are cheap: wind fields of n <= 16, short flights and
episodes, planners of a few playouts, and the address space is capped
(--memory-gib).

Prints the number of calls made (and per second) and exits 0 when every call
behaved.
"""

import argparse
import decimal
import fractions
import math
import os
import random
import subprocess
import sys
import tempfile
import threading
import time
import traceback
import warnings

import numpy as np


class PoolError(Exception):
    """Raised by the pool's hostile objects from their own methods."""


class BadRepr:
    def __repr__(self):
        raise PoolError("repr")


class BadIndex:
    def __index__(self):
        raise PoolError("index")

    def __repr__(self):
        return "BadIndex()"


class BadFloat:
    def __float__(self):
        raise PoolError("float")

    def __repr__(self):
        return "BadFloat()"


class BadLen:
    """A sequence whose length raises."""

    def __len__(self):
        raise PoolError("len")

    def __getitem__(self, i):
        raise PoolError("getitem")

    def __repr__(self):
        return "BadLen()"


class MultiLineRepr:
    def __repr__(self):
        return "line one\nline two"


def calm_wind(x, t):
    return (0.0, 0.0, 0.0)


def bad_wind(x, t):
    raise PoolError("wind")


class Labelled:
    """A pool value and the text that describes it in a reported call."""

    __slots__ = ("value", "label")

    def __init__(self, value, label):
        self.value = value
        self.label = label


def values_pool(soaring, ctx):
    """The shared pool: (value, label) pairs."""
    nan, inf = math.nan, math.inf
    items = [
        # integers
        (0, "0"), (1, "1"), (2, "2"), (3, "3"), (-1, "-1"), (16, "16"),
        (2**31 - 1, "2**31 - 1"), (2**31, "2**31"), (-2**31 - 1, "-2**31 - 1"),
        (2**63, "2**63"), (2**64, "2**64"), (-2**63 - 1, "-2**63 - 1"), (10**30, "10**30"),
        (10**400, "10**400"),
        # floats
        (0.0, "0.0"), (-0.0, "-0.0"), (0.05, "0.05"), (0.5, "0.5"), (1.0, "1.0"), (1.5, "1.5"),
        (-1.0, "-1.0"), (16.0, "16.0"), (1e-300, "1e-300"), (1e300, "1e300"), (nan, "nan"),
        (inf, "inf"), (-inf, "-inf"),
        # booleans
        (True, "True"), (False, "False"),
        # text
        ("", "''"), ("x", "'x'"), ("1", "'1'"), ("paper", "'paper'"), ("random", "'random'"),
        ("uct", "'uct'"), ("kolmogorov", "'kolmogorov'"), ("pruned", "'pruned'"),
        ("glider", "'glider'"), ("sailplane", "'sailplane'"), ("best_mean", "'best_mean'"),
        ("a\nb", "'a\\nb'"), ("nul\x00", "'nul\\x00'"), ("\u00e9" * 300, "'\u00e9' * 300"),
        ("\ud800", "'\\ud800'"), (b"random", "b'random'"), (b"\xff", "b'\\xff'"),
        # None and containers
        (None, "None"), ([], "[]"), ([0], "[0]"), ([0, 1], "[0, 1]"), ([1.5], "[1.5]"),
        (["x"], "['x']"), ([None], "[None]"), ([[0, 1]], "[[0, 1]]"), ([0.0, 0.0, 0.0], "[0.0, 0.0, 0.0]"),
        ([0, 1, 2, 3, 4], "[0, 1, 2, 3, 4]"), ([True], "[True]"), ([10**30], "[10**30]"),
        ([-1], "[-1]"), ([[0.0, 0.0, 0.0]], "[[0.0, 0.0, 0.0]]"), ([[1.0], [2.0, 3.0]], "[[1.0], [2.0, 3.0]]"),
        ((0.0, 0.0, 0.0), "(0.0, 0.0, 0.0)"), ((1, 0, 0), "(1, 0, 0)"), ((), "()"),
        ({}, "{}"), ({"n": 8}, "{'n': 8}"), ({"field": -1}, "{'field': -1}"),
        ({"field": 0, "glider": 1}, "{'field': 0, 'glider': 1}"),
        (range(3), "range(3)"),
        # NumPy scalars
        (np.int64(3), "np.int64(3)"), (np.int32(-1), "np.int32(-1)"),
        (np.uint64(2**64 - 1), "np.uint64(2**64 - 1)"), (np.int8(1), "np.int8(1)"),
        (np.float32(0.5), "np.float32(0.5)"), (np.float64(nan), "np.float64(nan)"),
        (np.bool_(True), "np.bool_(True)"), (np.complex128(1j), "np.complex128(1j)"),
        # NumPy arrays
        (np.array(1.5), "np.array(1.5)"), (np.array(3), "np.array(3)"),
        (np.array(True), "np.array(True)"), (np.zeros(3), "np.zeros(3)"),
        (np.ones((2, 3)), "np.ones((2, 3))"), (np.zeros((0, 3)), "np.zeros((0, 3))"),
        (np.zeros((3, 3, 3)), "np.zeros((3, 3, 3))"), (np.zeros((4, 4)), "np.zeros((4, 4))"),
        (np.arange(3, dtype=np.int8), "np.arange(3, dtype=np.int8)"),
        (np.array([1 + 1j, 0, 0]), "np.array([1 + 1j, 0, 0])"),
        (np.array(["a", "b", "c"]), "np.array(['a', 'b', 'c'])"),
        (np.array([None] * 3, dtype=object), "np.array([None] * 3, dtype=object)"),
        (np.zeros(3, dtype=np.float16), "np.zeros(3, dtype=np.float16)"),
        (np.full(3, nan), "np.full(3, nan)"), (np.full((2, 3), inf), "np.full((2, 3), inf)"),
        (np.zeros(3, dtype=bool), "np.zeros(3, dtype=bool)"),
        (np.zeros((3, 6))[:, ::2], "np.zeros((3, 6))[:, ::2]"),
        (np.zeros((1, 3), dtype=">f8"), "np.zeros((1, 3), dtype='>f8')"),
        (np.arange(5), "np.arange(5)"), (np.array([0, 1]), "np.array([0, 1])"),
        (np.array([[0, 1]]), "np.array([[0, 1]])"), (np.zeros(0), "np.zeros(0)"),
        (np.linspace(0.0, 1.0, 7), "np.linspace(0.0, 1.0, 7)"),
        # other objects
        (object(), "object()"), (decimal.Decimal("1.5"), "Decimal('1.5')"),
        (fractions.Fraction(1, 3), "Fraction(1, 3)"), (1j, "1j"), (BadRepr(), "BadRepr()"),
        (BadIndex(), "BadIndex()"), (BadFloat(), "BadFloat()"), (BadLen(), "BadLen()"),
        (MultiLineRepr(), "MultiLineRepr()"), (calm_wind, "calm_wind"), (bad_wind, "bad_wind"),
        (soaring, "soaring"), (ValueError, "ValueError"),
    ]
    items += [(v, label) for label, v in ctx.pool_objects().items()]
    return [Labelled(v, label) for v, label in items]


class Context:
    """The valid objects calls take (small and cheap), some remade now and then."""

    def __init__(self, soaring):
        self.s = soaring
        s = soaring
        self.wind = s.WindParams(n=8, tau_c=16.0)
        self.wind16 = s.WindParams(n=16, seed=3)
        self.frozen = s.WindParams(n=8, tau_c=s.WindParams.frozen)
        self.planner = s.MctsParams(playouts=4, depth=2)
        self.flight_params = s.FlightParams()
        self.gp_params = s.GpParams(memory_samples=4)
        self.glider = s.Glider()
        self.sailplane = s.Sailplane()
        self.glider_state = s.GliderState()
        self.sailplane_state = s.SailplaneState()
        self.se = s.SquaredExponentialKernel()
        self.kolmogorov = s.KolmogorovKernel(self.wind)
        self.lattice = s.LatticeKernel(self.wind)
        self.table = s.TabulatedKernel(self.lattice, 1.0, 1.0, r_cells=8, t_cells=2,
                                       random_checks=8)
        self.gp = s.GaussianProcess(self.se, self.gp_params)
        self.calls = 0
        self.remake()

    def remake(self):
        s = self.s
        self.field = s.FourierWind(self.wind)
        self.flight = s.Flight(s.FourierWind(self.wind), self.glider)
        self.flight.add("random", None, 1, 0)
        self.core = s.EnvCore(self.wind, self.glider, history=2, memory_samples=4,
                              planner=self.planner)
        self.core_reset = False
        self.gp = s.GaussianProcess(self.se, self.gp_params)

    def tick(self):
        """Called after every call: remakes the stateful objects every 300 calls
        (and a flight past 1000 s)."""
        self.calls += 1
        if self.calls % 300 == 0 or self.flight.time > 1000.0:
            self.remake()

    def started_core(self):
        if not self.core_reset:
            self.core.reset(1, [0, 1])
            self.core_reset = True
        return self.core

    def pool_objects(self):
        s = self.s
        return {
            "WindParams(n=8, tau_c=16)": self.wind, "WindParams(n=16, seed=3)": self.wind16,
            "WindParams(n=8, frozen)": self.frozen, "MctsParams(playouts=4, depth=2)": self.planner,
            "FlightParams()": self.flight_params, "GpParams(memory_samples=4)": self.gp_params,
            "Glider()": self.glider, "Sailplane()": self.sailplane,
            "GliderState()": self.glider_state, "SailplaneState()": self.sailplane_state,
            "SquaredExponentialKernel()": self.se, "LatticeKernel(n=8)": self.lattice,
            "TabulatedKernel(lattice)": self.table, "Scales()": s.Scales(),
            "MctsChoice.best_mean": s.MctsChoice.best_mean, "GustTerm.residual": s.GustTerm.residual,
            "GliderParams()": s.GliderParams(), "SailplaneParams()": s.SailplaneParams(),
        }


# An entry: a name, a function making the callable (called per call), its
# parameters as (name, valid value maker, how: "p" positional or keyword,
# "k" keyword only, "o" positional only, optional: may be left out), the
# exception types it may raise besides the four, values it must never get
# (labels: a default that would make the call expensive), a hook run after
# the call, and whether its arguments are checked (then a call that fits the
# signature must not raise pybind11's "incompatible function arguments").
class Entry:
    def __init__(self, name, target, params=(), extra=(), never=(), after=None, weight=1.0,
                 checked=True):
        self.name = name
        self.target = target
        self.params = params
        self.extra = tuple(extra)
        self.never = set(never)
        self.after = after
        self.weight = weight
        self.checked = checked


def P(name, valid, how="p", optional=False):
    return (name, valid, how, optional)


def entries(s, ctx):
    import soaring.env as senv

    c = ctx
    const = lambda v: (lambda: v)  # noqa: E731
    zeros3 = lambda: np.zeros(3)  # noqa: E731
    out = []

    # ---- parameter structs: constructors and replace() with random fields ----
    structs = [s.Scales, s.WindParams, s.GliderParams, s.SailplaneParams, s.MctsParams,
               s.FlightParams, s.GpParams, s.SquaredExponentialKernel]
    for cls in structs:
        fields = [P(f, lambda cls=cls, f=f: getattr(cls(), f), "k", True) for f in cls.fields]
        out.append(Entry(f"{cls.__name__}(**kw)", const(cls), fields, weight=0.5))
        out.append(Entry(f"{cls.__name__}().replace(**kw)", lambda cls=cls: cls().replace, fields,
                         weight=0.5))

    # ---- Scales ----
    out += [
        Entry("Scales.from_gravity", const(s.Scales.from_gravity),
              [P("g", const(9.81)), P("v_c", const(10.0), optional=True)]),
        Entry("Scales.from_length_and_gravity", const(s.Scales.from_length_and_gravity),
              [P("l_c", const(10.0)), P("g", const(9.81))]),
        Entry("Scales.__eq__", lambda: s.Scales().__eq__, [P("other", lambda: s.Scales(), "o")]),
    ]
    for conv in ("length_to_nd", "time_to_nd", "velocity_to_nd", "length_to_si", "time_to_si",
                 "velocity_to_si"):
        out.append(Entry(f"Scales.{conv}", lambda conv=conv: getattr(s.Scales(), conv),
                         [P("x", const(1.0))], weight=0.3))

    # ---- FourierWind ----
    out += [
        Entry("FourierWind", const(s.FourierWind), [P("params", const(c.wind))]),
        Entry("FourierWind.velocity", lambda: c.field.velocity, [P("x", zeros3)]),
        Entry("FourierWind.velocities", lambda: c.field.velocities, [P("points", lambda: np.zeros((2, 3)))]),
        Entry("FourierWind.jets", lambda: c.field.jets, [P("points", lambda: np.zeros((2, 3)))]),
        Entry("FourierWind.advance", lambda: c.field.advance, [P("dt", const(0.5))]),
        Entry("FourierWind.lattice", lambda: c.field.lattice,
              [P("oversample", const(1), optional=True), P("method", const("pruned"), optional=True)]),
        Entry("FourierWind.shell_spectrum", lambda: c.field.shell_spectrum, [], weight=0.2),
        Entry("FourierWind.coefficient", lambda: c.field.coefficient,
              [P("component", const(0)), P("nx", const(1)), P("ny", const(0)), P("nz", const(0))]),
        Entry("FourierWind.mode_variance", lambda: c.field.mode_variance,
              [P("nx", const(1)), P("ny", const(0)), P("nz", const(0))]),
        Entry("FourierWind.mode_time_scale", lambda: c.field.mode_time_scale,
              [P("nx", const(1)), P("ny", const(0)), P("nz", const(0))]),
        Entry("FourierWind.__deepcopy__", lambda: c.field.__deepcopy__, [P("memo", dict)], weight=0.2,
              checked=False),
    ]

    # ---- kernels ----
    for kname, kernel in (("KolmogorovKernel", lambda: c.kolmogorov),
                          ("LatticeKernel", lambda: c.lattice),
                          ("SquaredExponentialKernel", lambda: c.se),
                          ("TabulatedKernel", lambda: c.table)):
        out.append(Entry(f"{kname}.__call__", kernel, [P("r", const(0.5)), P("t", const(0.5))]))
    out += [
        Entry("KolmogorovKernel", const(s.KolmogorovKernel), [P("params", const(c.wind))]),
        Entry("LatticeKernel", const(s.LatticeKernel), [P("params", const(c.wind))]),
        Entry("KolmogorovKernel.quadrature", lambda: c.kolmogorov.quadrature,
              [P("r", const(0.5)), P("t", const(0.5))]),
        Entry("KolmogorovKernel.time_decay", lambda: c.kolmogorov.time_decay, [P("t", const(0.5))]),
        Entry("KolmogorovKernel.evaluate_grid", lambda: c.kolmogorov.evaluate_grid,
              [P("rs", lambda: np.linspace(0.0, 2.0, 4)), P("ts", lambda: np.zeros(2))]),
        Entry("KolmogorovKernel.time_scale", lambda: c.kolmogorov.time_scale, [P("k", const(1.0))]),
        Entry("LatticeKernel.time_decay", lambda: c.lattice.time_decay, [P("t", const(0.5))]),
        Entry("LatticeKernel.evaluate_grid", lambda: c.lattice.evaluate_grid,
              [P("rs", lambda: np.linspace(0.0, 2.0, 4)), P("ts", lambda: np.zeros(2))]),
        Entry("TabulatedKernel", const(s.TabulatedKernel),
              [P("kernel", const(c.lattice)), P("r_max", const(1.0)), P("t_max", const(1.0)),
               P("r_cells", const(8), "k", True), P("t_cells", const(2), "k", True),
               P("random_checks", const(8), "k", True), P("seed", const(1), "k", True)]),
        Entry("kernel_table", const(s.kernel_table),
              [P("kernel", const("kolmogorov")), P("wind", const(c.wind)),
               P("memory_samples", const(4)), P("planner", const(c.planner)),
               P("decision_interval", const(0.5), optional=True),
               P("sample_interval", const(0.5), optional=True)], weight=0.3),
        Entry("partial_kernel_table", const(s.partial_kernel_table),
              [P("wind", const(c.wind)), P("memory_samples", const(4)),
               P("planner", const(c.planner)), P("decision_interval", const(0.5), optional=True),
               P("sample_interval", const(0.5), optional=True)], weight=0.3),
    ]

    # ---- the Gaussian process ----
    out += [
        Entry("GaussianProcess", const(s.GaussianProcess),
              [P("kernel", const(c.se)), P("params", const(c.gp_params), optional=True)]),
        Entry("GaussianProcess.observe", lambda: c.gp.observe,
              [P("t", const(0.0)), P("x", zeros3), P("w", zeros3)]),
        Entry("GaussianProcess.observe_many", lambda: c.gp.observe_many,
              [P("t", lambda: np.zeros(2)), P("x", lambda: np.zeros((2, 3))),
               P("w", lambda: np.zeros((2, 3)))]),
        Entry("GaussianProcess.predict", lambda: c.gp.predict, [P("t", const(0.0)), P("x", zeros3)]),
        Entry("GaussianProcess.variance", lambda: c.gp.variance, [P("t", const(0.0)), P("x", zeros3)]),
        Entry("GaussianProcess.samples", lambda: c.gp.samples, [], weight=0.2),
        Entry("GaussianProcess.refactor", lambda: c.gp.refactor, [], weight=0.2),
    ]

    # ---- dynamics ----
    for dname, dyn, state in (("Glider", lambda: c.glider, lambda: c.glider_state.copy()),
                              ("Sailplane", lambda: c.sailplane, lambda: c.sailplane_state.copy())):
        out += [
            Entry(f"{dname}.step", lambda dyn=dyn: dyn().step,
                  [P("state", state), P("t", const(0.0)), P("h", const(0.05)), P("wind", zeros3)]),
            Entry(f"{dname}.energy", lambda dyn=dyn: dyn().energy, [P("state", state), P("w", zeros3)]),
            Entry(f"{dname}.acceleration", lambda dyn=dyn: dyn().acceleration,
                  [P("state", state), P("w", zeros3)]),
            Entry(f"{dname}.drag_power", lambda dyn=dyn: dyn().drag_power,
                  [P("state", state), P("w", zeros3)]),
            Entry(f"{dname}.moves", lambda dyn=dyn: dyn().moves, [P("state", state)]),
            Entry(f"{dname}.allowed", lambda dyn=dyn: dyn().allowed,
                  [P("state", state), P("move", const(0))]),
            Entry(f"{dname}.hold", lambda dyn=dyn: dyn().hold, [P("state", state), P("move", const(0))]),
            Entry(f"{dname}.apply", lambda dyn=dyn: dyn().apply, [P("state", state), P("move", const(0))]),
            Entry(f"{dname}.validate", lambda dyn=dyn: dyn().validate, [P("state", state)]),
            Entry(f"{dname}.start", lambda dyn=dyn: dyn().start,
                  [P("x", zeros3), P("heading", const(0.0)), P("kind", const("paper"), optional=True),
                   P("r01", const(0.0), optional=True)]),
            Entry(f"{dname}.control_index", lambda dyn=dyn: dyn().control_index, [P("state", state)]),
            Entry(f"{dname}.bank", lambda dyn=dyn: dyn().bank, [P("state", state)]),
            Entry(f"{dname}.lift_coefficient", lambda dyn=dyn: dyn().lift_coefficient,
                  [P("state", state)]),
        ]
    out += [
        Entry("Glider", const(s.Glider), [P("params", lambda: s.GliderParams(), optional=True)]),
        Entry("Sailplane", const(s.Sailplane), [P("params", lambda: s.SailplaneParams(), optional=True)]),
        Entry("Glider.set_bank", lambda: c.glider.set_bank,
              [P("state", lambda: c.glider_state.copy()), P("bank", const(0.0))]),
        Entry("Glider.accelerations", lambda: c.glider.accelerations,
              [P("u", lambda: np.ones((2, 3))), P("w", lambda: np.zeros((2, 3))), P("bank", const(0.0))]),
        Entry("Sailplane.drag_coefficient", lambda: c.sailplane.drag_coefficient, [P("cl", const(0.8))]),
        Entry("Sailplane.lift_level", lambda: c.sailplane.lift_level,
              [P("state", lambda: c.sailplane_state.copy())]),
        Entry("Sailplane.steady_glide_velocity", lambda: c.sailplane.steady_glide_velocity,
              [P("cl", const(0.8)), P("heading", const(0.0), optional=True)]),
        Entry("Sailplane.bank_move", const(s.Sailplane.bank_move), [P("move", const(1))]),
        Entry("Sailplane.lift_move", const(s.Sailplane.lift_move), [P("move", const(1))]),
        Entry("Sailplane.move_code", const(s.Sailplane.move_code),
              [P("bank", const(1)), P("lift", const(-1))]),
        Entry("GliderState", const(s.GliderState),
              [P("position", zeros3, optional=True), P("velocity", lambda: np.array([1.0, 0.0, 0.0]), optional=True),
               P("bank", const(0.0), optional=True)]),
        Entry("SailplaneState", const(s.SailplaneState),
              [P("position", zeros3, optional=True), P("velocity", lambda: np.array([1.0, 0.0, 0.0]), optional=True),
               P("bank", const(0.0), optional=True), P("lift_coefficient", const(0.8), optional=True)]),
        Entry("initial_state", const(s.initial_state),
              [P("dynamics", const(c.glider)), P("box_length", const(50.0)), P("seed", const(1)),
               P("index", const(0)), P("kind", const("paper"), optional=True)]),
        Entry("MctsChoice", const(s.MctsChoice), [P("value", const("best_mean"))]),
        Entry("GustTerm", const(s.GustTerm), [P("value", const(0))]),
        Entry("climb_rate", const(s.climb_rate),
              [P("t", lambda: np.arange(4.0)), P("z", lambda: np.arange(4.0)), P("t0", const(0.0)),
               P("t1", const(3.0))]),
        Entry("FlightParams.validate_for", lambda: s.FlightParams().validate_for, [P("dt", const(0.05))]),
    ]

    # ---- flights ----
    out += [
        Entry("Flight", const(s.Flight),
              [P("wind", lambda: s.FourierWind(c.wind)), P("dynamics", const(c.glider)),
               P("params", const(c.flight_params), optional=True)]),
        Entry("Flight.add", lambda: s.Flight(s.FourierWind(c.wind), c.glider).add,
              [P("kind", const("random")), P("start", const(None), optional=True),
               P("seed", const(1), optional=True), P("glider", const(0), optional=True),
               P("planner", const(c.planner), "k", True), P("memory_samples", const(4), "k", True),
               P("kernel", const(None), "k", True), P("tree_policy", const("uct"), "k", True),
               P("segment_map", const(False), "k", True), P("initial", const("paper"), "k", True)]),
        Entry("Flight.run", lambda: c.flight.run, [P("duration", const(0.5))]),
    ]
    for method in ("track", "track_dict", "state", "budget", "kind"):
        out.append(Entry(f"Flight.{method}", lambda method=method: getattr(c.flight, method),
                         [P("i", const(0))]))

    # ---- the study ----
    def study_cli():
        return lambda *a, **k: (_refuse_runnable(a, k), s._soaring.study_cli(*a, **k))[1]

    out += [
        Entry("field_seed", const(s.field_seed), [P("seed", const(1)), P("field", const(0))]),
        Entry("study_cli", study_cli, [P("args", const(5))]),
        Entry("set_num_threads", const(s.set_num_threads), [P("n", const(1))],
              after=lambda: s.set_num_threads(1)),
    ]

    # ---- the environment's core ----
    core_params = [
        P("wind", const(c.wind)), P("dynamics", const(c.glider)),
        P("flight", const(c.flight_params), "k", True), P("history", const(2), "k", True),
        P("memory_samples", const(4), "k", True), P("gp_points", const(None), "k", True),
        P("planner", const(c.planner), "k", True), P("initial", const("paper"), "k", True),
        P("field_cache", const(2), "k", True)]
    before_reset = (ValueError,)
    out += [
        Entry("EnvCore", const(s.EnvCore), core_params),
        Entry("EnvCore.reset", lambda: c.started_core().reset,
              [P("field_seed", const(1)), P("gliders", const([0, 1]))], weight=0.5),
        Entry("EnvCore.step", lambda: c.started_core().step,
              [P("moves", lambda: [0] * c.core.gliders)], extra=before_reset),
        Entry("EnvCore.plan", lambda: c.started_core().plan, [P("kind", const("random"))]),
        Entry("EnvCore.track", lambda: c.started_core().track, [P("g", const(0))]),
        Entry("EnvCore.state", lambda: c.started_core().state, [P("g", const(0))]),
        Entry("EnvCore.observation", lambda: c.started_core().observation, [], weight=0.2),
    ]

    # ---- the environments (constructor, then reset() and a few step()s) ----
    env_params = [
        P("wind", const(c.wind), "k"), P("dynamics", const(None), "k", True),
        P("episode_seconds", const(1.0), "k"), P("fields", const(2), "k", True),
        P("seed", const(1), "k", True), P("gliders_per_field", const(4), "k", True),
        P("history", const(2), "k", True), P("memory_samples", const(4), "k"),
        P("gp_points", const(()), "k", True), P("planner", const(c.planner), "k"),
        P("flight", const(None), "k", True), P("initial", const("paper"), "k", True)]
    rng_env = random.Random(0)

    def env_run(cls, **fixed):
        def run(**kw):
            env = cls(**fixed, **kw)
            seed = rng_env.choice([None, 1, 2, 3, -1, 1.5, "x", 2**64])
            options = rng_env.choice([None, None, {}, {"field": 0}, {"glider": 1},
                                      {"gliders": [0, 1]}, {"field": -1}, {"field": 10**30},
                                      {"glider": "x"}, "x", [1]])
            env.reset(seed=seed, options=options)
            for _ in range(rng_env.choice([1, 2, 2, 3])):  # 3: past a 1 s episode's end
                env.step(ctx_actions(env, rng_env))
            return env
        return run

    runtime = (RuntimeError,)  # step() after the episode's end
    out += [
        Entry("SoaringEnv", lambda: env_run(senv.SoaringEnv), env_params, extra=runtime,
              never={"None"}, weight=2.0),
        Entry("SoaringVectorEnv", lambda: env_run(senv.SoaringVectorEnv),
              env_params + [P("num_gliders", const(2), "k", True),
                            P("autoreset_mode", const("next_step"), "k", True)],
              extra=runtime, never={"None"}, weight=2.0),
    ]
    return out


ACTIONS = None  # the pool, set in child()


def ctx_actions(env, rng):
    """A step() action: a valid one, or a pool value."""
    import soaring.env as senv
    if rng.random() < 0.85:
        if isinstance(env, senv.SoaringVectorEnv):
            return [rng.randrange(env.single_action_space.n) for _ in range(env.num_gliders)]
        return rng.randrange(env.action_space.n)
    return rng.choice(ACTIONS).value


def _refuse_runnable(args, kwargs):
    """study_cli with a list of strings would run the study program: such
    argument lists are not fuzzed (only conversions of other values)."""
    for v in list(args) + list(kwargs.values()):
        if isinstance(v, (str, bytes, dict)) or not hasattr(v, "__iter__"):
            continue
        try:
            items = list(v)
        except PoolError:
            continue
        if all(isinstance(x, (str, bytes)) for x in items):
            if not any(isinstance(x, str) and "\x00" in x for x in items):
                raise _Skip()


class _Skip(Exception):
    """The generated call is one the driver does not make."""


ALLOWED = None  # set in child(): (InvalidArgument, ValueError, TypeError, IndexError)


def make_call(entry, rng, pool):
    """(args, kwargs, description, fits) of one call of `entry`; `fits`: the
    arguments fit the signature (no unknown keyword, none too many)."""
    args, kwargs, parts = [], {}, []
    positional_ok = True
    # About one argument of a call from the pool (at most 30% of them).
    from_pool = min(0.3, 1.5 / max(1, len(entry.params)))
    for name, valid, how, optional in entry.params:
        if optional and rng.random() < 0.25:
            positional_ok = False  # a later positional would shift
            continue
        if rng.random() >= from_pool:
            value, label = valid(), "<valid>"
        else:
            item = rng.choice(pool)
            while item.label in entry.never:
                item = rng.choice(pool)
            value, label = item.value, item.label
        by_keyword = how == "k" or (how == "p" and (not positional_ok or rng.random() < 0.3))
        if how == "o":
            by_keyword = False
        if by_keyword:
            kwargs[name] = value
            positional_ok = False
            parts.append(f"{name}={label}")
        else:
            if not positional_ok:
                kwargs[name] = value
                parts.append(f"{name}={label}")
            else:
                args.append(value)
                parts.append(label)
    # Now and then a call that does not fit: an unknown keyword or one
    # positional too many.
    r = rng.random()
    fits = True
    if r < 0.03:
        kwargs["no_such_parameter"] = 1
        parts.append("no_such_parameter=1")
        fits = False
    elif r < 0.06:
        args.append(0)
        parts.insert(len(args) - 1, "0")
        fits = False
    return args, kwargs, f"{entry.name}({', '.join(parts)})", fits


def check(entry, error, allowed, fits):
    """None if `error` (raised by a call of `entry`) is one it may raise, else why not."""
    import soaring
    if (fits and entry.checked and isinstance(error, TypeError)
            and ("incompatible function arguments" in str(error)
                 or "incompatible constructor arguments" in str(error))):
        return "pybind11's TypeError for arguments that fit the signature"
    if isinstance(error, soaring.InvalidArgument):
        message = str(error)
        if "\n" in message.strip():
            return "InvalidArgument message of several lines"
        if not hasattr(error, "parameter"):
            return "InvalidArgument without .parameter"
        return None
    if isinstance(error, ValueError):
        if "\n" in str(error).strip():
            return "ValueError message of several lines"
        return None
    if isinstance(error, allowed + entry.extra + (PoolError,)):
        return None
    return f"unexpected {type(error).__name__}"


class Watchdog(threading.Thread):
    """Exits the process when one call runs longer than `limit` seconds (a
    call that holds the GIL throughout is caught by the parent's timeout)."""

    def __init__(self, limit):
        super().__init__(daemon=True)
        self.limit = limit
        self.started_at = None
        self.description = ""

    def run(self):
        while True:
            time.sleep(0.25)
            t = self.started_at
            if t is not None and time.monotonic() - t > self.limit:
                sys.stderr.write(f"fuzz_conversions: FAIL: hang: {self.description} ran longer "
                                 f"than {self.limit} s\n")
                sys.stderr.flush()
                os._exit(3)


def child(options):
    global ALLOWED, ACTIONS
    import resource
    import faulthandler
    faulthandler.enable()
    limit = int(options.memory_gib * 2**30)
    resource.setrlimit(resource.RLIMIT_AS, (limit, limit))
    warnings.simplefilter("ignore")
    import soaring
    import soaring.env  # noqa: F401
    soaring.set_num_threads(1)
    ALLOWED = (soaring.InvalidArgument, ValueError, TypeError, IndexError)
    ctx = Context(soaring)
    pool = values_pool(soaring, ctx)
    ACTIONS = pool
    table = entries(soaring, ctx)
    weights = [e.weight for e in table]
    rng = random.Random(options.seed)
    log = os.open(options.log, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o600)
    watchdog = Watchdog(options.call_timeout)
    watchdog.start()
    counts = {}
    calls = failures = 0
    seen = set()
    by_entry = {}
    start = time.monotonic()
    deadline = start + options.seconds
    while time.monotonic() < deadline:
        entry = rng.choices(table, weights)[0]
        args, kwargs, description, fits = make_call(entry, rng, pool)
        data = (description[:4000] + "\n").encode("utf-8", "backslashreplace")
        os.pwrite(log, data.ljust(4096), 0)
        watchdog.description = description
        watchdog.started_at = time.monotonic()
        outcome = "ok"
        try:
            entry.target()(*args, **kwargs)
        except _Skip:
            outcome = None
        except KeyboardInterrupt:
            raise
        except BaseException as error:  # noqa: B902 - every class is judged
            why = check(entry, error, ALLOWED, fits)
            if why is not None:
                watchdog.started_at = None
                failures += 1
                key = (entry.name, why)
                if key not in seen:
                    seen.add(key)
                    print(f"fuzz_conversions: FAIL: {why}: {description}")
                    print("".join(traceback.format_exception(type(error), error,
                                                             error.__traceback__)))
                    print(f"(seed {options.seed}, call {calls + 1})", flush=True)
                if not options.keep_going:
                    return 1
            outcome = type(error).__name__
        finally:
            watchdog.started_at = None
            if entry.after is not None:
                entry.after()
        if outcome is None:
            continue
        calls += 1
        counts[outcome] = counts.get(outcome, 0) + 1
        per_entry = by_entry.setdefault(entry.name, {})
        per_entry[outcome] = per_entry.get(outcome, 0) + 1
        ctx.tick()
    elapsed = time.monotonic() - start
    summary = ", ".join(f"{k} {v}" for k, v in sorted(counts.items(), key=lambda kv: -kv[1]))
    print(f"fuzz_conversions: {calls} calls in {elapsed:.1f} s ({calls / elapsed:.0f} calls/s), "
          f"seed {options.seed}: {summary}")
    if options.verbose:
        for name in sorted(by_entry):
            outcomes = ", ".join(f"{k} {v}" for k, v in sorted(by_entry[name].items()))
            print(f"  {name}: {outcomes}")
    return 1 if failures else 0


def parent(options):
    with tempfile.TemporaryDirectory(prefix="fuzz_conversions_") as tmp:
        log = os.path.join(tmp, "call")
        command = [sys.executable, os.path.abspath(__file__), "--child", "--log", log,
                   "--seconds", repr(options.seconds), "--seed", str(options.seed),
                   "--call-timeout", repr(options.call_timeout),
                   "--memory-gib", repr(options.memory_gib)]
        command += ["--keep-going"] * options.keep_going + ["--verbose"] * options.verbose
        try:
            run = subprocess.run(command, capture_output=True, text=True,
                                 timeout=options.seconds + 2 * options.call_timeout + 60)
        except subprocess.TimeoutExpired as e:
            print(f"fuzz_conversions: FAIL: hang (the driver did not finish); last call: "
                  f"{_last_call(log)}")
            sys.stdout.write((e.stdout or b"").decode() if isinstance(e.stdout, bytes) else (e.stdout or ""))
            return 1
        sys.stdout.write(run.stdout)
        if run.returncode == 0:
            return 0
        sys.stdout.write(run.stderr[-20000:])
        if run.returncode < 0 or run.returncode == 3:
            reason = "crash (signal %d)" % -run.returncode if run.returncode < 0 else "hang"
            print(f"fuzz_conversions: FAIL: {reason}; last call: {_last_call(log)} "
                  f"(seed {options.seed})")
        elif "FAIL" not in run.stdout:
            print(f"fuzz_conversions: FAIL: exit code {run.returncode}; last call: "
                  f"{_last_call(log)} (seed {options.seed})")
        return 1


def _last_call(log):
    try:
        with open(log, "rb") as f:
            return f.read().decode("utf-8", "replace").strip()
    except OSError:
        return "(none)"


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--seconds", type=float, default=30.0, help="how long to call (30)")
    parser.add_argument("--seed", type=int, default=None, help="the random seed (from the clock)")
    parser.add_argument("--call-timeout", type=float, default=30.0,
                        help="a call running longer is a hang (30 s)")
    parser.add_argument("--memory-gib", type=float, default=4.0,
                        help="the address-space limit of the calls (4 GiB)")
    parser.add_argument("--keep-going", action="store_true",
                        help="report each kind of failure once and go on (exit 1 at the end)")
    parser.add_argument("--verbose", action="store_true", help="outcomes per entry point")
    parser.add_argument("--child", action="store_true", help=argparse.SUPPRESS)
    parser.add_argument("--log", help=argparse.SUPPRESS)
    options = parser.parse_args(argv)
    if options.seed is None:
        options.seed = int(time.time() * 1000) % 2**32
    if options.child:
        return child(options)
    return parent(options)


if __name__ == "__main__":
    sys.exit(main())
