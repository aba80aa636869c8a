# SPDX-License-Identifier: MIT
"""The command line: `python3 -m gics.dataset descriptors|eval ...` (gics-dataset once
installed). Exit status: 0 done, 1 some shape failed (named in OUT/summary.json and on
stderr), 2 bad arguments or input, 130 interrupted (a rerun resumes)."""

import argparse
import sys

import gics

from ._common import METHODS
from ._collection import evaluate_collection
from ._descriptors import descriptors
from ._evaluation import MAX_NEGATIVES, evaluate


def _cluster_options(p):
    p.add_argument(
        "--scheduler", metavar="ADDRESS", help="a running Dask scheduler (tcp://host:8786)"
    )
    p.add_argument(
        "--workers",
        type=int,
        default=None,
        help="worker processes of the embedded cluster (default: one per core); given, the "
        "cluster starts whatever the work",
    )
    p.add_argument(
        "--cluster",
        choices=("auto", "yes", "no"),
        default="auto",
        help="auto: start the embedded cluster only for at least 60 s of estimated work a core, "
        "else compute in this process on every core (as fast as the gics command); yes, no: "
        "decide (default auto; --workers or --scheduler mean yes)",
    )
    p.add_argument("-q", "--quiet", action="store_true", help="no progress bar")


def _parser():
    parser = argparse.ArgumentParser(
        prog="python3 -m gics.dataset",
        description="GICS Studio on whole datasets, on a Dask cluster (dask.distributed).",
    )
    commands = parser.add_subparsers(dest="command", required=True)
    d = commands.add_parser(
        "descriptors",
        help="all-vertex descriptors of each mesh, in vertex blocks on the workers",
        description=(
            "All-vertex descriptors of each MESH into OUT/<stem>.npy and OUT/<stem>.json, the "
            "files `gics descriptors MESH -o OUT/<stem>.npy` writes. Blocks of --block vertices "
            "run as Dask tasks and are kept in OUT/.blocks/, so a rerun computes only the "
            "missing ones. OUT/summary.json names the shapes that failed (exit status 1)."
        ),
    )
    d.add_argument("meshes", nargs="+", metavar="MESH", help="mesh files (.off, .obj, .ply, .stl)")
    d.add_argument("-o", "--out", required=True, metavar="DIR", help="output folder")
    d.add_argument("-n", "--samples", type=int, default=100, help="number of radii n (100)")
    d.add_argument("--ls", type=float, default=2.0, help="sampling domain [0, l_s] (2)")
    d.add_argument("--sampling", default="x4", help="radius sampling x, x2, x4 or pow:P (x4)")
    d.add_argument("--normalized", action="store_true", help="divide radii and lengths by d_max")
    d.add_argument("-m", "--method", default="heat", choices=METHODS, help="geodesics (heat)")
    d.add_argument(
        "--block",
        type=int,
        default=None,
        help="vertices per task (default: about 1 s of work a task, by the method's cost "
        "measured on the first shape)",
    )
    _cluster_options(d)

    e = commands.add_parser(
        "eval",
        help="the CMC, ROC and Princeton protocols of `gics eval`, spread over the workers",
        description=(
            "`gics eval` on a Dask cluster: the same OUT/summary.json and CSV curves per "
            "descriptor, per shape and pooled (the same numbers). Descriptor rows run as "
            "blocks of --block vertices (WKS and HKS: one block a shape), then the queries of "
            "each shape as blocks of --query-block, all kept in OUT/.blocks/ so that a rerun "
            "computes only the missing ones. A shape that fails is named in the summary's "
            "\"failed\" and left out of the curves (exit status 1)."
        ),
    )
    e.add_argument("--reference", help="reference shape M0 (queries live on it)")
    e.add_argument("--shapes", nargs="+", help="target shapes M1...")
    e.add_argument(
        "--collection",
        metavar="DIR",
        help="instead of --reference/--shapes: every class of DIR (meshes named <class><number>) "
        "against its reference (its lowest number), one output folder a class, one pooled over "
        "all, OUT/tables.md and OUT/plots/collection.png",
    )
    e.add_argument(
        "--pairs",
        metavar="FILE",
        help="with --collection: the pairs to match, lines 'A B' (B against reference A), e.g. "
        "test_pairs.txt; one unit a reference",
    )
    e.add_argument(
        "--classes", nargs="+", metavar="NAME", help="with --collection: only these classes"
    )
    e.add_argument(
        "--gt",
        default="identity",
        choices=("identity", "vts"),
        help="ground truth: identity (vertex i <-> i) or vts (line k of <M0>.vts <-> line k of "
        "<Mi>.vts) (identity)",
    )
    e.add_argument("--gt-dir", help="folder of the .vts files (default: corres/ beside each mesh)")
    e.add_argument(
        "--symmetric", action="store_true", help="also the symmetric variants, from <Mi>.sym.vts"
    )
    e.add_argument(
        "-d",
        "--descriptor",
        action="append",
        required=True,
        dest="descriptors",
        help="descriptor, repeatable: gics:x4, gics:x2, gics:x, gics:xP, tevs, wks, hks, hog",
    )
    e.add_argument("-m", "--method", default="heat", choices=METHODS, help="geodesics (heat)")
    e.add_argument(
        "--queries", type=int, default=0, help="query points per shape, evenly strided (0: all)"
    )
    e.add_argument(
        "--negatives",
        type=int,
        default=100,
        help=f"ROC negatives sampled per query, 1 to {MAX_NEGATIVES} (100)",
    )
    e.add_argument("--seed", type=int, default=1, help="seed of the negative sampling (1)")
    e.add_argument("-o", "--out", default="eval", help="output folder (eval)")
    e.add_argument(
        "--block",
        type=int,
        default=None,
        help="vertices per descriptor task (default: about 1 s of work a task, measured)",
    )
    e.add_argument(
        "--query-block",
        type=int,
        default=None,
        help="queries per protocol task (default: about 1 s of work a task)",
    )
    _cluster_options(e)
    return parser


