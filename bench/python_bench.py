#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Python-call overhead of the gics package against the C++ benchmarks, on man_6890.

Times, with time.perf_counter (the median of --repeats runs):
  * one heat distance and one exact distance: the mean over the 32 evenly spaced sources
    (vertex i * #V / 32) that heat_bench's HeatSolve and exact_bench's ExactSolve time;
  * all-vertex heat descriptors on 2 threads, as signature_bench's BM_DescriptorsAllVertices/heat;
  * per-call overhead: gics.vertex(0), and distance() on a 12-vertex icosahedron (where the
    solve itself costs microseconds), plus Python minus C++ for the calls above.
The C++ side comes from the Google Benchmark programs (built with -DGICS_BUILD_BENCH=ON) run with
--benchmark_format=json; they read man_6890 from the GICS_DATA baked in when they were built, so
they are compared only when --mesh is man_6890. Targets (issue 17): within 5 % of C++ for calls
over 1 ms, under 20 us of overhead per call. Standard library and numpy only.

    PYTHONPATH=build/python python3 bench/python_bench.py [--mesh FILE] [--bench-dir build/bench]
                                                         [--repeats 3] [--no-cxx]

--mesh defaults to $GICS_DATA/single/cgal/man_6890.off ($GICS_DATA defaults to ../shared/data
beside the repository), else the bundled resources/meshes/spot.obj. --bench-dir defaults to
$GICS_BENCH_DIR or build/bench. Numbers are wall times: each round times Python (one warm-up
call, then calls for at least 0.5 s, as Google Benchmark does) and then the C++ program, and the
table shows the medians over rounds. Run it on an otherwise idle machine: on a loaded one the
spread between rounds exceeds the 5 % being checked.
"""

import argparse
import json
import os
import pathlib
import statistics
import subprocess
import sys
import time

import numpy as np

import gics

REPO = pathlib.Path(__file__).resolve().parents[1]


def default_mesh():
    data = pathlib.Path(os.environ.get("GICS_DATA") or REPO.parent / "shared" / "data")
    man = data / "single" / "cgal" / "man_6890.off"
    return man if man.is_file() else REPO / "resources" / "meshes" / "spot.obj"


def mean_seconds(work, min_time=0.5):
    """Mean wall time of work() over as many calls as fill `min_time` (at least one), after one
    warm-up call: Google Benchmark's way, so that both sides time warm caches."""
    work()
    calls, start = 0, time.perf_counter()
    while True:
        work()
        calls += 1
        elapsed = time.perf_counter() - start
        if elapsed >= min_time:
            return elapsed / calls


def median_seconds(work, repeats):
    """The median wall time of `repeats` calls of work()."""
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        work()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def per_call_seconds(call, calls, repeats):
    return median_seconds(lambda: [call() for _ in range(calls)], repeats) / calls


def cxx_benchmark(bench_dir, program, pattern, field):
    """One value (a counter, or real_time in ms) of the first benchmark matching `pattern`."""
    path = bench_dir / program
    if not os.access(path, os.X_OK):
        return None
    result = subprocess.run([str(path), f"--benchmark_filter={pattern}", "--benchmark_format=json"],
                            capture_output=True, text=True, timeout=900)
    if result.returncode != 0:
        print(f"{program} failed: {result.stderr.strip()[-300:]}", file=sys.stderr)
        return None
    runs = [b for b in json.loads(result.stdout)["benchmarks"] if b.get("run_type") == "iteration"]
    if not runs or "error_occurred" in runs[0]:
        return None
    scale = {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}[runs[0].get("time_unit", "ms")]
    return runs[0][field] if field != "real_time" else runs[0]["real_time"] * scale


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--mesh", type=pathlib.Path, default=default_mesh())
    parser.add_argument("--bench-dir", type=pathlib.Path,
                        default=pathlib.Path(os.environ.get("GICS_BENCH_DIR") or REPO / "build" / "bench"))
    parser.add_argument("--repeats", type=int, default=3, help="rounds per measurement (median)")
    parser.add_argument("--no-cxx", action="store_true", help="skip the C++ benchmark programs")
    args = parser.parse_args()

    mesh = gics.read_mesh(args.mesh)
    n = mesh.n_vertices
    sources = [i * n // 32 for i in range(32)]
    print(f"{mesh}; {len(sources)} sources; median of {args.repeats} rounds")
    heat = gics.GeodesicSolver(mesh, "heat")
    exact = gics.GeodesicSolver(mesh, "exact")
    cxx = not args.no_cxx and args.mesh.name == "man_6890.off"
    if not cxx and not args.no_cxx:
        print(f"(C++ benchmarks skipped: they time man_6890, not {args.mesh.name})")
    # name: (Python work, seconds -> ms, C++ program, filter, field). Python and C++ alternate,
    # round by round, so that a change in the machine's load hits both.
    cases = {
        "heat distance (1 source)": (lambda: [heat.distance(s) for s in sources], 1e3 / 32,
                                     "heat_bench", "^HeatSolve/man_6890/", "ms_per_source"),
        "exact distance (1 source)": (lambda: [exact.distance(s) for s in sources], 1e3 / 32,
                                      "exact_bench", "^ExactSolve/man_6890/", "ms_per_source"),
        "heat descriptors, all vertices, 2 threads": (
            lambda: gics.descriptors(heat, threads=2), 1e3, "signature_bench",
            "^BM_DescriptorsAllVertices/heat/", "real_time"),
    }
    rows = {}  # name -> (python ms, C++ ms or None)
    for name, (work, to_ms, program, pattern, field) in cases.items():
        python_ms, cxx_ms = [], []
        for _ in range(args.repeats):
            python_ms.append(mean_seconds(work) * to_ms)
            if cxx:
                cxx_ms.append(cxx_benchmark(args.bench_dir, program, pattern, field))
        cxx_ms = [t for t in cxx_ms if t is not None]
        rows[name] = (statistics.median(python_ms), statistics.median(cxx_ms) if cxx_ms else None)

    tiny = gics.procedural.icosphere(1.0, 0)
    tiny_heat, tiny_dijkstra = gics.GeodesicSolver(tiny, "heat"), gics.GeodesicSolver(tiny, "dijkstra")
    overhead = {
        "gics.vertex(0)": per_call_seconds(lambda: gics.vertex(0), 20000, args.repeats),
        "dijkstra distance(0), 12 vertices": per_call_seconds(lambda: tiny_dijkstra.distance(0), 5000,
                                                              args.repeats),
        "heat distance(0), 12 vertices": per_call_seconds(lambda: tiny_heat.distance(0), 5000,
                                                          args.repeats),
        "np.asarray(mesh.V) (a view)": per_call_seconds(lambda: np.asarray(mesh.V), 20000,
                                                        args.repeats),
    }

    print(f"\n{'call':44s} {'Python ms':>11s} {'C++ ms':>11s} {'Py - C++':>11s} {'ratio':>7s}  target")
    for name, (py, cc) in rows.items():
        if cc is None:
            print(f"{name:44s} {py:11.4f} {'-':>11s} {'-':>11s} {'-':>7s}")
            continue
        ratio = py / cc
        ok = ratio <= 1.05 if cc > 1.0 else (py - cc) * 1e3 < 20.0
        print(f"{name:44s} {py:11.4f} {cc:11.4f} {(py - cc) * 1e3:9.1f}us {ratio:7.3f}  "
              f"{'met' if ok else 'MISSED'} ({'<= 5 %' if cc > 1.0 else '< 20 us'})")
    print(f"\n{'per-call overhead (upper bounds)':44s} {'us / call':>11s}")
    for name, seconds in overhead.items():
        print(f"{name:44s} {seconds * 1e6:11.2f}  {'met' if seconds < 20e-6 else 'MISSED'} (< 20 us)")


if __name__ == "__main__":
    main()
