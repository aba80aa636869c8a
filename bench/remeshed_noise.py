#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""What bounds GICS on independently remeshed shapes (issue 19): per band of radii, how far a
query's lengths are from its true match's (the noise the remeshing adds), against how far the
true match's lengths are from its 1-ring neighbours' (the signal a descriptor must resolve to
rank the match among the few nearest vertices, CMC@10).

For each pair of remeshed_study.py's protocol (or --classes), `--queries` queries x with true
match t on B: at the x⁴ radii r_i = (i/n)⁴·d_max(x), the GICS term |a − b|/(a + b) between
l_x(r_i) and l_t(r_i) (noise), and between l_t(r_i) and l_n(r_i) for the neighbours n of t on B
(signal), from remeshed_screen.py's dense tables (heat geodesics; the paper's lengths, and with
--cone the cone model below one mean edge). Printed: the median of each per band of r in mean
edges ē, and their ratio; where noise/signal is well above 1, the band cannot tell the true
vertex from its neighbours.

    PYTHONPATH=build/python /usr/bin/python3 bench/remeshed_noise.py [--queries 50] [--cone]
"""

import argparse
import os
import pathlib
import sys
import tempfile

import numpy as np

import gics

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import remeshed_screen as screen  # noqa: E402
import remeshed_study  # noqa: E402

# Bands of r / d_max(x); on the 5k shapes (mean edge ≈ d_max/80) they are about 1, 4, 16 and 64
# mean edges.
BANDS = [(0, 0.0125), (0.0125, 0.05), (0.05, 0.2), (0.2, 0.8), (0.8, 1.01)]


def neighbours(mesh):
    F = np.asarray(mesh.F)
    ring = [set() for _ in range(mesh.n_vertices)]
    for a, b in ((0, 1), (1, 2), (2, 0)):
        for u, v in zip(F[:, a], F[:, b]):
            ring[u].add(v)
            ring[v].add(u)
    return [np.array(sorted(r)) for r in ring]


class HiresShape:
    """What lengths() reads of a shape without a dense table: d_max per vertex is filled in as
    fields are solved."""

    def __init__(self, mesh, method):
        self.edge = mesh.mean_edge_length
        self.theta = screen.angle_sums(mesh)
        self.dmax = DmaxOnDemand(mesh, method)


class DmaxOnDemand:
    def __init__(self, mesh, method):
        self.solver = gics.GeodesicSolver(mesh, method=method)
        self.known = {}

    def __getitem__(self, v):
        v = int(v)
        if v not in self.known:
            self.known[v] = float(np.max(self.solver.distance(gics.vertex(v))))
        return self.known[v]


def lengths(solver, mesh, vertex, radii, v, dense):
    """The paper's lengths (or the cone model's) of one vertex's field solved by `solver`."""
    field = solver.distance(gics.vertex(int(vertex)))
    values = np.asarray(gics.isocontour_lengths(mesh, field, list(radii)))
    if v["cone"] > 0:
        values = np.where(radii < v["cone"] * dense.edge, dense.theta[vertex] * radii, values)
    return values


