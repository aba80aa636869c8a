# SPDX-License-Identifier: MIT
"""Property-based fuzzing of every public callable of gics (hypothesis).

The property: a call with any arguments (random ids, shapes, dtypes, NaNs and infs, huge ints,
empty, non-contiguous and 2-D arrays, bools, strings, None, objects) either returns, with a result
of the documented shape and dtype where that is cheap to check, or raises a gics.Error subclass or
TypeError (pybind11's argument mismatch included). Never another exception type (RuntimeError
"Unable to cast", IndexError, SystemError, MemoryError, OverflowError, a bare ValueError...), never
a crash of the interpreter, never a hang. Counts, thread counts and ids that are negative, vertex
ids past the mesh and floats given for integers must be refused (raise), not silently accepted.

Each callable gets (1) the explicit valid calls of its Spec (bases), (2) hypothesis examples, half
with every parameter drawn from its valid values, half from valid, edge and junk values, then
(3) probes: every value of probes() in every parameter of (up to 4) calls that returned, the other
arguments kept. Warnings the extension raises (NumPy deprecations, silent complex -> real casts)
are reported as pytest warnings, not failures.

Callables are fuzzed in worker processes (this file run as a script, in a temporary folder that is
its working directory and its GICS_CACHE_DIR, so that files written land there), so that a crash
(a signal, a sanitizer report) or a hang (no answer from one call within the call timeout) fails
that callable's test, naming the call, instead of killing pytest. The worker prints every call
before making it, flushed: the last one printed before a crash or a hang reproduces it (in the
reproducers `mesh`, `solver_exact`, ... name the worker's fixtures, see Fixtures; noncontig(a) is
a non-contiguous copy of a). After a crash the worker is restarted and skips that call, so that one
bug does not hide the next (at most MAX_CRASHES a callable; after a hang the callable stops). A
crash of a callable that was not its worker's first is replayed alone, to tell a corrupted heap
from an earlier callable.

Every name of gics.__all__, every public method and property of its classes (and __len__,
__repr__ and __or__ where a class defines them), every function of its submodules and of
gics.dataset is in build_table() or in SKIPPED (with the reason): new API cannot escape.

hypothesis runs derandomized (the same examples every run, no example database), deadline=None.
Environment:
  GICS_HYPOTHESIS_EXAMPLES      examples per callable (default 40; a few costly ones get fewer)
  GICS_HYPOTHESIS_CALL_TIMEOUT  seconds one call may take before it counts as a hang (default 10;
                                x4 under AddressSanitizer)
  GICS_HYPOTHESIS_JOBS          worker processes at once (default: the cores, 1 to 4)
  GICS_HYPOTHESIS_ONLY          comma-separated names: fuzz only these (the others skip)
  GICS_HYPOTHESIS_MEMORY_MB     address-space limit of a worker, so that a runaway allocation is
                                a MemoryError rather than the machine's memory (default 6144;
                                not under AddressSanitizer, which gets allocator_may_return_null)
"""

import gc
import inspect
import json
import math
import os
import pathlib
import queue
import re
import signal
import subprocess
import sys
import tempfile
import threading
import time
import warnings
from concurrent.futures import ThreadPoolExecutor

import numpy as np

import gics

WORKER = __name__ == "__main__"

EXAMPLES = int(os.environ.get("GICS_HYPOTHESIS_EXAMPLES", "40"))
UNDER_ASAN = "asan" in os.environ.get("LD_PRELOAD", "")
CALL_TIMEOUT = float(os.environ.get("GICS_HYPOTHESIS_CALL_TIMEOUT", "10")) * (4 if UNDER_ASAN else 1)
SETUP_TIMEOUT = 60.0 * (4 if UNDER_ASAN else 1)
JOBS = int(os.environ.get("GICS_HYPOTHESIS_JOBS", "0")) or max(1, min(4, os.cpu_count() or 1))
ONLY = {n.strip() for n in os.environ.get("GICS_HYPOTHESIS_ONLY", "").split(",") if n.strip()}
MEMORY_MB = int(os.environ.get("GICS_HYPOTHESIS_MEMORY_MB", "6144"))
MAX_CRASHES = 6  # crashes of one callable before its fuzzing stops (after a hang: at once)
TAG = "@@GICS-FUZZ "

# Names deliberately not fuzzed, with the reason. Everything else public must be in build_table().
SKIPPED = {
    "Error": "exception type, not a call (test_bad_input checks the hierarchy)",
    "IoError": "exception type, not a call",
    "FormatError": "exception type, not a call",
    "MeshError": "exception type, not a call",
    "InvalidArgument": "exception type, not a call",
    "Cancelled": "exception type, not a call",
    "InternalError": "exception type, not a call",
    "procedural": "module: its functions are fuzzed as procedural.*",
    "plotting": "module: its one function is fuzzed as plot_signature (the same object)",
    "plotting.plot_signature": "the same function as plot_signature, fuzzed under that name",
    "dataset.descriptors": "runs a Dask cluster and writes an output tree (test_dataset.py)",
    "dataset.evaluate": "runs a Dask cluster and writes an output tree (test_dataset_eval.py)",
    "dataset.main": "the command line entry point: argv parsing, a cluster, output folders",
}

# Protocol methods fuzzed where a class defines them (its constructor is the class's own name).
PROTOCOL = ("__len__", "__repr__", "__or__")


def public_names():
    """Every public callable of the package, as build_table() and SKIPPED name them."""
    names = []
    for name in gics.__all__:
        if name.startswith("_") or name == "__version__":
            continue
        obj = getattr(gics, name)
        names.append(name)
        if inspect.ismodule(obj):
            names += [f"{name}.{a}" for a in dir(obj) if not a.startswith("_")
                      and callable(getattr(obj, a)) and not inspect.ismodule(getattr(obj, a))]
        elif inspect.isclass(obj) and not issubclass(obj, BaseException):
            for attr in dir(obj):
                if not attr.startswith("_") or (attr in PROTOCOL and attr in vars(obj)):
                    names.append(f"{name}.{attr}")
    try:
        import gics.dataset as dataset
    except Exception:  # noqa: BLE001  (dask absent: nothing of it to cover)
        dataset = None
    if dataset is not None:
        names += [f"dataset.{a}" for a in getattr(dataset, "__all__", [])]
    return sorted(set(names))


# --- values -------------------------------------------------------------------------------------

nan, inf = math.nan, math.inf


class Boom(Exception):
    """What the test's own callables and iterables raise: propagating it is correct."""


class Opaque:
    def __repr__(self):
        return "Opaque()"


class BadIndex:
    """An object whose __index__ raises (operator.index must propagate it)."""

    def __index__(self):
        raise Boom("__index__")

    def __repr__(self):
        return "BadIndex()"


class BadIter:
    """A sequence whose iteration raises."""

    def __len__(self):
        return 3

    def __getitem__(self, i):
        raise Boom("__getitem__")

    def __iter__(self):
        raise Boom("__iter__")

    def __repr__(self):
        return "BadIter()"


class Progress:
    """progress= callables: record, stop (return False), return junk, raise."""

    def __init__(self, kind):
        self.kind = kind

    def __call__(self, fraction):
        if self.kind == "stop":
            return False
        if self.kind == "raise":
            raise Boom("progress")
        if self.kind == "junk":
            return "junk"
        return None

    def __repr__(self):
        return f"Progress({self.kind!r})"


def noncontig(a):
    """A non-contiguous array equal to a (every other element of a doubled copy)."""
    a = np.asarray(a)
    if a.ndim == 0:
        return a
    return np.repeat(a, 2, axis=0)[::2]


HUGE_INTS = [-1, -2, -7, 2**31 - 1, 2**31, -2**31, -2**31 - 1, 2**32, 2**53 + 1, 2**63 - 1, 2**63,
             -2**63, 2**64, 10**20, -10**20]
SPECIAL_FLOATS = [nan, inf, -inf, 0.0, -0.0, 5e-324, 1e-300, 1e308, -1.0, -1e20, 1e20, 0.5]
STRINGS = ["", "abc", "x4", "v:0", "0", "-1", "nan", "\x00", "éü", "exact", "heat", "a" * 300]
NUMPY_SCALARS = [np.int64(3), np.int32(-1), np.uint64(2**64 - 1), np.int8(-128), np.float32("nan"),
                 np.float64(inf), np.bool_(True), np.complex128(1j)]
# Edge values tried in every parameter of a call that returned (after hypothesis' examples),
# made afresh for each call, so that a call that breaks its argument (a reference count, a buffer)
# crashes there and then, not in a later call that shares the object.
def probes():
    return [-1, -2**31 - 1, 2**31, 2**63, 10**20, 10**7, nan, inf, None, "", True, [], np.zeros(0),
            np.zeros((2, 2)), np.arange(4).reshape(2, 2), noncontig(np.arange(6)), Opaque()]
SHAPED = [lambda: np.zeros(0), lambda: np.zeros((0, 3)), lambda: np.zeros((3, 0)), lambda: np.zeros((2, 0, 3)),
          lambda: np.array(["a", "b"]), lambda: np.array([None, 1], dtype=object), lambda: np.full(4, nan),
          lambda: np.array([inf, -inf, 0.0]), lambda: np.array(3.0), lambda: np.arange(6).reshape(2, 3),
          lambda: np.arange(12.0).reshape(4, 3)[::2], lambda: np.zeros((2, 3), np.int32)]


def show(v, names=None):
    """A deterministic, mostly evaluable text of v (fixtures by their names)."""
    if names is not None and id(v) in names:
        return names[id(v)]
    if isinstance(v, np.ndarray):
        body = f"np.array({np.ascontiguousarray(v).tolist()!r}, dtype={v.dtype.name!r})"
        if v.size == 0 or v.ndim == 0:
            body += f".reshape({v.shape})"
        if v.ndim > 1 and v.flags.f_contiguous and not v.flags.c_contiguous:
            return f"np.asfortranarray({body})"
        if v.ndim > 0 and not (v.flags.c_contiguous or v.flags.f_contiguous):
            return f"noncontig({body})"
        return body
    if isinstance(v, np.generic):
        return f"np.{type(v).__name__}({v.item()!r})"
    if isinstance(v, list):
        return "[" + ", ".join(show(x, names) for x in v) + "]"
    if isinstance(v, tuple):
        return "(" + ", ".join(show(x, names) for x in v) + ("," if len(v) == 1 else "") + ")"
    if isinstance(v, dict):
        return "{" + ", ".join(f"{k!r}: {show(x, names)}" for k, x in v.items()) + "}"
    if isinstance(v, range):
        return repr(v)
    text = repr(v)
    return text if " at 0x" not in text else re.sub(r" at 0x[0-9a-f]+", "", text)


def is_int(v):
    return isinstance(v, (int, np.integer)) and not isinstance(v, (bool, np.bool_))


def is_float(v):
    """A float or complex scalar or array, where an integer (id, count) is expected."""
    if isinstance(v, (float, complex, np.floating, np.complexfloating)):
        return True
    return isinstance(v, np.ndarray) and v.dtype.kind in "fc" and v.size > 0  # np.array([]) is float64


def int_values(v):
    """The integers in v (a scalar, a sequence or an integer array, nested), else []."""
    if is_int(v):
        return [int(v)]
    if isinstance(v, np.ndarray):
        return [int(x) for x in v.ravel()] if v.dtype.kind in "iu" else []
    if isinstance(v, (list, tuple, range)):
        out = []
        for x in v:
            out += int_values(x)
        return out
    return []


# --- the strategy table -------------------------------------------------------------------------


class Spec:
    """How to fuzz one callable.

    target(c): the callable (for methods, obj(c) draws the object and attr names the method or
    property). args: (name, strategy) positional parameters, always given; kw: optional keyword
    parameters, at most `max_kw` of them given in a call; req: keyword parameters always given.
    neg: parameters whose negative values (or elements) must be refused; oob: parameter ->
    bound(c, call): values (or elements) >= bound must be refused. check(result, call, c):
    assertions on a returned result. weight scales the number of examples; probe_kw: the keyword
    parameters that get probes() (default all); bases(c): [(obj, args, kwargs)] valid calls made
    first, whose parameters are probed (where valid values depend on each other); known(c): the
    same, calls that broke the property once (regressions), made first of all.

    A parameter's strategy is a Param (valid values, and all: valid, edge and junk ones) or a plain
    strategy (valid); half of the examples draw every parameter valid, half from all."""

    def __init__(self, target=None, args=(), kw=None, req=None, obj=None, attr=None, prop=False,
                 neg=(), oob=None, check=None, weight=1.0, max_kw=3, probe_kw=None, bases=None, known=None):
        self.target, self.args, self.kw, self.req = target, list(args), kw or {}, req or {}
        self.obj, self.attr, self.prop = obj, attr, prop
        self.neg, self.oob, self.check = tuple(neg), oob or {}, check
        self.weight, self.max_kw, self.probe_kw, self.bases, self.known = weight, max_kw, probe_kw, bases, known


class Call:
    def __init__(self, name, spec, obj, args, kwargs):
        self.name, self.spec, self.obj, self.args, self.kwargs = name, spec, obj, args, kwargs

    def get(self, pname, default=None):
        for (n, _), v in zip(self.spec.args, self.args):
            if n == pname:
                return v
        return self.kwargs.get(pname, default)

    def given(self, pname):
        return any(n == pname for n, _ in self.spec.args) or pname in self.kwargs

    def text(self, names):
        parts = [show(a, names) for a in self.args]
        parts += [f"{k}={show(v, names)}" for k, v in self.kwargs.items()]
        if self.spec.obj is not None:
            head = f"{show(self.obj, names)}.{self.spec.attr}"
            return head if self.spec.prop else f"{head}({', '.join(parts)})"
        return f"gics.{self.name}({', '.join(parts)})"

    def invoke(self, c):
        spec = self.spec
        if spec.obj is not None:
            bound = getattr(self.obj, spec.attr)
            return bound if spec.prop else bound(*self.args, **self.kwargs)
        return spec.target(c)(*self.args, **self.kwargs)


class Bad(AssertionError):
    """A returned result that breaks its documented contract."""


def expect(condition, message):
    if not condition:
        raise Bad(message)


class Param:
    """A parameter's strategies: `valid` values (a call of only these should return) and `full`,
    the valid ones, the parameter's own edge values and the generic junk."""

    def __init__(self, valid, edges=None, junk=None):
        from hypothesis import strategies as st
        self.valid = valid
        self.full = st.one_of(*[x for x in (valid, edges, junk) if x is not None])


def valid_of(x):
    return x.valid if isinstance(x, Param) else x


def full_of(x):
    return x.full if isinstance(x, Param) else x


