# SPDX-License-Identifier: MIT
"""The public API: docstrings, result objects, baselines, evaluation, decimation, crest lines,
soft maps and rendering, each checked by the properties it must have."""

import inspect

import numpy as np
import pytest

import gics

P = gics.procedural


@pytest.fixture(scope="module")
def small(spot):
    """spot decimated to 500 vertices (the Decimater keeps survivors' positions)."""
    mesh, vertex_map = gics.decimate(spot, 500)
    return mesh, vertex_map


# --- documentation ------------------------------------------------------------------------------


def test_every_public_name_has_a_docstring():
    assert gics.__doc__ and "import gics" in gics.__doc__
    assert set(gics.__all__) >= {"Mesh", "read_mesh", "GeodesicSolver", "signature", "descriptors",
                                 "render", "plot_signature", "procedural"}
    # The object's own __doc__ (inspect.getdoc would fall back to a base class's).
    missing = [name for name in gics.__all__ if not (getattr(gics, name).__doc__ or "").strip()]
    assert not missing, f"no docstring: {missing}"


def test_every_public_method_and_property_has_a_docstring():
    missing = []
    for name in gics.__all__:
        cls = getattr(gics, name)
        if not inspect.isclass(cls) or issubclass(cls, BaseException):
            continue
        for attr, value in vars(cls).items():
            documented = callable(value) or isinstance(value, property)
            if not attr.startswith("_") and documented and not (value.__doc__ or "").strip():
                missing.append(f"{name}.{attr}")
    for attr in dir(P):
        if not attr.startswith("_") and not (getattr(P, attr).__doc__ or "").strip():
            missing.append(f"procedural.{attr}")
    assert not missing, f"no docstring: {missing}"


def test_signature_has_a_useful_help():
    doc = inspect.getdoc(gics.signature)
    for word in ("samples", "sampling", "normalized", "d_max"):
        assert word in doc


# --- meshes and sources -------------------------------------------------------------------------


def test_mesh_info_is_consistent(spot):
    info = spot.info()
    assert info["vertices"] == spot.n_vertices and info["faces"] == spot.n_faces
    assert info["edges"] == spot.n_edges == spot.E.shape[0]
    assert info["euler_characteristic"] == spot.n_vertices - spot.n_edges + spot.n_faces
    assert info["genus"] == 0 and info["components"] == 1 and info["boundary_loops"] == 0
    assert info["total_area"] == pytest.approx(spot.face_areas.sum(), rel=1e-12)
    assert spot.vertex_areas.sum() == pytest.approx(spot.total_area, rel=1e-12)
    lo, hi = spot.bounding_box
    np.testing.assert_array_equal(lo, spot.V.min(axis=0))
    np.testing.assert_array_equal(hi, spot.V.max(axis=0))
    np.testing.assert_allclose(spot.edge_lengths,
                               np.linalg.norm(spot.V[spot.E[:, 0]] - spot.V[spot.E[:, 1]], axis=1),
                               rtol=1e-12)
    assert info["checksum"] == spot.checksum and len(spot.checksum) == 16


def test_sources_combine(spot):
    both = gics.vertex(0) | 5 | gics.surface_point(3, [0.2, 0.3])
    assert len(both) == 3 and "v:0" in repr(both)
    solver = gics.GeodesicSolver(spot, "exact")
    d = solver.distance(both)
    # A set's exact distance is the minimum over its elements.
    np.testing.assert_allclose(d, np.min(solver.distances([0, 5, gics.surface_point(3, [0.2, 0.3])]),
                                         axis=0), rtol=1e-12, atol=1e-12)
    assert np.array_equal(solver.distance([0, 5]), solver.distance(gics.vertex(0) | 5))


# --- signatures, descriptors, distance maps -----------------------------------------------------