def main():
    data = pathlib.Path(os.environ.get("GICS_DATA", remeshed_study.REPO.parent / "shared" / "data"))
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--queries", type=int, default=50)
    parser.add_argument("--classes", nargs="+", default=remeshed_study.CLASSES)
    parser.add_argument("--cone", action="store_true")
    parser.add_argument("--method", help="solve the fields with this method (heat, exact) instead "
                        "of reading the dense heat tables; with --pairs")
    parser.add_argument("--hires", action="store_true",
                        help="the same pairs on tosca_hires, which shares one connectivity per "
                        "class (identity ground truth; needs --method)")
    parser.add_argument("--hires-pairs", action="store_true",
                        help="only the pairs whose shapes tosca_hires also has")
    parser.add_argument("--pairs", type=int, default=0,
                        help="only every k-th pair, k chosen to keep this many (0: all)")
    parser.add_argument("--data", default=str(data / "tosca_5k_bcicp"))
    parser.add_argument("--cache", default=str(pathlib.Path(tempfile.gettempdir()) /
                                                    "gics-remeshed-screen"))
    args = parser.parse_args()
    folder = pathlib.Path(args.data)
    v = screen.make_variant("base-cone1-x4" if args.cone else "base-x4")
    for group in (["wolf"], [c for c in args.classes if c != "wolf"]):
        pairs = remeshed_study.training_pairs(folder, set(group))
        hires = folder.parent / "tosca_hires"
        if args.hires or args.hires_pairs:
            pairs = [p for p in pairs if all((hires / f"{s}.off").exists() for s in p)]
        if args.pairs and len(pairs) > args.pairs:
            pairs = pairs[::len(pairs) // args.pairs][:args.pairs]
        names = sorted({s for p in pairs for s in p})
        if args.hires:
            meshes = {n: gics.read_mesh(hires / f"{n}.off") for n in names}
            dense = {n: HiresShape(meshes[n], args.method) for n in names}
        else:
            meshes, tables = screen.dense_tables(folder, names, pathlib.Path(args.cache))
            dense = {n: screen.Dense(t) for n, t in tables.items()}
        rings = {n: neighbours(meshes[n]) for n in {b for _, b in pairs}}
        if args.method:
            solvers = {n: gics.GeodesicSolver(meshes[n], method=args.method) for n in names}
        noise = [[] for _ in BANDS]
        signal = [[] for _ in BANDS]
        corres_dir = folder / "vtx_5k" / "corres"
        for a, b in pairs:
            if args.hires:
                c = gics.identity_correspondence(meshes[a].n_vertices,
                                                   meshes[b].n_vertices).subsample(args.queries)
            else:
                c = gics.read_vts_correspondence(
                    corres_dir / f"{a}.vts", meshes[a].n_vertices, corres_dir / f"{b}.vts",
                    meshes[b].n_vertices, corres_dir / f"{b}.sym.vts").subsample(args.queries)
            da, db = dense[a], dense[b]
            for x, t in zip(np.asarray(c.reference), np.asarray(c.target)):
                r = (np.arange(1, screen.N + 1) / screen.N) ** v["p"] * da.dmax[x]
                r = r[r <= min(da.dmax[x], db.dmax[t])]
                if args.method:
                    lx = lengths(solvers[a], meshes[a], x, r, v, da)
                    lt = lengths(solvers[b], meshes[b], t, r, v, db)
                    ln = np.stack([lengths(solvers[b], meshes[b], n, r, v, db)
                                   for n in rings[b][t]])
                else:
                    lx = screen.evaluate(v, da, x, r)
                    lt = screen.evaluate(v, db, t, r)
                    ln = np.stack([screen.evaluate(v, db, n, r) for n in rings[b][t]])
                tn = screen.terms(lx, lt)
                ts = np.median(screen.terms(lt[None, :], ln), axis=0)
                band = r / da.dmax[x]
                for k, (lo, hi) in enumerate(BANDS):
                    inside = (band >= lo) & (band < hi)
                    noise[k].extend(tn[inside])
                    signal[k].extend(ts[inside])
        label = "shared connectivity (wolf)" if group == ["wolf"] else "remeshed (other classes)"
        if args.hires:
            label = "tosca_hires, shared connectivity, " + ("wolf" if group == ["wolf"] else
                                                             "other classes")
        print(f"\n{label}, {v['name']}, {args.method or 'heat (dense tables)'}: {len(pairs)} pairs,"
              f" {args.queries} queries each")
        print("| r / d_max | samples | noise: x vs true match | signal: match vs 1-ring | "
              "noise / signal |")
        print("|---|---|---|---|---|")
        for k, (lo, hi) in enumerate(BANDS):
            if not noise[k]:
                continue
            n, s = np.median(noise[k]), np.median(signal[k])
            print(f"| {lo:g}–{min(hi, 1):g} | {len(noise[k])} | {n:.4f} | {s:.4f} | {n / s:.1f} |")


if __name__ == "__main__":
    main()