def strategies(c):
    """The value strategies over the worker's fixtures c (Param: valid and full)."""
    from hypothesis import strategies as st
    from hypothesis.extra import numpy as hnp

    s = type("Strategies", (), {})()
    dtypes = st.sampled_from([np.float64, np.float32, np.float16, np.int8, np.int32, np.int64,
                              np.uint32, np.uint64, np.bool_, np.complex128])
    layouts = st.sampled_from(["c", "f", "strided"])

    def lay(a, how):
        if how == "f":
            return np.asfortranarray(a)
        if how == "strided":
            return noncontig(a)
        return a

    s.array = st.builds(lay, hnp.arrays(dtypes, hnp.array_shapes(min_dims=0, max_dims=3, min_side=0,
                                                                  max_side=4)), layouts)
    s.junk = st.one_of(
        st.sampled_from(HUGE_INTS), st.sampled_from(SPECIAL_FLOATS), st.booleans(), st.none(),
        st.sampled_from(STRINGS), st.sampled_from(NUMPY_SCALARS),
        st.sampled_from([Opaque(), BadIndex(), BadIter(), b"bytes", 1 + 2j, [], (), {}, [[]], [None],
                         ["a"], [1.5], [[0, 1], [2]], {"a": 1}, Progress("raise")]),
        st.sampled_from(range(len(SHAPED))).map(lambda i: SHAPED[i]()), s.array)

    def p(valid, edges=None):
        """A parameter: valid values, its edge values, the generic junk."""
        if isinstance(edges, (list, tuple)):
            edges = st.sampled_from(list(edges))
        return Param(valid, edges, s.junk)

    s.p = p

    def count(lo, hi, alloc=()):
        """A count: small valid ones; 0, negatives, ones past int64/int32 and alloc, ones that would
        allocate gigabytes (a memory check must refuse them)."""
        return p(st.integers(lo, hi), [0, -1, -3, 2**31, 2**63, 10**20, -2**63, np.int64(lo),
                                        np.uint8(min(hi, 255))] + list(alloc))

    s.count = count
    s.threads = p(st.sampled_from([0, 1, 2]), [3, -1, -2, -2**31, 1024, 1025, 2**31, 10**20, np.int64(2)])
    s.real = lambda lo=-10.0, hi=10.0: p(st.floats(lo, hi), st.one_of(st.sampled_from(SPECIAL_FLOATS),
                                                                     st.integers(-3, 3)))
    s.flag = p(st.booleans(), [0, 1, 2, np.bool_(True), np.bool_(False)])
    s.method = p(st.sampled_from(["exact", "heat", "fmm", "dijkstra"]), ["", "Exact", "magic", "exact\x00", "heat "])
    s.fast_method = p(st.sampled_from(["heat", "dijkstra", "fmm", "exact"]), ["", "magic"])
    s.sampling = p(st.sampled_from(["x", "x2", "x4", "pow:2", "pow:0.5", 2.0, 1]),
                   ["pow:-1", "pow:0", "pow:nan", "pow:inf", "pow:", "pow:1e400", "x3", "x4r", 0.0, -1.0,
                    nan, inf, 1e300, 5e-324])
    s.progress = p(st.sampled_from([None, Progress("record")]),
                   [Progress("stop"), Progress("junk"), Progress("raise"), 3, "progress"])

    def vid(mesh):
        return st.integers(0, mesh.n_vertices - 1)

    def vid_edges(mesh):
        n = mesh.n_vertices
        return st.sampled_from([n, n - 1, n + 1, np.int32(1), np.int64(n - 1), np.uint16(2), -1])

    def vids(mesh, max_size=4):
        """Valid vertex id lists (ints, lists, integer arrays of any layout)."""
        n = mesh.n_vertices
        one = vid(mesh)
        arr = st.builds(lambda xs, dt, how: lay(np.array(xs, dtype=dt), how),
                        st.lists(st.integers(0, n - 1), min_size=1, max_size=max_size),
                        st.sampled_from([np.int32, np.int64, np.uint32, np.uint64]), layouts)
        return st.one_of(one, st.lists(one, min_size=1, max_size=max_size, unique=True), arr,
                         st.sampled_from([range(3), (0, 5)]))

    def vid_list_edges(mesh, max_size=4):
        n = mesh.n_vertices
        arr = st.builds(lambda xs, dt, how: lay(np.array(xs).astype(dt), how),
                        st.lists(st.integers(-2, n + 1), min_size=0, max_size=max_size),
                        st.sampled_from([np.int32, np.int64, np.uint32, np.int8, np.uint64, np.float64]), layouts)
        return st.one_of(vid_edges(mesh), st.lists(st.one_of(vid(mesh), vid_edges(mesh)), max_size=max_size), arr,
                         st.builds(lambda xs: np.array(xs).reshape(1, -1),
                                   st.lists(st.integers(0, n - 1), min_size=1, max_size=max_size)),
                         st.sampled_from([[0, 0, 1], [n - 1, 0], [], np.zeros(0, np.int64)]))

    s.vid = lambda mesh: p(vid(mesh), vid_edges(mesh))
    s.vertices = lambda mesh, max_size=4: p(st.one_of(st.none(), vids(mesh, max_size)), vid_list_edges(mesh, max_size))
    s.face = lambda mesh: st.integers(0, mesh.n_faces - 1)
    face_edges = lambda mesh: st.sampled_from([mesh.n_faces, -1, np.int64(1), 10**20])  # noqa: E731

    def points(mesh, faces, barys):
        """The SurfacePoints that can be made (a bad face or bary may be refused at once)."""
        made = []
        for face in faces:
            for bary in barys:
                try:
                    made.append(c.name(gics.SurfacePoint(face, bary), f"SurfacePoint({face}, {show(bary)})"))
                except (gics.Error, TypeError):
                    pass
        return st.sampled_from(made)

    bary_valid = st.sampled_from([[0.2, 0.3, 0.5], [1.0, 0.0, 0.0], [0.25, 0.25], (0.5, 0.5),
                                  np.array([0.2, 0.3, 0.5]), np.array([1 / 3, 1 / 3], np.float32)])
    bary_bad_values = [[0.5, 0.6, -0.1], [nan, 0.5, 0.5], [inf, 0, 0], [0.1, 0.2, 0.3, 0.4], [0.5], [],
                       [[0.2, 0.3, 0.5]], np.zeros((3, 1)), [2.0, -1.0], np.array([0.2, 0.3, 0.5])[::-1],
                       [1e308, 1e308, -1e308], [0.2, 0.2, 0.2]]
    bary_bad = st.sampled_from(bary_bad_values)
    s.bary = p(bary_valid, st.one_of(bary_bad, st.lists(st.floats(allow_nan=True, allow_infinity=True),
                                                        min_size=2, max_size=3)))
    s.face_id = lambda mesh: p(s.face(mesh), face_edges(mesh))

    def source(mesh):
        one = st.one_of(vid(mesh), st.sampled_from(c.sources[mesh_key(mesh)]),
                        st.builds(gics.SurfacePoint, s.face(mesh), bary_valid))
        bad_one = st.one_of(vid_edges(mesh), points(mesh, [mesh.n_faces, -1, 10**20], [[0.2, 0.3, 0.5]]),
                            points(mesh, [0], bary_bad_values))
        return p(st.one_of(one, st.lists(one, min_size=1, max_size=3), st.tuples(one),
                           st.builds(lambda xs: np.array(xs, dtype=np.int64),
                                     st.lists(vid(mesh), min_size=1, max_size=3))),
                 st.one_of(bad_one, st.lists(st.one_of(one, bad_one), max_size=3),
                           st.builds(lambda xs: np.array(xs, dtype=np.int64),
                                     st.lists(st.integers(-1, mesh.n_vertices), max_size=3)),
                           st.sampled_from([np.array([[0, 1]]), np.array([0.0, 1.0]),
                                            noncontig(np.array([0, 5, 9])), [[0, 1], [2]], []])))

    s.source = source

    def target(mesh):
        """A path target: a vertex id, a SurfacePoint or a (face, bary) pair."""
        pair = st.tuples(s.face(mesh), bary_valid)
        return p(st.one_of(vid(mesh), st.builds(gics.SurfacePoint, s.face(mesh), bary_valid), pair,
                           pair.map(list)),
                 st.one_of(vid_edges(mesh), points(mesh, [mesh.n_faces, -1, 10**20], [[0.2, 0.3, 0.5]]),
                           points(mesh, [0], bary_bad_values), st.tuples(face_edges(mesh), bary_valid),
                           st.tuples(s.face(mesh), bary_bad), st.sampled_from([(0,), (0, 1, 2), [1.5, [1, 0]],
                                                                               np.array([0, 1])])))

    s.target = target
    s.mesh = p(st.sampled_from(c.meshes), [c.solvers["heat"], "mesh.off", c.descriptor_sets[0]])
    s.mesh_or_solver = p(st.sampled_from(c.meshes + list(c.solvers.values()) + [c.patch_solver]), ["mesh.off"])
    s.fast_mesh_or_solver = p(st.sampled_from([c.patch, c.torus, c.mesh, c.patch_solver,
                                               c.solvers["heat"], c.solvers["dijkstra"]]),
                              ["mesh.off", c.signatures[0]])
    s.signature = p(st.sampled_from(c.signatures), [c.descriptor_sets[0], c.sources[mesh_key(c.mesh)][0]])
    s.descriptors = p(st.sampled_from(c.descriptor_sets), [c.signatures[0], c.parts])
    s.correspondence = p(st.sampled_from(c.correspondences), [c.descriptor_sets[0]])

    def field(mesh):
        f, label = c.fields[mesh_key(mesh)], c.names[id(c.fields[mesh_key(mesh)])]
        n = mesh.n_vertices
        good = [(f, None), (f.astype(np.float32), f"{label}.astype(float32)"), (noncontig(f), f"noncontig({label})"),
                (f.tolist(), f"{label}.tolist()"), (np.arange(n), f"np.arange({n})")]
        bad = [(np.zeros(n), f"np.zeros({n})"), (np.full(n, nan), f"np.full({n}, nan)"),
               (np.full(n, inf), f"np.full({n}, inf)"), (np.ones(n + 1), f"np.ones({n + 1})"),
               (f.reshape(-1, 1), f"{label}.reshape(-1, 1)"), (-f, f"-{label}"), (f[:-1], f"{label}[:-1]")]
        named = lambda pairs: st.sampled_from([c.name(v, text) if text else v for v, text in pairs])  # noqa: E731
        return p(named(good), named(bad))

    s.field = field
    s.floats_list = p(st.lists(st.floats(0, 1), max_size=6),
                      st.one_of(st.lists(st.floats(allow_nan=True, allow_infinity=True), max_size=6),
                                hnp.arrays(st.sampled_from([np.float64, np.float32, np.int64]), st.integers(0, 6))))
    s.read_path = lambda *good: p(st.sampled_from(list(good)), c.read_paths)
    s.write_path = lambda *good: p(st.sampled_from(list(good)),
                                   ["out.off", pathlib.Path("out2.off"), "missing_dir/out.off", "adir", "",
                                    "out\x00.off", b"out3.off", "out_desc.npy", "out_desc", "adir.npy",
                                    pathlib.Path("missing_dir/x")])
    s.cache_dir = p(st.sampled_from([None, False, "cache_here"]),
                    [True, pathlib.Path("cache2"), "mesh.off", "", "missing/deeper"])
    return s


def mesh_key(mesh):
    return id(mesh)


# Checks of returned results (cheap ones).


def check_distance(d, n):
    expect(isinstance(d, np.ndarray), f"not an array: {type(d)}")
    expect(d.shape == (n,), f"shape {d.shape}, expected ({n},)")
    expect(d.dtype == np.float64, f"dtype {d.dtype}")
    expect(not np.isnan(d).any(), "NaN distances")
    expect((d >= 0).all(), f"negative distance {d.min()}")


def check_signature(sig, samples=None, normalized=None):
    expect(isinstance(sig, gics.Signature), f"not a Signature: {type(sig)}")
    n = len(sig)
    r, lengths = np.asarray(sig.radii), np.asarray(sig.lengths)
    expect(r.shape == (n,) and lengths.shape == (n,), f"radii {r.shape}, lengths {lengths.shape}, len {n}")
    if is_int(samples) and samples > 0:
        expect(n == samples, f"{n} samples, asked for {samples}")
    expect(np.isfinite(r).all() and np.isfinite(lengths).all(), f"non-finite radii or lengths: {r} {lengths}")
    expect((np.diff(r) >= 0).all(), f"radii not ascending: {r}")
    expect((lengths >= 0).all(), f"negative lengths: {lengths}")
    dmax = sig.dmax
    expect(math.isfinite(dmax) and dmax >= 0, f"d_max {dmax}")
    if n:
        expect(np.isclose(r[-1], dmax, rtol=1e-6) or np.isclose(r[-1], 1.0, rtol=1e-6),
               f"last radius {r[-1]} is neither d_max {dmax} nor 1")
    comps = np.asarray(sig.components)
    expect(comps.shape in ((n,), (0,)), f"components shape {comps.shape}")


def check_rows(rows, k, dims=None):
    expect(isinstance(rows, np.ndarray) and rows.dtype == np.float32, f"{type(rows)} {getattr(rows, 'dtype', '')}")
    expect(rows.ndim == 2 and rows.shape[0] == k, f"shape {rows.shape}, expected {k} rows")
    if dims is not None:
        expect(rows.shape[1] == dims, f"shape {rows.shape}, expected {dims} columns")


def n_rows(vertices, n):
    if vertices is None:
        return n
    if is_int(vertices):
        return 1
    return len(np.ravel(np.asarray(vertices))) if not isinstance(vertices, range) else len(vertices)


def check_descriptors(d, samples=None):
    expect(isinstance(d, gics.Descriptors), f"not Descriptors: {type(d)}")
    k = len(d)
    L = d.lengths
    expect(L.dtype == np.float32 and L.ndim == 2 and L.shape[0] == k, f"lengths {L.dtype} {L.shape}, len {k}")
    if is_int(samples) and samples > 0:
        expect(L.shape[1] == samples, f"{L.shape[1]} samples, asked for {samples}")
    v = np.asarray(d.vertices)
    expect(v.shape == (k,) and (np.diff(v) > 0).all(), f"vertices not ascending unique: {v}")
    expect(np.asarray(d.dmax).shape == (k,), "dmax shape")
    expect((np.diff(np.asarray(d.unit_radii)) >= 0).all(), "unit_radii not ascending")


def check_mesh(m):
    expect(isinstance(m, gics.Mesh), f"not a Mesh: {type(m)}")
    V, F = m.V, m.F
    expect(V.shape == (m.n_vertices, 3) and V.dtype == np.float64 and np.isfinite(V).all(), f"V {V.shape} {V.dtype}")
    expect(F.shape == (m.n_faces, 3) and F.dtype == np.int32, f"F {F.shape} {F.dtype}")
    expect(m.n_faces > 0 and F.min() >= 0 and F.max() < m.n_vertices, "F ids out of range")