def test_signature_fields(spot):
    solver = gics.GeodesicSolver(spot, "exact")
    n = 50
    sig = gics.signature(solver, 10, samples=n, sampling="x2")
    assert len(sig) == n
    assert sig.radii.shape == sig.lengths.shape == sig.components.shape == (n,)
    assert sig.radii.dtype == sig.lengths.dtype == np.float64
    assert np.issubdtype(sig.components.dtype, np.integer)
    assert np.all(np.diff(sig.radii) > 0) and sig.radii[-1] == sig.dmax
    assert sig.dmax == np.max(solver.distance(10))
    np.testing.assert_allclose(sig.radii, (np.arange(1, n + 1) / n) ** 2 * sig.dmax, rtol=1e-12)
    assert np.all(sig.lengths >= 0) and np.all(sig.components >= 0)
    assert np.all(sig.components[sig.lengths > 0] >= 1)
    # From the field: the same computation.
    from_field = gics.signature(spot, field=solver.distance(10), samples=n, sampling="x2")
    assert np.array_equal(from_field.lengths, sig.lengths)
    assert gics.signature(solver, 10, samples=n, components=False).components.size == 0
    normalized = gics.signature(solver, 10, samples=n, sampling="x2", normalized=True)
    np.testing.assert_allclose(normalized.radii, sig.radii / sig.dmax, rtol=1e-12)
    np.testing.assert_allclose(normalized.lengths, sig.lengths / sig.dmax, rtol=1e-12)
    # A numeric exponent is pow:P.
    assert np.array_equal(gics.signature(solver, 10, samples=n, sampling=2.0).radii, sig.radii)


def test_descriptors_and_distance_map(small):
    mesh, _ = small
    desc = gics.descriptors(mesh, samples=24)
    assert len(desc) == mesh.n_vertices and desc.lengths.shape == (mesh.n_vertices, 24)
    assert desc.lengths.dtype == np.float32 and desc.method == "heat"
    assert desc.mesh_checksum == mesh.checksum and desc.options["samples"] == 24
    np.testing.assert_array_equal(desc.vertices, np.arange(mesh.n_vertices))
    np.testing.assert_allclose(desc.unit_radii, gics.signature_radii(1.0, samples=24), rtol=1e-15)
    solver = gics.GeodesicSolver(mesh, "heat")
    for v in (0, 123, 499):
        sig = gics.signature(solver, v, samples=24)
        assert np.array_equal(desc.lengths[v], sig.lengths.astype(np.float32))
        assert desc.dmax[v] == sig.dmax
        row = desc.signature(v)
        assert np.array_equal(row.lengths, desc.lengths[v].astype(np.float64))
        heat = gics.distance_map(sig, desc)
        assert heat.shape == (mesh.n_vertices,)
        assert heat[v] == 0.0 and np.all(heat >= 0) and np.all(heat <= 24)
        assert np.argmin(heat) == v
    # The distance is symmetric and zero on itself.
    a, b = desc.signature(3), desc.signature(300)
    assert gics.signature_distance(a, b) == pytest.approx(gics.signature_distance(b, a), rel=1e-12)
    assert gics.signature_distance(a, a) == 0.0
    M = gics.signature_distance_matrix([a, b], [a, b])
    np.testing.assert_allclose(M, M.T, rtol=1e-12)
    assert M[0, 0] == M[1, 1] == 0.0 and M[0, 1] == pytest.approx(gics.signature_distance(a, b), rel=1e-12)


# --- baselines ----------------------------------------------------------------------------------


