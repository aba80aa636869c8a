#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Two shapes, one vertex: its GICS on the first shape, the D_GICS heatmap over the second, and
the best match's signature beside it.

    PYTHONPATH=build/python /usr/bin/python3 examples/two_shapes.py [A B] [--vertex V] [--out DIR]

Defaults: the bundled spot.obj (a cow) and elephant.off. Prints the best match and writes
DIR/two_shapes.png (the two signatures) and DIR/two_shapes_heatmap.npy (D_GICS per vertex of B).
"""

import argparse
import os
import pathlib

import numpy as np

import gics

MESHES = pathlib.Path(__file__).resolve().parents[1] / "resources" / "meshes"


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("a", nargs="?", default=MESHES / "spot.obj", help="first mesh")
    parser.add_argument("b", nargs="?", default=MESHES / "elephant.off", help="second mesh")
    parser.add_argument("--vertex", type=int, default=0, help="vertex of the first mesh")
    parser.add_argument("--samples", type=int, default=100, help="signature samples n")
    parser.add_argument("--method", default="heat", help="geodesics: heat, exact, fmm, dijkstra")
    parser.add_argument("--normalized", action="store_true",
                        help="radii and lengths over d_max: compare shapes of different sizes")
    parser.add_argument("--out", type=pathlib.Path, default=pathlib.Path("."), help="output folder")
    args = parser.parse_args()

    a, b = gics.read_mesh(args.a), gics.read_mesh(args.b)
    print(a, b, sep="\n")
    options = dict(samples=args.samples, method=args.method, normalized=args.normalized)
    source = gics.signature(a, args.vertex, **options)
    # The signatures of every vertex of B, then D_GICS from the source's to each.
    targets = gics.descriptors(b, **options)
    heat = gics.distance_map(source, targets)
    best = int(np.argmin(heat))
    name_a, name_b = pathlib.Path(a.name).stem, pathlib.Path(b.name).stem
    print(f"vertex {args.vertex} of {name_a}: best match vertex {best} of {name_b} "
          f"(D_GICS {heat[best]:.3f}; median over {name_b} {np.median(heat):.3f})")

    import matplotlib
    if not os.environ.get("DISPLAY"):
        matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    args.out.mkdir(parents=True, exist_ok=True)
    figure, ax = plt.subplots(figsize=(6, 4))
    gics.plot_signature(source, ax=ax, label=f"{name_a} v{args.vertex}")
    gics.plot_signature(targets.signature(best), ax=ax, label=f"{name_b} v{best}",
                        linestyle="--")
    ax.set_title(f"GICS of the source and its best match (D_GICS {heat[best]:.2f})")
    figure.tight_layout()
    figure.savefig(args.out / "two_shapes.png", dpi=120)
    plt.close(figure)
    np.save(args.out / "two_shapes_heatmap.npy", heat)
    print(f"wrote {args.out / 'two_shapes.png'} and {args.out / 'two_shapes_heatmap.npy'}")


if __name__ == "__main__":
    main()
