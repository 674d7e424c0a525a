# SPDX-License-Identifier: GPL-3.0-or-later
# How a run behaves in Python: arrays read in place, progress, Ctrl-C, the
# GIL released, and labels independent of the input array's layout.
import _thread
import os
import threading
import tracemalloc

import numpy as np
import pytest

import meshmrf


@pytest.fixture(scope="module")
def mesh(data_dir):
    return meshmrf.read_mesh(os.path.join(data_dir, "elephant.off"))


def numpy_peak(call):
    """The peak of the memory NumPy (and Python) allocate during call (tracemalloc)."""
    tracemalloc.start()
    try:
        call()
        return tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()


def test_contiguous_float64_and_int_arrays_are_read_in_place():
    # A large wavy grid: a copy of V (24 bytes a vertex) would show in NumPy's allocations.
    n = 400
    x, y = np.meshgrid(np.arange(n, dtype=float), np.arange(n, dtype=float))
    z = 10 * np.sin(x / 17) * np.cos(y / 23)
    V = np.column_stack([x.ravel(), y.ravel(), z.ravel()])
    idx = np.arange(n * n).reshape(n, n)
    a, b, c, d = idx[:-1, :-1].ravel(), idx[:-1, 1:].ravel(), idx[1:, 1:].ravel(), idx[1:, :-1].ravel()
    F64 = np.concatenate([np.column_stack([a, b, c]), np.column_stack([a, c, d])])
    values = V[:, 2].copy()
    for F in (F64, F64.astype(np.int32)):
        peak = numpy_peak(lambda: meshmrf.label(V, F, values, 2, optimizer="icm"))
        assert peak < V.nbytes / 2, peak  # the outputs only: labels and regions, int32 each
    # Other dtypes and layouts are converted once (a float64 V, an int64 F) ...
    V32, Ff = V.astype(np.float32), np.asfortranarray(F64)
    assert numpy_peak(lambda: meshmrf.attribute(V32, F64, "curvature", measure="mean")) >= V.nbytes
    assert numpy_peak(lambda: meshmrf.attribute(V, Ff, "curvature", measure="mean")) >= F64.nbytes
    # ... and give the same results.
    r = meshmrf.label(V, F64, values, 2, optimizer="icm")
    s = meshmrf.label(np.asfortranarray(V), Ff, np.repeat(values, 2)[::2], 2, optimizer="icm")  # strided
    np.testing.assert_array_equal(r.labels, s.labels)


def test_inputs_are_not_modified(mesh):
    V, F = mesh
    V0, F0 = V.copy(), F.copy()
    y = meshmrf.attribute(V, F, "curvature", measure="mean")
    y0 = y.copy()
    meshmrf.label(V, F, y, 3)
    np.testing.assert_array_equal(V, V0)
    np.testing.assert_array_equal(F, F0)
    np.testing.assert_array_equal(y, y0)


def test_progress_is_called_once_per_stage_and_sweep(mesh):
    V, F = mesh
    events = []
    meshmrf.label(V, F, "mean-curvature", 3, optimizer="anneal", iterations=12,
                  progress=lambda stage, sweep, sweeps, energy: events.append((stage, sweep, sweeps, energy)))
    stages = [e[0] for e in events if e[1] == 0]
    sweeps = [e for e in events if e[1] > 0 and e[0] == "anneal"]
    assert "kmeans" in stages and "anneal" in stages
    assert [e[1] for e in sweeps] == list(range(1, 13)) and all(e[2] == 12 for e in sweeps)
    assert all(np.isfinite(e[3]) for e in sweeps)


@pytest.mark.parametrize("threads", [1, 2])
def test_an_exception_of_progress_stops_the_run(mesh, threads):
    V, F = mesh
    calls = []

    def stop(stage, sweep, sweeps, energy):
        calls.append(sweep)
        if sweep == 3:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        meshmrf.label(V, F, "mean-curvature", 3, optimizer="anneal", iterations=100000, threads=threads,
                      progress=stop)
    assert calls[-1] == 3


def test_ctrl_c_stops_a_long_run_within_a_sweep(mesh):
    V, F = mesh
    running = threading.Event()
    sweeps = []

    def record(stage, sweep, total, energy):
        sweeps.append(sweep)
        if sweep == 5:
            running.set()

    def interrupt():
        running.wait()
        _thread.interrupt_main()  # as Ctrl-C: SIGINT's handler

    t = threading.Thread(target=interrupt)
    t.start()
    with pytest.raises(KeyboardInterrupt):
        meshmrf.label(V, F, "mean-curvature", 3, optimizer="anneal", iterations=1000000, threads=2, progress=record)
    t.join()
    assert 5 <= max(sweeps) < 1000000


def test_threads_label_in_parallel_with_the_gil_released(mesh):
    V, F = mesh
    serial = [meshmrf.label(V, F, "mean-curvature", k, optimizer="anneal", iterations=200, threads=1).labels
              for k in (2, 3)]
    out = {}

    def run(k):
        out[k] = meshmrf.label(V, F, "mean-curvature", k, optimizer="anneal", iterations=200, threads=1).labels

    workers = [threading.Thread(target=run, args=(k,)) for k in (2, 3)]
    for w in workers:
        w.start()
    for w in workers:
        w.join()
    np.testing.assert_array_equal(out[2], serial[0])
    np.testing.assert_array_equal(out[3], serial[1])
