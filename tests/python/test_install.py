# SPDX-License-Identifier: GPL-3.0-or-later
# The package as `cmake --install` lays it out, staged under DESTDIR so that
# the system is not written: it imports from the installed folder alone and
# gives the labels of the build tree's module.
import os
import subprocess
import sys

import numpy as np
import pytest

import meshmrf

BUILD = os.environ.get("MESHMRF_BUILD_DIR", "")
CMAKE = os.environ.get("MESHMRF_CMAKE", "cmake")
SITE = os.environ.get("MESHMRF_PYTHON_SITE", "")

PROGRAM = """
import sys
import meshmrf
V, F = meshmrf.read_mesh(sys.argv[1])
result = meshmrf.label(V, F, "curvature:max:0.06", 2, seed=3)
print(meshmrf.__file__)
print(meshmrf._meshmrf.__file__)
print(" ".join(map(str, result.labels)))
"""


def test_cmake_install_gives_a_module_that_runs_on_its_own(tmp_path, data_dir):
    if not (BUILD and SITE):
        pytest.skip("not run by ctest (MESHMRF_BUILD_DIR, MESHMRF_PYTHON_SITE)")
    stage = tmp_path / "stage"
    p = subprocess.run([CMAKE, "--install", BUILD], env=dict(os.environ, DESTDIR=str(stage)),
                       capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    site = stage / SITE.lstrip("/")
    for name in ("__init__.py", "__init__.pyi", "dask.py", "py.typed"):
        assert (site / "meshmrf" / name).is_file(), name
    # Only the staged folder on the path: nothing of the build tree is imported.
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env["PYTHONPATH"] = str(site)
    mesh = os.path.join(data_dir, "elephant.off")
    p = subprocess.run([sys.executable, "-c", PROGRAM, mesh], env=env, capture_output=True, text=True, cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    package, extension, labels = p.stdout.splitlines()
    assert package.startswith(str(site)) and extension.startswith(str(site))
    V, F = meshmrf.read_mesh(mesh)
    expected = meshmrf.label(V, F, "curvature:max:0.06", 2, seed=3).labels
    np.testing.assert_array_equal(np.array(labels.split(), dtype=np.int64), expected)
