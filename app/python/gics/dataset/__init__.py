# SPDX-License-Identifier: MIT
"""Whole datasets on a Dask cluster: `python3 -m gics.dataset descriptors|eval ...`.

descriptors: each shape's all-vertex GICS descriptors are split into blocks of vertices
(--block; by default about a second of work each, by the method's cost measured on a few rows
of the first shape, the choice kept in plan.json for reruns) computed as tasks on Dask workers
(dask.distributed), so that one large shape spreads over many workers. When all blocks of a shape are done they are merged
(gics.merge_descriptors) into DIR/<stem>.npy and DIR/<stem>.json, the files
`gics descriptors MESH -o DIR/<stem>.npy` writes (the same matrix, bit for bit).

eval: the CMC, ROC and Princeton protocols of `gics eval`: descriptor rows in vertex blocks,
then each target's queries in blocks (gics.evaluate_queries), summarized in query order into
the same OUT/summary.json and CSV curves (the same numbers). `eval --collection DIR`: every
class of a folder against its reference, one such folder a class and one pooled, with the
tables (OUT/tables.md) and a plot.

Every task loads its mesh from the path (once per worker process: the solver is kept for the
next block of the same shape) and writes its block atomically under OUT/.blocks/. A rerun skips
the blocks whose files exist and load correctly, so an interrupted run resumes; a block of a
worker that dies is rerun by the scheduler. A shape that fails is named in OUT/summary.json and
on stderr while the others complete; the exit status is then 1.

Without --scheduler, work estimated under 60 s a core runs in this process on every core (no
cluster: starting one would cost more than it saves; it says so); more starts an embedded
LocalCluster of --workers single-threaded worker processes (one per core by default), closed
at the end (--cluster yes|no decides instead); with --scheduler ADDRESS a running cluster
is used (`dask scheduler` and `dask worker ADDRESS` processes: every host needs the gics package
and the meshes and OUT at the same paths, e.g. on shared storage).
"""

from ._cli import main
from ._descriptors import descriptors
from ._evaluation import evaluate

__all__ = ["descriptors", "evaluate", "main"]
