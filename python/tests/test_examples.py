"""Smoke test of the Python examples: the learning example in its --quick
mode (a few seconds). The code blocks of the docs, the field-slice example
of docs/python.md among them, run in test_doc_snippets.py."""

import os
import re
import subprocess
import sys

import pytest

import soaring

SOURCE = os.environ.get("SOARING_SOURCE_DIR")
# The package under test, for the child interpreters (whatever their directory).
ENV = dict(os.environ, MPLBACKEND="Agg",
           PYTHONPATH=os.pathsep.join([os.path.dirname(os.path.dirname(os.path.abspath(soaring.__file__))),
                                       os.environ.get("PYTHONPATH", "")]))


def need_source():
    if not SOURCE or not os.path.isdir(SOURCE):
        pytest.skip("SOARING_SOURCE_DIR is not set (run the tests through ctest)")
    return SOURCE


def test_tabular_q_quick(tmp_path):
    src = need_source()
    png, js = tmp_path / "q.png", tmp_path / "q.json"
    out = subprocess.run(
        [sys.executable, os.path.join(src, "examples", "python", "tabular_q.py"), "--quick",
         "--png", str(png), "--json", str(js)],
        capture_output=True, text=True, check=True, env=ENV, timeout=120)
    for name in ("Q-learning (greedy)", "random", "MCTS partial", "MCTS full"):
        assert re.search(rf"^{re.escape(name)}\s+-?\d+\.\d+", out.stdout, re.M), out.stdout
    assert png.stat().st_size > 1000 and js.stat().st_size > 100