def check_matrix(a, shape, dtype=np.float64):
    expect(isinstance(a, np.ndarray), f"not an array: {type(a)}")
    expect(a.shape == shape and a.dtype == dtype, f"{a.shape} {a.dtype}, expected {shape} {np.dtype(dtype)}")


def n_of(mesh_or_solver):
    return (mesh_or_solver.mesh if isinstance(mesh_or_solver, gics.GeodesicSolver) else mesh_or_solver).n_vertices


def build_table():
    """name -> spec(c, s): the fuzzing of every public callable."""
    from hypothesis import strategies as st
    from hypothesis.extra import numpy as hnp

    T = {}
    G = gics

    def fn(name):
        return lambda c: getattr(G, name) if "." not in name else getattr(getattr(G, name.split(".")[0]),
                                                                           name.split(".")[1])

    def pick(s, valid, edges=()):
        return s.p(st.sampled_from(list(valid)), list(edges) or None)

    def is_source(r, call, c):
        expect(isinstance(r, G.Source) and len(r) >= 1, repr(r))

    # --- sources ---------------------------------------------------------------------------------
    T["vertex"] = lambda c, s: Spec(fn("vertex"), [("vertex", s.count(0, 161))], neg=("vertex",),
                                    check=lambda r, call, c: expect(isinstance(r, G.Source) and len(r) == 1, repr(r)))
    T["surface_point"] = lambda c, s: Spec(fn("surface_point"), [("face", s.face_id(c.mesh)), ("bary", s.bary)],
                                           neg=("face",), check=is_source)
    T["SurfacePoint"] = lambda c, s: Spec(
        fn("SurfacePoint"), [("face", s.face_id(c.mesh)), ("bary", s.bary)], neg=("face",),
        # Barycentrics are checked against a mesh where the point is used (Source.validate).
        check=lambda r, call, c: expect(np.asarray(r.bary).shape == (3,) and is_int(r.face), repr(r)))
    for attr in ("bary", "face", "__repr__"):
        T[f"SurfacePoint.{attr}"] = (lambda attr: lambda c, s: Spec(
            obj=lambda c: st.sampled_from(c.surface_points), attr=attr, prop=attr != "__repr__"))(attr)
    T["Source"] = lambda c, s: Spec(fn("Source"), [("source", s.source(c.mesh))], neg=("source",), check=is_source)
    for attr in ("__len__", "__repr__"):
        T[f"Source.{attr}"] = (lambda attr: lambda c, s: Spec(
            obj=lambda c: st.sampled_from(c.all_sources), attr=attr))(attr)
    T["Source.__or__"] = lambda c, s: Spec(
        obj=lambda c: st.sampled_from(c.all_sources), attr="__or__", args=[("other", s.source(c.mesh))],
        neg=("other",), check=lambda r, call, c: expect(r is NotImplemented or len(r) >= 2, repr(r)))
    T["Source.validate"] = lambda c, s: Spec(obj=lambda c: st.sampled_from(c.all_sources), attr="validate",
                                             args=[("mesh", s.mesh)], check=lambda r, call, c: expect(r is None, repr(r)))
    T["parse_source"] = lambda c, s: Spec(
        fn("parse_source"),
        [("spec", pick(s, ["v:0", "v:161", "f:0:0.2,0.3", "f:319:1,0", "poly:line.poly"],
                       ["v:162", "v:-1", "v:99999999999999999999", "v:", "v:1.5", "f:0:nan,0.3", "f:0:0.2",
                        "f:320:0.2,0.3", "f:-1:0.2,0.3", "f:0:1e309,0", "poly:bad.poly", "poly:missing.poly",
                        "poly:adir", "poly:", "x:1", "v:0\x00", "poly:empty.poly", "poly:one.poly", "f:0:0.7,0.7"])),
         ("mesh", pick(s, [c.mesh], [c.patch, c.solvers["heat"]]))],
        check=is_source)
    T["polyline"] = lambda c, s: Spec(
        fn("polyline"),
        [("points", s.p(st.sampled_from([c.polyline_ids, c.polyline_ids[::-1], [(0, [1, 0, 0]), (0, [0, 1, 0])],
                                         [G.SurfacePoint(0, [0.2, 0.3, 0.5]), G.SurfacePoint(0, [0.5, 0.3, 0.2])],
                                         np.array(c.polyline_ids), noncontig(np.array(c.polyline_ids))]),
                        st.one_of(st.lists(st.integers(-1, 163), max_size=4),
                                  st.sampled_from([[(0, [0.2, 0.3]), (1, [nan, 0.3])],
                                                   [(10**20, [0.2, 0.3]), (0, [0.2, 0.3])], [(0,), (1, 2, 3)],
                                                   [[0, 1], [2, 3]], [0], [0, 10], [-1, 0], [0, 0]]),
                                  st.lists(st.tuples(st.integers(-1, 321), valid_of(s.bary)), max_size=3))))],
        kw={"mesh": pick(s, [c.mesh], [c.patch, None])}, check=is_source)

    # --- meshes ----------------------------------------------------------------------------------
    def mesh_V(c, s):
        V = c.square_V
        return s.p(st.sampled_from([V, V.astype(np.float32), np.asfortranarray(V), V.tolist(), noncontig(V)]),
                   st.one_of(st.sampled_from([V[:, :2], V.astype(np.int64), V.astype(complex),
                                              np.vstack([V, [[nan, 0, 0]]]), V.reshape(-1), np.full((4, 3), 1e308),
                                              np.zeros((4, 3)), V.astype(bool), np.zeros((0, 3))]),
                             hnp.arrays(st.sampled_from([np.float64, np.float32, np.int32]),
                                        st.tuples(st.integers(0, 8), st.sampled_from([3, 3, 2, 4])))))

    def mesh_F(c, s):
        F = c.square_F
        return s.p(st.sampled_from([F, F.astype(np.int32), F.astype(np.uint32), F.tolist(), noncontig(F),
                                    np.asfortranarray(F), np.array([[0, 1, 3, 2]])]),
                   st.one_of(st.sampled_from([np.array([[0, 1, 1]]), np.array([[0, 1, 2], [0, 1, 2]]),
                                              np.array([[0, 1, 2**40]]), np.array([[0, 1, -1]]),
                                              np.array([[0, 1, 2**31]]), F.astype(np.float64), F.astype(bool),
                                              np.zeros((0, 3), int), np.array([[0, 1, 2]], np.uint64) * np.uint64(2**63),
                                              F[:, :2], F.reshape(-1), np.array([[0, 1, 2, 3, 0]])]),
                             hnp.arrays(st.sampled_from([np.int64, np.int32, np.int8]),
                                        st.tuples(st.integers(0, 6), st.sampled_from([3, 3, 4, 2, 5])),
                                        elements=st.integers(-2, 9)),
                             hnp.arrays(st.sampled_from([np.uint8, np.uint32]), st.tuples(st.integers(0, 6), st.just(3)),
                                        elements=st.integers(0, 9))))

    T["Mesh"] = lambda c, s: Spec(fn("Mesh"), [("V", mesh_V(c, s)), ("F", mesh_F(c, s))],
                                  kw={"name": pick(s, ["m", ""], ["x" * 1000, "\x00", None]), "repair": s.flag},
                                  check=lambda r, call, c: check_mesh(r))
    mesh_props = {
        "E": lambda r, m: expect(r.shape == (m.n_edges, 2) and r.dtype == np.int32 and not r.flags.writeable,
                                 f"{r.shape} {r.dtype}"),
        "F": lambda r, m: expect(r.shape == (m.n_faces, 3) and r.dtype == np.int32 and not r.flags.writeable,
                                 f"{r.shape} {r.dtype}"),
        "V": lambda r, m: expect(r.shape == (m.n_vertices, 3) and r.dtype == np.float64 and not r.flags.writeable,
                                 f"{r.shape}"),
        "bounding_box": lambda r, m: expect(len(r) == 2 and (np.asarray(r[0]) <= np.asarray(r[1])).all(), repr(r)),
        "checksum": lambda r, m: expect(isinstance(r, str) and len(r) == 16, repr(r)),
        "edge_lengths": lambda r, m: expect(np.asarray(r).shape == (m.n_edges,) and (np.asarray(r) > 0).all(), "edge lengths"),
        "face_areas": lambda r, m: expect(np.asarray(r).shape == (m.n_faces,) and (np.asarray(r) > 0).all(), "face areas"),
        "vertex_areas": lambda r, m: expect(np.asarray(r).shape == (m.n_vertices,) and (np.asarray(r) > 0).all(), "vertex areas"),
        "mean_edge_length": lambda r, m: expect(r > 0 and math.isfinite(r), repr(r)),
        "total_area": lambda r, m: expect(r > 0 and math.isfinite(r), repr(r)),
        "n_edges": lambda r, m: expect(r == len(m.E), repr(r)),
        "n_faces": lambda r, m: expect(r == len(m.F), repr(r)),
        "n_vertices": lambda r, m: expect(r == len(m.V), repr(r)),
        "name": lambda r, m: expect(isinstance(r, str), repr(r)),
        "report": lambda r, m: expect(isinstance(r, dict) and "problems" in r, repr(r)),
    }
    for attr, chk in mesh_props.items():
        T[f"Mesh.{attr}"] = (lambda attr, chk: lambda c, s: Spec(
            obj=lambda c: st.sampled_from(c.meshes + [c.decimated]), attr=attr, prop=True,
            check=lambda r, call, c: chk(r, call.obj)))(attr, chk)
    T["Mesh.info"] = lambda c, s: Spec(obj=lambda c: st.sampled_from(c.meshes), attr="info",
                                       check=lambda r, call, c: expect(r["vertices"] == call.obj.n_vertices, repr(r)))
    T["Mesh.__repr__"] = lambda c, s: Spec(obj=lambda c: st.sampled_from(c.meshes), attr="__repr__")
    T["Mesh.write_off"] = lambda c, s: Spec(obj=lambda c: st.sampled_from(c.meshes), attr="write_off",
                                            args=[("path", s.write_path("out.off", pathlib.Path("out2.off")))])
    T["read_mesh"] = lambda c, s: Spec(fn("read_mesh"), [("path", s.read_path("mesh.off", pathlib.Path("mesh.off"), "mesh.obj"))],
                                       kw={"repair": s.flag, "max_faces": s.count(320, 10**6, alloc=[10**12])},
                                       neg=("max_faces",), check=lambda r, call, c: check_mesh(r))
    size = lambda s: s.real(0.1, 5.0)  # noqa: E731
    grid = lambda s: s.count(1, 12, alloc=[10**9, 2**31 - 1])  # noqa: E731
    T["procedural.bent_strip"] = lambda c, s: Spec(
        fn("procedural.bent_strip"), [("length", size(s)), ("width", size(s)), ("nx", grid(s)), ("ny", grid(s)),
                                      ("angle", s.real(0.1, 3.0))], neg=("nx", "ny"), check=lambda r, call, c: check_mesh(r))
    T["procedural.cylinder"] = lambda c, s: Spec(
        fn("procedural.cylinder"), [("radius", size(s)), ("height", size(s)), ("n_around", s.count(3, 12, alloc=[10**9])),
                                    ("n_along", grid(s))],
        neg=("n_around", "n_along"), check=lambda r, call, c: check_mesh(r))
    T["procedural.icosphere"] = lambda c, s: Spec(
        fn("procedural.icosphere"), [("radius", size(s)), ("subdivisions", s.count(0, 3, alloc=[14, 20, 40]))],
        neg=("subdivisions",), check=lambda r, call, c: check_mesh(r))
    T["procedural.plane_patch"] = lambda c, s: Spec(
        fn("procedural.plane_patch"), [("width", size(s)), ("height", size(s)), ("nx", grid(s)), ("ny", grid(s))],
        kw={"jitter": s.real(0.0, 0.45), "seed": s.count(0, 10)}, neg=("nx", "ny"), check=lambda r, call, c: check_mesh(r))
    T["procedural.torus"] = lambda c, s: Spec(
        fn("procedural.torus"), [("major", s.real(2.0, 5.0)), ("minor", s.real(0.1, 1.0)),
                                 ("n_major", s.count(3, 12, alloc=[10**9])), ("n_minor", s.count(3, 12, alloc=[10**9]))],
        neg=("n_major", "n_minor"), check=lambda r, call, c: check_mesh(r))
    T["procedural.uv_sphere"] = lambda c, s: Spec(
        fn("procedural.uv_sphere"), [("radius", size(s)), ("rings", s.count(2, 12, alloc=[10**9])),
                                     ("segments", s.count(3, 12, alloc=[10**9]))],
        neg=("rings", "segments"), check=lambda r, call, c: check_mesh(r))
    T["loop_subdivide"] = lambda c, s: Spec(
        fn("loop_subdivide"), [("mesh", s.mesh)], kw={"levels": s.count(0, 2, alloc=[12, 30])}, neg=("levels",),
        check=lambda r, call, c: check_mesh(r))

    def check_decimate(r, call, c):
        expect(isinstance(r, tuple) and len(r) == 2, repr(r))
        m, vmap = r
        check_mesh(m)
        vmap = np.asarray(vmap)
        expect(vmap.shape == (m.n_vertices,), f"vertex_map {vmap.shape}")
        expect(vmap.min() >= 0 and vmap.max() < call.get("mesh").n_vertices, "vertex_map out of range")
    T["decimate"] = lambda c, s: Spec(fn("decimate"), [("mesh", s.mesh), ("target_vertices", s.count(10, 200))],
                                      kw={"prevent_normal_flips": s.flag}, neg=("target_vertices",), check=check_decimate)

    def check_nearest(r, call, c):
        check_matrix(r, (call.get("low").n_vertices,), np.int32)
        expect(r.min() >= 0 and r.max() < call.get("high").n_vertices, "ids out of range")
    T["nearest_vertex_map"] = lambda c, s: Spec(fn("nearest_vertex_map"), [("low", s.mesh), ("high", s.mesh)],
                                                check=check_nearest)

    def check_curvatures(r, call, c):
        n = call.get("mesh").n_vertices
        for key in ("k_max", "k_min", "mean", "gaussian"):
            expect(np.asarray(r[key]).shape == (n,), f"{key} shape {np.asarray(r[key]).shape}")
    T["principal_curvatures"] = lambda c, s: Spec(fn("principal_curvatures"), [("mesh", s.mesh)],
                                                  kw={"smoothing": s.count(0, 5)}, neg=("smoothing",),
                                                  check=check_curvatures)
    T["crest_lines"] = lambda c, s: Spec(
        fn("crest_lines"), [("mesh", s.mesh)],
        kw={"ridges": s.flag, "valleys": s.flag, "threshold": s.real(0, 5), "min_length": s.real(0, 5),
            "smoothing": s.count(0, 4)}, neg=("smoothing",),
        check=lambda r, call, c: expect(isinstance(r, list) and all(isinstance(x, G.CrestLine) for x in r), repr(r)))

    def check_crest_prop(attr):
        def check(r, call, c):
            line = call.obj
            if attr == "positions":
                expect(r.shape == (len(line.points), 3) and np.isfinite(r).all(), f"positions {r.shape}")
            elif attr in ("length", "strength"):
                expect(math.isfinite(r) and r >= 0, repr(r))
            elif attr == "type":
                expect(r in ("ridge", "valley"), repr(r))
        return check
    for attr in ("closed", "length", "points", "positions", "source", "strength", "type"):
        T[f"CrestLine.{attr}"] = (lambda attr: lambda c, s: Spec(
            obj=lambda c: st.sampled_from(c.crest), attr=attr, prop=True, check=check_crest_prop(attr)))(attr)
    T["CrestLine.__repr__"] = lambda c, s: Spec(obj=lambda c: st.sampled_from(c.crest), attr="__repr__")
    for cls in ("CrestLine", "Descriptor", "Descriptors", "GeodesicPath", "Signature"):  # no constructor
        T[cls] = (lambda cls: lambda c, s: Spec(fn(cls), kw={"a": s.junk, "b": s.junk}, max_kw=2))(cls)

    def sparse_spec(name, diagonal):
        def check(r, call, c):
            first = call.get("mesh")
            n = first.n_vertices if isinstance(first, G.Mesh) else len(first)
            expect(getattr(r, "shape", None) == (n, n) and r.dtype == np.float64, f"{type(r)} {getattr(r, 'shape', '')}")
            values = r.toarray()
            expect(np.isfinite(values).all(), "non-finite entries")
            if diagonal:
                expect((np.diag(values) >= 0).all() and not (values - np.diag(np.diag(values))).any(), "not diagonal >= 0")
            else:
                expect(np.allclose(values.sum(axis=1), 0, atol=1e-8 * max(1.0, abs(values).max())), "L @ ones != 0")

        def spec(c, s):
            V = mesh_V(c, s)
            return Spec(fn(name), [("mesh", s.p(st.sampled_from(c.meshes), V.full))],
                        kw={"F": mesh_F(c, s), "intrinsic_delaunay": s.flag}, check=check,
                        bases=lambda c: [(None, [c.square_V, c.square_F], {}), (None, [c.mesh], {})])
        return spec
    T["cotan_laplacian"] = sparse_spec("cotan_laplacian", False)
    T["mass_matrix"] = sparse_spec("mass_matrix", True)

    # --- geodesics -------------------------------------------------------------------------------
    def check_solver_distance(r, call, c):
        n = call.obj.mesh.n_vertices
        check_distance(r, n)
        src = call.get("source")
        if is_int(src) and 0 <= src < n:
            expect(r[int(src)] == 0, f"d[source] = {r[int(src)]}")

    T["GeodesicSolver"] = lambda c, s: Spec(
        fn("GeodesicSolver"), [("mesh", s.mesh)], kw={"method": s.method},
        check=lambda r, call, c: expect(r.method in ("exact", "heat", "fmm", "dijkstra"), r.method))
    T["GeodesicSolver.distance"] = lambda c, s: Spec(
        obj=lambda c: st.sampled_from(list(c.solvers.values())), attr="distance",
        args=[("source", s.source(c.mesh))], neg=("source",),
        oob={"source": lambda c, call: call.obj.mesh.n_vertices}, check=check_solver_distance,
        known=lambda c: [(c.solvers["exact"], [10**20], {}), (c.solvers["exact"], [-1], {})])

    def check_distances(r, call, c):
        n = call.obj.mesh.n_vertices
        sources = call.get("sources")
        check_matrix(r, (len(sources), n))
        expect(not np.isnan(r).any() and (r >= 0).all(), "NaN or negative distances")
    T["GeodesicSolver.distances"] = lambda c, s: Spec(
        obj=lambda c: st.sampled_from(list(c.solvers.values())), attr="distances",
        args=[("sources", s.p(st.lists(valid_of(s.source(c.mesh)), max_size=4),
                              st.lists(full_of(s.source(c.mesh)), max_size=4)))],
        kw={"threads": s.threads, "progress": s.progress}, neg=("threads", "sources"), check=check_distances)
    T["GeodesicSolver.mesh"] = lambda c, s: Spec(obj=lambda c: st.sampled_from(list(c.solvers.values())),
                                                 attr="mesh", prop=True,
                                                 check=lambda r, call, c: expect(r is c.mesh, repr(r)))
    T["GeodesicSolver.method"] = lambda c, s: Spec(obj=lambda c: st.sampled_from(list(c.solvers.values())),
                                                   attr="method", prop=True,
                                                   check=lambda r, call, c: expect(r in c.solvers, r))
    T["GeodesicSolver.__repr__"] = lambda c, s: Spec(obj=lambda c: st.sampled_from(list(c.solvers.values())),
                                                     attr="__repr__")

    def vertex_bound(pname, mesh_of_call):
        """oob bound of a target (or list of targets) parameter: only for vertex ids (a pair's face may
        exceed the vertex count)."""
        def bound(c, call):
            value = call.get(pname)
            items = list(value) if isinstance(value, (list, tuple, np.ndarray)) and pname.endswith("s") else [value]
            if not items or not all(is_int(v) for v in items):
                raise ValueError("not vertex ids")
            return mesh_of_call(c, call).n_vertices
        return bound

    def check_path(r, mesh):
        expect(isinstance(r, G.GeodesicPath), repr(r))
        k = len(r)
        expect(k >= 1 and r.points.shape == (k, 3) and np.isfinite(r.points).all(), f"points {r.points.shape}")
        expect(r.faces.shape == (k,) and r.faces.dtype == np.int32 and r.faces.min() >= 0
               and r.faces.max() < mesh.n_faces, f"faces {r.faces}")
        expect(r.barycentric.shape == (k, 3) and np.allclose(r.barycentric.sum(axis=1), 1.0), "barycentric")
        expect(math.isfinite(r.length) and r.length >= 0, repr(r.length))

    def check_solver_path(r, call, c):
        check_path(r, call.obj.mesh)
        src, tgt = call.get("source"), call.get("target")
        if call.obj.method == "exact" and is_int(src) and is_int(tgt):
            d = call.obj.distance(src)[int(tgt)]
            expect(r.exact and abs(r.length - d) <= 1e-12 * max(1.0, d), f"length {r.length}, distance {d}")

    T["GeodesicSolver.path"] = lambda c, s: Spec(
        obj=lambda c: st.sampled_from(list(c.solvers.values())), attr="path",
        args=[("source", s.source(c.mesh)), ("target", s.target(c.mesh))], kw={"progress": s.progress},
        neg=("source", "target"),
        oob={"source": lambda c, call: call.obj.mesh.n_vertices,
             "target": vertex_bound("target", lambda c, call: call.obj.mesh)},
        check=check_solver_path)

    def check_solver_paths(r, call, c):
        expect(isinstance(r, list) and len(r) == len(list(call.get("targets"))), repr(r))
        for path in r:
            check_path(path, call.obj.mesh)
    T["GeodesicSolver.paths"] = lambda c, s: Spec(
        obj=lambda c: st.sampled_from(list(c.solvers.values())), attr="paths",
        args=[("source", s.source(c.mesh)),
              ("targets", s.p(st.one_of(st.lists(valid_of(s.target(c.mesh)), max_size=3),
                                        st.builds(lambda xs: np.array(xs, dtype=np.int64),
                                                  st.lists(st.integers(0, c.mesh.n_vertices - 1), max_size=3))),
                              st.lists(full_of(s.target(c.mesh)), max_size=3)))],
        kw={"progress": s.progress}, neg=("source", "targets"),
        oob={"source": lambda c, call: call.obj.mesh.n_vertices,
             "targets": vertex_bound("targets", lambda c, call: call.obj.mesh)},
        check=check_solver_paths)
    T["geodesic_path"] = lambda c, s: Spec(
        fn("geodesic_path"), [("mesh", pick(s, [c.mesh], [None, c.solvers["heat"], "mesh.off", c.patch])),
                              ("a", s.source(c.mesh)), ("b", s.target(c.mesh))],
        kw={"method": s.method, "progress": s.progress}, neg=("a", "b"),
        oob={"a": lambda c, call: call.get("mesh").n_vertices,
             "b": vertex_bound("b", lambda c, call: call.get("mesh"))},
        check=lambda r, call, c: check_path(r, call.get("mesh")))

    def check_path_attr(attr):
        def check(r, call, c):
            path = call.obj
            if attr in ("points", "barycentric"):
                expect(r.shape == (len(path), 3) and r.dtype == np.float64 and not r.flags.writeable, f"{attr} {r.shape}")
            elif attr == "faces":
                expect(r.shape == (len(path),) and r.dtype == np.int32 and not r.flags.writeable, f"faces {r.shape}")
            elif attr == "length":
                expect(math.isfinite(r) and r >= 0, repr(r))
            elif attr == "exact":
                expect(isinstance(r, bool), repr(r))
            elif attr == "source":
                expect(isinstance(r, G.Source) and len(r) == 1, repr(r))
        return check
    for attr in ("barycentric", "exact", "faces", "length", "points", "source", "__len__", "__repr__"):
        T[f"GeodesicPath.{attr}"] = (lambda attr: lambda c, s: Spec(
            obj=lambda c: st.sampled_from(c.geo_paths), attr=attr, prop=not attr.startswith("__"),
            check=check_path_attr(attr)))(attr)
    T["geodesic_distance"] = lambda c, s: Spec(
        fn("geodesic_distance"), [("mesh", pick(s, [c.mesh], [None, c.solvers["heat"], "mesh.off", c.patch])),
                                  ("source", s.source(c.mesh))], kw={"method": s.method},
        neg=("source",), oob={"source": lambda c, call: call.get("mesh").n_vertices},
        check=lambda r, call, c: check_distance(r, call.get("mesh").n_vertices))

    def check_lengths(r, call, c):
        radii = call.get("radii")
        if isinstance(r, tuple):  # components=True (or anything true)
            expect(len(r) == 2 and len(r[1]) == len(r[0]), repr(r))
            r = r[0]
        r = np.asarray(r)
        expect(r.shape == (len(radii),), f"{r.shape} for {len(radii)} radii")
        expect(np.isfinite(r).all() and (r >= 0).all(), f"lengths {r}")
    T["isocontour_lengths"] = lambda c, s: Spec(
        fn("isocontour_lengths"), [("mesh", pick(s, [c.mesh], [c.patch])), ("field", s.field(c.mesh)),
                                   ("radii", s.p(st.lists(st.floats(0, 3), max_size=6).map(sorted),
                                                 full_of(s.floats_list)))],
        kw={"components": s.flag}, check=check_lengths)

    def check_isocontours(r, call, c):
        expect(isinstance(r, list), repr(type(r)))
        for item in r:
            pts = item[0] if isinstance(item, tuple) else item
            expect(isinstance(pts, np.ndarray) and pts.ndim == 2 and pts.shape[1] == 3 and np.isfinite(pts).all(),
                   f"component {getattr(pts, 'shape', pts)}")
    T["isocontours"] = lambda c, s: Spec(
        fn("isocontours"), [("mesh", pick(s, [c.mesh], [c.patch])), ("field", s.field(c.mesh)),
                            ("radius", s.real(0, 3))],
        kw={"closed": s.flag}, check=check_isocontours)

    def check_spectrum(r, call, c):
        values, vectors, mass = r
        k = call.get("count", 300)
        n = call.get("mesh").n_vertices
        values = np.asarray(values)
        expect(values.ndim == 1 and values.shape[0] <= k and (np.diff(values) >= -1e-9).all(), f"eigenvalues {values}")
        expect(np.asarray(vectors).shape == (n, values.shape[0]), f"eigenvectors {np.asarray(vectors).shape}")
        expect(np.asarray(mass).shape[0] == n, "mass")
    T["laplacian_spectrum"] = lambda c, s: Spec(
        fn("laplacian_spectrum"), [("mesh", s.mesh)], kw={"count": s.count(1, 40, alloc=[10**9]), "unit_area": s.flag},
        neg=("count",), check=check_spectrum)

    # --- signatures ------------------------------------------------------------------------------
    sig_kw = lambda s: {  # noqa: E731
        "samples": s.count(1, 40, alloc=[10**9, 2**31 - 1]), "ls": s.real(0.5, 4), "sampling": s.sampling,
        "normalized": s.flag, "cone_radius": s.real(0, 3)}
    T["signature"] = lambda c, s: Spec(
        fn("signature"), [("mesh", s.mesh_or_solver), ("source", s.source(c.mesh))],
        kw={**sig_kw(s), "field": s.field(c.mesh), "components": s.flag, "method": s.method,
            "cone_angle": s.real(0, 10)},
        neg=("samples", "source"), oob={"source": lambda c, call: n_of(call.get("mesh"))},
        check=lambda r, call, c: check_signature(r, call.get("samples"), call.get("normalized")))

    def check_radii(r, call, c):
        samples = call.get("samples", 100)
        expect(isinstance(r, np.ndarray) and r.dtype == np.float64, repr(r))
        expect(r.shape == (samples,) if is_int(samples) else r.ndim == 1, f"shape {r.shape} for samples {samples}")
        expect(np.isfinite(r).all() and (r >= 0).all() and (np.diff(r) >= 0).all(), f"radii not finite ascending >= 0: {r}")
    T["signature_radii"] = lambda c, s: Spec(fn("signature_radii"), [("dmax", s.real(0, 10))], kw=sig_kw(s),
                                             neg=("samples",), check=check_radii)
    for attr in ("components", "dmax", "lengths", "radii", "__len__", "__repr__"):
        T[f"Signature.{attr}"] = (lambda attr: lambda c, s: Spec(
            obj=lambda c: st.sampled_from(c.signatures), attr=attr, prop=not attr.startswith("__"),
            check=lambda r, call, c: check_signature(call.obj)))(attr)

    def check_sigdist(r, call, c):
        expect(isinstance(r, float), repr(r))
        expect(math.isfinite(r) and r >= 0, f"D_GICS {r}")
    T["signature_distance"] = lambda c, s: Spec(
        fn("signature_distance"), [("x", s.signature), ("y", s.signature)],
        kw={"matching": pick(s, ["absolute"], ["relative", "", "foo"]), "directed": s.flag}, check=check_sigdist)
    sig_lists = lambda c, s: s.p(st.lists(st.sampled_from(c.signatures), max_size=3),  # noqa: E731
                                 st.sampled_from([[c.signatures[0], 3], [None], BadIter(), (x for x in c.signatures[:2]),
                                                  (c.signatures[0],)]))

    def check_sigmatrix(r, call, c):
        a, b = call.get("a"), call.get("b")
        if isinstance(a, (list, tuple)) and isinstance(b, (list, tuple)):
            check_matrix(r, (len(a), len(b)))
        expect(np.isfinite(r).all() and (r >= 0).all(), "D_GICS not finite >= 0")
    T["signature_distance_matrix"] = lambda c, s: Spec(
        fn("signature_distance_matrix"), [("a", sig_lists(c, s)), ("b", sig_lists(c, s))], check=check_sigmatrix)
    T["curve_signatures"] = lambda c, s: Spec(
        fn("curve_signatures"),
        [("mesh", pick(s, [c.torus, c.torus_solver], [c.mesh, None])),
         ("curves", s.p(st.lists(st.sampled_from(c.curves), max_size=3),
                        st.sampled_from([[c.crest[0], 3], [None], BadIter(), [G.vertex(0)], (x for x in c.curves[:1]),
                                         [c.sources[mesh_key(c.mesh)][2]]])))],
        kw={**sig_kw(s), "method": s.fast_method, "progress": s.progress}, neg=("samples",),
        check=lambda r, call, c: [check_signature(x, call.get("samples")) for x in r])

    def check_descriptors_call(r, call, c):
        check_descriptors(r, call.get("samples"))
        v = call.get("vertices")
        expect(len(r) == len(set(int_values(v))) if v is not None else len(r) == n_of(call.get("mesh")),
               f"{len(r)} rows for vertices {show(v, c.names)}")
    T["descriptors"] = lambda c, s: Spec(
        fn("descriptors"), [("mesh", s.fast_mesh_or_solver)],
        kw={**sig_kw(s), "vertices": s.vertices(c.patch, 3), "method": s.fast_method, "threads": s.threads,
            "batch": s.count(1, 8), "cache_dir": s.cache_dir, "progress": s.progress},
        neg=("samples", "threads", "batch", "vertices"), oob={"vertices": lambda c, call: n_of(call.get("mesh"))},
        check=check_descriptors_call,
        known=lambda c: [(None, [c.mesh], {"vertices": [10, 20], "threads": -1}), (None, [c.patch], {"samples": 10**9})])
    for attr in ("dmax", "lengths", "mesh_checksum", "method", "options", "unit_radii", "vertices",
                 "__len__", "__repr__"):
        T[f"Descriptors.{attr}"] = (lambda attr: lambda c, s: Spec(
            obj=lambda c: st.sampled_from(c.descriptor_sets), attr=attr, prop=not attr.startswith("__"),
            check=lambda r, call, c: check_descriptors(call.obj)))(attr)

    def check_row_signature(r, call, c):
        d, row = call.obj, call.get("row")
        check_signature(r, d.lengths.shape[1])
        expect(is_int(row) and -len(d) <= row < len(d), f"row {show(row)} of {len(d)} accepted")
        expect(np.array_equal(np.asarray(r.lengths, np.float32), d.lengths[int(row)]),
               f"row {row}: lengths are not lengths[{row}]")
        expect(np.isclose(r.dmax, np.asarray(d.dmax)[int(row)]), f"row {row}: d_max {r.dmax}, not dmax[{row}]")
    T["Descriptors.signature"] = lambda c, s: Spec(
        obj=lambda c: st.sampled_from(c.descriptor_sets), attr="signature",
        args=[("row", s.p(st.integers(0, 1), st.one_of(st.integers(-3, 3),
                                                        st.sampled_from([162, 163, 10**7, -163, -10**7]))))],
        check=check_row_signature,
        known=lambda c: [(c.descriptor_sets[1], [10**7], {}), (c.descriptor_sets[0], [-1], {}),
                         (c.descriptor_sets[0], [10**7], {})])
    T["Descriptors.save"] = lambda c, s: Spec(obj=lambda c: st.sampled_from(c.descriptor_sets), attr="save",
                                              args=[("path", s.write_path("out_desc.npy", pathlib.Path("out_desc2.npy")))])
    T["load_descriptors"] = lambda c, s: Spec(fn("load_descriptors"), [("path", s.read_path("desc.npy", "pair.npy"))],
                                              check=lambda r, call, c: check_descriptors(r))
    T["merge_descriptors"] = lambda c, s: Spec(
        fn("merge_descriptors"),
        [("parts", s.p(st.sampled_from([c.parts, c.parts[::-1], c.parts[:1], tuple(c.parts)]),
                       st.one_of(st.lists(st.sampled_from(c.parts + c.descriptor_sets), max_size=3),
                                 st.sampled_from([[c.parts[0], None], [], BadIter(), (x for x in c.parts),
                                                  [c.parts[0], c.parts[0]]]))))],
        check=lambda r, call, c: check_descriptors(r))

    def check_distance_map(r, call, c):
        target = call.get("target")
        check_matrix(r, (len(target),))
        expect(not np.isnan(r).any() and (r >= 0).all(), "NaN or negative D_GICS")
    T["distance_map"] = lambda c, s: Spec(fn("distance_map"), [("source", s.signature), ("target", s.descriptors)],
                                          check=check_distance_map,
                                          bases=lambda c: [(None, [c.signatures[0], c.descriptor_sets[0]], {})])

    # --- descriptors (WKS, HKS, ...) -------------------------------------------------------------
    def rows_spec(name, dims):
        def spec(c, s):
            def check(r, call, c):
                n = n_of(call.get("mesh"))
                check_rows(r, n_rows(call.get("vertices"), n), dims)
            return Spec(fn(name), [("mesh", s.fast_mesh_or_solver)],
                        kw={"vertices": s.vertices(c.patch, 3), "method": s.fast_method, "threads": s.threads,
                            "progress": s.progress},
                        neg=("threads", "vertices"), oob={"vertices": lambda c, call: n_of(call.get("mesh"))},
                        check=check)
        return spec
    T["hks"], T["wks"] = rows_spec("hks", 100), rows_spec("wks", 100)
    T["hog"], T["tevs"] = rows_spec("hog", 100), rows_spec("tevs", 16)
    is_descriptor = lambda r, call, c: expect(isinstance(r, G.Descriptor) and r.dimensions > 0, repr(r))  # noqa: E731
    T["GICS"] = lambda c, s: Spec(fn("GICS"), kw=sig_kw(s), neg=("samples",), max_kw=5, check=is_descriptor)
    T["HKS"] = lambda c, s: Spec(fn("HKS"), kw={"eigenpairs": s.count(1, 50), "times": s.count(1, 50)},
                                 neg=("eigenpairs", "times"), check=is_descriptor)
    T["WKS"] = lambda c, s: Spec(fn("WKS"), kw={"eigenpairs": s.count(1, 50), "energies": s.count(1, 50),
                                                "variance": s.real(0.5, 10)},
                                 neg=("eigenpairs", "energies"), check=is_descriptor)
    T["HOG"] = lambda c, s: Spec(fn("HOG"), kw={"bins": s.count(1, 50)}, neg=("bins",), check=is_descriptor)
    T["Tevs"] = lambda c, s: Spec(fn("Tevs"), kw={"radii": s.count(1, 20), "radius_fraction": s.real(0.01, 0.5),
                                                  "radius": s.real(0, 2)}, neg=("radii",), check=is_descriptor)
    T["make_descriptor"] = lambda c, s: Spec(
        fn("make_descriptor"),
        [("name", pick(s, ["wks", "hks", "hog", "tevs", "gics", "gics:x2", "gics:x4r"],
                       ["gics:pow:3", "gics:", "gics:x9", "WKS", "", "gics:pow:nan", "gics:pow:-1", "gics:pow:1e999",
                        "nonsense", "wks\x00"]))],
        check=is_descriptor)

    def check_compute(r, call, c):
        check_rows(r, n_rows(call.get("vertices"), n_of(call.get("mesh"))), call.obj.dimensions)
    T["Descriptor.compute"] = lambda c, s: Spec(
        obj=lambda c: st.sampled_from(c.descriptor_objects + c.extreme_descriptors), attr="compute",
        args=[("mesh", s.fast_mesh_or_solver)],
        kw={"vertices": s.vertices(c.patch, 3), "method": s.fast_method, "threads": s.threads, "progress": s.progress},
        neg=("threads", "vertices"), oob={"vertices": lambda c, call: n_of(call.get("mesh"))}, check=check_compute)
    T["Descriptor.distance"] = lambda c, s: Spec(
        obj=lambda c: st.sampled_from(c.small_descriptors), attr="distance",
        args=[("a", s.p(st.sampled_from(c.rows_by_dims))), ("b", s.p(st.sampled_from(c.rows_by_dims)))],
        check=lambda r, call, c: expect(isinstance(r, float) and (math.isnan(r) or r >= 0), repr(r)),
        bases=lambda c: [(d, [np.zeros(d.dimensions, np.float32), np.ones(d.dimensions, np.float32)], {})
                         for d in c.small_descriptors[:3]])
    for attr in ("dimensions", "name", "__repr__"):
        T[f"Descriptor.{attr}"] = (lambda attr: lambda c, s: Spec(
            obj=lambda c: st.sampled_from(c.descriptor_objects + c.extreme_descriptors), attr=attr,
            prop=not attr.startswith("__")))(attr)

    # --- sampled targets -------------------------------------------------------------------------
    T["SampledTarget"] = lambda c, s: Spec(
        fn("SampledTarget"), [("mesh", s.fast_mesh_or_solver)],
        kw={"samples": s.count(1, 30, alloc=[10**9]), "neighbours": s.count(1, 5, alloc=[10**9]),
            "refine": s.count(0, 8), "refine_vertices": s.count(0, 64), "descent_steps": s.count(0, 8),
            "descent_starts": s.count(0, 4), "n": s.count(1, 32, alloc=[10**9]), "ls": s.real(0.5, 4),
            "sampling": s.sampling, "normalized": s.flag, "cone_radius": s.real(0, 3), "method": s.fast_method,
            "threads": s.threads, "cache_dir": s.cache_dir, "progress": s.progress},
        neg=("samples", "neighbours", "refine", "refine_vertices", "descent_steps", "descent_starts", "n", "threads"),
        check=lambda r, call, c: expect(np.asarray(r.nearest).shape[0] == n_of(call.get("mesh")), "nearest"),
        weight=0.6)
    T["SampledTarget.distance_map"] = lambda c, s: Spec(
        obj=lambda c: st.sampled_from(c.sampled_targets), attr="distance_map", args=[("signature", s.signature)],
        kw={"progress": s.progress}, check=lambda r, call, c: check_distance(r, c.mesh.n_vertices),
        bases=lambda c: [(c.sampled_targets[0], [c.signatures[1]], {}), (c.sampled_targets[1], [c.signatures[0]], {})])
    for attr in ("nearest", "samples", "__repr__"):
        T[f"SampledTarget.{attr}"] = (lambda attr: lambda c, s: Spec(
            obj=lambda c: st.sampled_from(c.sampled_targets), attr=attr, prop=not attr.startswith("__")))(attr)

    # --- evaluation ------------------------------------------------------------------------------
    def ids_array(c, s, n):
        good = [(np.arange(n), f"np.arange({n})"), (np.arange(n)[::-1].copy(), f"np.arange({n})[::-1]"),
                (noncontig(np.arange(n)), f"noncontig(np.arange({n}))"),
                (np.arange(n, dtype=np.uint64), f"np.arange({n}, dtype=uint64)"), (np.arange(n)[:5], "np.arange(5)")]
        bad = [(np.arange(n).astype(np.float64), f"np.arange({n}.0)"),
               (np.arange(n).reshape(1, -1), f"np.arange({n}).reshape(1, -1)"), (np.zeros(0, int), "np.zeros(0, int)"),
               (np.full(n, -1), f"np.full({n}, -1)"), (np.full(n, n), f"np.full({n}, {n})"),
               (np.full(n, 2**40), f"np.full({n}, 2**40)"), (np.arange(n)[:-1], f"np.arange({n - 1})")]
        named = lambda pairs: st.sampled_from([c.name(v, text) for v, text in pairs])  # noqa: E731
        return s.p(st.one_of(named(good), st.lists(st.integers(0, n - 1), min_size=1, max_size=5)),
                   st.one_of(named(bad), st.lists(st.integers(-1, n), max_size=5)))
    T["Correspondence"] = lambda c, s: Spec(
        fn("Correspondence"), [("reference", ids_array(c, s, 8)), ("target", ids_array(c, s, 8))],
        kw={"symmetric": ids_array(c, s, 8)}, neg=("reference", "target", "symmetric"),
        check=lambda r, call, c: expect(len(r.reference) == len(r.target) == len(r), repr(r)),
        bases=lambda c: [(None, [[0, 1, 2], [2, 1, 0]], {"symmetric": [0, 1, 2]})])
    for attr in ("reference", "target", "symmetric"):
        T[f"Correspondence.{attr}"] = (lambda attr: lambda c, s: Spec(
            obj=lambda c: st.sampled_from(c.correspondences), attr=attr, prop=True,
            check=lambda r, call, c: expect(np.asarray(r).ndim == 1 and (np.asarray(r) >= 0).all(), show(r))))(attr)
    T["Correspondence.__len__"] = lambda c, s: Spec(obj=lambda c: st.sampled_from(c.correspondences), attr="__len__")

    def check_subsample(r, call, c):
        count = call.get("count")
        expect(isinstance(r, G.Correspondence), repr(r))
        if is_int(count):
            expect(len(r) <= min(count, len(call.obj)), f"{len(r)} pairs for count {count}")
    T["Correspondence.subsample"] = lambda c, s: Spec(
        obj=lambda c: st.sampled_from(c.correspondences), attr="subsample", args=[("count", s.count(1, 200))],
        neg=("count",), check=check_subsample,
        known=lambda c: [(c.correspondences[4], [-1], {}), (c.correspondences[0], [0], {})])
    T["Correspondence.with_symmetry"] = lambda c, s: Spec(
        obj=lambda c: st.sampled_from(c.correspondences[:2] + c.correspondences[4:]), attr="with_symmetry",
        args=[("target_self_map", ids_array(c, s, 162))], neg=("target_self_map",),
        check=lambda r, call, c: expect(len(r.symmetric) == len(r), repr(r)),
        bases=lambda c: [(c.correspondences[0], [np.arange(162)], {})])
    T["identity_correspondence"] = lambda c, s: Spec(
        fn("identity_correspondence"),
        [("reference_vertices", s.count(1, 200, alloc=[10**10, 2**40])),
         ("target_vertices", s.count(1, 200, alloc=[10**10, 2**40]))],
        neg=("reference_vertices", "target_vertices"),
        check=lambda r, call, c: expect(len(r) == min(call.args), f"{len(r)} pairs"))
    T["read_vts"] = lambda c, s: Spec(
        fn("read_vts"), [("path", s.read_path("ok.vts")), ("n_vertices", s.count(4, 200))], neg=("n_vertices",),
        check=lambda r, call, c: expect(r.dtype == np.int32 and r.ndim == 1 and (r >= 0).all()
                                        and (r < call.get("n_vertices")).all(), show(r)))
    T["read_vts_correspondence"] = lambda c, s: Spec(
        fn("read_vts_correspondence"),
        [("reference", s.read_path("ok.vts")), ("reference_vertices", s.count(4, 200)), ("target", s.read_path("ok.vts")),
         ("target_vertices", s.count(4, 200))], kw={"target_sym": s.read_path("ok.vts")},
        neg=("reference_vertices", "target_vertices"),
        check=lambda r, call, c: expect(len(r.reference) == len(r.target) == len(r), repr(r)))
    eval_kw = lambda s: {  # noqa: E731
        "method": s.fast_method, "negatives": s.count(0, 20, alloc=[10**10]),
        "negative_min_distance": s.real(0, 0.5), "seed": s.count(0, 5), "threads": s.threads, "progress": s.progress}
    steps = lambda s: s.p(st.sampled_from([0.005, 0.1]), [1e-300, 5e-324, 0.0, -0.1, nan, inf, 1e-9])  # noqa: E731

    def check_eval(r, call, c):
        expect(isinstance(r, dict) and {"queries", "plain", "symmetric"} <= set(r), repr(r)[:200])
    small = lambda c, s: pick(s, c.small_descriptors[:1], c.small_descriptors[1:] + [c.descriptor_sets[0]])  # noqa: E731
    same_mesh = lambda c, s: pick(s, [c.mesh, c.solvers["heat"]], [c.patch, None])  # noqa: E731
    T["evaluate"] = lambda c, s: Spec(
        fn("evaluate"), [("descriptor", small(c, s)), ("reference", same_mesh(c, s)), ("target", same_mesh(c, s)),
                         ("correspondence", pick(s, c.correspondences[:2], c.correspondences[2:]))],
        kw={**eval_kw(s), "reference_rows": pick(s, [None, c.ref_rows], c.row_arrays),
            "target_rows": pick(s, [None, c.rows], c.row_arrays), "cmc_ranks": s.count(1, 50, alloc=[10**10]),
            "princeton_max": s.real(0, 1), "princeton_step": steps(s)},
        neg=("negatives", "threads", "cmc_ranks"), check=check_eval, weight=0.6)

    def check_records(r, call, c):
        expect(isinstance(r, dict) and {"first", "rank", "error"} <= set(r), repr(r)[:200])
        first = call.get("first", 0)
        expect(r["first"] == first, f"first {r['first']} for first={first}")
    T["evaluate_queries"] = lambda c, s: Spec(
        fn("evaluate_queries"),
        [("descriptor", small(c, s)), ("target", same_mesh(c, s)),
         ("correspondence", pick(s, c.correspondences[:2], c.correspondences[2:])),
         ("reference_rows", pick(s, [c.ref_rows], c.row_arrays)), ("target_rows", pick(s, [c.rows], c.row_arrays))],
        kw={**eval_kw(s), "first": s.count(0, 9), "last": s.p(st.one_of(st.none(), st.integers(1, 10)), [-1, -2, 11, 2**63])},
        neg=("negatives", "threads", "first", "last"), check=check_records, weight=0.8)
    T["summarize_queries"] = lambda c, s: Spec(
        fn("summarize_queries"),
        [("records", pick(s, c.record_variants[:2], c.record_variants[2:]))],
        req={"target_vertices": s.count(1, 200)},
        kw={"cmc_ranks": s.count(1, 50, alloc=[10**10]), "princeton_max": s.real(0, 1), "princeton_step": steps(s)},
        neg=("target_vertices", "cmc_ranks"), check=check_eval)
    T["princeton_curve"] = lambda c, s: Spec(
        fn("princeton_curve"), [("errors", s.floats_list)],
        kw={"max_radius": s.real(0, 1), "step": steps(s)},
        check=lambda r, call, c: expect(isinstance(r, dict) and len(r["radii"]) == len(r["fraction"]), repr(r)[:200]))
    T["roc_curve"] = lambda c, s: Spec(
        fn("roc_curve"), [("positives", s.floats_list), ("negatives", s.floats_list)],
        check=lambda r, call, c: expect(isinstance(r, dict) and len(r["tpr"]) == len(r["fpr"]), repr(r)[:200]))
    T["stability"] = lambda c, s: Spec(
        fn("stability"),
        [("descriptor", small(c, s)), ("high", pick(s, [c.mesh, c.solvers["heat"]], [c.patch])),
         ("low", pick(s, [c.decimated], [c.mesh, c.patch])),
         ("counterpart", pick(s, [c.decimated_map, c.decimated_map.astype(np.int64), noncontig(c.decimated_map),
                                  c.decimated_map.tolist()],
                              [c.decimated_map[:-1], np.full(len(c.decimated_map), -1),
                               np.full(len(c.decimated_map), 162), c.decimated_map.astype(float), np.arange(162),
                               c.decimated_map.reshape(1, -1)]))],
        kw={"method": s.fast_method, "threads": s.threads, "progress": s.progress}, neg=("threads", "counterpart"),
        check=lambda r, call, c: expect(isinstance(r, dict) and np.asarray(r["distance"]).shape
                                        == (n_of(call.get("low")),), repr(r)[:200]))

    # --- applications ----------------------------------------------------------------------------
    T["compatibility_matrix"] = lambda c, s: Spec(
        fn("compatibility_matrix"), [("a", pick(s, [c.patch, c.torus], [None, c.solvers["heat"]])),
                                     ("b", pick(s, [c.patch, c.torus], [None]))],
        kw={**sig_kw(s), "kind": pick(s, ["gics", "wks"], ["hks", "", "magic"]),
            "method": s.fast_method, "threads": s.threads, "progress": s.progress},
        neg=("samples", "threads"),
        check=lambda r, call, c: check_matrix(r, (call.get("a").n_vertices, call.get("b").n_vertices)))

    def check_soft_map(r, call, c):
        pr = np.asarray(r["probabilities"])
        shape = (call.get("a").n_vertices, call.get("b").n_vertices)
        expect(pr.shape == shape, f"probabilities {pr.shape}, expected {shape}")
        expect(np.isfinite(pr).all(), "non-finite probabilities")
    T["soft_map"] = lambda c, s: Spec(
        fn("soft_map"), [("a", pick(s, [c.patch], [c.torus, None])), ("b", pick(s, [c.patch], [c.torus])),
                         ("compatibility", pick(s, c.compat_variants[:4], c.compat_variants[4:]))],
        kw={"gamma": s.real(0.01, 1), "t_factor": s.real(0.1, 3), "max_iterations": s.count(1, 50),
            "tolerance": s.real(1e-9, 1), "landmarks": pick(s, [[], [(0, 0)], [(0, 44)]],
                                                            [[(-1, 0)], [(0, 10**20)], [(45, 0)], [(0,)], [[0, 1]], [(0.5, 1)]]),
            "landmark_weight": s.real(0, 10), "max_vertices": s.count(45, 3000), "progress": s.progress},
        neg=("max_iterations", "max_vertices"), check=check_soft_map)

    def check_render(r, call, c):
        size = call.get("size", (1280, 720))
        expect(isinstance(r, np.ndarray) and r.dtype == np.uint8 and r.ndim == 3 and r.shape[2] == 4,
               f"{type(r)} {getattr(r, 'shape', '')}")
        if isinstance(size, tuple) and len(size) == 2 and all(is_int(x) for x in size):
            expect(r.shape[:2] == (size[1], size[0]), f"shape {r.shape} for size {size}")
    T["render"] = lambda c, s: Spec(
        fn("render"), [("meshes", pick(s, [c.patch, [c.patch], [c.patch, c.torus], (c.torus,)], [[], [c.patch, None]]))],
        req={"size": pick(s, [(32, 24), (16, 16), (1, 1)],
                          [(0, 0), (-1, 10), (10**5, 10**5), (2**31, 1), (10**20, 1), (32,), (32, 24, 3), "32x24", (32.5, 24)]),
             "method": pick(s, ["heat", "dijkstra"], ["magic"]), "cache_dir": pick(s, [None, "render_cache"], [True])},
        kw={"source": s.source(c.patch), "names": pick(s, [["a"]], [["a", "b"], [], [None]]),
            "scalars": pick(s, [[np.zeros(c.patch.n_vertices)]],
                            [[np.full(c.patch.n_vertices, nan)], [np.zeros(3)], [np.zeros((c.patch.n_vertices, 2))], []]),
            "show": pick(s, [["field"], ["isolines", "wireframe"]], [["nonsense"], [], "field"]),
            "supersample": s.count(1, 2), "scale": pick(s, ["auto", 1.0], [0.0, -1.0, nan, 1e9]),
            "transparent": s.flag, "overlays": s.flag, "view": pick(s, ["", "front", "top"], ["sideways"]),
            "camera": pick(s, [None, (30.0, 20.0, 3.0)], [(nan, 0, 0), (0, 0, 0), (0, 0, -1), (1, 2)]),
            "orthographic": s.flag, "colormap": pick(s, ["viridis", "magma"], ["", "nope"]),
            "range": pick(s, [None, (0.0, 1.0)], [(1.0, 0.0), (nan, 1), (0, 0), (0,)]),
            "up": pick(s, ["auto", "+y", "-z"], ["y", "sideways"]),
            "isolines": s.count(0, 20), "line_width": s.real(0.5, 10), "flat": s.flag,
            "columns": s.count(0, 3), "own_scale": s.flag, "best": s.count(0, 3),
            "samples": s.count(1, 40, alloc=[10**9]), "sampling": s.sampling,
            "map_samples": pick(s, ["auto", "all", 10], [0, -1, 10**20, "some"]),
            "gl": pick(s, ["auto"], ["egl", "osmesa", "nonsense"]), "progress": s.progress},
        neg=("supersample", "isolines", "columns", "best", "samples"), check=check_render, weight=0.3, max_kw=2,
        probe_kw=("supersample", "columns", "best", "samples", "map_samples", "camera", "scale", "source"))

    def plot(signature, *args, **kwargs):
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        try:
            return gics.plot_signature(signature, *args, **kwargs)
        finally:
            plt.close("all")
    T["plot_signature"] = lambda c, s: Spec(
        lambda c: plot, [("signature", s.signature)],
        kw={"ax": s.p(st.none()), "label": pick(s, ["x", "", None]), "normalized": pick(s, [None, True, False])},
        weight=0.4)
    return T


