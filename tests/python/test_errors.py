# SPDX-License-Identifier: GPL-3.0-or-later
# Every bad input raises meshmrf.Error (a ValueError) with one line, the
# tool's message where the tool has the same case; nothing crashes.
import os

import numpy as np
import pytest

import meshmrf
from conftest import cli_error

# A square pyramid: 5 vertices, 6 triangles.
V = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [0.5, 0.5, 1]], dtype=float)
F = np.array([[0, 2, 1], [0, 3, 2], [0, 1, 4], [1, 2, 4], [2, 3, 4], [3, 0, 4]])


def write_off(path, V, F):
    with open(path, "w") as out:
        out.write(f"OFF\n{len(V)} {len(F)} 0\n")
        out.writelines(" ".join(map(repr, map(float, v))) + "\n" for v in V)
        out.writelines(f"{len(f)} " + " ".join(map(str, f)) + "\n" for f in F)
    return path


def error_of(call, *args, **kwargs):
    with pytest.raises(meshmrf.Error) as e:
        call(*args, **kwargs)
    message = str(e.value)
    assert "\n" not in message and message
    return message


def test_error_is_a_value_error():
    assert issubclass(meshmrf.Error, ValueError)


def test_mesh_errors_are_the_tools_naming_the_element(cli, tmp_path):
    bad_index = F.copy()
    bad_index[3, 1] = 7
    tool = cli_error("label", write_off(tmp_path / "m.off", V, bad_index), "-k", 2)
    module = error_of(meshmrf.label, V, bad_index, "mean-curvature", 2)
    assert tool.endswith(": face 3 has vertex index 7, out of range [0, 5)")
    assert module == "mesh" + tool[tool.index(": face"):]
    nan = V.copy()
    nan[2, 1] = np.nan
    assert error_of(meshmrf.label, nan, F, "mean-curvature", 2) == "mesh: vertex 2 has a non-finite coordinate"
    assert error_of(meshmrf.attribute, V, bad_index, "curvature") == module


def test_too_few_sites_and_bad_values_are_the_tools_messages(cli, tmp_path):
    mesh = write_off(tmp_path / "m.off", V, F)
    for args, kwargs in [(["-k", 9], dict(k=9)),
                         (["-k", 2, "--threads", "-1"], dict(k=2, threads=-1)),
                         (["-k", 2, "--optimizer", "fast"], dict(k=2, optimizer="fast")),
                         (["-k", 300], dict(k=300)),
                         (["-k", 2, "--k-range", "2:4"], dict(k=2, k_range="2:4")),
                         (["-k", 2, "--optimizer", "icm", "--polish"], dict(k=2, optimizer="icm", polish=True)),
                         (["-k", 2, "-a", "curvature:max:x"], dict(k=2, attribute="curvature:max:x"))]:
        attribute = kwargs.pop("attribute", "mean-curvature")
        k = kwargs.pop("k")
        assert error_of(meshmrf.label, V, F, attribute, k, **kwargs) == cli_error("label", mesh, *args), args


def test_unknown_options_and_output_options_are_named():
    message = error_of(meshmrf.label, V, F, "mean-curvature", 2, optimiser="icm")
    assert message.startswith("unknown option 'optimiser' (options: ") and "optimizer" in message
    assert error_of(meshmrf.label, V, F, "mean-curvature", 2, report="r.json").startswith("unknown option 'report'")
    assert error_of(meshmrf.label_graph, [[0, 1]], [0.0, 1.0], 2, sites=2).startswith("unknown option 'sites'")
    assert error_of(meshmrf.segment, V, F, parts_wanted=2).startswith("unknown option 'parts_wanted'")
    assert error_of(meshmrf.label, V, F, "mean-curvature", 2, threads=[1]).startswith("option 'threads': expected")


def test_bad_arrays_are_named_with_their_shape_or_dtype():
    assert error_of(meshmrf.label, V[:, :2], F, "mean-curvature", 2) == \
        "V: expected an array of shape (#V, 3), got shape (5, 2)"
    assert error_of(meshmrf.label, V, F.astype(float), "mean-curvature", 2) == \
        "F: expected vertex indices as integers, got an array of float64"
    assert error_of(meshmrf.label, V, F[:, :2], "mean-curvature", 2).startswith("F: expected an array of shape (#F, 3)")
    assert error_of(meshmrf.label, "V", F, "mean-curvature", 2).startswith("V: expected vertex positions as numbers")
    assert error_of(meshmrf.label, V, F, np.zeros(4), 2) == "attribute: 4 rows, expected 5 (one per vertex)"
    assert error_of(meshmrf.label, V, F, np.zeros(5), 2, sites="face") == "attribute: 5 rows, expected 6 (one per face)"
    y = np.arange(5.0)
    y[3] = np.inf
    assert error_of(meshmrf.label, V, F, y, 2) == "attribute: row 3, column 0 is not a finite number"
    assert error_of(meshmrf.label, V, F, np.zeros((5, 0)), 2) == "attribute: the array has no columns"
    assert error_of(meshmrf.label, V, F, "mean-curvature", 2, sites="cell").startswith("--sites: cell not in")
    assert error_of(meshmrf.label_graph, [[0, 5]], [0.0, 1.0], 2) == \
        "cliques: row 0 has site index 5, out of range [0, 2)"
    assert error_of(meshmrf.label_graph, [np.array([[0, 1]]), np.array([[0, 1, 1, 0]])], [0.0, 1.0], 1) == \
        "cliques[1]: expected an array of shape (m, 2) or (m, 3), got 2 dimensions of width 4"
    assert error_of(meshmrf.label_graph, [[0, 1]], [0.0, 1.0], 2, weights=[-1.0]) == \
        "2-site clique 0: weight -1 is not a finite number >= 0"
    assert error_of(meshmrf.label_graph, [[0, 1]], [0.0, 1.0], 2, weights=[1.0, 2.0]) == \
        "weights: 2 rows, expected 1 (one per clique)"
    assert error_of(meshmrf.read_mesh, "/nonexistent/m.off").startswith("/nonexistent/m.off: ")
    assert error_of(meshmrf.write_labels, "l.txt", np.zeros(3)).startswith("l.txt: expected a 1-D integer array")
