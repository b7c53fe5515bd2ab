"""The isopart Python module against truths that could fail: the file's own numbers, a
scaled and shuffled copy of the bunny, a part of it found in a store, and errors that name
their input."""
import json
import os
import re
import subprocess
import sys
import threading
import time

import numpy as np
import pytest

import isopart

BUNNY = os.path.join(os.environ["ISOPART_TEST_DATA"], "bunny.off")


def read_off(path):
    """The OFF file's own vertices and triangles, read here independently of isopart."""
    with open(path) as f:
        words = f.read().split()
    assert words[0] == "OFF"
    n, m = int(words[1]), int(words[2])
    numbers = words[4:]
    vertices = np.array(numbers[: 3 * n], dtype=float).reshape(n, 3)
    faces = np.array(numbers[3 * n : 3 * n + 4 * m], dtype=int).reshape(m, 4)[:, 1:]
    return vertices, faces


def ellipsoid_arrays(axes, rings=24, segments=48):
    """A latitude-longitude ellipsoid with one vertex at each pole."""
    theta = np.linspace(0, np.pi, rings + 1)[1:-1]
    phi = np.linspace(0, 2 * np.pi, segments, endpoint=False)
    t, p = np.meshgrid(theta, phi, indexing="ij")
    ring_points = np.stack([np.sin(t) * np.cos(p), np.sin(t) * np.sin(p), np.cos(t)], axis=-1)
    vertices = np.vstack([[0, 0, 1], ring_points.reshape(-1, 3), [0, 0, -1]]) * axes
    def at(r, s):
        return 1 + r * segments + s % segments
    faces = [(0, at(0, s), at(0, s + 1)) for s in range(segments)]
    for r in range(rings - 2):
        for s in range(segments):
            faces += [(at(r, s), at(r + 1, s), at(r + 1, s + 1)), (at(r, s), at(r + 1, s + 1), at(r, s + 1))]
    last = len(vertices) - 1
    faces += [(last, at(rings - 2, s + 1), at(rings - 2, s)) for s in range(segments)]
    return vertices, np.array(faces)


def write_off(path, vertices, faces):
    with open(path, "w") as f:
        f.write(f"OFF\n{len(vertices)} {len(faces)} 0\n")
        f.writelines(f"{x!r} {y!r} {z!r}\n" for x, y, z in vertices)
        f.writelines(f"3 {a} {b} {c}\n" for a, b, c in faces)


def diagonal(vertices):
    return float(np.linalg.norm(vertices.max(axis=0) - vertices.min(axis=0)))


def test_load_mesh_keeps_the_files_vertex_ids():
    file_vertices, file_faces = read_off(BUNNY)
    mesh = isopart.load_mesh(BUNNY)
    ids = mesh.file_vertex_ids
    assert mesh.vertices.shape == (len(ids), 3)
    assert mesh.faces.shape[1] == 3 and mesh.faces.max() < len(ids)
    np.testing.assert_allclose(mesh.vertices, file_vertices[ids])
    # The same numbers given as arrays load to the same mesh.
    from_arrays = isopart.load_mesh((file_vertices, file_faces))
    np.testing.assert_array_equal(from_arrays.file_vertex_ids, ids)
    np.testing.assert_allclose(from_arrays.vertices, mesh.vertices)


def test_describe_geodesics_are_a_metric_no_shorter_than_chords():
    d = isopart.describe(BUNNY)
    g = d.geodesics
    assert g.shape == (d.sample_count, d.sample_count) and d.sample_count >= 16
    np.testing.assert_allclose(g, g.T, atol=1e-9)
    assert np.all(np.diag(g) == 0)
    p = d.sample_positions
    chords = np.linalg.norm(p[:, None, :] - p[None, :, :], axis=2)
    # A surface path is never shorter than the chord; the heat method runs up to 8% short
    # between the nearest samples, so 0.9 of it.
    assert np.all(g >= chords * 0.9)
    assert np.median(g[chords > 0] / chords[chords > 0]) > 1.0
    file_vertices, _ = read_off(BUNNY)
    np.testing.assert_allclose(file_vertices[d.sample_vertex_ids], p)
    assert np.all(np.diff(d.radii[1:]) <= 1e-12)  # farthest-point radii never grow


def scaled_shuffled_bunny(scale, seed):
    vertices, faces = read_off(BUNNY)
    order = np.random.default_rng(seed).permutation(len(vertices))  # row i = bunny vertex order[i]
    rank = np.empty_like(order)
    rank[order] = np.arange(len(order))
    angle = 0.7
    rotation = np.array(
        [[np.cos(angle), -np.sin(angle), 0], [np.sin(angle), np.cos(angle), 0], [0, 0, 1]]
    )
    return (scale * vertices[order] @ rotation.T, rank[faces]), order, vertices


