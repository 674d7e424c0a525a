# SPDX-License-Identifier: GPL-3.0-or-later
# meshmrf.read_mesh, label, label_graph, attribute and segment give what the
# meshmrf tool gives for the same input, options and seed.
import json
import os

import numpy as np
import pytest

import meshmrf
from conftest import cli_label, run_cli


def read_off(path):
    """V and F of a triangle OFF file, parsed here independently of meshmrf."""
    tokens = [line.split("#")[0].split() for line in open(path)]
    tokens = [t for t in tokens if t]
    assert tokens[0][0] == "OFF"
    nv, nf = int(tokens[1][0]), int(tokens[1][1])
    V = np.array([[float(x) for x in t[:3]] for t in tokens[2:2 + nv]])
    F = np.array([[int(x) for x in t[1:1 + int(t[0])]] for t in tokens[2 + nv:2 + nv + nf]])
    return V, F


def report_keys(value):
    """The nested key structure of a report (dicts only: lists and values are data)."""
    if isinstance(value, dict):
        return {k: report_keys(v) for k, v in value.items()}
    return None


def test_read_mesh_keeps_file_order_and_dtypes(data_dir):
    path = os.path.join(data_dir, "elephant.off")
    V, F = meshmrf.read_mesh(path)
    V0, F0 = read_off(path)
    assert V.dtype == np.float64 and V.shape == V0.shape
    assert F.dtype == np.int64 and F.shape == F0.shape
    np.testing.assert_array_equal(V, V0)
    np.testing.assert_array_equal(F, F0)


@pytest.mark.parametrize("sites,k,spec", [("vertex", 2, "mean-curvature"), ("vertex", 3, "curvature:max:0.06"),
                                          ("face", 3, "vertex:mean-curvature"), ("face", 2, "area")])
def test_label_with_a_spec_matches_the_tool(cli, data_dir, tmp_path, sites, k, spec):
    path = os.path.join(data_dir, "elephant.off")
    V, F = meshmrf.read_mesh(path)
    r = meshmrf.label(V, F, spec, k, sites=sites, seed=3, threads=2)
    labels, report = cli_label(tmp_path, "label", path, "-k", k, "--sites", sites, "-a", spec, "--seed", 3,
                               "--threads", 2)
    np.testing.assert_array_equal(r.labels, labels)
    assert report_keys(r.report) == report_keys(report)
    assert r.report["energy"]["final"] == report["energy"]["final"]
    assert r.report["labels"] == k and r.report["input"]["site_kind"] == sites
    assert len(r.labels) == (len(V) if sites == "vertex" else len(F))
    assert r.regions.shape == r.labels.shape and r.report["regions"]["count"] == r.regions.max() + 1


def test_label_with_an_array_and_options_matches_the_tool(cli, data_dir, tmp_path):
    path = os.path.join(data_dir, "elephant.off")
    V, F = meshmrf.read_mesh(path)
    y = meshmrf.attribute(V, F, "curvature", measure="mean")
    values = tmp_path / "y.txt"
    np.savetxt(values, np.column_stack([y, V[:, 2]]), fmt="%.17g")
    Y = np.loadtxt(values)  # what the tool reads
    r = meshmrf.label(V, F, Y, 3, optimizer="icm", estimation="paper", min_region=20, filter_passes=2)
    labels, report = cli_label(tmp_path, "label", path, "-k", 3, "-a", values, "--optimizer", "icm",
                               "--estimation", "paper", "--min-region", 20, "--filter-passes", 2)
    np.testing.assert_array_equal(r.labels, labels)
    assert r.report["attribute"]["dimension"] == 2
    assert r.report["regions"] == report["regions"]


def test_k_auto_matches_the_tool(cli, data_dir, tmp_path):
    path = os.path.join(data_dir, "elephant.off")
    V, F = meshmrf.read_mesh(path)
    r = meshmrf.label(V, F, "mean-curvature", "auto", k_range="2:4", k_criterion="bic")
    labels, report = cli_label(tmp_path, "label", path, "-k", "auto", "--k-range", "2:4", "--k-criterion", "bic")
    np.testing.assert_array_equal(r.labels, labels)
    assert r.report["label_selection"]["chosen"] == report["label_selection"]["chosen"]
    assert [s["score"] for s in r.report["label_selection"]["scores"]] == \
        [s["score"] for s in report["label_selection"]["scores"]]


