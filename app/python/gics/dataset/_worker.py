# SPDX-License-Identifier: MIT
"""The tasks the dataset commands run on Dask workers, and what a worker process keeps between
them: the geodesic solvers of the last few meshes (loading and prefactoring a mesh once, not
once a block) and the last few descriptor matrices read. Each task writes its block atomically
and returns its timings."""

import collections
import os
import time

import numpy as np

import gics

from ._common import save_npy_atomically, save_npz_atomically

_KEPT = 4
# Threads a task uses: 1 on a Dask worker (one worker process a core), 0 (every core) when the
# driver runs the tasks itself (gics.dataset._common.runner sets it).
THREADS = 1
# (path, method) -> GeodesicSolver, most recently used last.
_SOLVERS = collections.OrderedDict()
# path -> Mesh the driver read already (when it runs tasks itself: not read twice).
_MESHES = collections.OrderedDict()
# path -> (mtime_ns, size, rows), most recently used last.
_ROWS = collections.OrderedDict()
_DESCRIPTORS = {}


def _keep(cache, key, value):
    cache[key] = value
    cache.move_to_end(key)
    while len(cache) > _KEPT:
        cache.popitem(last=False)


def _solver(path, method, checksum):
    """(solver, whether it was loaded now): kept from an earlier task when the mesh is the same."""
    key = (path, method)
    solver = _SOLVERS.get(key)
    if solver is not None and solver.mesh.checksum == checksum:
        _SOLVERS.move_to_end(key)
        return solver, False
    mesh = _MESHES.pop(path, None)
    if mesh is None or mesh.checksum != checksum:
        mesh = gics.read_mesh(path)
    if mesh.checksum != checksum:
        raise gics.MeshError(
            f"{path}: the mesh changed during the run (checksum {mesh.checksum}, "
            f"expected {checksum})"
        )
    solver = gics.GeodesicSolver(mesh, method=method)
    _keep(_SOLVERS, key, solver)
    return solver, True


def adopt(path, mesh):
    """Keeps a mesh read at `path` for the next solver made of it in this process."""
    _keep(_MESHES, path, mesh)


def _rows(path):
    """A merged descriptor matrix, read once while the file stays the same."""
    stat = os.stat(path)
    kept = _ROWS.get(path)
    if kept is not None and kept[:2] == (stat.st_mtime_ns, stat.st_size):
        _ROWS.move_to_end(path)
        return kept[2]
    rows = np.load(path, allow_pickle=False)
    _keep(_ROWS, path, (stat.st_mtime_ns, stat.st_size, rows))
    return rows


def _descriptor(name):
    if name not in _DESCRIPTORS:
        _DESCRIPTORS[name] = gics.make_descriptor(name)
    return _DESCRIPTORS[name]


def _timings(start, ready, loaded):
    end = time.perf_counter()
    return {
        "seconds": end - start,
        "load_seconds": ready - start if loaded else 0.0,
        "pid": os.getpid(),
    }


def probe(path, method, checksum, count, rows):
    """Seconds per row of `rows(solver, count)` (one thread) on the mesh at `path`, and what it
    returned: the measurement that sizes the blocks. The solver is kept for the next tasks."""
    solver, _ = _solver(path, method, checksum)
    start = time.perf_counter()
    value = rows(solver, count)
    return (time.perf_counter() - start) / count, value


def compute_block(path, method, checksum, first, last, options, block_path):
    """GICS descriptors of vertices first..last (inclusive) of the mesh at `path`, written
    atomically to `block_path` (.npy and its .json: the files of gics.Descriptors.save)."""
    start = time.perf_counter()
    solver, loaded = _solver(path, method, checksum)
    ready = time.perf_counter()
    d = gics.descriptors(solver, vertices=np.arange(first, last + 1), threads=THREADS, **options)
    d.save(block_path)
    return _timings(start, ready, loaded)


def feature_block(descriptor, path, method, checksum, first, last, block_path):
    """Rows of `descriptor` (a gics.make_descriptor name) for vertices first..last (inclusive),
    float32, written atomically to `block_path` (.npy)."""
    start = time.perf_counter()
    solver, loaded = _solver(path, method, checksum)
    ready = time.perf_counter()
    rows = _descriptor(descriptor).compute(
        solver, vertices=np.arange(first, last + 1), method=method, threads=THREADS
    )
    save_npy_atomically(block_path, rows)
    return _timings(start, ready, loaded)


def query_block(
    descriptor,
    path,
    method,
    checksum,
    reference_rows_path,
    target_rows_path,
    pairs,
    first,
    last,
    negatives,
    seed,
    block_path,
):
    """The evaluation records of queries first..last (inclusive) of the correspondence `pairs`
    (reference ids, target ids, symmetric ids or None) on the target mesh at `path`, written
    atomically to `block_path` (.npz)."""
    start = time.perf_counter()
    solver, loaded = _solver(path, method, checksum)
    reference_ids, target_ids, symmetric_ids = pairs
    reference_rows = _rows(reference_rows_path)[reference_ids]
    target_rows = _rows(target_rows_path)
    ready = time.perf_counter()
    correspondence = gics.Correspondence(reference_ids, target_ids, symmetric_ids)
    records = gics.evaluate_queries(
        _descriptor(descriptor),
        solver,
        correspondence,
        reference_rows,
        target_rows,
        first,
        last + 1,
        negatives=negatives,
        seed=seed,
        threads=THREADS,
    )
    save_npz_atomically(block_path, records)
    return _timings(start, ready, loaded)
