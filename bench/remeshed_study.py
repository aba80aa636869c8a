#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""GICS against WKS on independently remeshed shapes (issue 19): the protocol, fixed before any
number of it was looked at, and one table per run.

Data: ../shared/data/tosca_5k_bcicp (TOSCA remeshed to ~5k vertices, each shape on its own). The
training classes are cat, centaur, david, horse, michael, victoria and wolf; the pairs are the
lines of test_pairs.txt whose shapes belong to them (BCICP's intra-class pairs), each (A, B)
matched from A to B.

Per pair:
  * queries: `--queries` (500) of A's 5000 .vts points, evenly strided (Correspondence.subsample);
    ground truth line k of A.vts <-> line k of B.vts, and B.sym.vts for the symmetric variant
    (a match or its mirror image counts);
  * descriptor rows of every vertex of A and B, computed once per shape (`--method`, heat by
    default: exact all-vertex descriptors of 67 shapes would take hours here);
  * CMC@10, Princeton C(0.05) and C(0.25) (geodesic error over sqrt(area) of B), EER (100 ROC
    negatives per query, seed 1), plain and symmetric.
Reported: the mean over the pairs of each measure. Every pair has the same number of queries, so
the CMC and Princeton means are the fractions pooled over all queries; the EER is the mean of the
pairs' EERs.

    PYTHONPATH=build/python /usr/bin/python3 bench/remeshed_study.py \\
        [-d gics:x4 gics:x2 gics:x wks] [--classes cat wolf] [--queries 500] [--method heat]
        [--json OUT.json]
"""

import argparse
import json
import os
import pathlib
import re
import sys
import time

import numpy as np

import gics

REPO = pathlib.Path(__file__).resolve().parents[1]
CLASSES = ["cat", "centaur", "david", "horse", "michael", "victoria", "wolf"]
MEASURES = [("CMC@10", "cmc10"), ("C(0.05)", "c005"), ("C(0.25)", "c025"), ("EER", "eer")]


def class_of(shape):
    return re.sub(r"\d+$", "", shape)


def training_pairs(folder, classes):
    pairs = []
    for line in (folder / "test_pairs.txt").read_text().splitlines():
        parts = line.split()
        if len(parts) == 2 and class_of(parts[0]) in classes and class_of(parts[1]) in classes:
            pairs.append((parts[0], parts[1]))
    return pairs


def measures(curves):
    return {"cmc10": float(curves["cmc"][9]), "c005": float(curves["princeton"]["c005"]),
            "c025": float(curves["princeton"]["c025"]), "eer": float(curves["roc"]["eer"])}


def study(args):
    folder = pathlib.Path(args.data)
    shapes_dir = folder / "vtx_5k"
    pairs = training_pairs(folder, set(args.classes))
    names = sorted({s for p in pairs for s in p})
    meshes = {n: gics.read_mesh(shapes_dir / f"{n}.off") for n in names}
    solvers = {n: gics.GeodesicSolver(m, method=args.method) for n, m in meshes.items()}
    print(f"{len(pairs)} pairs of {len(names)} shapes ({', '.join(args.classes)}), "
          f"{args.queries} queries each, {args.method} geodesics", file=sys.stderr, flush=True)
    results = {}
    for spec in args.descriptors:
        descriptor = gics.make_descriptor(spec)
        t0 = time.perf_counter()
        rows = {n: descriptor.compute(solvers[n], method=args.method) for n in names}
        t_rows = time.perf_counter() - t0
        per_pair = []
        for a, b in pairs:
            corres = gics.read_vts_correspondence(
                shapes_dir / "corres" / f"{a}.vts", meshes[a].n_vertices,
                shapes_dir / "corres" / f"{b}.vts", meshes[b].n_vertices,
                shapes_dir / "corres" / f"{b}.sym.vts").subsample(args.queries)
            r = gics.evaluate(descriptor, solvers[a], solvers[b], corres,
                              reference_rows=rows[a][np.asarray(corres.reference)],
                              target_rows=rows[b], method=args.method, seed=1)
            per_pair.append({"pair": [a, b], "plain": measures(r["plain"]),
                             "symmetric": measures(r["symmetric"])})
        mean = {variant: {key: float(np.mean([p[variant][key] for p in per_pair]))
                          for _, key in MEASURES} for variant in ("plain", "symmetric")}
        results[spec] = {"mean": mean, "pairs": per_pair, "rows_seconds": t_rows,
                         "seconds": time.perf_counter() - t0}
        print(f"  {spec}: CMC@10 {mean['plain']['cmc10']:.3f}, EER {mean['plain']['eer']:.3f} "
              f"({time.perf_counter() - t0:.0f} s)", file=sys.stderr, flush=True)
    return pairs, results


def main():
    data = pathlib.Path(os.environ.get("GICS_DATA", REPO.parent / "shared" / "data"))
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("-d", "--descriptors", nargs="+",
                        default=["gics:x4", "gics:x2", "gics:x", "wks"])
    parser.add_argument("--classes", nargs="+", default=CLASSES)
    parser.add_argument("--queries", type=int, default=500)
    parser.add_argument("--method", default="heat")
    parser.add_argument("--data", default=str(data / "tosca_5k_bcicp"))
    parser.add_argument("--json", help="write every pair's measures here")
    args = parser.parse_args()
    pairs, results = study(args)
    print(f"\n{len(pairs)} pairs ({', '.join(args.classes)}), {args.queries} queries each, "
          f"{args.method}; means over the pairs")
    header = " | ".join(f"{label} {v}" for v in ("plain", "sym") for label, _ in MEASURES)
    print(f"| descriptor | {header} |")
    print("|---" * (1 + 2 * len(MEASURES)) + "|")
    for spec, r in results.items():
        cells = " | ".join(f"{r['mean'][v][key]:.3f}" for v in ("plain", "symmetric")
                           for _, key in MEASURES)
        print(f"| {spec} | {cells} |")
    if args.json:
        pathlib.Path(args.json).write_text(json.dumps(
            {"pairs": pairs, "queries": args.queries, "method": args.method, "results": results},
            indent=1))


if __name__ == "__main__":
    main()
