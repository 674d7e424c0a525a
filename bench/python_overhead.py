#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""What meshmrf.label costs over the tool's own in-process stages (docs/benchmarks.md).

For C = 2 and 3 on one mesh (default bunny00.off), alternating runs of
  - the tool: `meshmrf label MESH -k C -q --report R.json`; its work is the
    report's seconds total − read − write (attribute, labelling, regions),
  - the module: meshmrf.label(V, F, "mean-curvature", C) on the arrays of
    read_mesh, wall-clock, less its report's seconds.read (mesh and graph
    from the arrays, which the tool counts in its read),
and prints the median of each and their ratio, plus the module's whole wall
time (array conversion, mesh and graph building included).

  PYTHONPATH=build/python python3 bench/python_overhead.py [MESH] [REPEATS] [CLI]
"""
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

import meshmrf

mesh = sys.argv[1] if len(sys.argv) > 1 else "_data/meshes/bunny00.off"
repeats = int(sys.argv[2]) if len(sys.argv) > 2 else 5
cli = sys.argv[3] if len(sys.argv) > 3 else "build/cli/meshmrf"
V, F = meshmrf.read_mesh(mesh)
print(f"{mesh}: {len(V)} vertices, {len(F)} faces, {repeats} runs each, alternating")
print("| C | tool stages, s | module, s | ratio | module with mesh and graph building, s |")
print("|---|---|---|---|---|")
with tempfile.TemporaryDirectory() as tmp:
    report_path = os.path.join(tmp, "r.json")
    for C in (2, 3):
        tool, module, whole = [], [], []
        for _ in range(repeats):
            subprocess.run([cli, "label", mesh, "-k", str(C), "-q", "--report", report_path], check=True)
            s = json.load(open(report_path))["seconds"]
            tool.append(s["total"] - s["read"] - s["write"])
            t = time.perf_counter()
            r = meshmrf.label(V, F, "mean-curvature", C)
            wall = time.perf_counter() - t
            module.append(wall - r.report["seconds"]["read"])
            whole.append(wall)
        a, b = statistics.median(tool), statistics.median(module)
        print(f"| {C} | {a:.3f} | {b:.3f} | {b / a:.3f} | {statistics.median(whole):.3f} |")