def test_match_recovers_scale_and_identity_of_a_scaled_shuffled_copy():
    source, order, bunny = scaled_shuffled_bunny(0.37, seed=5)
    result = isopart.match(source, BUNNY)
    assert result["kappa"] == pytest.approx(0.37, rel=0.02)
    sparse, dense = result["sparse"], result["dense"]
    assert sparse.shape == (5, 2) and dense.shape[1] == 2 and len(dense) >= 20
    assert sparse.dtype == np.int32
    # True image of source row s is bunny vertex order[s]: compare positions.
    error = np.linalg.norm(bunny[order[dense[:, 0]]] - bunny[dense[:, 1]], axis=1)
    assert error.mean() < 0.02 * diagonal(bunny)
    assert result["verification_score"] > 0.8 and result["orientation"] > 0


def test_vertex_map_covers_the_scan_and_agrees_with_the_cli(tmp_path):
    # A scaled, shuffled copy of the bunny with one unreferenced vertex: the map has the
    # file's length, -1 for the dropped vertex, the true image nearly everywhere, and is
    # the map `isopart match --json` prints for the same files.
    (vertices, faces), order, bunny = scaled_shuffled_bunny(0.37, seed=5)
    vertices = np.vstack([vertices, [[9.0, 9.0, 9.0]]])
    path = tmp_path / "source.off"
    write_off(path, vertices, faces)
    vertex_map = isopart.match(str(path), BUNNY)["vertex_map"]
    assert vertex_map.shape == (len(vertices),) and vertex_map.dtype == np.int32
    assert vertex_map[-1] == -1
    mapped = vertex_map[:-1] >= 0
    assert mapped.mean() > 0.99
    error = np.linalg.norm(bunny[order[mapped]] - bunny[vertex_map[:-1][mapped]], axis=1)
    assert np.median(error) == 0 and error.mean() < 0.005 * diagonal(bunny)
    child = subprocess.run(
        [os.environ["ISOPART_BINARY"], "match", str(path), BUNNY, "--json"],
        capture_output=True, text=True, check=True,
    )
    assert json.loads(child.stdout)["vertex_map"] == vertex_map.tolist()


def test_match_describes_the_pair_denser_than_the_papers_pipeline():
    # As `isopart match`: r = 0.08 sqrt(A / pi) against the paper's 0.17, so up to
    # (0.17 / 0.08)^2 = 4.5 times the samples in each dense map; both maps right.
    source, order, bunny = scaled_shuffled_bunny(0.37, seed=5)
    ours, papers = isopart.match(source, BUNNY), isopart.match(source, BUNNY, paper=True)
    assert len(ours["dense"]) >= 1.6 * len(papers["dense"])
    for result in (ours, papers):
        dense = result["dense"]
        error = np.linalg.norm(bunny[order[dense[:, 0]]] - bunny[dense[:, 1]], axis=1)
        assert error.mean() < 0.02 * diagonal(bunny)


def test_gil_is_released_while_describing():
    # One long call (heat-method geodesics on a 20k-vertex ellipsoid, about a second): were
    # the GIL held, this thread would stand still for all of it.
    mesh = ellipsoid_arrays((1, 0.6, 0.4), rings=100, segments=200)
    worker = threading.Thread(target=isopart.describe, args=(mesh,))
    start = time.perf_counter()
    worker.start()
    ticks = [start]
    while worker.is_alive():
        time.sleep(0.001)
        ticks.append(time.perf_counter())
    worker.join()
    duration = ticks[-1] - start
    assert duration > 0.3  # long enough for the gaps to mean something
    assert max(np.diff(ticks)) < 0.2 * duration  # this thread kept running throughout