def grid_graph(w, h):
    """The 4-neighbour pairs of a w by h grid, and two planted halves of observations."""
    idx = np.arange(w * h).reshape(h, w)
    pairs = np.concatenate([np.column_stack([idx[:, :-1].ravel(), idx[:, 1:].ravel()]),
                            np.column_stack([idx[:-1, :].ravel(), idx[1:, :].ravel()])])
    rng = np.random.default_rng(5)
    y = (idx.ravel() % w >= w // 2).astype(float) + rng.normal(0, 0.6, w * h)
    return pairs, y


def write_graph(tmp_path, pairs, triples, y, pair_w=None):
    cliques, obs = tmp_path / "cliques.txt", tmp_path / "obs.txt"
    with open(cliques, "w") as out:
        for i, (a, b) in enumerate(pairs):
            out.write(f"{a} {b}" + (f" : {pair_w[i]!r}" if pair_w is not None else "") + "\n")
        for a, b, c in triples:
            out.write(f"{a} {b} {c}\n")
    np.savetxt(obs, y, fmt="%.17g")
    return cliques, obs


def test_confidence_matches_the_tools_confidence_file(cli, data_dir, tmp_path):
    path = os.path.join(data_dir, "elephant.off")
    V, F = meshmrf.read_mesh(path)
    assert meshmrf.label(V, F, "mean-curvature", 3).confidence is None
    r = meshmrf.label(V, F, "mean-curvature", 3, confidence=True, sample_sweeps=50, seed=5)
    out = tmp_path / "confidence.txt"
    labels, report = cli_label(tmp_path, "label", path, "-k", 3, "-a", "mean-curvature", "--confidence", out,
                               "--sample-sweeps", 50, "--seed", 5)
    np.testing.assert_array_equal(r.labels, labels)
    assert r.confidence.dtype == np.float64 and r.confidence.shape == (len(V),)
    np.testing.assert_allclose(r.confidence, np.loadtxt(out), rtol=1e-5, atol=0)  # the file has 6 digits
    assert ((r.confidence >= 0) & (r.confidence <= 1)).all()
    assert r.report["decision"] == report["decision"]
    # A graph, and the MPM decision, which samples the marginals too.
    pairs, y = grid_graph(20, 10)
    g = meshmrf.label_graph(pairs, y, 2, decision="mpm", seed=2)
    assert g.confidence.shape == (len(y),) and g.report["decision"]["method"] == "mpm"


def test_label_graph_matches_the_graph_command(cli, tmp_path):
    pairs, y = grid_graph(30, 20)
    triples = np.array([[0, 1, 31], [40, 41, 71]])
    cliques, obs = write_graph(tmp_path, pairs, triples, y)
    r = meshmrf.label_graph([pairs, triples], y, 2, seed=4)
    labels, report = cli_label(tmp_path, "graph", "--sites", len(y), "--cliques", cliques, "--observations", obs,
                               "-k", 2, "--seed", 4)
    np.testing.assert_array_equal(r.labels, labels)
    assert report_keys(r.report) == report_keys(report)
    assert r.regions is None
    # Per-clique weights as arrays, and contrast weights.
    w = np.linspace(0.2, 2.0, len(pairs))
    cliques, obs = write_graph(tmp_path, pairs, [], y, pair_w=w)
    r = meshmrf.label_graph(pairs, y, 3, weights=w, optimizer="icm")
    labels, _ = cli_label(tmp_path, "graph", "--sites", len(y), "--cliques", cliques, "--observations", obs,
                          "-k", 3, "--optimizer", "icm", name="weighted")
    np.testing.assert_array_equal(r.labels, labels)
    cliques, obs = write_graph(tmp_path, pairs, [], y)
    r = meshmrf.label_graph(pairs, y, 2, weights="contrast")
    labels, report = cli_label(tmp_path, "graph", "--sites", len(y), "--cliques", cliques, "--observations", obs,
                               "-k", 2, "--weights", "contrast", name="contrast")
    np.testing.assert_array_equal(r.labels, labels)
    assert r.report["clique_weights"] == report["clique_weights"]


@pytest.mark.parametrize("kind,measure,radius", [("curvature", "max", 0.06), ("roughness", None, None),
                                                 ("curvature-jet", "gauss", None)])
def test_attribute_matches_the_attribute_command(cli, data_dir, tmp_path, kind, measure, radius):
    path = os.path.join(data_dir, "elephant.off")
    V, F = meshmrf.read_mesh(path)
    values = meshmrf.attribute(V, F, kind, measure=measure, radius=radius, threads=2)
    args = ["attribute", path, "--kind", kind, "-q", "-o", tmp_path / "a.txt"]
    if measure:
        args += ["--measure", measure]
    if radius is not None:
        args += ["--radius", radius]
    p = run_cli(*args)
    assert p.returncode == 0, p.stderr
    np.testing.assert_array_equal(values, np.loadtxt(tmp_path / "a.txt"))


def test_segment_matches_the_segment_command(cli, data_dir, tmp_path):
    path = os.path.join(data_dir, "elephant.off")
    V, F = meshmrf.read_mesh(path)
    segments, sizes, report = meshmrf.segment(V, F, parts=4, k=4, seed=2)
    p = run_cli("segment", path, "--parts", 4, "-k", 4, "--seed", 2, "-q", "-o", tmp_path / "s.seg",
                "--report", tmp_path / "s.json")
    assert p.returncode == 0, p.stderr
    np.testing.assert_array_equal(segments, np.loadtxt(tmp_path / "s.seg", dtype=np.int64))
    cli_report = json.loads((tmp_path / "s.json").read_text())
    assert report_keys(report) == report_keys(cli_report)
    assert list(sizes) == cli_report["segments"]["sizes"]
    assert len(sizes) == segments.max() + 1 == report["segments"]["count"]


def test_write_labels_writes_the_labels_file(data_dir, tmp_path):
    V, F = meshmrf.read_mesh(os.path.join(data_dir, "elephant.off"))
    r = meshmrf.label(V, F, "mean-curvature", 2)
    meshmrf.write_labels(tmp_path / "l.txt", r.labels)
    np.testing.assert_array_equal(np.loadtxt(tmp_path / "l.txt", dtype=np.int64), r.labels)
    assert "C = 2" in repr(r) and meshmrf.__version__ == r.report["meshmrf_version"]
