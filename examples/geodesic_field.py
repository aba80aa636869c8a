#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""A geodesic distance field from one vertex, its isocontours, and a rendered picture of both.

    PYTHONPATH=build/python /usr/bin/python3 examples/geodesic_field.py [MESH] [--vertex V] [--out DIR]

Default: the bundled spot.obj. Prints the isocontours at a few radii (components and length) and
writes DIR/geodesic_field.png (gics.render: the field and its isolines, headless) and
DIR/geodesic_field.npy (the distances).
"""

import argparse
import os
import pathlib

import numpy as np

import gics

MESHES = pathlib.Path(__file__).resolve().parents[1] / "resources" / "meshes"


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("mesh", nargs="?", default=MESHES / "spot.obj", help="mesh file")
    parser.add_argument("--vertex", type=int, default=0, help="source vertex")
    parser.add_argument("--method", default="exact", help="geodesics: exact, heat, fmm, dijkstra")
    parser.add_argument("--size", type=int, nargs=2, default=(800, 600), metavar=("W", "H"))
    parser.add_argument("--out", type=pathlib.Path, default=pathlib.Path("."), help="output folder")
    args = parser.parse_args()

    mesh = gics.read_mesh(args.mesh)
    solver = gics.GeodesicSolver(mesh, method=args.method)
    distance = solver.distance(args.vertex)
    dmax = float(np.max(distance))
    print(f"{mesh}: {args.method} distances from vertex {args.vertex}, d_max {dmax:.4f}")
    for fraction in (0.1, 0.25, 0.5, 0.75, 0.9):
        curves = gics.isocontours(mesh, distance, fraction * dmax, closed=True)
        # A closed loop does not repeat its first point: close it before summing segments.
        length = sum(np.sum(np.linalg.norm(np.diff(np.vstack([c, c[:1]]) if closed else c, axis=0),
                                           axis=1)) for c, closed in curves)
        print(f"  r = {fraction:4.2f} d_max: {len(curves)} component(s), length {length:.4f}")

    args.out.mkdir(parents=True, exist_ok=True)
    np.save(args.out / "geodesic_field.npy", distance)
    try:
        image = gics.render(mesh, gics.vertex(args.vertex), method=args.method,
                            size=tuple(args.size))
    except gics.Error as error:  # no headless GL (EGL) on this machine
        print(f"no picture: {error}")
        return
    import matplotlib
    if not os.environ.get("DISPLAY"):
        matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    plt.imsave(args.out / "geodesic_field.png", image)
    print(f"wrote {args.out / 'geodesic_field.png'} ({image.shape[1]} x {image.shape[0]}) and "
          f"{args.out / 'geodesic_field.npy'}")


if __name__ == "__main__":
    main()