def test_store_finds_a_part_of_the_bunny(tmp_path):
    bunny, faces = read_off(BUNNY)
    ellipsoid = tmp_path / "ellipsoid.off"
    write_off(ellipsoid, *ellipsoid_arrays((0.1, 0.05, 0.03)))
    store = isopart.Store(str(tmp_path / "shapes.db"))
    summary = store.index([BUNNY, str(ellipsoid)], threads=2)
    assert (summary["indexed"], summary["failed"]) == (2, 0)
    assert sorted(s["name"] for s in store.list()) == ["bunny", "ellipsoid"]

    # The part: the bunny without its 10% of largest x, as arrays (the vertices beyond the
    # cut stay in V, unreferenced, so rows and internal ids differ).
    x = bunny[:, 0]
    kept = faces[np.all(x[faces] < np.quantile(x, 0.9), axis=1)]
    hits = store.query((bunny, kept), top=2, survivors=2, threads=2)
    assert [h["name"] for h in hits] == ["bunny", "ellipsoid"]
    best = hits[0]
    assert best["matched"] and best["kappa"] == pytest.approx(1.0, rel=0.1)
    # Scan ids are rows of V; the part was not moved, so pairs sit on each other.
    dense = best["dense"]
    assert np.isin(dense[:, 0], kept).all()
    error = np.linalg.norm(bunny[dense[:, 0]] - bunny[dense[:, 1]], axis=1)
    assert error.mean() < 0.08 * diagonal(bunny)

    # Two threads on one store at once (the GIL is released) get the same answers.
    answers = [None, None]

    def ask(i):
        answers[i] = store.query((bunny, kept), top=2, survivors=2, threads=1)

    workers = [threading.Thread(target=ask, args=(i,)) for i in range(2)]
    for w in workers:
        w.start()
    for w in workers:
        w.join()
    for answer in answers:
        assert [h["name"] for h in answer] == ["bunny", "ellipsoid"]
        np.testing.assert_array_equal(answer[0]["dense"], dense)

    # A scan of arrays too small for M samples is named as arrays, not as a file.
    tetrahedron = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], dtype=float)
    sides = np.array([[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]])
    with pytest.raises(ValueError, match=r"^\(V, F\) arrays: too small, yields"):
        store.query((tetrahedron, sides))


def test_errors_are_exceptions_with_one_line_naming_the_input(tmp_path):
    missing = str(tmp_path / "missing.off")
    with pytest.raises(isopart.MeshError, match="^" + missing + ": ") as raised:
        isopart.load_mesh(missing)
    assert "\n" not in str(raised.value)
    vertices, faces = read_off(BUNNY)
    with pytest.raises(isopart.MeshError, match=r"^\(V, F\) arrays: face 0 refers to vertex"):
        isopart.load_mesh((vertices, faces + len(vertices)))
    with pytest.raises(ValueError):  # MeshError is a ValueError
        isopart.load_mesh((vertices[:, :2], faces))
    with pytest.raises(ValueError, match="a mesh is a path"):
        isopart.describe(42)
    not_a_database = tmp_path / "notes.db"
    not_a_database.write_text("hello")
    with pytest.raises(isopart.StoreError, match=str(not_a_database)):
        isopart.Store(str(not_a_database))
    with pytest.raises(isopart.StoreError):
        isopart.Store(str(tmp_path / "absent.db"), read_only=True)


def ellipsoid_store(tmp_path):
    """A store of one small ellipsoid, and the ellipsoid's file."""
    ellipsoid = tmp_path / "ellipsoid.off"
    write_off(ellipsoid, *ellipsoid_arrays((0.1, 0.05, 0.03), rings=12, segments=24))
    store = isopart.Store(str(tmp_path / "shapes.db"))
    assert store.index([str(ellipsoid)], threads=1)["indexed"] == 1
    return store, str(ellipsoid)


def test_arguments_are_checked_as_the_cli_checks_them(tmp_path):
    store, ellipsoid = ellipsoid_store(tmp_path)
    for arguments, message in [
        ({"top": -5}, "top must be at least 1, not -5"),
        ({"top": 0}, "top must be at least 1"),
        ({"survivors": -1}, "survivors must be at least 0, not -1"),
        ({"threads": 0}, "threads must be at least 1, not 0"),
        ({"threads": -3}, "threads must be at least 1"),
    ]:
        with pytest.raises(ValueError, match=message):
            store.query(ellipsoid, **arguments)
    with pytest.raises(ValueError, match="threads must be at least 1"):
        store.index([ellipsoid], threads=0)
    for k in (0, -1, 1001, 10**9):
        with pytest.raises(ValueError, match=r"candidates must be within 1\.\.1000"):
            isopart.match(ellipsoid, ellipsoid, candidates=k)
    assert 4 <= isopart.max_worker_threads() <= 256


def test_a_huge_thread_count_is_clamped_not_fatal(tmp_path):
    store, ellipsoid = ellipsoid_store(tmp_path)
    # In a child interpreter: before, thread creation failed and the process aborted.
    script = (
        "import sys, isopart\n"
        "hits = isopart.Store(sys.argv[1], read_only=True).query(sys.argv[2], top=1, survivors=1,"
        " threads=100000)\n"
        "print(hits[0]['name'])\n"
    )
    child = subprocess.run(
        [sys.executable, "-c", script, store.path, ellipsoid],
        capture_output=True, text=True, timeout=240,
    )
    assert child.returncode == 0, child.stderr
    assert child.stdout.strip() == "ellipsoid"
    assert "Warning" not in child.stderr


