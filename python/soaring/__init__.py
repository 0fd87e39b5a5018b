"""soaring: gliders harvesting energy from turbulent wind (docs/python.md).

Python bindings of the C++ library. As in C++, parameter objects
(``WindParams``, ``GliderParams``, ``MctsParams``, ...) are in SI units and
the methods of fields, kernels, predictors and dynamics take and return
non-dimensional values (positions in l_c, times in t_c, winds in v_c);
``Scales`` converts, e.g. ``wind.scales.length_to_nd(metres)``. Flight rows
(tracks) and the environment's observations are SI.

Arrays go in and out as NumPy arrays: points are ``(n, 3)`` float arrays.
Invalid parameters raise ``soaring.InvalidArgument`` (a ``ValueError``) with
the library's message and the parameter's name in ``.parameter``; wrong array
shapes raise ``ValueError`` naming the argument and the expected shape.

The environment for learned policies is ``soaring.env.SoaringEnv``.
"""

from ._soaring import (  # noqa: F401
    FLIGHT_ROW_DTYPE,
    EnvCore,
    Flight,
    FlightParams,
    FourierWind,
    GaussianProcess,
    Glider,
    GliderParams,
    GliderState,
    GpParams,
    GustTerm,
    InvalidArgument,
    KolmogorovKernel,
    LatticeKernel,
    MctsChoice,
    MctsParams,
    Sailplane,
    SailplaneParams,
    SailplaneState,
    Scales,
    SquaredExponentialKernel,
    TabulatedKernel,
    WindParams,
    catalogue,
    climb_rate,
    dynamics_names,
    field_seed,
    get_max_threads,
    glider_kinds,
    initial_state,
    kernel_names,
    kernel_table,
    openmp,
    partial_kernel_table,
    set_num_threads,
)

import numpy as _np

__all__ = [
    "FLIGHT_ROW_DTYPE", "EnvCore", "Flight", "FlightParams", "FourierWind", "GaussianProcess",
    "Glider", "GliderParams", "GliderState", "GpParams", "GustTerm", "InvalidArgument",
    "KolmogorovKernel", "LatticeKernel", "MctsChoice", "MctsParams", "Sailplane",
    "SailplaneParams", "SailplaneState", "Scales", "SquaredExponentialKernel",
    "TabulatedKernel", "WindParams", "catalogue", "climb_rate", "dynamics_names", "field_seed",
    "glider_kinds", "initial_state", "kernel_names", "kernel_table", "openmp",
    "partial_kernel_table", "fly", "glider_climb_rate",
    "set_num_threads", "get_max_threads", "track_columns",
]

__version__ = "0.1.0"

# The study's three kinds, fly()'s default; every registered kind:
# glider_kinds() (the catalogue, docs/concepts.md#the-catalogue).
KINDS = ("random", "full", "partial")


def _invalid(parameter, message):
    """InvalidArgument with `message` (one line) naming `parameter`."""
    error = InvalidArgument(message)
    error.parameter = parameter
    return error


def _text(value):
    """repr(value) on one line, at most 120 characters."""
    text = " ".join(repr(value).split())
    return text if len(text) <= 120 else text[:120] + "..."


def glider_climb_rate(track, t0, t1, record_interval=0.5, column="z"):
    """The study's climb rate of one track: the least-squares slope of
    ``column`` (``"z"``, or ``"energy"`` for the energy gain) against time
    over the rows with nominal times in [t0, t1] (s), the window widened by
    half a record interval as the study does. m/s."""
    h = 0.5 * record_interval
    return climb_rate(track["t"], track[column], t0 - h, t1 + h)


def fly(wind, kinds=KINDS, gliders=2, duration=100.0, *, dynamics=None, planner=None,
        memory_samples=40, kernel=None, tree_policy="uct", segment_map=False, flight=None,
        initial="paper"):
    """Flies gliders of registered kinds in one field, as the study does.

    ``wind`` is a ``WindParams`` (a fresh field is built) or a ``FourierWind``
    (flown in and advanced). ``kinds`` is a list of registered glider kinds
    (``glider_kinds()``); ``dynamics`` a ``Glider``, a ``Sailplane`` or a
    registered model's name (``dynamics_names()``; default ``Glider()``);
    ``kernel`` the partial kinds' prior: None (Kolmogorov's), a registered
    kernel's name (``kernel_names()``) or a ``TabulatedKernel``. Glider ``g``
    of every kind starts at the study's initial state of glider ``g`` of the
    field's seed, and its policy or planner is keyed by ``(seed, g)``, so the
    kinds fly the same starts in the same flow. Returns ``{kind: [track,
    ...]}``, each track a structured array of ``FLIGHT_ROW_DTYPE`` (SI). The
    C++ work runs without the GIL.
    """
    if isinstance(kinds, (str, bytes)) or not hasattr(kinds, "__iter__"):
        raise _invalid("kinds", f"fly kinds: expected a list of kind names, got {_text(kinds)}")
    kinds = tuple(kinds)
    registered = glider_kinds()
    for k in kinds:
        if not isinstance(k, str) or k not in registered:
            raise _invalid("kinds", f"fly kinds: unknown kind {_text(k)} (allowed: "
                                    f"{', '.join(registered)})")
    if isinstance(gliders, bool) or not isinstance(gliders, int) or not 1 <= gliders <= 100000:
        raise _invalid("gliders", f"fly gliders: expected an integer in [1, 100000], got "
                                  f"{_text(gliders)}")
    if isinstance(duration, bool) or not isinstance(duration, (int, float)) \
            or not 0 <= duration <= 1e6:
        raise _invalid("duration", f"fly duration: expected seconds in [0, 1e6], got "
                                   f"{_text(duration)}")
    if not isinstance(wind, (WindParams, FourierWind)):
        raise _invalid("wind", f"fly wind: expected a WindParams or a FourierWind, got "
                               f"{_text(wind)}")
    field = wind if isinstance(wind, FourierWind) else FourierWind(wind)
    dynamics = Glider() if dynamics is None else dynamics
    planner = MctsParams() if planner is None else planner
    flight = FlightParams() if flight is None else flight
    f = Flight(field, dynamics, flight)
    seed = field.params.seed
    index = {}
    for kind in kinds:
        for g in range(gliders):
            index[kind, g] = f.add(kind, None, seed, g, planner=planner,
                                   memory_samples=memory_samples, kernel=kernel,
                                   tree_policy=tree_policy, segment_map=segment_map,
                                   initial=initial)
    f.run(duration)
    return {kind: [f.track(index[kind, g]) for g in range(gliders)] for kind in kinds}


def track_columns(track):
    """A structured track as a dict of column arrays."""
    return {name: _np.ascontiguousarray(track[name]) for name in track.dtype.names}
