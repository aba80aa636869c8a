# SPDX-License-Identifier: MIT
"""GICS Studio from Python: geodesic iso-curve signatures (Gehre, Bommes, Kobbelt, VMV 2016).

The whole core in-process, with numpy arrays in and out::

    import gics
    mesh = gics.read_mesh("man.off")
    solver = gics.GeodesicSolver(mesh, method="exact")
    d = solver.distance(gics.vertex(0))              # (n,) float64
    path = solver.path(0, 1000)                      # GeodesicPath: .points (k, 3), .length
    sig = gics.signature(solver, gics.vertex(0))     # radii, lengths, components, dmax
    desc = gics.descriptors(mesh, method="heat")     # (n, 100) float32 matrix
    heat = gics.distance_map(sig, desc)              # D_GICS to every vertex

Sources are vertex ids, gics.vertex / surface_point / polyline, or lists of them (a set: the
distance to the nearest). Long calls release the GIL, take progress=callable(fraction) and stop
on Ctrl-C. Errors are gics.Error subclasses: IoError, FormatError, MeshError, InvalidArgument
(also a ValueError) and Cancelled.
"""

import functools as _functools
import sys as _sys

try:  # the extension hands numpy arrays out: without numpy it would fail late, at the first one
    import numpy as _numpy  # noqa: F401
except ImportError as _error:
    raise ImportError(
        f"gics needs numpy, which this interpreter ({_sys.executable}) cannot import: run gics "
        "with the Python it was built for (on Debian /usr/bin/python3, with python3-numpy) or "
        f"install numpy into this one ({_error})"
    ) from _error

from ._gics import (  # noqa: F401  (re-exported)
    GICS,
    HKS,
    HOG,
    WKS,
    Cancelled,
    Correspondence,
    CrestLine,
    Descriptor,
    Descriptors,
    Error,
    FormatError,
    GeodesicPath,
    GeodesicSolver,
    InternalError,
    InvalidArgument,
    IoError,
    Mesh,
    MeshError,
    SampledTarget,
    Signature,
    Source,
    SurfacePoint,
    Tevs,
    compatibility_matrix,
    cotan_laplacian,
    crest_lines,
    curve_signatures,
    decimate,
    descriptors,
    distance_map,
    evaluate,
    evaluate_queries,
    geodesic_distance,
    geodesic_path,
    hks,
    hog,
    identity_correspondence,
    isocontour_lengths,
    isocontours,
    laplacian_spectrum,
    load_descriptors,
    loop_subdivide,
    make_descriptor,
    mass_matrix,
    merge_descriptors,
    nearest_vertex_map,
    parse_source,
    polyline,
    princeton_curve,
    principal_curvatures,
    procedural,
    read_mesh,
    read_vts,
    read_vts_correspondence,
    render,
    roc_curve,
    signature,
    signature_distance,
    signature_distance_matrix,
    signature_radii,
    soft_map,
    stability,
    summarize_queries,
    surface_point,
    tevs,
    vertex,
    wks,
)
from .plotting import plot_signature  # noqa: F401


def _by_reference(function, module):
    """`function` (a pybind11 builtin, which pickle cannot name: its __self__ is a capsule) as
    a Python function of `module` that calls it, so that multiprocessing, joblib and Dask can
    send gics functions to workers by name."""

    @_functools.wraps(function)
    def call(*args, **kwargs):
        return function(*args, **kwargs)

    # An overloaded function's docstring opens with "name(*args, **kwargs)": the overloads'
    # own signatures follow, so the line says nothing (and is not valid reStructuredText).
    # The overloads' signature lines ("1. name(mesh: ..., *, progress: ...) -> ...") become
    # literals, so that their "*" is not read as emphasis.
    opening = f"{function.__name__}(*args, **kwargs)\n"
    if call.__doc__ and call.__doc__.startswith(opening):
        lines = call.__doc__[len(opening):].split("\n")
        for i, line in enumerate(lines):
            number, _, rest = line.partition(". ")
            if number.isdigit() and rest.startswith(f"{function.__name__}("):
                lines[i] = f"{number}. ``{rest}``"
        call.__doc__ = "\n".join(lines)
    call.__module__ = module.__name__
    call.__qualname__ = function.__name__
    return call


def _make_functions_picklable(module):
    for name, value in list(vars(module).items()):
        if type(value).__name__ == "builtin_function_or_method" and \
                getattr(value, "__module__", "").startswith("gics._gics"):
            setattr(module, name, _by_reference(value, module))


_make_functions_picklable(_sys.modules[__name__])
_make_functions_picklable(procedural)

__version__ = "0.1.0"

__all__ = [name for name in dir() if not name.startswith("_")]
