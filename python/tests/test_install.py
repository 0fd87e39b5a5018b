"""cmake --install puts a working package into <prefix>/SOARING_PYTHON_INSTALL_DIR:
the build tree's module installed (component python) into a fresh prefix
and imported from there by a child interpreter without the build tree on its
path, where it evaluates a field like the build tree's module."""

import os
import subprocess
import sys

import numpy as np
import pytest

import soaring


def test_install_component_python(tmp_path):
    build = os.environ.get("SOARING_BUILD_DIR")
    rel = os.environ.get("SOARING_PYTHON_INSTALL_DIR")
    cmake = os.environ.get("SOARING_CMAKE", "cmake")
    if not build or not rel:
        pytest.skip("SOARING_BUILD_DIR is not set (run through ctest, with SOARING_INSTALL on)")
    prefix = tmp_path / "prefix"
    subprocess.run([cmake, "--install", build, "--component", "python", "--prefix", str(prefix)],
                   check=True, capture_output=True)
    site = prefix / rel
    assert (site / "soaring" / "__init__.py").exists()
    check = (
        "import os, soaring, soaring.env, soaring.study\n"
        f"assert os.path.realpath(soaring.__file__).startswith(os.path.realpath({str(site)!r}))\n"
        "w = soaring.FourierWind(soaring.WindParams(n=8, seed=5))\n"
        "print(repr(float(w.velocities([[1.0, 2.0, 3.0]])[0, 2])))\n")
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env["PYTHONPATH"] = str(site)
    out = subprocess.run([sys.executable, "-c", check], env=env, capture_output=True, text=True,
                         cwd=tmp_path)
    assert out.returncode == 0, out.stderr
    here = soaring.FourierWind(soaring.WindParams(n=8, seed=5)).velocities([[1.0, 2.0, 3.0]])[0, 2]
    assert float(out.stdout.strip()) == float(here)  # the same module: the same bits
