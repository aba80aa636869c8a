# SPDX-License-Identifier: MIT
"""Thread counts do not change results; progress callables see the work advance and can stop it;
Ctrl-C stops a long call within a second."""

import os
import signal
import subprocess
import sys
import textwrap
import time

import numpy as np
import pytest

import gics


@pytest.fixture(scope="module")
def small(spot):
    """spot decimated to 800 vertices: several batches per call, fast with either method."""
    mesh, vertex_map = gics.decimate(spot, 800)
    assert mesh.n_vertices == 800 and len(vertex_map) == 800
    return mesh


def test_descriptors_do_not_depend_on_threads(small):
    one = gics.descriptors(small, samples=32, threads=1)
    two = gics.descriptors(small, samples=32, threads=2)
    assert one.lengths.shape == (small.n_vertices, 32)
    assert np.array_equal(one.lengths, two.lengths)
    assert np.array_equal(np.asarray(one.dmax), np.asarray(two.dmax))
    assert np.array_equal(one.vertices, two.vertices)


def test_exact_descriptors_do_not_depend_on_threads_or_batches(small):
    vertices = list(range(0, small.n_vertices, 20))
    runs = [gics.descriptors(small, vertices, samples=16, method="exact", threads=t, batch=b)
            for t, b in ((1, 32), (2, 3), (2, 1))]
    for run in runs[1:]:
        assert np.array_equal(runs[0].lengths, run.lengths)
    # Rows are the signatures of single calls (float32).
    solver = gics.GeodesicSolver(small, "exact")
    for row in (0, len(vertices) - 1):
        sig = gics.signature(solver, vertices[row], samples=16)
        assert np.array_equal(runs[0].lengths[row], sig.lengths.astype(np.float32))


@pytest.mark.parametrize("method", ["heat", "exact"])
def test_distances_do_not_depend_on_threads(small, method):
    solver = gics.GeodesicSolver(small, method)
    sources = [0, 17, gics.surface_point(5, [0.2, 0.3, 0.5]), [3, 400], *range(100, 800, 50)]
    one = solver.distances(sources, threads=1)
    two = solver.distances(sources, threads=2)
    assert one.shape == (len(sources), small.n_vertices) and one.dtype == np.float64
    assert np.array_equal(one, two)
    for row, source in enumerate(sources):
        assert np.array_equal(one[row], solver.distance(source)), row


def test_progress_fractions_increase_to_one(small):
    for threads in (1, 2):
        seen = []
        gics.descriptors(small, samples=16, threads=threads, batch=16, progress=seen.append)
        assert len(seen) >= small.n_vertices // 16
        assert np.all(np.diff(seen) > 0) and 0 < seen[0] and seen[-1] == 1.0
    seen = []
    gics.GeodesicSolver(small, "heat").distances(list(range(100)), threads=2, progress=seen.append)
    assert len(seen) >= 2 and np.all(np.diff(seen) > 0) and seen[-1] == 1.0


def test_progress_returning_false_cancels(small):
    calls = []

    def stop(fraction):
        calls.append(fraction)
        return False

    with pytest.raises(gics.Cancelled, match="cancelled"):
        gics.descriptors(small, samples=16, threads=2, batch=8, progress=stop)
    assert len(calls) == 1  # never called again once it said stop
    with pytest.raises(gics.Cancelled):
        gics.GeodesicSolver(small, "heat").distances(list(range(200)), progress=lambda f: f < 0.3)
    # Other return values (None, True) go on.
    assert gics.descriptors(small, [0, 1], samples=4, progress=lambda f: None).lengths.shape == (2, 4)
    # Nothing is left behind: the next call works and Python's SIGINT handler is back.
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler
    assert gics.descriptors(small, [0, 1], samples=4).lengths.shape == (2, 4)


def test_progress_exception_propagates(small):
    class Boom(Exception):
        pass

    error = Boom("from the callable")
    calls = []

    def explode(fraction):
        calls.append(fraction)
        raise error

    with pytest.raises(Boom) as info:
        gics.descriptors(small, samples=16, threads=2, batch=8, progress=explode)
    assert info.value is error and len(calls) == 1
    with pytest.raises(ZeroDivisionError):
        gics.GeodesicSolver(small, "heat").distances(list(range(100)), progress=lambda f: 1 / 0)
    assert gics.descriptors(small, [0], samples=4).lengths.shape == (1, 4)


CHILD = textwrap.dedent("""
    import sys, time, gics
    mesh = gics.read_mesh(sys.argv[1])
    method, batch = sys.argv[2], (None if sys.argv[3] == "default" else int(sys.argv[3]))
    print("started", flush=True)
    try:
        while True:  # each call lasts seconds; Ctrl-C must stop the one it lands in
            gics.descriptors(mesh, method=method, batch=batch, threads=2)
            print("finished one", flush=True)
    except KeyboardInterrupt:
        print("interrupted at", time.monotonic(), flush=True)  # CLOCK_MONOTONIC: system-wide
        raise
""")

def test_keyboard_interrupt_stops_descriptors_within_a_second(optional_data_dir, meshes_dir):
    man = optional_data_dir / "single" / "cgal" / "man_6890.off" if optional_data_dir else None
    if man is not None and man.is_file():
        args = [str(man), "heat", "32"]  # 6889 heat fields: seconds; a batch: tens of milliseconds
    else:  # exact fields on spot: ~30 ms each, the default batch (4 for exact)
        args = [str(meshes_dir / "spot.obj"), "exact", "default"]
    child = subprocess.Popen([sys.executable, "-c", CHILD, *args], stdout=subprocess.PIPE,
                             stderr=subprocess.PIPE, text=True, env=dict(os.environ))
    try:
        assert child.stdout.readline().strip() == "started"
        time.sleep(1.0)
        assert child.poll() is None
        sent = time.monotonic()
        child.send_signal(signal.SIGINT)
        try:
            out, err = child.communicate(timeout=10)
        except subprocess.TimeoutExpired:
            pytest.fail("the child did not stop within 10 s of SIGINT")
        exited = time.monotonic() - sent
    finally:
        if child.poll() is None:
            child.kill()
            child.wait()
    assert "KeyboardInterrupt" in err, err
    assert child.returncode in (-signal.SIGINT, 128 + signal.SIGINT, 1), child.returncode
    # When the call returned with KeyboardInterrupt, on the child's clock; the process's exit
    # adds the interpreter's teardown.
    stamps = [line for line in out.splitlines() if line.startswith("interrupted at ")]
    assert len(stamps) == 1, out
    elapsed = float(stamps[0].split()[-1]) - sent
    assert 0 <= elapsed <= exited
    assert elapsed < 1.0, f"{elapsed:.2f} s from SIGINT to KeyboardInterrupt"
    assert exited < 1.0, f"{exited:.2f} s from SIGINT to the process's exit"


@pytest.mark.slow
def test_man_6890_descriptors_do_not_depend_on_threads(man_6890_path):
    mesh = gics.read_mesh(man_6890_path)
    assert (mesh.n_vertices, mesh.n_faces) == (6889, 13774)  # data/MANIFEST.tsv
    solver = gics.GeodesicSolver(mesh, "heat")
    one = gics.descriptors(solver, threads=1)
    two = gics.descriptors(solver, threads=2)
    assert np.array_equal(one.lengths, two.lengths)
    assert np.array_equal(np.asarray(one.dmax), np.asarray(two.dmax))
