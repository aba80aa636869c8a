# SPDX-License-Identifier: MIT
"""Bad input is a typed exception with a one-line message, never a crash; objects keep their mesh
alive; a mesh's arrays are read-only views."""

import gc

import numpy as np
import pytest

import gics

P = gics.procedural


def raises_one_line(kind, fn, *args, match=None, **kwargs):
    with pytest.raises(kind, match=match) as info:
        fn(*args, **kwargs)
    message = str(info.value)
    assert message and "\n" not in message, repr(message)
    return message


def test_error_hierarchy():
    for kind in (gics.IoError, gics.FormatError, gics.MeshError, gics.InvalidArgument,
                 gics.Cancelled, gics.InternalError):
        assert issubclass(kind, gics.Error)
    assert issubclass(gics.InvalidArgument, ValueError)
    assert issubclass(gics.IoError, OSError)


# --- Mesh(V, F) ---------------------------------------------------------------------------------


def test_accepted_layouts(square):
    V, F = square
    reference = gics.Mesh(V, F)
    for v in (V.astype(np.float32), np.asfortranarray(V), V.tolist()):
        for f in (F.astype(np.int32), np.asfortranarray(F), F.tolist(), F.astype(np.uint32)):
            mesh = gics.Mesh(v, f)
            assert mesh.checksum == reference.checksum
            np.testing.assert_array_equal(mesh.F, reference.F)
    assert reference.n_vertices == 4 and reference.n_faces == 2
    assert reference.total_area == pytest.approx(1.0, rel=1e-15)
    # A quad is fan-triangulated; repair=True welds a duplicated vertex and says so.
    quad = gics.Mesh(V[[0, 1, 3, 2]], np.array([[0, 1, 2, 3]]))
    assert quad.n_faces == 2 and quad.report["polygons_triangulated"] == 1
    assert quad.total_area == pytest.approx(1.0, rel=1e-15)
    duplicated = gics.Mesh(np.vstack([V, V[:1]]), np.array([[4, 1, 2], [1, 3, 2]]), repair=True)
    assert duplicated.n_vertices == 4 and list(duplicated.report["vertex_map"]) == [0, 1, 2, 3, 0]
    assert any(p["kind"] == "duplicate vertices" and p["repaired"] for p in duplicated.report["problems"])


@pytest.mark.parametrize("V", [np.zeros((4, 2)), np.zeros(12), np.zeros((4, 3, 1)), np.zeros((4, 4))])
def test_wrong_vertex_shape(square, V):
    raises_one_line(gics.InvalidArgument, gics.Mesh, V, square[1], match=r"V must have shape \(n, 3\)")
    raises_one_line(ValueError, gics.Mesh, V, square[1])


@pytest.mark.parametrize("F", [np.zeros((2, 2), int), np.zeros(6, int), np.zeros((2, 3, 1), int)])
def test_wrong_face_shape(square, F):
    raises_one_line(gics.InvalidArgument, gics.Mesh, square[0], F, match=r"F must have shape")


def test_wrong_dtypes(square):
    V, F = square
    raises_one_line(TypeError, gics.Mesh, V, F.astype(np.float64), match="F must hold integers")
    raises_one_line(TypeError, gics.Mesh, V, F.astype(bool), match="F must hold integers")
    raises_one_line(TypeError, gics.Mesh, V.astype(complex), F, match="V must hold numbers")
    raises_one_line(TypeError, gics.Mesh, V.astype(str), F, match="V must hold numbers")


@pytest.mark.parametrize("bad", ["abc", None, object()])
def test_non_arrays_are_type_errors(square, bad):
    V, F = square
    raises_one_line(TypeError, gics.Mesh, bad, F)
    raises_one_line(TypeError, gics.Mesh, V, bad)


@pytest.mark.parametrize("value", [np.nan, np.inf, -np.inf])
def test_non_finite_coordinates(square, value):
    V, F = square
    V = V.copy()
    V[2, 1] = value
    raises_one_line(gics.MeshError, gics.Mesh, V, F, match="vertex 2 has a non-finite coordinate")


@pytest.mark.parametrize("bad_id", [4, -1, 2**40])
def test_face_index_out_of_range(square, bad_id):
    V, F = square
    F = F.copy()
    F[1, 1] = bad_id
    raises_one_line(gics.MeshError, gics.Mesh, V, F, match=f"face 1 refers to vertex {bad_id}")


def test_degenerate_face(square):
    raises_one_line(gics.MeshError, gics.Mesh, square[0], np.array([[0, 1, 1]]), match="degenerate")


@pytest.mark.parametrize("V", [np.zeros((0, 3)), np.eye(3)])
def test_empty_mesh(V):
    for F in (np.zeros((0, 3), dtype=np.int64), np.zeros((0, 3))):
        raises_one_line(gics.MeshError, gics.Mesh, V, F, match="no faces")


# --- sources ------------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def strip():
    """A 10 x 1 strip of 20 triangles: faces 0 and 19 are at opposite ends."""
    return P.plane_patch(10.0, 1.0, 10, 1)


