# SPDX-License-Identifier: MIT
"""Geodesic paths from Python (GeodesicSolver.path / .paths, gics.geodesic_path): an exact path's
length is the exact distance, every point lies on the surface, descent paths approximate it, and
bad targets raise typed errors naming them."""

import pickle

import numpy as np
import pytest

import gics

P = gics.procedural


@pytest.fixture(scope="module")
def sphere():
    mesh = P.icosphere(1.0, 3)
    assert mesh.n_vertices == 642
    return mesh


@pytest.fixture(scope="module")
def torus():
    return P.torus(2.0, 0.7, 32, 14)  # saddles on the inner side


@pytest.fixture(scope="module")
def plane():
    """[0, 2] x [0, 1] with jittered interior vertices: flat, with a boundary."""
    mesh = P.plane_patch(2.0, 1.0, 40, 20, jitter=0.2, seed=3)
    assert mesh.n_vertices == 41 * 21
    return mesh


def on_surface(mesh, path):
    """The points are their faces' barycentric combinations, the barycentrics valid."""
    V, F = np.asarray(mesh.V), np.asarray(mesh.F)
    b = path.barycentric
    assert path.points.shape == (len(path), 3) and b.shape == (len(path), 3)
    assert path.faces.shape == (len(path),) and path.faces.dtype == np.int32
    assert np.all((path.faces >= 0) & (path.faces < mesh.n_faces))
    assert np.allclose(b.sum(axis=1), 1.0, rtol=0, atol=1e-12) and b.min() >= -1e-12
    corners = V[F[path.faces]]  # (k, 3 corners, 3)
    assert np.allclose(np.einsum("kc,kcx->kx", b, corners), path.points, rtol=0, atol=1e-12)
    path.source.validate(mesh)  # consecutive points share a face


def polyline_length(path):
    return float(np.linalg.norm(np.diff(path.points, axis=0), axis=1).sum())


@pytest.mark.parametrize("name", ["sphere", "torus", "plane"])
def test_an_exact_path_is_as_long_as_the_exact_distance(name, request):
    mesh = request.getfixturevalue(name)
    solver = gics.GeodesicSolver(mesh, "exact")
    d = solver.distance(0)
    targets = [mesh.n_vertices - 1, mesh.n_vertices // 2, 7]
    for target, path in zip(targets, solver.paths(0, targets)):
        assert path.exact
        assert path.length == pytest.approx(d[target], rel=1e-12, abs=0)
        assert polyline_length(path) == pytest.approx(path.length, rel=1e-9)
        assert np.allclose(path.points[0], mesh.V[0], rtol=0, atol=1e-12)
        assert np.allclose(path.points[-1], mesh.V[target], rtol=0, atol=1e-12)
        on_surface(mesh, path)


def test_a_path_to_a_surface_point_is_as_long_as_the_distance_back(torus):
    # d(v, p) = d(p, v): the field of the point source, read at the vertex.
    solver = gics.GeodesicSolver(torus, "exact")
    point = gics.SurfacePoint(123, [0.2, 0.3, 0.5])
    for target in (point, (123, [0.2, 0.3]), (123, np.array([0.2, 0.3, 0.5]))):
        path = solver.path(5, target)
        assert path.length == pytest.approx(solver.distance(point)[5], rel=1e-12, abs=0)
        where = np.array([0.2, 0.3, 0.5]) @ np.asarray(torus.V)[np.asarray(torus.F)[123]]
        assert np.allclose(path.points[-1], where, rtol=0, atol=1e-12)
        on_surface(torus, path)


def test_paths_from_polylines_and_sets_start_on_the_source(sphere):
    solver = gics.GeodesicSolver(sphere, "exact")
    a, b = (int(x) for x in sphere.E[0])
    for source in (gics.polyline([a, b], sphere), gics.vertex(a) | gics.vertex(300)):
        d = solver.distance(source)
        path = solver.path(source, 500)
        assert path.length == pytest.approx(d[500], rel=1e-12, abs=0)
        on_surface(sphere, path)
        # The start is a point of the source: its own distance to the source is 0.
        start = gics.SurfacePoint(int(path.faces[0]), path.barycentric[0])
        assert solver.path(source, start).length == pytest.approx(0.0, abs=1e-12)


def test_on_the_plane_exact_paths_are_straight(plane):
    solver = gics.GeodesicSolver(plane, "exact")
    for target in (plane.n_vertices - 1, 400, 20):
        path = solver.path(0, target)
        chord = np.linalg.norm(path.points[-1] - path.points[0])
        assert path.length == pytest.approx(chord, rel=1e-12)
        # every point on the segment between the ends
        direction = (path.points[-1] - path.points[0]) / chord
        offsets = path.points - path.points[0]
        assert np.allclose(offsets - np.outer(offsets @ direction, direction), 0, atol=1e-12)


@pytest.mark.parametrize("method", ["heat", "fmm", "dijkstra"])
def test_descent_paths_are_approximate_and_close_on_a_fine_plane(plane, method):
    exact = gics.GeodesicSolver(plane, "exact")
    solver = gics.GeodesicSolver(plane, method)
    for target in (plane.n_vertices - 1, 400):
        path = solver.path(0, target)
        shortest = exact.path(0, target).length
        assert not path.exact
        assert path.length >= shortest * (1 - 1e-12)  # no path is shorter than the shortest
        assert path.length == pytest.approx(shortest, rel=0.05)
        assert polyline_length(path) == pytest.approx(path.length, rel=1e-9)
        on_surface(plane, path)


def test_the_path_as_a_source_has_zero_distance_along_it(plane):
    solver = gics.GeodesicSolver(plane, "exact")
    target = plane.n_vertices - 1
    path = solver.path(0, target)
    d = solver.distance(path.source)
    assert d[0] == pytest.approx(0, abs=1e-12) and d[target] == pytest.approx(0, abs=1e-12)
    # The path's field is below the fields of its two ends.
    assert np.all(d <= np.minimum(solver.distance(0), solver.distance(target)) + 1e-12)
    assert len(gics.curve_signatures(solver, [path], samples=8)) == 1


def test_a_target_on_the_source_gives_a_path_of_length_zero(sphere):
    path = gics.GeodesicSolver(sphere, "exact").path(3, 3)
    assert path.length == 0.0 and len(path) >= 1
    assert np.allclose(path.points, sphere.V[3], atol=1e-12)
    assert len(path.source) == 1


def test_one_shot_paths_and_batches_agree_with_the_solver(sphere):
    solver = gics.GeodesicSolver(sphere, "exact")
    one = solver.path(0, 200)
    for other in (gics.geodesic_path(sphere, 0, 200), gics.geodesic_path(sphere.V, sphere.F, 0, 200),
                  solver.paths(0, np.array([200, 5]))[0]):
        assert np.array_equal(other.points, one.points) and other.length == one.length
    heat = gics.geodesic_path(sphere, 0, 200, "heat")
    assert not heat.exact and heat.length >= one.length * (1 - 1e-12)
    assert solver.paths(0, []) == []


def test_paths_pickle_and_their_arrays_are_read_only(torus):
    path = gics.geodesic_path(torus, 0, 100)
    copy = pickle.loads(pickle.dumps(path))
    assert repr(copy) == repr(path) and copy.length == path.length and copy.exact == path.exact
    for attr in ("points", "faces", "barycentric"):
        assert np.array_equal(getattr(copy, attr), getattr(path, attr))
        assert not getattr(path, attr).flags.writeable
    assert "exact" in repr(path) and str(len(path)) in repr(path)


def test_progress_follows_the_solve_and_cancels(torus):
    solver = gics.GeodesicSolver(torus, "exact")
    seen = []
    solver.path(0, 100, progress=seen.append)
    assert seen and seen[-1] == 1.0 and np.all(np.diff(seen) >= 0)
    with pytest.raises(gics.Cancelled):
        solver.paths(0, [100, 5], progress=lambda f: False)
    with pytest.raises(gics.Cancelled):
        gics.geodesic_path(torus, 0, 100, progress=lambda f: False)


@pytest.fixture(scope="module")
def islands():
    V = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [5, 0, 0], [6, 0, 0], [5, 1, 0]], float)
    return gics.Mesh(V, np.array([[0, 1, 2], [3, 4, 5]]))


