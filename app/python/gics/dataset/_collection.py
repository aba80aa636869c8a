# SPDX-License-Identifier: MIT
"""`eval --collection DIR`: every class of a folder of shapes against its reference, in one
command: one `gics eval` output folder a class (OUT/<class>/, its summary.json pooled over the
class's targets), one pooled over every class (OUT/pooled/), the tables in OUT/tables.md (the
columns of docs/RESULTS.md) and a plot of the pooled curves (OUT/plots/)."""

import json
import pathlib
import re
import sys
import time

import gics

from ._common import FIELD_SECONDS_PER_VERTEX, runner, wants_cluster, write_json_atomically
from ._common import cores as _cores
from ._common import worker_count
from ._evaluation import (
    QUERY_SECONDS_PER_TARGET_VERTEX,
    WHOLE_SHAPE,
    WHOLE_SHAPE_SECONDS_PER_VERTEX,
    evaluate,
)

MESH_SUFFIXES = (".off", ".obj", ".ply", ".stl")
_CLASS = re.compile(r"^(.*?)(\d+)$")

COLUMNS = [  # (header, variant key) as the tables of docs/RESULTS.md
    ("CMC@1", "cmc_at_1"),
    ("CMC@10", "cmc_at_10"),
    ("CMC@100", "cmc_at_100"),
    ("EER", "eer"),
    ("TPR@FPR1%", "tpr_at_fpr_0.01"),
    ("TPR@FPR0.1%", "tpr_at_fpr_0.001"),
    ("C(0)", "princeton_c0"),
    ("C(0.05)", "princeton_c0.05"),
    ("C(0.1)", "princeton_c0.1"),
    ("C(0.25)", "princeton_c0.25"),
    ("mean err", "princeton_mean_error"),
]


def class_units(folder, pairs=None, classes=None):
    """[(class, reference path, [target paths])]: the meshes of `folder` named <class><number>,
    each class's lowest number its reference and the others its targets, in number order; or,
    with a `pairs` file (lines "A B": B matched against reference A), one unit a reference, its
    targets in the file's order. `classes` keeps only those classes."""
    folder = pathlib.Path(folder)
    meshes = {p.stem: p for p in sorted(folder.iterdir()) if p.suffix.lower() in MESH_SUFFIXES}
    if not meshes:
        raise gics.IoError(f"{folder}: no meshes ({', '.join(MESH_SUFFIXES)})")

    def class_of(stem):
        m = _CLASS.match(stem)
        return (m.group(1), int(m.group(2))) if m else (stem, 0)

    units = {}
    if pairs:
        for number, line in enumerate(pathlib.Path(pairs).read_text().splitlines(), 1):
            words = line.split()
            if not words or words[0].startswith("#"):
                continue
            if len(words) != 2:
                raise ValueError(f"{pairs}:{number}: expected two shape names, got '{line}'")
            for w in words:
                if w not in meshes:
                    raise gics.IoError(f"{pairs}:{number}: no mesh '{w}' in {folder}")
            a, b = words
            units.setdefault(a, (class_of(a)[0], meshes[a], []))[2].append(meshes[b])
        result = list(units.values())
    else:
        by_class = {}
        for stem in meshes:
            name, number = class_of(stem)
            by_class.setdefault(name, []).append((number, meshes[stem]))
        result = []
        for name in sorted(by_class):
            members = [p for _, p in sorted(by_class[name])]
            if len(members) > 1:
                result.append((name, members[0], members[1:]))
    if classes:
        unknown = set(classes) - {u[0] for u in result}
        if unknown:
            raise ValueError(f"no class {', '.join(sorted(unknown))} in {folder}")
        result = [u for u in result if u[0] in classes]
    if not result:
        raise ValueError(f"{folder}: no class with a reference and a target")
    return result


def _unit_name(units, unit):
    name, reference, _ = unit
    alone = sum(1 for u in units if u[0] == name) == 1
    return name if alone else f"{name}-{reference.stem}"


def _estimate(units, descriptors, method, queries):
    """Seconds of work (one core) by the priors: what decides whether a cluster is worth it."""
    work = 0.0
    for _, reference, targets in units:
        for path in [reference, *targets]:
            n = _vertex_count(path)
            for d in descriptors:
                work += n * (WHOLE_SHAPE_SECONDS_PER_VERTEX if d in WHOLE_SHAPE
                             else FIELD_SECONDS_PER_VERTEX[method] * n)
            if path != reference:
                q = queries or n
                for d in descriptors:
                    kind = "gics" if d.startswith("gics") else "other"
                    work += q * n * (FIELD_SECONDS_PER_VERTEX[method]
                                     + QUERY_SECONDS_PER_TARGET_VERTEX[kind])
    return work


