# SPDX-License-Identifier: MIT
"""Closed forms through Python: distances on a plane and a sphere, circle lengths, the sphere's
signature l(r) = 2 pi R sin(r / R) and D_GICS between spheres of radii R and 2R (METHOD.md).

Every expected value is computed here from its formula; tolerances follow from the resolution.
"""

import numpy as np
import pytest

import gics

P = gics.procedural


def grid_id(i, j, nx):
    return j * (nx + 1) + i


def max_edge(mesh):
    return float(np.max(mesh.edge_lengths))


# --- distances on a plane -----------------------------------------------------------------------


@pytest.mark.parametrize("jitter", [0.0, 0.3])
def test_exact_distance_on_a_plane_is_euclidean(jitter):
    nx, ny = 20, 10
    mesh = P.plane_patch(2.0, 1.0, nx, ny, jitter=jitter, seed=7)
    assert mesh.n_vertices == (nx + 1) * (ny + 1)
    source = grid_id(nx // 2, ny // 2, nx)
    d = gics.GeodesicSolver(mesh, "exact").distance(source)
    euclid = np.linalg.norm(mesh.V - mesh.V[source], axis=1)
    assert d.shape == (mesh.n_vertices,) and d.dtype == np.float64
    assert d[source] == 0.0
    # A flat patch is its own development: polyhedral geodesics are straight segments.
    np.testing.assert_allclose(d, euclid, rtol=1e-9, atol=1e-12)


def test_exact_distance_from_a_surface_point_on_a_plane():
    mesh = P.plane_patch(1.0, 1.0, 12, 12)
    face, bary = 77, np.array([0.2, 0.3, 0.5])
    point = bary @ mesh.V[mesh.F[face]]
    d = gics.GeodesicSolver(mesh, "exact").distance(gics.surface_point(face, bary))
    np.testing.assert_allclose(d, np.linalg.norm(mesh.V - point, axis=1), rtol=1e-9, atol=1e-12)


def test_distances_are_invariant_under_rigid_motion():
    mesh = P.plane_patch(2.0, 1.0, 16, 8, jitter=0.2)
    angle = 0.7
    c, s = np.cos(angle), np.sin(angle)
    Rz = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])
    Rx = np.array([[1, 0, 0], [0, c, -s], [0, s, c]])
    moved = gics.Mesh(mesh.V @ (Rx @ Rz).T + np.array([3.0, -1.0, 2.0]), mesh.F)
    for method in ("exact", "heat", "fmm", "dijkstra"):
        a = gics.GeodesicSolver(mesh, method).distance(5)
        b = gics.GeodesicSolver(moved, method).distance(5)
        # Only rounding of the moved coordinates differs (distances are O(1)).
        np.testing.assert_allclose(a, b, rtol=1e-6, atol=1e-9, err_msg=method)


