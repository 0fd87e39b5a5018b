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
    climb_rate,
    field_seed,
    get_max_threads,
    initial_state,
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
    "TabulatedKernel", "WindParams", "climb_rate", "field_seed",
    "initial_state", "openmp", "partial_kernel_table", "fly", "glider_climb_rate",
    "set_num_threads", "get_max_threads", "track_columns",
]

__version__ = "0.1.0"

KINDS = ("random", "full", "partial")


def glider_climb_rate(track, t0, t1, record_interval=0.5, column="z"):
    """The study's climb rate of one track: the least-squares slope of
    ``column`` (``"z"``, or ``"energy"`` for the energy gain) against time
    over the rows with nominal times in [t0, t1] (s), the window widened by
    half a record interval as the study does. m/s."""
    h = 0.5 * record_interval
    return climb_rate(track["t"], track[column], t0 - h, t1 + h)


def fly(wind, kinds=KINDS, gliders=2, duration=100.0, *, dynamics=None, planner=None,
        memory_samples=40, flight=None, initial="paper"):
    """Flies gliders of the study's kinds in one field, as the study does.

    ``wind`` is a ``WindParams`` (a fresh field is built) or a ``FourierWind``
    (flown in and advanced). Glider ``g`` of every kind starts at
    ``initial_state(dynamics, box, seed, g)`` and its policy or planner is
    keyed by ``(seed, g)`` (``seed`` the wind's), so the kinds fly the same
    starts in the same flow. Returns ``{kind: [track, ...]}``, each track a
    structured array of ``FLIGHT_ROW_DTYPE`` (SI). The C++ work runs without
    the GIL.
    """
    field = wind if isinstance(wind, FourierWind) else FourierWind(wind)
    dynamics = Glider() if dynamics is None else dynamics
    planner = MctsParams() if planner is None else planner
    flight = FlightParams() if flight is None else flight
    kinds = tuple(kinds)
    for k in kinds:
        if k not in KINDS:
            raise ValueError(f"fly kinds: unknown kind {k!r} (allowed: {', '.join(KINDS)})")
    f = Flight(field, dynamics, flight)
    seed = field.params.seed
    index = {}
    for kind in kinds:
        for g in range(gliders):
            start = initial_state(dynamics, field.box_length, seed, g, initial)
            index[kind, g] = f.add(kind, start, seed, g, planner=planner,
                                   memory_samples=memory_samples)
    f.run(duration)
    return {kind: [f.track(index[kind, g]) for g in range(gliders)] for kind in kinds}


def track_columns(track):
    """A structured track as a dict of column arrays."""
    return {name: _np.ascontiguousarray(track[name]) for name in track.dtype.names}
