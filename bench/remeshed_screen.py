#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Screening of GICS variants on the remeshed-TOSCA protocol of issue 19 (bench/remeshed_study.py),
fast enough to try many: every variant is computed from one dense length table per shape.

Per shape, the heat-geodesic isocontour length of every vertex's field at K = 1200 radii
r_k = k·h (h = 1.05·max d_max of the class / K, about a twelfth of a mean edge: a class's shapes
share the grid) is computed once (the Tevs descriptor with a fixed radius) and cached, with each
vertex's d_max, its angle sum θ and the mesh's mean edge length. A variant's signature of a
vertex is then read off that table by linear interpolation (exact below the first grid point,
where the length of a vertex's first-ring polygon is linear in r) instead of being measured: the
distance compares two vertices' lengths at the same radius exactly, where D_GICS interpolates
between the other signature's samples. The screen's baseline therefore differs a little from the
library's; variants are ranked here, and the chosen ones are measured by remeshed_study.py.

The pairs and ground truth are remeshed_study.py's; the measure is CMC@10, plain and symmetric,
over `--queries` (default 100) evenly strided queries per pair.

    PYTHONPATH=build/python /usr/bin/python3 bench/remeshed_screen.py [--queries 100]
        [--variants base-x4 base-floor2-x4 cone-x4 ...] [--cache DIR] [--json OUT.json]
"""

import argparse
import json
import os
import pathlib
import sys
import tempfile
import time

import numpy as np

import gics

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import remeshed_study  # noqa: E402  (the protocol's pairs and classes)

K = 1200


def angle_sums(mesh):
    """The sum of the corner angles at each vertex (2π at a flat interior vertex)."""
    V, F = np.asarray(mesh.V), np.asarray(mesh.F)
    theta = np.zeros(len(V))
    for k in range(3):
        a, b, c = V[F[:, k]], V[F[:, (k + 1) % 3]], V[F[:, (k + 2) % 3]]
        u, v = b - a, c - a
        cos = np.einsum("ij,ij->i", u, v) / (np.linalg.norm(u, axis=1) * np.linalg.norm(v, axis=1))
        np.add.at(theta, F[:, k], np.arccos(np.clip(cos, -1.0, 1.0)))
    return theta


def dense_tables(folder, names, cache):
    """{shape: dict(L=#V×K lengths, h=grid step, dmax, theta, edge)} from the cache or computed."""
    cache.mkdir(parents=True, exist_ok=True)
    shapes_dir = folder / "vtx_5k"
    meshes = {n: gics.read_mesh(shapes_dir / f"{n}.off") for n in names}
    dmax = {}
    for n in names:
        path = cache / f"{n}.dmax.npy"
        if not path.exists():
            rows = gics.GICS(samples=1).compute(gics.GeodesicSolver(meshes[n], method="heat"))
            np.save(path, rows[:, -1].astype(np.float64))
        dmax[n] = np.load(path)
    reach = {}
    for n in names:
        c = remeshed_study.class_of(n)
        reach[c] = max(reach.get(c, 0.0), float(dmax[n].max()))
    tables = {}
    for n in names:
        R = 1.05 * reach[remeshed_study.class_of(n)]
        path = cache / f"{n}.L{K}.npy"
        if not path.exists():
            t0 = time.perf_counter()
            rows = gics.Tevs(radii=K, radius=R).compute(
                gics.GeodesicSolver(meshes[n], method="heat"))
            np.save(path, rows.astype(np.float32))
            print(f"  {n}: {time.perf_counter() - t0:.1f} s", file=sys.stderr, flush=True)
        tables[n] = {"L": np.load(path), "h": R / K, "dmax": dmax[n],
                     "theta": angle_sums(meshes[n]), "edge": meshes[n].mean_edge_length,
                     "area": meshes[n].total_area}
    return meshes, tables


class Dense:
    """A shape's dense table with the cumulative area A(r) = ∫ l precomputed."""

    def __init__(self, t):
        self.h = t["h"]
        zero = np.zeros((t["L"].shape[0], 1), np.float32)
        self.L = np.hstack([zero, t["L"]])  # column k is r = k·h
        self.A = np.hstack([zero, np.cumsum(0.5 * (self.L[:, 1:] + self.L[:, :-1]), axis=1,
                                            dtype=np.float64).astype(np.float32) * self.h])
        self.dmax, self.theta, self.edge = t["dmax"], t["theta"], t["edge"]


def make_variant(spec):
    """A variant from its name: '<kind>[-coneC][-blendB][-smoothE][-floorF|-dropF][-w][-norm]-xP'.
    kind: base (the paper's lengths l(r)) or area (A(r) = ∫ l); coneC: θ·r (θ the source's angle
    sum) instead of l(r) below C mean edges ē (C = 1 when omitted); smoothE: l averaged over
    [r − E·ē, r + E·ē]; floorF: r_i = F·ē + (i/n)^P·(d_max − F·ē) instead of (i/n)^P·d_max;
    dropF: the samples below F·ē are not compared; w: terms weighted by i/n; norm: lengths over
    d_max compared at equal fractions of d_max (scale invariant)."""
    parts = spec.split("-")
    v = {"name": spec, "kind": parts[0], "floor": 0.0, "weighted": False, "drop": False,
         "norm": False, "smooth": 0.0, "cone": 0.0, "blend": 0.0, "p": float(parts[-1][1:] or 1)}
    if v["kind"] == "cone":  # the first screen's name for base-cone1
        v["kind"], v["cone"] = "base", 1.0
    if v["kind"] not in ("base", "area") or not parts[-1].startswith("x"):
        raise SystemExit(f"unknown variant {spec}")
    for p in parts[1:-1]:
        if p.startswith("floor"):
            v["floor"] = float(p[5:])
        elif p.startswith("drop"):
            v["floor"], v["drop"] = float(p[4:]), True
        elif p.startswith("cone"):
            v["cone"] = float(p[4:] or 1)
        elif p.startswith("blend"):
            v["blend"] = float(p[5:])
        elif p.startswith("smooth"):
            v["smooth"] = float(p[6:])
        elif p in ("w", "norm"):
            v["weighted" if p == "w" else "norm"] = True
        else:
            raise SystemExit(f"unknown variant part {p!r} in {spec}")
    return v


N = 100


def radii_of(v, dense, rows):
    """len(rows) × N radii and a mask of the samples kept."""
    u = (np.arange(1, N + 1) / N) ** v["p"]
    dmax = dense.dmax[rows][:, None]
    floor = v["floor"] * dense.edge
    if v["drop"] or floor == 0.0:
        r = u[None, :] * dmax
        return r, r >= floor
    f = np.minimum(floor, 0.5 * dmax)
    return f + u[None, :] * (dmax - f), np.ones((len(rows), N), bool)


def lookup(table, h, row, radii):
    """Linear interpolation in a dense table: every row at the common 1-D `radii` (row None), or
    one row at radii of any shape."""
    x = np.clip(radii / h, 0.0, table.shape[1] - 1.000001)
    k = x.astype(np.int64)
    t = (x - k).astype(np.float32)
    if row is None:
        return (1 - t) * table[:, k] + t * table[:, k + 1]
    r = table[row]
    return (1 - t) * r[k] + t * r[k + 1]


def evaluate(v, dense, row, radii):
    """The variant's values (see make_variant) of every row (row None) or of one row."""
    if v["kind"] == "area":
        return lookup(dense.A, dense.h, row, radii)
    if v["smooth"] > 0:
        w = v["smooth"] * dense.edge
        lo, hi = np.maximum(radii - w, 0.0), radii + w
        values = (lookup(dense.A, dense.h, row, hi) - lookup(dense.A, dense.h, row, lo)) / (hi - lo)
    else:
        values = lookup(dense.L, dense.h, row, radii)
    if v["cone"] > 0:
        theta = dense.theta[:, None] if row is None else dense.theta[row]
        model = theta * radii
        if v["blend"] > 0:  # θ·r · (l / θ·r)^β: the polygon's deviation shrunk, not removed
            safe = np.where(model > 0, model, 1.0)
            model = model * np.power(np.maximum(values, 1e-30) / safe, v["blend"])
        values = np.where(radii < v["cone"] * dense.edge, model, values)
    return values


def terms(a, b):
    """|a − b| / |a + b|, 0/0 terms 0."""
    s = np.abs(a + b)
    return np.abs(a - b) / np.where(s > 0, s, np.float32(1))


class Prepared:
    """A shape's signatures under one variant."""

    def __init__(self, v, dense):
        self.r, self.mask = radii_of(v, dense, np.arange(len(dense.dmax)))
        self.values = np.stack([evaluate(v, dense, i, self.r[i])
                                for i in range(len(self.r))]).astype(np.float32)
        if v["norm"]:
            self.values /= dense.dmax[:, None].astype(np.float32)


def pair_ranks(v, da, db, queries, truth, mirror, pa, pb):
    """Plain and symmetric ranks of the queries of A among all vertices of B."""
    weights = ((np.arange(1, N + 1) / N) if v["weighted"] else np.ones(N)).astype(np.float32)
    ranks, sym = [], []
    for q, x in enumerate(queries):
        if v["norm"]:  # equal fractions of d_max: the samples themselves
            keep = pa.mask[x][None, :] & pb.mask
            d = (terms(pa.values[x][None, :], pb.values) * keep) @ weights
        else:
            rx, mx, vx = pa.r[x], pa.mask[x], pa.values[x]
            limit = np.minimum(da.dmax[x], db.dmax)
            # D_g(x, y): x's samples against every y's values at x's radii.
            vy = evaluate(v, db, None, rx)
            keep = (rx[None, :] <= limit[:, None]) & mx[None, :]
            d1 = (terms(vx[None, :], vy) * keep) @ weights
            # D_g(y, x): y's samples against x's values at y's radii.
            vxy = evaluate(v, da, x, pb.r)
            keep = (pb.r <= limit[:, None]) & pb.mask
            d2 = (terms(pb.values, vxy) * keep) @ weights
            d = 0.5 * (d1 + d2)
        t_, m_ = truth[q], mirror[q]
        ranks.append(int(np.sum(d <= d[t_])))  # 1 + the others at most as far
        best = min(d[t_], d[m_])
        sym.append(1 + int(np.sum(d <= best)) - int(d[t_] <= best) - int(m_ != t_ and d[m_] <= best))
    return np.array(ranks), np.array(sym)


def main():
    data = pathlib.Path(os.environ.get("GICS_DATA", remeshed_study.REPO.parent / "shared" / "data"))
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--variants", nargs="+", default=["base-x4", "base-x2", "base-x"],
                        help=make_variant.__doc__.split(": ", 1)[1])
    parser.add_argument("--queries", type=int, default=100)
    parser.add_argument("--classes", nargs="+", default=remeshed_study.CLASSES)
    parser.add_argument("--data", default=str(data / "tosca_5k_bcicp"))
    parser.add_argument("--cache", default=str(pathlib.Path(tempfile.gettempdir()) /
                                                    "gics-remeshed-screen"))
    parser.add_argument("--json")
    args = parser.parse_args()
    folder = pathlib.Path(args.data)
    pairs = remeshed_study.training_pairs(folder, set(args.classes))
    names = sorted({s for p in pairs for s in p})
    meshes, tables = dense_tables(folder, names, pathlib.Path(args.cache))
    dense = {n: Dense(t) for n, t in tables.items()}
    corres_dir = folder / "vtx_5k" / "corres"
    correspondences = {}
    for a, b in pairs:
        c = gics.read_vts_correspondence(
            corres_dir / f"{a}.vts", meshes[a].n_vertices, corres_dir / f"{b}.vts",
            meshes[b].n_vertices, corres_dir / f"{b}.sym.vts").subsample(args.queries)
        correspondences[(a, b)] = (np.asarray(c.reference), np.asarray(c.target),
                                   np.asarray(c.symmetric))
    results = {}
    for spec in args.variants:
        v = make_variant(spec)
        t0 = time.perf_counter()
        prepared = {n: Prepared(v, dense[n]) for n in names}
        per_class, all_ranks, all_sym = {}, [], []
        for a, b in pairs:
            q, t, s = correspondences[(a, b)]
            ranks, sym = pair_ranks(v, dense[a], dense[b], q, t, s, prepared[a], prepared[b])
            per_class.setdefault(remeshed_study.class_of(a), []).append(np.mean(ranks <= 10))
            all_ranks.append(ranks)
            all_sym.append(sym)
        ranks, sym = np.concatenate(all_ranks), np.concatenate(all_sym)
        results[spec] = {"cmc10": float(np.mean(ranks <= 10)),
                         "cmc10_sym": float(np.mean(sym <= 10)),
                         "cmc1": float(np.mean(ranks <= 1)),
                         "classes": {c: float(np.mean(x)) for c, x in per_class.items()}}
        r = results[spec]
        print(f"{spec:24s} CMC@10 {r['cmc10']:.3f}  sym {r['cmc10_sym']:.3f}  CMC@1 {r['cmc1']:.3f}"
              f"  | " + " ".join(f"{c} {x:.3f}" for c, x in r["classes"].items()) +
              f"  ({time.perf_counter() - t0:.0f} s)", flush=True)
    if args.json:
        pathlib.Path(args.json).write_text(json.dumps(
            {"queries": args.queries, "pairs": len(pairs), "K": K, "results": results}, indent=1))


if __name__ == "__main__":
    main()
