"""Shared helpers of the Python tests: the C++ oracle (python/tests/oracle.cpp,
built by CMake as soaring_py_oracle; its path in SOARING_PY_ORACLE) and the
package under test (the build tree's, on PYTHONPATH)."""

import os
import subprocess

import numpy as np
import pytest


def _oracle_path():
    path = os.environ.get("SOARING_PY_ORACLE")
    if not path or not os.path.exists(path):
        pytest.skip("SOARING_PY_ORACLE is not set (run the tests through ctest)")
    return path


def oracle(command, *args, stdin=(), env=None):
    """Runs the C++ oracle: `command` with numeric `args`, the numbers of `stdin`
    written exactly (hex floats); returns {name: float64 array} of its output."""
    values = np.asarray(stdin, dtype=np.float64).ravel()
    text = " ".join(float(v).hex() for v in values)
    run_env = dict(os.environ)
    if env:
        run_env.update(env)
    out = subprocess.run(
        [_oracle_path(), command] + [repr(float(a)) if isinstance(a, float) else str(a) for a in args],
        input=text, capture_output=True, text=True, check=True, env=run_env,
    ).stdout
    result = {}
    for line in out.splitlines():
        parts = line.split()
        name, count = parts[0], int(parts[1])
        result[name] = np.array([float.fromhex(v) for v in parts[2:2 + count]], dtype=np.float64)
    return result


def same_bits(a, b):
    """True if the float64 arrays are equal bit for bit (NaN included)."""
    a = np.ascontiguousarray(a, dtype=np.float64)
    b = np.ascontiguousarray(b, dtype=np.float64)
    return a.shape == b.shape and np.array_equal(a.view(np.uint64), b.view(np.uint64))


def track_values(track):
    """A structured flight track as (rows, 13) float64, in FlightRow order."""
    return np.stack([track[name] for name in track.dtype.names], axis=1)
