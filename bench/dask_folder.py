#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""A folder of meshes on a Dask LocalCluster against a serial loop (docs/benchmarks.md).

Both label the same meshes with meshmrf.label, one thread per mesh
(threads=1), C = 3, the demo's attribute curvature:max:0.06; the cluster has 2 worker
processes of one thread and is started before the clock; the third run
is label_folder without a client (dask.bag on threads). Runs alternate; the medians and the speed-up are printed, and the labels
are checked equal.

  PYTHONPATH=build/python python3 bench/dask_folder.py [REPEATS] [MESH...]
"""
import statistics
import sys
import time

import numpy as np

import meshmrf
import meshmrf.dask

# The demo's attribute (.ci/demo): a curvature over a ball, a second or so a mesh.
ATTRIBUTE = "curvature:max:0.06"
DEMO = ["dino", "elephant", "armadillo", "lion-head", "bull", "camel", "cow", "bear", "blobby", "cheese"]

if __name__ == "__main__":
    from distributed import Client, LocalCluster

    repeats = int(sys.argv[1]) if len(sys.argv) > 1 else 3
    meshes = sys.argv[2:] or [f"_data/meshes/{name}.off" for name in DEMO]
    print(f"{len(meshes)} meshes, {repeats} runs each, alternating")

    def serial():
        out = {}
        for path in meshes:
            V, F = meshmrf.read_mesh(path)
            out[path] = meshmrf.label(V, F, ATTRIBUTE, 3, threads=1).labels
        return out

    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster, \
            Client(cluster) as client:
        client.run(lambda: __import__("meshmrf"))  # imported before the clock
        loop, dask, bag = [], [], []
        for _ in range(repeats):
            t = time.perf_counter()
            expected = serial()
            loop.append(time.perf_counter() - t)
            t = time.perf_counter()
            got = meshmrf.dask.label_folder(meshes, ATTRIBUTE, 3, client=client, threads=1)
            dask.append(time.perf_counter() - t)
            assert all(np.array_equal(got[p][0], expected[p]) for p in meshes)
            t = time.perf_counter()
            got = meshmrf.dask.label_folder(meshes, ATTRIBUTE, 3, threads=1)  # dask's threads, no cluster
            bag.append(time.perf_counter() - t)
            assert all(np.array_equal(got[p][0], expected[p]) for p in meshes)
    a, b, c = statistics.median(loop), statistics.median(dask), statistics.median(bag)
    print("| meshes | serial loop, s | LocalCluster, 2 workers, s | speed-up | dask.bag threads, s | speed-up |")
    print("|---|---|---|---|---|---|")
    print(f"| {len(meshes)} | {a:.2f} | {b:.2f} | {a / b:.2f}x | {c:.2f} | {a / c:.2f}x |")
