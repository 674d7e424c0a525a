# SPDX-License-Identifier: GPL-3.0-or-later
# What the tests of the Python module share: the tool built beside it, the
# sample meshes, and running the tool for the answers the module must give.
import json
import os
import subprocess

import numpy as np
import pytest

CLI = os.environ.get("MESHMRF_CLI", "")
DATA = os.environ.get("MESHMRF_DATA_DIR", "")
SOURCE = os.environ.get("MESHMRF_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))


@pytest.fixture(scope="session")
def data_dir():
    if not os.path.isfile(os.path.join(DATA, "elephant.off")):
        pytest.skip("no sample meshes (MESHMRF_DATA_DIR)")
    return DATA


@pytest.fixture(scope="session")
def cli():
    if not os.access(CLI, os.X_OK):
        pytest.skip("no meshmrf tool (MESHMRF_CLI)")
    return CLI


def run_cli(*args):
    """Runs meshmrf with args; returns the completed process (stderr as text)."""
    return subprocess.run([CLI, *map(str, args)], capture_output=True, text=True)


def cli_label(tmp_path, *args, name="run"):
    """The labels (one int per input element) and report of a meshmrf run writing --labels and --report."""
    labels, report = tmp_path / f"{name}.labels.txt", tmp_path / f"{name}.json"
    p = run_cli(*args, "-q", "--labels", labels, "--report", report)
    assert p.returncode == 0, p.stderr
    return np.loadtxt(labels, dtype=np.int64, ndmin=1), json.loads(report.read_text())


def cli_error(*args):
    """The message of a failing meshmrf run, without its "meshmrf: error: " prefix and " (see --help)" suffix."""
    p = run_cli(*args)
    assert p.returncode != 0
    line = p.stderr.strip().splitlines()[-1]
    assert line.startswith("meshmrf: error: "), line
    return line[len("meshmrf: error: "):].removesuffix(" (see --help)")
