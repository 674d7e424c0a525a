# SPDX-License-Identifier: GPL-3.0-or-later
# meshmrf.dask: a folder of meshes labelled on Dask gives the labels of a
# serial loop, on dask.bag's own scheduler and on a distributed cluster.
import os
import shutil

import numpy as np
import pytest

import meshmrf

dask = pytest.importorskip("dask")
import meshmrf.dask  # noqa: E402

MESHES = ("elephant.off", "cactus.off", "anchor.off")


@pytest.fixture(scope="module")
def folder(data_dir, tmp_path_factory):
    out = tmp_path_factory.mktemp("meshes")
    for name in MESHES:
        shutil.copy(os.path.join(data_dir, name), out / name)
    (out / "notes.txt").write_text("not a mesh\n")
    return out


def serial(folder):
    out = {}
    for path in meshmrf.dask.mesh_paths(folder):
        V, F = meshmrf.read_mesh(path)
        out[path] = meshmrf.label(V, F, "mean-curvature", 3, seed=2, threads=1).labels
    return out


def test_mesh_paths_are_the_batch_modes(folder):
    assert meshmrf.dask.mesh_paths(folder) == sorted(str(folder / n) for n in MESHES)
    empty = folder.parent / "empty"
    empty.mkdir(exist_ok=True)
    with pytest.raises(meshmrf.Error, match="no mesh files"):
        meshmrf.dask.mesh_paths([str(empty)])


def test_label_folder_on_dask_bag_matches_a_serial_loop(folder):
    expected = serial(folder)
    got = meshmrf.dask.label_folder(folder, "mean-curvature", 3, seed=2, threads=1)
    assert list(got) == list(expected)
    for path, (labels, report) in got.items():
        np.testing.assert_array_equal(labels, expected[path])
        assert report["input"]["mesh"] == path


@pytest.mark.parametrize("processes", [True, False], ids=["worker processes", "worker threads"])
def test_label_folder_on_a_distributed_cluster_matches_a_serial_loop(folder, processes):
    distributed = pytest.importorskip("distributed")
    expected = serial(folder)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=processes,
                                  dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        got = meshmrf.dask.label_folder(folder, "mean-curvature", 3, client=client, seed=2, threads=1)
    assert list(got) == list(expected)
    for path, (labels, _) in got.items():
        np.testing.assert_array_equal(labels, expected[path])