def test_dijkstra_on_a_regular_grid_is_bounded_by_the_euclidean_distance():
    # Edge paths are at least as long as the segment; on a grid of axis edges and one diagonal
    # family the worst direction needs two axis steps for one missing diagonal: at most sqrt(2)x.
    nx = 16
    mesh = P.plane_patch(1.0, 1.0, nx, nx)
    source = grid_id(nx // 2, nx // 2, nx)
    d = gics.GeodesicSolver(mesh, "dijkstra").distance(source)
    euclid = np.linalg.norm(mesh.V - mesh.V[source], axis=1)
    assert np.all(d >= euclid - 1e-12)
    assert np.all(d <= np.sqrt(2.0) * euclid + 1e-12)


# --- distances on a sphere ----------------------------------------------------------------------


def sphere_bound(mesh, radius):
    """1 - rho_min / R, rho_min the smallest distance from the centre to a face plane.

    The polyhedron is convex and inscribed in the sphere. Projecting the great-circle arc onto it
    (nearest point, 1-Lipschitz) gives a path no longer than the arc: d <= g. Projecting a
    polyhedral geodesic centrally onto the sphere stretches it by at most R / rho_min: g <=
    d R / rho_min. So 0 <= g - d <= g (1 - rho_min / R).
    """
    A, B, C = (mesh.V[mesh.F[:, k]] for k in range(3))
    n = np.cross(B - A, C - A)
    rho = np.abs(np.einsum("ij,ij->i", n, A)) / np.linalg.norm(n, axis=1)
    return 1.0 - rho.min() / radius


def great_circle(mesh, source, radius):
    U = mesh.V / np.linalg.norm(mesh.V, axis=1)[:, None]
    # atan2 of |u x v| and u . v: accurate near 0 and pi, unlike arccos.
    return radius * np.arctan2(np.linalg.norm(np.cross(U, U[source]), axis=1), U @ U[source])


def test_exact_distance_on_a_sphere_converges_to_great_circles():
    radius = 1.5
    errors = []
    for k in (2, 3, 4):
        mesh = P.icosphere(radius, k)
        assert mesh.n_vertices == 10 * 4**k + 2
        np.testing.assert_allclose(np.linalg.norm(mesh.V, axis=1), radius, rtol=1e-12)
        d = gics.GeodesicSolver(mesh, "exact").distance(0)
        g = great_circle(mesh, 0, radius)
        bound = sphere_bound(mesh, radius)
        assert d[0] == 0.0
        assert np.all(g - d >= -1e-9 * radius), "a polyhedral geodesic longer than the arc"
        assert np.all(g - d <= g * bound + 1e-9 * radius)
        errors.append(np.max(np.abs(g - d)))
    # The bound is O(h^2): each subdivision halves h, so the error drops about 4x (at least 3x).
    assert errors[1] < errors[0] / 3 and errors[2] < errors[1] / 3, errors


# --- circle lengths -----------------------------------------------------------------------------


def circle_tolerance(mesh, r):
    """Relative tolerance of a contour length against 2 pi r, and the radial deficit e.

    The contour of the linear interpolant of the (exact, Euclidean) distance lies inside the circle
    and outside the circle of radius r - e, e = l^2 / (8 (r - 2 l)) the interpolation error of
    |x - c| along an edge of length <= l (its second derivative is at most 1 / distance). Its
    polygon is inscribed up to e, with sides <= l: relative deficit <= l^2 / (24 r^2) + e / r.
    """
    ell = max_edge(mesh)
    assert r > 3 * ell
    e = ell * ell / (8.0 * (r - 2.0 * ell))
    return ell * ell / (24.0 * r * r) + e / r, e


@pytest.mark.parametrize("r", [0.3, 0.5, 0.8])
def test_isocontours_on_a_plane_are_circles(r):
    nx = 40
    mesh = P.plane_patch(2.0, 2.0, nx, nx)
    centre = grid_id(nx // 2, nx // 2, nx)
    d = gics.GeodesicSolver(mesh, "exact").distance(centre)
    curves = gics.isocontours(mesh, d, r, closed=True)
    assert len(curves) == 1
    points, closed = curves[0]
    assert closed and points.ndim == 2 and points.shape[1] == 3
    tol, e = circle_tolerance(mesh, r)
    radial = np.linalg.norm(points - mesh.V[centre], axis=1)
    assert np.all(radial <= r + 1e-9) and np.all(radial >= r - e - 1e-9)
    perimeter = np.sum(np.linalg.norm(np.roll(points, -1, axis=0) - points, axis=1))
    length = gics.isocontour_lengths(mesh, d, [r])[0]
    assert length == pytest.approx(perimeter, rel=1e-12)
    assert length == pytest.approx(2 * np.pi * r, rel=tol)
    # A closed curve around the disc of radius r - e is at least as long as its circle.
    assert length >= 2 * np.pi * (r - e) * (1 - 1e-12)
    lengths, components = gics.isocontour_lengths(mesh, d, [r / 2, r], components=True)
    assert list(components) == [1, 1] and lengths[1] == pytest.approx(length, rel=1e-12)


def test_circle_lengths_converge_under_refinement():
    r = 0.5
    errors = []
    for nx in (20, 40, 80):
        mesh = P.plane_patch(2.0, 2.0, nx, nx)
        d = gics.GeodesicSolver(mesh, "exact").distance(grid_id(nx // 2, nx // 2, nx))
        errors.append(abs(gics.isocontour_lengths(mesh, d, [r])[0] - 2 * np.pi * r))
    # O(h^2): about 4x per halving of h.
    assert errors[1] < errors[0] / 3 and errors[2] < errors[1] / 3, errors


# --- the sphere's signature ---------------------------------------------------------------------


def test_sphere_signature_matches_its_closed_form():
    R, n = 1.0, 100
    errors = []
    for k in (3, 4):
        mesh = P.icosphere(R, k)
        solver = gics.GeodesicSolver(mesh, "exact")
        sig = gics.signature(solver, gics.vertex(0), samples=n)
        d = solver.distance(0)
        assert len(sig) == n and sig.radii.shape == sig.lengths.shape == (n,)
        assert sig.dmax == np.max(d)
        # d_max: the antipode, pi R up to the bound of the sphere test.
        assert np.pi * R * (1 - sphere_bound(mesh, R)) - 1e-12 <= sig.dmax <= np.pi * R + 1e-12
        # r_i = (i / n)^4 d_max for the default x4 sampling on [0, 2].
        i = np.arange(1, n + 1)
        np.testing.assert_allclose(sig.radii, (i / n) ** 4 * sig.dmax, rtol=1e-12)
        np.testing.assert_allclose(sig.radii, gics.signature_radii(sig.dmax, samples=n), rtol=0)
        # One circle of latitude at every radius but the last (the antipode: a point).
        assert np.all(sig.components[:-1] == 1) and sig.lengths[-1] == 0.0
        h = mesh.mean_edge_length
        # Geodesic and contour errors are both O((h / R)^2) relative to the size 2 pi R.
        closed_form = 2 * np.pi * R * np.sin(sig.radii / R)
        error = np.max(np.abs(sig.lengths - closed_form))
        assert error <= 2 * np.pi * R * (h / R) ** 2, (k, error)
        errors.append(error)
    assert errors[1] < errors[0] / 3, errors


def test_signature_scales_with_the_sphere():
    a = gics.signature(gics.GeodesicSolver(P.icosphere(1.0, 3), "exact"), 0)
    b = gics.signature(gics.GeodesicSolver(P.icosphere(2.0, 3), "exact"), 0)
    np.testing.assert_allclose(b.radii, 2 * a.radii, rtol=1e-9)
    np.testing.assert_allclose(b.lengths, 2 * a.lengths, rtol=1e-9, atol=1e-12)
    normalized_a = gics.signature(P.icosphere(1.0, 3), 0, normalized=True)
    normalized_b = gics.signature(P.icosphere(2.0, 3), 0, normalized=True)
    np.testing.assert_allclose(normalized_a.lengths, normalized_b.lengths, rtol=1e-9, atol=1e-12)
    assert gics.signature_distance(normalized_a, normalized_b) == pytest.approx(0.0, abs=1e-9)


# --- D_GICS between spheres ---------------------------------------------------------------------


def sphere_signature(R, n, p=4):
    """The closed form: d_max = pi R, r_i = (i / n)^p d_max, l(r) = 2 pi R sin(r / R)."""
    dmax = np.pi * R
    radii = (np.arange(1, n + 1) / n) ** p * dmax
    return radii, 2 * np.pi * R * np.sin(radii / R), dmax


def directed_distance(x, y):
    """METHOD.md's D_g(x, y): y interpolated at x's radii (l_y(0) = 0), up to the smaller d_max,
    0/0 terms skipped."""
    rx, lx, dx = x
    ry, ly, dy = y
    ly_at_rx = np.interp(rx, np.concatenate([[0.0], ry]), np.concatenate([[0.0], ly]))
    keep = rx <= min(dx, dy)
    num = np.abs(lx[keep] - ly_at_rx[keep])
    den = np.abs(lx[keep] + ly_at_rx[keep])
    return float(np.sum(num[den > 0] / den[den > 0]))


def d_gics(x, y):
    return 0.5 * (directed_distance(x, y) + directed_distance(y, x))


def as_tuple(sig):
    return np.asarray(sig.radii), np.asarray(sig.lengths), sig.dmax


@pytest.fixture(scope="module")
def sphere_signatures():
    """Signatures at vertex 0 of icospheres of radii 1 and 2, k = 3 and 4 (exact geodesics)."""
    out = {}
    for k in (3, 4):
        for R in (1.0, 2.0):
            mesh = P.icosphere(R, k)
            out[k, R] = (mesh, gics.signature(gics.GeodesicSolver(mesh, "exact"), 0))
    return out


def test_distance_formula_is_the_libraries(sphere_signatures, spot):
    x = sphere_signatures[3, 1.0][1]
    y = gics.signature(spot, 100, method="heat")
    for a, b in ((x, y), (y, x), (x, sphere_signatures[4, 2.0][1])):
        assert gics.signature_distance(a, b, directed=True) == pytest.approx(
            directed_distance(as_tuple(a), as_tuple(b)), rel=1e-9)
        assert gics.signature_distance(a, b) == pytest.approx(
            d_gics(as_tuple(a), as_tuple(b)), rel=1e-9)
        assert gics.signature_distance(a, b) == pytest.approx(gics.signature_distance(b, a), rel=1e-12)
    assert gics.signature_distance(x, x) == 0.0


def test_sphere_distance_absolute_matching(sphere_signatures):
    n = 100
    expected = d_gics(sphere_signature(1.0, n), sphere_signature(2.0, n))
    # Without the interpolation: D_g(x, y) terms are tan^2(pi t_i / 4), t_i = (i / n)^4, i <= n;
    # D_g(y, x) terms tan^2(pi t_i / 2) for t_i <= 1/2 (the smaller d_max).
    t = (np.arange(1, n + 1) / n) ** 4
    analytic = 0.5 * (np.sum(np.tan(np.pi * t / 4) ** 2) + np.sum(np.tan(np.pi * t[t <= 0.5] / 2) ** 2))
    assert expected == pytest.approx(analytic, abs=0.01)
    assert round(expected, 2) == 8.58  # METHOD.md's corrected value (not the 33 of equal indices)
    for k in (3, 4):
        mesh, x = sphere_signatures[k, 1.0]
        y = sphere_signatures[k, 2.0][1]
        measured = gics.signature_distance(x, y)
        # The meshes are exact scalings, so every term compares the R-mesh's l(r) with 2 l(r / 2):
        # it is exact while r is inside the source's one-ring (both lengths are the ring polygon's
        # c r) and again where the polygonal deficit has become O(h^2). In between (r in
        # [h_min, 8 h_max]) a term can be off by at most delta / (2 (1 - delta)), delta = 1 - c / 2pi
        # the one-ring's deficit.
        ring = mesh.F[np.any(mesh.F == 0, axis=1)]
        spokes = mesh.V[np.unique(ring[ring != 0])] - mesh.V[0]
        h_min, h_max = np.min(np.linalg.norm(spokes, axis=1)), max_edge(mesh)
        u = spokes / np.linalg.norm(spokes, axis=1)[:, None]
        normal = mesh.V[0] / np.linalg.norm(mesh.V[0])
        e1 = np.cross(normal, [0.0, 0.0, 1.0] if abs(normal[2]) < 0.9 else [1.0, 0.0, 0.0])
        e1 /= np.linalg.norm(e1)
        order = np.argsort(np.arctan2(u @ np.cross(normal, e1), u @ e1))
        c = np.sum(np.linalg.norm(u[order] - np.roll(u[order], -1, axis=0), axis=1))
        delta = 1.0 - c / (2 * np.pi)
        assert 0.0 < delta < 0.1
        per_term = delta / (2 * (1 - delta))
        count = sum(np.count_nonzero((s.radii >= h_min) & (s.radii <= 8 * h_max)) for s in (x, y))
        tolerance = per_term * count / 2
        assert measured == pytest.approx(expected, abs=tolerance), (k, measured, tolerance)


@pytest.mark.parametrize("n", [100, 40])
def test_sphere_distance_relative_matching(n):
    # Sample i against sample i: 2 pi R sin(pi t) vs 4 pi R sin(pi t) gives 1/3 for every i but
    # the last (both 0 at the antipode: 0/0, skipped), in each direction.
    x, y = sphere_signature(1.0, n), sphere_signature(2.0, n)
    terms = np.abs(x[1] - y[1])[:-1] / np.abs(x[1] + y[1])[:-1]
    expected = float(np.sum(terms))
    assert expected == pytest.approx((n - 1) / 3, rel=1e-12)
    a = gics.signature(gics.GeodesicSolver(P.icosphere(1.0, 3), "exact"), 0, samples=n)
    b = gics.signature(gics.GeodesicSolver(P.icosphere(2.0, 3), "exact"), 0, samples=n)
    # The meshes are exact scalings of each other: the closed form holds on them exactly.
    assert gics.signature_distance(a, b, matching="relative") == pytest.approx(expected, rel=1e-9)
    assert gics.signature_distance(a, a, matching="relative") == 0.0
