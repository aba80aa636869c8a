#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""How well a D_GICS distance map computed on N samples and interpolated matches the full map
(issue 21), before the sampled map is built into the library.

For a target mesh, the full map needs the descriptors of every vertex (one geodesic field each);
the sampled map needs them only at N farthest-point samples (geodesic, on the edge graph), and
carries the sample values to every vertex with Shepard weights 1/d² over its k nearest samples
(d the edge-graph distance; exact at a sample). The best match is then refined: the vertices
whose nearest sample is one of the m best samples get their own descriptors (one field each).
Sample and refined rows are rows of the full matrix, which is what computing them gives.

Measured per source (sources are vertices of a second mesh of the same shape, so the best
match is not trivially the source itself), against the full map:
  * hit: the refined best match lies within one mean edge length (edge-graph distance) of the
    full map's best match;
  * Spearman's rank correlation of the sampled map (before refinement) with the full map;
  * the extra fields the refinement cost.
Prints one row per N: hit rate, Spearman (median and 5th percentile), fields used; and, as a
bound for any smooth approximation, the Spearman of the full map with its own one-ring average.

    PYTHONPATH=build/python /usr/bin/python3 bench/sampled_map_study.py [--sources 50]
        [--samples 250 500 1000 2000 4000] [--k 3] [--refine 4] [--method heat] [--library]