TABLE_NAMES = None


def table_names():
    global TABLE_NAMES
    if TABLE_NAMES is None:
        TABLE_NAMES = sorted(build_table())
    return TABLE_NAMES


# --- the worker ---------------------------------------------------------------------------------


class Fixtures:
    """The worker's small meshes and objects (all in its working directory). Reproducers name them:
    mesh = procedural.icosphere(1, 2) (162 vertices), patch = plane_patch(2, 1, 8, 4) (45, with a
    boundary), torus = torus(2, 0.6, 16, 8) (128), solver_<method> on mesh, ..."""

    def __init__(self):
        P = gics.procedural
        self.names, self.keep = {}, []
        name = self.name
        self.mesh = name(P.icosphere(1.0, 2), "mesh")
        self.patch = name(P.plane_patch(2.0, 1.0, 8, 4), "patch")
        self.torus = name(P.torus(2.0, 0.6, 16, 8), "torus")
        self.meshes = [self.mesh, self.patch, self.torus]
        self.solvers = {m: name(gics.GeodesicSolver(self.mesh, m), f"solver_{m}")
                        for m in ("exact", "heat", "fmm", "dijkstra")}
        self.patch_solver = name(gics.GeodesicSolver(self.patch, "heat"), "patch_solver")
        self.torus_solver = name(gics.GeodesicSolver(self.torus, "heat"), "torus_solver")
        self.square_V = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0]], dtype=np.float64)
        self.square_F = np.array([[0, 1, 2], [1, 3, 2]], dtype=np.int64)
        self.fields = {}
        for m in self.meshes:
            self.fields[id(m)] = name(gics.geodesic_distance(m, 0, "heat"), f"field_of_{self.names[id(m)]}")
        e = [int(x) for x in self.mesh.E[0]]
        self.polyline_ids = e
        self.sources = {}
        for m in self.meshes:
            a, b = (int(x) for x in m.E[0])
            label = self.names[id(m)]
            self.sources[id(m)] = [name(gics.vertex(1), "vertex(1)"),
                                   name(gics.surface_point(3, [0.2, 0.3]), "surface_point(3, [0.2, 0.3])"),
                                   name(gics.polyline([a, b], m), f"polyline([{a}, {b}], {label})"),
                                    name(gics.vertex(0) | gics.vertex(5), "vertex(0) | vertex(5)")]
        self.surface_points = [name(gics.SurfacePoint(0, [0.2, 0.3, 0.5]), "SurfacePoint(0, [0.2, 0.3, 0.5])"),
                               name(gics.SurfacePoint(7, [1, 0]), "SurfacePoint(7, [1, 0])")]
        self.crest = [name(x, f"crest[{i}]") for i, x in enumerate(gics.crest_lines(self.torus, threshold=0.0))]
        assert self.crest, "no crest line on the torus"
        self.curves = [self.crest[0], name(self.crest[0].source, "crest[0].source"),
                       name(gics.polyline([int(x) for x in self.torus.E[0]], self.torus), "torus_polyline")]
        self.all_sources = self.sources[id(self.mesh)] + [self.curves[1]]
        self.geo_paths = [name(gics.geodesic_path(self.mesh, 0, 100), "geodesic_path(mesh, 0, 100)"),
                          name(self.patch_solver.path(3, (7, [0.2, 0.3])), "patch_solver.path(3, (7, [0.2, 0.3]))"),
                          name(self.solvers["exact"].path(5, 5), "solver_exact.path(5, 5)")]
        self.signatures = [
            name(gics.signature(self.mesh, 0, samples=16), "signature(mesh, 0, samples=16)"),
            name(gics.signature(self.solvers["heat"], 5), "signature(solver_heat, 5)"),
            name(gics.signature(self.patch, 3, samples=16, normalized=True), "signature(patch, 3, samples=16, normalized=True)"),
            name(gics.signature(self.mesh, field=self.fields[id(self.mesh)], samples=8),
                 "signature(mesh, field=field_of_mesh, samples=8)"),
            name(gics.signature(self.torus_solver, 2, samples=1), "signature(torus_solver, 2, samples=1)"),
        ]
        self.descriptor_sets = [
            name(gics.descriptors(self.mesh, samples=16), "descriptors(mesh, samples=16)"),
            name(gics.descriptors(self.mesh, [10, 20]), "descriptors(mesh, [10, 20])"),
            name(gics.descriptors(self.patch, samples=16, normalized=True), "descriptors(patch, samples=16, normalized=True)"),
            name(gics.descriptors(self.mesh, [3], samples=1, method="exact"),
                 "descriptors(mesh, [3], samples=1, method='exact')"),
        ]
        self.parts = [name(gics.descriptors(self.mesh, list(range(a, b)), samples=16),
                           f"descriptors(mesh, range({a}, {b}), samples=16)") for a, b in ((0, 81), (81, 162))]
        everything = gics.identity_correspondence(162, 162)
        self.correspondences = [
            name(everything.subsample(10), "identity_correspondence(162, 162).subsample(10)"),
            name(everything.subsample(10).with_symmetry(np.arange(162)),
                 "identity_correspondence(162, 162).subsample(10).with_symmetry(np.arange(162))"),
            name(gics.identity_correspondence(45, 45).subsample(5), "identity_correspondence(45, 45).subsample(5)"),
            name(gics.Correspondence([], []), "Correspondence([], [])"),
            name(everything, "identity_correspondence(162, 162)"),
        ]
        self.small_descriptors = [name(gics.HKS(eigenpairs=20, times=10), "HKS(eigenpairs=20, times=10)"),
                                  name(gics.HOG(bins=8), "HOG(bins=8)"), name(gics.Tevs(radii=4), "Tevs(radii=4)"),
                                  name(gics.GICS(samples=8), "GICS(samples=8)"),
                                  name(gics.WKS(eigenpairs=20, energies=10), "WKS(eigenpairs=20, energies=10)")]
        self.descriptor_objects = self.small_descriptors + [
            name(gics.make_descriptor(n), f"make_descriptor({n!r})") for n in ("wks", "hks", "hog", "tevs", "gics", "gics:x2")]
        # Descriptors whose rows would take gigabytes or whose options exceed the mesh: compute() must
        # refuse them (a memory check), not allocate.
        self.extreme_descriptors = []
        for text in ("HOG(bins=10**8)", "WKS(energies=10**8)", "HKS(eigenpairs=10**6)", "HKS(times=10**8)",
                     "GICS(samples=10**8)", "Tevs(radii=10**8)", "Tevs(radius=1e300)", "WKS(variance=-1.0)"):
            try:
                self.extreme_descriptors.append(name(eval("gics." + text), text))  # noqa: S307
            except (gics.Error, TypeError):
                pass
        hks = self.small_descriptors[0]
        rows = hks.compute(self.mesh)
        self.rows = name(rows, "hks_rows")
        ref_rows = self.ref_rows = name(rows[self.correspondences[0].reference],
                                        "hks_rows[identity_correspondence(162, 162).subsample(10).reference]")
        self.row_arrays = [self.rows, ref_rows, name(rows.astype(np.float64), "hks_rows.astype(float64)"),
                           name(np.asfortranarray(rows), "np.asfortranarray(hks_rows)"),
                           name(noncontig(rows), "noncontig(hks_rows)"), name(rows[:, :3].copy(), "hks_rows[:, :3]"),
                           name(np.full_like(rows, nan), "np.full_like(hks_rows, nan)"), name(rows[0], "hks_rows[0]"),
                           name(np.zeros((0, rows.shape[1]), np.float32), "np.zeros((0, 10), float32)")]
        self.rows_by_dims = [name(np.zeros(d.dimensions, np.float32), f"np.zeros({d.dimensions}, float32)")
                             for d in self.descriptor_objects] + [
            name(np.full(10, nan, np.float32), "np.full(10, nan, float32)"),
            name(np.zeros(0, np.float32), "np.zeros(0, float32)"), name(np.ones(101, np.float32), "np.ones(101, float32)"),
            name(noncontig(np.ones(10, np.float32)), "noncontig(np.ones(10, float32))"),
            name(np.ones((2, 10), np.float32), "np.ones((2, 10), float32)"),
            name(np.ones(10, np.float64), "np.ones(10, float64)")]
        records = gics.evaluate_queries(hks, self.mesh, self.correspondences[0], ref_rows, rows)
        self.records = name(records, "records")
        broken = dict(records)
        broken["rank"] = records["rank"][:-1]
        shifted = dict(records, first=5)
        wrong_dtype = {k: (np.asarray(v, np.float64) if isinstance(v, np.ndarray) else v) for k, v in records.items()}
        missing = {k: v for k, v in records.items() if k != "error"}
        negative = dict(records, rank=np.full_like(records["rank"], -1),
                        negative_counts=np.full_like(records["negative_counts"], -5))
        huge = dict(records, negative_counts=np.full_like(records["negative_counts"], 2**30))
        self.record_variants = [self.records, name([records], "[records]"), name(broken, "records with rank[:-1]"),
                                name(shifted, "dict(records, first=5)"), name(wrong_dtype, "records as float64"),
                                name(missing, "records without error"), name(negative, "records with negative ranks and counts"),
                                name(huge, "records with negative_counts 2**30"), name([records, records], "[records, records]"),
                                name([], "[]")]
        self.decimated, dmap = gics.decimate(self.mesh, 60)
        name(self.decimated, "decimated")
        self.decimated_map = name(np.asarray(dmap), "decimated_map")
        self.sampled_targets = [name(gics.SampledTarget(self.mesh, samples=24), "SampledTarget(mesh, samples=24)"),
                                name(gics.SampledTarget(self.solvers["heat"], samples=8, n=16, refine=0, descent_starts=0),
                                     "SampledTarget(solver_heat, samples=8, n=16, refine=0, descent_starts=0)")]
        compat = gics.compatibility_matrix(self.patch, self.patch, samples=16)
        self.compat_variants = [name(compat, "compat_patch"),
                                name(np.asfortranarray(compat), "np.asfortranarray(compat_patch)"),
                                name(noncontig(compat), "noncontig(compat_patch)"),
                                name(compat[:, :-1].copy(), "compat_patch[:, :-1]"),
                                name(np.full_like(compat, nan), "np.full_like(compat_patch, nan)"),
                                name(np.full_like(compat, inf), "np.full_like(compat_patch, inf)"),
                                name(-compat, "-compat_patch"), name(compat.astype(np.float32), "compat_patch.astype(float32)"),
                                name(compat.ravel(), "compat_patch.ravel()"), name(np.zeros((0, 0)), "np.zeros((0, 0))")]
        self.write_files()

    def name(self, obj, text):
        self.names[id(obj)] = text
        self.keep.append(obj)  # alive, so that its id names no other object
        return obj

    def write_files(self):
        """Files to read, in the working directory (a temporary folder)."""
        self.mesh.write_off("mesh.off")
        files = {
            "bad.off": "OFF\nabc def\n", "truncated.off": "OFF\n4 2 0\n0 0 0\n1 0 0\n0 1 0\n1 1 0\n3 0 1 2\n",
            "huge_count.off": "OFF\n4 999999999 0\n0 0 0\n", "negative_count.off": "OFF\n-4 -2 0\n0 0 0\n",
            "nan.off": "OFF\n3 1 0\n0 0 0\nnan 0 0\n0 1 0\n3 0 1 2\n",
            "bigid.off": "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 99999999999\n",
            "empty.off": "", "mesh.obj": "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "bad.obj": "v 0 0 0\nf 1 2 -7\n",
            "zero.obj": "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n",
            "bad.ply": "ply\nformat binary_little_endian 1.0\nelement vertex 1000000000\nproperty float x\nend_header\n",
            "bad.stl": "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nendloop\n",
            "ok.vts": "1\n2\n3\n", "zero.vts": "0\n", "big.vts": "99999999999999999999\n", "neg.vts": "-5\n",
            "past.vts": "163\n", "text.vts": "abc\n", "empty.vts": "", "float.vts": "1.5\n",
            "line.poly": f"v:{self.polyline_ids[0]}\nv:{self.polyline_ids[1]}\n", "bad.poly": "0 nan 0.3\n1 0.2 0.3\n",
            "one.poly": "v:0\n", "empty.poly": "",
        }
        for path, text in files.items():
            pathlib.Path(path).write_text(text)
        pathlib.Path("binary.stl").write_bytes(b"\0" * 80 + (10**6).to_bytes(4, "little"))
        pathlib.Path("adir").mkdir(exist_ok=True)
        self.descriptor_sets[0].save("desc.npy")
        self.descriptor_sets[1].save("pair.npy")
        pathlib.Path("badjson.npy").write_bytes(pathlib.Path("desc.npy").read_bytes())
        pathlib.Path("badjson.json").write_text("{not json")
        pathlib.Path("shortnpy.npy").write_bytes(pathlib.Path("desc.npy").read_bytes()[:200])
        pathlib.Path("shortnpy.json").write_text(pathlib.Path("desc.json").read_text())
        pathlib.Path("mixed.npy").write_bytes(pathlib.Path("pair.npy").read_bytes())
        pathlib.Path("mixed.json").write_text(pathlib.Path("desc.json").read_text())
        self.read_paths = ["mesh.off", pathlib.Path("mesh.off"), *files, "binary.stl", "adir", "missing.off", "",
                           "mesh.xyz", "desc", "desc.npy", "desc.json", "pair.npy", "badjson.npy", "shortnpy.npy", "mixed.npy",
                           "missing.npy",
                           b"mesh.off", "mesh.off\x00x", "adir/", pathlib.Path(".")]