@pytest.mark.parametrize("name, dimensions", [("wks", 100), ("hks", 100), ("hog", 100), ("tevs", 16)])
def test_baseline_shapes_and_distances(small, name, dimensions):
    mesh, _ = small
    rows = getattr(gics, name)(mesh)
    assert rows.shape == (mesh.n_vertices, dimensions) and rows.dtype == np.float32
    assert np.all(np.isfinite(rows)) and np.all(rows >= 0)
    some = getattr(gics, name)(mesh, [4, 40, 400])
    np.testing.assert_allclose(some, rows[[4, 40, 400]], rtol=1e-5, atol=1e-7)
    descriptor = gics.make_descriptor(name)
    assert descriptor.name == name and descriptor.dimensions == dimensions
    for i, j in ((0, 1), (10, 200)):
        d = descriptor.distance(rows[i], rows[j])
        assert d >= 0 and d == pytest.approx(descriptor.distance(rows[j], rows[i]), rel=1e-6)
        assert descriptor.distance(rows[i], rows[i]) == 0.0
    if name == "hog":  # area-weighted histograms normalized to sum 1
        np.testing.assert_allclose(rows.sum(axis=1), 1.0, rtol=1e-5)
    with pytest.raises(gics.InvalidArgument):
        descriptor.distance(rows[0][:-1], rows[1][:-1])


def test_gics_descriptor_row_is_lengths_then_dmax(small):
    mesh, _ = small
    descriptor = gics.GICS(samples=16)
    assert descriptor.dimensions == 17 and descriptor.name == "gics:x4"
    rows = descriptor.compute(mesh, [0, 7])
    desc = gics.descriptors(mesh, [0, 7], samples=16)
    np.testing.assert_array_equal(rows[:, :16], desc.lengths)
    np.testing.assert_allclose(rows[:, 16], desc.dmax, rtol=1e-6)


def test_laplacian_spectrum(small):
    mesh, _ = small
    values, vectors, mass = gics.laplacian_spectrum(mesh, 20)
    assert values.shape == (20,) and vectors.shape == (mesh.n_vertices, 20)
    assert abs(values[0]) < 1e-8 and np.all(np.diff(values) >= -1e-9) and values[1] > 0
    np.testing.assert_allclose(vectors.T @ (mass[:, None] * vectors), np.eye(20), atol=1e-8)
    assert mass.sum() == pytest.approx(1.0, rel=1e-9)  # scaled to unit area


# --- evaluation ---------------------------------------------------------------------------------


def test_evaluate_identity_on_the_same_mesh(spot):
    correspondence = gics.identity_correspondence(spot.n_vertices, spot.n_vertices).subsample(100)
    assert len(correspondence) == 100
    assert np.array_equal(correspondence.reference, correspondence.target)
    result = gics.evaluate(gics.GICS(samples=32), spot, spot, correspondence)
    assert result["queries"] == 100 and result["target_vertices"] == spot.n_vertices
    assert result["symmetric"] is None
    plain = result["plain"]
    cmc = np.asarray(plain["cmc"])
    assert cmc.shape == (100,) and np.all(np.diff(cmc) >= 0) and cmc[-1] <= 1.0
    # A query's own row is at distance exactly 0; only another vertex with a bitwise-equal row
    # could tie, which spot (not exactly symmetric) does not have.
    assert cmc[0] >= 0.9
    princeton = plain["princeton"]
    assert princeton["c0"] == pytest.approx(cmc[0]) and np.all(np.diff(princeton["fraction"]) >= 0)
    roc = plain["roc"]
    assert 0 <= roc["eer"] <= 0.1 and roc["positives"] == 100
    for key in ("tpr", "fpr"):
        values = np.asarray(roc[key])
        assert np.all((0 <= values) & (values <= 1))
    # Given rows: the same result.
    descriptor = gics.GICS(samples=32)
    rows = descriptor.compute(spot)
    again = gics.evaluate(descriptor, spot, spot, correspondence,
                          reference_rows=rows[correspondence.reference], target_rows=rows)
    np.testing.assert_array_equal(again["plain"]["cmc"], cmc)


