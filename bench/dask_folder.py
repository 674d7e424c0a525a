#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""A folder of meshes on Dask against a serial loop (docs/benchmarks.md).

Every run labels the same meshes with meshmrf.label, one thread per mesh
(threads=1), C = 3, the demo's attribute curvature:max:0.06: a serial loop;
label_folder on a LocalCluster of 2 worker processes (one thread each); on a
LocalCluster of 2 workers that are threads of this process; and without a
client (dask.bag on the threads of this process). The clusters are started
before the clock and are not set as dask's default. Runs alternate; the
medians and speed-ups are printed, and the labels are checked equal.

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

    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as processes, \
            LocalCluster(n_workers=2, threads_per_worker=1, processes=False, dashboard_address=None) as threads, \
            Client(processes, set_as_default=False) as on_processes, Client(threads, set_as_default=False) as on_threads:
        on_processes.run(lambda: __import__("meshmrf"))  # imported before the clock
        runs = {"serial": [], "processes": [], "threads": [], "bag": []}
        clients = {"processes": on_processes, "threads": on_threads, "bag": None}
        for _ in range(repeats):
            t = time.perf_counter()
            expected = serial()
            runs["serial"].append(time.perf_counter() - t)
            for name, client in clients.items():
                t = time.perf_counter()
                got = meshmrf.dask.label_folder(meshes, ATTRIBUTE, 3, client=client, threads=1)
                runs[name].append(time.perf_counter() - t)
                assert all(np.array_equal(got[p][0], expected[p]) for p in meshes), name
    s = {name: statistics.median(times) for name, times in runs.items()}
    print("| meshes | serial loop, s | LocalCluster, 2 processes, s | speed-up | LocalCluster, 2 threads, s "
          "| speed-up | no client (threads), s | speed-up |")
    print("|---|---|---|---|---|---|---|---|")
    print(f"| {len(meshes)} | {s['serial']:.2f} | " +
          " | ".join(f"{s[n]:.2f} | {s['serial'] / s[n]:.2f}x" for n in ("processes", "threads", "bag")) + " |")