def fuzz_worker(job_path):
    import hypothesis
    from hypothesis import HealthCheck, Phase, given, settings
    from hypothesis import strategies as st

    def emit(**message):
        sys.stdout.write(TAG + json.dumps(message) + "\n")
        sys.stdout.flush()

    job = json.loads(pathlib.Path(job_path).read_text())
    avoid = {name: set(calls) for name, calls in job["avoid"].items()}
    if not UNDER_ASAN and MEMORY_MB > 0:
        import resource
        limit = MEMORY_MB * 2**20
        resource.setrlimit(resource.RLIMIT_AS, (limit, limit))
    np.set_printoptions(threshold=8, edgeitems=3, linewidth=200)
    c = Fixtures()
    s = strategies(c)
    table = build_table()
    emit(ev="ready", hypothesis=hypothesis.__version__)
    allowed = (gics.Error, TypeError, Boom)
    for name in job["names"]:
        spec = table[name](c, s)
        examples = max(1, int(round(EXAMPLES * spec.weight)))
        emit(ev="begin", name=name, examples=examples)
        obj = spec.obj(c) if spec.obj is not None else st.none()
        kw_names = sorted(spec.kw)

        def calls(of):
            """(obj, args, kwargs) with each parameter drawn by of(Param): valid_of or full_of."""
            req = {k: of(v) for k, v in spec.req.items()}
            kw = {k: of(v) for k, v in spec.kw.items()}
            kwargs = st.lists(st.sampled_from(kw_names), max_size=min(spec.max_kw, len(kw_names)), unique=True) \
                .flatmap(lambda chosen: st.fixed_dictionaries({**req, **{k: kw[k] for k in chosen}})) \
                if kw_names else st.fixed_dictionaries(req)
            return st.tuples(obj, st.tuples(*[of(x) for _, x in spec.args]), kwargs)

        strategy = st.one_of(calls(valid_of), calls(full_of))
        seen = {}
        stats = {"returned": 0, "raised": 0, "skipped": 0, "probes": 0}
        bases = {}  # id(object) -> the first call on it that returned: the probes' base
        started = time.monotonic()

        def record(kind, call_text, exc=None, detail="", key=None):
            """Reports a finding: the first call of each kind (key: what makes two findings one)."""
            etype = type(exc).__name__ if exc is not None else ""
            message = (str(exc) if exc is not None else detail).replace("\n", " | ")[:400]
            normalized = re.sub(r"\d+", "N", re.sub(r"'[^']*'", "''", message))
            key = list(key) if key else [kind, etype, normalized[:30 if kind == "bad-result" else 100]]
            if tuple(key) in seen:
                seen[tuple(key)] += 1
                return
            seen[tuple(key)] = 1
            emit(ev="fail", name=name, kind=kind, type=etype, message=message, call=call_text, key=key)

        def attempt(call):
            """Makes the call and records what breaks the property; True when it returned."""
            text = call.text(c.names)
            if text in avoid.get(name, ()):
                stats["skipped"] += 1
                return False
            emit(ev="call", name=name, call=text)
            with warnings.catch_warnings(record=True) as caught:
                warnings.simplefilter("always")
                try:
                    result = call.invoke(c)
                    exc = None
                except allowed:
                    exc = True
                except KeyboardInterrupt:
                    raise
                except BaseException as error:  # noqa: BLE001  (the finding)
                    exc = error
            # A warning raised where this file calls the extension (a silent complex -> real cast,
            # the truth value of an array, a numpy bool as an index) is the extension's: silent
            # data loss, or an error in later NumPy versions. Reported (a pytest warning), not
            # failed. (RuntimeWarning: numpy's overflow of a cast to float32, not reported.)
            for w in caught:
                if w.filename == __file__ and not issubclass(w.category, RuntimeWarning):
                    record("warning", text, detail=f"{w.category.__name__}: {w.message}")
            if exc is True:
                stats["raised"] += 1
                return False
            if exc is not None:
                record("exception", text, exc)
                return False
            stats["returned"] += 1
            for pname in spec.neg:
                if call.given(pname) and is_float(call.get(pname)):
                    record("accepted", text, key=("accepted", pname, "float"),
                           detail=f"non-integer {pname}={show(call.get(pname), c.names)} accepted "
                                                    f"as an integer (returned {show(result, c.names)[:120]}); "
                                                    "expected TypeError")
                if call.given(pname) and any(v < 0 for v in int_values(call.get(pname))):
                    record("accepted", text, key=("accepted", pname, "negative"),
                           detail=f"negative {pname}={show(call.get(pname), c.names)} accepted "
                                                    f"(returned {show(result, c.names)[:120]}); expected gics.InvalidArgument")
            for pname, bound in spec.oob.items():
                if call.given(pname):
                    try:
                        limit = bound(c, call)
                    except Exception:  # noqa: BLE001  (no bound for junk)
                        continue
                    big = [v for v in int_values(call.get(pname)) if v >= limit]
                    if big:
                        record("accepted", text, key=("accepted", pname, "range"),
                               detail=f"{pname} {big[0]} >= {limit} accepted; expected gics.InvalidArgument")
            if spec.check is not None:
                try:
                    spec.check(result, call, c)
                except Bad as bad:
                    record("bad-result", text, detail=f"{bad} (result {show(result, c.names)[:160]})")
                except Exception as exc:  # noqa: BLE001  (the result is not what the docs say)
                    record("bad-result", text, detail=f"checking the result raised {type(exc).__name__}: {exc} "
                                                      f"(result {show(result, c.names)[:160]})")
            return True

        @settings(max_examples=examples, derandomize=True, deadline=None, database=None,
                  suppress_health_check=list(HealthCheck), phases=(Phase.explicit, Phase.generate),
                  report_multiple_bugs=False)
        @given(strategy)
        def prop(drawn):
            obj, args, kwargs = drawn
            call = Call(name, spec, obj, list(args), dict(kwargs))
            if attempt(call) and len(bases) < 4:
                bases.setdefault(id(obj), call)

        for known in (spec.known(c) if spec.known else []):
            attempt(Call(name, spec, *known))
        for explicit in (spec.bases(c) if spec.bases else []):
            call = Call(name, spec, *explicit)
            if attempt(call):
                bases[("explicit", len(bases))] = call
        try:
            prop()
        except Exception as error:  # noqa: BLE001  (a bug of this test, not of gics)
            record("test-error", None, error)
        # Probes: each edge value in each parameter of a call that returned, the others kept.
        probe_params = [n for n, _ in spec.args] + sorted(spec.req) + \
            sorted(spec.kw if spec.probe_kw is None else spec.probe_kw)
        for base in bases.values():
            for pname in probe_params:
                for k in range(len(probes())):
                    value = probes()[k]
                    if pname in spec.neg and is_int(value) and 0 < value < 2**31:
                        continue  # a big count can be legitimate work (minutes); the memory checks get alloc=
                    args, kwargs = list(base.args), dict(base.kwargs)
                    positions = [i for i, (n, _) in enumerate(spec.args) if n == pname]
                    if positions:
                        args[positions[0]] = value
                    else:
                        kwargs[pname] = value
                    stats["probes"] += 1
                    attempt(Call(name, spec, base.obj, args, kwargs))
        gc.collect()  # a heap that this callable broke, broken now rather than in the next one's
        emit(ev="end", name=name, seconds=round(time.monotonic() - started, 3), **stats,
             repeats={f"{k[0]}:{k[1]}": v for k, v in seen.items() if v > 1})
    emit(ev="done")