def test_queries_in_blocks_summarize_to_evaluate(spot):
    # The parts of a distributed evaluation: records of query ranges, joined in query order.
    descriptor = gics.HOG(bins=16)
    solver = gics.GeodesicSolver(spot, method="dijkstra")
    rows = descriptor.compute(solver)
    c = gics.identity_correspondence(spot.n_vertices, spot.n_vertices).subsample(60)
    c = c.with_symmetry(np.roll(np.arange(spot.n_vertices), 7))  # any self-map will do
    shuffled = gics.Correspondence(c.reference, np.roll(c.target, 3), c.symmetric)
    kw = dict(negatives=9, seed=5)
    ref_rows = rows[shuffled.reference]
    whole = gics.evaluate(descriptor, solver, solver, shuffled, reference_rows=ref_rows,
                          target_rows=rows, **kw)
    parts = [gics.evaluate_queries(descriptor, solver, shuffled, ref_rows, rows, a, b, **kw)
             for a, b in [(0, 17), (17, 17), (17, 60)]]
    assert parts[0]["first"] == 0 and parts[0]["rank"].shape == (17,) and parts[0]["symmetric"]
    assert parts[0]["negatives"].shape == (17 * 9,)
    joined = gics.summarize_queries(parts, target_vertices=spot.n_vertices)
    for variant in ("plain", "symmetric"):
        a, b = whole[variant], joined[variant]
        np.testing.assert_array_equal(a["cmc"], b["cmc"])
        np.testing.assert_array_equal(a["roc"]["fpr"], b["roc"]["fpr"])
        np.testing.assert_array_equal(a["roc"]["tpr"], b["roc"]["tpr"])
        np.testing.assert_array_equal(a["princeton"]["fraction"], b["princeton"]["fraction"])
        assert a["princeton"]["mean_error"] == b["princeton"]["mean_error"]
    assert whole["plain"]["cmc"][0] < 1.0  # the shuffle makes the curves non-trivial
    with pytest.raises(ValueError, match="begins at query 17, expected 0"):
        gics.summarize_queries(parts[2], target_vertices=spot.n_vertices)
    with pytest.raises(ValueError, match="part 1 begins at query 0, expected 17"):
        gics.summarize_queries([parts[0], parts[0]], target_vertices=spot.n_vertices)
    damaged = dict(parts[0], negative_counts=parts[0]["negative_counts"] + 1)
    with pytest.raises(ValueError, match="sums to"):
        gics.summarize_queries(damaged, target_vertices=spot.n_vertices)
    with pytest.raises(ValueError, match="not a range"):
        gics.evaluate_queries(descriptor, solver, shuffled, ref_rows, rows, 50, 61)


def test_loop_subdivide_counts():
    coarse = gics.procedural.icosphere(1.0, 1)
    fine = gics.loop_subdivide(coarse, 2)
    assert fine.n_faces == 16 * coarse.n_faces
    assert fine.n_vertices - fine.n_edges + fine.n_faces == 2  # still a sphere
    with pytest.raises(ValueError):
        gics.loop_subdivide(coarse, -1)


def test_sampled_target_maps(spot, tmp_path):
    solver = gics.GeodesicSolver(spot, method="heat")
    sig = gics.signature(solver, gics.vertex(11), samples=16)
    full = gics.distance_map(sig, gics.descriptors(solver, samples=16))
    every = gics.SampledTarget(solver, samples=spot.n_vertices, refine=0, n=16)
    np.testing.assert_array_equal(every.distance_map(sig), full)  # all samples: exact
    t = gics.SampledTarget(solver, samples=60, n=16, cache_dir=tmp_path)
    assert list(tmp_path.glob("*-s60.npy"))  # cached as the CLI caches
    again = gics.SampledTarget(solver, samples=60, n=16, cache_dir=tmp_path)
    np.testing.assert_array_equal(again.distance_map(
        gics.signature(solver, gics.vertex(11), samples=16)), t.distance_map(
        gics.signature(solver, gics.vertex(11), samples=16)))
    assert len(t.samples) == 60 and len(set(t.samples.tolist())) == 60
    assert t.nearest.shape == (spot.n_vertices, 3)
    sampled = t.distance_map(sig)
    np.testing.assert_array_equal(sampled[t.samples], full[t.samples])
    assert sampled[11] == 0.0 and sampled.min() == 0.0  # refined around the best match
    with pytest.raises(ValueError):
        gics.SampledTarget(solver, samples=0)
    with pytest.raises(ValueError):
        t.distance_map(gics.signature(solver, gics.vertex(11), samples=8))
    # A bounded refinement: at most refine_vertices exact vertices beyond the samples (and the
    # descent's, none here); the rest a convex combination of sample values.
    bounded = gics.SampledTarget(solver, samples=60, refine_vertices=40, descent_steps=0, n=16)
    coarse = gics.SampledTarget(solver, samples=60, refine=0, n=16).distance_map(sig)
    changed = np.nonzero(bounded.distance_map(sig) != coarse)[0]
    assert 0 < len(changed) <= 40
    with pytest.raises(ValueError):
        gics.SampledTarget(solver, samples=60, refine_vertices=-1)