def _descriptors(args):
    summary = descriptors(
        args.meshes,
        args.out,
        samples=args.samples,
        ls=args.ls,
        sampling=args.sampling,
        normalized=args.normalized,
        method=args.method,
        block=args.block,
        scheduler=args.scheduler,
        workers=args.workers,
        cluster=args.cluster,
        progress=not args.quiet,
    )
    c, s = summary["counts"], summary["seconds"]
    print(
        f"descriptors: {c['done']} shapes done, {c['failed']} failed; "
        f"{c['computed']} blocks computed, {c['skipped']} skipped, of {c['blocks']}; "
        f"{s['wall']:.2f} s"
    )
    return c["failed"]


def _eval_options(args):
    """The options `eval` of two shapes and of a whole collection share."""
    return dict(
        descriptors=args.descriptors,
        gt=args.gt,
        gt_dir=args.gt_dir,
        symmetric=args.symmetric,
        method=args.method,
        queries=args.queries,
        negatives=args.negatives,
        seed=args.seed,
        block=args.block,
        query_block=args.query_block,
        scheduler=args.scheduler,
        workers=args.workers,
        cluster=args.cluster,
        progress=not args.quiet,
    )


def _collection(args):
    result = evaluate_collection(args.collection, args.out, pairs=args.pairs, classes=args.classes,
                                 **_eval_options(args))
    print(result["tables"].read_text())
    print(f"eval: {len(result['classes'])} classes; tables in {result['tables']}"
          + (f", plot {result['plot']}" if result["plot"] else ""))
    return len(result["failed"])


def _eval(args):
    if args.collection:
        if args.reference or args.shapes:
            raise ValueError("--collection replaces --reference and --shapes")
        return _collection(args)
    if args.pairs or args.classes:
        raise ValueError("--pairs and --classes go with --collection")
    if not args.reference or not args.shapes:
        raise ValueError("eval needs --reference and --shapes, or --collection DIR")
    summary = evaluate(args.reference, args.shapes, args.out, **_eval_options(args))
    c = summary["dataset"]["counts"]
    print(
        f"eval: {c['done']} shapes done, {c['failed']} failed; {c['computed']} blocks "
        f"computed, {c['skipped']} skipped, of {c['blocks']}; {summary['time_s']:.2f} s; "
        f"results in {args.out}"
    )
    for d in summary["descriptors"]:
        pooled = d["pooled"]
        if pooled:
            p = pooled["plain"]
            print(
                f"  {d['name']}: CMC@1 {p['cmc_at_1']:.4f}  CMC@10 {p['cmc_at_10']:.4f}  "
                f"EER {p['eer']:.4f}  Princeton C(0.25) {p['princeton_c0.25']:.4f}"
            )
    return c["failed"]


def main(argv=None):
    """Runs `python3 -m gics.dataset descriptors|eval ...` (or gics-dataset) on `argv`.

    argv: the arguments after the program name, as a list of strings (default: sys.argv[1:]);
    `main(["descriptors", "--help"])` lists the options. Returns the exit status: 0 when every
    shape completed, 1 when one failed (named on stderr and in OUT/summary.json), 2 on a usage
    error, 130 when interrupted.
    """
    args = _parser().parse_args(argv)
    if args.workers is not None and args.workers < 1:
        print("gics.dataset: --workers must be at least 1", file=sys.stderr)
        return 2
    try:
        failed = (_descriptors if args.command == "descriptors" else _eval)(args)
    except KeyboardInterrupt:
        print(
            "gics.dataset: interrupted; a rerun resumes from the finished blocks", file=sys.stderr
        )
        return 130
    except (ValueError, gics.Error, OSError) as e:
        print(f"gics.dataset: {e}", file=sys.stderr)
        return 2
    return 1 if failed else 0