# --- the parent: run workers, collect findings --------------------------------------------------

SANITIZER = re.compile(r"(ERROR: AddressSanitizer|ERROR: LeakSanitizer|runtime error:|WARNING: ThreadSanitizer|"
                       r"SUMMARY: (Address|Undefined)\w*Sanitizer)")


def worker_env(tmp):
    env = dict(os.environ)
    # The worker runs in tmp: the package it imports is the one imported here (paths made absolute).
    paths = [str(pathlib.Path(gics.__file__).resolve().parents[1])]
    paths += [str(pathlib.Path(x).resolve()) for x in env.get("PYTHONPATH", "").split(os.pathsep) if x]
    env["PYTHONPATH"] = os.pathsep.join(dict.fromkeys(paths))
    env.update(GICS_CACHE_DIR=str(tmp / "cache"), XDG_CACHE_HOME=str(tmp / "xdg"), MPLCONFIGDIR=str(tmp / "mpl"),
               MPLBACKEND="Agg", PYTHONDONTWRITEBYTECODE="1", PYTHONFAULTHANDLER="1")
    if UNDER_ASAN:
        extra = "allocator_may_return_null=1:max_allocation_size_mb=8192"
        env["ASAN_OPTIONS"] = ":".join(x for x in (env.get("ASAN_OPTIONS", ""), extra) if x)
        env.setdefault("UBSAN_OPTIONS", "print_stacktrace=1")
    return env