def test_roc_and_princeton_curves():
    separated = gics.roc_curve([0.1, 0.2, 0.3], [0.5, 0.6, 0.7, 0.8])
    assert separated["eer"] == 0.0 and separated["positives"] == 3 and separated["negatives"] == 4
    assert np.all(np.diff(separated["fpr"]) >= 0)
    curve = gics.princeton_curve([0.0, 0.1, 0.2, 0.4], 0.3, 0.1)
    np.testing.assert_allclose(curve["radii"], [0.0, 0.1, 0.2, 0.3], atol=1e-12)
    np.testing.assert_allclose(curve["fraction"], [1 / 4, 2 / 4, 3 / 4, 3 / 4], rtol=1e-12)
    assert curve["mean_error"] == pytest.approx(np.mean([0.0, 0.1, 0.2, 0.4]), rel=1e-12)


def test_read_vts(tmp_path):
    path = tmp_path / "points.vts"
    path.write_text("1\n5\n10\n")
    np.testing.assert_array_equal(gics.read_vts(path, 10), [0, 4, 9])
    with pytest.raises(gics.Error):
        gics.read_vts(path, 9)


# --- decimation, stability ----------------------------------------------------------------------


def test_decimate_keeps_surviving_positions(elephant):
    low, vertex_map = gics.decimate(elephant, 1000)
    assert low.n_vertices == 1000 and vertex_map.shape == (1000,)
    assert np.all((0 <= vertex_map) & (vertex_map < elephant.n_vertices))
    assert len(np.unique(vertex_map)) == 1000
    np.testing.assert_array_equal(low.V, elephant.V[vertex_map])
    # Half-edge collapses keep the topology: same Euler characteristic and genus.
    assert low.info()["euler_characteristic"] == elephant.info()["euler_characteristic"]
    assert low.info()["genus"] == elephant.info()["genus"] == 3  # resources/meshes/README.md
    np.testing.assert_array_equal(gics.nearest_vertex_map(low, elephant), vertex_map)


def test_stability_is_bounded(spot, small):
    low, vertex_map = small
    result = gics.stability(gics.GICS(samples=16), spot, low, vertex_map)
    distance = np.asarray(result["distance"])
    assert distance.shape == (low.n_vertices,) and np.all(distance >= 0)
    assert np.all(distance <= result["bound"])
    np.testing.assert_allclose(result["normalized"], distance / result["bound"], rtol=1e-12)
    # Summaries of the normalized distances.
    assert result["mean"] == pytest.approx(np.mean(result["normalized"]), rel=1e-9)
    assert result["max"] == pytest.approx(np.max(result["normalized"]), rel=1e-12)
    assert 0 < result["mean"] <= result["max"] <= 1


# --- curvature, crest lines, curve signatures, soft maps ----------------------------------------


