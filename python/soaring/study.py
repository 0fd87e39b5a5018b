"""The study driver from Python (docs/python.md#the-study-driver).

``run`` is the C++ ``study`` program itself (``soaring::study::cli``), called
with the keys given here as its flags: the same configuration keys, the same
checks, the same files under ``out`` (tasks, ``summary.csv``,
``gliders.csv``, ``tables.md``, ``config.toml``) and the same numbers for the
same seed, and ``resume=True`` continues an interrupted sweep, including one
started by the C++ program. The C++ work runs without the GIL.

    import soaring.study
    s = soaring.study.run(out="run1", n=16, fields=2, gliders=2, duration=20,
                          t0=10, t1=20, playouts=100, depth=6, tau_c=[16, "inf"],
                          memory=[5], kinds=["random", "partial", "full"])
    s["kind"], s["climb_mps"], s["climb_se_mps"]   # NumPy arrays, one row per configuration
"""

import csv as _csv
import math as _math
import os as _os

import numpy as _np

from ._soaring import InvalidArgument, study_cli as _study_cli

__all__ = ["run", "read_summary", "read_gliders", "StudyError"]

# Columns of summary.csv and gliders.csv that hold text.
_TEXT_COLUMNS = ("kind",)
# Integer columns.
_INT_COLUMNS = ("memory", "gliders", "field", "glider")


class StudyError(RuntimeError):
    """A task or the summary failed (the study program's exit code 1)."""


def _value_text(key, value):
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        if _math.isinf(value) and value > 0:
            return "inf"
        return repr(value)
    if isinstance(value, (str, int, _os.PathLike)):
        return _os.fspath(value) if isinstance(value, _os.PathLike) else str(value)
    raise TypeError(f"study.run {key}: expected a number, a string, a bool or a list of them, "
                    f"got {type(value).__name__}")


def _arguments(config, out, resume, keys):
    args = []
    if config is not None:
        args += ["--config", _os.fspath(config)]
    if out is not None:
        args += ["--out", _os.fspath(out)]
    if resume:
        args.append("--resume")
    for key, value in keys.items():
        flag = "--" + key.replace("_", "-")
        if isinstance(value, (list, tuple)):
            if len(value) == 0:
                raise ValueError(f"study.run {key} (key {key.replace('_', '-')}): expected a non-empty list")
            args += [flag, ",".join(_value_text(key, v) for v in value)]
        else:
            args += [flag, _value_text(key, value)]
    return args


def run(config=None, *, out=None, resume=False, **keys):
    """Runs a study: the C++ ``study`` program with ``--config config``,
    ``--out out``, ``--resume`` if ``resume`` and every other keyword as its
    flag (``tau_c=[16, "inf"]`` is ``--tau-c 16,inf``; an underscore is a dash;
    lists are joined by commas; ``math.inf`` is ``inf``). Keys given here
    override the config file, as flags do.

    Returns the summary (``read_summary(out)``): a dict of NumPy arrays, one
    entry per column of ``summary.csv``, one row per configuration; ``None``
    if ``stop_after`` stopped the run with tasks left (continue with
    ``resume=True``). A bad key or value raises ``soaring.InvalidArgument``
    (a ``ValueError``) with the program's message; a failed task raises
    ``StudyError``. Progress lines go to stderr, as the program's do.
    """
    if out is None and config is None:
        raise ValueError("study.run out: expected an output directory (out=...) or a config "
                         "file with an 'out' key")
    code, messages = _study_cli(_arguments(config, out, resume, keys))
    messages = messages.strip()
    if code == 2:
        error = InvalidArgument(messages or "study: bad configuration")
        error.parameter = None  # the message names the key
        raise error
    if code == 1:
        raise StudyError(messages or "study: a task failed")
    if code == 3:
        return None
    if code != 0:
        raise StudyError(f"study: exit code {code}: {messages}")
    if out is None:  # the config file's out: the program recorded it
        out = _configured_out(config)
    return read_summary(out)


def _configured_out(config):
    with open(config, encoding="utf-8") as f:
        for line in f:
            key, _, value = line.partition("=")
            if key.strip() == "out":
                return value.strip().split("#")[0].strip().strip('"')
    raise ValueError(f"study.run out: the config file {config} has no 'out' key")


def _read_columns(path):
    with open(path, newline="", encoding="utf-8") as f:
        rows = list(_csv.reader(f))
    if not rows:
        raise ValueError(f"{path}: empty file")
    header, body = rows[0], rows[1:]
    columns = {}
    for i, name in enumerate(header):
        values = [r[i] for r in body]
        if name in _TEXT_COLUMNS:
            columns[name] = _np.array(values, dtype=str)
        elif name in _INT_COLUMNS:
            columns[name] = _np.array([int(v) for v in values], dtype=_np.int64)
        else:  # empty cells (an efficiency without its bounds) are NaN
            columns[name] = _np.array([float(v) if v else _np.nan for v in values],
                                      dtype=_np.float64)
    return columns


def read_summary(out):
    """``<out>/summary.csv`` as a dict of column arrays (``tau_c_s`` is
    ``inf`` for a frozen field; an efficiency without its bounds is NaN)."""
    return _read_columns(_os.path.join(_os.fspath(out), "summary.csv"))


def read_gliders(out):
    """``<out>/gliders.csv`` (every glider's rates) as a dict of column arrays."""
    return _read_columns(_os.path.join(_os.fspath(out), "gliders.csv"))