def add_failure(entry, failure):
    """Adds a finding unless the entry has it already (a restarted worker reports its findings
    again); another call crashing the same way (the same innermost frames) is listed with the first."""
    text = re.sub(r"0x[0-9a-f]+|\d+", "N", re.sub(r"'[^']*'", "''", failure["message"]))
    key = tuple(failure.pop("key", None) or
                (failure["kind"], failure["type"], text[:100] if failure["kind"] not in ("crash", "sanitizer") else text))
    keys = entry.setdefault("keys", {})
    if key in keys:
        first = keys[key]
        if failure["kind"] in ("crash", "hang", "sanitizer") and failure["call"] != first["call"]:
            first.setdefault("also", []).append(failure["call"])
        return
    keys[key] = failure
    entry["failures"].append(failure)


class WorkerRun:
    """One worker process over `names`: what it reported, and how it ended."""

    def __init__(self, names, avoid, tmp, failures):
        self.ended, self.current, self.last_call, self.tail = [], None, None, []
        self.ready = self.done = self.hung = False
        self.sanitizer = []  # (name, call, lines)
        job = tmp / f"job-{threading.get_ident()}-{time.monotonic_ns()}.json"
        job.write_text(json.dumps({"names": names, "avoid": {k: sorted(v) for k, v in avoid.items()}}))
        proc = subprocess.Popen([sys.executable, "-u", __file__, "--worker", str(job)], cwd=tmp, env=worker_env(tmp),
                                stdout=subprocess.PIPE, stderr=subprocess.STDOUT, start_new_session=True)
        lines = queue.Queue()

        def read(stream=proc.stdout):
            for raw in stream:
                lines.put(raw.decode("utf-8", "replace").rstrip("\n"))
            lines.put(None)

        threading.Thread(target=read, daemon=True).start()
        report = []  # sanitizer lines since the last call
        deadline = SETUP_TIMEOUT
        while True:
            try:
                line = lines.get(timeout=deadline)
            except queue.Empty:
                self.hung = True
                os.killpg(proc.pid, signal.SIGKILL)
                break
            if line is None:
                break
            if not line.startswith(TAG):
                self.tail = (self.tail + [line])[-300:]
                if SANITIZER.search(line) or report:
                    report.append(line)
                continue
            msg = json.loads(line[len(TAG):])
            ev = msg["ev"]
            deadline = CALL_TIMEOUT
            if report:
                self.sanitizer.append((self.current, self.last_call, report))
                report = []
            if ev == "ready":
                self.ready = True
            elif ev == "begin":
                self.current, self.last_call = msg["name"], None
            elif ev == "call":
                self.last_call = msg["call"]
            elif ev == "fail" and failures is not None:
                add_failure(failures[msg["name"]], {k: msg[k] for k in ("kind", "type", "message", "call", "key")})
            elif ev == "end":
                if failures is not None:
                    failures[msg["name"]]["end"] = msg
                self.ended.append(msg["name"])
                self.current = None
            elif ev == "done":
                self.done = True
        if report:
            self.sanitizer.append((self.current, self.last_call, report))
        self.rc = proc.wait()
        job.unlink()

    def ok(self):
        return self.done and self.rc == 0

    def how(self):
        if self.hung:
            return f"no answer within {CALL_TIMEOUT:.0f} s (killed)"
        return f"killed by signal {signal.Signals(-self.rc).name}" if self.rc < 0 else f"exit status {self.rc}"

    def output(self):
        """The interesting end of the worker's output: the fatal error and its innermost frames."""
        for i, line in enumerate(self.tail):
            if "Fatal Python error" in line or "ERROR: AddressSanitizer" in line:
                lines = [x.strip() for x in self.tail[i:i + 8] if x.strip()]
                frames = [x for x in lines if x.startswith("File ")]
                note = ""
                if frames and not any(" in invoke" in f or " in call" in f for f in frames[:6]):
                    note = " (the crash came in this test's own code after the call had returned or raised: " \
                           "the call left memory or an object corrupted)"
                return " | ".join(lines) + note
        return " | ".join(x.strip() for x in self.tail[-8:])


