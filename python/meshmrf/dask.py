# SPDX-License-Identifier: GPL-3.0-or-later
"""Labelling a dataset of meshes on Dask, one task per mesh (docs/scaling.md).

Each task reads its mesh and calls meshmrf.label in the worker, so the same
code runs on a local cluster, a multi-machine one, or without a cluster
(dask.bag's own scheduler); the labels are those of a serial loop over the
same meshes with the same options and seed.
"""

import os

import meshmrf

MESH_EXTENSIONS = (".off", ".ply", ".obj", ".stl")


def mesh_paths(paths_or_folder):
    """The mesh files of a folder (sorted by name, not recursive) or a list of paths and folders.

    The same meshes, in the same order, as meshmrf label's batch mode takes.
    """
    inputs = [paths_or_folder] if isinstance(paths_or_folder, (str, os.PathLike)) else list(paths_or_folder)
    meshes = []
    for entry in map(os.fspath, inputs):
        if not os.path.isdir(entry):
            meshes.append(entry)
            continue
        found = sorted(os.path.join(entry, name) for name in os.listdir(entry)
                       if name.lower().endswith(MESH_EXTENSIONS) and os.path.isfile(os.path.join(entry, name)))
        if not found:
            raise meshmrf.Error(f"{entry}: no mesh files (.off, .ply, .obj, .stl) in the folder")
        meshes.extend(found)
    return meshes


def label_mesh(path, attribute, k, **options):
    """One task: reads path and labels it; returns (path, labels, report)."""
    V, F = meshmrf.read_mesh(path)
    result = meshmrf.label(V, F, attribute, k, **options)
    result.report["input"]["mesh"] = path
    return path, result.labels, result.report


def label_folder(paths_or_folder, attribute, k, *, client=None, partitions=None, **options):
    """Labels every mesh of a folder (or list of paths) on Dask, one task per mesh.

    attribute, k and options as for meshmrf.label (a spec string such as
    "curvature:max:0.06"; threads=1 per task is usually best, the tasks
    using the cores). client: a distributed.Client to run on (None: the
    client set as default, if any, else the threads of this process). partitions: the
    number of dask.bag partitions (default: one per mesh).
    Returns a dict {path: (labels, report)} in mesh order.
    """
    import dask
    import dask.bag

    meshes = mesh_paths(paths_or_folder)
    # Largest files first: the last tasks to start are then the short ones,
    # so the workers finish together (longest-processing-time order).
    by_size = sorted(meshes, key=lambda path: -os.path.getsize(path))
    bag = dask.bag.from_sequence(by_size, npartitions=partitions or len(meshes))
    tasks = bag.map(label_mesh, attribute, k, **options)
    if client is not None:
        results = client.compute(tasks).result()
    else:
        # dask.bag's own default is a pool of processes; the module releases
        # the GIL, so threads label side by side without pickling. A scheduler
        # set in dask's configuration (a default Client sets one) is used instead.
        results = tasks.compute(scheduler=dask.config.get("scheduler", "threads"))
    found = {path: (labels, report) for path, labels, report in results}
    return {path: found[path] for path in meshes}