def test_vertex_out_of_range(strip):
    solver = gics.GeodesicSolver(strip, "exact")
    n = strip.n_vertices
    for source in (n, gics.vertex(n), [0, n], gics.vertex(0) | n):
        raises_one_line(gics.InvalidArgument, solver.distance, source, match=f"vertex {n}")
    raises_one_line(gics.InvalidArgument, solver.distance, -1, match="out of range")
    raises_one_line(gics.InvalidArgument, solver.distances, [0, n], match="out of range")
    raises_one_line(gics.InvalidArgument, gics.descriptors, strip, [0, n], match="out of range")
    raises_one_line(gics.InvalidArgument, gics.signature, strip, n, match="out of range")
    raises_one_line(gics.InvalidArgument, solver.distance, [], match="empty")


def test_surface_point_out_of_range(strip):
    solver = gics.GeodesicSolver(strip, "exact")
    raises_one_line(gics.InvalidArgument, solver.distance, gics.surface_point(strip.n_faces, [0.2, 0.3]),
                    match="face")
    raises_one_line(gics.InvalidArgument, solver.distance, gics.surface_point(0, [1.5, -0.3, -0.2]),
                    match="negative")
    raises_one_line(gics.InvalidArgument, gics.surface_point, 0, [0.1, 0.2, 0.3, 0.4])


@pytest.mark.parametrize("source", [1.5, "v:0", True, object(), None])
def test_source_of_the_wrong_type(strip, source):
    raises_one_line(TypeError, gics.GeodesicSolver(strip, "dijkstra").distance, source)


def test_polyline_off_the_surface(strip):
    centre = [1 / 3, 1 / 3, 1 / 3]
    assert not set(strip.F[0]) & set(strip.F[19])
    raises_one_line(gics.InvalidArgument, gics.polyline, [(0, centre), (19, centre)], strip,
                    match="share no face")
    # Built without the mesh it is checked where it is used.
    line = gics.polyline([(0, centre), (19, centre)])
    raises_one_line(gics.InvalidArgument, gics.GeodesicSolver(strip, "exact").distance, line,
                    match="share no face")
    raises_one_line(gics.InvalidArgument, line.validate, strip)
    raises_one_line(gics.InvalidArgument, gics.polyline, [0, 10], strip)  # vertex ids far apart
    raises_one_line(gics.InvalidArgument, gics.polyline, [0], strip, match="at least 2 points")
    raises_one_line(gics.InvalidArgument, gics.polyline, [0, 1], match="needs the mesh")
    # A valid one works and is zero on its points.
    d = gics.GeodesicSolver(strip, "exact").distance(gics.polyline([0, 1, 2], strip))
    assert d[0] == d[1] == d[2] == 0.0


def test_bad_method_and_sampling_names(strip):
    raises_one_line(gics.InvalidArgument, gics.GeodesicSolver, strip, "magic", match="magic")
    raises_one_line(gics.InvalidArgument, gics.geodesic_distance, strip, 0, "magic")
    raises_one_line(gics.InvalidArgument, gics.descriptors, strip, method="magic")
    raises_one_line(gics.InvalidArgument, gics.signature, strip, 0, sampling="x3", match="x3")
    raises_one_line(gics.InvalidArgument, gics.descriptors, strip, sampling="bad")
    raises_one_line(gics.InvalidArgument, gics.signature, strip, 0, sampling=-1.0)
    raises_one_line(TypeError, gics.signature, strip, 0, sampling=None)
    raises_one_line(gics.InvalidArgument, gics.signature, strip, 0, samples=0)
    raises_one_line(gics.InvalidArgument, gics.descriptors, strip, batch=0)
    a = gics.signature(strip, 0)
    raises_one_line(gics.InvalidArgument, gics.signature_distance, a, a, matching="foo")
    raises_one_line(gics.InvalidArgument, gics.make_descriptor, "nonsense")


def test_wrong_mesh_arguments(strip):
    raises_one_line(TypeError, gics.signature, 3, 0, match="expected a gics.Mesh")
    raises_one_line(TypeError, gics.descriptors, "mesh.off", match="expected a gics.Mesh")
    with pytest.raises(TypeError):
        gics.GeodesicSolver("mesh.off")
    raises_one_line(gics.InvalidArgument, gics.isocontours, strip, np.zeros(3), 0.5, match="per vertex")
    raises_one_line(gics.InvalidArgument, gics.signature, strip, 0, field=np.zeros(strip.n_vertices))
    raises_one_line(TypeError, gics.descriptors, strip, progress=3, match="progress")


# --- files --------------------------------------------------------------------------------------


def test_missing_file(tmp_path):
    raises_one_line(gics.IoError, gics.read_mesh, tmp_path / "nothing.off", match="nothing.off")
    raises_one_line(OSError, gics.read_mesh, tmp_path / "nothing.off")
    raises_one_line(gics.IoError, gics.read_mesh, tmp_path / "mesh.xyz", match="unknown mesh format")