--library measures the library's own gics.SampledTarget instead (what `gics distance-map`, `gics
render` and the viewer compute: the refine best cells, at most 2048 refined vertices, then the
descent to an exact local minimum); Spearman is then of the refined map.
"""

import argparse
import os
import pathlib
import sys
import time

import numpy as np

import gics

REPO = pathlib.Path(__file__).resolve().parents[1]


def ranks(x):
    r = np.empty(len(x))
    r[np.argsort(x, kind="stable")] = np.arange(len(x))
    return r


def spearman(a, b):
    ra, rb = ranks(a), ranks(b)
    ra -= ra.mean()
    rb -= rb.mean()
    return float(ra @ rb / np.sqrt((ra @ ra) * (rb @ rb)))


def farthest_point_samples(graph, count, k):
    """FPS on the edge graph from vertex 0's farthest vertex; per vertex the k nearest samples
    (indices into the sample list) and their distances, kept while the fields go by."""
    n = graph.mesh.n_vertices
    nearest = np.full((n, k), -1, dtype=np.int64)
    near_d = np.full((n, k), np.inf)
    samples = []
    current = np.asarray(graph.distance(gics.vertex(0)))
    mind = np.full(n, np.inf)
    nxt = int(np.argmax(current))
    for s in range(count):
        samples.append(nxt)
        d = np.asarray(graph.distance(gics.vertex(nxt)))
        # insert (s, d) into the k nearest lists
        worse = d < near_d[:, -1]
        rows = np.nonzero(worse)[0]
        nd = np.concatenate([near_d[rows], d[rows, None]], axis=1)
        ni = np.concatenate([nearest[rows], np.full((len(rows), 1), s)], axis=1)
        order = np.argsort(nd, axis=1, kind="stable")[:, :k]
        near_d[rows] = np.take_along_axis(nd, order, axis=1)
        nearest[rows] = np.take_along_axis(ni, order, axis=1)
        mind = np.minimum(mind, d)
        nxt = int(np.argmax(mind))
    return np.array(samples), nearest, near_d


def sampled_map(sample_values, nearest, near_d):
    """Shepard interpolation over each vertex's k nearest samples (exact at a sample)."""
    at_sample = near_d[:, 0] == 0.0
    with np.errstate(divide="ignore"):
        w = 1.0 / near_d**2  # +inf at a sample, handled below
    w[~np.isfinite(near_d)] = 0.0
    w[at_sample] = 0.0
    w[at_sample, 0] = 1.0
    values = sample_values[np.maximum(nearest, 0)]
    return (w * values).sum(axis=1) / w.sum(axis=1)


def study(target_path, source_path, args):
    target = gics.read_mesh(target_path)
    source_mesh = gics.read_mesh(source_path)
    t0 = time.perf_counter()
    solver = gics.GeodesicSolver(target, method=args.method)
    full = gics.descriptors(solver, samples=100)
    print(f"{target_path.name}: {target.n_vertices} vertices, full descriptors "
          f"{time.perf_counter() - t0:.1f} s", file=sys.stderr, flush=True)
    source_solver = gics.GeodesicSolver(source_mesh, method=args.method)
    rng = np.random.default_rng(21)
    picks = rng.choice(source_mesh.n_vertices, size=args.sources, replace=False)
    signatures = [gics.signature(source_solver, gics.vertex(int(v)), samples=100) for v in picks]
    maps = [np.asarray(gics.distance_map(sig, full)) for sig in signatures]
    graph = gics.GeodesicSolver(target, method="dijkstra")
    h = target.mean_edge_length
    # A bound for any smooth approximation: the full map against its own one-ring average.
    edges = np.asarray(target.E)
    ring_sum = np.zeros((target.n_vertices, len(maps)))
    degree = np.bincount(edges.ravel(), minlength=target.n_vertices)
    stacked = np.stack(maps, axis=1)
    np.add.at(ring_sum, edges[:, 0], stacked[edges[:, 1]])
    np.add.at(ring_sum, edges[:, 1], stacked[edges[:, 0]])
    smoothed = (stacked + ring_sum) / (1 + degree)[:, None]
    ring_bound = float(np.median([spearman(smoothed[:, i], m) for i, m in enumerate(maps)]))
    rows = []
    for n_samples in args.samples:
        if n_samples >= target.n_vertices:
            continue
        hits, rhos, extra = 0, [], []
        if args.library:
            target_samples = gics.SampledTarget(solver, samples=n_samples, neighbours=args.k,
                                                refine=args.refine)
            for sig, m in zip(signatures, maps):
                refined = np.asarray(target_samples.distance_map(sig))
                rhos.append(spearman(refined, m))
                extra.append(0)
                truth, guess = int(np.argmin(m)), int(np.argmin(refined))
                hits += np.asarray(graph.distance(gics.vertex(truth)))[guess] <= h * (1 + 1e-9)
            rows.append((n_samples, hits / len(maps), float(np.median(rhos)),
                         float(np.percentile(rhos, 5)), float("nan")))
            print(f"  N={n_samples} (library): hit {hits / len(maps):.2f}, Spearman median "
                  f"{np.median(rhos):.4f}", file=sys.stderr, flush=True)
            continue
        samples, nearest, near_d = farthest_point_samples(graph, n_samples, args.k)
        for m in maps:
            approx = sampled_map(m[samples], nearest, near_d)
            rhos.append(spearman(approx, m))
            best_samples = np.argsort(m[samples], kind="stable")[: args.refine]
            cells = np.isin(nearest[:, 0], best_samples)
            refined = approx.copy()
            refined[cells] = m[cells]  # their own descriptors
            extra.append(int(cells.sum()))
            truth = int(np.argmin(m))
            guess = int(np.argmin(refined))
            d = np.asarray(graph.distance(gics.vertex(truth)))[guess]
            hits += d <= h * (1 + 1e-9)
        rows.append((n_samples, hits / len(maps), float(np.median(rhos)),
                     float(np.percentile(rhos, 5)), float(np.mean(extra))))
        print(f"  N={n_samples}: hit {hits / len(maps):.2f}, Spearman median "
              f"{np.median(rhos):.4f}", file=sys.stderr, flush=True)
    print(f"\n{target_path.name} ({target.n_vertices} vertices; sources on {source_path.name}, "
          f"{args.sources}; k={args.k}, refine {args.refine} cells, {args.method}); the full map "
          f"against its own one-ring average: Spearman median {ring_bound:.4f}")
    print("| N | best match within 1 edge | Spearman median | Spearman 5th pct | refine fields |")
    print("|---|---|---|---|---|")
    for n, hit, med, p5, ex in rows:
        print(f"| {n} | {hit:.2f} | {med:.4f} | {p5:.4f} | {ex:.0f} |")


def main():
    data = pathlib.Path(os.environ.get("GICS_DATA", REPO.parent / "shared" / "data")) / "single/cgal"
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sources", type=int, default=50)
    parser.add_argument("--samples", type=int, nargs="+", default=[250, 500, 1000, 2000, 4000])
    parser.add_argument("--k", type=int, default=3)
    parser.add_argument("--refine", type=int, default=4)
    parser.add_argument("--method", default="heat")
    parser.add_argument("--library", action="store_true",
                        help="measure gics.SampledTarget (refined, with the descent)")
    parser.add_argument("--pairs", nargs="+", default=["man_6890:man", "refined_elephant:elephant"],
                        help="target:source mesh names in $GICS_DATA/single/cgal")
    args = parser.parse_args()
    for pair in args.pairs:
        target, source = pair.split(":")
        study(data / f"{target}.off", data / f"{source}.off", args)


if __name__ == "__main__":
    main()