@pytest.mark.parametrize("method", ["exact", "heat", "fmm", "dijkstra"])
def test_an_unreachable_target_is_an_invalid_argument_naming_it(islands, method):
    solver = gics.GeodesicSolver(islands, method)
    with pytest.raises(gics.InvalidArgument, match=r"target \(vertex 4\) is unreachable"):
        solver.path(0, 4)
    with pytest.raises(gics.InvalidArgument, match=r"targets\[1\] \(vertex 5\) is unreachable"):
        solver.paths(0, [1, 5])
    with pytest.raises(gics.InvalidArgument, match=r"target \(face 1 \(0.2, 0.3, 0.5\)\) is unr"):
        gics.geodesic_path(islands, 0, (1, [0.2, 0.3]), method)
    assert solver.path(0, 1).length == pytest.approx(1.0, rel=1e-12)


# {name}: "target" for GeodesicSolver.path, "targets[1]" for .paths
@pytest.mark.parametrize("target, error, message", [
    (642, gics.InvalidArgument, r"{name} vertex 642 is out of range \[0, 642\)"),
    (-1, gics.InvalidArgument, "{name} vertex -1 is out of range"),
    (10**20, gics.InvalidArgument, "{name} vertex 10+ is out of range"),
    ((1280, [0.2, 0.3]), gics.InvalidArgument, r"{name} face 1280 is out of range \[0, 1280\)"),
    ((0, [0.9, 0.9]), gics.InvalidArgument, "{name}: barycentric .* negative"),
    ((0, [0.2, np.nan]), gics.InvalidArgument, "{name}: .* not finite"),
    (gics.SurfacePoint(5000, [1, 0]), gics.InvalidArgument, "{name}: face 5000 out of range"),
    ((0, [0.1, 0.2, 0.3, 0.4]), gics.InvalidArgument, "{name}: bary must hold 3"),
    (True, TypeError, "{name} vertex must be an int"),
    (1.5, TypeError, "{name} is a vertex id"),
    ("v:3", TypeError, "{name} is a vertex id"),
    (None, TypeError, "{name} is a vertex id"),
])
def test_bad_targets_raise_typed_errors_naming_them(sphere, target, error, message):
    solver = gics.GeodesicSolver(sphere, "heat")
    with pytest.raises(error, match=message.format(name="target")):
        solver.path(0, target)
    with pytest.raises(error, match=message.format(name=r"targets\[1\]")):
        solver.paths(0, [1, target])


def test_bad_sources_methods_and_meshes_are_refused(sphere):
    solver = gics.GeodesicSolver(sphere, "heat")
    with pytest.raises(gics.InvalidArgument, match="out of range"):
        solver.path(10**6, 0)
    with pytest.raises(gics.InvalidArgument):
        gics.geodesic_path(sphere, 0, 1, "magic")
    with pytest.raises(TypeError):
        gics.geodesic_path("mesh.off", 0, 1)
    with pytest.raises(TypeError):
        solver.paths(0, 5)  # not a list of targets
    with pytest.raises(TypeError):
        gics.GeodesicPath()