@pytest.mark.parametrize("text, match", [
    ("OFF\n4 2 0\n0 0 0\n1 0 0\n0 1\n", r":5: "),  # a vertex of 2 coordinates, with file:line
    ("OFF\n4 2 0\n0 0 0\n1 0 0\n0 1 0\n1 1 0\n3 0 1 2\n", "truncated"),
    ("OFF\nabc def\n", "malformed"),
    ("", "empty"),
    ("OFF\n4 999999999 0\n0 0 0\n", ""),  # a count the bytes cannot hold
])
def test_malformed_file(tmp_path, text, match):
    path = tmp_path / "bad.off"
    path.write_text(text)
    message = raises_one_line(gics.FormatError, gics.read_mesh, path, match=match)
    assert "bad.off" in message


def test_file_without_faces(tmp_path):
    path = tmp_path / "points.off"
    path.write_text("OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n")
    raises_one_line(gics.MeshError, gics.read_mesh, path, match="no faces")


def test_correspondence_ids_are_integers():
    # A float array was truncated to ids before (0.5 became vertex 0).
    raises_one_line(TypeError, gics.Correspondence, [0.5, 1.0], [0, 1], match="reference")
    raises_one_line(gics.InvalidArgument, gics.Correspondence, [0, -1], [0, 1], match="id -1")
    raises_one_line(TypeError, gics.Correspondence, [0, 1], "ab", match="target")
    c = gics.Correspondence(np.array([0, 2], dtype=np.uint16), [1, 3])
    assert list(c.reference) == [0, 2] and list(c.target) == [1, 3]


def test_truncated_file(tmp_path, spot):
    whole = tmp_path / "whole.off"
    spot.write_off(whole)
    assert gics.read_mesh(whole).checksum == spot.checksum
    cut = tmp_path / "cut.off"
    data = whole.read_bytes()
    cut.write_bytes(data[: len(data) // 2])
    raises_one_line(gics.FormatError, gics.read_mesh, cut)


# --- lifetimes and views ------------------------------------------------------------------------


def test_solver_keeps_its_mesh_alive():
    mesh = P.plane_patch(1.0, 1.0, 8, 8)
    V = np.array(mesh.V)
    solver = gics.GeodesicSolver(mesh, "exact")
    del mesh
    gc.collect()
    assert solver.mesh.n_vertices == 81
    np.testing.assert_array_equal(solver.mesh.V, V)
    np.testing.assert_allclose(solver.distance(0), np.linalg.norm(V - V[0], axis=1), rtol=1e-9)
    assert np.all(np.isfinite(gics.descriptors(solver, samples=8).lengths))


def test_results_keep_their_owners_alive(spot):
    V, F = np.array(spot.V), np.array(spot.F)
    mesh = gics.Mesh(V, F)
    views = (mesh.V, mesh.F, mesh.E, mesh.vertex_areas, mesh.face_areas, mesh.edge_lengths)
    lengths = gics.descriptors(mesh, [0, 1, 2], samples=8).lengths  # the Descriptors is a temporary
    radii = gics.signature(gics.GeodesicSolver(mesh, "heat"), 0).radii
    del mesh
    gc.collect()
    np.testing.assert_array_equal(views[0], V)
    np.testing.assert_array_equal(views[1], F)
    assert views[2].shape[1] == 2 and np.all(views[5] > 0)
    assert views[3].sum() == pytest.approx(views[4].sum(), rel=1e-12)
    assert lengths.shape == (3, 8) and np.all(np.isfinite(lengths)) and np.all(lengths >= 0)
    assert np.all(np.diff(radii) > 0)


def test_crest_line_source_outlives_the_mesh(elephant):
    mesh = gics.Mesh(np.array(elephant.V), np.array(elephant.F))
    solver = gics.GeodesicSolver(mesh, "heat")
    line = gics.crest_lines(mesh)[0]
    del mesh
    gc.collect()
    d = solver.distance(line.source)
    assert d.shape == (elephant.n_vertices,) and np.all(d >= 0) and np.all(np.isfinite(d))


def test_mesh_arrays_are_read_only_views(spot):
    for name in ("V", "F", "E", "face_areas", "vertex_areas", "edge_lengths"):
        a = getattr(spot, name)
        assert not a.flags.writeable, name
        assert not a.flags.owndata, f"{name} is a copy"
        with pytest.raises(ValueError):
            a[0] = 0
        with pytest.raises(ValueError):
            a.setflags(write=True)
    # Views of the mesh's own memory: the same buffer each time.
    assert spot.V.__array_interface__["data"][0] == spot.V.__array_interface__["data"][0]


def test_a_refused_face_count_names_max_faces_not_the_cli_option(tmp_path):
    # The readers named the CLI's --max-faces, which Python does not have.
    path = tmp_path / "t.off"
    path.write_text("OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n")
    with pytest.raises(gics.FormatError) as info:
        gics.read_mesh(str(path), max_faces=3)
    assert "(raise it with max_faces=)" in str(info.value)
    assert "--max-faces" not in str(info.value)