def _vertex_count(path):
    """The vertex count from an OFF header without reading the mesh; else the mesh's."""
    try:
        with open(path) as f:
            words = []
            for line in f:
                line = line.split("#")[0].split()
                words += line
                if len(words) >= 2 and words[0].upper().endswith("OFF"):
                    return int(words[1])
                if len(words) >= 4:
                    break
    except (OSError, ValueError, UnicodeDecodeError):
        pass
    return gics.read_mesh(path).n_vertices


def _table(summary):
    lines = [
        "| descriptor | variant | " + " | ".join(h for h, _ in COLUMNS) + " | time (s) |",
        "|---|---|" + "---|" * (len(COLUMNS) + 1),
    ]
    for d in summary["descriptors"]:
        pooled = d.get("pooled") or {}
        for variant, label in (("plain", "plain"), ("symmetric", "sym")):
            v = pooled.get(variant)
            if not v:
                continue
            t = f"{d['time_s']['total']:.0f}" if variant == "plain" else ""
            cells = " | ".join(f"{v[k]:.3f}" for _, k in COLUMNS)
            lines.append(f"| {d['name']} | {label} | {cells} | {t} |")
    return "\n".join(lines)


def _plot(out, summaries):
    """OUT/plots/{cmc,roc,princeton}.png: the pooled curves of every descriptor (solid plain,
    dashed symmetric) a column a protocol, and CMC@k per class a row. None without
    matplotlib."""
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return None
    import csv

    axes_of = {"cmc": ("k", "cmc"), "roc": ("fpr", "tpr"), "princeton": ("radius", "fraction")}

    def curve(folder, path, protocol):
        with open(folder / path, newline="") as f:
            rows = list(csv.reader(f))
        x, y = (rows[0].index(name) for name in axes_of[protocol])
        points = [(float(r[x]), float(r[y])) for r in rows[1:]]
        if protocol == "roc":  # on a log axis
            points = [p for p in points if p[0] > 0]
        return [p[0] for p in points], [p[1] for p in points]

    plots = out / "plots"
    plots.mkdir(exist_ok=True)
    names = list(summaries)
    fig, axes = plt.subplots(len(names), 3, figsize=(13, 3.2 * len(names)), squeeze=False)
    for row, name in enumerate(names):
        folder, summary = summaries[name]
        for col, protocol in enumerate(("cmc", "roc", "princeton")):
            ax = axes[row][col]
            for i, d in enumerate(summary["descriptors"]):
                for variant, style in (("plain", "-"), ("symmetric", "--")):
                    v = (d.get("pooled") or {}).get(variant)
                    if not v:
                        continue
                    x, y = curve(folder, v["files"][protocol], protocol)
                    ax.plot(x, y, style, color=f"C{i}",
                            label=d["name"] + (" sym" if variant == "symmetric" else ""))
            if protocol == "roc":
                ax.set_xscale("log")
            ax.set_xlabel({"cmc": "k (nearest neighbours)", "roc": "false positive rate",
                           "princeton": "geodesic error / sqrt(area)"}[protocol], fontsize=8)
            ax.set_title(f"{name}: {protocol.upper() if protocol != 'princeton' else 'Princeton'}")
            ax.grid(alpha=0.3)
        axes[row][0].legend(fontsize=7)
    fig.tight_layout()
    path = plots / "collection.png"
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def evaluate_collection(
    folder,
    out="eval",
    *,
    descriptors,
    pairs=None,
    classes=None,
    gt="vts",
    gt_dir=None,
    symmetric=False,
    method="heat",
    queries=0,
    negatives=100,
    seed=1,
    block=None,
    query_block=None,
    scheduler=None,
    workers=None,
    client=None,
    cluster="auto",
    progress=True,
):
    """`gics eval` of every class of `folder` (see class_units) against its reference, each
    into OUT/<class>/ (the files of `gics eval`, pooled over the class), then pooled over all
    classes into OUT/pooled/; OUT/tables.md holds the tables, OUT/plots/collection.png the
    curves. One cluster (or this process) serves every class; the blocks resume as in
    `evaluate`. Returns {"classes": {name: summary}, "pooled": summary, "tables": path}."""
    start = time.perf_counter()
    out = pathlib.Path(out)
    units = class_units(folder, pairs, classes)
    made = [gics.make_descriptor(name).name for name in descriptors]
    work = _estimate(units, made, method, queries)
    summaries, pooled_results, failed = {}, {}, []
    common = dict(descriptors=descriptors, gt=gt, gt_dir=gt_dir, symmetric=symmetric,
                  method=method, queries=queries, negatives=negatives, seed=seed, block=block,
                  query_block=query_block, progress=progress)
    if not wants_cluster(work, client, scheduler, workers, cluster):
        cluster, scheduler, workers = "no", None, None
    what = (f" ({len(units)} class{'es' if len(units) > 1 else ''}, {len(made)} "
            f"descriptor{'s' if len(made) > 1 else ''}, by the priors)")
    # The whole run's estimate: this class's, plus the priors of the classes after it scaled by
    # how the priors compared with the time the finished classes took.
    priors = [_estimate([u], made, method, queries) for u in units]
    spent = {"prior": 0.0, "seconds": 0.0}

    def after_this(i):
        def text(eta):
            if i + 1 == len(units) or eta != eta:
                return ""
            scale = spent["seconds"] / spent["prior"] if spent["prior"] else 1.0 / on.speed
            return f"; all classes ~{eta + scale * sum(priors[i + 1:]):.0f}s"
        return text

    with runner(work, client=client, scheduler=scheduler, workers=workers, cluster=cluster,
                what=what) as on:
        # The priors are seconds of one core.
        on.speed = _cores() if on.local else max(1, worker_count(on.client))
        for i, unit in enumerate(units):
            class_start = time.perf_counter()
            name, reference, targets = unit
            unit_name = _unit_name(units, unit)
            print(f"gics.dataset: class {i + 1}/{len(units)} {unit_name}: {reference.name} "
                  f"against {len(targets)} shape{'s' if len(targets) > 1 else ''}",
                  file=sys.stderr, flush=True)
            records = []
            try:
                summary = evaluate(reference, targets, out / unit_name, client=on.client,
                                   cluster="no" if on.local else "yes", announce=False,
                                   keep_results=records, bar_prefix=f"class {i + 1}/"
                                   f"{len(units)} ", bar_after=after_this(i), **common)
            except (gics.Error, OSError) as e:  # its reference: the other classes go on
                failed.append({"mesh": str(reference), "error": str(e)})
                print(f"gics.dataset: FAILED class {unit_name}: {e}", file=sys.stderr)
                continue
            summaries[unit_name] = (out / unit_name, summary)
            if summary["dataset"]["counts"]["computed"]:
                spent["prior"] += priors[i]
                spent["seconds"] += time.perf_counter() - class_start
            failed += summary["failed"]
            for r in records:
                p = pooled_results.setdefault(r["name"], {
                    "name": r["name"], "records": [], "target_vertices": [], "shapes": [],
                    "descriptor_seconds": 0.0, "protocol_seconds": 0.0, "total_seconds": 0.0})
                p["records"] += r["records"]
                p["target_vertices"] += r["target_vertices"]
                p["shapes"] += [f"{reference.stem}-{s}" for s in r["shape_names"]]
                for k in ("descriptor_seconds", "protocol_seconds", "total_seconds"):
                    p[k] += r[k]
    results = list(pooled_results.values())
    shapes = results[0]["shapes"] if results else []
    for r in results:
        r["cached"] = json.dumps({})
    run_info = {
        "reference": str(folder), "shapes": shapes, "gt": gt, "symmetric": symmetric,
        "method": method, "queries_requested": queries, "negatives": negatives, "seed": seed,
    }
    extra = {"failed": failed, "collection": {
        "folder": str(folder), "pairs": str(pairs) if pairs else None,
        "classes": {n: {"reference": str(u[1]), "shapes": [str(t) for t in u[2]]}
                    for n, u in zip(summaries, units)}}}
    pooled_out = out / "pooled"
    if results and all(r["records"] for r in results):
        gics._gics._write_eval_outputs(str(pooled_out), json.dumps(run_info),
                                       [{k: v for k, v in r.items() if k != "shapes"}
                                        for r in results],
                                       time.perf_counter() - start, json.dumps(extra))
        pooled = json.loads((pooled_out / "summary.json").read_text())
        summaries["pooled"] = (pooled_out, pooled)
    tables = [f"# {folder}: every class against its reference\n",
              f"Descriptors {', '.join(made)}; {method} geodesics; "
              f"{'every ground-truth pair' if not queries else f'{queries} queries a shape'}.\n"]
    for name, (_, summary) in summaries.items():
        shapes = ", ".join(pathlib.Path(s).stem for s in summary["shapes"])
        head = "all classes, pooled" if name == "pooled" else (
            f"{name}: {pathlib.Path(summary['reference']).stem} against {shapes}")
        tables += [f"## {head}\n", _table(summary), ""]
    tables_path = out / "tables.md"
    tables_path.write_text("\n".join(tables) + "\n")
    plot = _plot(out, summaries)
    write_json_atomically(out / "collection.json", {
        "classes": {n: str(f / "summary.json") for n, (f, _) in summaries.items()},
        "tables": str(tables_path), "plot": str(plot) if plot else None,
        "failed": failed, "seconds": time.perf_counter() - start})
    return {"classes": {n: s for n, (_, s) in summaries.items() if n != "pooled"},
            "pooled": summaries.get("pooled", (None, None))[1], "tables": tables_path,
            "plot": plot, "failed": failed}