def test_sphere_curvatures():
    R = 2.0
    c = gics.principal_curvatures(P.icosphere(R, 3))
    np.testing.assert_allclose(c["k_max"], 1 / R, rtol=0.05)
    np.testing.assert_allclose(c["k_min"], 1 / R, rtol=0.05)
    np.testing.assert_allclose(c["gaussian"], c["k_max"] * c["k_min"], rtol=1e-9)


def test_crest_lines_lie_on_the_mesh(elephant):
    lines = gics.crest_lines(elephant)
    assert lines
    types = [line.type for line in lines]
    assert set(types) <= {"ridge", "valley"}
    assert types == sorted(types, key=lambda t: t != "ridge")  # ridges first
    for kind in ("ridge", "valley"):
        strengths = [line.strength for line in lines if line.type == kind]
        assert strengths == sorted(strengths, reverse=True)
    assert all(line.strength >= 1.0 for line in lines)  # the default threshold
    for line in lines[:10]:
        positions = line.positions
        assert positions.shape == (len(line.points), 3)
        for k, point in enumerate(line.points):
            bary = np.asarray(point.bary)
            assert np.all(bary >= -1e-12) and bary.sum() == pytest.approx(1.0, abs=1e-9)
            on_face = bary @ elephant.V[elephant.F[point.face]]
            np.testing.assert_allclose(positions[k], on_face, rtol=0, atol=1e-9)
        polyline = np.sum(np.linalg.norm(np.diff(positions, axis=0), axis=1))
        if line.closed:
            polyline += np.linalg.norm(positions[0] - positions[-1])
        assert line.length == pytest.approx(polyline, rel=1e-9)


def test_curve_signature_is_the_signature_of_the_curve(elephant):
    line = gics.crest_lines(elephant)[0]
    solver = gics.GeodesicSolver(elephant, "heat")
    (curve,) = gics.curve_signatures(solver, [line], samples=16)
    direct = gics.signature(solver, line.source, samples=16)
    np.testing.assert_allclose(curve.lengths, direct.lengths, rtol=1e-12)
    d = solver.distance(line.source)
    assert curve.dmax == pytest.approx(d.max(), rel=1e-12)


def test_soft_map_rows_are_probabilities():
    a, b = P.icosphere(1.0, 2), P.icosphere(1.2, 2)
    C = gics.compatibility_matrix(a, b, samples=16)
    assert C.shape == (a.n_vertices, b.n_vertices) and np.all(C >= 0)
    result = gics.soft_map(a, b, C)
    p = result["probabilities"]
    assert p.shape == (a.n_vertices, b.n_vertices) and np.all(p >= 0)
    np.testing.assert_allclose(p.sum(axis=1), 1.0, rtol=1e-9)
    # Sinkhorn stops once the target marginal is met to the tolerance (1e-6 by default).
    assert 1 <= result["iterations"] < 2000 and result["marginal_error"] <= 1e-6
    assert result["source_mass"].sum() == pytest.approx(1.0, rel=1e-9)
    np.testing.assert_allclose(result["source_mass"] @ p, result["target_mass"], atol=1e-6)


# --- plots and rendering ------------------------------------------------------------------------


def test_plot_signature(spot):
    matplotlib = pytest.importorskip("matplotlib")
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    sig = gics.signature(spot, 0, method="heat", samples=32)
    figure, ax = plt.subplots()
    try:
        assert gics.plot_signature(sig, ax=ax, label="spot") is ax
        (line,) = ax.get_lines()
        np.testing.assert_array_equal(line.get_xdata(), sig.radii)
        np.testing.assert_array_equal(line.get_ydata(), sig.lengths)
        assert ax.get_legend() is not None and "mesh units" in ax.get_xlabel()
    finally:
        plt.close(figure)


def render_or_skip(*args, **kwargs):
    try:
        return gics.render(*args, **kwargs)
    except gics.Error as error:
        text = str(error).lower()
        if any(word in text for word in ("egl", "context", "opengl", "display")):
            pytest.skip(f"no headless GL here: {error}")
        raise


