# SPDX-License-Identifier: MIT
"""Every call that may run more than a second takes progress= and stops within 0.5 s of a cancel
(docs/python.md, "Every function at a glance", marks them). Each case asks to stop 0.1 s into the
work: the progress callable returns True until then and False at its first call after it, and
the call must raise gics.Cancelled within 0.5 s of that moment. Ctrl-C goes through the same
flag (python_call.h; tests/python/test_threads_and_cancel.py sends a real SIGINT)."""

import os
import time

import numpy as np
import pytest

import gics

ASK_AFTER = 0.1  # seconds into the call when the "user" asks to stop
# Seconds the call may take to stop after that: 0.5 in the builds users run; the sanitizer
# suite's instrumented code runs about 4x slower, so its bound is 4x too.
SANITIZED = "libasan" in os.environ.get("LD_PRELOAD", "")
WITHIN = 0.5 * (4 if SANITIZED else 1)


def stop_latency(call, ask_after=ASK_AFTER):
    """Runs call(progress) and returns the seconds from the stop request, `ask_after` seconds
    into the call, to gics.Cancelled."""
    start = time.perf_counter()
    asked = start + ask_after
    answers = []

    def progress(fraction):
        assert 0.0 <= fraction <= 1.0, fraction
        answers.append(time.perf_counter() < asked)
        return answers[-1]

    with pytest.raises(gics.Cancelled):
        call(progress)
    stopped = time.perf_counter()
    assert not answers[-1], "the call finished before the stop was asked: make it bigger"
    assert answers.count(False) == 1, "polled again after it was told to stop"
    return stopped - asked


@pytest.fixture(scope="module")
def big(elephant):
    """elephant, Loop-subdivided once: 11k vertices, so that whole-shape work lasts seconds."""
    return gics.loop_subdivide(elephant, 1)


@pytest.fixture(scope="module")
def exact_spot(spot):
    return gics.GeodesicSolver(spot, "exact")


@pytest.fixture(scope="module")
def heat_big(big):
    return gics.GeodesicSolver(big, "heat")


def prepared(name, spot, elephant, big, exact_spot, heat_big):
    """The call(progress) of case `name`, its inputs made beforehand (not timed). Each lasts
    well over ASK_AFTER when not stopped."""
    rows = list(range(0, spot.n_vertices, 3))
    if name == "descriptors":
        return lambda p: gics.descriptors(exact_spot, rows, method="exact", progress=p)
    if name == "GeodesicSolver.distances":
        return lambda p: exact_spot.distances(rows, progress=p)
    if name == "curve_signatures":
        curves = [gics.polyline([int(a), int(b)], spot) for a, b in np.array(spot.E)[:400:4]]
        return lambda p: gics.curve_signatures(exact_spot, curves, progress=p)
    if name == "SampledTarget":
        return lambda p: gics.SampledTarget(big, samples=4000, method="exact", progress=p)
    if name == "SampledTarget.distance_map":
        # Heat fields on the target: the refinement's hundreds of fields last seconds.
        target = gics.SampledTarget(heat_big, samples=200, refine=200, refine_vertices=8000)
        source = gics.signature(heat_big, 0)
        return lambda p: target.distance_map(source, progress=p)
    if name == "hog":
        return lambda p: gics.hog(exact_spot, rows, progress=p)
    if name == "tevs":
        return lambda p: gics.tevs(exact_spot, rows, progress=p)
    if name == "Descriptor.compute":
        descriptor = gics.make_descriptor("gics")
        return lambda p: descriptor.compute(exact_spot, rows, progress=p)
    if name == "evaluate":
        pairs = gics.identity_correspondence(elephant.n_vertices,
                                             elephant.n_vertices).subsample(400)
        hog = gics.make_descriptor("hog")
        return lambda p: gics.evaluate(hog, elephant, elephant, pairs, method="exact", progress=p)
    if name == "stability":
        counterpart = gics.nearest_vertex_map(elephant, spot)
        descriptor = gics.make_descriptor("gics")
        return lambda p: gics.stability(descriptor, spot, elephant, counterpart, method="exact",
                                        progress=p)
    if name == "compatibility_matrix":
        return lambda p: gics.compatibility_matrix(spot, elephant, method="exact", progress=p)
    if name == "render":
        return lambda p: gics.render([spot, big], 0, method="exact", size=(64, 64), progress=p)
    if name == "signature_distance_matrix":
        rows_of_spot = gics.descriptors(spot, samples=100)  # 2930 x 2930 pairs: seconds
        return lambda p: gics.signature_distance_matrix(rows_of_spot, rows_of_spot, progress=p)
    if name == "wks":
        return lambda p: gics.wks(big, progress=p)
    if name == "Descriptor.compute (wks)":
        wks = gics.make_descriptor("wks")
        return lambda p: wks.compute(big, progress=p)
    raise KeyError(name)