def test_names_that_are_not_utf8_come_back_escaped_as_the_cli_prints_them(tmp_path):
    folder = tmp_path / "shapes"
    folder.mkdir()
    bad = os.path.join(os.fsencode(folder), b"bad\xffname.off")
    write_off(bad, *ellipsoid_arrays((0.1, 0.05, 0.03), rings=12, segments=24))
    store = isopart.Store(str(tmp_path / "shapes.db"))
    assert store.index([str(folder)], threads=1)["indexed"] == 1
    (shape,) = store.list()
    assert shape["name"] == "bad\\xffname"
    assert shape["source_path"].endswith("bad\\xffname.off")
    hits = store.query(os.fsdecode(bad), top=1, survivors=1, threads=1)
    assert [h["name"] for h in hits] == ["bad\\xffname"]


def test_version_is_the_projects():
    assert re.fullmatch(r"\d+\.\d+\.\d+", isopart.__version__)


def test_store_takes_a_pathlib_path_and_is_a_context_manager(tmp_path):
    ellipsoid = tmp_path / "ellipsoid.off"
    write_off(ellipsoid, *ellipsoid_arrays((0.1, 0.05, 0.03), rings=12, segments=24))
    other = tmp_path / "other.off"
    write_off(other, *ellipsoid_arrays((0.1, 0.08, 0.03), rings=12, segments=24))
    path = tmp_path / "shapes.db"
    with isopart.Store(path) as store:
        assert store.index([ellipsoid, other], threads=1)["indexed"] == 2
        info = store.info()
        assert (info["shapes"], info["path"]) == (2, str(path))
        assert info["vertices"] == sum(s["vertices"] for s in store.list())
        assert store.check() == []
        assert store.remove(["other", "nosuch"]) == ["nosuch"]
        assert [s["name"] for s in store.list()] == ["ellipsoid"]
        assert not store.closed
    assert store.closed
    with pytest.raises(ValueError, match="closed"):
        store.list()

    reader = isopart.Store(path, read_only=True)
    assert reader.read_only
    with pytest.raises(isopart.StoreError, match="read-only"):
        reader.index(other)
    with pytest.raises(isopart.StoreError, match="read-only"):
        reader.remove("ellipsoid")
    assert [s["name"] for s in reader.list()] == ["ellipsoid"]
    reader.close()
    for bad in (42, None):
        with pytest.raises(ValueError, match="path must be a str or os.PathLike"):
            isopart.Store(bad)
    with isopart.Store(path) as store:
        with pytest.raises(ValueError, match="paths must be"):
            store.index([ellipsoid, 3])
        with pytest.raises(ValueError, match="names must be"):
            store.remove(7)


def test_query_hits_have_the_same_keys_matched_or_not(tmp_path):
    store, ellipsoid = ellipsoid_store(tmp_path)
    (matched,) = store.query(ellipsoid, top=1, survivors=1, threads=1)
    (unmatched,) = store.query(ellipsoid, top=1, survivors=0, threads=1)
    assert matched["matched"] and not unmatched["matched"]
    assert matched.keys() == unmatched.keys()
    assert unmatched["dense"].shape == (0, 2) and unmatched["sparse"].shape == (0, 2)
    assert unmatched["dhat_iso"] is None and unmatched["verification_score"] is None
    # The stored file itself fits its record rigidly (rigid_fit.hpp): the first tier.
    assert matched["order"]["tier"] == "rigid fit" and unmatched["order"]["tier"] == "stage 1"
    assert unmatched["order_score"] >= 3 and matched["order_score"] < 1
    assert 0 <= matched["confidence"] <= 1 and unmatched["confidence"] is None
    # Every key of a hit and of a match is named in the docstring that returns it.
    for key in matched:
        assert key in isopart.Store.query.__doc__, key
    for key in isopart.match(ellipsoid, ellipsoid):
        assert key in isopart.match.__doc__, key


def test_mesh_arrays_are_documented_copies():
    mesh = isopart.load_mesh(BUNNY)
    vertices = mesh.vertices
    vertices[:] = 0
    assert np.abs(mesh.vertices).max() > 0
    for cls in (isopart.Mesh, isopart.Descriptor, isopart.Store):
        for name, member in vars(cls).items():
            if isinstance(member, property):
                assert member.__doc__, f"{cls.__name__}.{name} has no docstring"
    for name in ("vertices", "faces", "file_vertex_ids"):
        assert "copy" in getattr(isopart.Mesh, name).__doc__


def test_mesh_says_what_cleaning_did(tmp_path):
    vertices, faces = ellipsoid_arrays((0.1, 0.05, 0.03), rings=12, segments=24)
    piece = np.array([[0, 0, 0], [0.01, 0, 0], [0, 0.01, 0], [0, 0, 0.01]]) + [3, 0, 0]
    sides = np.array([[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]])
    both = np.vstack([vertices, piece])
    mesh = isopart.load_mesh((both, np.vstack([faces, sides + len(vertices)])))
    assert (mesh.components, mesh.dropped_pieces) == (2, [4])
    assert "2 pieces, kept the largest" in mesh.changes