def test_render_two_shapes(spot, small):
    low, _ = small
    width, height = 240, 120
    image = render_or_skip([spot, low], scalars=[np.zeros(spot.n_vertices), np.ones(low.n_vertices)],
                           range=(0.0, 1.0), size=(width, height), supersample=1, overlays=False,
                           transparent=True)
    assert image.shape == (height, width, 4) and image.dtype == np.uint8
    alpha = image[..., 3]
    assert alpha[0, 0] == 0 and np.any(alpha == 0)  # background
    left, right = image[:, : width // 2], image[:, width // 2:]
    for cell in (left, right):
        assert np.count_nonzero(cell[..., 3] == 255) > 0.02 * cell.shape[0] * cell.shape[1]
    # viridis(0) is purple (blue over green), viridis(1) yellow (red and green over blue); shading
    # scales the colour but keeps those orders.
    rgb = [cell[cell[..., 3] == 255][:, :3].astype(int) for cell in (left, right)]
    assert np.mean(rgb[0][:, 2] > rgb[0][:, 1]) > 0.9
    assert np.mean((rgb[1][:, 0] > rgb[1][:, 2]) & (rgb[1][:, 1] > rgb[1][:, 2])) > 0.9
    opaque = render_or_skip(spot, 0, size=(64, 48), supersample=1)
    assert opaque.shape == (48, 64, 4) and np.all(opaque[..., 3] == 255)


def test_render_heatmaps_of_big_shapes_from_samples(spot, tmp_path):
    # map_samples=40 stands in for "auto" on a big mesh: the heatmap is the sampled map, whose
    # samples' descriptors are cached under their own entry, and nothing else is computed.
    image = render_or_skip([spot, spot], gics.vertex(3), method="heat", samples=16,
                           map_samples=40, cache_dir=tmp_path, size=(96, 48), supersample=1)
    assert image.shape == (48, 96, 4)
    entries = sorted(p.name for p in tmp_path.glob("*.npy"))
    assert entries and all(name.endswith("-s40.npy") for name in entries)
    with pytest.raises(ValueError):
        render_or_skip(spot, 0, map_samples="lots", size=(32, 32))


def test_cone_model(small):
    # Issue 19: below cone_radius mean edges the length is theta*r, theta the source's angle sum;
    # above it the paper's lengths, unchanged.
    mesh, _ = small
    solver = gics.GeodesicSolver(mesh, "heat")
    plain = gics.signature(solver, 7, samples=40)
    cone = gics.signature(solver, 7, samples=40, cone_radius=2.0)
    below = plain.radii < 2.0 * mesh.mean_edge_length
    assert 0 < below.sum() < 40
    theta = cone.lengths[0] / cone.radii[0]
    np.testing.assert_allclose(cone.lengths[below], theta * cone.radii[below], rtol=1e-12)
    assert np.array_equal(cone.lengths[~below], plain.lengths[~below])
    assert 0 < theta < 4 * np.pi  # an angle sum of a vertex of a closed mesh
    # From a field the source is unknown: its cone angle must be given.
    field = solver.distance(7)
    with pytest.raises(gics.InvalidArgument, match="cone"):
        gics.signature(mesh, field=field, samples=40, cone_radius=2.0)
    given = gics.signature(mesh, field=field, samples=40, cone_radius=2.0, cone_angle=theta)
    assert np.array_equal(given.lengths, cone.lengths)
    # Descriptors and the "r" names.
    desc = gics.descriptors(mesh, [7], samples=40, cone_radius=2.0)
    assert desc.options["cone_radius"] == 2.0
    np.testing.assert_array_equal(desc.lengths[0], cone.lengths.astype(np.float32))
    assert gics.make_descriptor("gics:x4r").name == "gics:x4r1"
    assert gics.GICS(samples=16, cone_radius=1.5).name == "gics:x4r1.5"
    with pytest.raises(gics.InvalidArgument):
        gics.signature(solver, 7, samples=40, cone_radius=-1.0)
