# SPDX-License-Identifier: MIT
"""GICS Studio from Python: geodesic iso-curve signatures (Gehre, Bommes, Kobbelt, VMV 2016).

The whole core in-process, with numpy arrays in and out::

    import gics
    mesh = gics.read_mesh("man.off")
    solver = gics.GeodesicSolver(mesh, method="exact")
    d = solver.distance(gics.vertex(0))              # (n,) float64
    sig = gics.signature(solver, gics.vertex(0))     # radii, lengths, components, dmax
    desc = gics.descriptors(mesh, method="heat")     # (n, 100) float32 matrix
    heat = gics.distance_map(sig, desc)              # D_GICS to every vertex

Sources are vertex ids, gics.vertex / surface_point / polyline, or lists of them (a set: the
distance to the nearest). Long calls release the GIL, take progress=callable(fraction) and stop
on Ctrl-C. Errors are gics.Error subclasses: IoError, FormatError, MeshError, InvalidArgument
(also a ValueError) and Cancelled.
"""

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
    crest_lines,
    curve_signatures,
    decimate,
    descriptors,
    distance_map,
    evaluate,
    evaluate_queries,
    geodesic_distance,
    hks,
    hog,
    identity_correspondence,
    isocontour_lengths,
    isocontours,
    laplacian_spectrum,
    load_descriptors,
    loop_subdivide,
    make_descriptor,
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

__version__ = "0.1.0"

__all__ = [name for name in dir() if not name.startswith("_")]