def run_job(names, tmp, log):
    """Fuzzes `names` in worker processes: {name: {"failures": [...], "end": {...}}}. After a crash
    or a hang the worker is restarted on the names left, skipping that call; a crash of a callable
    that was not the worker's first is replayed alone, to tell whether an earlier call corrupted
    memory."""
    results = {name: {"failures": [], "end": None, "crashes": 0} for name in names}
    avoid = {}
    pending = list(names)
    while pending:
        run = WorkerRun(pending, avoid, tmp, results)
        log.append(f"worker on {pending[0]}.. ({len(pending)} names): {'ok' if run.ok() else run.how()}")
        for name, call, report in run.sanitizer:
            message = " | ".join(x.strip() for x in report[:16])
            if name is None:  # between callables, or at the worker's exit (LeakSanitizer)
                name = (run.ended or pending or names)[-1]
                message = f"outside any call (after {run.ended[-3:]}): {message}"
            add_failure(results[name], {"kind": "sanitizer", "type": "", "call": call, "message": message})
        for name in run.ended:
            pending.remove(name)
        if run.ok():
            break
        current = run.current
        if not run.ready or current is None:
            for name in pending:
                add_failure(results[name], {"kind": "worker", "type": f"{run.how()}", "call": None,
                                            "message": run.output()})
            break
        what = "hang" if run.hung else "crash"
        reported = any(name == current and call == run.last_call for name, call, _ in run.sanitizer)
        message = f"{run.how()}" + (" after the sanitizer report" if reported else f"; output: {run.output()}")
        failure = {"kind": what, "type": "", "message": message, "call": run.last_call}
        if run.ended and not run.hung and not results[current]["crashes"]:
            alone = WorkerRun([current], {current: avoid.get(current, set())}, tmp, None)
            if alone.ok():
                failure["note"] = (f"does NOT crash when {current} is fuzzed alone: memory was corrupted earlier "
                                   f"in that worker, by one of {run.ended} (run it under the sanitizers)")
            else:
                failure["note"] = f"crashes when fuzzed alone too ({alone.how()}, last call {alone.last_call})"
        add_failure(results[current], failure)
        results[current]["crashes"] += MAX_CRASHES if run.hung else 1  # a hang costs a timeout: one is enough
        if run.last_call is None or results[current]["crashes"] >= MAX_CRASHES:
            add_failure(results[current], {"kind": "stopped", "type": "", "call": None,
                                           "message": "fuzzing stopped after a hang" if run.hung else
                                                      f"fuzzing stopped after {MAX_CRASHES} crashes"})
            pending.remove(current)
        else:
            avoid.setdefault(current, set()).add(run.last_call)
    return results


def run_all(names):
    """Fuzzes every name, JOBS workers at once, the costly names spread over them."""
    heavy = {"render": 8, "plot_signature": 6, "evaluate": 5, "evaluate_queries": 4, "SampledTarget": 4,
             "descriptors": 4, "compatibility_matrix": 3, "Descriptor.compute": 4, "soft_map": 3,
             "curve_signatures": 3, "signature": 3, "stability": 3, "hks": 2, "wks": 2, "hog": 2, "tevs": 2}
    n_chunks = max(1, min(len(names), 2 * JOBS))
    chunks = [[] for _ in range(n_chunks)]
    load = [0.0] * n_chunks
    for name in sorted(names, key=lambda n: -heavy.get(n, 1)):
        i = load.index(min(load))
        chunks[i].append(name)
        load[i] += heavy.get(name, 1)
    tmp = pathlib.Path(tempfile.mkdtemp(prefix="gics-properties-"))
    log = []
    results = {}
    started = time.monotonic()
    with ThreadPoolExecutor(max_workers=JOBS) as pool:
        futures = []
        for i, chunk in enumerate(chunks):
            folder = tmp / f"w{i}"
            folder.mkdir()
            futures.append(pool.submit(run_job, chunk, folder, log))
        for future in futures:
            results.update(future.result())
    import shutil
    shutil.rmtree(tmp, ignore_errors=True)
    return results, time.monotonic() - started, log


def settings_text():
    return (f"hypothesis {getattr(sys.modules.get('hypothesis'), '__version__', '?')}: derandomize=True, "
            f"deadline=None, database=None, max_examples={EXAMPLES} a callable (GICS_HYPOTHESIS_EXAMPLES), "
            f"call timeout {CALL_TIMEOUT:.0f} s, {JOBS} workers at once, "
            f"{'ASan (no memory limit)' if UNDER_ASAN else f'address space limit {MEMORY_MB} MiB'}")


def format_failures(name, entry):
    lines = [f"{name}: {len(entry['failures'])} finding(s)"]
    for f in entry["failures"]:
        head = f"  [{f['kind']}]" + (f" {f['type']}:" if f["type"] else "") + f" {f['message']}"
        lines.append(head)
        if f["call"]:
            lines.append(f"      call: {f['call']}")
        for call in f.get("also", [])[:3]:
            lines.append(f"      also: {call}")
        if len(f.get("also", [])) > 3:
            lines.append(f"      ... and {len(f['also']) - 3} more calls")
        if f.get("note"):
            lines.append(f"      note: {f['note']}")
    return "\n".join(lines)


if WORKER:
    if len(sys.argv) == 3 and sys.argv[1] == "--worker":
        fuzz_worker(sys.argv[2])
    else:
        sys.exit(f"usage: {sys.argv[0]} --worker JOB.json (run the tests with pytest)")
else:
    import pytest

    hypothesis_module = pytest.importorskip("hypothesis")

    def in_this_build(name):
        obj = gics
        for part in name.split("."):
            if part == "dataset":
                return False
            obj = getattr(obj, part, None)
            if obj is None:
                return False
        return True

    @pytest.fixture(scope="module")
    def fuzz_results():
        names = [n for n in table_names() if (not ONLY or n in ONLY) and in_this_build(n)]
        print("\n" + settings_text())
        results, seconds, log = run_all(names)
        found = sum(bool(r["failures"]) for r in results.values())
        print(f"fuzzed {len(names)} callables in {seconds:.1f} s, {found} with findings")
        return results

    def test_every_public_callable_is_covered():
        covered, skipped = set(table_names()), set(SKIPPED)
        public = set(public_names())
        missing = sorted(public - covered - skipped)
        assert not missing, (f"public callables without a strategy in {__file__} (add one to build_table(), "
                             f"or a reason to SKIPPED): {missing}")
        absent = set() if any(n.startswith("dataset.") for n in public) else \
            {n for n in skipped if n.startswith("dataset.")}  # gics.dataset needs dask: not importable here
        stale = sorted((covered | skipped) - public - absent)
        assert not stale, f"build_table() or SKIPPED name callables that are not public (any more): {stale}"
        assert not covered & skipped, sorted(covered & skipped)

    @pytest.mark.parametrize("name", table_names())
    def test_property(fuzz_results, name):
        if ONLY and name not in ONLY:
            pytest.skip("not in GICS_HYPOTHESIS_ONLY")
        if not in_this_build(name):
            pytest.skip(f"{name} is not in this build of gics (test_every_public_callable_is_covered says so)")
        entry = fuzz_results[name]
        failures = [f for f in entry["failures"] if f["kind"] != "warning"]
        notes = [f for f in entry["failures"] if f["kind"] == "warning"]
        if notes:  # reported, not failed: NumPy deprecations and silent casts the extension triggers
            warnings.warn(format_failures(name, {"failures": notes}), UserWarning)
        assert not failures, settings_text() + "\n" + format_failures(name, entry)
        assert entry["end"] is not None, f"{name} was not fuzzed to the end"