NAMES = ["descriptors", "GeodesicSolver.distances", "curve_signatures", "SampledTarget",
         "SampledTarget.distance_map", "hog", "tevs", "Descriptor.compute", "evaluate",
         "stability", "compatibility_matrix", "render", "signature_distance_matrix", "wks",
         "Descriptor.compute (wks)"]


@pytest.mark.parametrize("name", NAMES)
def test_a_cancel_stops_the_call_within_half_a_second(name, spot, elephant, big, exact_spot,
                                                      heat_big):
    call = prepared(name, spot, elephant, big, exact_spot, heat_big)
    latency = stop_latency(call)
    print(f"{name}: stopped {latency:.3f} s after the request")
    assert latency < WITHIN, f"{name}: {latency:.2f} s from the stop request to Cancelled"


@pytest.fixture(scope="module")
def refined_elephant(optional_data_dir, big):
    """refined_elephant (44k vertices) when the shared corpus is there, else `big` (11k)."""
    path = optional_data_dir / "single" / "cgal" / "refined_elephant.off" if optional_data_dir \
        else None
    return gics.read_mesh(path) if path is not None and path.is_file() else big


ASK_EARLY = {"nearest_vertex_map": 0.02}  # calls over in well under a second
SINGLE = ["GeodesicSolver.distance", "geodesic_distance", "GeodesicSolver.path", "geodesic_path",
          "signature", "laplacian_spectrum", "decimate", "nearest_vertex_map", "read_mesh"]


def single_call(name, mesh, big, tmp_path_factory):
    if name == "GeodesicSolver.distance":
        solver = gics.GeodesicSolver(gics.loop_subdivide(mesh, 1), "exact")  # seconds a solve
        return lambda p: solver.distance(0, progress=p)
    if name == "geodesic_distance":
        # The one-shot builds its solver first, unpolled (0.2 s at 177k): a 44k mesh's solve
        # is the long part (without the shared corpus, `big` subdivided once: 44k too).
        target = mesh if mesh.n_vertices >= 40000 else gics.loop_subdivide(mesh, 1)
        return lambda p: gics.geodesic_distance(target, 0, progress=p)
    if name in ("GeodesicSolver.path", "geodesic_path"):
        # The exact solve that the path is traced through (keeping its windows: 44k vertices,
        # not 177k, whose windows would take gigabytes).
        target = mesh if mesh.n_vertices >= 40000 else gics.loop_subdivide(mesh, 1)
        if name == "geodesic_path":
            return lambda p: gics.geodesic_path(target, 0, target.n_vertices - 1, progress=p)
        solver = gics.GeodesicSolver(target, "exact")
        return lambda p: solver.path(0, target.n_vertices - 1, progress=p)
    if name == "signature":
        solver = gics.GeodesicSolver(gics.loop_subdivide(mesh, 1), "exact")
        return lambda p: gics.signature(solver, 0, progress=p)
    if name == "laplacian_spectrum":
        return lambda p: gics.laplacian_spectrum(big, 300, progress=p)
    if name == "decimate":
        finer = gics.loop_subdivide(mesh, 1)
        return lambda p: gics.decimate(finer, 1000, progress=p)
    if name == "nearest_vertex_map":
        # With its k-d tree the whole map of 700k against 700k vertices lasts ~0.2 s (it took
        # seconds when this test was written): asked to stop 20 ms in (ASK_EARLY), during the
        # tree's build, it stops at the next subtree of 4096 points.
        finer = gics.loop_subdivide(mesh, 2)
        return lambda p: gics.nearest_vertex_map(finer, finer, progress=p)
    if name == "read_mesh":
        path = tmp_path_factory.mktemp("read") / "big.off"
        # 700k vertices, ~60 MiB of text: about a second to parse (a 177k file could be read
        # in under ASK_AFTER from a warm page cache)
        gics.loop_subdivide(mesh, 2).write_off(path)
        return lambda p: gics.read_mesh(path, progress=p)
    raise KeyError(name)


@pytest.mark.parametrize("name", SINGLE)
def test_a_cancel_stops_one_long_operation_within_half_a_second(name, refined_elephant, big,
                                                                tmp_path_factory):
    call = single_call(name, refined_elephant, big, tmp_path_factory)
    latency = stop_latency(call, ASK_EARLY.get(name, ASK_AFTER))
    print(f"{name}: stopped {latency:.3f} s after the request")
    assert latency < WITHIN, f"{name}: {latency:.2f} s from the stop request to Cancelled"
